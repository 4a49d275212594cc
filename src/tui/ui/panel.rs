//! The frame every panel and overlay is drawn in: a bordered block with a
//! title, in box drawing or (with `--ascii`) plain ASCII.

use ratatui::symbols;
use ratatui::text::Line;
use ratatui::widgets::{Block, Borders};

use crate::tui::theme::Theme;

/// ASCII borders for `--ascii`.
const ASCII_BORDER: symbols::border::Set<'static> = symbols::border::Set {
    top_left: "+",
    top_right: "+",
    bottom_left: "+",
    bottom_right: "+",
    vertical_left: "|",
    vertical_right: "|",
    horizontal_top: "-",
    horizontal_bottom: "-",
};

/// A panel's frame titled `title`.
pub(crate) fn block<'a>(theme: &Theme, title: impl Into<Line<'a>>) -> Block<'a> {
    let b = Block::default()
        .borders(Borders::ALL)
        .border_style(theme.border())
        .title(title.into().style(theme.title()));
    if theme.ascii {
        b.border_set(ASCII_BORDER)
    } else {
        b
    }
}

//! The help overlay: every key of the key table and what it does.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph, Widget};

use super::layout::centered;
use super::panel::block;
use crate::tui::keys::KEYS;
use crate::tui::theme::Theme;

/// The help, drawn over the whole screen.
pub(super) struct HelpView<'a>(pub(super) &'a Theme);

impl Widget for HelpView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.0;
        let width = KEYS
            .iter()
            .map(|b| b.label.get(theme.ascii).chars().count())
            .max()
            .unwrap_or(0)
            + 1;
        let mut lines: Vec<Line> = KEYS
            .iter()
            .map(|b| {
                Line::from(vec![
                    Span::styled(
                        format!(" {:<width$}", b.label.get(theme.ascii)),
                        theme.key(),
                    ),
                    Span::raw(b.help),
                ])
            })
            .collect();
        lines.push(Line::raw(""));
        lines.push(Line::styled(
            " Knob changes apply at the next trial and are recorded in the checkpoint.",
            theme.dim(),
        ));
        let rect = centered(area, 78, lines.len() as u16 + 2);
        Clear.render(rect, buf);
        Paragraph::new(lines)
            .block(block(theme, " Help: every key (Esc or ? closes) "))
            .render(rect, buf);
    }
}

//! The help overlay: every key of a key table and what it does, with a
//! note below (the lab's, the sweep monitor's).

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Clear, Paragraph, Widget};

use super::layout::centered;
use super::panel::block;
use crate::tui::keys::Binding;
use crate::tui::theme::Theme;

/// The help of the key table `keys`, drawn over the whole screen, `note`
/// under the keys.
pub(crate) struct HelpView<'a, A: 'static> {
    pub(crate) theme: &'a Theme,
    pub(crate) keys: &'static [Binding<A>],
    pub(crate) note: &'a str,
}

impl<A> Widget for HelpView<'_, A> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = self.theme;
        let width = self
            .keys
            .iter()
            .map(|b| b.label.get(theme.ascii).chars().count())
            .max()
            .unwrap_or(0)
            + 1;
        let mut lines: Vec<Line> = self
            .keys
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
        lines.push(Line::styled(format!(" {}", self.note), theme.dim()));
        let rect = centered(area, 78, lines.len() as u16 + 2);
        Clear.render(rect, buf);
        Paragraph::new(lines)
            .block(block(theme, " Help: every key (Esc or ? closes) "))
            .render(rect, buf);
    }
}

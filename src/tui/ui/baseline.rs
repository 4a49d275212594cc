//! The baseline's line: which run the dim curves and the second greedy
//! path are, and how its configuration differs from the current run's.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::{Line, Span};
use ratatui::widgets::Widget;

use crate::tui::app::App;

/// One line about the baseline, when one is loaded.
pub(super) struct BaselineLine<'a>(pub(super) &'a App);

impl Widget for BaselineLine<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let theme = &app.theme;
        let Some(b) = app.snapshot.as_ref().and_then(|s| s.baseline.as_deref()) else {
            return;
        };
        let diff = if b.diff.is_empty() {
            "the same configuration".to_string()
        } else {
            b.diff.clone()
        };
        Line::from(vec![
            Span::styled(" vs ", theme.dim()),
            Span::styled(b.label.clone(), theme.value()),
            Span::styled(
                format!(" ({}, {} trials): ", b.preset, b.trials_done),
                theme.dim(),
            ),
            Span::styled(diff, theme.warn()),
        ])
        .render(area, buf);
    }
}

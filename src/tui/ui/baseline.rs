//! The baseline's line: which run the dim curves and the second greedy
//! path are, and how its configuration differs from the current run's
//! (that first when the whole line does not fit).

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
        let label = Span::styled(b.label.clone(), theme.value());
        let about = format!(" ({}, {} trials)", b.preset, b.trials_done);
        let whole = 4 + b.label.chars().count() + about.chars().count() + 2 + diff.chars().count();
        let line = if whole <= usize::from(area.width) {
            vec![
                Span::styled(" vs ", theme.dim()),
                label,
                Span::styled(format!("{about}: "), theme.dim()),
                Span::styled(diff, theme.warn()),
            ]
        } else {
            vec![
                Span::styled(" vs ", theme.dim()),
                label,
                Span::styled(": ", theme.dim()),
                Span::styled(diff, theme.warn()),
                Span::styled(about, theme.dim()),
            ]
        };
        Line::from(line).render(area, buf);
    }
}

//! The knobs panel: every knob and its value, the selected one
//! highlighted, and how many changes the run has recorded.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Widget};

use super::panel::block;
use crate::tui::app::App;
use crate::tui::knobs::{PanelKnob, PANEL_KNOBS};

/// The knobs.
pub(super) struct KnobsPanel<'a>(pub(super) &'a App);

impl Widget for KnobsPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let theme = &app.theme;
        let recorded = app.snapshot.as_ref().map_or(0, |s| s.knob_changes);
        let title = match app.snapshot.as_ref().map(|s| &s.run) {
            Some(r) => {
                let t = format!(" Knobs: {} seed {} ", r.preset, r.seed);
                if t.chars().count() + 2 <= usize::from(area.width) {
                    t
                } else {
                    format!(" {} seed {} ", r.preset, r.seed)
                }
            }
            None => " Knobs ".to_string(),
        };
        let bottom = if app.knobs_pending() {
            " change pending... ".to_string()
        } else {
            let s = if recorded == 1 { "" } else { "s" };
            format!(" {recorded} change{s} recorded ")
        };
        let b = block(theme, title).title_bottom(Line::styled(bottom, theme.dim()));
        let inner = b.inner(area);
        b.render(area, buf);
        let Some(knobs) = app.knobs else {
            return;
        };
        // The learner's estimate of a delay it is not told, beside the
        // plant's delay.
        let estimate = app
            .snapshot
            .as_ref()
            .and_then(|s| s.run.latest.as_ref())
            .and_then(|m| m.estimated_delay_ms);
        let lines: Vec<Line> = PANEL_KNOBS
            .iter()
            .enumerate()
            .map(|(i, k)| {
                let mut value = k.value(&knobs, app.replay_speed);
                if let (PanelKnob::Delay, Some(ms)) = (k, estimate) {
                    value.push_str(&format!(" (est {ms:.0})"));
                }
                let text = format!(
                    "{} {:<13}{}",
                    if i == app.selected { ">" } else { " " },
                    k.label(),
                    value
                );
                if i == app.selected {
                    Line::styled(
                        format!("{text:<width$}", width = usize::from(inner.width)),
                        theme.selected(),
                    )
                } else {
                    Line::styled(text, theme.value())
                }
            })
            .collect();
        Paragraph::new(lines).render(inner, buf);
    }
}

//! The message line: the newest notice, after the dead-policy warning
//! when the policy has switched every muscle off.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::Modifier;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Widget, Wrap};

use crate::experiment::TrialMetrics;
use crate::tui::app::App;
use crate::tui::trainer::Level;

/// The latest trial when the policy is dead (every muscle off).
fn dead_policy(app: &App) -> Option<&TrialMetrics> {
    app.snapshot
        .as_ref()
        .and_then(|s| s.run.latest.as_ref().filter(|_| s.run.dead_policy))
}

/// About how many columns the message line needs (it takes two rows when
/// the screen is narrower).
pub(super) fn message_width(app: &App) -> usize {
    app.notice
        .as_ref()
        .map_or(0, |m| m.text.chars().count() + 1)
        + if dead_policy(app).is_some() { 60 } else { 0 }
}

/// The newest notice, after the dead-policy warning.
pub(super) struct MessageLine<'a>(pub(super) &'a App);

impl Widget for MessageLine<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let theme = &app.theme;
        let mut spans = Vec::new();
        if let Some(m) = dead_policy(app) {
            spans.push(Span::styled(
                format!(
                    " DEAD POLICY: every muscle off (mean activation {:.3}) ",
                    m.mean_activation
                ),
                theme.error().add_modifier(Modifier::REVERSED),
            ));
        }
        if let Some(m) = &app.notice {
            let style = match m.level {
                Level::Info => theme.info(),
                Level::Warn => theme.warn(),
                Level::Error => theme.error(),
            };
            spans.push(Span::styled(format!(" {}", m.text), style));
        }
        Paragraph::new(Line::from(spans))
            .wrap(Wrap { trim: false })
            .render(area, buf);
    }
}

//! The trial panel: the shown trial's hand-speed profile (drawn up to the
//! frame shown) and its six muscle tensions as bars.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Paragraph, Sparkline, Widget};

use super::numbers::{num, resample};
use super::panel::block;
use super::replay_state;
use crate::sim::MUSCLE_NAMES;
use crate::tui::app::App;

/// The shown trial: speed profile and muscle forces.
pub(super) struct TrialPanel<'a>(pub(super) &'a App);

/// Force at the right end of the muscle bars, N (more when a trial needs it).
const FORCE_SCALE: f64 = 600.0;

impl Widget for TrialPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let theme = &app.theme;
        let shown = replay_state(app);
        let title = match shown {
            Some((r, _, _)) => format!(
                " Trial {}{}: reward {}, {} ",
                r.trial + 1,
                if r.greedy { " (greedy)" } else { "" },
                num(r.metrics.cumulative_reward),
                if r.metrics.reached {
                    "reached"
                } else {
                    "missed"
                }
            ),
            None => " Shown trial ".to_string(),
        };
        let b = block(theme, title);
        let inner = b.inner(area);
        b.render(area, buf);
        let Some((r, i, f)) = shown else {
            return;
        };
        let [head, speed, bars] = Layout::vertical([
            Constraint::Length(1),
            Constraint::Fill(1),
            Constraint::Length(6),
        ])
        .areas(inner);
        let speeds: Vec<f64> = r.frames.iter().map(|f| f.speed).collect();
        let peak = speeds.iter().copied().fold(0.0, f64::max);
        let scale = r
            .frames
            .iter()
            .flat_map(|f| f.tension)
            .fold(FORCE_SCALE, f64::max);
        Line::from(vec![
            Span::styled("speed ", theme.dim()),
            Span::styled(format!("{} cm/s", num(f.speed)), theme.value()),
            Span::styled(
                format!(" (peak {}), bars 0-{} N", num(peak), num(scale)),
                theme.dim(),
            ),
        ])
        .render(head, buf);
        // The profile up to the frame shown, then the rest dimmed.
        let cols = usize::from(speed.width);
        let profile = resample(&speeds, cols);
        let upto = if speeds.is_empty() {
            0
        } else {
            ((i + 1) * profile.len()).div_ceil(speeds.len())
        };
        let peak = peak.max(1e-9);
        let bar = |v: &f64| 1 + (v / peak * 999.0).round() as u64;
        let done: Vec<u64> = profile[..upto].iter().map(bar).collect();
        let rest: Vec<u64> = profile[upto..].iter().map(bar).collect();
        let w = done.len() as u16;
        Sparkline::default()
            .data(done)
            .max(1000)
            .bar_set(theme.bars())
            .style(theme.chart())
            .render(
                Rect::new(speed.x, speed.y, w.min(speed.width), speed.height),
                buf,
            );
        if w < speed.width {
            Sparkline::default()
                .data(rest)
                .max(1000)
                .bar_set(theme.bars())
                .style(theme.dim())
                .render(
                    Rect::new(speed.x + w, speed.y, speed.width - w, speed.height),
                    buf,
                );
        }
        let name_w = 21usize;
        let bar_w = usize::from(bars.width).saturating_sub(name_w + 7).min(60);
        let (full, empty) = if theme.ascii {
            ("#", ".")
        } else {
            ("█", "░")
        };
        let lines: Vec<Line> = MUSCLE_NAMES
            .iter()
            .zip(f.tension)
            .map(|(name, t)| {
                let n = ((t / scale).clamp(0.0, 1.0) * bar_w as f64).round() as usize;
                Line::from(vec![
                    Span::styled(format!("{name:<name_w$}"), theme.dim()),
                    Span::styled(full.repeat(n), theme.chart()),
                    Span::styled(empty.repeat(bar_w - n), theme.border()),
                    Span::styled(format!("{:>5} N", format!("{t:.0}")), theme.value()),
                ])
            })
            .collect();
        Paragraph::new(lines).render(bars, buf);
    }
}

//! The curves panel: the run's learning curves (reward, muscle force,
//! success rate, modeling error) as sparklines, each with its newest value
//! and its range.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::text::{Line, Span};
use ratatui::widgets::{Sparkline, Widget};

use super::numbers::{num, range, resample};
use super::panel::block;
use crate::tui::app::App;
use crate::tui::theme::Theme;
use crate::tui::trainer::SUCCESS_WINDOW;

/// A sparkline of `values` scaled to `[lo, hi]`.
fn spark<'a>(theme: &Theme, values: &[f64], lo: f64, hi: f64, width: u16) -> Sparkline<'a> {
    let data: Vec<Option<u64>> = resample(values, usize::from(width))
        .into_iter()
        .map(|v| {
            v.is_finite().then(|| {
                if hi > lo {
                    1 + ((v - lo) / (hi - lo) * 999.0).round() as u64
                } else {
                    125
                }
            })
        })
        .collect();
    Sparkline::default()
        .data(data)
        .max(1000)
        .bar_set(theme.bars())
        .style(theme.chart())
}

/// The learning curves.
pub(super) struct CurvesPanel<'a>(pub(super) &'a App);

impl Widget for CurvesPanel<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let theme = &app.theme;
        let run = app.snapshot.as_ref().map(|s| &s.run);
        let title = match run {
            Some(r) if r.curves.bucket > 1 => format!(
                " Curves: {} trials, {} per column ",
                r.trials_done, r.curves.bucket
            ),
            Some(r) => format!(" Curves: {} trials ", r.trials_done),
            None => " Curves ".to_string(),
        };
        let b = block(theme, title);
        let inner = b.inner(area);
        b.render(area, buf);
        let Some(run) = run else {
            return;
        };
        let rows = Layout::vertical([Constraint::Fill(1); 4]).split(inner);
        let latest = run.latest.as_ref();
        let series: [(&str, &[f64], String, f64); 4] = [
            (
                "reward/trial",
                &run.curves.reward,
                latest.map_or("-".into(), |m| num(m.cumulative_reward)),
                1.0,
            ),
            (
                "muscle force N",
                &run.curves.force,
                latest.map_or("-".into(), |m| num(m.total_muscle_force)),
                1.0,
            ),
            (
                "success %",
                &run.curves.success,
                format!("{:.0}", 100.0 * run.success_rate),
                100.0,
            ),
            (
                "model error cm",
                &run.curves.model_error,
                latest
                    .and_then(|m| m.modeling_error)
                    .map_or("n/a".into(), num),
                1.0,
            ),
        ];
        for ((label, values, now, factor), rect) in series.into_iter().zip(rows.iter()) {
            let scaled: Vec<f64> = values.iter().map(|v| v * factor).collect();
            let r = if label.starts_with("success") {
                range(&scaled).map(|_| (0.0, 100.0))
            } else {
                range(&scaled)
            };
            let scale = match r {
                Some(_) if label.starts_with("success") => "[0 .. 100]".to_string(),
                Some((lo, hi)) => format!("[{} .. {}]", num(lo), num(hi)),
                None if label.starts_with("model") => "no internal model".into(),
                None => String::new(),
            };
            let fits = 15 + 7 + 2 + scale.chars().count() + 11 <= usize::from(rect.width);
            let extra = if label.starts_with("success") && fits {
                format!(" (last {SUCCESS_WINDOW})")
            } else {
                String::new()
            };
            let head = Line::from(vec![
                Span::styled(format!("{label:<15}"), theme.dim()),
                Span::styled(format!("{now:>7}"), theme.value()),
                Span::styled(format!("{extra}  {scale}"), theme.dim()),
            ]);
            let [h, s] =
                Layout::vertical([Constraint::Length(1), Constraint::Fill(1)]).areas(*rect);
            head.render(h, buf);
            if let Some((lo, hi)) = r {
                spark(theme, &scaled, lo, hi, s.width).render(s, buf);
            }
        }
    }
}

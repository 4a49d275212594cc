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
        let curves = [
            Curve {
                label: "reward/trial",
                values: &run.curves.reward,
                now: latest.map_or("-".into(), |m| num(m.cumulative_reward)),
                scale: Scale::Fit,
                note: None,
                no_points: "",
            },
            Curve {
                label: "muscle force N",
                values: &run.curves.force,
                now: latest.map_or("-".into(), |m| num(m.total_muscle_force)),
                scale: Scale::Fit,
                note: None,
                no_points: "",
            },
            Curve {
                label: "success %",
                values: &run.curves.success,
                now: format!("{:.0}", 100.0 * run.success_rate),
                scale: Scale::Percent,
                note: Some(format!(" (last {SUCCESS_WINDOW})")),
                no_points: "",
            },
            Curve {
                label: "model error cm",
                values: &run.curves.model_error,
                now: latest
                    .and_then(|m| m.modeling_error)
                    .map_or("n/a".into(), num),
                scale: Scale::Fit,
                note: None,
                no_points: "no internal model",
            },
        ];
        for (curve, rect) in curves.iter().zip(rows.iter()) {
            curve.render(theme, *rect, buf);
        }
    }
}

/// How a curve's sparkline spans its rows.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Scale {
    /// From the curve's finite minimum to its maximum.
    Fit,
    /// A fraction, drawn from 0 to 100 %.
    Percent,
}

/// One row of the panel: a learning curve and how it is shown.
struct Curve<'a> {
    /// The name at the left of the row's head.
    label: &'static str,
    /// The curve's points, as the trainer made them.
    values: &'a [f64],
    /// The newest trial's value, formatted.
    now: String,
    /// How the sparkline spans its rows.
    scale: Scale,
    /// Said after the value when the head has room.
    note: Option<String>,
    /// Said instead of the range while the curve has no finite point.
    no_points: &'static str,
}

impl Curve<'_> {
    /// The points as drawn, and the range the sparkline spans (`None` while
    /// there is no finite point).
    fn scaled(&self) -> (Vec<f64>, Option<(f64, f64)>) {
        match self.scale {
            Scale::Fit => {
                let points = self.values.to_vec();
                let span = range(&points);
                (points, span)
            }
            Scale::Percent => {
                let points: Vec<f64> = self.values.iter().map(|v| v * 100.0).collect();
                let span = range(&points).map(|_| (0.0, 100.0));
                (points, span)
            }
        }
    }

    /// A head line (label, value, note, range) over the sparkline.
    fn render(&self, theme: &Theme, area: Rect, buf: &mut Buffer) {
        let (points, span) = self.scaled();
        let span_text = match (span, self.scale) {
            (Some(_), Scale::Percent) => "[0 .. 100]".to_string(),
            (Some((lo, hi)), Scale::Fit) => format!("[{} .. {}]", num(lo), num(hi)),
            (None, _) => self.no_points.to_string(),
        };
        let note = self.note.as_deref().unwrap_or("");
        let fits = 15 + 7 + note.chars().count() + 2 + span_text.chars().count()
            <= usize::from(area.width);
        let note = if fits { note } else { "" };
        let head = Line::from(vec![
            Span::styled(format!("{:<15}", self.label), theme.dim()),
            Span::styled(format!("{:>7}", self.now), theme.value()),
            Span::styled(format!("{note}  {span_text}"), theme.dim()),
        ]);
        let [h, s] = Layout::vertical([Constraint::Length(1), Constraint::Fill(1)]).areas(area);
        head.render(h, buf);
        if let Some((lo, hi)) = span {
            spark(theme, &points, lo, hi, s.width).render(s, buf);
        }
    }
}

//! The curves panel: the run's learning curves (reward, muscle force,
//! success rate, modeling error) as bar charts, each with its newest value
//! and a range that holds it; a baseline's curves drawn dim behind them on
//! the same axes.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::Style;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Widget};

use super::numbers::{num, range};
use super::panel::block;
use crate::tui::app::App;
use crate::tui::theme::Theme;
use crate::tui::trainer::{Baseline, Curves, RunView, SUCCESS_WINDOW};

/// The learning curves.
pub(super) struct CurvesPanel<'a>(pub(super) &'a App);

/// Which curve of [`Curves`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Which {
    Reward,
    Force,
    Success,
    ModelError,
}

impl Which {
    fn of(self, c: &Curves) -> &[f64] {
        match self {
            Which::Reward => &c.reward,
            Which::Force => &c.force,
            Which::Success => &c.success,
            Which::ModelError => &c.model_error,
        }
    }
}

/// A curve's points over the trials they cover.
#[derive(Clone, Copy)]
struct Series<'a> {
    points: &'a [f64],
    /// Trials per point.
    bucket: u64,
    /// Trials the run has done.
    trials: u64,
}

impl Series<'_> {
    /// The mean of the points covering trials `t0..t1` (NaN when none).
    fn mean(&self, t0: u64, t1: u64) -> f64 {
        if t0 >= self.trials {
            return f64::NAN;
        }
        let b = self.bucket.max(1);
        let a = (t0 / b) as usize;
        let z = (t1.div_ceil(b) as usize).max(a + 1).min(self.points.len());
        let (sum, n) = self.points[a.min(z)..z]
            .iter()
            .filter(|v| v.is_finite())
            .fold((0.0, 0usize), |(s, n), v| (s + v, n + 1));
        if n == 0 {
            f64::NAN
        } else {
            sum / n as f64
        }
    }

    /// One value per column of `width` columns spanning `total` trials.
    fn columns(&self, total: u64, width: usize) -> Vec<f64> {
        let total = total.max(1);
        (0..width as u64)
            .map(|c| {
                let t0 = c * total / width as u64;
                let t1 = ((c + 1) * total / width as u64).max(t0 + 1);
                self.mean(t0, t1)
            })
            .collect()
    }
}

impl Widget for CurvesPanel<'_> {
    /// The panel's frame (title, baseline note), then one row per curve,
    /// each over the trials of the run or its baseline, whichever is longer.
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let theme = &app.theme;
        let snapshot = app.snapshot.as_ref();
        let run = snapshot.map(|s| &s.run);
        let baseline = snapshot.and_then(|s| s.baseline.as_deref());
        let longest = baseline.map_or(0, |b| b.trials_done);
        let b = frame(theme, title(run, longest, area.width), baseline);
        let inner = b.inner(area);
        b.render(area, buf);
        let Some(run) = run else {
            return;
        };
        let rows = Layout::vertical([Constraint::Fill(1); 4]).split(inner);
        let total = run.trials_done.max(baseline.map_or(0, |b| b.trials_done));
        for (curve, rect) in curves(run).iter().zip(rows.iter()) {
            let current = Series {
                points: curve.which.of(&run.curves),
                bucket: run.curves.bucket,
                trials: run.trials_done,
            };
            let base = baseline.map(|b| Series {
                points: curve.which.of(&b.curves),
                bucket: b.curves.bucket,
                trials: b.trials_done,
            });
            curve.render(theme, current, base, total, *rect, buf);
        }
    }
}

/// The panel's title: the trials done and, when a drawn column stands for
/// several trials, how many (said shorter when the long form does not fit
/// `width`). A column averages the trials it spans, `total / columns` of
/// the run or its baseline (`longest`: its trials), whichever is longer;
/// never fewer than the curves' bucket, the trials one stored point
/// averages.
fn title(run: Option<&RunView>, longest: u64, width: u16) -> String {
    let Some(r) = run else {
        return " Curves ".to_string();
    };
    let columns = u64::from(width.saturating_sub(2)).max(1);
    let total = r.trials_done.max(longest);
    let per_column = total.div_ceil(columns).max(r.curves.bucket);
    if per_column <= 1 {
        return format!(" Curves: {} trials ", r.trials_done);
    }
    let long = format!(
        " Curves: {} trials, {per_column} per column ",
        r.trials_done
    );
    if long.len() + 2 <= usize::from(width) {
        long
    } else {
        format!(" Curves: {} trials, {per_column}/col ", r.trials_done)
    }
}

/// The panel's block with `title`, and at its bottom how a baseline's
/// curves are drawn and how many trials it has, when there is one.
fn frame<'a>(theme: &Theme, title: String, baseline: Option<&Baseline>) -> Block<'a> {
    let mut b = block(theme, title);
    if let Some(base) = baseline {
        let text = if theme.ascii {
            format!(" ':' baseline {} trials ", base.trials_done)
        } else {
            format!(" dim: baseline {} trials ", base.trials_done)
        };
        b = b.title_bottom(Line::styled(text, theme.dim()));
    }
    b
}

/// The panel's four rows, top to bottom: reward, muscle force, success
/// rate, modeling error, each with the run's newest value.
fn curves(run: &RunView) -> [Curve; 4] {
    let latest = run.latest.as_ref();
    [
        Curve {
            label: ("reward/trial", "reward"),
            which: Which::Reward,
            now: latest.map(|m| m.cumulative_reward),
            percent: false,
            note: None,
            no_points: "",
            by_target: Vec::new(),
        },
        Curve {
            label: ("muscle force N", "force N"),
            which: Which::Force,
            now: latest.map(|m| m.total_muscle_force),
            percent: false,
            note: None,
            no_points: "",
            by_target: Vec::new(),
        },
        Curve {
            label: ("success %", "success %"),
            which: Which::Success,
            now: Some(100.0 * run.success_rate),
            percent: true,
            note: Some(format!(" (last {SUCCESS_WINDOW})")),
            no_points: "",
            by_target: run.target_success.clone(),
        },
        Curve {
            label: ("model error cm", "model err cm"),
            which: Which::ModelError,
            now: latest.and_then(|m| m.modeling_error),
            percent: false,
            note: None,
            no_points: "no internal model",
            by_target: Vec::new(),
        },
    ]
}

/// One row of the panel: a learning curve and how it is shown.
struct Curve {
    /// The name at the left of the row's head, and a shorter one.
    label: (&'static str, &'static str),
    which: Which,
    /// The newest trial's value.
    now: Option<f64>,
    /// A fraction, shown in percent from 0 to 100.
    percent: bool,
    /// Said after the value when the head has room.
    note: Option<String>,
    /// Said instead of the range while the curve has no finite point.
    no_points: &'static str,
    /// Success by target (several targets only), drawn after the head as
    /// one glyph a target ([`target_glyph`]); empty: none.
    by_target: Vec<Option<f64>>,
}

/// The glyph of one target's success rate: a block `▁`..`█` (0 to 100%,
/// in eight steps, rounded),
/// `·` for a target not tried yet; in ASCII the tens digit `0`..`9`, `*`
/// for 100%, `-` for not tried.
pub fn target_glyph(ascii: bool, rate: Option<f64>) -> char {
    const BLOCKS: [char; 8] = ['▁', '▂', '▃', '▄', '▅', '▆', '▇', '█'];
    match rate {
        None if ascii => '-',
        None => '·',
        Some(r) if ascii => {
            if r >= 1.0 {
                '*'
            } else {
                char::from(b'0' + (r.max(0.0) * 10.0).floor().min(9.0) as u8)
            }
        }
        Some(r) => BLOCKS[(r.clamp(0.0, 1.0) * 7.0).round() as usize],
    }
}

/// The range a curve's bars span: its points' (and the baseline's), and
/// the value printed beside it, so the printed range always holds the
/// printed value.
pub fn span(points: &[f64], baseline: &[f64], now: Option<f64>) -> Option<(f64, f64)> {
    let mut all: Vec<f64> = points.iter().chain(baseline).copied().collect();
    range(&all)?;
    all.extend(now);
    range(&all)
}

impl Curve {
    /// A head line (label, value, note, range) over the bars; with no
    /// finite point yet, the label and why instead.
    fn render(
        &self,
        theme: &Theme,
        current: Series,
        base: Option<Series>,
        total: u64,
        area: Rect,
        buf: &mut Buffer,
    ) {
        let span = self.span(current, base);
        let [h, s] = Layout::vertical([Constraint::Length(1), Constraint::Fill(1)]).areas(area);
        let Some((lo, hi)) = span else {
            self.empty_head(theme, usize::from(area.width))
                .render(h, buf);
            return;
        };
        // One row only (80x24 with a baseline): the short label and the
        // value, the bars beside them.
        let s = if area.height < 2 {
            let head = self.one_row_head(theme, usize::from(area.width));
            let w = (head.width() as u16 + 1).min(area.width);
            let [h, s] =
                Layout::horizontal([Constraint::Length(w), Constraint::Fill(1)]).areas(area);
            head.render(h, buf);
            s
        } else {
            self.head(theme, &self.span_text(span), usize::from(area.width))
                .render(h, buf);
            s
        };
        let scale = self.scale();
        let cols = usize::from(s.width);
        let level = |v: f64| -> Option<f64> {
            let v = v * scale;
            v.is_finite().then(|| {
                if hi > lo {
                    ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
                } else {
                    0.125
                }
            })
        };
        if let Some(b) = base {
            let values: Vec<Option<f64>> = b.columns(total, cols).into_iter().map(level).collect();
            bars(buf, s, &values, theme.baseline_bars(), theme.baseline());
        }
        let values: Vec<Option<f64>> = current
            .columns(total, cols)
            .into_iter()
            .map(level)
            .collect();
        bars(buf, s, &values, theme.bars(), theme.chart());
    }

    /// What a point is multiplied by to be shown: 100 for a percent.
    fn scale(&self) -> f64 {
        if self.percent {
            100.0
        } else {
            1.0
        }
    }

    /// The range the bars span, in shown units: 0 to 100 for a percent
    /// (once there is a point), else [`span`] of the run's and baseline's
    /// points and the newest value; `None` while there is no finite point.
    fn span(&self, current: Series, base: Option<Series>) -> Option<(f64, f64)> {
        let scale = self.scale();
        let pts: Vec<f64> = current.points.iter().map(|v| v * scale).collect();
        let base_pts: Vec<f64> = base
            .map(|b| b.points.iter().map(|v| v * scale).collect())
            .unwrap_or_default();
        if self.percent {
            range(&pts).map(|_| (0.0, 100.0))
        } else {
            span(&pts, &base_pts, self.now)
        }
    }

    /// The range as the head shows it, e.g. `[0 .. 100]`; empty for none.
    fn span_text(&self, span: Option<(f64, f64)>) -> String {
        match span {
            Some(_) if self.percent => "[0 .. 100]".to_string(),
            Some((lo, hi)) => format!("[{} .. {}]", num(lo), num(hi)),
            None => String::new(),
        }
    }

    /// The newest value as the head shows it: `-` (or `n/a` for a curve
    /// that may have no points) when there is none.
    fn now_text(&self) -> String {
        self.now.map_or(
            if self.no_points.is_empty() {
                "-"
            } else {
                "n/a"
            }
            .to_string(),
            |v| {
                if self.percent {
                    format!("{v:.0}")
                } else {
                    num(v)
                }
            },
        )
    }

    /// The head of a curve with no point yet, `width` columns wide: the
    /// label (the short one when the long does not fit) and why.
    fn empty_head(&self, theme: &Theme, width: usize) -> Line<'static> {
        let label = if self.label.0.len() + 2 + self.no_points.len() <= width {
            self.label.0
        } else {
            self.label.1
        };
        let label_w = if 15 + 1 + self.no_points.len() <= width {
            15
        } else {
            label.len()
        };
        Line::from(vec![
            Span::styled(format!("{label:<label_w$}"), theme.dim()),
            Span::styled(format!(" {}", self.no_points), theme.dim()),
        ])
    }

    /// The success-by-target glyphs, if the curve has them.
    fn target_glyphs(&self, theme: &Theme) -> Option<String> {
        (!self.by_target.is_empty()).then(|| {
            self.by_target
                .iter()
                .map(|r| target_glyph(theme.ascii, *r))
                .collect()
        })
    }

    /// The head of a curve given one row: the short label and the value,
    /// and the success by target (`tgt` and its glyphs) when that leaves
    /// a few columns of `width` for the curve's bars.
    fn one_row_head(&self, theme: &Theme, width: usize) -> Line<'static> {
        let mut spans = vec![
            Span::styled(self.label.1, theme.dim()),
            Span::styled(format!(" {}", self.now_text()), theme.value()),
        ];
        if let Some(glyphs) = self.target_glyphs(theme) {
            let used = self.label.1.len() + 1 + self.now_text().len();
            if used + 5 + glyphs.chars().count() + 7 <= width {
                spans.push(Span::styled(" tgt ", theme.dim()));
                spans.push(Span::styled(glyphs, theme.chart()));
            }
        }
        Line::from(spans)
    }

    /// The longest head that fits `width`: the full label and note, then
    /// shorter, the value's column narrowed last; the value and its whole
    /// range `span_text` always show, but for the success by target
    /// (several targets), which the range gives way to when both do not
    /// fit (it is always 0 .. 100 for a percent).
    fn head(&self, theme: &Theme, span_text: &str, width: usize) -> Line<'static> {
        let now = self.now_text();
        let note = self.note.as_deref().unwrap_or("");
        let long = format!("{note}  {span_text}");
        let short = format!(" {span_text}");
        // (The value's column holds a space before it.)
        let tight = now.len() + 1;
        let wide = tight.max(7);
        let glyphs = self.target_glyphs(theme);
        let n = glyphs.as_ref().map_or(0, |g| g.chars().count());
        let (l0, l1) = self.label;
        let mut candidates: Vec<(&str, usize, &str, Option<&str>)> = Vec::new();
        if glyphs.is_some() {
            candidates.extend([
                (l0, wide, long.as_str(), Some("  by target ")),
                (l0, wide, short.as_str(), Some("  by target ")),
                (l1, wide, short.as_str(), Some(" by target ")),
                (l1, tight, short.as_str(), Some(" by target ")),
                (l0, wide, "", Some(" by target ")),
                (l1, tight, "", Some(" by target ")),
                (l1, tight, "", Some(" ")),
            ]);
        }
        candidates.extend([
            (l0, wide, long.as_str(), None),
            (l0, wide, short.as_str(), None),
            (l1, wide, short.as_str(), None),
            (l1, tight, short.as_str(), None),
        ]);
        let len =
            |rest: &str, tail: Option<&str>| rest.chars().count() + tail.map_or(0, |t| t.len() + n);
        let (label, now_w, rest, tail) = candidates
            .into_iter()
            .find(|(l, w, r, t)| l.len() + w + len(r, *t) <= width)
            .unwrap_or(("", tight, short.as_str(), None));
        let rest_len = len(rest, tail);
        let label_w = if label.is_empty() {
            0
        } else if 15 + now_w + rest_len <= width {
            15
        } else {
            label.len()
        };
        let mut spans = vec![
            Span::styled(format!("{label:<label_w$}"), theme.dim()),
            Span::styled(format!("{now:>now_w$}"), theme.value()),
            Span::styled(rest.to_string(), theme.dim()),
        ];
        if let (Some(t), Some(g)) = (tail, glyphs) {
            spans.push(Span::styled(t.to_string(), theme.dim()));
            spans.push(Span::styled(g, theme.chart()));
        }
        Line::from(spans)
    }
}

/// Bars of heights `values` (0..1 of `area`'s height; `None`: no bar),
/// one a column from the left, drawn over what is there: a baseline drawn
/// first stays visible above the current run's bars.
fn bars(
    buf: &mut Buffer,
    area: Rect,
    values: &[Option<f64>],
    set: ratatui::symbols::bar::Set,
    style: Style,
) {
    let rows = u32::from(area.height);
    for (i, v) in values.iter().enumerate().take(usize::from(area.width)) {
        let Some(v) = v else { continue };
        // Eighths of a row, at least one so a low value still shows.
        let eighths = ((v * f64::from(rows * 8)).round() as u32).max(1);
        let x = area.x + i as u16;
        for r in 0..rows {
            let filled = eighths.saturating_sub(r * 8).min(8);
            let glyph = match filled {
                0 => break,
                1 => set.one_eighth,
                2 => set.one_quarter,
                3 => set.three_eighths,
                4 => set.half,
                5 => set.five_eighths,
                6 => set.three_quarters,
                7 => set.seven_eighths,
                _ => set.full,
            };
            let y = area.y + area.height - 1 - r as u16;
            buf[(x, y)].set_symbol(glyph).set_style(style);
        }
    }
}

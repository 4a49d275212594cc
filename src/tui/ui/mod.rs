//! Drawing: `impl Widget for &App`. Everything here reads the [`App`] and
//! writes a buffer; nothing here changes state.

use ratatui::buffer::Buffer;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::symbols::{self, Marker};
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Circle, Context, Line as CanvasLine, Points};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Sparkline, Widget, Wrap};

use super::app::{App, Overlay, PickerKind};
use super::keys::{footer, label, KEYS};
use super::knobs::KNOB_IDS;
use super::theme::Theme;
use super::trainer::{Frame, Level, Replay, Scene, SUCCESS_WINDOW};
use crate::sim::MUSCLE_NAMES;

/// The smallest screen the lab draws on.
pub const MIN_WIDTH: u16 = 80;
/// See [`MIN_WIDTH`].
pub const MIN_HEIGHT: u16 = 24;

/// ASCII borders for `--ascii`.
const ASCII_BORDER: symbols::border::Set<'static> = symbols::border::Set {
    top_left: "+",
    top_right: "+",
    bottom_left: "+",
    bottom_right: "+",
    vertical_left: "|",
    vertical_right: "|",
    horizontal_top: "-",
    horizontal_bottom: "-",
};

/// Where the panels go on a screen of a given size.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Areas {
    /// The arm view.
    pub arm: Rect,
    /// The learning curves.
    pub curves: Rect,
    /// The knobs.
    pub knobs: Rect,
    /// The shown trial.
    pub trial: Rect,
    /// The status line.
    pub status: Rect,
    /// The message line.
    pub message: Rect,
    /// The key hints.
    pub footer: Rect,
}

/// The layout of the panels on `area` (at least 80x24), with
/// `message_rows` (1 or 2) for the message line.
pub fn areas(area: Rect, message_rows: u16) -> Areas {
    let bottom_height = if area.height >= 40 { 14 } else { 10 };
    let [main, status, message, footer] = Layout::vertical([
        Constraint::Fill(1),
        Constraint::Length(1),
        Constraint::Length(message_rows.clamp(1, 2)),
        Constraint::Length(1),
    ])
    .areas(area);
    let [top, bottom] =
        Layout::vertical([Constraint::Fill(1), Constraint::Length(bottom_height)]).areas(main);
    let [arm, curves] =
        Layout::horizontal([Constraint::Percentage(45), Constraint::Fill(1)]).areas(top);
    let [knobs, trial] =
        Layout::horizontal([Constraint::Length(36), Constraint::Fill(1)]).areas(bottom);
    Areas {
        arm,
        curves,
        knobs,
        trial,
        status,
        message,
        footer,
    }
}

fn block<'a>(theme: &Theme, title: impl Into<Line<'a>>) -> Block<'a> {
    let b = Block::default()
        .borders(Borders::ALL)
        .border_style(theme.border())
        .title(title.into().style(theme.title()));
    if theme.ascii {
        b.border_set(ASCII_BORDER)
    } else {
        b
    }
}

impl Widget for &App {
    fn render(self, area: Rect, buf: &mut Buffer) {
        if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
            too_small(&self.theme, area, buf);
            return;
        }
        let message_len = self
            .notice
            .as_ref()
            .map_or(0, |m| m.text.chars().count() + 1)
            + if dead_policy(self).is_some() { 60 } else { 0 };
        let a = areas(
            area,
            if message_len > usize::from(area.width) {
                2
            } else {
                1
            },
        );
        ArmView(self).render(a.arm, buf);
        CurvesPanel(self).render(a.curves, buf);
        KnobsPanel(self).render(a.knobs, buf);
        TrialPanel(self).render(a.trial, buf);
        StatusLine(self).render(a.status, buf);
        MessageLine(self).render(a.message, buf);
        Footer(self).render(a.footer, buf);
        match &self.overlay {
            Overlay::None => {}
            Overlay::Help => help(&self.theme, area, buf),
            Overlay::Picker(_) => PickerView(self).render(area, buf),
        }
    }
}

fn too_small(theme: &Theme, area: Rect, buf: &mut Buffer) {
    let lines = vec![
        Line::styled("terminal too small", theme.warn()),
        Line::raw(format!("{}x{} here", area.width, area.height)),
        Line::raw(format!("the lab needs {MIN_WIDTH}x{MIN_HEIGHT}")),
        Line::raw("resize, or press q to quit"),
    ];
    let height = (lines.len() as u16).min(area.height);
    let top = area.y + area.height.saturating_sub(height) / 2;
    Paragraph::new(lines)
        .centered()
        .wrap(Wrap { trim: true })
        .render(Rect::new(area.x, top, area.width, height), buf);
}

/// A rectangle of `width` x `height` centred in `area`.
fn centered(area: Rect, width: u16, height: u16) -> Rect {
    let w = width.min(area.width);
    let h = height.min(area.height);
    Rect::new(
        area.x + (area.width - w) / 2,
        area.y + (area.height - h) / 2,
        w,
        h,
    )
}

fn help(theme: &Theme, area: Rect, buf: &mut Buffer) {
    let width = KEYS
        .iter()
        .map(|b| label(b, theme.ascii).chars().count())
        .max()
        .unwrap_or(0)
        + 1;
    let mut lines: Vec<Line> = KEYS
        .iter()
        .map(|b| {
            Line::from(vec![
                Span::styled(format!(" {:<width$}", label(b, theme.ascii)), theme.key()),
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

struct PickerView<'a>(&'a App);

impl Widget for PickerView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let theme = &app.theme;
        let Overlay::Picker(p) = &app.overlay else {
            return;
        };
        let title = match p.kind {
            PickerKind::Preset => " Pick a preset (Enter: fresh run, Esc: cancel) ",
            PickerKind::Checkpoint => " Open a checkpoint (Enter: open, Esc: cancel) ",
        };
        let rows = (p.items.len() as u16)
            .min(area.height.saturating_sub(6))
            .max(1);
        let width = p
            .items
            .iter()
            .map(|i| i.chars().count() as u16 + 6)
            .chain([title.chars().count() as u16 + 2])
            .max()
            .unwrap_or(40);
        let rect = centered(area, width, rows + 2);
        let first = p.selected.saturating_sub(rows as usize - 1);
        let lines: Vec<Line> = p
            .items
            .iter()
            .enumerate()
            .skip(first)
            .take(rows as usize)
            .map(|(i, item)| {
                if i == p.selected {
                    Line::styled(format!(" > {item} "), theme.selected())
                } else {
                    Line::raw(format!("   {item} "))
                }
            })
            .collect();
        Clear.render(rect, buf);
        Paragraph::new(lines)
            .block(block(theme, title))
            .render(rect, buf);
    }
}

/// The arm view: stick figure, ghost, goal, start and trail.
pub struct ArmView<'a>(pub &'a App);

/// World bounds `(x, y)` showing the working area at equal scale in a
/// `cols` x `rows` cell area (a cell is about twice as tall as wide).
fn world_bounds(scene: &Scene, cols: u16, rows: u16) -> ([f64; 2], [f64; 2]) {
    // The working area, the shoulder, and room for an elbow a little below
    // the shoulder (reaching postures have θ1 down to about -0.2 rad).
    let elbow_room = 0.2 * scene.reach / 2.0;
    let (x0, x1) = (
        scene.area_x.0.min(-0.02) - 0.02,
        scene.area_x.1.max(scene.reach / 2.0) + 0.02,
    );
    let (y0, y1) = (
        scene.area_y.0.min(0.0) - elbow_room - 0.02,
        scene.area_y.1 + 0.02,
    );
    let (w, h) = (f64::from(cols.max(1)), 2.0 * f64::from(rows.max(1)));
    let scale = ((x1 - x0) / w).max((y1 - y0) / h);
    let (cx, cy) = ((x0 + x1) / 2.0, (y0 + y1) / 2.0);
    (
        [cx - scale * w / 2.0, cx + scale * w / 2.0],
        [cy - scale * h / 2.0, cy + scale * h / 2.0],
    )
}

/// Points every `step` along a polyline, leaving gaps (a dotted line).
fn dotted(points: &[[f64; 2]], step: f64) -> Vec<(f64, f64)> {
    let mut out = Vec::new();
    for w in points.windows(2) {
        let (a, b) = (w[0], w[1]);
        let len = ((b[0] - a[0]).powi(2) + (b[1] - a[1]).powi(2)).sqrt();
        let n = (len / step).ceil().max(1.0) as usize;
        for i in (0..=n).step_by(2) {
            let f = i as f64 / n as f64;
            out.push((a[0] + (b[0] - a[0]) * f, a[1] + (b[1] - a[1]) * f));
        }
    }
    out
}

fn line(ctx: &mut Context, a: [f64; 2], b: [f64; 2], color: ratatui::style::Color) {
    ctx.draw(&CanvasLine {
        x1: a[0],
        y1: a[1],
        x2: b[0],
        y2: b[1],
        color,
    });
}

fn replay_state(app: &App) -> Option<(&Replay, usize, &Frame)> {
    let r = app.replay.as_deref()?;
    let i = app.frame_index();
    r.frames.get(i).map(|f| (r, i, f))
}

impl Widget for ArmView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let theme = &app.theme;
        let run = app.snapshot.as_ref().map(|s| &s.run);
        let shown = replay_state(app);
        let title = match shown {
            Some((r, _, f)) => format!(
                " Arm: trial {}{} {:.2}/{:.2} s, {}x ",
                r.trial + 1,
                if r.greedy { " (greedy)" } else { "" },
                f.t,
                r.duration(),
                app.replay_speed
            ),
            None => " Arm ".to_string(),
        };
        let legend = if theme.ascii {
            " #arm :model *trail ogoal +start "
        } else if theme.color {
            " grey dots: model, yellow: trail "
        } else {
            " dotted: model, thin: trail "
        };
        let b = block(theme, title).title_bottom(Line::styled(legend, theme.dim()));
        let inner = b.inner(area);
        b.render(area, buf);
        let Some(run) = run else {
            Line::raw("starting...").render(inner, buf);
            return;
        };
        let scene = run.scene;
        let (xb, yb) = world_bounds(&scene, inner.width, inner.height);
        let ascii = theme.ascii;
        let dot_x = (xb[1] - xb[0]) / (2.0 * f64::from(inner.width.max(1)));
        let dot_y = (yb[1] - yb[0]) / (4.0 * f64::from(inner.height.max(1)));
        let marker = |c: char| {
            if ascii {
                Marker::Custom(c)
            } else {
                Marker::Braille
            }
        };
        let canvas = Canvas::default()
            .x_bounds(xb)
            .y_bounds(yb)
            .marker(marker('.'))
            .paint(|ctx| {
                // Working area S, dotted.
                let (ax, ay) = (scene.area_x, scene.area_y);
                let corners = [
                    [ax.0, ay.0],
                    [ax.1, ay.0],
                    [ax.1, ay.1],
                    [ax.0, ay.1],
                    [ax.0, ay.0],
                ];
                let step = if ascii { dot_x * 2.0 } else { dot_x * 1.5 };
                ctx.draw(&Points {
                    coords: &dotted(&corners, step),
                    color: theme.area(),
                });
                ctx.layer();
                if let Some((r, i, _)) = shown {
                    ctx.marker(marker('*'));
                    for w in r.frames[..=i].windows(2) {
                        line(ctx, w[0].hand, w[1].hand, theme.trail());
                    }
                    ctx.layer();
                }
                ctx.marker(marker('o'));
                ctx.draw(&Circle {
                    x: scene.goal[0],
                    y: scene.goal[1],
                    radius: scene.goal_radius,
                    color: theme.goal(),
                });
                ctx.layer();
                ctx.marker(marker('+'));
                let s = scene.start;
                let d = scene.goal_radius * 0.6;
                line(ctx, [s[0] - d, s[1]], [s[0] + d, s[1]], theme.goal());
                line(ctx, [s[0], s[1] - d], [s[0], s[1] + d], theme.goal());
                ctx.layer();
                if let Some((_, _, f)) = shown {
                    let same = (f.ghost_hand[0] - f.hand[0]).abs() < 1e-6
                        && (f.ghost_hand[1] - f.hand[1]).abs() < 1e-6
                        && (f.ghost_elbow[0] - f.elbow[0]).abs() < 1e-6
                        && (f.ghost_elbow[1] - f.elbow[1]).abs() < 1e-6;
                    ctx.marker(marker(':'));
                    let ghost = if same {
                        Vec::new()
                    } else {
                        dotted(
                            &[[0.0, 0.0], f.ghost_elbow, f.ghost_hand],
                            if ascii { dot_x } else { dot_x * 1.2 },
                        )
                    };
                    ctx.draw(&Points {
                        coords: &ghost,
                        color: theme.ghost(),
                    });
                    ctx.layer();
                    ctx.marker(marker('#'));
                    let offsets: &[[f64; 2]] = if ascii {
                        &[[0.0, 0.0]]
                    } else {
                        &[[0.0, 0.0], [dot_x, 0.0], [0.0, dot_y]]
                    };
                    for o in offsets {
                        let p = |q: [f64; 2]| [q[0] + o[0], q[1] + o[1]];
                        line(ctx, p([0.0, 0.0]), p(f.elbow), theme.arm());
                        line(ctx, p(f.elbow), p(f.hand), theme.arm());
                    }
                    let joint = Style::new().add_modifier(Modifier::BOLD);
                    ctx.print(0.0, 0.0, Span::styled("O", joint));
                    ctx.print(f.elbow[0], f.elbow[1], Span::styled("o", joint));
                    ctx.print(f.hand[0], f.hand[1], Span::styled("@", joint));
                }
            });
        canvas.render(inner, buf);
        if shown.is_none() {
            Paragraph::new("waiting for the first trial...")
                .style(theme.dim())
                .render(Rect::new(inner.x, inner.y, inner.width, 1), buf);
        }
    }
}

/// `values` stretched or averaged to `width` points.
pub fn resample(values: &[f64], width: usize) -> Vec<f64> {
    if values.is_empty() || width == 0 {
        return Vec::new();
    }
    if values.len() <= width {
        return (0..width)
            .map(|i| values[i * values.len() / width])
            .collect();
    }
    (0..width)
        .map(|i| {
            let a = i * values.len() / width;
            let b = ((i + 1) * values.len() / width).max(a + 1);
            let part: Vec<f64> = values[a..b]
                .iter()
                .copied()
                .filter(|v| v.is_finite())
                .collect();
            if part.is_empty() {
                f64::NAN
            } else {
                part.iter().sum::<f64>() / part.len() as f64
            }
        })
        .collect()
}

/// Finite min and max of `values`.
fn range(values: &[f64]) -> Option<(f64, f64)> {
    values
        .iter()
        .copied()
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Short number: 3 significant digits, no exponent for ordinary sizes.
pub fn num(v: f64) -> String {
    if !v.is_finite() {
        return "n/a".to_string();
    }
    let a = v.abs();
    if a >= 100.0 {
        format!("{v:.0}")
    } else if a >= 10.0 {
        format!("{v:.1}")
    } else {
        format!("{v:.2}")
    }
}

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
pub struct CurvesPanel<'a>(pub &'a App);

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

/// The knobs.
pub struct KnobsPanel<'a>(pub &'a App);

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
        let lines: Vec<Line> = KNOB_IDS
            .iter()
            .enumerate()
            .map(|(i, k)| {
                let text = format!(
                    "{} {:<13}{}",
                    if i == app.selected { ">" } else { " " },
                    k.label(),
                    k.value(&knobs, app.replay_speed)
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

/// The shown trial: speed profile and muscle forces.
pub struct TrialPanel<'a>(pub &'a App);

/// Force at the right end of the muscle bars, N (more when a trial needs it).
pub const FORCE_SCALE: f64 = 600.0;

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

/// The status line: preset, seed, trial, trials/s, where `s` saves, the
/// last checkpoint. Preset and seed (also in the knobs title and the save
/// name) and the success rate give way first on a narrow screen.
pub struct StatusLine<'a>(pub &'a App);

impl Widget for StatusLine<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let theme = &app.theme;
        let Some(s) = &app.snapshot else {
            Line::styled(" starting...", theme.dim()).render(area, buf);
            return;
        };
        let run = &s.run;
        let who = vec![
            Span::styled(format!(" {}", run.preset), theme.value()),
            Span::styled(format!(" seed {}", run.seed), theme.dim()),
        ];
        let mut main = vec![
            Span::styled(" trial ", theme.dim()),
            Span::styled(format!("{}", run.trials_done), theme.value()),
            Span::styled(format!("  {:.0} trials/s", s.trials_per_sec), theme.dim()),
        ];
        if let Some(k) = app.knobs {
            if k.speed != super::knobs::Speed::Full {
                main.push(Span::styled(
                    format!(" [{}]", k.speed.label()),
                    theme.warn(),
                ));
            }
        }
        let success = vec![
            Span::styled("  success ", theme.dim()),
            Span::styled(format!("{:.0}%", 100.0 * run.success_rate), theme.value()),
        ];
        let mut save = vec![
            Span::styled("  save: ", theme.dim()),
            Span::styled(s.save_path.clone(), theme.value()),
        ];
        if let Some((path, trial)) = &s.last_checkpoint {
            if *path == s.save_path {
                save.push(Span::styled(format!(" (saved at {trial})"), theme.dim()));
            } else {
                save.push(Span::styled(
                    format!("  last: {path} ({trial})"),
                    theme.dim(),
                ));
            }
        }
        let width = |spans: &[Span]| spans.iter().map(|s| s.width()).sum::<usize>();
        let fit = usize::from(area.width);
        let mut spans: Vec<Span> = Vec::new();
        let all = width(&who) + width(&main) + width(&success) + width(&save);
        if all <= fit {
            spans.extend(who);
            spans.extend(main);
            spans.extend(success);
        } else if width(&main) + width(&success) + width(&save) <= fit {
            spans.extend(main);
            spans.extend(success);
        } else {
            spans.extend(main);
        }
        spans.extend(save);
        Line::from(spans).render(area, buf);
    }
}

/// The latest trial when the policy is dead (every muscle off).
fn dead_policy(app: &App) -> Option<&crate::experiment::TrialMetrics> {
    app.snapshot
        .as_ref()
        .and_then(|s| s.run.latest.as_ref().filter(|_| s.run.dead_policy))
}

/// The newest message, and the dead-policy warning.
pub struct MessageLine<'a>(pub &'a App);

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

/// Key hints from the key table.
pub struct Footer<'a>(pub &'a App);

impl Widget for Footer<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let theme = &self.0.theme;
        let ascii = theme.ascii;
        let items: Vec<(String, &str)> = footer()
            .into_iter()
            .map(|(k, h)| {
                let k = match (ascii, k) {
                    (true, "↑↓") => "up/dn",
                    (true, "←→") => "<-/->",
                    _ => k,
                };
                (k.to_string(), h)
            })
            .collect();
        let width = usize::from(area.width);
        let text_len: usize = items
            .iter()
            .map(|(k, h)| k.chars().count() + h.chars().count() + 1)
            .sum();
        // Two spaces between hints when they all fit, else one; then the
        // last two (help, quit) always show and the rest while they fit.
        let gap = if text_len + 2 * items.len() < width {
            2
        } else {
            1
        };
        let len = |(k, h): &(String, &str)| k.chars().count() + h.chars().count() + 1 + gap;
        let (rest, tail) = items.split_at(items.len().saturating_sub(2));
        let lead = gap - 1;
        // The last hint's trailing gap may fall off the edge.
        let mut used: usize = tail.iter().map(len).sum::<usize>() + lead - gap;
        let mut shown: Vec<&(String, &str)> = Vec::new();
        for item in rest {
            if used + len(item) > width {
                break;
            }
            used += len(item);
            shown.push(item);
        }
        shown.extend(tail.iter());
        let mut spans = vec![Span::raw(" ".repeat(lead))];
        for (k, h) in shown {
            spans.push(Span::styled(k.clone(), theme.key()));
            spans.push(Span::styled(
                format!(" {h}{}", " ".repeat(gap)),
                theme.dim(),
            ));
        }
        Line::from(spans).render(area, buf);
    }
}

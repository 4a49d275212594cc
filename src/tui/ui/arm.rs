//! The arm view: the stick figure of the replayed trial (thick segments,
//! a mark for each of shoulder, elbow and hand), the learner's estimate
//! (the ghost), the goal, the start, the trail, the greedy hand paths of
//! the run and of a baseline, and the force field while it acts, on a
//! braille or ASCII canvas at equal scale, zoomed on the reach.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Context, Line as CanvasLine, Points};
use ratatui::widgets::{Paragraph, Widget};

use super::panel::block;
use super::replay_state;
use crate::sim::ForceField;
use crate::tui::app::App;
use crate::tui::knobs::field_label;
use crate::tui::theme::Theme;
use crate::tui::trainer::{Frame, Replay, Scene};

mod targets;
use targets::paint_targets;

/// The arm view: stick figure, ghost, goal, start, trail, paths, field.
pub(super) struct ArmView<'a>(pub(super) &'a App);

/// The marks of the figure, one glyph each (also in ASCII).
pub mod marks {
    /// The shoulder.
    pub const SHOULDER: &str = "S";
    /// The elbow.
    pub const ELBOW: &str = "E";
    /// The hand.
    pub const HAND: &str = "@";
    /// The goal circle, in ASCII (with several targets: the target of the
    /// trial shown).
    pub const GOAL: char = 'O';
    /// The other targets' circles, in ASCII.
    pub const OTHER_GOAL: char = 'o';
    /// The start cross, in ASCII.
    pub const START: char = '+';
    /// The force-field arrow, in ASCII.
    pub const FIELD: char = '~';
}

/// Margin around what is drawn, m.
const MARGIN: f64 = 0.03;

/// World bounds `(x, y)` at equal scale in a `cols` x `rows` cell area (a
/// cell is about twice as tall as wide), zoomed on the reach: the
/// shoulder, the start, every target and the `points` drawn (arm, paths),
/// within the working area and a little below the shoulder.
fn world_bounds(scene: &Scene, points: &[[f64; 2]], cols: u16, rows: u16) -> ([f64; 2], [f64; 2]) {
    let mut x = (scene.start[0].min(0.0), scene.start[0].max(0.0));
    let mut y = (scene.start[1].min(0.0), scene.start[1].max(0.0));
    for t in &scene.targets {
        let (c, r) = (t.centre, t.radius);
        x = (x.0.min(c[0] - r), x.1.max(c[0] + r));
        y = (y.0.min(c[1] - r), y.1.max(c[1] + r));
    }
    let elbow_room = 0.1 * scene.reach;
    let (lx, ly) = (
        (
            scene.area_x.0.min(0.0),
            scene.area_x.1.max(scene.reach / 2.0),
        ),
        (scene.area_y.0.min(0.0) - elbow_room, scene.area_y.1),
    );
    for p in points {
        if p[0].is_finite() && p[1].is_finite() {
            x = (x.0.min(p[0].max(lx.0)), x.1.max(p[0].min(lx.1)));
            y = (y.0.min(p[1].max(ly.0)), y.1.max(p[1].min(ly.1)));
        }
    }
    let (x0, x1) = (x.0 - MARGIN, x.1 + MARGIN);
    let (y0, y1) = (y.0 - MARGIN, y.1 + MARGIN);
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

fn line(ctx: &mut Context, a: [f64; 2], b: [f64; 2], color: Color) {
    ctx.draw(&CanvasLine {
        x1: a[0],
        y1: a[1],
        x2: b[0],
        y2: b[1],
        color,
    });
}

/// A polyline, solid.
fn polyline(ctx: &mut Context, points: &[[f64; 2]], color: Color) {
    for w in points.windows(2) {
        line(ctx, w[0], w[1], color);
    }
}

/// A thick segment: the line and copies shifted by `cell` across it.
fn thick(ctx: &mut Context, a: [f64; 2], b: [f64; 2], cell: [f64; 2], color: Color) {
    let (dx, dy) = (
        (b[0] - a[0]) / cell[0].max(1e-12),
        (b[1] - a[1]) / cell[1].max(1e-12),
    );
    let across = if dx.abs() >= dy.abs() {
        [0.0, cell[1]]
    } else {
        [cell[0], 0.0]
    };
    for k in [-1.0, 0.0, 1.0] {
        let o = [across[0] * k, across[1] * k];
        line(
            ctx,
            [a[0] + o[0], a[1] + o[1]],
            [b[0] + o[0], b[1] + o[1]],
            color,
        );
    }
}

/// The force of `field` on the hand of frame `i` (its velocity from the
/// neighbouring frames), N.
fn field_force(field: ForceField, frames: &[Frame], i: usize, dt: f64) -> Option<[f64; 2]> {
    let m = field.matrix()?;
    let (a, b) = (
        i.saturating_sub(1),
        (i + 1).min(frames.len().checked_sub(1)?),
    );
    if b <= a {
        return None;
    }
    let span = (b - a) as f64 * dt;
    let v = nalgebra::Vector2::new(
        (frames[b].hand[0] - frames[a].hand[0]) / span,
        (frames[b].hand[1] - frames[a].hand[1]) / span,
    );
    let f = m * v;
    Some([f[0], f[1]])
}

/// A greedy or baseline hand path, m, if there is one.
type HandPath<'a> = Option<&'a [[f64; 2]]>;

/// The replayed trial shown now: the replay, the frame's index, the frame.
type Shown<'a> = Option<(&'a Replay, usize, &'a Frame)>;

/// The panel's title: the trial shown and where the replay is in it.
fn title(app: &App, shown: Shown<'_>) -> String {
    match shown {
        Some((r, _, f)) => format!(
            " Arm: trial {}{} {:.2}/{:.2} s, {}x ",
            r.trial + 1,
            if r.greedy { " (greedy)" } else { "" },
            f.t,
            r.duration(),
            app.replay_speed
        ),
        None => " Arm ".to_string(),
    }
}

/// The legend under the view, as many of its items as fit in `width`
/// cells: the marks first, then the paths drawn, then the rest (in ASCII,
/// `O/o targets` for several).
fn legend(
    theme: &Theme,
    paths: (bool, bool),
    field_shown: bool,
    targets: usize,
    width: u16,
) -> String {
    let ascii = theme.ascii;
    let (greedy, baseline) = paths;
    let mut legend: Vec<&str> = vec!["S E @ shoulder elbow hand"];
    if greedy {
        legend.push(if ascii { "= greedy" } else { "cyan: greedy" });
    }
    if baseline {
        legend.push(if ascii {
            "% baseline"
        } else if theme.color {
            "magenta: baseline"
        } else {
            "dotted: baseline"
        });
    }
    if field_shown && ascii {
        legend.push("~ field");
    }
    legend.extend(if ascii && targets > 1 {
        ["O/o targets", "+ start", ": model", "* trail"].as_slice()
    } else if ascii {
        ["O goal", "+ start", ": model", "* trail"].as_slice()
    } else if theme.color {
        ["grey: model", "yellow: trail"].as_slice()
    } else {
        ["dotted: model", "thin: trail"].as_slice()
    });
    let room = usize::from(width).saturating_sub(4);
    let mut text = String::new();
    for item in legend {
        let next = if text.is_empty() {
            item.to_string()
        } else {
            format!("{text}, {item}")
        };
        if next.chars().count() > room {
            break;
        }
        text = next;
    }
    text
}

/// How the canvas draws: the theme, the size of a cell and of a braille
/// dot in world units.
struct Pen<'a> {
    theme: &'a Theme,
    ascii: bool,
    cell: [f64; 2],
    dot: [f64; 2],
}

impl Pen<'_> {
    /// The marker for glyph `c`: the glyph itself in ASCII, braille else.
    fn marker(&self, c: char) -> Marker {
        if self.ascii {
            Marker::Custom(c)
        } else {
            Marker::Braille
        }
    }
}

/// What stays still in a replay: the working area, the greedy and
/// baseline paths, the trail of the trial shown so far, the goal and the
/// start, each on a layer of its own.
fn paint_scene(
    ctx: &mut Context,
    pen: &Pen,
    scene: &Scene,
    paths: (HandPath<'_>, HandPath<'_>),
    shown: Shown<'_>,
) {
    let (theme, ascii, cell, dot) = (pen.theme, pen.ascii, pen.cell, pen.dot);
    let (greedy_path, baseline_path) = paths;
    // Working area S, dotted.
    let (ax, ay) = (scene.area_x, scene.area_y);
    let corners = [
        [ax.0, ay.0],
        [ax.1, ay.0],
        [ax.1, ay.1],
        [ax.0, ay.1],
        [ax.0, ay.0],
    ];
    let step = if ascii { cell[0] } else { dot[0] * 1.5 };
    ctx.draw(&Points {
        coords: &dotted(&corners, step),
        color: theme.area(),
    });
    ctx.layer();
    if let Some(path) = baseline_path {
        ctx.marker(pen.marker('%'));
        let step = if ascii { cell[0] / 2.0 } else { dot[0] };
        ctx.draw(&Points {
            coords: &dotted(path, step),
            color: theme.baseline_path(),
        });
        ctx.layer();
    }
    if let Some(path) = greedy_path {
        ctx.marker(pen.marker('='));
        polyline(ctx, path, theme.greedy_path());
        ctx.layer();
    }
    if let Some((r, i, _)) = shown {
        ctx.marker(pen.marker('*'));
        let trail: Vec<[f64; 2]> = r.frames[..=i].iter().map(|f| f.hand).collect();
        polyline(ctx, &trail, theme.trail());
        ctx.layer();
    }
    paint_targets(ctx, pen, scene, shown.map(|(r, _, _)| shown_target(r)));
    ctx.marker(pen.marker(marks::START));
    let s = scene.start;
    let d = scene.mark_radius() * 0.6;
    line(ctx, [s[0] - d, s[1]], [s[0] + d, s[1]], theme.goal());
    line(ctx, [s[0], s[1] - d], [s[0], s[1] + d], theme.goal());
    ctx.layer();
}

/// The target a replayed trial reached for, zero-based.
pub(super) fn shown_target(r: &Replay) -> usize {
    r.metrics.target.map_or(0, |t| t as usize)
}

/// The arm of frame `f`: the learner's estimate (the ghost) where it
/// differs, the thick segments, the field's force on the hand, the marks.
fn paint_arm(ctx: &mut Context, pen: &Pen, f: &Frame, field_now: Option<[f64; 2]>) {
    let (theme, ascii, cell, dot) = (pen.theme, pen.ascii, pen.cell, pen.dot);
    let same = (f.ghost_hand[0] - f.hand[0]).abs() < 1e-6
        && (f.ghost_hand[1] - f.hand[1]).abs() < 1e-6
        && (f.ghost_elbow[0] - f.elbow[0]).abs() < 1e-6
        && (f.ghost_elbow[1] - f.elbow[1]).abs() < 1e-6;
    if !same {
        ctx.marker(pen.marker(':'));
        ctx.draw(&Points {
            coords: &dotted(
                &[[0.0, 0.0], f.ghost_elbow, f.ghost_hand],
                if ascii { cell[0] / 2.0 } else { dot[0] * 1.2 },
            ),
            color: theme.ghost(),
        });
        ctx.layer();
    }
    ctx.marker(pen.marker('#'));
    let width = if ascii { [cell[0], cell[1] / 2.0] } else { dot };
    thick(ctx, [0.0, 0.0], f.elbow, width, theme.arm());
    thick(ctx, f.elbow, f.hand, width, theme.arm());
    ctx.layer();
    if let Some(force) = field_now {
        paint_force(ctx, pen, f.hand, force);
    }
    let joint = Style::new().add_modifier(Modifier::BOLD);
    ctx.print(0.0, 0.0, Span::styled(marks::SHOULDER, joint));
    ctx.print(f.elbow[0], f.elbow[1], Span::styled(marks::ELBOW, joint));
    ctx.print(f.hand[0], f.hand[1], Span::styled(marks::HAND, joint));
}

/// The field's force `force` (N) on the hand at `hand`: 1 cm per newton,
/// an arrow head of two short strokes (nothing for a force under 0.01 N).
fn paint_force(ctx: &mut Context, pen: &Pen, hand: [f64; 2], force: [f64; 2]) {
    let theme = pen.theme;
    let (fx, fy) = (force[0] * 0.01, force[1] * 0.01);
    let len = (fx * fx + fy * fy).sqrt();
    if len > 1e-4 {
        ctx.marker(pen.marker(marks::FIELD));
        let tip = [hand[0] + fx, hand[1] + fy];
        line(ctx, hand, tip, theme.field());
        let (ux, uy) = (fx / len, fy / len);
        let h = (0.3 * len).min(0.02);
        for side in [-1.0, 1.0] {
            let back = [
                tip[0] - h * (ux - side * 0.6 * uy),
                tip[1] - h * (uy + side * 0.6 * ux),
            ];
            line(ctx, tip, back, theme.field());
        }
        ctx.layer();
    }
}

/// The field's mark, top right of `inner`: what acts in the trial shown.
fn render_field_mark(app: &App, scene: &Scene, shown: Shown<'_>, inner: Rect, buf: &mut Buffer) {
    let field_text = match shown {
        Some((r, _, _)) if r.metrics.catch_trial => Some("catch trial: field off".to_string()),
        Some((r, _, _)) if r.metrics.field_on => {
            Some(format!("field: {}", field_label(scene.field)))
        }
        _ => None,
    };
    if let Some(t) = field_text {
        let w = (t.chars().count() as u16).min(inner.width);
        Paragraph::new(t)
            .style(app.theme.warn())
            .render(Rect::new(inner.x + inner.width - w, inner.y, w, 1), buf);
    }
}

impl Widget for ArmView<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let app = self.0;
        let theme = &app.theme;
        let snapshot = app.snapshot.as_ref();
        let run = snapshot.map(|s| &s.run);
        let baseline_path = snapshot
            .and_then(|s| s.baseline.as_deref())
            .map(|b| b.path.as_slice());
        let greedy_path = snapshot
            .and_then(|s| s.greedy_path.as_deref())
            .map(Vec::as_slice);
        let shown = replay_state(app);
        let field_now = run.zip(shown).and_then(|(run, (r, i, _))| {
            r.metrics
                .field_on
                .then(|| field_force(run.scene.field, &r.frames, i, r.dt))
                .flatten()
        });
        let paths = (greedy_path.is_some(), baseline_path.is_some());
        let targets = run.map_or(1, |r| r.scene.targets.len());
        let text = legend(theme, paths, field_now.is_some(), targets, area.width);
        let b = block(theme, title(app, shown))
            .title_bottom(Line::styled(format!(" {text} "), theme.dim()));
        let inner = b.inner(area);
        b.render(area, buf);
        let Some(run) = run else {
            Line::raw("starting...").render(inner, buf);
            return;
        };
        let scene = &run.scene;
        let mut extent: Vec<[f64; 2]> = Vec::new();
        if let Some((r, _, _)) = shown {
            extent.extend(r.frames.iter().flat_map(|f| [f.elbow, f.hand]));
        }
        extent.extend(baseline_path.unwrap_or_default());
        extent.extend(greedy_path.unwrap_or_default());
        let (xb, yb) = world_bounds(scene, &extent, inner.width, inner.height);
        let cell = [
            (xb[1] - xb[0]) / f64::from(inner.width.max(1)),
            (yb[1] - yb[0]) / f64::from(inner.height.max(1)),
        ];
        let pen = Pen {
            theme,
            ascii: theme.ascii,
            cell,
            dot: [cell[0] / 2.0, cell[1] / 4.0],
        };
        let canvas = Canvas::default()
            .x_bounds(xb)
            .y_bounds(yb)
            .marker(pen.marker('.'))
            .paint(|ctx| {
                paint_scene(ctx, &pen, scene, (greedy_path, baseline_path), shown);
                if let Some((_, _, f)) = shown {
                    paint_arm(ctx, &pen, f, field_now);
                }
            });
        canvas.render(inner, buf);
        if shown.is_none() {
            Paragraph::new("waiting for the first trial...")
                .style(theme.dim())
                .render(Rect::new(inner.x, inner.y, inner.width, 1), buf);
        }
        render_field_mark(app, scene, shown, inner, buf);
    }
}

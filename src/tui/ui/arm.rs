//! The arm view: the stick figure of the replayed trial, the learner's
//! estimate (the ghost), the goal, the start, the trail and the working
//! area, on a braille or ASCII canvas at equal scale.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::text::{Line, Span};
use ratatui::widgets::canvas::{Canvas, Circle, Context, Line as CanvasLine, Points};
use ratatui::widgets::{Paragraph, Widget};

use super::panel::block;
use super::replay_state;
use crate::tui::app::App;
use crate::tui::trainer::Scene;

/// The arm view: stick figure, ghost, goal, start and trail.
pub(super) struct ArmView<'a>(pub(super) &'a App);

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

fn line(ctx: &mut Context, a: [f64; 2], b: [f64; 2], color: Color) {
    ctx.draw(&CanvasLine {
        x1: a[0],
        y1: a[1],
        x2: b[0],
        y2: b[1],
        color,
    });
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

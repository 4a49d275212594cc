//! The arm view's targets: the goal circle of a single reach, or every
//! target of a task of several, numbered, the shown trial's highlighted.

use ratatui::style::{Color, Modifier, Style};
use ratatui::text::Span;
use ratatui::widgets::canvas::{Circle, Context};

use super::{marks, Pen};
use crate::tui::trainer::{Scene, TargetCircle};

/// Target `t`'s circle scaled by `scale`, in `color`.
fn circle(ctx: &mut Context, t: &TargetCircle, scale: f64, color: Color) {
    ctx.draw(&Circle {
        x: t.centre[0],
        y: t.centre[1],
        radius: scale * t.radius,
        color,
    });
}

/// The target circles: one goal in the goal colour (a single reach, as the
/// paper's); with several, the target of the trial shown (`current`) in
/// the goal colour with a ring inside, the others dimmer (`O` and `o` in
/// ASCII), each numbered 1..n just outside its circle, away from the start.
pub(super) fn paint_targets(ctx: &mut Context, pen: &Pen, scene: &Scene, current: Option<usize>) {
    let theme = pen.theme;
    if let [t] = scene.targets.as_slice() {
        ctx.marker(pen.marker(marks::GOAL));
        circle(ctx, t, 1.0, theme.goal());
        ctx.layer();
        return;
    }
    let others: Vec<_> = scene
        .targets
        .iter()
        .enumerate()
        .filter(|(k, _)| Some(*k) != current)
        .collect();
    if !others.is_empty() {
        ctx.marker(pen.marker(marks::OTHER_GOAL));
        for (_, t) in &others {
            circle(ctx, t, 1.0, theme.other_goal());
        }
        ctx.layer();
    }
    if let Some(t) = current.and_then(|k| scene.targets.get(k)) {
        ctx.marker(pen.marker(marks::GOAL));
        // A ring inside in braille (in ASCII its `O`s say it).
        let rings: &[f64] = if pen.ascii { &[1.0] } else { &[1.0, 0.5] };
        for f in rings {
            circle(ctx, t, *f, theme.goal());
        }
        ctx.layer();
    }
    for (k, t) in scene.targets.iter().enumerate() {
        let [x, y] = label_place(scene.start, t, pen.cell);
        let style = if Some(k) == current {
            Style::new().fg(theme.goal()).add_modifier(Modifier::BOLD)
        } else {
            theme.dim()
        };
        ctx.print(x, y, Span::styled(format!("{}", k + 1), style));
    }
}

/// Where target `t`'s number goes: just outside its circle on the side
/// away from `start` (to the right of a target at the start), a cell of
/// `cell` (world units) clear of it.
fn label_place(start: [f64; 2], t: &TargetCircle, cell: [f64; 2]) -> [f64; 2] {
    let (dx, dy) = (t.centre[0] - start[0], t.centre[1] - start[1]);
    let len = (dx * dx + dy * dy).sqrt();
    let (ux, uy) = if len > 1e-9 {
        (dx / len, dy / len)
    } else {
        (1.0, 0.0)
    };
    [
        t.centre[0] + ux * (t.radius + cell[0]),
        t.centre[1] + uy * (t.radius + 0.5 * cell[1]),
    ]
}

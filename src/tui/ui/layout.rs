//! Where the panels go: the screen cut into [`Areas`] by its size, and
//! centred rectangles for the overlays.

use ratatui::layout::{Constraint, Layout, Rect};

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

/// A rectangle of `width` x `height` centred in `area`.
pub(super) fn centered(area: Rect, width: u16, height: u16) -> Rect {
    let w = width.min(area.width);
    let h = height.min(area.height);
    Rect::new(
        area.x + (area.width - w) / 2,
        area.y + (area.height - h) / 2,
        w,
        h,
    )
}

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
    /// The baseline's line (no rows without a baseline).
    pub baseline: Rect,
}

/// Rows of the knobs panel (every knob, and its frame).
pub const KNOBS_HEIGHT: u16 = crate::tui::knobs::PANEL_KNOBS.len() as u16 + 2;
/// Rows of the trial panel on a short screen: the speed line, the profile
/// and the six muscles in three rows of two.
pub const TRIAL_HEIGHT_COMPACT: u16 = 7;
/// Rows of the curves panel at most: four curves of a head line and six
/// rows of bars each (taller bars say no more).
const CURVES_HEIGHT_MAX: u16 = 4 * 7 + 2;

/// The layout of the panels on `area` (at least 80x24), with
/// `message_rows` (1 or 2) for the message line.
///
/// The arm view is the largest panel: the left column, over the shown
/// trial on a short screen, the whole height on a tall one. The right
/// column holds the learning curves (their bars at most six rows high) and
/// the knobs, and on a tall screen the shown trial below them.
pub fn areas(area: Rect, message_rows: u16) -> Areas {
    areas_with(area, message_rows, false)
}

/// [`areas`], with a row for the baseline's line when `baseline`.
pub fn areas_with(area: Rect, message_rows: u16, baseline: bool) -> Areas {
    let [main, baseline_row, status, message, footer] = Layout::vertical([
        Constraint::Fill(1),
        Constraint::Length(u16::from(baseline)),
        Constraint::Length(1),
        Constraint::Length(message_rows.clamp(1, 2)),
        Constraint::Length(1),
    ])
    .areas(area);
    let right_width = if area.width < 100 {
        34
    } else {
        (area.width * 35 / 100).clamp(44, 72)
    };
    let [left, right] =
        Layout::horizontal([Constraint::Fill(1), Constraint::Length(right_width)]).areas(main);
    let tall = main.height >= 36;
    let (arm, curves, knobs, trial) = if tall {
        let curves_height = CURVES_HEIGHT_MAX.min(main.height.saturating_sub(KNOBS_HEIGHT + 10));
        let [curves, knobs, trial] = Layout::vertical([
            Constraint::Length(curves_height),
            Constraint::Length(KNOBS_HEIGHT),
            Constraint::Fill(1),
        ])
        .areas(right);
        (left, curves, knobs, trial)
    } else {
        let [arm, trial] = Layout::vertical([
            Constraint::Fill(1),
            Constraint::Length(TRIAL_HEIGHT_COMPACT),
        ])
        .areas(left);
        let [curves, knobs] =
            Layout::vertical([Constraint::Fill(1), Constraint::Length(KNOBS_HEIGHT)]).areas(right);
        (arm, curves, knobs, trial)
    };
    Areas {
        arm,
        curves,
        knobs,
        trial,
        status,
        message,
        footer,
        baseline: baseline_row,
    }
}

/// A rectangle of `width` x `height` centred in `area`.
pub(crate) fn centered(area: Rect, width: u16, height: u16) -> Rect {
    let w = width.min(area.width);
    let h = height.min(area.height);
    Rect::new(
        area.x + (area.width - w) / 2,
        area.y + (area.height - h) / 2,
        w,
        h,
    )
}

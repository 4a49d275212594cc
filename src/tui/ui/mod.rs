//! Drawing: `impl Widget for &App`. Everything here reads the [`App`] and
//! writes a buffer; nothing here changes state. The screen is five panels
//! ([`layout`]), each a widget of its own module, and an overlay (the help
//! or a picker) over them; below 80x24 a notice instead.

mod arm;
mod baseline;
mod curves;
pub(crate) mod footer;
pub(crate) mod help;
mod knobs;
pub(crate) mod layout;
mod message;
mod numbers;
pub(crate) mod panel;
mod picker;
mod status;
mod trial;

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Widget, Wrap};

use super::app::{App, Overlay};
use super::keys::{Action, KEYS};
use super::theme::Theme;
use super::trainer::{Frame, Replay};
use arm::ArmView;
use baseline::BaselineLine;
use curves::CurvesPanel;
use footer::Footer;
use help::HelpView;
use knobs::KnobsPanel;
use message::{message_width, MessageLine};
use picker::PickerView;
use status::StatusLine;
use trial::TrialPanel;

pub use arm::marks;
pub use curves::{span, target_glyph};
pub use layout::{areas, areas_with, Areas};

/// The smallest screen the lab draws on.
pub const MIN_WIDTH: u16 = 80;
/// See [`MIN_WIDTH`].
pub const MIN_HEIGHT: u16 = 24;

impl Widget for &App {
    fn render(self, area: Rect, buf: &mut Buffer) {
        if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
            too_small(&self.theme, "the lab", area, buf);
            return;
        }
        let has_baseline = self.snapshot.as_ref().is_some_and(|s| s.baseline.is_some());
        let a = areas_with(
            area,
            if message_width(self) > usize::from(area.width) {
                2
            } else {
                1
            },
            has_baseline,
        );
        ArmView(self).render(a.arm, buf);
        CurvesPanel(self).render(a.curves, buf);
        KnobsPanel(self).render(a.knobs, buf);
        TrialPanel(self).render(a.trial, buf);
        BaselineLine(self).render(a.baseline, buf);
        StatusLine(self).render(a.status, buf);
        MessageLine(self).render(a.message, buf);
        // `t` picks among several targets: no hint for a single reach.
        let targets = self
            .snapshot
            .as_ref()
            .map_or(1, |s| s.run.scene.targets.len());
        Footer {
            theme: &self.theme,
            keys: KEYS,
            hide: if targets > 1 { &[] } else { &[Action::Target] },
        }
        .render(a.footer, buf);
        match &self.overlay {
            Overlay::None => {}
            Overlay::Help => HelpView {
                theme: &self.theme,
                keys: KEYS,
                note: "Knob changes apply at the next trial and are recorded in the checkpoint.",
            }
            .render(area, buf),
            Overlay::Picker(_) => PickerView(self).render(area, buf),
        }
    }
}

/// The notice drawn instead of `what` (`the lab`, `the monitor`) on a
/// screen smaller than [`MIN_WIDTH`]x[`MIN_HEIGHT`].
pub(crate) fn too_small(theme: &Theme, what: &str, area: Rect, buf: &mut Buffer) {
    let lines = vec![
        Line::styled("terminal too small", theme.warn()),
        Line::raw(format!("{}x{} here", area.width, area.height)),
        Line::raw(format!("{what} needs {MIN_WIDTH}x{MIN_HEIGHT}")),
        Line::raw("resize, or press q to quit"),
    ];
    let height = (lines.len() as u16).min(area.height);
    let top = area.y + area.height.saturating_sub(height) / 2;
    Paragraph::new(lines)
        .centered()
        .wrap(Wrap { trim: true })
        .render(Rect::new(area.x, top, area.width, height), buf);
}

/// The replay shown now, the index of the frame shown, and that frame.
fn replay_state(app: &App) -> Option<(&Replay, usize, &Frame)> {
    let r = app.replay.as_deref()?;
    let i = app.frame_index();
    r.frames.get(i).map(|f| (r, i, f))
}

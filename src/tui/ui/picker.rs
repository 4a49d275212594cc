//! The picker overlay: a list of presets or checkpoints to pick from, the
//! highlighted item kept in view.

use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::text::Line;
use ratatui::widgets::{Clear, Paragraph, Widget};

use super::layout::centered;
use super::panel::block;
use crate::tui::app::{App, Overlay, PickerKind};

/// The open picker.
pub(super) struct PickerView<'a>(pub(super) &'a App);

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
            PickerKind::Baseline => " Compare against (Enter: load as baseline, Esc: cancel) ",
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

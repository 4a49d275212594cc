//! The pickers: lists of presets or checkpoints to pick from, and what
//! picking asks the trainer to do.

use std::path::{Path, PathBuf};

use super::{App, Overlay};
use crate::preset::EMBEDDED;
use crate::tui::keys::Action;
use crate::tui::trainer::{Level, Request};

/// A list to pick from.
#[derive(Clone, Debug, PartialEq)]
pub struct Picker {
    /// What is picked.
    pub kind: PickerKind,
    /// The items shown.
    pub items: Vec<String>,
    /// Index of the highlighted item.
    pub selected: usize,
}

/// What a [`Picker`] picks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PickerKind {
    /// An embedded preset (a fresh run).
    Preset,
    /// A checkpoint file.
    Checkpoint,
    /// A checkpoint file to compare against (read only).
    Baseline,
}

impl App {
    /// A key while a picker is open: move, pick, cancel, or open the help.
    pub(super) fn picker_act(&mut self, action: Action) {
        let Overlay::Picker(p) = &mut self.overlay else {
            return;
        };
        let n = p.items.len().max(1);
        match action {
            Action::KnobUp => p.selected = (p.selected + n - 1) % n,
            Action::KnobDown => p.selected = (p.selected + 1) % n,
            Action::Cancel => self.overlay = Overlay::None,
            Action::Confirm => {
                let picked = p.items.get(p.selected).cloned();
                let kind = p.kind;
                self.overlay = Overlay::None;
                if let Some(item) = picked {
                    self.pick(kind, item);
                }
            }
            Action::Help => self.overlay = Overlay::Help,
            _ => {}
        }
    }

    /// Opens the picker of `kind`, the current preset or checkpoint
    /// highlighted.
    pub(super) fn open_picker(&mut self, kind: PickerKind) {
        let items: Vec<String> = match kind {
            PickerKind::Preset => EMBEDDED.iter().map(|(n, _)| n.to_string()).collect(),
            PickerKind::Checkpoint | PickerKind::Baseline => self.checkpoints(),
        };
        if items.is_empty() {
            self.say(
                Level::Warn,
                format!("no *.ckpt files in {}", self.dir.display()),
            );
            return;
        }
        let current = self.snapshot.as_ref().map(|s| match kind {
            PickerKind::Preset => s.run.preset.clone(),
            PickerKind::Checkpoint => s.save_path.clone(),
            PickerKind::Baseline => s
                .baseline
                .as_ref()
                .map_or_else(String::new, |b| b.label.clone()),
        });
        let selected = current
            .and_then(|c| {
                items
                    .iter()
                    .position(|i| *i == c || self.dir.join(i).display().to_string() == c)
            })
            .unwrap_or(0);
        self.overlay = Overlay::Picker(Picker {
            kind,
            items,
            selected,
        });
    }

    /// The `*.ckpt` files of [`App::dir`], newest first.
    fn checkpoints(&self) -> Vec<String> {
        let Ok(entries) = std::fs::read_dir(&self.dir) else {
            return Vec::new();
        };
        let mut files: Vec<(std::time::SystemTime, String)> = entries
            .flatten()
            .filter(|e| e.path().extension().is_some_and(|x| x == "ckpt"))
            .map(|e| {
                let t = e
                    .metadata()
                    .and_then(|m| m.modified())
                    .unwrap_or(std::time::UNIX_EPOCH);
                (t, e.file_name().to_string_lossy().into_owned())
            })
            .collect();
        files.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
        files.into_iter().map(|(_, n)| n).collect()
    }

    /// Asks the trainer for what was picked.
    fn pick(&mut self, kind: PickerKind, item: String) {
        match kind {
            PickerKind::Preset => {
                self.outbox.push(Request::Preset(item.clone()));
                self.say(Level::Info, format!("starting a fresh run of `{item}`..."));
            }
            PickerKind::Checkpoint | PickerKind::Baseline => {
                let path = if self.dir == Path::new(".") {
                    PathBuf::from(&item)
                } else {
                    self.dir.join(&item)
                };
                if kind == PickerKind::Baseline {
                    self.outbox.push(Request::Baseline(path));
                    self.say(Level::Info, format!("loading {item} as the baseline..."));
                } else {
                    self.outbox.push(Request::Open(path));
                    self.say(Level::Info, format!("opening {item}..."));
                }
            }
        }
    }
}

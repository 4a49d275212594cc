//! A run opened from the monitor: its autosaved checkpoint loaded
//! read-only, a greedy trial run in memory (the same trial `sweep run`
//! writes to `greedy.csv` when the run ends), and the lab's own panels
//! drawing it (arm, curves, knobs, trial) from that snapshot. Nothing is
//! written: no trainer thread, no save.

use std::path::Path;

use crate::experiment::checkpoint;
use crate::experiment::history::history_path;
use crate::files::Confined;
use crate::sweep::manifest::{run_files, Layout};
use crate::tui::knobs::{Setting, Speed};
use crate::tui::trainer::{Request, Snapshot, Trainer};

/// The snapshot the lab draws for run `id` of the sweep in `dir`: its
/// checkpoint (at its last autosave while it runs), paused, with a greedy
/// trial to replay. The message says why there is none.
pub fn load(dir: &Path, id: &str) -> Result<Snapshot, String> {
    let root = Confined::new(dir).map_err(|e| e.to_string())?;
    let rel = Layout::run_file(id, run_files::CHECKPOINT);
    // Neither the snapshot nor its history may be a link or a FIFO.
    root.exists(&history_path(&rel))
        .map_err(|e| e.to_string())?;
    if !root.exists(&rel).map_err(|e| e.to_string())? {
        return Err(format!(
            "{id}: no checkpoint yet (the run has not saved its first autosave)"
        ));
    }
    let ckpt = root.real(&rel);
    // A writer on another node may replace the snapshot between our reads
    // of it and of its history: one more try then sees a consistent pair.
    let loaded = checkpoint::load(&ckpt)
        .or_else(|_| checkpoint::load(&ckpt))
        .map_err(|e| e.to_string())?;
    let mut trainer = Trainer::new(
        loaded.run,
        loaded.knob_changes,
        Some(ckpt),
        dir.to_path_buf(),
    );
    trainer.handle(Request::Set {
        setting: Setting::Speed(Speed::Paused),
        seq: 1,
    });
    trainer.handle(Request::Greedy);
    trainer.boundary();
    Ok(trainer.snapshot())
}

//! `musclelab sweep status`: what each run of a sweep is doing, read from
//! its files without writing anything (a lock is only tested).

use std::fs;
use std::io::Read;
use std::path::Path;

use super::manifest::{run_files, Layout, Manifest, RunSpec};
use crate::experiment::history::history_path;
use crate::files::KernelLock;

/// A run's state.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum State {
    Done,
    Running,
    Failed,
    /// Stopped part-way (killed, scancelled, requeued): resumes from its
    /// last autosave when started again.
    Interrupted,
    NotStarted,
}

impl State {
    pub fn name(self) -> &'static str {
        match self {
            State::Done => "done",
            State::Running => "running",
            State::Failed => "failed",
            State::Interrupted => "interrupted",
            State::NotStarted => "not started",
        }
    }
    pub const ALL: [State; 5] = [
        State::Done,
        State::Running,
        State::Failed,
        State::Interrupted,
        State::NotStarted,
    ];
}

/// A run's state and progress.
#[derive(Clone, Debug, PartialEq)]
pub struct RunStatus {
    pub state: State,
    /// Trials saved so far (the autosaved history's rows; all when done).
    pub trials_done: u64,
    /// Who holds the lock (`pid host`), while running.
    pub holder: Option<String>,
    /// The failure's message.
    pub error: Option<String>,
    /// Why the trials saved could not be counted (the history cannot be
    /// read): `trials_done` is then unknown, not a count.
    pub count_error: Option<String>,
}

/// Trials in a history file: its rows after the header, counted through a
/// fixed buffer (memory does not grow with the file, and a row of any
/// length is one row). No file yet is no trials; a file that cannot be
/// read (or is not a regular file) is an error, never a smaller count.
pub fn history_rows(path: &Path) -> Result<u64, String> {
    if fs::symlink_metadata(path).is_err_and(|e| e.kind() == std::io::ErrorKind::NotFound) {
        return Ok(0);
    }
    let mut file =
        crate::files::open_regular(path, u64::MAX, "history").map_err(|e| e.to_string())?;
    let mut buf = vec![0u8; 64 << 10];
    let mut lines = 0u64;
    loop {
        match file.read(&mut buf) {
            Ok(0) => return Ok(lines.saturating_sub(1)),
            Ok(n) => lines += buf[..n].iter().filter(|&&c| c == b'\n').count() as u64,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => return Err(format!("{}: cannot read the history: {e}", path.display())),
        }
    }
}

/// The state of one run.
pub fn of(dir: &Path, run: &RunSpec) -> RunStatus {
    of_with(dir, run, history_rows)
}

/// The state of one run, its trials counted by `trials_saved` from its
/// history file (a watcher that keeps what it read counts without
/// re-reading); not called for a done run.
pub fn of_with(
    dir: &Path,
    run: &RunSpec,
    trials_saved: impl FnOnce(&Path) -> Result<u64, String>,
) -> RunStatus {
    let layout = Layout::new(dir);
    let run_dir = layout.run_dir(&run.id);
    let lock = layout.lock(&run.id);
    let ckpt = run_dir.join(run_files::CHECKPOINT);
    if run_dir.join(run_files::DONE).exists() {
        return RunStatus {
            state: State::Done,
            trials_done: run.trials,
            holder: None,
            error: None,
            count_error: None,
        };
    }
    let (trials_done, count_error) = match trials_saved(&history_path(&ckpt)) {
        Ok(n) => (n.min(run.trials), None),
        Err(e) => (0, Some(e)),
    };
    if KernelLock::is_held(&lock) {
        return RunStatus {
            state: State::Running,
            trials_done,
            holder: KernelLock::holder(&lock),
            error: None,
            count_error,
        };
    }
    if let Ok(e) = fs::read_to_string(run_dir.join(run_files::FAILED)) {
        return RunStatus {
            state: State::Failed,
            trials_done,
            holder: None,
            error: Some(e.trim().to_string()),
            count_error,
        };
    }
    let state = if ckpt.exists() {
        State::Interrupted
    } else {
        State::NotStarted
    };
    RunStatus {
        state,
        trials_done,
        holder: None,
        error: None,
        count_error,
    }
}

/// Every run's state, in manifest order.
pub fn all(dir: &Path, manifest: &Manifest) -> Vec<RunStatus> {
    manifest.runs.iter().map(|r| of(dir, r)).collect()
}

/// Counts of each state.
pub fn counts(states: &[RunStatus]) -> [usize; 5] {
    let mut c = [0; 5];
    for s in states {
        c[State::ALL
            .iter()
            .position(|x| *x == s.state)
            .expect("a state")] += 1;
    }
    c
}

/// The status as one JSON object: totals, per condition, per run.
pub fn json(manifest: &Manifest, states: &[RunStatus]) -> serde_json::Value {
    let count_obj = |c: [usize; 5]| {
        let mut m = serde_json::Map::new();
        for (s, n) in State::ALL.iter().zip(c) {
            m.insert(s.name().replace(' ', "_"), n.into());
        }
        serde_json::Value::Object(m)
    };
    let conditions: Vec<serde_json::Value> = manifest
        .conditions
        .iter()
        .enumerate()
        .map(|(i, c)| {
            let mine: Vec<RunStatus> = manifest.runs.iter().zip(states).filter(|(r, _)| r.condition == i).map(|(_, s)| s.clone()).collect();
            serde_json::json!({"condition": c.name, "runs": mine.len(), "states": count_obj(counts(&mine))})
        })
        .collect();
    let runs: Vec<serde_json::Value> = manifest
        .runs
        .iter()
        .zip(states)
        .map(|(r, s)| {
            serde_json::json!({
                "id": r.id, "condition": manifest.conditions[r.condition].name, "seed": r.seed,
                "state": s.state.name(),
                "trials_done": if s.count_error.is_some() { serde_json::Value::Null } else { s.trials_done.into() },
                "trials": r.trials, "holder": s.holder, "error": s.error, "count_error": s.count_error,
            })
        })
        .collect();
    serde_json::json!({"runs_total": manifest.runs.len(), "states": count_obj(counts(states)), "conditions": conditions, "runs": runs})
}

/// The status as a table for people.
pub fn table(manifest: &Manifest, states: &[RunStatus]) -> String {
    use std::fmt::Write;
    let mut out = String::new();
    let c = counts(states);
    let _ = writeln!(
        out,
        "{} runs: {} done, {} running, {} failed, {} interrupted, {} not started",
        states.len(),
        c[0],
        c[1],
        c[2],
        c[3],
        c[4]
    );
    let width = manifest
        .conditions
        .iter()
        .map(|c| c.name.len())
        .max()
        .unwrap_or(9)
        .max(9);
    let _ = writeln!(
        out,
        "{:<width$}  {:>4} {:>7} {:>6} {:>11} {:>11}  trials",
        "condition", "done", "running", "failed", "interrupted", "not started"
    );
    for (i, cond) in manifest.conditions.iter().enumerate() {
        let mine: Vec<&RunStatus> = manifest
            .runs
            .iter()
            .zip(states)
            .filter(|(r, _)| r.condition == i)
            .map(|(_, s)| s)
            .collect();
        let owned: Vec<RunStatus> = mine.iter().map(|s| (*s).clone()).collect();
        let k = counts(&owned);
        let done: u64 = mine.iter().map(|s| s.trials_done).sum();
        let unknown = mine.iter().any(|s| s.count_error.is_some());
        let done = if unknown {
            "?".to_string()
        } else {
            done.to_string()
        };
        let total: u64 = manifest
            .runs
            .iter()
            .filter(|r| r.condition == i)
            .map(|r| r.trials)
            .sum();
        let _ = writeln!(
            out,
            "{:<width$}  {:>4} {:>7} {:>6} {:>11} {:>11}  {done}/{total}",
            cond.name, k[0], k[1], k[2], k[3], k[4]
        );
    }
    for (r, s) in manifest.runs.iter().zip(states) {
        if let Some(e) = &s.error {
            let _ = writeln!(out, "failed: {}: {e}", r.id);
        }
        if let Some(e) = &s.count_error {
            let _ = writeln!(out, "trials unknown: {}: {e}", r.id);
        }
    }
    out
}

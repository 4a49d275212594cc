//! `musclelab sweep status`: what each run of a sweep is doing, read from
//! its files without writing anything (a lock is only tested).

use std::io::Read;
use std::path::Path;

use super::manifest::{run_files, Layout, Manifest, RunSpec};
use crate::error::Result;
use crate::experiment::history::history_path;
use crate::files::{Confined, KernelLock};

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

impl RunStatus {
    fn failed(trials_done: u64, error: String) -> Self {
        RunStatus {
            state: State::Failed,
            trials_done,
            holder: None,
            error: Some(printable(&error)),
            count_error: None,
        }
    }
}

/// Text read from a sweep directory's files (a failure message, a log
/// line, a lock's holder), safe to show on a terminal: every control
/// character written as an escape (`\u{1b}`), so a forged file cannot send
/// escape sequences.
pub fn printable(text: &str) -> String {
    text.chars()
        .map(|c| {
            if c.is_control() {
                c.escape_unicode().to_string()
            } else {
                c.to_string()
            }
        })
        .collect()
}

/// Trials in a history file: its rows after the header, counted through a
/// fixed buffer (memory does not grow with the file, and a row of any
/// length is one row). No file yet is no trials; a file that cannot be
/// read is an error, never a smaller count.
pub fn history_rows(root: &Confined, rel: &Path) -> std::result::Result<u64, String> {
    let mut file = match root.open_read(rel) {
        Ok(Some(f)) => f,
        Ok(None) => return Ok(0),
        Err(e) => return Err(e.to_string()),
    };
    let mut lines = 0u64;
    let mut buf = vec![0u8; 1 << 16];
    loop {
        match file.read(&mut buf) {
            Ok(0) => return Ok(lines.saturating_sub(1)),
            Ok(n) => lines += buf[..n].iter().filter(|&&c| c == b'\n').count() as u64,
            Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
            Err(e) => {
                return Err(format!(
                    "{}: cannot read the history: {e}",
                    root.shown(rel).display()
                ))
            }
        }
    }
}

/// The failure the run's log tells of last, when its last line is one
/// (a run whose `failed` marker could not be written).
fn failure_in_log(root: &Confined, id: &str) -> Option<String> {
    let rel = Layout::log_rel(id);
    let text = root.read_opt(&rel, 4 << 20, "run log").ok()??;
    let last = text.lines().rev().find(|l| !l.trim().is_empty())?;
    let (_, why) = last.split_once(" failed: ")?;
    Some(format!(
        "{why} (told by {}; its failed marker could not be written)",
        root.shown(&rel).display()
    ))
}

/// The state of one run.
pub fn of(root: &Confined, run: &RunSpec) -> RunStatus {
    of_with(root, run, history_rows)
}

/// The state of one run, its trials counted by `trials_saved` from its
/// history file (`(root, relative path)`; a watcher that keeps what it
/// read counts without re-reading); not called for a done run. Nothing is
/// written, no link is followed and nothing waits: what is not a regular
/// file where a run's file should be makes the run failed, the message
/// naming it.
pub fn of_with(
    root: &Confined,
    run: &RunSpec,
    trials_saved: impl FnOnce(&Confined, &Path) -> std::result::Result<u64, String>,
) -> RunStatus {
    let lock = Layout::lock_rel(&run.id);
    let ckpt = Layout::run_file(&run.id, run_files::CHECKPOINT);
    if let Err(e) = super::run_dir::check_run(root, &run.id) {
        return RunStatus {
            count_error: Some(format!("not counted: {e}")),
            ..RunStatus::failed(0, e.to_string())
        };
    }
    match super::run_dir::done(root, run) {
        Ok(true) => {
            return RunStatus {
                state: State::Done,
                trials_done: run.trials,
                holder: None,
                error: None,
                count_error: None,
            }
        }
        Ok(false) => {}
        Err(e) => return RunStatus::failed(0, e.to_string()),
    }
    let history = history_path(&ckpt);
    if let Err(e) = root.exists(&history) {
        // Not counted: the trials are unknown, not 0.
        return RunStatus {
            count_error: Some(e.to_string()),
            ..RunStatus::failed(0, e.to_string())
        };
    }
    let (trials_done, count_error) = match trials_saved(root, &history) {
        Ok(n) => (n.min(run.trials), None),
        Err(e) => (0, Some(e)),
    };
    let failed_with = |e: String| RunStatus {
        count_error: count_error.clone(),
        ..RunStatus::failed(trials_done, e)
    };
    match root.open_read(&lock) {
        Ok(Some(mut file)) if KernelLock::is_held_file(&file) => {
            let mut text = String::new();
            let _ = (&mut file).take(4096).read_to_string(&mut text);
            let holder = Some(printable(text.trim())).filter(|t| !t.is_empty());
            return RunStatus {
                state: State::Running,
                trials_done,
                holder,
                error: None,
                count_error: count_error.clone(),
            };
        }
        Ok(_) => {}
        Err(e) => return failed_with(e.to_string()),
    }
    let failed = Layout::run_file(&run.id, run_files::FAILED);
    match root.read_opt(&failed, 1 << 20, "failure message") {
        Ok(Some(e)) => return failed_with(e.trim().to_string()),
        Ok(None) => {}
        Err(e) => return failed_with(e.to_string()),
    }
    if let Some(e) = failure_in_log(root, &run.id) {
        return failed_with(e);
    }
    let state = match root.exists(&ckpt) {
        Ok(true) => State::Interrupted,
        Ok(false) => State::NotStarted,
        Err(e) => return failed_with(e.to_string()),
    };
    RunStatus {
        state,
        trials_done,
        holder: None,
        error: None,
        count_error: count_error.clone(),
    }
}

/// Every run's state, in manifest order (exit code 2 when `dir` is not a
/// directory).
pub fn all(dir: &Path, manifest: &Manifest) -> Result<Vec<RunStatus>> {
    let root = Confined::new(dir)?;
    Ok(manifest.runs.iter().map(|r| of(&root, r)).collect())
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
                "reused_from": r.reused_from,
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
    let reused = manifest
        .runs
        .iter()
        .filter(|r| r.reused_from.is_some())
        .count();
    if reused > 0 {
        let _ = writeln!(
            out,
            "{reused} of them reused from other sweeps by `sweep plan --reuse`, not trained here (manifest.json `reused_from`)"
        );
    }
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
        let done = mine
            .iter()
            .fold(0u64, |n, s| n.saturating_add(s.trials_done));
        let unknown = mine.iter().any(|s| s.count_error.is_some());
        let done = if unknown {
            "?".to_string()
        } else {
            done.to_string()
        };
        let total = manifest
            .runs
            .iter()
            .filter(|r| r.condition == i)
            .fold(0u64, |n, r| n.saturating_add(r.trials));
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

//! `musclelab sweep run`: the unfinished runs of a sweep on a pool of
//! threads, each under a kernel lock, resumed from its last autosave, and
//! finished with its outputs and, last, its completion marker. Every file
//! of the sweep directory is read and written through [`Confined`]: no
//! link is followed, nothing that is not a regular file is opened.

use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Instant, SystemTime, UNIX_EPOCH};

use super::manifest::{run_files, Layout, Manifest, RunSpec};
use super::pool;
use super::result;
use super::run_dir;
pub use super::run_dir::check_runs;
use crate::error::{Error, Result};
use crate::experiment::checkpoint;
use crate::experiment::checkpoint_writer::CheckpointWriter;
use crate::experiment::training::{self, Ended, Session, TrainingHooks};
use crate::experiment::{Run, TraceCsv};
use crate::files::{self, Confined, KernelLock};
use crate::preset;

/// What became of one run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Trained (or finished from its autosave) now.
    Finished,
    /// Its completion marker was there already (with its results).
    AlreadyDone,
    /// Another worker holds its lock.
    Busy,
    /// Stopped (SIGTERM, Ctrl-C) after saving its checkpoint.
    Interrupted,
    /// Stopped (SIGTERM, Ctrl-C) before it began: left untouched.
    NotStarted,
    Failed(String),
}

/// The runs of array task `task` when each task takes `per_task` runs in
/// manifest order (`None`: every run).
pub fn select(manifest: &Manifest, task: Option<usize>, per_task: usize) -> Result<Vec<&RunSpec>> {
    let runs = &manifest.runs;
    match task {
        None => Ok(runs.iter().collect()),
        Some(t) => {
            let tasks = runs.len().div_ceil(per_task.max(1));
            if t >= tasks {
                return Err(Error::input(format!(
                    "--task {t}: the sweep has {tasks} tasks of {per_task} run(s) (0..={})",
                    tasks.saturating_sub(1)
                )));
            }
            Ok(runs.iter().skip(t * per_task).take(per_task).collect())
        }
    }
}

/// Relative cost of a run, for handing out the longest first.
fn cost(run: &RunSpec, root: &Confined) -> u64 {
    let preset = Layout::run_file(&run.id, run_files::PRESET);
    let model = root
        .read_opt(&preset, files::PRESET_LIMIT, "preset")
        .is_ok_and(|t| t.is_some_and(|t| t.contains("ForwardModel(")));
    run.trials.saturating_mul(if model { 3 } else { 2 })
}

fn now() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
}

/// Appends a line to the run's log (`logs/<id>.log`: where and when it
/// ran, for people; not a result). Errors are ignored; a log that is not a
/// regular file is never opened for writing.
fn log(root: &Confined, id: &str, line: &str) {
    let text = format!(
        "{} host={} pid={} {line}\n",
        super::report::utc(now()),
        files::host(),
        std::process::id(),
        line = line.replace(['\n', '\r'], " / ")
    );
    let _ = root.append(&Layout::log_rel(id), text.as_bytes());
}

/// The pid of a temp file of an atomic write, `.<name>.tmp-<pid>`.
fn temp_pid(name: &str) -> Option<u32> {
    let (_, pid) = name.strip_prefix('.')?.rsplit_once(".tmp-")?;
    pid.parse().ok()
}

/// Removes what a killed worker can leave in a run directory: temp files
/// of atomic writes and the checkpoint's lock file, each only when the
/// process it names is dead on this host (a live `train` keeps its files;
/// the run then fails naming it), or, for the lock, when it names
/// `previous`: the worker that held the run's kernel lock before this one
/// (on any host: a node that died with the run, then requeued elsewhere;
/// the kernel lock now held says that worker no longer runs it). Only
/// regular files are removed. Called while the run's kernel lock is held,
/// so no `sweep run` writes there.
fn tidy(root: &Confined, id: &str, previous: Option<&str>) {
    let run_dir = Layout::run_rel(id);
    let Ok(entries) = root.entries(&run_dir) else {
        return;
    };
    let lock = format!("{}.lock", run_files::CHECKPOINT);
    for (name, kind) in entries {
        if !kind.is_file() {
            continue;
        }
        let rel = run_dir.join(&name);
        let dead = if name == lock {
            root.read_opt(&rel, 4096, "lock file")
                .ok()
                .flatten()
                .is_some_and(|t| {
                    files::holder_is_dead(&t) || previous.is_some_and(|p| p.trim() == t.trim())
                })
        } else {
            temp_pid(&name).is_some_and(|pid| !files::pid_alive(pid))
        };
        if dead {
            let _ = root.remove(&rel);
        }
    }
}

/// Runs one run to its end (or until `stop`), under its lock.
pub fn run_one(
    root: &Confined,
    manifest: &Manifest,
    spec: &RunSpec,
    stop: &AtomicBool,
    tick: &(dyn Fn(u64) + Sync),
) -> Result<Outcome> {
    if run_dir::done(root, spec).unwrap_or(false) {
        return Ok(Outcome::AlreadyDone);
    }
    if stop.load(Ordering::SeqCst) {
        // Stopped before this run began: leave it untouched.
        return Ok(Outcome::NotStarted);
    }
    run_dir::check_run(root, &spec.id)?;
    let lock_rel = Layout::lock_rel(&spec.id);
    // Who held the run last (`pid host`), before taking it over.
    let previous = root
        .read_opt(&lock_rel, 4096, "lock file")
        .ok()
        .flatten()
        .filter(|t| !t.trim().is_empty());
    let lock_file = root.open_lock(&lock_rel)?;
    let Some(_lock) = KernelLock::try_acquire_file(lock_file, &root.shown(&lock_rel))? else {
        return Ok(Outcome::Busy);
    };
    if stop.load(Ordering::SeqCst) {
        return Ok(Outcome::NotStarted);
    }
    let start = Instant::now();
    let outcome = begin(root, spec, previous.as_deref()).and_then(|o| match o {
        Some(o) => Ok(o),
        None => train(root, manifest, spec, stop, tick),
    });
    let wall = start.elapsed().as_secs_f64();
    match &outcome {
        Ok(Outcome::Finished) => log(root, &spec.id, &format!("finished wall_s={wall:.3}")),
        Ok(Outcome::Interrupted) => log(root, &spec.id, &format!("interrupted wall_s={wall:.3}")),
        Ok(_) => {}
        Err(e) => {
            log(root, &spec.id, &format!("failed: {e}"));
            let failed = Layout::run_file(&spec.id, run_files::FAILED);
            let _ = root.write(&failed, format!("{e}\n"));
        }
    }
    outcome
}

/// What is done under the run's lock before it trains: `Some` when it
/// needs no training (done meanwhile); else a done marker without its
/// results is removed (its preset must be the planned one), the last
/// failure's marker removed, the directory checked again and tidied.
fn begin(root: &Confined, spec: &RunSpec, previous: Option<&str>) -> Result<Option<Outcome>> {
    match run_dir::done(root, spec) {
        Ok(true) => return Ok(Some(Outcome::AlreadyDone)),
        Ok(false) => {}
        Err(e) => {
            Manifest::read_preset(root, spec)?;
            root.remove(&Layout::run_file(&spec.id, run_files::DONE))?;
            log(root, &spec.id, &format!("removed the done marker: {e}"));
        }
    }
    root.remove(&Layout::run_file(&spec.id, run_files::FAILED))?;
    // Written at the end again; while it is a second name of the history,
    // the checkpoint's writer would refuse that history.
    root.remove(&Layout::run_file(&spec.id, run_files::METRICS))?;
    run_dir::check_run(root, &spec.id)?;
    tidy(root, &spec.id, previous);
    Ok(None)
}

/// A sweep run's side of the training loop: a tick every 20 trials of the
/// run, its autosaves (a failure is printed and the run goes on).
struct SweepHooks<'a> {
    id: &'a str,
    writer: &'a mut CheckpointWriter,
    tick: &'a (dyn Fn(u64) + Sync),
}

impl TrainingHooks for SweepHooks<'_> {
    fn trained(&mut self, run: &Run, _done: u64) {
        if run.trials_done.is_multiple_of(20) {
            (self.tick)(20);
        }
    }

    fn autosave(&mut self, run: &Run) {
        if let Err(e) = self.writer.save(run, &[]) {
            eprintln!(
                "musclelab: {}: autosave at trial {} failed: {e}; the run goes on",
                self.id, run.trials_done
            );
        }
    }
}

fn train(
    root: &Confined,
    manifest: &Manifest,
    spec: &RunSpec,
    stop: &AtomicBool,
    tick: &(dyn Fn(u64) + Sync),
) -> Result<Outcome> {
    let file = |name: &str| Layout::run_file(&spec.id, name);
    let preset_rel = file(run_files::PRESET);
    let text = root.read(&preset_rel, files::PRESET_LIMIT, "preset")?;
    let config = preset::parse(&text, &root.shown(&preset_rel).display().to_string())?;
    Manifest::check_preset(root, spec, &text)?;
    let ckpt_rel = file(run_files::CHECKPOINT);
    let ckpt: PathBuf = root.real(&ckpt_rel);
    let (mut run, origin) = if root.exists(&ckpt_rel)? {
        let loaded = checkpoint::load(&ckpt)?;
        if preset::to_ron(&loaded.run.config) != preset::to_ron(&config) {
            return Err(Error::input(format!(
                "{}: holds another run than {}",
                root.shown(&ckpt_rel).display(),
                root.shown(&preset_rel).display()
            )));
        }
        (loaded.run, Some(loaded.origin))
    } else {
        (Run::new(config), None)
    };
    if run.trials_done > spec.trials {
        return Err(Error::input(format!(
            "{}: has {} trials, more than the run's {}",
            root.shown(&ckpt_rel).display(),
            run.trials_done,
            spec.trials
        )));
    }
    log(
        root,
        &spec.id,
        &format!("start at trial {}", run.trials_done),
    );
    let mut writer = CheckpointWriter::open(&ckpt, &run, origin.as_ref(), false)?;
    if origin.is_none() {
        writer.save(&run, &[])?;
    }
    let session = Session {
        trials: spec.trials - run.trials_done,
        autosave: Some(manifest.autosave),
        autosave_from: 0,
    };
    let mut hooks = SweepHooks {
        id: &spec.id,
        writer: &mut writer,
        tick,
    };
    let ended = training::train(&mut run, &session, stop, &mut hooks);
    writer.save(&run, &[])?;
    if ended == Ended::Stopped {
        return Ok(Outcome::Interrupted);
    }
    drop(writer);
    write_results(root, manifest, spec, &mut run)?;
    Ok(Outcome::Finished)
}

/// The outputs of a run trained to its end, its completion marker last:
/// the metrics, a greedy trial's trace and hand path, the curves, the
/// result row.
fn write_results(
    root: &Confined,
    manifest: &Manifest,
    spec: &RunSpec,
    run: &mut Run,
) -> Result<()> {
    let file = |name: &str| Layout::run_file(&spec.id, name);
    let mut trace = Vec::new();
    let greedy = run.greedy_trial(0, Some(&mut trace));
    run_dir::keep_metrics(root, &spec.id, run)?;
    let mut csv = TraceCsv::single();
    csv.push(0, &trace);
    root.write(&file(run_files::GREEDY), csv.as_str())?;
    let mut path = format!("{}\n", result::PATH_HEADER);
    for [t, x, y, v] in result::path_rows(&run.config.plant.arm, &trace) {
        path.push_str(&format!("{t},{x},{y},{v}\n"));
    }
    root.write(&file(run_files::PATH), path)?;
    let curves = file(run_files::CURVES);
    let text = result::curves_csv(&run.history).map_err(|e| {
        Error::failure(format!(
            "{}: cannot read the run's history back: {e}",
            root.shown(&curves).display()
        ))
    })?;
    root.write(&curves, text)?;
    let condition = &manifest.conditions[spec.condition].name;
    let row = format!(
        "{}\n{}\n",
        result::header(),
        result::row(&spec.id, condition, run, &greedy)
    );
    root.write(&file(run_files::RESULT), row)?;
    root.write(&file(run_files::DONE), format!("{}\n", spec.id))
}

/// The outcomes of a batch of runs.
#[derive(Clone, Debug, Default)]
pub struct Tally {
    pub finished: usize,
    pub already_done: usize,
    pub busy: Vec<String>,
    pub interrupted: usize,
    /// Stopped before they began (left untouched).
    pub not_started: usize,
    pub failed: Vec<(String, String)>,
    /// The failed runs whose `failed` marker could not be written (their
    /// message is in their log, `logs/<id>.log`, if anywhere).
    pub unmarked: Vec<String>,
}

/// Runs `runs` on `threads` workers, longest first; `progress` is told of
/// each run that ends. A run that fails (or panics) is marked failed and
/// the others go on.
pub fn run_many(
    dir: &Path,
    manifest: &Manifest,
    runs: &[&RunSpec],
    threads: usize,
    stop: &AtomicBool,
    tick: &(dyn Fn(u64) + Sync),
    progress: &(dyn Fn(&RunSpec, &Outcome) + Sync),
) -> Result<Tally> {
    let root = Confined::new(dir)?;
    let mut order: Vec<&RunSpec> = runs.to_vec();
    order.sort_by_key(|r| std::cmp::Reverse(cost(r, &root)));
    let outcomes = pool::run_all(
        "sweep",
        threads,
        &order,
        |r| r.id.clone(),
        |r| {
            let o = run_one(&root, manifest, r, stop, tick)
                .unwrap_or_else(|e| Outcome::Failed(e.to_string()));
            progress(r, &o);
            Ok(o)
        },
    );
    let mut tally = Tally::default();
    for (r, o) in order.iter().zip(outcomes) {
        match o {
            Ok(Outcome::Finished) => tally.finished += 1,
            Ok(Outcome::AlreadyDone) => tally.already_done += 1,
            Ok(Outcome::Busy) => tally.busy.push(r.id.clone()),
            Ok(Outcome::Interrupted) => tally.interrupted += 1,
            Ok(Outcome::NotStarted) => tally.not_started += 1,
            Ok(Outcome::Failed(e))
            | Err(crate::Error::Failure(e))
            | Err(crate::Error::Input(e)) => {
                if !mark_failed(&root, r, &e) {
                    tally.unmarked.push(r.id.clone());
                }
                tally.failed.push((r.id.clone(), e));
            }
        }
    }
    Ok(tally)
}

/// Marks run `spec` failed with `error` after its worker gave up on it (a
/// failure before its lock was taken, a panic, or a marker its worker
/// could not write), under the run's kernel lock: not when it is done or
/// another worker holds it now (its state is that worker's to say), so a
/// finished run never carries a stale `failed`. Whether the run needs no
/// further marking (`false`: the marker could not be written).
fn mark_failed(root: &Confined, spec: &RunSpec, error: &str) -> bool {
    let failed = Layout::run_file(&spec.id, run_files::FAILED);
    if root.exists(&failed).unwrap_or(false) {
        return true;
    }
    let lock_rel = Layout::lock_rel(&spec.id);
    let Ok(file) = root.open_lock(&lock_rel) else {
        return false;
    };
    match KernelLock::try_acquire_file(file, &root.shown(&lock_rel)) {
        Ok(Some(_held)) => {
            run_dir::done(root, spec).unwrap_or(false)
                || root.write(&failed, format!("{error}\n")).is_ok()
        }
        Ok(None) => true,
        Err(_) => false,
    }
}

#[cfg(test)]
mod tests;

//! `musclelab sweep run`: the unfinished runs of a sweep on a pool of
//! threads, each under a kernel lock, resumed from its last autosave, and
//! finished with its outputs and, last, its completion marker.

use std::fs;
use std::io::Write;
use std::path::Path;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Instant, SystemTime, UNIX_EPOCH};

use super::manifest::{run_files, Layout, Manifest, RunSpec};
use super::pool;
use super::result;
use crate::error::{Error, Result};
use crate::experiment::checkpoint;
use crate::experiment::checkpoint_writer::CheckpointWriter;
use crate::experiment::metrics::write_history_csv;
use crate::experiment::{Run, TraceCsv};
use crate::files::{self, KernelLock};
use crate::preset;
use crate::sim::ArmState;

/// What became of one run.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// Trained (or finished from its autosave) now.
    Finished,
    /// Its completion marker was there already.
    AlreadyDone,
    /// Another worker holds its lock.
    Busy,
    /// Stopped (SIGTERM, Ctrl-C) after saving its checkpoint.
    Interrupted,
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
fn cost(run: &RunSpec, dir: &Path) -> u64 {
    let preset = Layout::new(dir).run_dir(&run.id).join(run_files::PRESET);
    let model = fs::read_to_string(preset).is_ok_and(|t| t.contains("ForwardModel("));
    run.trials * if model { 3 } else { 2 }
}

fn now() -> u64 {
    SystemTime::now()
        .duration_since(UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
}

/// Appends a line to the run's log (`logs/<id>.log`: where and when it
/// ran, for people; not a result). Errors are ignored.
fn log(layout: &Layout, id: &str, line: &str) {
    let path = layout.log(id);
    if let Ok(mut f) = fs::OpenOptions::new().create(true).append(true).open(path) {
        let _ = writeln!(
            f,
            "{} host={} pid={} {line}",
            super::report::utc(now()),
            files::host(),
            std::process::id()
        );
    }
}

/// Removes what a killed worker can leave in a run directory: temp files
/// of atomic writes and the checkpoint's lock file. Only called while the
/// run's kernel lock is held, so nobody else is writing there.
fn tidy(run_dir: &Path) {
    let Ok(entries) = fs::read_dir(run_dir) else {
        return;
    };
    for e in entries.flatten() {
        let name = e.file_name().to_string_lossy().into_owned();
        let temp = name.starts_with('.') && name.contains(".tmp-");
        if temp || name == format!("{}.lock", run_files::CHECKPOINT) {
            let _ = fs::remove_file(e.path());
        }
    }
}

/// Runs one run to its end (or until `stop`), under its lock.
pub fn run_one(
    dir: &Path,
    manifest: &Manifest,
    spec: &RunSpec,
    stop: &AtomicBool,
    tick: &(dyn Fn(u64) + Sync),
) -> Result<Outcome> {
    let layout = Layout::new(dir);
    let run_dir = layout.run_dir(&spec.id);
    if run_dir.join(run_files::DONE).exists() {
        return Ok(Outcome::AlreadyDone);
    }
    if stop.load(Ordering::SeqCst) {
        // Stopped before this run began: leave it untouched.
        return Ok(Outcome::Interrupted);
    }
    let Some(_lock) = KernelLock::try_acquire(&layout.lock(&spec.id))? else {
        return Ok(Outcome::Busy);
    };
    if run_dir.join(run_files::DONE).exists() {
        return Ok(Outcome::AlreadyDone);
    }
    let _ = fs::remove_file(run_dir.join(run_files::FAILED));
    tidy(&run_dir);
    let start = Instant::now();
    let outcome = train(&layout, manifest, spec, stop, tick);
    match &outcome {
        Ok(Outcome::Finished) => log(
            &layout,
            &spec.id,
            &format!("finished wall_s={:.3}", start.elapsed().as_secs_f64()),
        ),
        Ok(Outcome::Interrupted) => log(
            &layout,
            &spec.id,
            &format!("interrupted wall_s={:.3}", start.elapsed().as_secs_f64()),
        ),
        Ok(_) => {}
        Err(e) => {
            log(&layout, &spec.id, &format!("failed: {e}"));
            let _ = files::write_atomically(&run_dir.join(run_files::FAILED), format!("{e}\n"));
        }
    }
    outcome
}

fn train(
    layout: &Layout,
    manifest: &Manifest,
    spec: &RunSpec,
    stop: &AtomicBool,
    tick: &(dyn Fn(u64) + Sync),
) -> Result<Outcome> {
    let run_dir = layout.run_dir(&spec.id);
    let preset_path = run_dir.join(run_files::PRESET);
    let config = preset::load(&preset_path.display().to_string())?;
    let ckpt = run_dir.join(run_files::CHECKPOINT);
    let (mut run, origin) = if ckpt.exists() {
        let loaded = checkpoint::load(&ckpt)?;
        if preset::to_ron(&loaded.run.config) != preset::to_ron(&config) {
            return Err(Error::input(format!(
                "{}: holds another run than {}",
                ckpt.display(),
                preset_path.display()
            )));
        }
        (loaded.run, Some(loaded.origin))
    } else {
        (Run::new(config), None)
    };
    if run.trials_done > spec.trials {
        return Err(Error::input(format!(
            "{}: has {} trials, more than the run's {}",
            ckpt.display(),
            run.trials_done,
            spec.trials
        )));
    }
    log(
        layout,
        &spec.id,
        &format!("start at trial {}", run.trials_done),
    );
    let mut writer = CheckpointWriter::open(&ckpt, &run, origin.as_ref(), false)?;
    if origin.is_none() {
        writer.save(&run, &[])?;
    }
    while run.trials_done < spec.trials {
        if stop.load(Ordering::SeqCst) {
            writer.save(&run, &[])?;
            return Ok(Outcome::Interrupted);
        }
        run.train_trial();
        if run.trials_done % 20 == 0 {
            tick(20);
        }
        if run.trials_done % manifest.autosave == 0 && run.trials_done < spec.trials {
            if let Err(e) = writer.save(&run, &[]) {
                eprintln!(
                    "musclelab: {}: autosave at trial {} failed: {e}; the run goes on",
                    spec.id, run.trials_done
                );
            }
        }
    }
    writer.save(&run, &[])?;
    drop(writer);
    let mut trace = Vec::new();
    let greedy = run.greedy_trial(0, Some(&mut trace));
    let metrics = run_dir.join(run_files::METRICS);
    files::write_atomically_with(&metrics, |w| write_history_csv(&run.history, w))?;
    let mut csv = TraceCsv::single();
    csv.push(0, &trace);
    files::write_atomically(&run_dir.join(run_files::GREEDY), csv.as_str())?;
    let arm = &run.config.plant.arm;
    let mut path = format!("{}\n", result::PATH_HEADER);
    for r in &trace {
        let v = arm.hand_velocity(&ArmState::from_array(r.state)).norm();
        path.push_str(&format!(
            "{},{},{},{}\n",
            r.t,
            100.0 * r.hand[0],
            100.0 * r.hand[1],
            100.0 * v
        ));
    }
    files::write_atomically(&run_dir.join(run_files::PATH), path)?;
    let curves = run_dir.join(run_files::CURVES);
    let text = result::curves_csv(&run.history).map_err(|e| {
        Error::failure(format!(
            "{}: cannot read the run's history back: {e}",
            curves.display()
        ))
    })?;
    files::write_atomically(&curves, text)?;
    let condition = &manifest.conditions[spec.condition].name;
    let row = format!(
        "{}\n{}\n",
        result::header(),
        result::row(&spec.id, condition, &run, &greedy)
    );
    files::write_atomically(&run_dir.join(run_files::RESULT), row)?;
    files::write_atomically(&run_dir.join(run_files::DONE), format!("{}\n", spec.id))?;
    Ok(Outcome::Finished)
}

/// The outcomes of a batch of runs.
#[derive(Clone, Debug, Default)]
pub struct Tally {
    pub finished: usize,
    pub already_done: usize,
    pub busy: Vec<String>,
    pub interrupted: usize,
    pub failed: Vec<(String, String)>,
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
) -> Tally {
    let mut order: Vec<&RunSpec> = runs.to_vec();
    order.sort_by_key(|r| std::cmp::Reverse(cost(r, dir)));
    let outcomes = pool::run_all(
        "sweep",
        threads,
        &order,
        |r| r.id.clone(),
        |r| {
            let o = run_one(dir, manifest, r, stop, tick)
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
            Ok(Outcome::Failed(e))
            | Err(crate::Error::Failure(e))
            | Err(crate::Error::Input(e)) => {
                let run_dir = Layout::new(dir).run_dir(&r.id);
                if !run_dir.join(run_files::FAILED).exists() {
                    let _ =
                        files::write_atomically(&run_dir.join(run_files::FAILED), format!("{e}\n"));
                }
                tally.failed.push((r.id.clone(), e));
            }
        }
    }
    tally
}

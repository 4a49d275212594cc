//! `musclelab train`: headless training with a progress bar.

use std::fs::OpenOptions;
use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::time::Instant;

use clap::Args;
use indicatif::{ProgressBar, ProgressStyle};

use musclelab::experiment::checkpoint::{self, KnobChange};
use musclelab::experiment::checkpoint_writer::CheckpointWriter;
use musclelab::experiment::history::fnv1a;
use musclelab::experiment::history::history_path;
use musclelab::experiment::metrics::{
    first_window, last_window, summary, write_history_csv, CSV_HEADER, WINDOW_TRIALS,
};
use musclelab::experiment::training::{self, Session, TrainingHooks};
use musclelab::experiment::{Journal, Run};
use musclelab::{files, preset, Error, Result};

#[derive(Args, Debug)]
pub struct TrainArgs {
    /// Preset name or path to a .ron file (not with --resume).
    #[arg(long, conflicts_with = "resume", required_unless_present = "resume")]
    preset: Option<String>,
    /// Trials to train (more trials, when resuming).
    #[arg(long, value_parser = super::count(1, 100_000_000), allow_negative_numbers = true)]
    trials: u64,
    /// Master seed (overrides the preset's; not with --resume).
    #[arg(long, conflicts_with = "resume", value_parser = super::count(0, u64::MAX), allow_negative_numbers = true)]
    seed: Option<u64>,
    /// Save a checkpoint here at the end (and on Ctrl-C, and with --autosave).
    #[arg(long, value_name = "CKPT")]
    save: Option<PathBuf>,
    /// Continue the run saved in this checkpoint.
    #[arg(long, value_name = "CKPT")]
    resume: Option<PathBuf>,
    /// Write the run's per-trial metrics (all trials so far) to this CSV.
    #[arg(long, value_name = "CSV")]
    metrics: Option<PathBuf>,
    /// Save the checkpoint (and the metrics) every K trials.
    #[arg(long, value_name = "K", requires = "save", value_parser = super::count(1, u64::MAX), allow_negative_numbers = true)]
    autosave: Option<u64>,
    /// Print the summary as one JSON object.
    #[arg(long)]
    json: bool,
    /// Overwrite a --save checkpoint that holds another run.
    #[arg(long)]
    force: bool,
}

/// The `--metrics` CSV, kept equal to the run's history as a CSV (the
/// header, a row per trial) by appending the rows since the last write,
/// synced: a write costs the trials since the last one, not the run.
struct MetricsCsv {
    path: PathBuf,
    /// The journal's bytes the file holds (`None`: not known, so the next
    /// write replaces it whole, atomically).
    written: Option<u64>,
}

/// The bytes of the CSV's header line.
fn header_len() -> u64 {
    CSV_HEADER.len() as u64 + 1
}

impl MetricsCsv {
    fn new(path: &Path) -> Self {
        Self {
            path: path.to_path_buf(),
            written: None,
        }
    }

    /// Brings the file up to `history`: appends the new rows, or, the first
    /// time, keeps a file that already holds the header and every row (a
    /// resumed run's CSV), cut after them (rows a crash left beyond the
    /// checkpoint), or else replaces it whole.
    fn write(&mut self, history: &Journal) -> Result<()> {
        let device = matches!(files::Target::of(&self.path)?, files::Target::Device(_));
        let on_file = if device {
            self.written
        } else {
            self.written
                .filter(|&at| self.len() == Some(header_len() + at))
                .or_else(|| self.resumable(history))
        };
        match on_file {
            Some(at) => self.append(history, at, device)?,
            None => files::write_atomically_with(&self.path, |w| write_history_csv(history, w))?,
        }
        self.written = Some(history.bytes());
        Ok(())
    }

    fn len(&self) -> Option<u64> {
        std::fs::metadata(&self.path)
            .ok()
            .filter(|m| m.is_file())
            .map(|m| m.len())
    }

    /// Whether the file begins with the header and every row of `history`
    /// (checked by their hash, streamed); if so it is cut after them and
    /// their length is returned.
    fn resumable(&self, history: &Journal) -> Option<u64> {
        let rows = history.bytes();
        if self.len()? < header_len() + rows {
            return None;
        }
        let file = files::open_regular(&self.path, u64::MAX, "metrics CSV").ok()?;
        let mut reader = BufReader::new(file);
        let mut header = Vec::new();
        (&mut reader)
            .take(header_len())
            .read_to_end(&mut header)
            .ok()?;
        if header != format!("{CSV_HEADER}\n").as_bytes() {
            return None;
        }
        let mut reader = reader.take(rows);
        let mut hash = musclelab::experiment::history::EMPTY_HASH;
        loop {
            let chunk = reader.fill_buf().ok()?;
            if chunk.is_empty() {
                break;
            }
            hash = fnv1a(hash, chunk);
            let n = chunk.len();
            reader.consume(n);
        }
        if hash != history.hash() {
            return None;
        }
        files::truncate(&self.path, header_len() + rows).ok()?;
        Some(rows)
    }

    /// Appends the rows of `history` from byte `at` on, synced (written
    /// into a device).
    fn append(&self, history: &Journal, at: u64, device: bool) -> Result<()> {
        if history.bytes() == at && !device {
            return Ok(());
        }
        let cannot = |e: std::io::Error| {
            Error::failure(format!("{}: cannot append: {e}", self.path.display()))
        };
        let mut file = OpenOptions::new()
            .append(!device)
            .write(true)
            .open(&self.path)
            .map_err(cannot)?;
        if !device && !file.metadata().map_err(cannot)?.is_file() {
            return Err(cannot(std::io::Error::other("not a regular file")));
        }
        history.copy_rows(at, &mut file).map_err(cannot)?;
        file.flush().map_err(cannot)?;
        if !device {
            file.sync_data().map_err(cannot)?;
        }
        Ok(())
    }
}

/// Writes the checkpoint (through its writer) and the metrics.
fn write_outputs(
    writer: Option<&mut CheckpointWriter>,
    metrics: Option<&mut MetricsCsv>,
    run: &Run,
    knobs: &[KnobChange],
) -> Result<()> {
    if let Some(writer) = writer {
        writer.save(run, knobs)?;
    }
    if let Some(metrics) = metrics {
        metrics.write(&run.history)?;
    }
    Ok(())
}

/// Refuses an output path that is an input or another output (real paths),
/// before any work; `--save` may be the `--resume` checkpoint.
fn refuse_clashes(args: &TrainArgs) -> Result<()> {
    let history = |p: &PathBuf| history_path(&files::real_path(p));
    let lock = |p: &PathBuf| {
        let real = files::real_path(p);
        let mut name = real.file_name().unwrap_or_default().to_os_string();
        name.push(".lock");
        real.with_file_name(name)
    };
    let save_history = args.save.as_ref().map(history);
    let resume_history = args.resume.as_ref().map(history);
    let save_lock = args.save.as_ref().map(lock);
    let resume_lock = args.resume.as_ref().map(lock);
    let preset_file = args
        .preset
        .as_deref()
        .filter(|spec| preset::embedded(spec).is_none())
        .map(Path::new);
    let outputs = [
        ("--save", args.save.as_deref()),
        ("--save's history", save_history.as_deref()),
        ("--metrics", args.metrics.as_deref()),
    ];
    let inputs = [
        ("--resume", args.resume.as_deref()),
        ("--resume's history", resume_history.as_deref()),
        ("--preset", preset_file),
        ("--save's lock file", save_lock.as_deref()),
        ("--resume's lock file", resume_lock.as_deref()),
    ];
    let mut pairs = Vec::new();
    for (i, (out, o)) in outputs.iter().enumerate() {
        let Some(o) = o else { continue };
        for (other, p) in outputs[i + 1..].iter().chain(&inputs) {
            let resume_in_place = matches!(
                (*out, *other),
                ("--save", "--resume") | ("--save's history", "--resume's history")
            );
            if let (Some(p), false) = (p, resume_in_place) {
                pairs.push(((*out, *o), (*other, *p)));
            }
        }
    }
    files::refuse_same_file(&pairs)
}

/// The run to train: the `--resume` checkpoint's (with its knob changes
/// and origin) or a fresh one of `--preset` (with `--seed`).
fn open_run(args: &TrainArgs) -> Result<(Run, Vec<KnobChange>, Option<checkpoint::Origin>)> {
    match (&args.resume, &args.preset) {
        (Some(path), _) => {
            let loaded = checkpoint::load(path)?;
            Ok((loaded.run, loaded.knob_changes, Some(loaded.origin)))
        }
        (None, Some(spec)) => {
            let mut config = preset::load(spec)?;
            if let Some(seed) = args.seed {
                config.seed = seed;
            }
            Ok((Run::new(config), Vec::new(), None))
        }
        (None, None) => Err(Error::input("give --preset or --resume")),
    }
}

/// `train`'s side of the training loop: the progress bar (every 50
/// trials and at the last) and the autosaves of the checkpoint and the
/// metrics (a failure is printed; training goes on).
struct TrainHooks<'a> {
    bar: &'a ProgressBar,
    trials: u64,
    writer: Option<&'a mut CheckpointWriter>,
    metrics: Option<&'a mut MetricsCsv>,
    knobs: &'a [KnobChange],
}

impl TrainingHooks for TrainHooks<'_> {
    fn trained(&mut self, run: &Run, done: u64) {
        if done.is_multiple_of(50) || done == self.trials {
            let w = last_window(run.history.last_window(), WINDOW_TRIALS);
            self.bar.set_position(done);
            self.bar.set_message(format!(
                "success {:.0}% reward {:.1}",
                100.0 * w.real(&summary::SUCCESS_RATE),
                w.real(&summary::CUMULATIVE_REWARD)
            ));
        }
    }

    fn autosave(&mut self, run: &Run) {
        let saved = write_outputs(
            self.writer.as_deref_mut(),
            self.metrics.as_deref_mut(),
            run,
            self.knobs,
        );
        if let Err(e) = saved {
            self.bar.suspend(|| {
                eprintln!(
                    "musclelab: autosave at trial {} failed: {e}; training goes on and the next autosave tries again (the last good checkpoint is kept)",
                    run.trials_done
                )
            });
        }
    }
}

/// The summary of a training: one JSON object with `--json`, else lines.
fn print_summary(args: &TrainArgs, run: &Run, trained: u64, steps: u64, wall: f64) {
    let last = last_window(run.history.last_window(), WINDOW_TRIALS);
    let first = first_window(run.history.first_window(), WINDOW_TRIALS);
    let dead = run.history.last().is_some_and(|m| m.is_dead_policy());
    if args.json {
        let summary = serde_json::json!({
            "preset": run.config.name,
            "seed": run.config.seed,
            "trials": run.trials_done,
            "trials_this_run": trained,
            "steps": run.steps_done,
            "wall_s": wall,
            "steps_per_sec": steps as f64 / wall.max(1e-9),
            "success_rate_last_1000": last.real(&summary::SUCCESS_RATE),
            "mean_reward_last_1000": last.real(&summary::CUMULATIVE_REWARD),
            "total_muscle_force_first_1000": first.real(&summary::TOTAL_MUSCLE_FORCE),
            "total_muscle_force_last_1000": last.real(&summary::TOTAL_MUSCLE_FORCE),
            "dead_policy": dead,
            "interrupted": trained < args.trials,
        });
        out!("{summary}");
        return;
    }
    out!("preset {} seed {}", run.config.name, run.config.seed);
    out!(
        "trained {trained} trials ({} in the run), {steps} steps in {wall:.1} s ({:.0} steps/s)",
        run.trials_done,
        steps as f64 / wall.max(1e-9)
    );
    out!(
        "last {} trials: success {:.1}%, reward {:.2} per trial, total muscle force {:.0} N (first {}: {:.0} N)",
        last.trials,
        100.0 * last.real(&summary::SUCCESS_RATE),
        last.real(&summary::CUMULATIVE_REWARD),
        last.real(&summary::TOTAL_MUSCLE_FORCE),
        first.trials,
        first.real(&summary::TOTAL_MUSCLE_FORCE)
    );
    if dead {
        out!("warning: dead policy: the actor has switched every muscle off");
    }
    if let Some(path) = &args.save {
        out!("checkpoint saved to {}", path.display());
    }
}

/// The Ctrl-C flag: set by the first Ctrl-C, seen between trials.
fn interrupt_flag() -> Arc<AtomicBool> {
    let interrupted = Arc::new(AtomicBool::new(false));
    let flag = Arc::clone(&interrupted);
    // A second handler cannot be installed (tests call run() once per process).
    let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    interrupted
}

pub fn run(args: &TrainArgs) -> Result<()> {
    refuse_clashes(args)?;
    for path in [&args.save, &args.metrics].into_iter().flatten() {
        files::check_writable(path)?;
    }
    let (mut run, knobs, origin) = open_run(args)?;
    let mut writer = match &args.save {
        Some(path) => Some(CheckpointWriter::open(
            path,
            &run,
            origin.as_ref(),
            args.force,
        )?),
        None => None,
    };
    let mut metrics = args.metrics.as_deref().map(MetricsCsv::new);
    // The first save before the first trial: a full disk or a device that
    // refuses writes is found now, not after the run.
    write_outputs(writer.as_mut(), metrics.as_mut(), &run, &knobs)?;
    let interrupted = interrupt_flag();
    let bar = ProgressBar::new(args.trials);
    bar.set_style(
        ProgressStyle::with_template("{bar:30} trial {pos}/{len} {per_sec} eta {eta} {msg}")
            .expect("valid template"),
    );
    let start = Instant::now();
    let (steps_before, first_trial) = (run.steps_done, run.trials_done);
    let session = Session {
        trials: args.trials,
        autosave: args.autosave,
        autosave_from: first_trial,
    };
    let mut hooks = TrainHooks {
        bar: &bar,
        trials: args.trials,
        writer: writer.as_mut(),
        metrics: metrics.as_mut(),
        knobs: &knobs,
    };
    training::train(&mut run, &session, &interrupted, &mut hooks);
    bar.finish_and_clear();
    let wall = start.elapsed().as_secs_f64();
    write_outputs(writer.as_mut(), metrics.as_mut(), &run, &knobs)?;
    let trained = run.trials_done - first_trial;
    print_summary(args, &run, trained, run.steps_done - steps_before, wall);
    if trained < args.trials {
        eprintln!(
            "musclelab: interrupted after {trained} of {} trials{}",
            args.trials,
            if args.save.is_some() {
                "; checkpoint saved"
            } else {
                ""
            }
        );
        drop(writer); // releases the lock: exit runs no destructors
        std::process::exit(130);
    }
    Ok(())
}

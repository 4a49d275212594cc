//! `musclelab sweep`: plan, run (locally or as one Slurm array task),
//! write the Slurm scripts, show the status, gather.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;

use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use musclelab::sweep::execute::{self, Tally};
use musclelab::sweep::file::{Report, SweepFile};
use musclelab::sweep::fitts::Fitts;
use musclelab::sweep::manifest::{Manifest, RunSpec};
use musclelab::sweep::plan;
use musclelab::sweep::plan_write::{self, Written};
use musclelab::sweep::slurm::{self, SlurmOptions};
use musclelab::sweep::{gather, report, reuse, status};
use musclelab::{files, reproduce, Error, Result};

#[derive(Args, Debug)]
pub struct SweepArgs {
    #[command(subcommand)]
    action: Action,
}

#[derive(Subcommand, Debug)]
enum Action {
    /// Print an example sweep file.
    Example,
    /// Validate every run's preset and write the manifest into DIR.
    Plan {
        /// The sweep file (RON).
        sweep: PathBuf,
        /// The sweep directory (created; refused if it holds another sweep).
        #[arg(long, value_name = "DIR")]
        out: PathBuf,
        /// Take the finished runs of these sweeps that are the same run (preset, trials, build) instead of training them.
        #[arg(long, value_name = "DIR", num_args = 1..)]
        reuse: Vec<PathBuf>,
    },
    /// Run the unfinished runs (all of them, or one Slurm array task's).
    Run(RunArgs),
    /// Write DIR/sweep.sbatch (an array job) and DIR/gather.sbatch; --submit submits both.
    Slurm(SlurmArgs),
    /// Runs done / running / failed / interrupted / not started, per condition.
    Status {
        dir: PathBuf,
        /// One JSON object, for scripts.
        #[arg(long)]
        json: bool,
    },
    /// Compress the per-trial rows of the finished runs (kept once, gzip), for archiving; gather, status and tui read it as before.
    Compact { dir: PathBuf },
    /// DIR/runs.csv, DIR/conditions.csv (mean, sd, 95% interval), figures and DIR/REPORT.md.
    Gather {
        dir: PathBuf,
        /// Gather the finished runs of an unfinished sweep (and say which are missing).
        #[arg(long)]
        partial: bool,
    },
}

#[derive(Args, Debug)]
pub struct RunArgs {
    dir: PathBuf,
    /// Worker threads (default: all cores).
    #[arg(long, value_parser = super::count(1, 1024), allow_negative_numbers = true)]
    jobs: Option<u64>,
    /// Run only array task I (default: $SLURM_ARRAY_TASK_ID if set, else every run).
    #[arg(long, value_name = "I", value_parser = super::count(0, 10_000_000), allow_negative_numbers = true)]
    task: Option<u64>,
    /// Runs per array task.
    #[arg(long, value_name = "R", default_value_t = 1, value_parser = super::count(1, 1_000_000), allow_negative_numbers = true)]
    runs_per_task: u64,
}

#[derive(Args, Debug)]
pub struct SlurmArgs {
    dir: PathBuf,
    /// Slurm partition (default: the cluster's default).
    #[arg(long)]
    partition: Option<String>,
    /// Time limit per array task (e.g. 01:00:00).
    #[arg(long)]
    time: Option<String>,
    /// At most K array tasks at once.
    #[arg(long, value_name = "K", value_parser = super::count(1, 1_000_000), allow_negative_numbers = true)]
    max_parallel: Option<u64>,
    /// Runs per array task (pack short runs).
    #[arg(long, value_name = "R", default_value_t = 1, value_parser = super::count(1, 1_000_000), allow_negative_numbers = true)]
    runs_per_task: u64,
    /// Submit with sbatch and print the job ids.
    #[arg(long)]
    submit: bool,
}

pub fn run(args: &SweepArgs) -> Result<()> {
    match &args.action {
        Action::Example => {
            super::print_text(musclelab::sweep::EXAMPLE);
            Ok(())
        }
        Action::Plan { sweep, out, reuse } => plan_cmd(sweep, out, reuse),
        Action::Run(a) => run_cmd(a),
        Action::Slurm(a) => slurm_cmd(a),
        Action::Status { dir, json } => {
            let manifest = Manifest::load(dir)?;
            let states = status::all(dir, &manifest)?;
            if *json {
                out!("{}", status::json(&manifest, &states));
            } else {
                super::print_text(&status::table(&manifest, &states));
            }
            Ok(())
        }
        Action::Compact { dir } => compact_cmd(dir),
        Action::Gather { dir, partial } => {
            let g = gather_cmd(
                dir,
                *partial,
                &format!("musclelab sweep gather {}", slurm::quote_path(dir)),
                "",
            )?;
            for (column, ids) in g.missing_columns() {
                eprintln!(
                    "musclelab: {column} is empty for {} run(s) written by an older musclelab (first: {}); said in REPORT.md",
                    ids.len(),
                    ids[0]
                );
            }
            out!(
                "gathered {} of {} runs into {}",
                g.rows.len(),
                g.manifest.runs.len(),
                dir.join("REPORT.md").display()
            );
            Ok(())
        }
    }
}

fn compact_cmd(dir: &Path) -> Result<()> {
    let c = musclelab::sweep::compact::compact(dir)?;
    let mb = |b: u64| b as f64 / 1e6;
    out!(
        "compacted {} run(s) of {} ({:.1} MB -> {:.1} MB); {} compact already; {} left as they are",
        c.runs,
        dir.display(),
        mb(c.before),
        mb(c.after),
        c.already,
        c.left.len()
    );
    for (id, why) in c.left.iter().take(10) {
        eprintln!("musclelab: {id}: left as it is: {why}");
    }
    if c.left.len() > 10 {
        eprintln!(
            "musclelab: ... and {} more left as they are",
            c.left.len() - 10
        );
    }
    Ok(())
}

fn plan_cmd(sweep: &Path, out: &Path, reuse_dirs: &[PathBuf]) -> Result<()> {
    let label = sweep.display().to_string();
    let text = files::read_bounded(sweep, files::PRESET_LIMIT, "sweep file")?;
    let file = SweepFile::parse(&text, &label)?;
    let mut plan = plan::expand(&file, &label, &text)?;
    let sources = reuse::sources(reuse_dirs)?;
    let found = reuse::mark(&mut plan, &sources);
    let copied = std::cell::Cell::new(0);
    let bring = |root: &files::Confined| {
        for m in &found {
            copied.set(copied.get() + reuse::bring(root, &plan, &sources, m)?);
        }
        Ok(())
    };
    let written = plan_write::write_reusing(&plan, out, &text, &bring)?;
    if written == Written::New && !reuse_dirs.is_empty() {
        out!(
            "reused {} finished run(s) of {} ({} file(s) copied, the rest hard links); {} to train",
            found.len(),
            reuse_dirs
                .iter()
                .map(|d| d.display().to_string())
                .collect::<Vec<_>>()
                .join(", "),
            copied.get(),
            plan.manifest.runs.len() - found.len()
        );
    }
    let m = &plan.manifest;
    let trials: u64 = m.runs.iter().map(|r| r.trials).sum();
    match written {
        Written::New => out!(
            "planned {} runs ({} conditions x {} seeds, {trials} trials in all) into {}",
            m.runs.len(),
            m.conditions.len(),
            m.runs.len() / m.conditions.len().max(1),
            out.display()
        ),
        Written::AlreadyPlanned => out!(
            "{}: this sweep is planned there already; nothing changed",
            out.display()
        ),
    }
    Ok(())
}

/// Stops the workers at the next trial on SIGINT, SIGTERM or SIGHUP
/// (scancel, a requeue): they save their checkpoints first.
fn stop_flag() -> Arc<AtomicBool> {
    let flag = Arc::new(AtomicBool::new(false));
    let f = Arc::clone(&flag);
    let _ = ctrlc::set_handler(move || f.store(true, Ordering::SeqCst));
    flag
}

/// Runs `ids` of the sweep in `dir` on `jobs` threads with a progress bar
/// on a terminal; `Err` (exit 1) when a run failed, exit 130 when stopped.
pub fn run_local(
    dir: &Path,
    manifest: &Manifest,
    task: Option<usize>,
    per_task: usize,
    jobs: usize,
) -> Result<Tally> {
    let runs = execute::select(manifest, task, per_task)?;
    if manifest.planned_by != plan::VERSION {
        eprintln!(
            "musclelab: warning: {} was planned by `{}` and runs with `{}`: runs started or resumed by another build give its numbers",
            dir.display(),
            manifest.planned_by,
            plan::VERSION
        );
    }
    execute::check_runs(dir, &runs)?;
    let root = files::Confined::new(dir)?;
    let states: Vec<status::RunStatus> = runs.iter().map(|r| status::of(&root, r)).collect();
    let todo = states
        .iter()
        .filter(|s| s.state != status::State::Done)
        .count();
    let bar = progress_bar(&runs, &states);
    let ended = std::sync::atomic::AtomicUsize::new(0);
    let threads = jobs.min(todo.max(1));
    let plural = if threads == 1 { "" } else { "s" };
    let runs_message = |ended: usize| format!("runs {ended}/{todo} on {threads} thread{plural}");
    bar.set_message(runs_message(0));
    let stop = stop_flag();
    let tally = execute::run_many(
        dir,
        manifest,
        &runs,
        jobs,
        &stop,
        &|n| bar.inc(n),
        &|r, o| {
            if let execute::Outcome::Failed(e) = o {
                bar.suspend(|| eprintln!("musclelab: run {} failed: {e}", r.id));
            }
            if !matches!(o, execute::Outcome::AlreadyDone) {
                bar.set_message(runs_message(ended.fetch_add(1, Ordering::SeqCst) + 1));
            }
        },
    )?;
    bar.finish_and_clear();
    print_tally(&tally);
    if tally.interrupted > 0 || stop.load(Ordering::SeqCst) {
        eprintln!("musclelab: stopped; every run that began saved its checkpoint and resumes from it when started again");
        std::process::exit(130);
    }
    if !tally.failed.is_empty() {
        return Err(failed(&tally));
    }
    Ok(tally)
}

/// A progress bar over the trials the unfinished `runs` (with their
/// `states`) have left: trials done, trials a second, time left, and a
/// message (the runs ended); drawn only when stderr is a terminal.
fn progress_bar(runs: &[&RunSpec], states: &[status::RunStatus]) -> ProgressBar {
    let left = runs
        .iter()
        .zip(states)
        .filter(|(_, s)| s.state != status::State::Done)
        .fold(0u64, |n, (r, s)| {
            n.saturating_add(r.trials.saturating_sub(s.trials_done))
        });
    let bar = ProgressBar::new(left);
    if !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template("{bar:30} trial {pos}/{len} {per_sec} eta {eta} · {msg}")
            .expect("valid template"),
    );
    bar
}

/// Prints on stderr how the runs ended: finished, done before, running
/// elsewhere, interrupted, failed, and not started when any were not.
fn print_tally(tally: &Tally) {
    let not_started = if tally.not_started > 0 {
        format!(", {} not started", tally.not_started)
    } else {
        String::new()
    };
    eprintln!(
        "musclelab: {} finished, {} done before, {} running elsewhere, {} interrupted, {} failed{not_started}",
        tally.finished,
        tally.already_done,
        tally.busy.len(),
        tally.interrupted,
        tally.failed.len()
    );
}

/// The failure (exit 1) naming the runs that failed and where their
/// messages are: their `failed` markers, or only their logs for those
/// whose marker could not be written.
fn failed(tally: &Tally) -> Error {
    let ids: Vec<&str> = tally.failed.iter().map(|(id, _)| id.as_str()).collect();
    let marked = tally.failed.len() - tally.unmarked.len();
    let mut wheres = Vec::new();
    if marked > 0 {
        wheres.push("in runs/<id>/failed".to_string());
    }
    if !tally.unmarked.is_empty() {
        wheres.push(format!(
            "for {} in logs/<id>.log only (their failed marker could not be written)",
            tally.unmarked.join(", ")
        ));
    }
    Error::failure(format!(
        "{} run(s) failed: {} (their messages are above and {}; `sweep run` tries them again)",
        ids.len(),
        ids.join(", "),
        wheres.join(", ")
    ))
}

fn jobs_or_cores(jobs: Option<u64>) -> usize {
    match jobs {
        Some(j) => j as usize,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    }
}

fn run_cmd(a: &RunArgs) -> Result<()> {
    musclelab::simd::check_env().map_err(musclelab::Error::input)?;
    let manifest = Manifest::load(&a.dir)?;
    let task = match a.task {
        Some(t) => Some(t as usize),
        None => match std::env::var("SLURM_ARRAY_TASK_ID") {
            Ok(v) => Some(v.trim().parse::<usize>().map_err(|_| {
                Error::input(format!("SLURM_ARRAY_TASK_ID={v:?} is not a task number"))
            })?),
            Err(_) => None,
        },
    };
    run_local(
        &a.dir,
        &manifest,
        task,
        a.runs_per_task as usize,
        jobs_or_cores(a.jobs),
    )?;
    Ok(())
}

fn slurm_cmd(a: &SlurmArgs) -> Result<()> {
    let manifest = Manifest::load(&a.dir)?;
    let dir = std::fs::canonicalize(&a.dir)
        .map_err(|e| Error::input(format!("{}: {e}", a.dir.display())))?;
    let exe = std::env::current_exe()
        .map_err(|e| Error::failure(format!("cannot find this musclelab's path: {e}")))?;
    let options = SlurmOptions {
        partition: a.partition.clone(),
        time: a.time.clone(),
        max_parallel: a.max_parallel,
        runs_per_task: a.runs_per_task as usize,
    };
    let (sweep, gather) = slurm::scripts(&manifest, &dir, &exe, &options)?;
    slurm::write(&dir, &sweep, &gather)?;
    out!(
        "wrote {} ({} array tasks) and {}",
        dir.join("sweep.sbatch").display(),
        slurm::tasks(manifest.runs.len(), options.runs_per_task),
        dir.join("gather.sbatch").display()
    );
    if a.submit {
        let (array, gather) = slurm::submit(&dir)?;
        out!("submitted array job {array} and gather job {gather} (afterok:{array})");
        out!("array_job={array}");
        out!("gather_job={gather}");
    } else {
        out!(
            "submit with: id=$(sbatch --parsable {}) && sbatch --dependency=afterok:$id {}",
            slurm::quote_path(&dir.join("sweep.sbatch")),
            slurm::quote_path(&dir.join("gather.sbatch"))
        );
    }
    Ok(())
}

/// Gathers the sweep in `dir` and writes its tables, figures and report
/// (with the paper's claims for a `reproduce` sweep).
pub fn gather_cmd(
    dir: &Path,
    partial: bool,
    command: &str,
    links: &str,
) -> Result<gather::Gathered> {
    let g = gather::gather(dir, partial)?;
    let fitts = Fitts::of_sweep(&g, dir);
    let text = match g.manifest.report {
        Report::PaperClaims => {
            let drawn = reproduce::figures::write(&g, dir)?;
            reproduce::report::markdown(&g, dir, command, links, &drawn, fitts.as_ref())
        }
        Report::Conditions => report::markdown(
            &g,
            "Sweep report",
            &format!("Produced with\n\n{}", report::shell_block(command)),
            &format!(
                "{}{}",
                fitts
                    .as_ref()
                    .map_or(String::new(), |f| f.markdown(&g, links)),
                report::targets::section(&g, dir)
            ),
            links,
        ),
    };
    let extra = fitts.as_ref().map(Fitts::outputs).unwrap_or_default();
    report::write_all(&g, dir, &text, &extra)?;
    Ok(g)
}

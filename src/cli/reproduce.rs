//! `musclelab reproduce`: the paper's experiments in one command, as a
//! built-in sweep run on all cores (or on Slurm with `--slurm`).

use std::path::PathBuf;
use std::time::Instant;

use clap::Args;

use musclelab::reproduce::{self, report};
use musclelab::sweep::fitts::Fitts;
use musclelab::sweep::manifest::Manifest;
use musclelab::sweep::plan_write::{self, Written};
use musclelab::sweep::slurm::{self, SlurmOptions};
use musclelab::{Error, Result};

#[derive(Args, Debug)]
pub struct ReproduceArgs {
    /// Trials per run for every condition (default: each preset's `trials`
    /// field, the paper's scale).
    #[arg(long, value_parser = super::count(1, 10_000_000), allow_negative_numbers = true)]
    trials: Option<u64>,
    /// Seeds per condition (seeds 1..=K).
    #[arg(long, default_value_t = 3, value_parser = super::count(1, 1000), allow_negative_numbers = true)]
    seeds: u64,
    /// Output directory: a sweep directory (created; an unfinished
    /// reproduction there with the same settings is continued).
    #[arg(long, value_name = "DIR", default_value = "reproduction")]
    out: PathBuf,
    /// Worker threads, one run each (default: the number of cores).
    #[arg(long, value_parser = super::count(1, 1024), allow_negative_numbers = true)]
    jobs: Option<u64>,
    /// Only these conditions, comma-separated (e.g. fig5-no-delay,fig6-delay50-nomodel).
    #[arg(long, value_name = "NAMES")]
    only: Option<String>,
    /// Every condition but these, named as for --only (e.g. `fitts` to
    /// leave out the Fitts grid, the largest part of a reproduction).
    #[arg(long, value_name = "NAMES", conflicts_with = "only")]
    skip: Option<String>,
    /// Prefix for the relative links in REPORT.md, for a report moved out of
    /// DIR (e.g. `reproduction/` when DIR becomes docs/reproduction/ and
    /// REPORT.md docs/REPRODUCTION.md).
    #[arg(long, value_name = "PREFIX", default_value = "")]
    report_links: String,
    /// Run on a Slurm cluster: submit an array job and a gather job that
    /// writes REPORT.md when every run has finished.
    #[arg(long)]
    slurm: bool,
    /// With --slurm: the partition.
    #[arg(long, requires = "slurm")]
    partition: Option<String>,
    /// With --slurm: the time limit per array task (e.g. 01:00:00).
    #[arg(long, requires = "slurm")]
    time: Option<String>,
    /// With --slurm: at most K array tasks at once.
    #[arg(long, value_name = "K", requires = "slurm", value_parser = super::count(1, 1_000_000), allow_negative_numbers = true)]
    max_parallel: Option<u64>,
}

/// The command line as typed, each word shell-quoted, for the report (a
/// word that is not UTF-8 is shown lossily).
fn command_line() -> String {
    let args: Vec<String> = std::env::args_os()
        .skip(1)
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    std::iter::once("musclelab".to_string())
        .chain(args.iter().map(|a| slurm::shell_quote(a)))
        .collect::<Vec<_>>()
        .join(" ")
}

pub fn run(args: &ReproduceArgs) -> Result<()> {
    let jobs = match args.jobs {
        Some(j) => j as usize,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let only = match (&args.only, &args.skip) {
        (Some(list), _) => Some(reproduce::parse_only(list)?),
        (None, Some(list)) => Some(reproduce::parse_skip(list)?),
        (None, None) => None,
    };
    let plan = reproduce::plan(args.seeds, args.trials, only.as_deref())?;
    let out = &args.out;
    match plan_write::write(&plan, out, musclelab::sweep::REPRODUCE)? {
        Written::New => {}
        Written::AlreadyPlanned => eprintln!(
            "musclelab: {} holds this reproduction already: continuing it (finished runs are kept)",
            out.display()
        ),
    }
    let manifest = Manifest::load(out)?;
    if args.slurm {
        let dir = std::fs::canonicalize(out)
            .map_err(|e| Error::input(format!("{}: {e}", out.display())))?;
        let exe = std::env::current_exe()
            .map_err(|e| Error::failure(format!("cannot find this musclelab's path: {e}")))?;
        let options = SlurmOptions {
            partition: args.partition.clone(),
            time: args.time.clone(),
            max_parallel: args.max_parallel,
            runs_per_task: 1,
        };
        let (sweep, gather) = slurm::scripts(&manifest, &dir, &exe, &options)?;
        slurm::write(&dir, &sweep, &gather)?;
        let (array, gather) = slurm::submit(&dir)?;
        out!(
            "submitted array job {array} ({} runs) and gather job {gather} (afterok:{array})",
            manifest.runs.len()
        );
        out!(
            "the gather job writes {}; follow with `musclelab sweep status {}`",
            dir.join("REPORT.md").display(),
            slurm::quote_path(&dir)
        );
        return Ok(());
    }
    let start = Instant::now();
    super::sweep::run_local(out, &manifest, None, 1, jobs)?;
    let g = super::sweep::gather_cmd(out, false, &command_line(), &args.report_links)?;
    let fitts = Fitts::of_sweep(&g, out);
    let (paper, beyond) = report::judge(&g, out, fitts.as_ref());
    super::print_text(&report::console_table(&paper));
    super::print_text(&report::console_table(&beyond));
    out!(
        "{} runs in {:.1} s; report written to {}",
        manifest.runs.len(),
        start.elapsed().as_secs_f64(),
        out.join("REPORT.md").display()
    );
    Ok(())
}

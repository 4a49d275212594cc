//! `musclelab reproduce`: the paper's experiments in one command.

use std::io::IsTerminal;
use std::path::PathBuf;

use clap::Args;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};

use musclelab::reproduce::{self, report, Options};
use musclelab::Result;

#[derive(Args, Debug)]
pub struct ReproduceArgs {
    /// Trials per run for every condition (default: each preset's `trials`
    /// field, the paper's scale).
    #[arg(long, value_parser = super::count(1, 10_000_000), allow_negative_numbers = true)]
    trials: Option<u64>,
    /// Seeds per condition (seeds 1..=K).
    #[arg(long, default_value_t = 3, value_parser = super::count(1, 1000), allow_negative_numbers = true)]
    seeds: u64,
    /// Output directory (created if needed).
    #[arg(long, value_name = "DIR", default_value = "reproduction")]
    out: PathBuf,
    /// Worker threads, one run each (default: the number of cores).
    #[arg(long, value_parser = super::count(1, 1024), allow_negative_numbers = true)]
    jobs: Option<u64>,
    /// Only these conditions, comma-separated (e.g. fig5-no-delay,fig6-delay50-nomodel).
    #[arg(long, value_name = "NAMES")]
    only: Option<String>,
    /// Prefix for the relative links in REPORT.md, for a report moved out of
    /// DIR (e.g. `reproduction/` when DIR becomes docs/reproduction/ and
    /// REPORT.md docs/REPRODUCTION.md).
    #[arg(long, value_name = "PREFIX", default_value = "")]
    report_links: String,
}

/// The command line as typed, for the report.
fn command_line() -> String {
    let quote = |a: String| {
        if !a.is_empty()
            && a.chars()
                .all(|c| c.is_ascii_alphanumeric() || "-_./=,:+".contains(c))
        {
            a
        } else {
            format!("'{}'", a.replace('\'', "'\\''"))
        }
    };
    let mut args = std::env::args();
    let _ = args.next();
    std::iter::once("musclelab".to_string())
        .chain(args.map(quote))
        .collect::<Vec<_>>()
        .join(" ")
}

pub fn run(args: &ReproduceArgs) -> Result<()> {
    let jobs = match args.jobs {
        Some(j) => j as usize,
        None => std::thread::available_parallelism().map_or(1, |n| n.get()),
    };
    let only = args
        .only
        .as_deref()
        .map(reproduce::parse_only)
        .transpose()?;
    let options = Options {
        trials: args.trials,
        seeds: args.seeds,
        jobs,
        out: args.out.clone(),
        only,
        report_links: args.report_links.clone(),
        command_line: command_line(),
    };
    let plan = reproduce::plan(&options)?;

    let bar = ProgressBar::new(plan.total_trials());
    if !std::io::stderr().is_terminal() {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template("{bar:30} trial {pos}/{len} {per_sec} eta {eta} {msg}")
            .expect("valid template"),
    );
    bar.set_message(format!(
        "{} runs on {} threads",
        plan.jobs.len(),
        jobs.min(plan.jobs.len())
    ));
    let progress = |n: u64| bar.inc(n);
    let reproduction = reproduce::reproduce(&options, &plan, &progress);
    bar.finish_and_clear();
    let reproduction = reproduction?;

    print!("{}", report::console_table(&reproduction.claims));
    out!(
        "{} runs in {:.1} s; report written to {}",
        plan.jobs.len(),
        reproduction.wall,
        options.out.join("REPORT.md").display()
    );
    Ok(())
}

//! `musclelab reproduce`: every experiment of MODEL.md section 4 (plus the
//! `c = 0` control of `fig9`) for several seeds, spread over the cores, with
//! per-run CSVs, SVG figures, a summary and a report of the paper's claims.
//!
//! Runs are independent and deterministic per seed: the output does not
//! depend on how many threads ran them.
//!
//! The pieces, in the order they act: [`conditions`] (what can be run),
//! [`plan`](mod@plan) (what will be run), [`runner`] (a worker pool that knows nothing
//! of runs), [`job`] (one run and its CSVs), [`results`] (the runs by
//! condition), [`claims`] (the verdicts), and the written outputs
//! [`summary`] (`summary.csv`), [`figures`] (SVG, drawn by [`svg`]) and
//! [`report`] (`REPORT.md`, the terminal table).

pub mod claims;
pub mod conditions;
pub mod figures;
pub mod job;
pub mod plan;
pub mod report;
pub mod results;
pub mod runner;
pub mod summary;
pub mod svg;

use std::path::PathBuf;
use std::time::Instant;

use crate::error::Result;
use crate::files;

use claims::{ClaimVerdict, Results};
use results::ConditionReport;

pub use conditions::{condition_config, parse_only, CONDITIONS};
pub use plan::{plan, Plan};

/// `musclelab <version> (<git commit>[-dirty])`, fixed at build time.
pub const VERSION: &str = env!("MUSCLELAB_VERSION");

/// What `reproduce` is asked to do.
#[derive(Clone, Debug)]
pub struct Options {
    /// Trials per run for every condition (default: each preset's `trials`).
    pub trials: Option<u64>,
    /// Seeds `1..=seeds`.
    pub seeds: u64,
    /// Worker threads.
    pub jobs: usize,
    pub out: PathBuf,
    /// Conditions to run (default: all of [`CONDITIONS`]).
    pub only: Option<Vec<String>>,
    /// Prefix of the relative links in REPORT.md (e.g. `reproduction/`).
    pub report_links: String,
    /// The command line, for the report.
    pub command_line: String,
}

/// Everything a reproduction produced.
#[derive(Clone, Debug)]
pub struct Reproduction {
    pub conditions: Vec<ConditionReport>,
    pub claims: Vec<ClaimVerdict>,
    /// Wall time of the whole reproduction, s.
    pub wall: f64,
}

/// Runs the plan and writes `summary.csv`, the figures and `REPORT.md`
/// under the output directory.
pub fn reproduce(
    options: &Options,
    plan: &Plan,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Reproduction> {
    let start = Instant::now();
    let runs = job::execute(plan, options.jobs, &options.out, progress);
    let conditions = results::collect(plan, runs)?;
    let means: Results = conditions
        .iter()
        .map(|c| (c.name.clone(), c.means()))
        .collect();
    let claims = claims::judge(&means);
    let wall = start.elapsed().as_secs_f64();
    let reproduction = Reproduction {
        conditions,
        claims,
        wall,
    };
    let out = &options.out;
    files::write_atomically(
        &out.join("summary.csv"),
        summary::csv(&reproduction.conditions),
    )?;
    for c in &reproduction.conditions {
        for (file, svg) in figures::render(c) {
            files::write_atomically(&out.join("figures").join(file), &svg)?;
        }
    }
    files::write_atomically(
        &out.join("REPORT.md"),
        report::markdown(options, &reproduction),
    )?;
    Ok(reproduction)
}

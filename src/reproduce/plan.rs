//! The plan of a reproduction: the selected conditions with their
//! configurations and trial counts, and one job per condition and seed,
//! checked (with the output directory) before any run starts.

use std::path::Path;

use crate::config::{Config, Estimator};
use crate::error::{Error, Result};
use crate::files;

use super::conditions::{condition_config, CONDITIONS};
use super::Options;

/// One run to do.
#[derive(Clone, Debug)]
pub struct Job {
    /// Index into the plan's conditions.
    pub condition: usize,
    pub seed: u64,
    pub trials: u64,
}

/// A condition with its validated configuration and trial count.
#[derive(Clone, Debug)]
pub struct Condition {
    pub name: String,
    pub config: Config,
    pub trials: u64,
}

/// The conditions and runs of a reproduction, checked before any run.
#[derive(Clone, Debug)]
pub struct Plan {
    pub conditions: Vec<Condition>,
    /// In the order they are handed to the workers: longest first.
    pub jobs: Vec<Job>,
}

impl Plan {
    /// Training trials over all runs (the progress bar's length).
    pub fn total_trials(&self) -> u64 {
        self.jobs.iter().map(|j| j.trials).sum()
    }
}

/// The output directories, created and checked for writing.
pub fn prepare_dir(out: &Path) -> Result<()> {
    for dir in [out.to_path_buf(), out.join("runs"), out.join("figures")] {
        std::fs::create_dir_all(&dir).map_err(|e| {
            Error::input(format!(
                "{}: cannot create the directory: {e}",
                dir.display()
            ))
        })?;
        files::check_writable(&dir.join(".musclelab-write-test")).map_err(|e| {
            Error::input(format!(
                "{}: cannot write in the directory ({e})",
                dir.display()
            ))
        })?;
    }
    Ok(())
}

/// Relative cost of a step, for ordering the runs longest first.
fn cost(config: &Config) -> u64 {
    match config.sensing.estimator {
        Estimator::ForwardModel(_) => 3,
        _ => 2,
    }
}

/// Checks the options and the output directory and lays out the runs.
pub fn plan(options: &Options) -> Result<Plan> {
    if options.seeds == 0 || options.jobs == 0 || options.trials == Some(0) {
        return Err(Error::input(
            "--trials, --seeds and --jobs must be at least 1",
        ));
    }
    let names: Vec<String> = match &options.only {
        Some(names) => names.clone(),
        None => CONDITIONS.iter().map(|c| c.to_string()).collect(),
    };
    let mut conditions = Vec::new();
    for name in names {
        let config = condition_config(&name)?;
        let trials = options.trials.unwrap_or(config.trials);
        conditions.push(Condition {
            name,
            config,
            trials,
        });
    }
    prepare_dir(&options.out)?;
    let mut jobs: Vec<Job> = conditions
        .iter()
        .enumerate()
        .flat_map(|(i, c)| {
            (1..=options.seeds).map(move |seed| Job {
                condition: i,
                seed,
                trials: c.trials,
            })
        })
        .collect();
    jobs.sort_by_key(|j| {
        let c = &conditions[j.condition];
        std::cmp::Reverse(j.trials * cost(&c.config))
    });
    Ok(Plan { conditions, jobs })
}

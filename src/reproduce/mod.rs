//! `musclelab reproduce`: the experiments of docs/MODEL.md section 4 (plus the
//! `c = 0` control of `fig9`) as a built-in sweep (`presets/sweeps/reproduce.ron`,
//! every condition an embedded preset), run on the sweep engine (all cores,
//! or Slurm), and judged from the gathered tables: [`claims`] decides the
//! paper's claims on the means over the seeds and shows their 95%
//! intervals; [`report`] puts them into `REPORT.md`.

pub mod beyond;
pub mod claims;
pub mod figures;
pub mod report;

use crate::error::{Error, Result};
use crate::sweep::file::{NamedCondition, Seeds, SweepFile};
use crate::sweep::{self, plan::Plan};

/// The condition names of the built-in sweep, in its order.
pub fn conditions() -> Vec<String> {
    builtin()
        .conditions
        .iter()
        .map(|c| c.name.clone())
        .collect()
}

fn builtin() -> SweepFile {
    SweepFile::parse(sweep::REPRODUCE, "presets/sweeps/reproduce.ron")
        .expect("the built-in sweep parses")
}

/// Parses a comma-separated list of condition names (`--only`), keeping
/// the built-in order.
pub fn parse_only(list: &str) -> Result<Vec<String>> {
    let all = conditions();
    let names: Vec<&str> = list
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    if names.is_empty() {
        return Err(Error::input("--only: give at least one condition name"));
    }
    if let Some(bad) = names.iter().find(|n| !all.iter().any(|c| c == *n)) {
        return Err(Error::input(format!(
            "--only: no condition named `{bad}` (conditions: {})",
            all.join(", ")
        )));
    }
    Ok(all
        .into_iter()
        .filter(|c| names.contains(&c.as_str()))
        .collect())
}

/// The built-in sweep with seeds `1..=seeds`, every run's trials set to
/// `trials` if given, and only the conditions in `only` if given.
pub fn sweep_file(seeds: u64, trials: Option<u64>, only: Option<&[String]>) -> SweepFile {
    let mut file = builtin();
    file.seeds = Seeds((1..=seeds).collect());
    if let Some(names) = only {
        file.conditions
            .retain(|c: &NamedCondition| names.contains(&c.name));
    }
    if trials.is_some() {
        for c in &mut file.conditions {
            c.trials = trials;
        }
    }
    file
}

/// The plan of a reproduction (every preset validated).
pub fn plan(seeds: u64, trials: Option<u64>, only: Option<&[String]>) -> Result<Plan> {
    let file = sweep_file(seeds, trials, only);
    sweep::plan::expand(&file, "presets/sweeps/reproduce.ron", sweep::REPRODUCE)
}

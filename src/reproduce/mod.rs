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

/// The condition names of the built-in sweep, in its order, and last
/// [`claims::beyond::FITTS`], the name of its Fitts grid (`axes`: every
/// combination of goal distance, goal radius and motor noise).
pub fn conditions() -> Vec<String> {
    let file = builtin();
    let named = file.conditions.iter().map(|c| c.name.clone());
    let grid = (!file.axes.0.is_empty()).then(|| claims::beyond::FITTS.to_string());
    named.chain(grid).collect()
}

fn builtin() -> SweepFile {
    SweepFile::parse(sweep::REPRODUCE, "presets/sweeps/reproduce.ron")
        .expect("the built-in sweep parses")
}

/// The conditions the claim `figure` (`fig5`, `curl 1`, ...: the names of
/// REPORT.md's claims) needs, in the order it names them; `None` when no
/// claim has that name. Read from the claims themselves: judged on no
/// results, each says which conditions were not selected.
pub fn claim_conditions(figure: &str) -> Option<Vec<String>> {
    let none = claims::Results::new();
    let all = claims::judge(&none)
        .into_iter()
        .chain(claims::beyond::judge(&none, None));
    let verdict = all.into_iter().find(|v| v.figure == figure)?;
    let listed = verdict.measured.strip_prefix("not run: ")?;
    Some(
        listed
            .split("; ")
            .filter_map(|p| p.strip_suffix(": not selected"))
            .map(String::from)
            .collect(),
    )
}

/// Parses a comma-separated list of condition names (`--only`), keeping
/// the built-in order; a claim's name (`fig5`) selects the conditions it
/// needs.
pub fn parse_only(list: &str) -> Result<Vec<String>> {
    let chosen = named(list, "--only")?;
    Ok(conditions()
        .into_iter()
        .filter(|c| chosen.contains(c))
        .collect())
}

/// Parses `--skip`'s list, named as [`parse_only`]'s: every condition but
/// these (a claim's name leaves out the conditions it needs), in the
/// built-in order.
pub fn parse_skip(list: &str) -> Result<Vec<String>> {
    let left_out = named(list, "--skip")?;
    let kept: Vec<String> = conditions()
        .into_iter()
        .filter(|c| !left_out.contains(c))
        .collect();
    if kept.is_empty() {
        return Err(Error::input("--skip: that leaves no condition to run"));
    }
    Ok(kept)
}

/// The conditions a list of condition and claim names names.
fn named(list: &str, flag: &str) -> Result<Vec<String>> {
    let all = conditions();
    let names: Vec<&str> = list
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    if names.is_empty() {
        return Err(Error::input(format!(
            "{flag}: give at least one condition name"
        )));
    }
    let mut chosen: Vec<String> = Vec::new();
    for name in names {
        if all.iter().any(|c| c == name) {
            chosen.push(name.to_string());
        } else if let Some(needed) = claim_conditions(name) {
            chosen.extend(needed);
        } else {
            let figures: Vec<&str> = claims::judge(&claims::Results::new())
                .iter()
                .map(|v| v.figure)
                .collect();
            return Err(Error::input(format!(
                "{flag}: no condition or claim named `{name}` (conditions: {}; claims: {} and those of REPORT.md's beyond section)",
                all.join(", "),
                figures.join(", ")
            )));
        }
    }
    Ok(chosen)
}

/// The built-in sweep with seeds `1..=seeds`, every run's trials set to
/// `trials` if given, and only the conditions in `only` if given (the
/// Fitts grid, and its analysis, only when `only` names
/// [`claims::beyond::FITTS`]).
pub fn sweep_file(seeds: u64, trials: Option<u64>, only: Option<&[String]>) -> SweepFile {
    let mut file = builtin();
    file.seeds = Seeds((1..=seeds).collect());
    if let Some(names) = only {
        file.conditions
            .retain(|c: &NamedCondition| names.contains(&c.name));
        if !names.iter().any(|n| n == claims::beyond::FITTS) {
            file.axes.0.clear();
            file.analysis = None;
        }
    }
    if trials.is_some() {
        // The grid's conditions take the sweep's trials.
        file.trials = trials;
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

#[cfg(test)]
mod only_tests {
    use super::*;

    #[test]
    fn a_claims_name_selects_the_conditions_it_needs() {
        assert_eq!(parse_only("fig5").unwrap(), [claims::FIG5]);
        assert_eq!(
            parse_only("fig7").unwrap(),
            [claims::FIG6_50, claims::FIG6_200, claims::FIG7]
        );
        // Mixed with a condition, each once, in the sweep's order.
        assert_eq!(
            parse_only("fig6-delay50-nomodel, fig7").unwrap(),
            parse_only("fig7").unwrap()
        );
        // Every claim of the report names conditions of the sweep.
        let none = claims::Results::new();
        let every = claims::judge(&none)
            .into_iter()
            .chain(claims::beyond::judge(&none, None));
        for v in every {
            let needed = claim_conditions(v.figure).unwrap();
            assert!(!needed.is_empty(), "{}", v.figure);
            for c in &needed {
                assert!(conditions().contains(c), "{}: {c}", v.figure);
            }
        }
        let e = parse_only("fig99").unwrap_err().to_string();
        assert!(
            e.contains("no condition or claim named `fig99`") && e.contains("fig5"),
            "{e}"
        );
    }

    #[test]
    fn skip_leaves_out_what_only_would_choose() {
        let all = conditions();
        let kept = parse_skip(claims::beyond::FITTS).unwrap();
        assert_eq!(kept.len(), all.len() - 1);
        assert!(!kept.iter().any(|c| c == claims::beyond::FITTS));
        // A claim's name leaves out every condition it needs, and only those.
        let fig7 = parse_only("fig7").unwrap();
        let rest = parse_skip("fig7").unwrap();
        assert_eq!(rest.len() + fig7.len(), all.len());
        assert!(rest.iter().all(|c| !fig7.contains(c)));
        // Without the grid's name the plan has no grid.
        let file = sweep_file(1, None, Some(&kept));
        assert!(file.axes.0.is_empty() && file.analysis.is_none());
        let e = parse_skip(&all.join(",")).unwrap_err().to_string();
        assert!(e.contains("--skip: that leaves no condition"), "{e}");
        let e = parse_skip("fig99").unwrap_err().to_string();
        assert!(
            e.contains("--skip: no condition or claim named `fig99`"),
            "{e}"
        );
    }

    /// The Fitts grid of `reproduce` is `presets/sweeps/fitts.ron`'s: the
    /// same base, axes and values, and the same trials.
    #[test]
    fn the_fitts_grid_is_fitts_ron_s() {
        let fitts = SweepFile::parse(
            include_str!("../../presets/sweeps/fitts.ron"),
            "presets/sweeps/fitts.ron",
        )
        .unwrap();
        let ours = builtin();
        let axes = |f: &SweepFile| -> Vec<(String, Vec<String>)> {
            f.axes
                .0
                .iter()
                .map(|(k, v)| {
                    (
                        k.clone(),
                        v.iter().map(|v| v.get_ron().to_string()).collect(),
                    )
                })
                .collect()
        };
        assert_eq!(axes(&ours), axes(&fitts));
        assert_eq!(ours.base, fitts.base);
        assert_eq!(ours.analysis, fitts.analysis);
        let all = plan(1, None, None).unwrap();
        let grid: Vec<_> = all
            .manifest
            .conditions
            .iter()
            .filter(|c| c.name.starts_with("motor_noise="))
            .collect();
        assert_eq!(grid.len(), 36);
        assert!(
            grid.iter().all(|c| Some(c.trials) == fitts.trials),
            "{grid:?}"
        );
        // The named conditions keep their presets' trials.
        let centre = all
            .manifest
            .conditions
            .iter()
            .find(|c| c.name == "centre-out-8");
        assert_eq!(centre.unwrap().trials, 40_000);
        assert_eq!(
            conditions().last().map(String::as_str),
            Some(claims::beyond::FITTS)
        );
    }

    /// `--only` keeps the grid (and its analysis) when it names it, and
    /// `--trials` reaches the grid.
    #[test]
    fn only_fitts_selects_the_grid_and_only_it() {
        let only = parse_only("fitts").unwrap();
        assert_eq!(only, [claims::beyond::FITTS]);
        let p = plan(2, Some(50), Some(&only)).unwrap();
        assert_eq!(p.manifest.conditions.len(), 36);
        assert_eq!(p.manifest.runs.len(), 72);
        assert!(p.manifest.conditions.iter().all(|c| c.trials == 50));
        assert_eq!(p.manifest.analysis, Some(sweep::file::Analysis::Fitts));
        // The claim's name selects it too.
        assert_eq!(parse_only("Fitts").unwrap(), only);
        let p = plan(1, None, Some(&parse_only("fig5").unwrap())).unwrap();
        assert_eq!(p.manifest.conditions.len(), 1);
        assert_eq!(p.manifest.analysis, None);
    }
}

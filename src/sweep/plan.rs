//! `musclelab sweep plan`: a sweep file expanded into conditions and runs,
//! every run's preset validated before anything is written, and the
//! manifest and presets written into the sweep directory.

use std::collections::{BTreeMap, BTreeSet};

use super::file::{self, SweepFile};
use super::manifest::{preset_hash, Condition, Manifest, RunSpec, MANIFEST_VERSION};
use crate::config::Config;
use crate::error::{Error, Result};
use crate::preset;

/// `musclelab <version> (<git commit>[-dirty])`, fixed at build time.
pub const VERSION: &str = env!("MUSCLELAB_VERSION");

/// A condition with its validated configuration.
#[derive(Clone, Debug)]
pub struct Planned {
    pub condition: Condition,
    pub config: Config,
}

/// A sweep planned in memory: the manifest and each condition's config.
#[derive(Clone, Debug)]
pub struct Plan {
    pub manifest: Manifest,
    pub configs: Vec<Config>,
}

/// The name part of an axis (its last segment), or the whole path where
/// two axes share the last segment.
fn axis_labels(axes: &[String]) -> Vec<String> {
    let last = |a: &String| a.rsplit('.').next().unwrap_or(a).to_string();
    axes.iter()
        .map(|a| {
            let l = last(a);
            if axes.iter().filter(|b| last(b) == l).count() > 1 {
                a.clone()
            } else {
                l
            }
        })
        .collect()
}

/// Applies `overrides` to the base preset and validates the result.
/// `label` and `text` are the sweep file's, for the place of a bad axis.
fn configure(
    base: &str,
    overrides: &[(String, String)],
    what: &str,
    label: &str,
    text: &str,
) -> Result<Config> {
    let config =
        preset::load(base).map_err(|e| Error::input(format!("{label}: base `{base}`: {e}")))?;
    let mut tree = preset::tree::Node::of(&preset::PresetFile::from(&config));
    for (path, value) in overrides {
        if matches!(path.as_str(), "seed" | "version") {
            return Err(Error::input(format!(
                "{}: `{path}` cannot be swept ({})",
                file::at(label, text, path),
                if path == "seed" {
                    "the seeds come from `seeds`"
                } else {
                    "it is the file format's"
                }
            )));
        }
        tree.set(path, value)
            .map_err(|e| Error::input(format!("{}: {what}: {e}", file::at(label, text, path))))?;
    }
    // A RON error's place is in the generated preset: only its message is shown.
    let checked = preset::read_file(&tree.to_ron())
        .map_err(|e| e.message)
        .and_then(preset::validate);
    checked.map_err(|msg| {
        let first = overrides.first().map_or("", |(p, _)| p.as_str());
        Error::input(format!("{}: {what}: {msg}", file::at(label, text, first)))
    })
}

/// The trials of a run, in the range a preset's `trials` may take.
fn check_trials(trials: u64, what: &str, label: &str) -> Result<u64> {
    if (1..=10_000_000).contains(&trials) {
        Ok(trials)
    } else {
        Err(Error::input(format!(
            "{label}: {what}: trials must be in 1..=10000000, got {trials}"
        )))
    }
}

/// A file-name-safe slug of a condition name.
fn slug(name: &str) -> String {
    let mut out = String::new();
    for c in name.chars() {
        match c {
            c if c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_') => out.push(c),
            '=' => out.push('-'),
            ',' | ' ' | ':' | '/' => out.push('_'),
            _ => {}
        }
    }
    let mut s = out.trim_matches(['_', '-', '.']).to_string();
    if s.len() > 80 {
        let hash = crate::experiment::history::fnv1a(0xcbf2_9ce4_8422_2325, name.as_bytes());
        s.truncate(64);
        s = format!("{s}~{:08x}", hash as u32).replace('~', "-");
    }
    if s.is_empty() {
        s = "condition".to_string();
    }
    s
}

/// Expands a parsed sweep file into a plan, every condition validated.
pub fn expand(sweep: &SweepFile, label: &str, text: &str) -> Result<Plan> {
    let mut planned = named_conditions(sweep, label, text)?;
    if !sweep.axes.0.is_empty() {
        planned.extend(grid_conditions(sweep, label, text)?);
    }
    if planned.is_empty() {
        planned.push(base_condition(sweep, label, text)?);
    }
    check_controls(&mut planned, sweep, label)?;
    if planned.len().saturating_mul(sweep.seeds.0.len()) > file::MAX_RUNS {
        return Err(Error::input(format!(
            "{label}: more than {} runs",
            file::MAX_RUNS
        )));
    }
    let runs = run_specs(&planned, &sweep.seeds.0);
    let configs = planned.iter().map(|p| p.config.clone()).collect();
    let mut plan = Plan {
        manifest: Manifest {
            version: MANIFEST_VERSION,
            planned_by: VERSION.to_string(),
            autosave: sweep.autosave,
            report: sweep.report,
            analysis: sweep.analysis,
            conditions: planned.into_iter().map(|p| p.condition).collect(),
            runs,
        },
        configs,
    };
    let hashes: Vec<String> = plan
        .manifest
        .runs
        .iter()
        .map(|r| preset_hash(&preset::to_ron(&run_config(&plan, r))))
        .collect();
    for (r, h) in plan.manifest.runs.iter_mut().zip(hashes) {
        r.preset_fnv = Some(h);
    }
    Ok(plan)
}

/// The sweep's base preset (checked there by `SweepFile::parse` when a
/// condition has none of its own).
fn sweep_base(sweep: &SweepFile) -> String {
    sweep.base.clone().expect("checked by SweepFile::parse")
}

/// The named conditions (`conditions: [...]`), each validated.
fn named_conditions(sweep: &SweepFile, label: &str, text: &str) -> Result<Vec<Planned>> {
    let mut planned = Vec::new();
    for named in &sweep.conditions {
        let base = named.base.clone().unwrap_or_else(|| sweep_base(sweep));
        let overrides: Vec<(String, String)> = named
            .set
            .0
            .iter()
            .map(|(k, v)| (k.clone(), v.get_ron().trim().to_string()))
            .collect();
        let what = format!("condition `{}`", named.name);
        let config = configure(&base, &overrides, &what, label, text)?;
        let trials = check_trials(
            named.trials.or(sweep.trials).unwrap_or(config.trials),
            &what,
            label,
        )?;
        planned.push(Planned {
            condition: Condition {
                name: named.name.clone(),
                base,
                overrides,
                trials,
                control: named.control.clone(),
            },
            config,
        });
    }
    Ok(planned)
}

/// The grid's conditions (`axes: {...}`), every combination, the last
/// axis fastest; every value of every axis is validated alone first, so a
/// message names the axis.
fn grid_conditions(sweep: &SweepFile, label: &str, text: &str) -> Result<Vec<Planned>> {
    let base = sweep_base(sweep);
    let axes: Vec<String> = sweep.axes.0.iter().map(|(k, _)| k.clone()).collect();
    let labels = axis_labels(&axes);
    for (axis, values) in &sweep.axes.0 {
        for v in values {
            let value = v.get_ron().trim().to_string();
            let what = format!("axis `{axis}` value `{}`", file::compact(&value));
            configure(&base, &[(axis.clone(), value)], &what, label, text)?;
        }
    }
    let sizes: Vec<usize> = sweep.axes.0.iter().map(|(_, v)| v.len()).collect();
    let total: usize = sizes
        .iter()
        .try_fold(1usize, |acc, n| acc.checked_mul(*n))
        .unwrap_or(usize::MAX);
    if total.saturating_mul(sweep.seeds.0.len()) > file::MAX_RUNS {
        return Err(Error::input(format!(
            "{label}: the grid has {total} conditions x {} seeds, more than {} runs",
            sweep.seeds.0.len(),
            file::MAX_RUNS
        )));
    }
    let base_config = preset::load(&base)?;
    let mut planned = Vec::new();
    for k in 0..total {
        let overrides = grid_overrides(sweep, &sizes, k);
        let name = grid_name(&overrides, &labels, label)?;
        let what = format!("condition `{name}`");
        let config = configure(&base, &overrides, &what, label, text)?;
        let trials = check_trials(sweep.trials.unwrap_or(base_config.trials), &what, label)?;
        planned.push(Planned {
            condition: Condition {
                name,
                base: base.clone(),
                overrides,
                trials,
                control: None,
            },
            config,
        });
    }
    Ok(planned)
}

/// The overrides of the grid's combination `k` (mixed radix over the axes'
/// `sizes`, the last axis fastest).
fn grid_overrides(sweep: &SweepFile, sizes: &[usize], k: usize) -> Vec<(String, String)> {
    let mut rest = k;
    let mut picks = vec![0usize; sizes.len()];
    for (i, n) in sizes.iter().enumerate().rev() {
        picks[i] = rest % n;
        rest /= n;
    }
    sweep
        .axes
        .0
        .iter()
        .zip(&picks)
        .map(|((axis, values), &p)| (axis.clone(), values[p].get_ron().trim().to_string()))
        .collect()
}

/// A grid condition's name, `label=value,...`, checked as a name.
fn grid_name(overrides: &[(String, String)], labels: &[String], label: &str) -> Result<String> {
    let name = overrides
        .iter()
        .zip(labels)
        .map(|((_, v), l)| format!("{l}={}", file::compact(v)))
        .collect::<Vec<_>>()
        .join(",");
    file::check_name(&name).map_err(|e| {
        Error::input(format!(
            "{label}: the grid's condition {}: {e}; sweep such values as named conditions",
            file::shown(&name)
        ))
    })?;
    Ok(name)
}

/// The one condition of a sweep with neither conditions nor axes: the base
/// preset, named after it.
fn base_condition(sweep: &SweepFile, label: &str, text: &str) -> Result<Planned> {
    let base = sweep_base(sweep);
    let config = configure(&base, &[], "the base preset", label, text)?;
    file::check_name(&config.name).map_err(|e| {
        Error::input(format!(
            "{label}: the base preset's name {} names the condition: {e}",
            file::shown(&config.name)
        ))
    })?;
    let trials = check_trials(
        sweep.trials.unwrap_or(config.trials),
        "the base preset",
        label,
    )?;
    Ok(Planned {
        condition: Condition {
            name: config.name.clone(),
            base,
            overrides: Vec::new(),
            trials,
            control: None,
        },
        config,
    })
}

/// Checks that condition names are unique, and sets and checks the
/// controls: a condition's own, else the sweep's; each names another
/// condition.
fn check_controls(planned: &mut [Planned], sweep: &SweepFile, label: &str) -> Result<()> {
    let mut names = BTreeSet::new();
    if let Some(dup) = planned
        .iter()
        .find(|p| !names.insert(p.condition.name.clone()))
    {
        return Err(Error::input(format!(
            "{label}: two conditions are named `{}`",
            dup.condition.name
        )));
    }
    let known: Vec<&str> = planned.iter().map(|p| p.condition.name.as_str()).collect();
    let known = known.join(", ");
    if let Some(control) = sweep.control.as_ref().filter(|c| !names.contains(*c)) {
        return Err(Error::input(format!(
            "{label}: control: no condition is named `{control}` (the conditions: {})",
            known
        )));
    }
    for p in planned.iter_mut() {
        if p.condition.control.is_none() && sweep.control.as_ref() != Some(&p.condition.name) {
            p.condition.control.clone_from(&sweep.control);
        }
    }
    for p in planned.iter() {
        let Some(control) = &p.condition.control else {
            continue;
        };
        if control == &p.condition.name || !names.contains(control) {
            return Err(Error::input(format!(
                "{label}: condition `{}`: control: {} (the conditions: {})",
                p.condition.name,
                if control == &p.condition.name {
                    "a condition cannot be its own control".to_string()
                } else {
                    format!("no condition is named `{control}`")
                },
                known
            )));
        }
    }
    Ok(())
}

/// The runs: every condition with every seed; ids are the condition's slug
/// and the seed, indexed when slugs collide.
fn run_specs(planned: &[Planned], seeds: &[u64]) -> Vec<RunSpec> {
    let slugs: Vec<String> = planned.iter().map(|p| slug(&p.condition.name)).collect();
    let mut counts: BTreeMap<&str, usize> = BTreeMap::new();
    for s in &slugs {
        *counts.entry(s.as_str()).or_default() += 1;
    }
    let width = planned.len().to_string().len();
    let mut runs = Vec::new();
    for (i, (p, s)) in planned.iter().zip(&slugs).enumerate() {
        let stem = if counts[s.as_str()] > 1 {
            format!("c{i:0width$}-{s}")
        } else {
            s.clone()
        };
        for &seed in seeds {
            runs.push(RunSpec {
                id: format!("{stem}-seed{seed}"),
                condition: i,
                seed,
                trials: p.condition.trials,
                preset_fnv: None,
                reused_from: None,
            });
        }
    }
    runs
}

/// A run's effective preset: its condition's configuration with the
/// run's seed and trials, named after the condition.
pub fn run_config(plan: &Plan, run: &RunSpec) -> Config {
    let mut config = plan.configs[run.condition].clone();
    let condition = &plan.manifest.conditions[run.condition];
    config.seed = run.seed;
    config.trials = run.trials;
    if condition.name != config.name {
        config.name = if condition.overrides.is_empty() {
            condition.name.clone()
        } else {
            format!("{} [{}]", config.name, condition.name)
        };
    }
    config
}

#[cfg(test)]
mod tests {
    use super::*;

    fn plan(text: &str) -> Result<Plan> {
        let f = SweepFile::parse(text, "s.ron")?;
        expand(&f, "s.ron", text)
    }

    #[test]
    fn a_grid_gives_every_combination_with_readable_names_and_stable_ids() {
        let p = plan(
            r#"(base: "fig9-mme-delay100", trials: 50, seeds: [1, 2],
                axes: {"sensing.delay": [0.05, 0.1], "motor_noise": [SignalDependent(0.02), Constant(0.014)]})"#,
        )
        .unwrap();
        let names: Vec<&str> = p
            .manifest
            .conditions
            .iter()
            .map(|c| c.name.as_str())
            .collect();
        assert_eq!(
            names,
            [
                "delay=0.05,motor_noise=SignalDependent(0.02)",
                "delay=0.05,motor_noise=Constant(0.014)",
                "delay=0.1,motor_noise=SignalDependent(0.02)",
                "delay=0.1,motor_noise=Constant(0.014)",
            ]
        );
        assert_eq!(p.manifest.runs.len(), 8);
        assert_eq!(
            p.manifest.runs[1].id,
            "delay-0.05_motor_noise-SignalDependent0.02-seed2"
        );
        assert!(p.manifest.runs.iter().all(|r| r.trials == 50));
        assert_eq!(p.configs[3].sensing.delay_steps(), 10);
        assert_ne!(p.configs[0].motor_noise, p.configs[1].motor_noise);
        let c = run_config(&p, &p.manifest.runs[7]);
        assert_eq!((c.seed, c.trials), (2, 50));
        assert_eq!(
            c.name,
            "fig9-mme-delay100 [delay=0.1,motor_noise=Constant(0.014)]"
        );
    }

    #[test]
    fn named_conditions_have_their_own_bases_and_trials() {
        let p = plan(
            r#"(seeds: (1, 3), conditions: [
                (name: "fig5", base: "fig5-no-delay", trials: 10),
                (name: "c0", base: "fig9-mme-delay100", set: {"reward.criterion_weight.initial": 0.0, "reward.criterion_weight.final": 0.0}),
            ])"#,
        )
        .unwrap();
        assert_eq!(p.manifest.runs.len(), 6);
        assert_eq!(p.manifest.runs[0].id, "fig5-seed1");
        assert_eq!(p.manifest.runs[0].trials, 10);
        assert_eq!(p.manifest.runs[3].trials, 30000);
        assert_eq!(p.configs[1].reward.criterion_weight().final_(), 0.0);
    }

    #[test]
    fn bad_axes_are_named() {
        let cases = [
            (r#"(base: "fig5-no-delay", seeds: [1], axes: {"sensing.dleay": [0.1]})"#, "s.ron:1:44: axis `sensing.dleay` value `0.1`: `sensing.dleay`: `sensing` has no field `dleay`"),
            (r#"(base: "fig5-no-delay", seeds: [1], axes: {"sensing.delay": ["fast"]})"#, "axis `sensing.delay` value `\"fast\"`"),
            (r#"(base: "fig5-no-delay", seeds: [1], axes: {"sensing.delay": [-1.0]})"#, "sensing.delay"),
            (r#"(base: "fig5-no-delay", seeds: [1], axes: {"seed": [3]})"#, "cannot be swept"),
            (r#"(base: "nope", seeds: [1])"#, "base `nope`"),
            (r#"(base: "fig5-no-delay", seeds: [1], conditions: [(name: "a"), (name: "a")])"#, "two conditions are named `a`"),
        ];
        for (text, want) in cases {
            let e = plan(text).unwrap_err();
            assert_eq!(e.exit_code(), 2, "{text}");
            assert!(e.to_string().contains(want), "{text}:\n{e}\nwanted: {want}");
        }
    }

    #[test]
    fn slugs_are_file_names() {
        assert_eq!(
            slug("delay=0.1,motor_noise=Constant(0.014)"),
            "delay-0.1_motor_noise-Constant0.014"
        );
        assert_eq!(slug("((("), "condition");
        let long = "x".repeat(300);
        assert!(slug(&long).len() <= 80);
        assert!(super::super::manifest::is_safe_id(&slug("a b/c:d")));
    }
}

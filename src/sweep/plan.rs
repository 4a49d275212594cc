//! `musclelab sweep plan`: a sweep file expanded into conditions and runs,
//! every run's preset validated before anything is written, and the
//! manifest and presets written into the sweep directory.

use std::collections::{BTreeMap, BTreeSet};
use std::path::Path;

use super::file::{self, SweepFile};
use super::manifest::{
    preset_hash, run_files, Condition, Layout, Manifest, RunSpec, MANIFEST, MANIFEST_VERSION,
};
use super::splice;
use crate::config::Config;
use crate::error::{Error, Result};
use crate::files::Confined;
use crate::{files, preset};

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
    let mut ron_text = preset::to_ron(&config);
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
        ron_text = splice::set(&ron_text, path, value, &preset::OPTIONAL_FIELDS)
            .map_err(|e| Error::input(format!("{}: {what}: {e}", file::at(label, text, path))))?;
    }
    let parsed =
        preset::parse_file(&ron_text, "").and_then(|f| preset::validate(f).map_err(Error::input));
    parsed.map_err(|e| {
        let msg = e.to_string();
        // A RON error carries the place in the generated preset: drop it.
        let msg = msg.trim_start_matches(':');
        let msg = match msg.split_once(": ") {
            Some((place, rest)) if place.chars().all(|c| c.is_ascii_digit() || c == ':') => rest,
            _ => msg,
        };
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
    let mut planned: Vec<Planned> = Vec::new();
    for named in &sweep.conditions {
        let base = named
            .base
            .clone()
            .or_else(|| sweep.base.clone())
            .expect("checked by SweepFile::parse");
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
    let axes: Vec<String> = sweep.axes.0.iter().map(|(k, _)| k.clone()).collect();
    if !axes.is_empty() {
        let base = sweep.base.clone().expect("checked by SweepFile::parse");
        let labels = axis_labels(&axes);
        // Every value of every axis alone first: the message names the axis.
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
        for k in 0..total {
            // Mixed radix, the last axis fastest.
            let mut rest = k;
            let mut picks = vec![0usize; sizes.len()];
            for (i, n) in sizes.iter().enumerate().rev() {
                picks[i] = rest % n;
                rest /= n;
            }
            let overrides: Vec<(String, String)> = sweep
                .axes
                .0
                .iter()
                .zip(&picks)
                .map(|((axis, values), &p)| (axis.clone(), values[p].get_ron().trim().to_string()))
                .collect();
            let name = overrides
                .iter()
                .zip(&labels)
                .map(|((_, v), l)| format!("{l}={}", file::compact(v)))
                .collect::<Vec<_>>()
                .join(",");
            file::check_name(&name).map_err(|e| {
                Error::input(format!(
                    "{label}: the grid's condition {}: {e}; sweep such values as named conditions",
                    file::shown(&name)
                ))
            })?;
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
    }
    if planned.is_empty() {
        let base = sweep.base.clone().expect("checked by SweepFile::parse");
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
        planned.push(Planned {
            condition: Condition {
                name: config.name.clone(),
                base,
                overrides: Vec::new(),
                trials,
                control: None,
            },
            config,
        });
    }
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
    if let Some(control) = sweep.control.as_ref().filter(|c| !names.contains(*c)) {
        let known: Vec<&str> = planned.iter().map(|p| p.condition.name.as_str()).collect();
        return Err(Error::input(format!(
            "{label}: control: no condition is named `{control}` (the conditions: {})",
            known.join(", ")
        )));
    }
    // Controls: a condition's own, else the sweep's; each names another
    // condition.
    for p in &mut planned {
        if p.condition.control.is_none() && sweep.control.as_ref() != Some(&p.condition.name) {
            p.condition.control.clone_from(&sweep.control);
        }
    }
    for p in &planned {
        let Some(control) = &p.condition.control else {
            continue;
        };
        if control == &p.condition.name || !names.contains(control) {
            let known: Vec<&str> = planned.iter().map(|p| p.condition.name.as_str()).collect();
            return Err(Error::input(format!(
                "{label}: condition `{}`: control: {} (the conditions: {})",
                p.condition.name,
                if control == &p.condition.name {
                    "a condition cannot be its own control".to_string()
                } else {
                    format!("no condition is named `{control}`")
                },
                known.join(", ")
            )));
        }
    }
    if planned.len().saturating_mul(sweep.seeds.0.len()) > file::MAX_RUNS {
        return Err(Error::input(format!(
            "{label}: more than {} runs",
            file::MAX_RUNS
        )));
    }
    // Ids: the condition's slug and the seed; indexed when slugs collide.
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
        for &seed in &sweep.seeds.0 {
            runs.push(RunSpec {
                id: format!("{stem}-seed{seed}"),
                condition: i,
                seed,
                trials: p.condition.trials,
                preset_fnv: None,
            });
        }
    }
    let configs = planned.iter().map(|p| p.config.clone()).collect();
    let mut plan = Plan {
        manifest: Manifest {
            version: MANIFEST_VERSION,
            planned_by: VERSION.to_string(),
            autosave: sweep.autosave,
            report: sweep.report,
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

/// What [`write`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Written {
    New,
    /// The directory held this very sweep already: nothing was changed.
    AlreadyPlanned,
}

/// The marker a plan keeps in the directory while it writes (removed when
/// the manifest is written): the planner's `pid host`, then the entries
/// it created, one a line, so an interrupted plan is cleaned up by the next.
pub const PLANNING: &str = ".musclelab-planning";

/// What a sweep directory's commands write besides `runs/` and the
/// manifest: a directory that holds one of these already (a file of the
/// user's) is refused by `plan`, so nothing of the user's is overwritten.
pub const OUTPUTS: [&str; 10] = [
    "locks",
    "logs",
    "runs.csv",
    "conditions.csv",
    "paired.csv",
    "figures",
    "REPORT.md",
    "sweep.sbatch",
    "gather.sbatch",
    "slurm",
];

/// The entries a plan may create and so remove (the marker lists them).
const CREATED: [&str; 4] = ["runs", "locks", "logs", "sweep.ron"];

/// Refuses a directory path that holds a control character (exit code 2):
/// it would reach messages, scripts and reports.
fn check_dir_name(dir: &Path) -> Result<()> {
    let s = dir.to_string_lossy();
    if let Some(c) = s.chars().find(|c| c.is_control()) {
        return Err(Error::input(format!(
            "--out {s:?}: holds the control character {c:?}; choose a directory name without one"
        )));
    }
    Ok(())
}

/// `true` while the planner named in the marker runs on this host.
fn planner_alive(marker_text: &str) -> bool {
    let mut holder = marker_text.lines().next().unwrap_or("").split_whitespace();
    let pid = holder.next().and_then(|p| p.parse::<u32>().ok());
    let host = holder.next().unwrap_or("");
    pid.is_some_and(|pid| host == files::host() && files::pid_alive(pid))
}

/// Removes `rel` (a directory with what it holds, or a file) if present.
fn remove_entry(root: &Confined, rel: &Path) -> Result<()> {
    match root.metadata(rel) {
        Some(m) if m.is_dir() => std::fs::remove_dir_all(root.real(rel)),
        Some(_) => std::fs::remove_file(root.real(rel)),
        None => Ok(()),
    }
    .map_err(|e| {
        Error::failure(format!(
            "{}: cannot remove what an interrupted plan left: {e}",
            root.shown(rel).display()
        ))
    })
}

/// Cleans up after an interrupted plan (its marker left in the directory):
/// removes what the marker says that plan created, then the marker. The
/// marker of a planner still alive on this host is refused (exit code 2).
fn clean_interrupted(root: &Confined) -> Result<bool> {
    let marker = Path::new(PLANNING);
    let Some(text) = root.read_opt(marker, 64 << 10, "plan marker")? else {
        return Ok(false);
    };
    if planner_alive(&text) {
        return Err(Error::input(format!(
            "{}: being planned by another musclelab ({}, marker {}); wait for it to finish",
            root.dir().display(),
            text.lines().next().unwrap_or("").trim(),
            root.shown(marker).display()
        )));
    }
    for entry in text.lines().skip(1).filter(|l| CREATED.contains(l)) {
        remove_entry(root, Path::new(entry))?;
    }
    root.remove(marker)?;
    Ok(true)
}

/// Writes a plan into `dir`: every run's `preset.ron`, the sweep file's
/// text as `sweep.ron`, and the manifest last, through [`Confined`] (no link
/// followed). A directory that holds another sweep, or files a sweep would
/// write, is refused (exit code 2); one that holds this same sweep is left
/// as it is. Only what this call creates is ever removed (on a failure); a
/// `sweep.ron` already there is kept when it is this sweep's text and
/// refused otherwise. A plan that was interrupted (killed) is cleaned up and
/// made again by the same command.
pub fn write(plan: &Plan, dir: &Path, sweep_text: &str) -> Result<Written> {
    check_dir_name(dir)?;
    if std::fs::symlink_metadata(dir).is_err() {
        std::fs::create_dir_all(dir).map_err(|e| {
            Error::input(format!(
                "{}: cannot create the directory: {e}",
                dir.display()
            ))
        })?;
    }
    let root = Confined::new(dir)?;
    let marker = Path::new(PLANNING);
    if root.exists(Path::new(MANIFEST))? {
        let old = Manifest::load(dir)?;
        if old.same_sweep(&plan.manifest) {
            // A plan killed between its manifest and its marker's removal.
            if let Some(text) = root.read_opt(marker, 64 << 10, "plan marker")? {
                if !planner_alive(&text) {
                    root.remove(marker)?;
                }
            }
            return Ok(Written::AlreadyPlanned);
        }
        return Err(Error::input(format!(
            "{}: holds another sweep ({} runs of {} conditions, planned by {}); plan into a new directory",
            dir.display(),
            old.runs.len(),
            old.conditions.len(),
            old.planned_by
        )));
    }
    if clean_interrupted(&root)? {
        eprintln!(
            "musclelab: {}: an interrupted plan was cleaned up; planning again",
            dir.display()
        );
    }
    if root.metadata(Path::new("runs")).is_some() {
        return Err(Error::input(format!(
            "{}: has a runs/ directory but no {MANIFEST}: not a sweep this musclelab planned; plan into a new directory",
            dir.display()
        )));
    }
    for name in OUTPUTS {
        if let Some(m) = root.metadata(Path::new(name)) {
            let link = if m.file_type().is_symlink() {
                " (a symbolic link)"
            } else {
                ""
            };
            return Err(Error::input(format!(
                "{}: holds {name}{link}, which a sweep writes; plan into a new or empty directory",
                dir.display()
            )));
        }
    }
    let sweep_file = Path::new("sweep.ron");
    let write_sweep_file = match root.read_opt(sweep_file, files::PRESET_LIMIT, "sweep file")? {
        Some(t) if t == sweep_text => false,
        Some(_) => {
            return Err(Error::input(format!(
                "{}: exists and is not this sweep file; plan into a new or empty directory",
                root.shown(sweep_file).display()
            )))
        }
        None => true,
    };
    let mut created: Vec<&str> = vec!["runs", "locks", "logs"];
    if write_sweep_file {
        created.push("sweep.ron");
    }
    let mut marker_text = format!("{} {}\n", std::process::id(), files::host());
    for c in &created {
        marker_text.push_str(c);
        marker_text.push('\n');
    }
    root.write(marker, &marker_text).map_err(|e| {
        Error::input(format!(
            "{}: cannot write in the directory ({e})",
            dir.display()
        ))
    })?;
    let result = (|| -> Result<()> {
        for d in ["runs", "locks", "logs"] {
            root.create_dir_all(Path::new(d))?;
        }
        for run in &plan.manifest.runs {
            root.create_dir_all(&Layout::run_rel(&run.id))?;
            let config = run_config(plan, run);
            root.write(
                &Layout::run_file(&run.id, run_files::PRESET),
                preset::to_ron(&config),
            )?;
        }
        if write_sweep_file {
            root.write(sweep_file, sweep_text)?;
        }
        root.write(Path::new(MANIFEST), plan.manifest.to_json())?;
        root.remove(marker).map(drop)
    })();
    if let Err(e) = result {
        // Leave no half-planned sweep behind (a full disk): what this plan
        // created goes (and only that), so the same plan can be tried again.
        let _ = root.remove(Path::new(MANIFEST));
        for c in &created {
            let _ = remove_entry(&root, Path::new(c));
        }
        let _ = root.remove(marker);
        return Err(e);
    }
    Ok(Written::New)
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
        assert_eq!(p.configs[3].sensing.delay_steps, 10);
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
        assert_eq!(p.configs[1].reward.criterion_weight.final_, 0.0);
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

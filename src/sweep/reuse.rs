//! `musclelab sweep plan --reuse DIR...`: finished runs of other sweeps
//! taken instead of trained again, when they are the same run: the same
//! preset text (hash and bytes: condition, seed and trials), planned by
//! the same build (`planned_by`, which names the commit). Their files are
//! hard links into the new sweep where both are on one file system, else
//! copies; `result.csv` is written anew (the run's id and condition name
//! in this sweep), the `done` marker last, and the manifest records
//! `reused_from`.

use std::path::{Path, PathBuf};

use super::manifest::{run_files, Layout, Manifest, RunSpec};
use super::plan::{run_config, Plan, VERSION};
use super::{result, run_dir};
use crate::error::Result;
use crate::files::{Confined, Linked};
use crate::preset;

/// A sweep directory runs may be taken from.
pub struct Source {
    pub dir: PathBuf,
    root: Confined,
    manifest: Manifest,
}

/// The sweeps of `dirs` (each must be a sweep directory: exit code 2
/// naming it otherwise). A sweep planned by another build is kept (none of
/// its runs matches) and said on stderr.
pub fn sources(dirs: &[PathBuf]) -> Result<Vec<Source>> {
    let mut out = Vec::new();
    for dir in dirs {
        let manifest = Manifest::load(dir)?;
        if manifest.planned_by != VERSION {
            eprintln!(
                "musclelab: --reuse {}: planned by `{}`, not this build (`{VERSION}`): none of its runs is reused",
                dir.display(),
                manifest.planned_by
            );
        }
        out.push(Source {
            dir: dir.clone(),
            root: Confined::new(dir)?,
            manifest,
        });
    }
    Ok(out)
}

/// Where a run of the new sweep comes from: the source and its run.
pub struct Match {
    /// Index of the run in the new plan.
    pub run: usize,
    pub source: usize,
    pub from: RunSpec,
}

/// Whether `from`, a run of `source`, is the run `spec` of the new plan
/// whose preset text is `text`: same trials and preset hash, a finished
/// run whose preset.ron holds these very bytes, of the same build.
fn same_run(source: &Source, from: &RunSpec, spec: &RunSpec, text: &str) -> bool {
    source.manifest.planned_by == VERSION
        && from.trials == spec.trials
        && from.preset_fnv.is_some()
        && from.preset_fnv == spec.preset_fnv
        && run_dir::done(&source.root, from).unwrap_or(false)
        && Manifest::read_preset(&source.root, from).is_ok_and(|t| t == text)
        && result::read_row_of(&source.root, &from.id).is_ok_and(|(_, m)| m.is_empty())
}

/// Finds, for each run of `plan`, a finished run of the `sources` that is
/// the same run, and marks it reused in the plan's manifest.
pub fn mark(plan: &mut Plan, sources: &[Source]) -> Vec<Match> {
    let mut found = Vec::new();
    for (i, spec) in plan.manifest.runs.iter().enumerate() {
        let text = preset::to_ron(&run_config(plan, spec));
        let hit = sources.iter().enumerate().find_map(|(k, s)| {
            s.manifest
                .runs
                .iter()
                .find(|from| same_run(s, from, spec, &text))
                .map(|from| (k, from.clone()))
        });
        if let Some((source, from)) = hit {
            found.push(Match {
                run: i,
                source,
                from,
            });
        }
    }
    for m in &found {
        let from = sources[m.source].root.shown(&Layout::run_rel(&m.from.id));
        plan.manifest.runs[m.run].reused_from = Some(from.display().to_string());
    }
    found
}

/// The files of a finished run that are brought: all but its preset (the
/// plan wrote it), its result and markers (written anew), locks and temps.
fn brought(name: &str) -> bool {
    let fresh = [
        run_files::PRESET,
        run_files::RESULT,
        run_files::DONE,
        run_files::FAILED,
    ];
    !fresh.contains(&name) && !name.starts_with('.') && !name.ends_with(".lock")
}

/// Brings run `m` into the new sweep at `root` (whose presets are written):
/// its files, its result row with this sweep's id and condition, a line in
/// its log, and its `done` marker last. How many files were copied rather
/// than linked.
pub fn bring(root: &Confined, plan: &Plan, sources: &[Source], m: &Match) -> Result<usize> {
    let source = &sources[m.source];
    let spec = &plan.manifest.runs[m.run];
    let (from_dir, to_dir) = (Layout::run_rel(&m.from.id), Layout::run_rel(&spec.id));
    let mut copied = 0;
    for (name, kind) in source.root.entries(&from_dir)? {
        if kind.is_file() && brought(&name) {
            let how = root.bring(&source.root, &from_dir.join(&name), &to_dir.join(&name))?;
            copied += usize::from(how == Linked::Copy);
        }
    }
    let line = result::read_row(&source.root, &m.from.id)?;
    let mut cells: Vec<String> = result::split_line(&line)
        .iter()
        .map(|c| result::cell(c))
        .collect();
    cells[0] = result::cell(&spec.id);
    cells[1] = result::cell(&plan.manifest.conditions[spec.condition].name);
    let row = format!("{}\n{}\n", result::header(), cells.join(","));
    root.write(&Layout::run_file(&spec.id, run_files::RESULT), row)?;
    let how = if copied > 0 { "copied" } else { "linked" };
    let log = format!(
        "{} reused from {} ({how}; not trained here)\n",
        super::report::utc(now()),
        source.root.shown(&from_dir).display()
    );
    root.append(&Layout::log_rel(&spec.id), log.as_bytes())?;
    root.write(
        &Layout::run_file(&spec.id, run_files::DONE),
        format!("{}\n", spec.id),
    )?;
    Ok(copied)
}

fn now() -> u64 {
    std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map_or(0, |d| d.as_secs())
}

/// The directory a source run is in, as the user named it.
pub fn shown(sources: &[Source], m: &Match) -> PathBuf {
    sources[m.source]
        .dir
        .join(Path::new("runs").join(&m.from.id))
}

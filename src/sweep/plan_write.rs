//! `musclelab sweep plan`'s second half: a [`Plan`] written into the sweep
//! directory (every run's preset, the sweep file, the manifest last), and
//! an interrupted plan cleaned up.

use std::path::Path;

use super::manifest::{run_files, Layout, Manifest, MANIFEST};
use super::plan::{run_config, Plan};
use crate::error::{Error, Result};
use crate::files::Confined;
use crate::{files, preset};

/// What [`write`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Written {
    New,
    /// The directory held this very sweep already: nothing was changed.
    AlreadyPlanned,
}

/// What a sweep directory's commands write besides `runs/` and the
/// manifest: a directory that holds one of these already (a file of the
/// user's) is refused by `plan`, so nothing of the user's is overwritten.
pub const OUTPUTS: [&str; 11] = [
    "locks",
    "logs",
    "runs.csv",
    "conditions.csv",
    "paired.csv",
    super::fitts::CSV,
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
    files::Holder::parse(marker_text).is_some_and(|h| h.alive_here())
}

/// Removes `rel` (a directory with what it holds, or a file) if present.
fn remove_entry(root: &Confined, rel: &Path) -> Result<()> {
    root.remove_all(rel).map_err(|e| {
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
    let marker = Path::new(Layout::PLANNING);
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
    write_reusing(plan, dir, sweep_text, &|_| Ok(()))
}

/// As [`write`], with `reuse` called once every run's preset is written and
/// before the manifest (the runs `sweep plan --reuse` takes from other
/// sweeps brought in): what it brought goes with `runs/` if it fails or the
/// plan is killed.
pub fn write_reusing(
    plan: &Plan,
    dir: &Path,
    sweep_text: &str,
    reuse: &dyn Fn(&Confined) -> Result<()>,
) -> Result<Written> {
    let root = open_dir(dir)?;
    if let Some(written) = already_planned(&root, dir, plan)? {
        return Ok(written);
    }
    check_free(&root, dir)?;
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
    let marker = Path::new(Layout::PLANNING);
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
    let sweep_text = write_sweep_file.then_some(sweep_text);
    if let Err(e) = write_files(&root, plan, sweep_text, reuse) {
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

/// The sweep directory `dir`, made when absent (its name checked first).
fn open_dir(dir: &Path) -> Result<Confined> {
    check_dir_name(dir)?;
    if std::fs::symlink_metadata(dir).is_err() {
        std::fs::create_dir_all(dir).map_err(|e| {
            Error::input(format!(
                "{}: cannot create the directory: {e}",
                dir.display()
            ))
        })?;
    }
    Confined::new(dir)
}

/// `Some(AlreadyPlanned)` when `dir` holds this very sweep (a marker a
/// killed plan left after its manifest removed), `None` without a
/// manifest; another sweep's manifest is an error (exit code 2).
fn already_planned(root: &Confined, dir: &Path, plan: &Plan) -> Result<Option<Written>> {
    if !root.exists(Path::new(MANIFEST))? {
        return Ok(None);
    }
    let old = Manifest::load(dir)?;
    if old.same_sweep(&plan.manifest) {
        // A plan killed between its manifest and its marker's removal.
        let marker = Path::new(Layout::PLANNING);
        if let Some(text) = root.read_opt(marker, 64 << 10, "plan marker")? {
            if !planner_alive(&text) {
                root.remove(marker)?;
            }
        }
        return Ok(Some(Written::AlreadyPlanned));
    }
    Err(Error::input(format!(
        "{}: holds another sweep ({} runs of {} conditions, planned by {}); plan into a new directory",
        dir.display(),
        old.runs.len(),
        old.conditions.len(),
        old.planned_by
    )))
}

/// Cleans up an interrupted plan, then refuses (exit code 2) a directory
/// that holds `runs/` or any of [`OUTPUTS`].
fn check_free(root: &Confined, dir: &Path) -> Result<()> {
    if clean_interrupted(root)? {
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
    Ok(())
}

/// The directories, every run's preset, the sweep file (when `sweep_text`
/// is to be written) and the manifest, then the marker removed.
fn write_files(
    root: &Confined,
    plan: &Plan,
    sweep_text: Option<&str>,
    reuse: &dyn Fn(&Confined) -> Result<()>,
) -> Result<()> {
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
    reuse(root)?;
    if let Some(text) = sweep_text {
        root.write(Path::new("sweep.ron"), text)?;
    }
    root.write(Path::new(MANIFEST), plan.manifest.to_json())?;
    root.remove(Path::new(Layout::PLANNING)).map(drop)
}

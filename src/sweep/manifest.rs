//! The manifest of a planned sweep (`DIR/manifest.json`): its conditions
//! (base preset and overrides), and every run with its stable id, seed and
//! trials. Each run's full effective preset is `DIR/runs/<id>/preset.ron`.

use std::path::{Path, PathBuf};

use serde::{Deserialize, Serialize};

use super::file::{Analysis, Report, MAX_RUNS};
use crate::error::{Error, Result};
use crate::experiment::history::{fnv1a, EMPTY_HASH};
use crate::files::{Confined, PRESET_LIMIT};

/// The manifest's format version.
pub const MANIFEST_VERSION: u32 = 1;
/// The manifest's file name in a sweep directory.
pub const MANIFEST: &str = "manifest.json";

/// A condition: a base preset with overrides.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Condition {
    /// Readable name (`delay=0.1,motor_noise=Constant(0.014)`, or a named
    /// condition's own).
    pub name: String,
    /// Preset name or path.
    pub base: String,
    /// `(field path, RON value)`, in the order applied.
    pub overrides: Vec<(String, String)>,
    pub trials: u64,
    /// The condition this one is compared with, seed by seed (its own
    /// `control`, else the sweep's; none for the control itself).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub control: Option<String>,
}

/// One run: a condition and a seed.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct RunSpec {
    /// Stable id, also the run's directory under `runs/`.
    pub id: String,
    /// Index into the conditions.
    pub condition: usize,
    pub seed: u64,
    pub trials: u64,
    /// The FNV-1a hash (16 hex digits) of the run's `preset.ron` as planned:
    /// a preset edited after the plan is refused. `None` in manifests of
    /// musclelabs that did not record it (their presets are not checked).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub preset_fnv: Option<String>,
    /// Where the run's results were taken from by `sweep plan --reuse`
    /// (`DIR/runs/<id>` of another sweep of the same build), instead of
    /// training it; `None` for a run trained here.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reused_from: Option<String>,
}

/// The hash [`RunSpec::preset_fnv`] records of a preset's text.
pub fn preset_hash(text: &str) -> String {
    format!("{:016x}", fnv1a(EMPTY_HASH, text.as_bytes()))
}

/// The most trials a run may have (as a preset).
pub const MAX_TRIALS: u64 = 10_000_000;

/// A planned sweep.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    pub version: u32,
    /// The musclelab that planned it (results are those of its numerics).
    pub planned_by: String,
    /// Trials between autosaves of a run's checkpoint.
    pub autosave: u64,
    pub report: Report,
    /// The sweep file's `analysis` (absent when it has none).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub analysis: Option<Analysis>,
    pub conditions: Vec<Condition>,
    pub runs: Vec<RunSpec>,
}

impl Manifest {
    /// The same sweep (conditions, runs and settings), whoever planned it.
    pub fn same_sweep(&self, other: &Manifest) -> bool {
        self.autosave == other.autosave
            && self.report == other.report
            && self.analysis == other.analysis
            && self.conditions == other.conditions
            && self.runs.len() == other.runs.len()
            && self.runs.iter().zip(&other.runs).all(|(a, b)| {
                let hashes_agree = match (&a.preset_fnv, &b.preset_fnv) {
                    (Some(x), Some(y)) => x == y,
                    _ => true,
                };
                a.id == b.id
                    && a.condition == b.condition
                    && a.seed == b.seed
                    && a.trials == b.trials
                    && hashes_agree
            })
    }

    pub fn to_json(&self) -> String {
        let mut text = serde_json::to_string_pretty(self).expect("a manifest serialises");
        text.push('\n');
        text
    }

    /// Loads `dir`'s manifest (exit code 2 when there is none, it is not
    /// one, or it is not a valid one: [`check`](Self::check)).
    pub fn load(dir: &Path) -> Result<Manifest> {
        let root = Confined::new(dir).map_err(|e| {
            Error::input(format!(
                "{e} (not a sweep directory; plan one with `musclelab sweep plan SWEEP.ron --out {}`)",
                dir.display()
            ))
        })?;
        let rel = Path::new(MANIFEST);
        let path = root.shown(rel);
        let Some(text) = root.read_opt(rel, 64 << 20, "sweep manifest")? else {
            if root.metadata(Path::new(Layout::PLANNING)).is_some() {
                return Err(Error::input(format!(
                    "{}: a plan that was interrupted before it wrote {MANIFEST}: run the same \
                     `musclelab sweep plan SWEEP.ron --out {}` again (it cleans up and plans)",
                    dir.display(),
                    super::shell::quote_path(dir)
                )));
            }
            return Err(Error::input(format!(
                "{}: not a sweep directory (no {MANIFEST}; plan one with `musclelab sweep plan SWEEP.ron --out {}`)",
                dir.display(),
                super::shell::quote_path(dir)
            )));
        };
        let manifest: Manifest = serde_json::from_str(&text).map_err(|e| {
            Error::input(format!(
                "{}:{}:{}: not a sweep manifest: {e}",
                path.display(),
                e.line(),
                e.column()
            ))
        })?;
        if manifest.version != MANIFEST_VERSION {
            return Err(Error::input(format!(
                "{}: manifest version {} (this musclelab reads version {MANIFEST_VERSION})",
                path.display(),
                manifest.version
            )));
        }
        manifest.check().map_err(|why| {
            Error::input(format!("{}: {why}; plan the sweep again", path.display()))
        })?;
        Ok(manifest)
    }

    /// Checks what `sweep plan` guarantees of a manifest, as a preset is
    /// checked: autosave at least 1, trials in 1..=[`MAX_TRIALS`], at most
    /// [`MAX_RUNS`] runs, run ids unique and plain path components, each
    /// run's condition in range, condition names unique and every control
    /// an existing condition. The error says which field of which run.
    pub fn check(&self) -> std::result::Result<(), String> {
        self.check_text()?;
        if self.autosave == 0 {
            return Err("`autosave` is 0; it must be at least 1 trial".into());
        }
        if self.runs.len() > MAX_RUNS {
            return Err(format!(
                "{} runs, more than the {MAX_RUNS} a sweep may have",
                self.runs.len()
            ));
        }
        self.check_conditions()?;
        let mut ids = std::collections::HashSet::new();
        for (i, r) in self.runs.iter().enumerate() {
            self.check_run(i, r, &mut ids)?;
        }
        Ok(())
    }

    /// No control character in `planned_by`, a condition's `base` or an
    /// override's path; none but line breaks and tabs in an override's
    /// value (a RON value may span lines).
    fn check_text(&self) -> std::result::Result<(), String> {
        let plain = |what: &str, text: &str| {
            if text.chars().any(char::is_control) {
                Err(format!(
                    "{what} {}: holds a control character",
                    super::file::shown(text)
                ))
            } else {
                Ok(())
            }
        };
        plain("`planned_by`", &self.planned_by)?;
        for (i, c) in self.conditions.iter().enumerate() {
            plain(&format!("condition {i}: `base`"), &c.base)?;
            for (path, value) in &c.overrides {
                plain(&format!("condition {i}: an override"), path)?;
                let escapes = value
                    .chars()
                    .any(|ch| ch.is_control() && !matches!(ch, '\n' | '\r' | '\t'));
                if escapes {
                    return Err(format!(
                        "condition {i}: the override of `{path}` holds a control character"
                    ));
                }
            }
        }
        Ok(())
    }

    /// Every condition's name and control a valid name, the names unique,
    /// trials in 1..=[`MAX_TRIALS`]; then every control a condition of
    /// this sweep.
    fn check_conditions(&self) -> std::result::Result<(), String> {
        let mut names = std::collections::HashSet::new();
        for (i, c) in self.conditions.iter().enumerate() {
            super::file::check_name(&c.name)
                .map_err(|e| format!("condition {i}: {}: {e}", super::file::shown(&c.name)))?;
            if let Some(k) = &c.control {
                super::file::check_name(k).map_err(|e| {
                    format!("condition {i}: control {}: {e}", super::file::shown(k))
                })?;
            }
            if !names.insert(c.name.as_str()) {
                return Err(format!(
                    "condition {i}: the name `{}` is used twice",
                    c.name
                ));
            }
            if !(1..=MAX_TRIALS).contains(&c.trials) {
                return Err(format!(
                    "condition `{}`: `trials` is {}; it must be in 1..={MAX_TRIALS}",
                    c.name, c.trials
                ));
            }
        }
        for c in &self.conditions {
            if let Some(k) = &c.control {
                if !names.contains(k.as_str()) {
                    return Err(format!(
                        "condition `{}`: its `control` `{k}` is not a condition of this sweep",
                        c.name
                    ));
                }
            }
        }
        Ok(())
    }

    /// Run `i`, `r`: its id a plain name not in `ids` (the ids before it;
    /// added), its condition in range, its trials in 1..=[`MAX_TRIALS`],
    /// its preset hash (if any) 16 hex digits.
    fn check_run<'a>(
        &self,
        i: usize,
        r: &'a RunSpec,
        ids: &mut std::collections::HashSet<&'a str>,
    ) -> std::result::Result<(), String> {
        if !is_safe_id(&r.id) {
            return Err(format!(
                "run {i}: the id {:?} is not a plain name (letters, digits, `.`, `-`, `_`)",
                r.id
            ));
        }
        if !ids.insert(r.id.as_str()) {
            return Err(format!("run {i}: the id `{}` is used twice", r.id));
        }
        if r.condition >= self.conditions.len() {
            return Err(format!(
                "run `{}`: `condition` is {}, but there are {} conditions",
                r.id,
                r.condition,
                self.conditions.len()
            ));
        }
        if !(1..=MAX_TRIALS).contains(&r.trials) {
            return Err(format!(
                "run `{}`: `trials` is {}; it must be in 1..={MAX_TRIALS}",
                r.id, r.trials
            ));
        }
        if r.reused_from
            .as_deref()
            .is_some_and(|t| t.chars().any(char::is_control))
        {
            return Err(format!(
                "run `{}`: `reused_from` holds a control character",
                r.id
            ));
        }
        if let Some(h) = &r.preset_fnv {
            if h.len() != 16 || !h.chars().all(|c| c.is_ascii_hexdigit()) {
                return Err(format!(
                    "run `{}`: `preset_fnv` {h:?} is not 16 hex digits",
                    r.id
                ));
            }
        }
        Ok(())
    }

    /// Checks run `spec`'s preset text against the hash the plan recorded
    /// (exit code 2 naming the file when it was edited since); a manifest
    /// without hashes checks nothing.
    pub fn check_preset(root: &Confined, spec: &RunSpec, text: &str) -> Result<()> {
        match &spec.preset_fnv {
            Some(planned) if *planned != preset_hash(text) => Err(Error::input(format!(
                "{}: edited after `sweep plan` (its hash is not the one {MANIFEST} recorded): \
                 the run would not be the planned condition and seed; restore it, or plan a new sweep",
                root.shown(&Layout::run_file(&spec.id, run_files::PRESET)).display()
            ))),
            _ => Ok(()),
        }
    }

    /// Reads run `spec`'s preset (a regular file, never followed) and
    /// checks it against the plan ([`check_preset`](Self::check_preset)).
    pub fn read_preset(root: &Confined, spec: &RunSpec) -> Result<String> {
        let rel = Layout::run_file(&spec.id, run_files::PRESET);
        let text = root.read(&rel, PRESET_LIMIT, "preset")?;
        Self::check_preset(root, spec, &text)?;
        Ok(text)
    }
}

/// An id that is one plain path component.
pub fn is_safe_id(id: &str) -> bool {
    !id.is_empty()
        && id != "."
        && id != ".."
        && id
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || matches!(c, '.' | '-' | '_'))
}

/// Where a sweep keeps what it writes.
#[derive(Clone, Debug)]
pub struct Layout {
    pub dir: PathBuf,
}

impl Layout {
    /// The marker a plan keeps in the directory while it writes (removed
    /// when the manifest is written): the planner's `pid host`, then the
    /// entries it created, one a line, so an interrupted plan is cleaned up
    /// by the next.
    pub const PLANNING: &'static str = ".musclelab-planning";

    pub fn new(dir: &Path) -> Self {
        Layout {
            dir: dir.to_path_buf(),
        }
    }
    pub fn run_dir(&self, id: &str) -> PathBuf {
        self.dir.join("runs").join(id)
    }
    pub fn lock(&self, id: &str) -> PathBuf {
        self.dir.join("locks").join(format!("{id}.lock"))
    }
    pub fn log(&self, id: &str) -> PathBuf {
        self.dir.join("logs").join(format!("{id}.log"))
    }
    /// `runs/<id>/<name>`, relative to the sweep directory.
    pub fn run_file(id: &str, name: &str) -> PathBuf {
        Path::new("runs").join(id).join(name)
    }
    /// `runs/<id>`, relative to the sweep directory.
    pub fn run_rel(id: &str) -> PathBuf {
        Path::new("runs").join(id)
    }
    /// `locks/<id>.lock`, relative to the sweep directory.
    pub fn lock_rel(id: &str) -> PathBuf {
        Path::new("locks").join(format!("{id}.lock"))
    }
    /// `logs/<id>.log`, relative to the sweep directory.
    pub fn log_rel(id: &str) -> PathBuf {
        Path::new("logs").join(format!("{id}.log"))
    }
}

/// The files of a run directory.
pub mod run_files {
    pub const PRESET: &str = "preset.ron";
    pub const CHECKPOINT: &str = "checkpoint.ckpt";
    pub const METRICS: &str = "metrics.csv";
    pub const GREEDY: &str = "greedy.csv";
    pub const PATH: &str = "path.csv";
    pub const CURVES: &str = "curves.csv";
    pub const RESULT: &str = "result.csv";
    pub const FAILED: &str = "failed";
    /// The completion marker, written last.
    pub const DONE: &str = "done";
}

#[cfg(test)]
mod tests {
    use super::*;

    fn manifest() -> Manifest {
        let run = |id: &str, seed| RunSpec {
            id: id.into(),
            condition: 0,
            seed,
            trials: 20,
            preset_fnv: Some(preset_hash("(version: 1)")),
            reused_from: None,
        };
        Manifest {
            version: MANIFEST_VERSION,
            planned_by: "test".into(),
            autosave: 10,
            report: Report::Conditions,
            analysis: None,
            conditions: vec![Condition {
                name: "c".into(),
                base: "fig5-no-delay".into(),
                overrides: Vec::new(),
                trials: 20,
                control: None,
            }],
            runs: vec![run("a", 1), run("b", 2)],
        }
    }

    /// An edit of a manifest.
    type Forgery = fn(&mut Manifest);

    #[test]
    fn a_planned_manifest_passes_and_each_forgery_is_named() {
        assert_eq!(manifest().check(), Ok(()));
        let cases: [(Forgery, &str); 7] = [
            (|m| m.autosave = 0, "`autosave` is 0"),
            (|m| m.runs[0].trials = u64::MAX, "run `a`: `trials`"),
            (|m| m.runs[1].id = "a".into(), "`a` is used twice"),
            (|m| m.runs[1].condition = 3, "run `b`: `condition` is 3"),
            (|m| m.runs[1].id = "..".into(), "not a plain name"),
            (
                |m| m.conditions[0].control = Some("x".into()),
                "`control` `x`",
            ),
            (|m| m.runs[0].preset_fnv = Some("zz".into()), "`preset_fnv`"),
        ];
        for (forge, says) in cases {
            let mut m = manifest();
            forge(&mut m);
            let e = m.check().unwrap_err();
            assert!(e.contains(says), "{e}");
        }
    }

    #[test]
    fn a_manifest_without_hashes_is_the_same_sweep_and_serialises_without_them() {
        let new = manifest();
        let mut old = manifest();
        for r in &mut old.runs {
            r.preset_fnv = None;
        }
        assert!(old.same_sweep(&new) && new.same_sweep(&old));
        assert!(!old.to_json().contains("preset_fnv"));
        let back: Manifest = serde_json::from_str(&old.to_json()).unwrap();
        assert_eq!(back, old);
        let mut other = manifest();
        other.runs[0].preset_fnv = Some(preset_hash("(version: 1, seed: 2)"));
        assert!(!other.same_sweep(&new));
    }
}

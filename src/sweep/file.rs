//! The sweep file (RON): a base preset, the seeds, the trial budget, and
//! the conditions, as a grid of axes and/or a list of named overrides.
//!
//! ```ron
//! (
//!     base: "fig9-mme-delay100",
//!     trials: 30000,
//!     seeds: [1, 2, 3, 4, 5],            // or a range: (1, 10)
//!     axes: {
//!         "sensing.delay": [0.05, 0.1, 0.2],
//!         "motor_noise": [SignalDependent(0.02), Constant(0.014)],
//!     },
//!     conditions: [],
//! )
//! ```
//!
//! Values stay RON text ([`RawValue`]) until they are set in a preset's
//! tree and parsed with the field's own type (`crate::preset::tree`).

use std::fmt;

use ron::value::RawValue;
use serde::de::{self, Deserializer, MapAccess, Visitor};
use serde::Deserialize;

use crate::error::{Error, Result};
use crate::preset;

/// A field path and the RON text of its value.
pub type Override = (String, String);

/// What a sweep's report decides on: the conditions' statistics only, or
/// also the paper's claims (the built-in sweep of `reproduce`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize, serde::Serialize)]
pub enum Report {
    #[default]
    Conditions,
    PaperClaims,
}

/// An analysis `sweep gather` makes across the conditions, beside the
/// tables (`analysis: Fitts` in the sweep file).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Deserialize, serde::Serialize)]
pub enum Analysis {
    /// Fitts' law: per group of conditions that differ only in the goal
    /// (`task.goal`, `task.goal_radius`), the least-squares line of the
    /// runs' movement time on the index of difficulty (`sweep/fitts.rs`).
    Fitts,
}

/// A named condition: overrides of its own base (or the sweep's).
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedCondition {
    pub name: String,
    /// Preset name or path (default: the sweep's `base`).
    #[serde(default)]
    pub base: Option<String>,
    /// Trials (default: the sweep's `trials`, else the base preset's).
    #[serde(default)]
    pub trials: Option<u64>,
    #[serde(default)]
    pub set: Ordered<Box<RawValue>>,
    /// The condition this one is compared with, seed by seed (default:
    /// the sweep's `control`).
    #[serde(default)]
    pub control: Option<String>,
}

/// The sweep file as written.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepFile {
    /// Preset name or path.
    #[serde(default)]
    pub base: Option<String>,
    #[serde(default)]
    pub trials: Option<u64>,
    pub seeds: Seeds,
    #[serde(default)]
    pub axes: Ordered<Vec<Box<RawValue>>>,
    #[serde(default)]
    pub conditions: Vec<NamedCondition>,
    /// Trials between autosaves of every run's checkpoint.
    #[serde(default = "default_autosave")]
    pub autosave: u64,
    #[serde(default)]
    pub report: Report,
    /// The condition every other is compared with, seed by seed (a
    /// condition's name); the report then has the paired differences.
    #[serde(default)]
    pub control: Option<String>,
    /// An analysis across the conditions made by `sweep gather` (none by
    /// default).
    #[serde(default)]
    pub analysis: Option<Analysis>,
}

fn default_autosave() -> u64 {
    500
}

/// The seeds: a list `[1, 2, 5]` or an inclusive range `(1, 10)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Seeds(pub Vec<u64>);

impl<'de> Deserialize<'de> for Seeds {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        let raw = Box::<RawValue>::deserialize(d)?;
        let text = raw.get_ron().trim_start();
        if text.starts_with('[') {
            let list: Vec<u64> = raw.into_rust().map_err(de::Error::custom)?;
            Ok(Seeds(list))
        } else if text.starts_with('(') {
            let (a, b): (u64, u64) = raw.into_rust().map_err(de::Error::custom)?;
            if a > b {
                return Err(de::Error::custom(format!(
                    "seeds: the range ({a}, {b}) is empty (first > last)"
                )));
            }
            if b - a >= 100_000 {
                return Err(de::Error::custom("seeds: at most 100,000 seeds"));
            }
            Ok(Seeds((a..=b).collect()))
        } else {
            Err(de::Error::custom(
                "seeds: a list like [1, 2, 3] or an inclusive range like (1, 10)",
            ))
        }
    }
}

/// A RON map with string keys, kept in the order written.
#[derive(Clone, Debug)]
pub struct Ordered<V>(pub Vec<(String, V)>);

impl<V> Default for Ordered<V> {
    fn default() -> Self {
        Ordered(Vec::new())
    }
}

impl<'de, V: Deserialize<'de>> Deserialize<'de> for Ordered<V> {
    fn deserialize<D: Deserializer<'de>>(d: D) -> std::result::Result<Self, D::Error> {
        struct Walk<V>(std::marker::PhantomData<V>);
        impl<'de, V: Deserialize<'de>> Visitor<'de> for Walk<V> {
            type Value = Ordered<V>;
            fn expecting(&self, f: &mut fmt::Formatter) -> fmt::Result {
                f.write_str("a map { \"section.field\": value, ... }")
            }
            fn visit_map<A: MapAccess<'de>>(
                self,
                mut map: A,
            ) -> std::result::Result<Self::Value, A::Error> {
                let mut out: Vec<(String, V)> = Vec::new();
                while let Some(key) = map.next_key::<String>()? {
                    if out.iter().any(|(k, _)| *k == key) {
                        return Err(de::Error::custom(format!("`{key}` is given twice")));
                    }
                    let value = map.next_value::<V>()?;
                    out.push((key, value));
                }
                Ok(Ordered(out))
            }
        }
        d.deserialize_map(Walk(std::marker::PhantomData))
    }
}

/// The largest number of runs a sweep may plan.
pub const MAX_RUNS: usize = 100_000;

/// The longest condition name, in characters.
pub const MAX_NAME: usize = 200;

/// Checks a condition's name: 1 to [`MAX_NAME`] printable ASCII characters
/// (letters, digits, spaces, punctuation), not starting or ending with a
/// space. Every output carries such a name as it is: CSV cells (quoted when
/// they hold a comma or a quote), SVG text, Markdown tables, a terminal.
/// `Err` says what is wrong, for a message that names the condition.
pub fn check_name(name: &str) -> std::result::Result<(), String> {
    if name.is_empty() {
        return Err("a condition's name cannot be empty".into());
    }
    if let Some(c) = name.chars().find(|c| !(' '..='~').contains(c)) {
        return Err(format!(
            "a condition's name may hold only printable ASCII characters (letters, digits, spaces, punctuation), not {c:?}"
        ));
    }
    if name.starts_with(' ') || name.ends_with(' ') {
        return Err("a condition's name cannot start or end with a space".into());
    }
    if name.len() > MAX_NAME {
        return Err(format!(
            "a condition's name may have at most {MAX_NAME} characters, not {}",
            name.len()
        ));
    }
    Ok(())
}

/// A name shown in a message: quoted, with anything unprintable escaped.
pub fn shown(name: &str) -> String {
    let short: String = name.chars().take(MAX_NAME).collect();
    let more = if short.len() < name.len() { "..." } else { "" };
    format!("{short:?}{more}")
}

impl SweepFile {
    /// Parses sweep text; `label` names its source in messages
    /// (`label:line:col: message` for RON errors).
    pub fn parse(text: &str, label: &str) -> Result<SweepFile> {
        let text = preset::strip_bom(text);
        // `base: "x"`, not `base: Some("x")`.
        let options = ron::Options::default()
            .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME);
        let file: SweepFile = options
            .from_str(text)
            .map_err(|e| Error::input(preset::ron_error(label, text, &e)))?;
        if file.seeds.0.is_empty() {
            return Err(Error::input(format!(
                "{label}: seeds: give at least one seed"
            )));
        }
        let mut seen = std::collections::BTreeSet::new();
        if let Some(dup) = file.seeds.0.iter().find(|s| !seen.insert(**s)) {
            return Err(Error::input(format!(
                "{label}: seeds: seed {dup} is given twice"
            )));
        }
        if file.trials == Some(0) || file.conditions.iter().any(|c| c.trials == Some(0)) {
            return Err(Error::input(format!("{label}: trials must be at least 1")));
        }
        if file.autosave == 0 {
            return Err(Error::input(format!(
                "{label}: autosave must be at least 1 trial"
            )));
        }
        for (axis, values) in &file.axes.0 {
            if values.is_empty() {
                return Err(Error::input(format!(
                    "{}: axis `{axis}` has no values",
                    at(label, text, axis)
                )));
            }
        }
        for c in &file.conditions {
            check_name(&c.name).map_err(|e| {
                Error::input(format!(
                    "{}: condition {}: {e}",
                    at(label, text, &c.name),
                    shown(&c.name)
                ))
            })?;
        }
        if let Some(control) = &file.control {
            check_name(control)
                .map_err(|e| Error::input(format!("{label}: control {}: {e}", shown(control))))?;
        }
        let planned = runs_planned(&file);
        if planned > MAX_RUNS as u128 {
            return Err(Error::input(format!(
                "{label}: {planned} runs ({} conditions x {} seeds), more than the {MAX_RUNS} a sweep may plan",
                planned / file.seeds.0.len().max(1) as u128,
                file.seeds.0.len()
            )));
        }
        if file.base.is_none() {
            if let Some(c) = file.conditions.iter().find(|c| c.base.is_none()) {
                return Err(Error::input(format!(
                    "{label}: condition `{}` has no base and the sweep has no `base`",
                    c.name
                )));
            }
            if !file.axes.0.is_empty() {
                return Err(Error::input(format!(
                    "{label}: the axes need a `base` preset"
                )));
            }
            if file.conditions.is_empty() {
                return Err(Error::input(format!(
                    "{label}: give a `base` preset, or `conditions` with their own bases"
                )));
            }
        }
        Ok(file)
    }
}

/// The runs a parsed sweep file plans: (the grid's conditions, or one when
/// it has no axes and no named conditions, plus the named ones) x seeds;
/// counted before any value is checked, without overflow.
fn runs_planned(file: &SweepFile) -> u128 {
    let grid = if file.axes.0.is_empty() {
        0
    } else {
        file.axes
            .0
            .iter()
            .fold(1u128, |acc, (_, v)| acc.saturating_mul(v.len() as u128))
    };
    let conditions = (grid + file.conditions.len() as u128).max(1);
    conditions.saturating_mul(file.seeds.0.len() as u128)
}

/// `label:line:col` of the first mention of `"key"` in `text` (just
/// `label` when it is not found), for messages about an axis or a field.
pub fn at(label: &str, text: &str, key: &str) -> String {
    let quoted = format!("\"{key}\"");
    match text.find(&quoted) {
        Some(i) => {
            let before = &text[..i];
            let line = before.matches('\n').count() + 1;
            let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            format!("{label}:{line}:{col}")
        }
        None => label.to_string(),
    }
}

/// The RON text of a value, on one line, without the spaces RON ignores
/// (for condition names).
pub fn compact(ron: &str) -> String {
    let mut out = String::new();
    let mut in_string = false;
    let mut escaped = false;
    for c in ron.trim().chars() {
        if in_string {
            out.push(c);
            if escaped {
                escaped = false;
            } else if c == '\\' {
                escaped = true;
            } else if c == '"' {
                in_string = false;
            }
            continue;
        }
        match c {
            '"' => {
                in_string = true;
                out.push(c);
            }
            c if c.is_whitespace() => {}
            ',' => out.push_str(", "),
            c => out.push(c),
        }
    }
    out.replace(", )", ")")
        .replace(", ]", "]")
        .replace(", }", "}")
        .trim_end_matches(", ")
        .to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    const EXAMPLE: &str = r#"(
        base: "fig9-mme-delay100",
        trials: 300,
        seeds: (1, 3),
        axes: {
            "sensing.delay": [0.05, 0.1],
            "motor_noise": [SignalDependent(0.02), Constant( 0.014 )],
        },
    )"#;

    #[test]
    fn a_sweep_file_parses_in_order() {
        let f = SweepFile::parse(EXAMPLE, "s.ron").unwrap();
        assert_eq!(f.seeds, Seeds(vec![1, 2, 3]));
        assert_eq!(f.trials, Some(300));
        let axes: Vec<&str> = f.axes.0.iter().map(|(k, _)| k.as_str()).collect();
        assert_eq!(axes, ["sensing.delay", "motor_noise"]);
        let noise: Vec<String> = f.axes.0[1].1.iter().map(|v| compact(v.get_ron())).collect();
        assert_eq!(noise, ["SignalDependent(0.02)", "Constant(0.014)"]);
        assert_eq!(f.autosave, 500);
        assert_eq!(f.report, Report::Conditions);
    }

    #[test]
    fn bad_sweep_files_are_refused_with_a_place() {
        let bad = [
            ("(base: \"x\", seeds: [])", "at least one seed"),
            ("(base: \"x\", seeds: [1, 1])", "seed 1 is given twice"),
            ("(base: \"x\", seeds: (5, 2))", "empty"),
            ("(base: \"x\", seeds: 3)", "a list like"),
            (
                "(base: \"x\", seeds: [1], axes: {\"a\": []})",
                "s.ron:1:32: axis `a` has no values",
            ),
            ("(base: \"x\", seeds: [1], colour: 3)", "s.ron:1:25"),
            ("(seeds: [1], axes: {\"a\": [1]})", "need a `base`"),
            ("(seeds: [1])", "give a `base`"),
            ("(base: \"x\", seeds: [1], trials: 0)", "at least 1"),
            (
                "(base: \"x\", seeds: [1], axes: {\"a\": [1], \"a\": [2]})",
                "given twice",
            ),
        ];
        for (text, want) in bad {
            let e = SweepFile::parse(text, "s.ron").unwrap_err();
            assert_eq!(e.exit_code(), 2);
            assert!(e.to_string().contains(want), "{text}: {e}");
        }
    }

    #[test]
    fn compact_values_keep_strings_whole() {
        assert_eq!(compact(" Constant( 0.014 ) "), "Constant(0.014)");
        assert_eq!(compact("[1,2 ,3]"), "[1, 2, 3]");
        assert_eq!(compact("(a: 1,\n b: \"x y\",)"), "(a:1, b:\"x y\")");
    }
}

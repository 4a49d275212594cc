//! Presets: the RON files of `presets/` (embedded in the binary), parsed
//! into the file types of [`file`] and validated into a
//! [`Config`](crate::config::Config) that cannot hold bad values.

pub mod file;
mod names;
pub mod tree;
mod validate;
mod write;

use std::path::Path;

pub use file::{PresetFile, PRESET_VERSION};
pub use validate::validate;
pub use write::without_raw_identifiers;

use crate::config::Config;
use crate::error::{Error, Result};

/// The preset `musclelab` opens when none is named.
pub const DEFAULT_PRESET: &str = "fig7-delay200-model";

/// The presets shipped in `presets/`, embedded: `(name, RON text)`.
pub const EMBEDDED: &[(&str, &str)] = &[
    (
        "fig5-no-delay",
        include_str!("../../presets/fig5-no-delay.ron"),
    ),
    (
        "fig6-delay50-nomodel",
        include_str!("../../presets/fig6-delay50-nomodel.ron"),
    ),
    (
        "fig6-delay100-nomodel",
        include_str!("../../presets/fig6-delay100-nomodel.ron"),
    ),
    (
        "fig6-delay200-nomodel",
        include_str!("../../presets/fig6-delay200-nomodel.ron"),
    ),
    (
        "fig7-delay200-model",
        include_str!("../../presets/fig7-delay200-model.ron"),
    ),
    (
        "fig9-mme-delay100",
        include_str!("../../presets/fig9-mme-delay100.ron"),
    ),
    (
        "fig9-mme-delay100-c0",
        include_str!("../../presets/fig9-mme-delay100-c0.ron"),
    ),
    (
        "fig11-constant-noise",
        include_str!("../../presets/fig11-constant-noise.ron"),
    ),
    (
        "curl-adaptation",
        include_str!("../../presets/curl-adaptation.ron"),
    ),
    (
        "unknown-delay50",
        include_str!("../../presets/unknown-delay50.ron"),
    ),
    (
        "unknown-delay100",
        include_str!("../../presets/unknown-delay100.ron"),
    ),
    (
        "unknown-delay200",
        include_str!("../../presets/unknown-delay200.ron"),
    ),
    (
        "unknown-delay-change",
        include_str!("../../presets/unknown-delay-change.ron"),
    ),
    (
        "centre-out-8",
        include_str!("../../presets/centre-out-8.ron"),
    ),
    (
        "centre-out-8-delay100-model",
        include_str!("../../presets/centre-out-8-delay100-model.ron"),
    ),
    (
        "curl-centre-out",
        include_str!("../../presets/curl-centre-out.ron"),
    ),
];

/// Where a preset's text came from, for messages.
fn source_label(spec: &str, embedded: bool) -> String {
    if embedded {
        format!("preset `{spec}`")
    } else {
        spec.to_string()
    }
}

/// The RON text of an embedded preset.
pub fn embedded(name: &str) -> Option<&'static str> {
    EMBEDDED.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Loads a preset by embedded name or by path, and validates it.
pub fn load(spec: &str) -> Result<Config> {
    let (text, label) = match embedded(spec) {
        Some(text) => (text.to_string(), source_label(spec, true)),
        None => {
            let path = Path::new(spec);
            if !path.exists() {
                let names: Vec<&str> = EMBEDDED.iter().map(|(n, _)| *n).collect();
                return Err(Error::input(format!(
                    "no preset named `{spec}` and no file at that path (presets: {})",
                    names.join(", ")
                )));
            }
            let text = crate::files::read_bounded(path, crate::files::PRESET_LIMIT, "preset")?;
            (text, source_label(spec, false))
        }
    };
    parse(&text, &label)
}

/// Parses and validates preset text; `label` names its source in messages.
pub fn parse(text: &str, label: &str) -> Result<Config> {
    let file = parse_file(text, label)?;
    validate(file).map_err(|e| Error::input(format!("{label}: {e}")))
}

/// Parses preset text without validating it (a leading UTF-8 byte-order
/// mark is skipped).
pub fn parse_file(text: &str, label: &str) -> Result<PresetFile> {
    read_file(text).map_err(|e| Error::input(e.at(label)))
}

/// Parses preset text without validating it (a leading UTF-8 byte-order
/// mark is skipped); the error keeps its place apart from its message.
pub fn read_file(text: &str) -> std::result::Result<PresetFile, RonError> {
    let text = strip_bom(text);
    ron::from_str::<PresetFile>(text).map_err(|e| RonError::new(text, &e))
}

/// `text` without a leading UTF-8 byte-order mark (which some editors
/// write and RON does not allow).
pub fn strip_bom(text: &str) -> &str {
    text.strip_prefix('\u{feff}').unwrap_or(text)
}

/// A RON error in a text: where (1-based line and column) and what.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RonError {
    pub line: usize,
    pub col: usize,
    /// What was wrong; where ron's message does not say (a fraction or
    /// exponent in a whole-number field reads as "Expected comma"), the
    /// field and what it wants are added.
    pub message: String,
}

impl RonError {
    /// The error `e` of parsing `text`.
    pub fn new(text: &str, e: &ron::error::SpannedError) -> Self {
        let at = e.span.start;
        let hint = offset(text, at.line, at.col)
            .and_then(|i| whole_number_hint(text, i))
            .unwrap_or_default();
        Self {
            line: at.line,
            col: at.col,
            message: format!("{}{hint}", ron_message(&e.code)),
        }
    }

    /// `label:line:col: message`.
    pub fn at(&self, label: &str) -> String {
        format!("{label}:{}:{}: {}", self.line, self.col, self.message)
    }
}

/// `label:line:col: message` for a RON error in `text` (see [`RonError`]).
pub fn ron_error(label: &str, text: &str, e: &ron::error::SpannedError) -> String {
    RonError::new(text, e).at(label)
}

/// ron's message for `code`, except where it speaks of ron's own API (the
/// recursion limit, `RawValue`): there, what was wrong in the file; a
/// preset type it names (`SensingFile`) is named by its section
/// (`sensing`).
fn ron_message(code: &ron::Error) -> String {
    match code {
        ron::Error::ExceededRecursionLimit => {
            let limit = ron::Options::default().recursion_limit.unwrap_or(128);
            format!("nested too deeply (more than {limit} levels of brackets)")
        }
        ron::Error::UnclosedLineComment => {
            "a value ends inside a `//` comment: end the comment with a newline, or use `/* */`"
                .into()
        }
        ron::Error::ExpectedRawValue => "expected a value".into(),
        other => names::with_section_names(&other.to_string()),
    }
}

/// The byte offset of 1-based `line` and `col` (in characters).
fn offset(text: &str, line: usize, col: usize) -> Option<usize> {
    let start: usize = text
        .split_inclusive('\n')
        .take(line.checked_sub(1)?)
        .map(str::len)
        .sum();
    let rest = text.get(start..)?;
    let skip = rest.char_indices().nth(col.checked_sub(1)?).map(|(i, _)| i);
    Some(start + skip.unwrap_or(rest.len()))
}

/// When the error at byte `i` is the fraction or exponent of a number
/// (`4.5` where a whole number was wanted): "(`field` wants a whole
/// number, got `4.5`)".
fn whole_number_hint(text: &str, i: usize) -> Option<String> {
    let (before, after) = text.split_at(i);
    if !after.starts_with(['.', 'e', 'E']) {
        return None;
    }
    let digits = before.len() - before.trim_end_matches(|c: char| c.is_ascii_digit()).len();
    if digits == 0 {
        return None;
    }
    let head = &before[..before.len() - digits];
    let head = head.strip_suffix(['-', '+']).unwrap_or(head);
    let tail = after
        .find(|c: char| !(c.is_ascii_alphanumeric() || matches!(c, '.' | '+' | '-' | '_')))
        .unwrap_or(after.len());
    let number = &text[head.len()..i + tail];
    let field = head
        .trim_end()
        .strip_suffix(':')
        .map(|h| {
            let h = h.trim_end();
            let name = h.len()
                - h.trim_end_matches(|c: char| c.is_ascii_alphanumeric() || c == '_')
                    .len();
            &h[h.len() - name..]
        })
        .filter(|f| !f.is_empty());
    Some(match field {
        Some(f) => format!(" (`{f}` wants a whole number, got `{number}`)"),
        None => format!(" (a whole number is wanted here, got `{number}`)"),
    })
}

/// Renders a configuration as a preset file: every field written out,
/// except the `skip_serializing_if` fields of [`file`] that hold their
/// defaults (a sweep may set those all the same, see [`tree`]).
pub fn to_ron(config: &Config) -> String {
    let pretty = ron::ser::PrettyConfig::new()
        .struct_names(false)
        .compact_arrays(true);
    ron::ser::to_string_pretty(&PresetFile::from(config), pretty)
        .expect("preset types always serialise")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ron_errors_say_what_was_wrong_in_the_file_not_in_rons_api() {
        let deep = format!("{}0.1{}", "[".repeat(300), "]".repeat(300));
        let e = ron::from_str::<ron::Value>(&deep).unwrap_err();
        let m = ron_error("deep.ron", &deep, &e);
        assert!(m.starts_with("deep.ron:1:"), "{m}");
        assert!(m.contains("nested too deeply (more than 128 levels"), "{m}");
        assert!(!m.contains("serde_stacker") && !m.contains("ron::"), "{m}");
        let comment = "[0.1 // the end";
        let e = ron::from_str::<&ron::value::RawValue>(comment).unwrap_err();
        let m = ron_error("c.ron", comment, &e);
        assert!(m.starts_with("c.ron:1:") && !m.contains("ron::"), "{m}");
    }

    /// The file twins carry the checked types' names into ron's messages,
    /// and a schedule read from a file is checked before it is one.
    #[test]
    fn a_criterion_schedule_from_a_file_is_named_and_checked() {
        let text = "(criterion_weight: (bogus: 1))";
        let e = ron::from_str::<file::RewardFile>(text).unwrap_err();
        assert!(e.to_string().contains("`CriterionSchedule`"), "{e}");
        let mut f: file::RewardFile = ron::from_str("(criterion_weight: (final: 2.0))").unwrap();
        assert_eq!(
            validate::reward(&f).unwrap().criterion_weight().final_(),
            2.0
        );
        f.criterion_weight.after_success = 1.5;
        let e = validate::reward(&f).unwrap_err();
        assert!(e.contains("reward.criterion_weight.after_success"), "{e}");
    }

    /// Motor noise and the sensing's delay estimate and change, read from a
    /// file, keep the checked types' names in ron's messages and pass their
    /// checks before they are config values.
    #[test]
    fn noise_and_delay_values_from_a_file_are_named_and_checked() {
        let e = ron::from_str::<file::MotorNoiseFile>("Loud(1.0)").unwrap_err();
        assert!(e.to_string().contains("`MotorNoise`"), "{e}");
        let noise: file::MotorNoiseFile = ron::from_str("Constant(2.0)").unwrap();
        let e = noise.validated().unwrap_err();
        assert_eq!(e, "`motor_noise` level must be in [0, 1], got 2.0");
        let e = ron::from_str::<file::SensingFile>("(delay_estimate: Guess)").unwrap_err();
        assert!(e.to_string().contains("`DelayEstimate`"), "{e}");
        let e =
            ron::from_str::<file::SensingFile>("(delay_change: Some((at: 1, x: 0)))").unwrap_err();
        assert!(e.to_string().contains("`DelayChange`"), "{e}");
        let e = crate::config::DelayChange::new(0, 0.1, 0.01).unwrap_err();
        assert_eq!(e, "`sensing.delay_change.at` must be at least 1, got 0");
        let e = crate::config::DelayChange::new(5, 0.015, 0.01).unwrap_err();
        assert!(
            e.starts_with("`sensing.delay_change.delay` must be a multiple"),
            "{e}"
        );
    }
}

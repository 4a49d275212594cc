//! Presets: the RON files of `presets/` (embedded in the binary), parsed
//! into the file types of [`file`] and validated into a
//! [`Config`](crate::config::Config) that cannot hold bad values.

pub mod file;
mod validate;
mod write;

use std::path::Path;

pub use file::{PresetFile, PRESET_VERSION};
pub use validate::validate;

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
        "fig11-constant-noise",
        include_str!("../../presets/fig11-constant-noise.ron"),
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

/// Parses preset text without validating it.
pub fn parse_file(text: &str, label: &str) -> Result<PresetFile> {
    ron::from_str::<PresetFile>(text).map_err(|e| {
        Error::input(format!(
            "{label}:{}:{}: {}",
            e.span.start.line, e.span.start.col, e.code
        ))
    })
}

/// Renders a configuration as a preset file, every field written out.
pub fn to_ron(config: &Config) -> String {
    let pretty = ron::ser::PrettyConfig::new()
        .struct_names(false)
        .compact_arrays(true);
    ron::ser::to_string_pretty(&PresetFile::from(config), pretty)
        .expect("preset types always serialise")
}

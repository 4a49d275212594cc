//! The conditions of a reproduction: the experiments of MODEL.md section 4
//! (plus the `c = 0` control of `fig9`), their configurations, and the
//! `--only` list that selects some of them.

use crate::config::Config;
use crate::error::{Error, Result};
use crate::preset;

use super::claims;

/// The conditions, in the order of MODEL.md section 4.
pub const CONDITIONS: [&str; 8] = [
    claims::FIG5,
    claims::FIG6_50,
    claims::FIG6_100,
    claims::FIG6_200,
    claims::FIG7,
    claims::FIG9,
    claims::FIG9_C0,
    claims::FIG11,
];

/// The configuration of a condition: an embedded preset, or for
/// [`claims::FIG9_C0`] the `fig9` preset with the criterion weight `c` at 0.
pub fn condition_config(name: &str) -> Result<Config> {
    if name == claims::FIG9_C0 {
        let mut config = preset::load(claims::FIG9)?;
        let c = &mut config.reward.criterion_weight;
        c.initial = 0.0;
        c.final_ = 0.0;
        config.name = name.to_string();
        config.description = format!("{} (control: c = 0)", config.description);
        return Ok(config);
    }
    if !CONDITIONS.contains(&name) {
        return Err(unknown(name));
    }
    preset::load(name)
}

fn unknown(name: &str) -> Error {
    Error::input(format!(
        "--only: no condition named `{name}` (conditions: {})",
        CONDITIONS.join(", ")
    ))
}

/// Parses a comma-separated list of condition names (`--only`), keeping
/// the order of [`CONDITIONS`].
pub fn parse_only(list: &str) -> Result<Vec<String>> {
    let names: Vec<&str> = list
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .collect();
    if names.is_empty() {
        return Err(Error::input("--only: give at least one condition name"));
    }
    if let Some(bad) = names.iter().find(|n| !CONDITIONS.contains(n)) {
        return Err(unknown(bad));
    }
    Ok(CONDITIONS
        .iter()
        .filter(|c| names.contains(c))
        .map(|c| c.to_string())
        .collect())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_condition_has_a_valid_config() {
        for name in CONDITIONS {
            let c = condition_config(name).unwrap();
            assert_eq!(c.name, name);
        }
        let c0 = condition_config(claims::FIG9_C0).unwrap();
        let fig9 = condition_config(claims::FIG9).unwrap();
        // Whenever the criterion switches on, c is 0 in the control, > 0 in fig9.
        assert_eq!(c0.reward.criterion_weight.at(0, Some(0)), 0.0);
        assert_eq!(c0.reward.criterion_weight.at(1_000_000, Some(0)), 0.0);
        assert!(fig9.reward.criterion_weight.at(0, Some(0)) > 0.0);
        assert_eq!(c0.sensing, fig9.sensing);
        assert_eq!(c0.motor_noise, fig9.motor_noise);
    }

    #[test]
    fn only_lists_are_validated_and_ordered() {
        let names = parse_only("fig6-delay50-nomodel, fig5-no-delay").unwrap();
        assert_eq!(names, vec!["fig5-no-delay", "fig6-delay50-nomodel"]);
        let e = parse_only("fig5-no-delay,fig99").unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(e.to_string().contains("fig99"));
        assert!(parse_only(" , ").is_err());
    }
}

//! The baseline: a checkpoint loaded read-only to compare against (its
//! curves, one greedy trial's hand path) and the one-line difference of
//! the two configurations.

use std::path::Path;

use serde_json::Value;

use super::curves::CurveBuilder;
use super::protocol::Baseline;
use super::scene::Replay;
use crate::config::Config;
use crate::error::Result;
use crate::experiment::{checkpoint, Run};
use crate::preset::PresetFile;

/// Preset fields that say nothing about the experiment.
const IGNORED: [&str; 3] = ["version", "name", "description"];

/// The hand path of one greedy trial of `run` (deterministic: the same
/// greedy stream every time; the run is unchanged), m.
pub(super) fn greedy_path(run: &mut Run) -> Vec<[f64; 2]> {
    let mut rows = Vec::with_capacity(run.config.task.steps_per_trial());
    let m = run.greedy_trial(0, Some(&mut rows));
    Replay::from_trace(0, run, true, &rows, m)
        .frames
        .iter()
        .map(|f| f.hand)
        .collect()
}

/// The baseline in the checkpoint at `path`, compared with `current`. The
/// file is only read.
pub(super) fn load(path: &Path, current: &Config) -> Result<(Baseline, Config)> {
    let mut run = checkpoint::load(path)?.run;
    let curves = CurveBuilder::from_history(&run.history);
    let baseline = Baseline {
        label: path.display().to_string(),
        preset: run.config.name.clone(),
        trials_done: run.trials_done,
        curves: curves.curves(),
        success_rate: curves.success_rate(),
        path: greedy_path(&mut run),
        diff: config_diff(current, &run.config),
    };
    Ok((baseline, run.config))
}

/// The preset fields in which `now` and `base` differ, as
/// `field now|baseline` (the knobs are preset fields too: a knob change is
/// in the configuration), `, `-separated; empty when none differ.
pub fn config_diff(now: &Config, base: &Config) -> String {
    let as_value = |c: &Config| serde_json::to_value(PresetFile::from(c)).unwrap_or(Value::Null);
    let mut out = Vec::new();
    diff_values("", &as_value(now), &as_value(base), &mut out);
    out.join(", ")
}

fn short(v: &Value) -> String {
    match v {
        Value::Null => "none".to_string(),
        Value::String(s) => s.clone(),
        Value::Object(m) if m.len() == 1 => {
            let (k, inner) = m.iter().next().expect("one entry");
            format!("{k}({})", short(inner))
        }
        other => other.to_string(),
    }
}

fn diff_values(path: &str, a: &Value, b: &Value, out: &mut Vec<String>) {
    if a == b {
        return;
    }
    match (a, b) {
        (Value::Object(x), Value::Object(y)) if x.len() > 1 || y.len() > 1 || x.is_empty() => {
            let mut seen = std::collections::BTreeSet::new();
            for k in x.keys().chain(y.keys()) {
                if !seen.insert(k) || (path.is_empty() && IGNORED.contains(&k.as_str())) {
                    continue;
                }
                let sub = if path.is_empty() {
                    k.clone()
                } else {
                    format!("{path}.{k}")
                };
                diff_values(
                    &sub,
                    x.get(k).unwrap_or(&Value::Null),
                    y.get(k).unwrap_or(&Value::Null),
                    out,
                );
            }
        }
        _ => out.push(format!("{path} {}|{}", short(a), short(b))),
    }
}

//! The `forward_model` section: the neural internal model (docs/MODEL.md 2.2).

use super::fixed;
use crate::config::limits::{MAX_CENTRE, MAX_HIDDEN, MAX_TEST_TRANSITIONS, SCALE_RANGE};
use crate::config::{check, in_range, ForwardModelConfig};
use crate::learn::ForwardModelParams;
use crate::preset::file::ForwardModelFile;

/// The `forward_model` section.
pub fn forward_model(f: &ForwardModelFile) -> Result<ForwardModelConfig, String> {
    check(
        (1..=MAX_HIDDEN).contains(&f.hidden),
        "forward_model.hidden",
        &format!("must be in 1..={MAX_HIDDEN}"),
        f.hidden,
    )?;
    check(
        f.rate.is_finite() && (0.0..=10.0).contains(&f.rate),
        "forward_model.rate",
        "must be in [0, 10]",
        f.rate,
    )?;
    check(
        f.init_weight.is_finite() && (0.0..=10.0).contains(&f.init_weight),
        "forward_model.init_weight",
        "must be in [0, 10]",
        f.init_weight,
    )?;
    let input_centre: [f64; 6] = fixed("forward_model.input_centre", &f.input_centre)?;
    for (i, v) in input_centre.iter().enumerate() {
        in_range(
            &format!("forward_model.input_centre[{i}]"),
            *v,
            -MAX_CENTRE,
            MAX_CENTRE,
        )?;
    }
    let (lo, hi) = SCALE_RANGE;
    let input_scale: [f64; 6] = fixed("forward_model.input_scale", &f.input_scale)?;
    for (i, v) in input_scale.iter().enumerate() {
        in_range(&format!("forward_model.input_scale[{i}]"), *v, lo, hi)?;
    }
    let target_scale: [f64; 4] = fixed("forward_model.target_scale", &f.target_scale)?;
    for (i, v) in target_scale.iter().enumerate() {
        in_range(&format!("forward_model.target_scale[{i}]"), *v, lo, hi)?;
    }
    check(
        (1..=MAX_TEST_TRANSITIONS).contains(&f.test_transitions),
        "forward_model.test_transitions",
        &format!("must be in 1..={MAX_TEST_TRANSITIONS}"),
        f.test_transitions,
    )?;
    check(
        (1..=1_000_000).contains(&f.test_every),
        "forward_model.test_every",
        "must be in 1..=1000000",
        f.test_every,
    )?;
    Ok(ForwardModelConfig {
        params: ForwardModelParams {
            rate: f.rate,
            input_centre,
            input_scale,
            target_scale,
        },
        hidden: f.hidden,
        init_weight: f.init_weight,
        test_transitions: f.test_transitions,
        test_every: f.test_every,
    })
}

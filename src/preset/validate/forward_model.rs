//! The `forward_model` section: the neural internal model (MODEL.md 2.2).

use super::fixed;
use crate::config::{check, positive, ForwardModelConfig};
use crate::learn::ForwardModelParams;
use crate::preset::file::ForwardModelFile;

/// The `forward_model` section.
pub fn forward_model(f: &ForwardModelFile) -> Result<ForwardModelConfig, String> {
    check(
        (1..=1000).contains(&f.hidden),
        "forward_model.hidden",
        "must be in 1..=1000",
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
    check(
        input_centre.iter().all(|v| v.is_finite()),
        "forward_model.input_centre",
        "must be finite",
        input_centre,
    )?;
    let input_scale: [f64; 6] = fixed("forward_model.input_scale", &f.input_scale)?;
    for (i, v) in input_scale.iter().enumerate() {
        positive(&format!("forward_model.input_scale[{i}]"), *v)?;
    }
    let target_scale: [f64; 4] = fixed("forward_model.target_scale", &f.target_scale)?;
    for (i, v) in target_scale.iter().enumerate() {
        positive(&format!("forward_model.target_scale[{i}]"), *v)?;
    }
    check(
        (1..=100_000).contains(&f.test_transitions),
        "forward_model.test_transitions",
        "must be in 1..=100000",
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

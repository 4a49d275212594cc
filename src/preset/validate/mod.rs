//! Validation: a parsed [`PresetFile`] becomes a [`Config`], one section
//! at a time, in the order of the file. Every message names the offending
//! field and quotes its value.

mod forward_model;
mod learner;
mod plant;
mod task;

use nalgebra::Vector2;

use super::file::{PresetFile, RewardFile, SensingFile, PRESET_VERSION};
use crate::config::{check, limits, Config, CriterionSchedule, DelayChange, Reward, Sensing};
use crate::sim::Plant;

/// A list field that must have exactly `N` entries.
fn fixed<const N: usize>(field: &str, v: &[f64]) -> Result<[f64; N], String> {
    v.try_into()
        .map_err(|_| format!("`{field}` must have {N} entries, got {}", v.len()))
}

/// A `[min, max]` field with `min < max`.
fn interval(field: &str, r: &[f64]) -> Result<(f64, f64), String> {
    let r: [f64; 2] = fixed(field, r)?;
    check(
        r[0].is_finite() && r[1].is_finite() && r[0] < r[1],
        field,
        "must be [min, max] with min < max",
        r,
    )?;
    Ok((r[0], r[1]))
}

/// A point `[x, y]` of finite coordinates.
fn point(field: &str, p: &[f64]) -> Result<Vector2<f64>, String> {
    let p: [f64; 2] = fixed(field, p)?;
    check(p.iter().all(|c| c.is_finite()), field, "must be finite", p)?;
    Ok(Vector2::new(p[0], p[1]))
}

/// Checks every field and builds the [`Config`].
pub fn validate(file: PresetFile) -> Result<Config, String> {
    check(
        file.version == PRESET_VERSION,
        "version",
        &format!("must be {PRESET_VERSION}"),
        file.version,
    )?;
    check(
        !file.name.trim().is_empty(),
        "name",
        "must not be empty",
        &file.name,
    )?;
    let (arm, muscles) = plant::arm_and_muscles(&file.arm, &file.muscles)?;
    let dt = task::control_step(&file.task)?;
    let task = task::task(&file.task, &arm, dt)?;
    let reference_posture = plant::reference_posture(&file.muscles)?;
    let sensing = sensing(&file.sensing, dt)?;
    let motor_noise = file.motor_noise.validated()?;
    let reward = reward(&file.reward)?;
    let learner = learner::learner(&file.learner, dt, &task)?;
    let forward_model = forward_model::forward_model(&file.forward_model)?;
    check(
        (1..=10_000_000).contains(&file.trials),
        "trials",
        "must be in 1..=10000000",
        file.trials,
    )?;
    let t = &file.task;
    let plant = Plant::new(
        arm,
        muscles,
        plant::resolve(reference_posture, &task),
        dt,
        t.substeps,
        t.kink_refinement,
    );
    let config = Config {
        name: file.name,
        description: file.description,
        seed: file.seed,
        plant,
        reference_posture,
        task,
        sensing,
        motor_noise,
        reward,
        learner,
        forward_model,
        trials: file.trials,
    };
    limits::check_work(&config)?;
    Ok(config)
}

/// The `sensing` section at control step `dt`: the delay and estimator,
/// the delay estimate, then the delay change (checked in that order).
fn sensing(s: &SensingFile, dt: f64) -> Result<Sensing, String> {
    let change = s
        .delay_change
        .map(|c| DelayChange::new(c.at, c.delay, dt))
        .transpose();
    Sensing::new(s.delay, s.estimator, dt)?
        .with_delay_estimate(s.delay_estimate.into(), dt)?
        .with_delay_change(change?)
}

pub(super) fn reward(r: &RewardFile) -> Result<Reward, String> {
    let c = &r.criterion_weight;
    let criterion_weight =
        CriterionSchedule::new(c.initial, c.final_, c.start, c.after_success, c.ramp_trials)?;
    Reward::new(criterion_weight, r.error_unit, r.effort_weight)
}

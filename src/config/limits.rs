//! The limits every accepted preset (and every knob change) stays within,
//! so that a run takes bounded memory and a trial well under a second
//! (REFERENCE.md "Limits"). The paper's task is far inside them: 150 control
//! steps of 10 ms, 86 receptive fields, 18 and 12 hidden units.

use super::{check, Config, ForwardModelVariant};
use crate::config::Estimator;

/// Shortest control step, s.
pub const MIN_CONTROL_STEP: f64 = 0.001;
/// Most control steps in one trial (`task.trial_duration / task.control_step`).
pub const MAX_STEPS_PER_TRIAL: usize = 10_000;
/// Most RK4 pieces of one control step (`task.substeps × task.kink_refinement`).
pub const MAX_SUBSTEP_PIECES: u32 = 1000;
/// Most RK4 pieces of one trial in the worst case (steps per trial ×
/// substeps × kink refinement).
pub const MAX_RK4_PIECES_PER_TRIAL: u64 = 1_000_000;
/// Largest coefficient of `task.force_field`, N s/m (defined beside the
/// task's field rules).
pub use crate::task::MAX_FIELD;
/// Most hidden units of any network (actor, critic, forward model).
pub const MAX_HIDDEN: usize = 256;
/// Most receptive fields in one row.
pub const MAX_FIELDS_PER_ROW: usize = 100;
/// Most receptive fields in all (shoulder + elbow + 2 velocities + 6 activations).
pub const MAX_FIELDS: usize = 500;
/// Most weight-steps of one trial: steps per trial × the weights the
/// networks use in a step (see [`weight_steps`]).
pub const MAX_WEIGHT_STEPS_PER_TRIAL: u64 = 200_000_000;
/// Longest sensory delay in control steps.
pub const MAX_DELAY_STEPS: usize = 500;
/// Most held-out transitions of the forward model's test set.
pub const MAX_TEST_TRANSITIONS: usize = 10_000;
/// Bounds of the forward model's scales.
pub const SCALE_RANGE: (f64, f64) = (1e-6, 1e6);
/// Largest magnitude of a forward-model input centre.
pub const MAX_CENTRE: f64 = 1e6;
/// Largest criterion weight `c`.
pub const MAX_CRITERION_WEIGHT: f64 = 1000.0;
/// Largest effort weight `e` (`reward.effort_weight`).
pub const MAX_EFFORT_WEIGHT: f64 = 100.0;

/// Work of one candidate lag's fit in one step of an online delay estimate,
/// in weight-steps (two outputs of five features and a 5x5 update).
pub const DELAY_FIT_WEIGHTS: u64 = 40;

/// The networks' work in one trial of `config`, in weight-steps: per
/// control step the actor's and critic's weights (twice with a delay, when
/// the delayed step is evaluated again) and the forward model's (once per
/// predicted step: `1 + Δ` steps for the anchored estimate).
pub fn weight_steps(config: &Config) -> u64 {
    let l = &config.learner;
    let fields = l.features().len() as u64;
    let (actor, critic) = (l.actor_hidden() as u64, l.critic_hidden() as u64);
    let learner = (fields + 1) * (actor + critic) + (actor + 1) * 6 + critic + 1;
    let hidden = config.forward_model.hidden() as u64;
    let model = 7 * hidden + (hidden + 1) * 4;
    let delay = config.sensing.delay_steps() as u64;
    let learner_passes = if delay > 0 { 2 } else { 1 };
    let model_passes = match config.sensing.estimator() {
        Estimator::ForwardModel(ForwardModelVariant::Anchored) => {
            1 + config.sensing.assumed_delay_bound() as u64
        }
        _ => 1,
    };
    // An online delay estimate fits a model of `DELAY_FIT_WEIGHTS` per
    // candidate lag each step.
    let estimate = config
        .sensing
        .online()
        .map_or(0, |o| (o.max_steps() as u64 + 1) * DELAY_FIT_WEIGHTS);
    config.task.steps_per_trial() as u64
        * (learner * learner_passes + model * model_passes + estimate)
}

/// Checks that a trial of `config` stays within
/// [`MAX_WEIGHT_STEPS_PER_TRIAL`] (presets and knob changes alike).
pub fn check_work(config: &Config) -> Result<(), String> {
    let work = weight_steps(config);
    check(
        work <= MAX_WEIGHT_STEPS_PER_TRIAL,
        "learner",
        &format!(
            "networks, delay and estimator make a trial of {} control steps cost {work} weight-steps, more than the {MAX_WEIGHT_STEPS_PER_TRIAL} allowed (fewer hidden units or receptive fields, shorter trials, a shorter delay or another estimator)",
            config.task.steps_per_trial()
        ),
        work,
    )
}

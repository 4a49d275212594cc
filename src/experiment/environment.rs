//! One control step of the world, as the learner meets it: the plant
//! under the activation that reached it, what the learner observes of the
//! result (training the forward model on what has just become observable),
//! the working area and the reward of paper eq. 14.

use nalgebra::Vector2;

use super::metrics::Outcome;
use super::observer::{Observed, Observer};
use crate::config::Config;
use crate::sim::{Activation, ArmState, Plant, Tension};
use crate::task::Goal;

/// What went out in one control step: the command `u_t` the learner sent
/// and the activation that reached the plant (after motor noise).
pub(super) struct Sent {
    pub command: Activation,
    pub activation: Activation,
}

/// What the plant did in one control step, as the learner will see it.
pub(super) struct EnvStep {
    /// `q_{t+1}`.
    pub next: ArmState,
    /// Tensions over the step, N.
    pub tension: Tension,
    /// The hand at `q_{t+1}` (at `q_t` if the plant diverged).
    pub hand: Vector2<f64>,
    pub in_goal: bool,
    /// Tangential hand speed at `q_{t+1}`, m/s.
    pub speed: f64,
    /// The learner's estimate `q̂_{t+1}`.
    pub estimate: ArmState,
    /// `|x - x^M|`, m, with a forward-model estimator.
    pub model_error: Option<f64>,
    /// The forward model's squared one-step error before it learned from
    /// the transition observed in this step, if it learned.
    pub model_step_error: Option<f64>,
    /// `r_{t+1}` (paper eq. 14).
    pub reward: f64,
    /// How the trial ends here; `None`: it goes on.
    pub end: Option<Outcome>,
}

/// The reward of paper eq. 14 for a step that stayed in the working area
/// `S`: `1 - c·r_E` in the goal, 0 outside it (leaving `S` gives -1 and
/// ends the trial).
pub fn step_reward(in_goal: bool, criterion_weight: f64, r_e: f64) -> f64 {
    if in_goal {
        1.0 - criterion_weight * r_e
    } else {
        0.0
    }
}

/// The reward with the extensions beyond paper eq. 14 for a step that
/// stayed in `S`: [`step_reward`], the goal counting only when
/// `goal_rewarded` (the movement time has come; before it the goal is
/// neutral), minus `effort·Σ u_i²` of the command `command` sent (nothing
/// subtracted when `effort` is 0).
pub fn shaped_step_reward(
    in_goal: bool,
    goal_rewarded: bool,
    criterion_weight: f64,
    r_e: f64,
    effort: f64,
    command: &Activation,
) -> f64 {
    let reward = step_reward(in_goal && goal_rewarded, criterion_weight, r_e);
    if effort > 0.0 {
        reward - effort * command.norm_squared()
    } else {
        reward
    }
}

/// The reward's weights on one trial: the criterion weight `c` and the
/// effort term's `e·p_t` (`config::Reward::effort_at`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) struct Weights {
    pub criterion: f64,
    pub effort: f64,
}

/// The arm now: the zero-based step `t`, the arm's state `q_t`, the hand
/// there and the learner's estimate `q̂_t`.
pub(super) struct Now<'a> {
    pub t: usize,
    pub q: &'a ArmState,
    pub hand: Vector2<f64>,
    pub estimate: &'a ArmState,
}

/// One control step of `config`'s world from `now`: `plant` (the
/// configured one, with the trial's force field if any) under what
/// was `sent`, what `observer` sees of it (and, when `learning`, the
/// forward model's training on the transition that has just become
/// observable), the working area and the reward with the trial's
/// `weights`, reaching for `goal` (the trial's target's).
#[allow(clippy::too_many_arguments)]
pub(super) fn environment_step(
    config: &Config,
    goal: &Goal,
    plant: &Plant,
    observer: &mut Observer,
    now: Now<'_>,
    sent: &Sent,
    weights: Weights,
    learning: bool,
) -> EnvStep {
    let plant = *plant;
    let task = &config.task;
    let goal = *goal;
    let (next, tension) = plant.step_with_tension(now.q, &sent.activation);
    if !next.is_finite() {
        return EnvStep {
            next,
            tension,
            hand: now.hand,
            in_goal: goal.contains(&now.hand),
            speed: 0.0,
            estimate: *now.estimate,
            model_error: None,
            model_step_error: None,
            reward: -1.0,
            end: Some(Outcome::Diverged),
        };
    }
    let seen = observer.advance(&plant, &sent.command, next);
    let mut model_step_error = None;
    if learning {
        observer.estimate_delay(&plant);
        if let Some(seen) = seen {
            model_step_error = train_model(observer, &plant, &seen);
        }
    }
    let estimate = observer.estimate(&plant);
    let hand = plant.arm.hand(&next.angle);
    let in_goal = goal.contains(&hand);
    let model_error = config
        .sensing
        .uses_model()
        .then(|| (hand - plant.arm.hand(&estimate.angle)).norm());
    let (reward, end) = if !estimate.is_finite() {
        (-1.0, Some(Outcome::Diverged))
    } else if !task.working_area().contains(&hand, next.angle[1]) {
        (-1.0, Some(Outcome::LeftWorkingArea))
    } else {
        let unit = config.reward.error_unit();
        let r_e = model_error.map_or(0.0, |e| (e / unit).powi(2));
        let counts = task.goal_rewarded(now.t, plant.dt);
        let reward = shaped_step_reward(
            in_goal,
            counts,
            weights.criterion,
            r_e,
            weights.effort,
            &sent.command,
        );
        (reward, None)
    };
    EnvStep {
        next,
        tension,
        hand,
        in_goal,
        speed: plant.arm.hand_velocity(&next).norm(),
        estimate,
        model_error,
        model_step_error,
        reward,
        end,
    }
}

/// One step of the forward model on an observed transition: from
/// `(q_{t-Δ}, τ^M(q_{t-Δ}, u_{t-Δ}))` to `q_{t+1-Δ} - q_{t-Δ}`; its
/// squared error before the update.
fn train_model(observer: &mut Observer, plant: &Plant, seen: &Observed) -> Option<f64> {
    let model = observer.model_mut()?;
    let torque = plant.torque(&seen.before, &seen.command);
    Some(model.train(&seen.before, &torque, &seen.change()))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The effort term and the movement time change a step's reward only
    /// as the extensions say; without them it is paper eq. 14's.
    #[test]
    fn the_effort_term_and_the_movement_time_shape_the_step_reward() {
        let u = Activation::from_element(0.5);
        for (in_goal, c, r_e) in [(true, 5.0, 0.1), (false, 5.0, 0.1), (true, 0.0, 0.0)] {
            let paper = step_reward(in_goal, c, r_e);
            assert_eq!(shaped_step_reward(in_goal, true, c, r_e, 0.0, &u), paper);
        }
        // Before the movement time the goal is neutral.
        assert_eq!(shaped_step_reward(true, false, 5.0, 0.1, 0.0, &u), 0.0);
        // Σ u² = 6 × 0.25 = 1.5, weighted by e·p = 0.5, in or out of the goal.
        assert_eq!(shaped_step_reward(false, true, 0.0, 0.0, 0.5, &u), -0.75);
        assert_eq!(
            shaped_step_reward(true, true, 5.0, 0.1, 0.5, &u),
            0.5 - 0.75
        );
        assert_eq!(shaped_step_reward(true, false, 5.0, 0.1, 0.5, &u), -0.75);
    }

    /// The goal rewards from the step that ends at the movement time on.
    #[test]
    fn the_goal_rewards_from_the_movement_time_on() {
        let mut parts = crate::preset::load("fig5-no-delay").unwrap().task.parts();
        assert!(crate::task::Task::new(parts.clone())
            .unwrap()
            .goal_rewarded(0, 0.01));
        parts.reward_from = Some(0.5);
        let task = crate::task::Task::new(parts).unwrap();
        assert!(!task.goal_rewarded(48, 0.01), "ends at 0.49 s");
        assert!(task.goal_rewarded(49, 0.01), "ends at 0.50 s");
        assert!(task.goal_rewarded(149, 0.01));
    }
}

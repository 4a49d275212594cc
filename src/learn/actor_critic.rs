//! The actor-critic of docs/MODEL.md section 3: two Gauss-Sigmoid networks that
//! share one receptive-field layer, trained by TD(λ) (λ = 0: the paper's
//! TD(0)).
//!
//! Values are scaled by `(1-γ)`: the critic outputs `(1-γ)V` and learns from
//! `(1-γ)r`, so its output stays of order one whatever the discount.

use nalgebra::SVector;
use rand::Rng;

use super::features::GaussianFeatures;
use super::kernels;
use super::network::{Network, Output, Pass, Weights};

/// The learner's state `s_t = (q̂_t, u_{t-1}, cue)`: 4 joint values, 6
/// activations, then the task's cue (for a task of several targets, how
/// far each joint still has to turn to the target's posture, rad; unused,
/// 0, for a single reach). The receptive fields read its first
/// [`GaussianFeatures::inputs`] entries.
pub type LearnerState = SVector<f64, 12>;
/// The six muscle commands `u` (activations in `[0, 1]`).
pub type MotorCommand = SVector<f64, 6>;

/// Rates and discounts of the learner.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LearnerParams {
    pub discount: f64,
    pub trace_decay: f64,
    pub actor_rate: f64,
    pub critic_rate: f64,
}

/// Forward passes of both networks at one state.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluation {
    pub actor: Pass,
    pub critic: Pass,
}

impl Evaluation {
    /// The actor's command `A(s)`.
    pub fn command(&self) -> MotorCommand {
        MotorCommand::from_iterator(self.actor.output.iter().map(|&a| f64::from(a)))
    }

    /// The critic's scaled value `(1-γ)V̂(s)`.
    pub fn value(&self) -> f64 {
        f64::from(self.critic.output[0])
    }
}

/// Actor, critic, their eligibility traces and their shared receptive fields.
#[derive(Clone, Debug, PartialEq)]
pub struct ActorCritic {
    pub params: LearnerParams,
    pub features: GaussianFeatures,
    pub actor: Network,
    pub critic: Network,
    actor_trace: Weights,
    critic_trace: Weights,
}

impl ActorCritic {
    /// A fresh learner with the paper's initialisation.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        params: LearnerParams,
        features: GaussianFeatures,
        actor_hidden: usize,
        critic_hidden: usize,
        init_weight: f64,
        actor_output_bias: f64,
        critic_output_bias: f64,
        rng: &mut impl Rng,
    ) -> Self {
        let n = features.len();
        let actor = Network::new(
            n,
            actor_hidden,
            6,
            Output::Sigmoid,
            init_weight,
            actor_output_bias,
            rng,
        );
        let critic = Network::new(
            n,
            critic_hidden,
            1,
            Output::Linear,
            init_weight,
            critic_output_bias,
            rng,
        );
        Self::from_networks(params, features, actor, critic)
    }

    /// A learner from given networks (traces empty).
    pub fn from_networks(
        params: LearnerParams,
        features: GaussianFeatures,
        actor: Network,
        critic: Network,
    ) -> Self {
        let actor_trace = Weights::zeros(actor.inputs(), actor.hidden(), actor.outputs());
        let critic_trace = Weights::zeros(critic.inputs(), critic.hidden(), critic.outputs());
        Self {
            params,
            features,
            actor,
            critic,
            actor_trace,
            critic_trace,
        }
    }

    /// Scratch space for one evaluation.
    pub fn evaluation(&self) -> Evaluation {
        Evaluation {
            actor: self.actor.pass(),
            critic: self.critic.pass(),
        }
    }

    /// Receptive fields of `s` into `ev`, then both networks.
    pub fn evaluate(&self, s: &LearnerState, ev: &mut Evaluation) {
        self.set_state(s, ev);
        self.forward(ev);
    }

    /// Writes the receptive fields of `s` into `ev` (both networks' inputs).
    pub fn set_state(&self, s: &LearnerState, ev: &mut Evaluation) {
        let inputs = self.features.inputs();
        self.features
            .compute(&s.as_slice()[..inputs], ev.actor.input_mut());
        let n = self.features.len();
        ev.critic.input.as_mut_slice()[..n].copy_from_slice(&ev.actor.input.as_slice()[..n]);
    }

    /// Both networks on the receptive fields already in `ev`.
    pub fn forward(&self, ev: &mut Evaluation) {
        kernels::forward_pair(
            &self.actor.weights,
            self.actor.output_kind == Output::Sigmoid,
            &mut ev.actor,
            &self.critic.weights,
            self.critic.output_kind == Output::Sigmoid,
            &mut ev.critic,
        );
    }

    /// The critic alone on the receptive fields already in `ev`.
    pub fn forward_value(&self, ev: &mut Evaluation) -> f64 {
        self.critic.forward(&mut ev.critic);
        ev.value()
    }

    /// Clears the eligibility traces (at the start of each trial).
    pub fn reset_traces(&mut self) {
        self.actor_trace.clear();
        self.critic_trace.clear();
    }

    /// The TD error `δ = (1-γ) r + γ V̂(s') - V̂(s)` in scaled units;
    /// `next_value` is `None` after a terminal step (`V̂ = 0`).
    pub fn td_error(&self, value: f64, reward: f64, next_value: Option<f64>) -> f64 {
        let g = self.params.discount;
        (1.0 - g) * reward + g * next_value.unwrap_or(0.0) - value
    }

    /// One TD update at the state of `ev` (evaluated with the current
    /// weights). `explore` is the exploration actually applied divided by
    /// its sd, `(u - A(s))/σ`. Critic: `w += α_c δ e_c` with
    /// `e_c ← γλ e_c + ∇V̂`; actor: `w += α_a δ e_a` with
    /// `e_a ← γλ e_a + ∇ Σ_i explore_i·A_i` (for λ = 0, the paper's "train
    /// toward `V̂ + δ`" and "toward `A + δ n`").
    pub fn update(&mut self, ev: &mut Evaluation, explore: &MotorCommand, td_error: f64) {
        self.update_forward(ev, explore, td_error, &mut []);
    }

    /// [`ActorCritic::update`], then both networks on each of `fwd` (their
    /// receptive fields written) with the new weights: the same bytes as
    /// the update followed by [`ActorCritic::forward`]s, each network's
    /// products taken in its update's sweep. At most two evaluations ride
    /// along; more are evaluated after the update.
    pub fn update_forward(
        &mut self,
        ev: &mut Evaluation,
        explore: &MotorCommand,
        td_error: f64,
        fwd: &mut [&mut Evaluation],
    ) {
        let decay = self.params.discount * self.params.trace_decay;
        let (critic_step, actor_step) = (
            self.params.critic_rate * td_error,
            self.params.actor_rate * td_error,
        );
        let mut both = |critic: &mut [&mut Pass], actor: &mut [&mut Pass]| {
            self.critic.trace_update_forward(
                &mut ev.critic,
                &[1.0],
                decay,
                &mut self.critic_trace,
                critic_step,
                critic,
            );
            self.actor.trace_update_forward(
                &mut ev.actor,
                explore.as_slice(),
                decay,
                &mut self.actor_trace,
                actor_step,
                actor,
            );
        };
        match fwd {
            [a] => both(&mut [&mut a.critic], &mut [&mut a.actor]),
            [a, b] => both(
                &mut [&mut a.critic, &mut b.critic],
                &mut [&mut a.actor, &mut b.actor],
            ),
            _ => {
                both(&mut [], &mut []);
                for other in fwd {
                    self.forward(other);
                }
            }
        }
    }

    /// `true` when every weight of both networks is finite.
    pub fn is_finite(&self) -> bool {
        self.actor.weights.is_finite() && self.critic.weights.is_finite()
    }
}

//! What the learner knows of the arm (MODEL.md 2.2): the delay line of
//! observations, the commands sent since the newest observation, and the
//! neural forward model with its open-loop state.

use std::collections::VecDeque;

use rand::Rng;

use crate::learn::{ForwardModel, Transition};
use crate::preset::{Config, Estimator, ForwardModelVariant};
use crate::sim::{Activation, ArmState, Plant};

/// The sensory side of a trial.
#[derive(Clone, Debug, PartialEq)]
pub struct Sensing {
    estimator: Estimator,
    delay: usize,
    /// True states `q_{t-Δ} ..= q_t`; only the front has been observed.
    line: VecDeque<ArmState>,
    /// Commands `u_{t-Δ} .. u_{t-1}` sent since the newest observation.
    commands: VecDeque<Activation>,
    /// The open-loop internal state `q^M_t`.
    model_state: ArmState,
    /// The neural forward model (with the `ForwardModel` estimator).
    pub model: Option<ForwardModel>,
    /// Use the plant itself as the internal model (a perfect model: for
    /// tests and as a baseline), instead of `model`.
    exact: bool,
}

impl Sensing {
    pub fn new(config: &Config, model: Option<ForwardModel>) -> Self {
        let delay = config.sensing.delay_steps;
        let start = ArmState::at_rest(config.task.start_posture);
        Self {
            estimator: config.sensing.estimator,
            delay,
            line: VecDeque::with_capacity(delay + 2),
            commands: VecDeque::with_capacity(delay + 1),
            model_state: start,
            model,
            exact: false,
        }
    }

    /// The same, with a perfect internal model: the plant itself.
    pub fn with_exact_model(config: &Config) -> Self {
        Self {
            exact: true,
            ..Self::new(config, None)
        }
    }

    /// The internal model's prediction of the state after `u` from `q`.
    fn predict(&mut self, plant: &Plant, q: &ArmState, u: &Activation) -> ArmState {
        match self.model.as_mut() {
            Some(model) if !self.exact => model.advance(q, &plant.torque(q, u)),
            _ => plant.step(q, u),
        }
    }

    /// `true` when the estimate comes from the forward model.
    pub fn uses_model(&self) -> bool {
        matches!(self.estimator, Estimator::ForwardModel(_))
    }

    /// A trial starts at rest at the known state `q0`.
    pub fn reset(&mut self, q0: ArmState) {
        self.line.clear();
        self.line.push_back(q0);
        self.commands.clear();
        self.model_state = q0;
    }

    /// The newest observation, `q_{t-Δ}` (`q_0` until the first arrives).
    pub fn observed(&self) -> &ArmState {
        self.line.front().expect("reset puts the start state in")
    }

    /// The learner's estimate `q̂_t`.
    pub fn estimate(&mut self, plant: &Plant) -> ArmState {
        match self.estimator {
            Estimator::None => *self.line.back().expect("not empty"),
            Estimator::Delayed => *self.observed(),
            Estimator::ForwardModel(ForwardModelVariant::OpenLoop) => self.model_state,
            Estimator::ForwardModel(ForwardModelVariant::Anchored) => {
                let mut q = *self.observed();
                for k in 0..self.commands.len() {
                    let u = self.commands[k];
                    q = self.predict(plant, &q, &u);
                }
                q
            }
        }
    }

    /// After the command `u_t` was sent and the plant reached `next`
    /// (`q_{t+1}`): advances the open-loop model, moves the delay line on,
    /// and (when `learn`) trains the model on the transition that has just
    /// become observable, `(q_{t-Δ}, τ^M(q_{t-Δ}, u_{t-Δ})) → q_{t+1-Δ} - q_{t-Δ}`.
    pub fn advance(&mut self, plant: &Plant, command: &Activation, next: ArmState, learn: bool) {
        if self.estimator == Estimator::ForwardModel(ForwardModelVariant::OpenLoop) {
            let q = self.model_state;
            self.model_state = self.predict(plant, &q, command);
        }
        self.line.push_back(next);
        self.commands.push_back(*command);
        while self.line.len() > self.delay + 1 {
            let old = self.line.pop_front().expect("longer than delay + 1");
            let u = self.commands.pop_front().expect("one command per step");
            if let (true, false, Some(model)) = (learn, self.exact, self.model.as_mut()) {
                let new = self.line.front().expect("not empty");
                let (a, b) = (old.to_array(), new.to_array());
                let change = [b[0] - a[0], b[1] - a[1], b[2] - a[2], b[3] - a[3]];
                model.train(&old, &plant.torque(&old, &u), &change);
            }
        }
    }
}

/// Held-out plant transitions for measuring the forward model's one-step
/// error: exploratory trials (co-contraction plus low-pass noise of sd 0.2)
/// from the start posture, never trained on.
pub fn test_transitions(config: &Config, count: usize, rng: &mut impl Rng) -> Vec<Transition> {
    use rand_distr::{Distribution, StandardNormal};
    let plant = &config.plant;
    let start = ArmState::at_rest(config.task.start_posture);
    let filter = (-plant.dt / 0.1f64).exp();
    let kick = (1.0 - filter * filter).sqrt();
    let mut out = Vec::with_capacity(count);
    let mut q = start;
    let mut noise = Activation::zeros();
    let mut step = 0;
    while out.len() < count {
        for n in noise.iter_mut() {
            let xi: f64 = StandardNormal.sample(rng);
            *n = filter * *n + kick * 0.2 * xi;
        }
        let u = (Activation::repeat(0.731) + noise).map(|v| v.clamp(0.0, 1.0));
        let next = plant.step(&q, &u);
        let hand = plant.arm.hand(&next.angle);
        let fresh = !next.is_finite()
            || !config.task.working_area.contains(&hand, next.angle[1])
            || step >= config.task.steps_per_trial;
        if fresh {
            q = start;
            noise = Activation::zeros();
            step = 0;
            continue;
        }
        let (a, b) = (q.to_array(), next.to_array());
        out.push(Transition {
            state: q,
            torque: plant.torque(&q, &u),
            change: [b[0] - a[0], b[1] - a[1], b[2] - a[2], b[3] - a[3]],
        });
        q = next;
        step += 1;
    }
    out
}

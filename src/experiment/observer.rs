//! What the learner knows of the arm (MODEL.md 2.2): the delay line of
//! observations, the commands sent since the newest observation, and the
//! internal model's estimate `q̂_t` (delayed, open-loop or anchored).

use std::collections::VecDeque;

use rand::Rng;

use crate::config::{Config, Estimator, ForwardModelVariant};
use crate::learn::{ForwardModel, Transition};
use crate::sim::{Activation, ArmState, Plant};

/// A transition that has just become observable: `before` under `command`
/// led to `after` (both observed states).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Observed {
    pub before: ArmState,
    pub command: Activation,
    pub after: ArmState,
}

impl Observed {
    /// `after - before`, the forward model's target.
    pub fn change(&self) -> [f64; 4] {
        let (a, b) = (self.before.to_array(), self.after.to_array());
        [b[0] - a[0], b[1] - a[1], b[2] - a[2], b[3] - a[3]]
    }
}

/// The sensory side of a trial: an observer of the arm's state through a
/// delay, with the forward model as its internal model.
#[derive(Clone, Debug, PartialEq)]
pub struct Observer {
    estimator: Estimator,
    delay: usize,
    /// True states `q_{t-Δ} ..= q_t`; only the front has been observed.
    line: VecDeque<ArmState>,
    /// Commands `u_{t-Δ} .. u_{t-1}` sent since the newest observation.
    commands: VecDeque<Activation>,
    /// The open-loop internal state `q^M_t`.
    model_state: ArmState,
    /// The neural forward model (kept while the estimator does not use
    /// it). Without one, the plant itself is the internal model: a perfect
    /// model.
    model: Option<ForwardModel>,
}

impl Observer {
    /// The observer of `config`'s sensing, with `model` as its forward model
    /// (`None`: the plant itself).
    pub fn new(config: &Config, model: Option<ForwardModel>) -> Self {
        let delay = config.sensing.delay_steps;
        Self {
            estimator: config.sensing.estimator,
            delay,
            line: VecDeque::with_capacity(delay + 2),
            commands: VecDeque::with_capacity(delay + 1),
            model_state: ArmState::at_rest(config.task.start_posture),
            model,
        }
    }

    /// The forward model, if there is one.
    pub fn model(&self) -> Option<&ForwardModel> {
        self.model.as_ref()
    }

    /// The forward model, to train.
    pub fn model_mut(&mut self) -> Option<&mut ForwardModel> {
        self.model.as_mut()
    }

    /// Gives the forward model back (to a reconfigured run).
    pub fn into_model(self) -> Option<ForwardModel> {
        self.model
    }

    /// The internal model's prediction of the state after `u` from `q`.
    fn predict(&mut self, plant: &Plant, q: &ArmState, u: &Activation) -> ArmState {
        match self.model.as_mut() {
            Some(model) => model.advance(q, &plant.torque(q, u)),
            None => plant.step(q, u),
        }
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
    /// (`q_{t+1}`): advances the open-loop model and moves the delay line
    /// on. Returns the transition that has just become observable,
    /// `q_{t-Δ} → q_{t+1-Δ}` under `u_{t-Δ}` (none while the line fills).
    pub fn advance(
        &mut self,
        plant: &Plant,
        command: &Activation,
        next: ArmState,
    ) -> Option<Observed> {
        if self.estimator == Estimator::ForwardModel(ForwardModelVariant::OpenLoop) {
            let q = self.model_state;
            self.model_state = self.predict(plant, &q, command);
        }
        self.line.push_back(next);
        self.commands.push_back(*command);
        if self.line.len() > self.delay + 1 {
            let before = self.line.pop_front().expect("longer than delay + 1");
            let command = self.commands.pop_front().expect("one command per step");
            let after = *self.line.front().expect("not empty");
            Some(Observed {
                before,
                command,
                after,
            })
        } else {
            None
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

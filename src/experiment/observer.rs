//! What the learner knows of the arm (docs/MODEL.md 2.2): the delay line of
//! observations, the commands sent since the newest observation, and the
//! internal model's estimate `q̂_t` (delayed, open-loop or anchored).

use std::collections::VecDeque;

use rand::Rng;

use super::delay_estimate::DelayEstimator;
use crate::config::{Config, Estimator, ForwardModelVariant};
use crate::learn::{ForwardModel, Transition};
use crate::sim::{Activation, ArmState, ForceField, Plant};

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
    /// The online estimate of the delay, when the learner is not told it
    /// (docs/MODEL.md section 7): then `commands` is unused and `sent` holds
    /// the commands of the trial.
    delay_estimator: Option<DelayEstimator>,
    /// Commands `u_0 .. u_t` sent in this trial (with an online estimate).
    sent: Vec<Activation>,
    /// The observation before the newest, `y_t` (with an online estimate).
    previous: ArmState,
}

impl Observer {
    /// The observer of `config`'s sensing, with `model` as its forward model
    /// (`None`: the plant itself) and, when the delay is estimated online,
    /// `delay_estimator` as its estimate so far (a fresh one at the prior
    /// when `None` or made for another range).
    pub fn new(
        config: &Config,
        model: Option<ForwardModel>,
        delay_estimator: Option<DelayEstimator>,
    ) -> Self {
        let delay = config.sensing.delay_steps();
        let delay_estimator = config.sensing.online().map(|online| {
            delay_estimator
                .filter(|e| e.max_lag() == online.max_steps())
                .unwrap_or_else(|| DelayEstimator::new(online))
        });
        let sent = match delay_estimator {
            Some(_) => Vec::with_capacity(config.task.steps_per_trial() + 1),
            None => Vec::new(),
        };
        Self {
            estimator: config.sensing.estimator(),
            delay,
            line: VecDeque::with_capacity(delay + 2),
            commands: VecDeque::with_capacity(delay + 1),
            model_state: ArmState::at_rest(config.task.start_posture()),
            model,
            delay_estimator,
            sent,
            previous: ArmState::at_rest(config.task.start_posture()),
        }
    }

    /// The online delay estimate, when the learner is not told the delay.
    pub fn delay_estimator(&self) -> Option<&DelayEstimator> {
        self.delay_estimator.as_ref()
    }

    /// The delay the learner works with, in control steps: `Δ` when it is
    /// known, the estimate `Δ̂` otherwise.
    pub fn assumed_delay(&self) -> usize {
        self.delay_estimator.as_ref().map_or(self.delay, |e| e.lag)
    }

    /// The most control steps of delay a trial can wait for: the true
    /// `Δ`, or an online estimate's largest lag when that is more (room
    /// for the TD queue, which waits [`Observer::assumed_delay`]).
    pub fn delay_bound(&self) -> usize {
        let lag = self.delay_estimator.as_ref().map_or(0, |e| e.max_lag());
        self.delay.max(lag)
    }

    /// The forward model, if there is one.
    pub fn model(&self) -> Option<&ForwardModel> {
        self.model.as_ref()
    }

    /// The forward model, to train.
    pub fn model_mut(&mut self) -> Option<&mut ForwardModel> {
        self.model.as_mut()
    }

    /// Gives the forward model and the delay estimate back (to a
    /// reconfigured run).
    pub fn into_parts(self) -> (Option<ForwardModel>, Option<DelayEstimator>) {
        (self.model, self.delay_estimator)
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
        self.sent.clear();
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
            Estimator::ForwardModel(ForwardModelVariant::Anchored)
                if self.delay_estimator.is_some() =>
            {
                let mut q = *self.observed();
                let first = self.sent.len() - self.assumed_delay().min(self.sent.len());
                for k in first..self.sent.len() {
                    let u = self.sent[k];
                    q = self.predict(plant, &q, &u);
                }
                q
            }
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

    /// With an online delay estimate, after [`Observer::advance`] (and
    /// before the forward model learns): scores the transition observed
    /// last, `y_t → y_{t+1}`, under every candidate lag (the estimate is
    /// decided at the end of a trial, [`Observer::decide_delay`]).
    pub fn estimate_delay(&mut self, plant: &Plant) {
        let (Some(est), Some(model)) = (self.delay_estimator.as_mut(), self.model.as_ref()) else {
            return;
        };
        let after = self.line.front().expect("reset puts the start state in");
        let before = &self.previous;
        let sent = &self.sent;
        let t = sent.len() - 1;
        est.observe(before, after, &model.params, |lag| {
            let u = if lag <= t {
                sent[t - lag]
            } else {
                Activation::zeros()
            };
            plant.torque(before, &u)
        });
    }

    /// At the end of a training trial: the online estimate moves to the
    /// best-scoring lag if that is clearly better (no-op when `Δ` is known).
    pub fn decide_delay(&mut self) {
        if let Some(est) = self.delay_estimator.as_mut() {
            est.decide();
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
        if self.delay_estimator.is_some() {
            return self.advance_unknown(command, next);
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

    /// [`Observer::advance`] when the learner does not know the delay: the
    /// plant's delay line moves on as ever, and the transition returned for
    /// the forward model to learn is the newest observed one, paired with
    /// the command sent `Δ̂` steps before it (none for the first `Δ̂` steps).
    fn advance_unknown(&mut self, command: &Activation, next: ArmState) -> Option<Observed> {
        let before = *self.observed();
        self.previous = before;
        self.line.push_back(next);
        if self.line.len() > self.delay + 1 {
            self.line.pop_front();
        }
        self.sent.push(*command);
        let t = self.sent.len() - 1;
        let lag = self.assumed_delay();
        (t >= lag).then(|| Observed {
            before,
            command: self.sent[t - lag],
            after: *self.observed(),
        })
    }
}

/// Held-out plant transitions for measuring the forward model's one-step
/// error: exploratory trials (co-contraction plus low-pass noise of sd 0.2)
/// from the start posture, never trained on. The states follow the plant
/// without a field; each transition's change is the one `field` gives from
/// that state (the same states and commands for every field, so the error
/// under a field is the model's error on the plant as the field makes it).
pub fn test_transitions(
    config: &Config,
    count: usize,
    field: ForceField,
    rng: &mut impl Rng,
) -> Vec<Transition> {
    use rand_distr::{Distribution, StandardNormal};
    let plant = &config.plant;
    let changed = plant.with_field(field);
    let start = ArmState::at_rest(config.task.start_posture());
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
            || !config.task.working_area().contains(&hand, next.angle[1])
            || step >= config.task.steps_per_trial();
        if fresh {
            q = start;
            noise = Activation::zeros();
            step = 0;
            continue;
        }
        let after = if field.is_off() {
            next
        } else {
            changed.step(&q, &u)
        };
        let (a, b) = (q.to_array(), after.to_array());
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

//! A training run: the trial loop of MODEL.md sections 2-3 around the plant
//! and the actor-critic, with the TD update of step `k` made once its reward
//! is observable (step `k + Δ`).

use std::collections::VecDeque;

use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use rand_distr::{Distribution, StandardNormal};
use serde::{Deserialize, Serialize};

use super::metrics::{Geometry, Outcome, Recorder, TrialMetrics};
use super::sensing::Sensing;
use crate::error::{Error, Result};
use crate::learn::{ActorCritic, Command, Evaluation, ForwardModel, LearnerState, Transition};
use crate::preset::{self, Config, CriterionSchedule, Estimator, MotorNoise, PresetFile};
use crate::sim::{Activation, ArmState};

/// Training (exploration and learning) or a greedy trial (neither).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Train,
    Greedy,
}

/// The random streams of a run, all derived from the preset's seed.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Rngs {
    pub exploration: ChaCha8Rng,
    pub motor: ChaCha8Rng,
}

/// Stream numbers of the master seed.
const STREAM_INIT: u64 = 0;
const STREAM_EXPLORATION: u64 = 1;
const STREAM_MOTOR: u64 = 2;
const STREAM_GREEDY: u64 = 3;
const STREAM_MODEL: u64 = 4;
const STREAM_TEST_SET: u64 = 5;

fn stream(seed: u64, stream: u64) -> ChaCha8Rng {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    rng.set_stream(stream);
    rng
}

impl Rngs {
    pub fn new(seed: u64) -> Self {
        Self {
            exploration: stream(seed, STREAM_EXPLORATION),
            motor: stream(seed, STREAM_MOTOR),
        }
    }
}

/// One row of a per-step trace (LAB.md "Trace CSV").
#[derive(Clone, Debug, PartialEq)]
pub struct TraceRow {
    /// Time at the start of the step, s.
    pub t: f64,
    /// The plant's state at `t`.
    pub state: [f64; 4],
    /// The learner's estimate `q̂_t`.
    pub estimate: [f64; 4],
    pub hand: [f64; 2],
    pub estimated_hand: [f64; 2],
    /// The command sent, `u_t` (actor output plus exploration).
    pub command: [f64; 6],
    /// The exploration noise applied, `u_t - A(s_t)`.
    pub exploration: [f64; 6],
    /// The activation that reached the plant (after motor noise).
    pub activation: [f64; 6],
    /// Muscle tensions at `t` under that activation, N.
    pub tension: [f64; 6],
    /// `r_{t+1}`.
    pub reward: f64,
    /// The critic's scaled value `(1-γ)V̂(s_t)`.
    pub value: f64,
    /// The TD error of the step, scaled.
    pub td_error: f64,
}

/// Column names of the trace CSV, in the order of [`TraceRow::csv_row`].
pub const TRACE_HEADER: &str = "t,theta1,theta2,dtheta1,dtheta2,est_theta1,est_theta2,est_dtheta1,est_dtheta2,hand_x,hand_y,est_hand_x,est_hand_y,u1,u2,u3,u4,u5,u6,n1,n2,n3,n4,n5,n6,a1,a2,a3,a4,a5,a6,T1,T2,T3,T4,T5,T6,reward,value,td_error";

impl TraceRow {
    pub fn csv_row(&self) -> String {
        let mut cells: Vec<String> = vec![format!("{}", (self.t * 1e9).round() / 1e9)];
        let groups: [&[f64]; 8] = [
            &self.state,
            &self.estimate,
            &self.hand,
            &self.estimated_hand,
            &self.command,
            &self.exploration,
            &self.activation,
            &self.tension,
        ];
        for g in groups {
            cells.extend(g.iter().map(|v| format!("{v:e}")));
        }
        for v in [self.reward, self.value, self.td_error] {
            cells.push(format!("{v:e}"));
        }
        cells.join(",")
    }
}

/// One TD update, as logged by [`Run::log_updates`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct UpdateRecord {
    /// The step `k` that was learned.
    pub step: usize,
    /// The step `t` at which it was learned; `None`: at the end of the trial.
    pub at: Option<usize>,
    /// The reward `r_{k+1}` it used.
    pub reward: f64,
}

/// A step waiting for its reward to become observable.
#[derive(Clone, Debug)]
struct Pending {
    evaluation: Evaluation,
    /// Weight version `evaluation` was computed with.
    version: u64,
    /// `(u - A(s))/σ`.
    explore: Command,
    reward: f64,
    terminal: bool,
}

/// A run: configuration, learner, random streams and history.
#[derive(Clone, Debug)]
pub struct Run {
    pub config: Config,
    pub learner: ActorCritic,
    pub rngs: Rngs,
    /// Trials completed.
    pub trials_done: u64,
    /// Control steps of training completed.
    pub steps_done: u64,
    pub history: Vec<TrialMetrics>,
    /// Weight updates so far in this process (a cache key, not state).
    version: u64,
    pending: VecDeque<Pending>,
    /// Step index of the front of `pending`.
    first_pending: usize,
    pool: Vec<Evaluation>,
    next: Evaluation,
    sensing: Sensing,
    /// Held-out plant transitions for the forward model's one-step error.
    test_set: Vec<Transition>,
    /// The trial at which the MME criterion switched on (derived from the
    /// history, so it needs no saving).
    criterion_on: Option<u64>,
    /// When on, every TD update of the current trial is logged here.
    update_log: Option<Vec<UpdateRecord>>,
    recorder: Recorder,
}

/// A fresh forward model for `config` (deterministic from its seed).
fn fresh_model(config: &Config) -> ForwardModel {
    let f = &config.forward_model;
    let mut rng = stream(config.seed, STREAM_MODEL);
    ForwardModel::new(f.params, f.hidden, f.init_weight, &mut rng)
}

impl Run {
    /// A fresh run with the paper's initialisation, seeded from the preset.
    pub fn new(config: Config) -> Self {
        let l = &config.learner;
        let mut init = stream(config.seed, STREAM_INIT);
        let learner = ActorCritic::new(
            l.params,
            l.features.clone(),
            l.actor_hidden,
            l.critic_hidden,
            l.init_weight,
            l.actor_output_bias,
            l.critic_output_bias,
            &mut init,
        );
        let rngs = Rngs::new(config.seed);
        let model = matches!(config.sensing.estimator, Estimator::ForwardModel(_))
            .then(|| fresh_model(&config));
        Self::from_parts(config, learner, model, rngs, 0, 0, Vec::new())
    }

    /// A run from saved parts (a checkpoint).
    pub fn from_parts(
        config: Config,
        learner: ActorCritic,
        model: Option<ForwardModel>,
        rngs: Rngs,
        trials_done: u64,
        steps_done: u64,
        history: Vec<TrialMetrics>,
    ) -> Self {
        let t = &config.task;
        let geometry = Geometry {
            start: t.start,
            goal: t.goal,
            goal_radius: t.goal_radius,
            dt: config.plant.dt,
        };
        let capacity = config.sensing.delay_steps + 2;
        let next = learner.evaluation();
        let criterion_on = criterion_switch(&config.reward.criterion_weight, &history);
        let model = model.map(|mut m| {
            m.params = config.forward_model.params;
            m
        });
        let test_set = if model.is_some() {
            let mut rng = stream(config.seed, STREAM_TEST_SET);
            super::sensing::test_transitions(
                &config,
                config.forward_model.test_transitions,
                &mut rng,
            )
        } else {
            Vec::new()
        };
        Self {
            recorder: Recorder::new(geometry, t.steps_per_trial),
            pending: VecDeque::with_capacity(capacity),
            first_pending: 0,
            pool: (0..capacity).map(|_| learner.evaluation()).collect(),
            next,
            sensing: Sensing::new(&config, model),
            test_set,
            update_log: None,
            criterion_on,
            config,
            learner,
            rngs,
            trials_done,
            steps_done,
            history,
            version: 0,
        }
    }

    /// Switches the MME criterion on when its schedule says so.
    fn update_criterion(&mut self) {
        if self.criterion_on.is_none() {
            let schedule = self.config.reward.criterion_weight;
            let success = super::metrics::last_window(&self.history, 1000).success_rate;
            if schedule.switches_on(self.trials_done, success) {
                self.criterion_on = Some(self.trials_done);
            }
        }
    }

    /// The criterion weight `c` of the next trial.
    pub fn criterion_weight(&self) -> f64 {
        self.config
            .reward
            .criterion_weight
            .at(self.trials_done, self.criterion_on)
    }

    /// Turns the log of TD updates on (cleared at the start of each trial)
    /// or off.
    pub fn log_updates(&mut self, on: bool) {
        self.update_log = on.then(Vec::new);
    }

    /// The TD updates of the latest trial, when logging is on.
    pub fn update_log(&self) -> Option<&[UpdateRecord]> {
        self.update_log.as_deref()
    }

    /// TD updates made by this process so far.
    pub fn updates(&self) -> u64 {
        self.version
    }

    /// Trains one trial and appends its metrics to the history.
    pub fn train_trial(&mut self) -> &TrialMetrics {
        self.train_trial_traced(None)
    }

    /// Trains one trial, recording its per-step trace into `trace` (the TD
    /// errors of a training trace are NaN: they are computed when each
    /// step's reward is observed, possibly after the step).
    pub fn train_trial_traced(&mut self, trace: Option<&mut Vec<TraceRow>>) -> &TrialMetrics {
        self.update_criterion();
        let mut rngs = self.rngs.clone();
        let m = self.trial(Mode::Train, &mut rngs, trace);
        self.rngs = rngs;
        self.trials_done += 1;
        self.steps_done += u64::from(m.steps);
        self.history.push(m);
        self.history.last().expect("just pushed")
    }

    /// Applies a changed configuration at a trial boundary (a knob of the
    /// terminal lab): sensing, noise, reward, rates and exploration may
    /// change; the learner's architecture may not.
    pub fn reconfigure(&mut self, file: PresetFile) -> Result<()> {
        let config = preset::validate(file).map_err(Error::input)?;
        let (old, new) = (&self.config.learner, &config.learner);
        if (old.features != new.features)
            || (old.actor_hidden, old.critic_hidden) != (new.actor_hidden, new.critic_hidden)
        {
            return Err(Error::input(
                "the learner's receptive fields and hidden layers cannot change during a run",
            ));
        }
        let mut learner = self.learner.clone();
        learner.params = config.learner.params;
        let history = std::mem::take(&mut self.history);
        let model = match (self.sensing.model.take(), config.sensing.estimator) {
            (Some(m), _) => Some(m),
            (None, Estimator::ForwardModel(_)) => Some(fresh_model(&config)),
            (None, _) => None,
        };
        *self = Self::from_parts(
            config,
            learner,
            model,
            self.rngs.clone(),
            self.trials_done,
            self.steps_done,
            history,
        );
        Ok(())
    }

    /// A greedy trial (no exploration, no learning); the run is unchanged.
    /// Motor noise, if any, comes from a stream of its own, so greedy trials
    /// never disturb training.
    pub fn greedy_trial(&mut self, index: u64, trace: Option<&mut Vec<TraceRow>>) -> TrialMetrics {
        let mut greedy = stream(self.config.seed, STREAM_GREEDY);
        greedy.set_word_pos(u128::from(index) * 1_000_000);
        let mut rngs = Rngs {
            exploration: greedy.clone(),
            motor: greedy,
        };
        self.trial(Mode::Greedy, &mut rngs, trace)
    }

    /// The forward model, if the run has one.
    pub fn model(&self) -> Option<&ForwardModel> {
        self.sensing.model.as_ref()
    }

    /// The learner's state vector `s = (q̂, u_{t-1})`.
    fn learner_state(estimate: &ArmState, previous: &Activation) -> LearnerState {
        let q = estimate.to_array();
        LearnerState::from_fn(|i, _| if i < 4 { q[i] } else { previous[i - 4] })
    }

    /// TD updates for the pending steps whose rewards are observable at step
    /// `t` (all of them when `t` is `None`, at the end of a trial).
    /// `current` holds the receptive fields of the learner's state at `t`
    /// (the successor of the newest pending step); `None` after a terminal
    /// step.
    fn learn(&mut self, t: Option<usize>, mut current: Option<&mut Evaluation>) {
        let delay = self.config.sensing.delay_steps;
        while !self.pending.is_empty() {
            if t.is_some_and(|t| self.first_pending + 1 + delay > t) {
                break;
            }
            let mut rec = self.pending.pop_front().expect("not empty");
            if let Some(log) = self.update_log.as_mut() {
                log.push(UpdateRecord {
                    step: self.first_pending,
                    at: t,
                    reward: rec.reward,
                });
            }
            self.first_pending += 1;
            if rec.version != self.version {
                self.learner.forward(&mut rec.evaluation);
            }
            let next_value = if rec.terminal {
                None
            } else if let Some(succ) = self.pending.front_mut() {
                Some(self.learner.forward_value(&mut succ.evaluation))
            } else {
                current
                    .as_deref_mut()
                    .map(|ev| self.learner.forward_value(ev))
            };
            let delta = self
                .learner
                .td_error(rec.evaluation.value(), rec.reward, next_value);
            self.learner
                .update(&mut rec.evaluation, &rec.explore, delta);
            self.version += 1;
            self.pool.push(rec.evaluation);
        }
    }

    fn trial(
        &mut self,
        mode: Mode,
        rngs: &mut Rngs,
        mut trace: Option<&mut Vec<TraceRow>>,
    ) -> TrialMetrics {
        let config = &self.config;
        let plant = config.plant;
        let task = config.task;
        let steps = task.steps_per_trial;
        let learning = mode == Mode::Train;
        let exploration = config.learner.exploration;
        let filter = (-plant.dt / exploration.time_constant).exp();
        let kick = (1.0 - filter * filter).sqrt();
        let motor_noise = config.motor_noise;
        let criterion = config
            .reward
            .criterion_weight
            .at(self.trials_done, self.criterion_on);
        let error_unit = config.reward.error_unit;
        let snapshot = learning.then(|| {
            (
                self.learner.actor.weights.clone(),
                self.learner.critic.weights.clone(),
                self.sensing
                    .model
                    .as_ref()
                    .map(|m| m.network.weights.clone()),
            )
        });

        let mut q = ArmState::at_rest(task.start_posture);
        let mut previous = Activation::zeros();
        let mut noise = Command::zeros();
        if learning {
            self.learner.reset_traces();
        }
        self.recorder.reset(plant.arm.hand(&q.angle));
        self.sensing.reset(q);
        for rec in self.pending.drain(..) {
            self.pool.push(rec.evaluation);
        }
        self.first_pending = 0;
        if let Some(log) = self.update_log.as_mut() {
            log.clear();
        }
        let uses_model = self.sensing.uses_model();
        let mut outcome = Outcome::Timeout;
        let mut estimate = self.sensing.estimate(&plant);
        let mut s = Self::learner_state(&estimate, &previous);
        let mut eval = self.pool.pop().unwrap_or_else(|| self.learner.evaluation());
        for t in 0..steps {
            self.learner.set_state(&s, &mut eval);
            if learning {
                self.learn(Some(t), Some(&mut eval));
            }
            self.learner.forward(&mut eval);
            let action = eval.command();
            let value = eval.value();
            let sd = if learning {
                let level = (value / exploration.full_value).clamp(0.0, 1.0);
                exploration.initial_sd - (exploration.initial_sd - exploration.final_sd) * level
            } else {
                0.0
            };
            if learning {
                for n in noise.iter_mut() {
                    let xi: f64 = StandardNormal.sample(&mut rngs.exploration);
                    *n = filter * *n + kick * sd * xi;
                }
            }
            let command = (action + noise).map(|v| v.clamp(0.0, 1.0));
            let applied = command - action;
            let explore = if sd > 0.0 {
                applied / sd
            } else {
                Command::zeros()
            };
            let activation = apply_motor_noise(motor_noise, &command, &mut rngs.motor);
            let tension = plant.tension(&q, &activation);
            let next = plant.step(&q, &activation);
            let mut terminal = true;
            let mut reward = -1.0;
            let mut model_error = None;
            let (mut hand, mut speed) = (plant.arm.hand(&q.angle), 0.0);
            let mut next_estimate = estimate;
            if next.is_finite() {
                self.sensing.advance(&plant, &command, next, learning);
                next_estimate = self.sensing.estimate(&plant);
                hand = plant.arm.hand(&next.angle);
                speed = plant.arm.hand_velocity(&next).norm();
                model_error =
                    uses_model.then(|| (hand - plant.arm.hand(&next_estimate.angle)).norm());
                if !next_estimate.is_finite() {
                    outcome = Outcome::Diverged;
                } else if !task.working_area.contains(&hand, next.angle[1]) {
                    outcome = Outcome::LeftWorkingArea;
                } else {
                    terminal = false;
                    let r_e = model_error.map_or(0.0, |e| (e / error_unit).powi(2));
                    reward = step_reward(self.recorder.in_goal(&hand), criterion, r_e);
                }
            } else {
                outcome = Outcome::Diverged;
            }
            self.recorder.step(
                activation.mean(),
                tension.sum(),
                sd,
                hand,
                speed,
                reward,
                model_error,
            );
            if let Some(rows) = trace.as_deref_mut() {
                rows.push(TraceRow {
                    t: t as f64 * plant.dt,
                    state: q.to_array(),
                    estimate: estimate.to_array(),
                    hand: plant.arm.hand(&q.angle).into(),
                    estimated_hand: plant.arm.hand(&estimate.angle).into(),
                    command: command.into(),
                    exploration: applied.into(),
                    activation: activation.into(),
                    tension: tension.into(),
                    reward,
                    value,
                    td_error: f64::NAN,
                });
            }
            if outcome == Outcome::Diverged {
                break;
            }
            if learning {
                self.pending.push_back(Pending {
                    evaluation: eval,
                    version: self.version,
                    explore,
                    reward,
                    terminal,
                });
                eval = self.pool.pop().unwrap_or_else(|| self.learner.evaluation());
            }
            q = next;
            previous = command;
            estimate = next_estimate;
            s = Self::learner_state(&estimate, &previous);
            if !learning {
                if let Some(row) = trace.as_deref_mut().and_then(|rows| rows.last_mut()) {
                    let next_value = (!terminal).then(|| {
                        self.learner.set_state(&s, &mut self.next);
                        self.learner.forward_value(&mut self.next)
                    });
                    row.td_error = self.learner.td_error(value, reward, next_value);
                }
            }
            if terminal {
                break;
            }
        }
        if learning {
            let current = if outcome == Outcome::Timeout {
                self.learner.set_state(&s, &mut eval);
                Some(&mut eval)
            } else {
                None
            };
            self.learn(None, current);
            let model_finite = self
                .sensing
                .model
                .as_ref()
                .is_none_or(|m| m.network.weights.is_finite());
            if let Some((actor, critic, model)) = snapshot {
                if !self.learner.is_finite() || !model_finite {
                    self.learner.actor.weights = actor;
                    self.learner.critic.weights = critic;
                    if let (Some(m), Some(w)) = (self.sensing.model.as_mut(), model) {
                        m.network.weights = w;
                    }
                    outcome = Outcome::Diverged;
                }
            }
        }
        self.pool.push(eval);
        let mut metrics = self.recorder.finish(self.trials_done, outcome);
        if let Some(model) = self.sensing.model.as_mut() {
            metrics.model_test_error = Some(model.test_error(&self.test_set));
        }
        metrics
    }
}

/// The trial at which `schedule` switched the criterion on over `history`
/// (the same rule [`Run`] applies before each trial, replayed).
fn criterion_switch(schedule: &CriterionSchedule, history: &[TrialMetrics]) -> Option<u64> {
    let window = 1000;
    let mut reached = 0usize;
    for t in 0..=history.len() {
        if t > 0 {
            reached += usize::from(history[t - 1].reached);
            if t > window {
                reached -= usize::from(history[t - 1 - window].reached);
            }
        }
        let n = t.min(window);
        let rate = if n == 0 {
            0.0
        } else {
            reached as f64 / n as f64
        };
        if schedule.switches_on(t as u64, rate) {
            return Some(t as u64);
        }
    }
    None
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

/// Biological motor noise, unknown to the learner (MODEL.md 2.3), added to
/// the command before the plant; the result is clamped to `[0, 1]`.
pub fn apply_motor_noise(
    noise: MotorNoise,
    u: &Activation,
    rng: &mut impl rand::Rng,
) -> Activation {
    match noise {
        MotorNoise::Off => *u,
        MotorNoise::SignalDependent(k) => u.map(|u| {
            let xi: f64 = StandardNormal.sample(rng);
            (u + k * u * xi).clamp(0.0, 1.0)
        }),
        MotorNoise::Constant(sigma) => u.map(|u| {
            let xi: f64 = StandardNormal.sample(rng);
            (u + sigma * xi).clamp(0.0, 1.0)
        }),
    }
}

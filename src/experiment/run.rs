//! A training run: the trial loop of docs/MODEL.md sections 2-3 around the plant
//! and the actor-critic. One control step, in order: the learner's state
//! estimate, the actor's command plus exploration, motor noise, the plant
//! (`environment.rs`), the forward model's training on what has
//! just become observable, the metrics and trace, and the delayed TD update
//! ([`DelayedTd`]).

mod trial;

use super::criterion::{switch_trial_of, switches_on_after};
use super::delay_estimate::DelayEstimator;
use super::journal::Journal;
use super::metrics::{Recorder, TrialMetrics};
use super::observer::{test_transitions, Observer};
use super::rngs::{stream, Rngs, TargetSchedule, STREAM_INIT, STREAM_MODEL, STREAM_TEST_SET};
use super::td::{DelayedTd, UpdateRecord};
use super::trace::TraceRow;
use crate::config::Config;
use crate::error::{Error, Result};
use crate::learn::{ActorCritic, Evaluation, ForwardModel, LearnerState, Transition};
use crate::sim::{Activation, ArmState, ForceField, Plant};
use rand::Rng;

/// Whether the force field acts in a trial, and whether the trial is a
/// catch trial (one of the schedule's field phase with the field off).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct FieldState {
    pub on: bool,
    pub catch: bool,
}

/// Training (exploration and learning) or a greedy trial (neither).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Mode {
    Train,
    Greedy,
}

/// A run: configuration, learner, random streams and history (in bounded
/// memory: see [`Journal`]).
#[derive(Clone, Debug)]
pub struct Run {
    pub config: Config,
    pub learner: ActorCritic,
    pub rngs: Rngs,
    /// Trials completed.
    pub trials_done: u64,
    /// Control steps of training completed.
    pub steps_done: u64,
    pub history: Journal,
    td: DelayedTd,
    /// Scratch evaluation for the TD errors of a greedy trace.
    scratch: Evaluation,
    observer: Observer,
    /// Held-out plant transitions for the forward model's one-step error.
    test_set: Vec<Transition>,
    /// The same transitions under the task's force field, for the trials
    /// the field acts in (made when such a trial first needs them, again
    /// when a knob changes the field).
    field_test_set: Option<(ForceField, Vec<Transition>)>,
    /// The trial at which the MME criterion switched on (derived from the
    /// history, so it needs no saving).
    criterion_on: Option<u64>,
    recorder: Recorder,
}

/// A fresh forward model for `config` (deterministic from its seed).
fn fresh_model(config: &Config) -> ForwardModel {
    let f = &config.forward_model;
    let mut rng = stream(config.seed, STREAM_MODEL);
    ForwardModel::new(f.params(), f.hidden(), f.init_weight(), &mut rng)
}

/// The learner's state vector `s = (q̂, u_{t-1}, cue)`, where `cue` is the
/// task-dependent part ([`crate::task::Task::cue`]): none for a single
/// reach (its entries stay 0, and the learner's receptive fields read only
/// the first 10), for several targets how far each joint still has to
/// turn to the target's posture.
fn learner_state(
    estimate: &ArmState,
    previous: &Activation,
    cue: Option<[f64; 2]>,
) -> LearnerState {
    let q = estimate.to_array();
    let cue = cue.unwrap_or_default();
    LearnerState::from_fn(|i, _| match i {
        0..4 => q[i],
        4..10 => previous[i - 4],
        _ => cue[i - 10],
    })
}

impl Run {
    /// A fresh run with the paper's initialisation, seeded from the preset.
    pub fn new(config: Config) -> Self {
        let l = &config.learner;
        let mut init = stream(config.seed, STREAM_INIT);
        let learner = ActorCritic::new(
            l.params(),
            l.features().clone(),
            l.actor_hidden(),
            l.critic_hidden(),
            l.init_weight(),
            l.actor_output_bias(),
            l.critic_output_bias(),
            &mut init,
        );
        let rngs = Rngs::for_run(
            config.seed,
            config.task.force_field_schedule().is_some(),
            config.task.target_count(),
        );
        let model = config.sensing.uses_model().then(|| fresh_model(&config));
        Self::from_parts(config, learner, model, None, rngs, 0, 0, Journal::new())
    }

    /// A run from saved parts (a checkpoint). `delay_estimator` is the
    /// online delay estimate so far (used when `config` estimates the delay
    /// and it fits its range; otherwise a fresh one starts at the prior).
    #[allow(clippy::too_many_arguments)]
    pub fn from_parts(
        config: Config,
        learner: ActorCritic,
        model: Option<ForwardModel>,
        delay_estimator: Option<DelayEstimator>,
        rngs: Rngs,
        trials_done: u64,
        steps_done: u64,
        history: Journal,
    ) -> Self {
        let criterion_on = switch_trial_of(&config.reward.criterion_weight(), &history);
        Self::assemble(
            config,
            learner,
            model,
            delay_estimator,
            rngs,
            (trials_done, steps_done),
            history,
            criterion_on,
        )
    }

    /// [`Run::from_parts`] with the criterion's switch-on trial known.
    #[allow(clippy::too_many_arguments)]
    fn assemble(
        config: Config,
        learner: ActorCritic,
        model: Option<ForwardModel>,
        delay_estimator: Option<DelayEstimator>,
        mut rngs: Rngs,
        (trials_done, steps_done): (u64, u64),
        history: Journal,
        criterion_on: Option<u64>,
    ) -> Self {
        if config.task.force_field_schedule().is_some() && rngs.catch.is_none() {
            rngs.catch = Some(Rngs::fresh_catch(config.seed));
        }
        if config.task.target_count() > 1 && rngs.targets.is_none() {
            rngs.targets = Some(TargetSchedule::fresh(config.seed));
        }
        let model = model.map(|mut m| {
            m.params = config.forward_model.params();
            m
        });
        let test_set = if model.is_some() {
            let mut rng = stream(config.seed, STREAM_TEST_SET);
            test_transitions(
                &config,
                config.forward_model.test_transitions(),
                ForceField::Off,
                &mut rng,
            )
        } else {
            Vec::new()
        };
        let observer = Observer::new(&config, model, delay_estimator);
        Self {
            recorder: Recorder::new(config.task.clone(), config.plant.dt),
            td: DelayedTd::new(observer.delay_bound(), &learner),
            scratch: learner.evaluation(),
            observer,
            test_set,
            field_test_set: None,
            criterion_on,
            config,
            learner,
            rngs,
            trials_done,
            steps_done,
            history,
        }
    }

    /// The criterion weight `c` of the next trial.
    pub fn criterion_weight(&self) -> f64 {
        self.config
            .reward
            .criterion_weight()
            .at(self.trials_done, self.criterion_on)
    }

    /// Turns the log of TD updates on (cleared at the start of each trial)
    /// or off.
    pub fn log_updates(&mut self, on: bool) {
        self.td.log_updates(on);
    }

    /// The TD updates of the latest trial, when logging is on.
    pub fn update_log(&self) -> Option<&[UpdateRecord]> {
        self.td.update_log()
    }

    /// The forward model, if the run has one.
    pub fn model(&self) -> Option<&ForwardModel> {
        self.observer.model()
    }

    /// The learner's estimate of the sensory delay, s, when it is not told
    /// the delay (`sensing.delay_estimate: Online(..)`); `None` when the
    /// delay is known. It changes at trial boundaries.
    pub fn estimated_delay(&self) -> Option<f64> {
        self.observer
            .delay_estimator()
            .map(|e| e.lag as f64 * self.config.plant.dt)
    }

    /// The online delay estimate's state (scores and fits), if any.
    pub fn delay_estimator(&self) -> Option<&DelayEstimator> {
        self.observer.delay_estimator()
    }

    /// Trains one trial and appends its metrics to the history.
    pub fn train_trial(&mut self) -> &TrialMetrics {
        self.train_trial_traced(None)
    }

    /// Trains one trial, recording its per-step trace into `trace` (the TD
    /// errors of a training trace are NaN: they are computed when each
    /// step's reward is observed, possibly after the step).
    pub fn train_trial_traced(&mut self, trace: Option<&mut Vec<TraceRow>>) -> &TrialMetrics {
        self.change_delay_if_due();
        if self.criterion_on.is_none()
            && switches_on_after(&self.config.reward.criterion_weight(), &self.history)
        {
            self.criterion_on = Some(self.trials_done);
        }
        let mut rngs = self.rngs.clone();
        let task = &self.config.task;
        let scheduled = task.field_scheduled(self.trials_done);
        let catch = match rngs.catch.as_mut() {
            Some(rng) if scheduled => {
                rng.random::<f64>() < task.catch_probability(self.trials_done)
            }
            _ => false,
        };
        let field = FieldState {
            on: scheduled && !catch,
            catch,
        };
        let target = match rngs.targets.as_mut() {
            Some(schedule) => schedule.next(task.target_count()),
            None => 0,
        };
        let m = self.trial(Mode::Train, &mut rngs, trace, field, target);
        self.rngs = rngs;
        self.trials_done += 1;
        self.steps_done += u64::from(m.steps);
        self.history.push(m);
        self.history.last().expect("just pushed")
    }

    /// A greedy trial (no exploration, no learning); the run is unchanged.
    /// Motor noise, if any, comes from a stream of its own, so greedy trials
    /// never disturb training. The force field acts if it would in the next
    /// training trial (by the schedule; greedy trials are never catch trials).
    /// It reaches for target `index % n` of the task's `n` (so successive
    /// indices cycle through them; the target schedule is not consumed).
    pub fn greedy_trial(&mut self, index: u64, trace: Option<&mut Vec<TraceRow>>) -> TrialMetrics {
        let n = self.config.task.target_count() as u64;
        self.greedy_trial_to(index, (index % n) as usize, trace)
    }

    /// [`Run::greedy_trial`] reaching for target `target` (below the task's
    /// target count).
    pub fn greedy_trial_to(
        &mut self,
        index: u64,
        target: usize,
        trace: Option<&mut Vec<TraceRow>>,
    ) -> TrialMetrics {
        assert!(
            target < self.config.task.target_count(),
            "no target {target}"
        );
        let mut rngs = Rngs::greedy(self.config.seed, index);
        let field = FieldState {
            on: self.config.task.field_scheduled(self.trials_done),
            catch: false,
        };
        self.trial(Mode::Greedy, &mut rngs, trace, field, target)
    }

    /// Applies `sensing.delay_change` at its trial, as the lab's delay
    /// knob would (a checkpoint saved before that trial applies it when
    /// resumed, one saved after it holds the new delay already).
    fn change_delay_if_due(&mut self) {
        let sensing = self.config.sensing;
        let Some(change) = sensing.delay_change() else {
            return;
        };
        if change.at() != self.trials_done || change.delay() == sensing.delay() {
            return;
        }
        let mut config = self.config.clone();
        config.sensing = sensing
            .delay_changed(change.delay(), config.plant.dt)
            .expect("validated with the preset");
        self.reconfigure(config)
            .expect("a delay change keeps the learner's shape");
    }

    /// The plant of a trial: the configured one, with the task's force
    /// field when `field.on`.
    fn trial_plant(&self, field: FieldState) -> Plant {
        if field.on {
            self.config.plant.with_field(self.config.task.force_field())
        } else {
            self.config.plant
        }
    }

    /// Applies a changed configuration at a trial boundary (a knob of the
    /// terminal lab): sensing, noise, reward, rates and exploration may
    /// change; the learner's architecture may not.
    pub fn reconfigure(&mut self, config: Config) -> Result<()> {
        let (old, new) = (&self.config.learner, &config.learner);
        if (old.features() != new.features())
            || (old.actor_hidden(), old.critic_hidden())
                != (new.actor_hidden(), new.critic_hidden())
        {
            return Err(Error::input(
                "the learner's receptive fields and hidden layers cannot change during a run",
            ));
        }
        let mut learner = self.learner.clone();
        learner.params = config.learner.params();
        let history = std::mem::take(&mut self.history);
        let mut rngs = self.rngs.clone();
        if config.task.force_field_schedule().is_none() {
            // No schedule, no catch trials (a knob set the field).
            rngs.catch = None;
        }
        let observer = std::mem::replace(&mut self.observer, Observer::new(&config, None, None));
        let (model, delay_estimator) = observer.into_parts();
        let model = match (model, config.sensing.uses_model()) {
            (Some(m), _) => Some(m),
            (None, true) => Some(fresh_model(&config)),
            (None, false) => None,
        };
        // The switch-on trial depends on the schedule's start and
        // threshold only: replayed over the history when they change.
        let (old, new) = (
            self.config.reward.criterion_weight(),
            config.reward.criterion_weight(),
        );
        let criterion_on =
            if (old.start(), old.after_success()) == (new.start(), new.after_success()) {
                self.criterion_on
            } else {
                switch_trial_of(&new, &history)
            };
        *self = Self::assemble(
            config,
            learner,
            model,
            delay_estimator,
            rngs,
            (self.trials_done, self.steps_done),
            history,
            criterion_on,
        );
        Ok(())
    }

    /// The held-out transitions under the task's force field (the same
    /// states and commands as the null-field ones, from the same stream).
    fn make_field_test_set(&mut self) {
        let field = self.config.task.force_field();
        if self
            .field_test_set
            .as_ref()
            .is_none_or(|(f, _)| *f != field)
        {
            let mut rng = stream(self.config.seed, STREAM_TEST_SET);
            let count = self.config.forward_model.test_transitions();
            let set = test_transitions(&self.config, count, field, &mut rng);
            self.field_test_set = Some((field, set));
        }
    }

    /// The TD error of a greedy step that led to state `s` (for its trace).
    fn greedy_td_error(
        &mut self,
        s: &LearnerState,
        value: f64,
        reward: f64,
        terminal: bool,
    ) -> f64 {
        let next_value = (!terminal).then(|| {
            self.learner.set_state(s, &mut self.scratch);
            self.learner.forward_value(&mut self.scratch)
        });
        self.learner.td_error(value, reward, next_value)
    }
}

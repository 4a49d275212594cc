//! One trial of a [`Run`], in stages: its set-up, and for every control
//! step the policy (the actor's command plus exploration and motor noise),
//! the environment (`environment.rs`), the record (metrics and trace) and
//! the learning (the delayed TD queue); then the end-of-trial learning
//! (rollback on divergence) and the trial's metrics.

use nalgebra::Vector2;

use super::{learner_state, FieldState, Mode, Run};
use crate::config::{Exploration, MotorNoise};
use crate::experiment::environment::{environment_step, EnvStep, Now, Sent, Weights};
use crate::experiment::metrics::{cocontraction, Outcome, StepSample, TrialMetrics};
use crate::experiment::noise::{apply_motor_noise, ExplorationNoise};
use crate::experiment::rngs::Rngs;
use crate::experiment::rollback::Rollback;
use crate::experiment::td::Slot;
use crate::experiment::trace::TraceRow;
use crate::learn::{LearnerState, MotorCommand};
use crate::sim::{Activation, ArmState, Plant};
use crate::task::Goal;

/// What stays fixed over one trial.
struct TrialSetup {
    /// Training (exploration and learning) rather than a greedy trial.
    learning: bool,
    /// The trial's plant (with the force field when it acts).
    plant: Plant,
    exploration: Exploration,
    motor_noise: MotorNoise,
    /// The criterion weight `c` of the trial.
    criterion: f64,
    /// The effort term's weight `e·p_t` of the trial.
    effort: f64,
    /// The trial's target (an index into the task's goals).
    target: usize,
    /// Its goal.
    goal: Goal,
}

/// The arm and the learner's view of it at the start of a control step.
struct Cursor {
    /// `q_t`.
    q: ArmState,
    /// The hand at `q_t`.
    hand: Vector2<f64>,
    /// `u_{t-1}`.
    previous: Activation,
    /// `q̂_t`.
    estimate: ArmState,
    /// The learner's state `s_t`.
    s: LearnerState,
    /// The TD queue's slot of the evaluation at `s_t`.
    eval: Slot,
}

/// What the policy did in one control step.
struct Act {
    sent: Sent,
    /// The exploration applied, `u_t - A(s_t)` (after clamping).
    applied: MotorCommand,
    /// `(u_t - A(s_t))/σ` (zero without exploration).
    explore: MotorCommand,
    /// The exploration sd `σ`.
    sd: f64,
    /// The critic's value `V(s_t)`.
    value: f64,
}

impl Run {
    /// Runs one trial in `mode` with the streams `rngs` and the force field
    /// as `field` says, recording its per-step trace into `trace`; returns
    /// its metrics (the history is the caller's).
    pub(super) fn trial(
        &mut self,
        mode: Mode,
        rngs: &mut Rngs,
        mut trace: Option<&mut Vec<TraceRow>>,
        field: FieldState,
        target: usize,
    ) -> TrialMetrics {
        let setup = self.trial_setup(mode, field, target);
        let rollback = setup
            .learning
            .then(|| Rollback::take(&self.learner, self.observer.model()));
        let mut noise = ExplorationNoise::new(&setup.exploration, setup.plant.dt);
        let mut cur = self.start_trial(&setup);
        let mut outcome = Outcome::Timeout;
        for t in 0..self.config.task.steps_per_trial() {
            let act = self.policy(&setup, &cur, t, &mut noise, rngs);
            let now = Now {
                t,
                q: &cur.q,
                hand: cur.hand,
                estimate: &cur.estimate,
            };
            let step = environment_step(
                &self.config,
                &setup.goal,
                &setup.plant,
                &mut self.observer,
                now,
                &act.sent,
                Weights {
                    criterion: setup.criterion,
                    effort: setup.effort,
                },
                setup.learning,
            );
            self.record(&setup.plant, &cur, &act, &step, t, trace.as_deref_mut());
            if let Some(end) = step.end {
                outcome = end;
            }
            if outcome == Outcome::Diverged {
                break;
            }
            let terminal = step.end.is_some();
            self.learn_step(&setup, &mut cur, &act, &step, trace.as_deref_mut());
            if terminal {
                break;
            }
        }
        if let Some(rollback) = rollback {
            outcome = self.learn_at_end(rollback, &cur, outcome);
        }
        self.td.recycle(cur.eval);
        if setup.learning {
            self.observer.decide_delay();
        }
        let mut metrics = self.trial_metrics(outcome, field, setup.learning);
        metrics.target = Some(target as u32);
        metrics
    }

    /// The fixed settings of a trial in `mode` with `field`, reaching for
    /// target `target`.
    fn trial_setup(&self, mode: Mode, field: FieldState, target: usize) -> TrialSetup {
        TrialSetup {
            target,
            goal: self.config.task.goal(target),
            learning: mode == Mode::Train,
            plant: self.trial_plant(field),
            exploration: self.config.learner.exploration(),
            motor_noise: self.config.motor_noise,
            criterion: self.criterion_weight(),
            effort: self
                .config
                .reward
                .effort_at(self.trials_done, self.criterion_on),
        }
    }

    /// Starts a trial: the arm at rest at the task's start, the traces,
    /// recorder, observer and TD queue reset (the queue waiting for the
    /// delay the observer assumes), the first state and its slot.
    fn start_trial(&mut self, setup: &TrialSetup) -> Cursor {
        let task = &self.config.task;
        let q = ArmState::at_rest(task.start_posture());
        let hand = setup.plant.arm.hand(&q.angle);
        let previous = Activation::zeros();
        if setup.learning {
            self.learner.reset_traces();
            self.learner.params = self.config.learner.params_under(setup.criterion);
        }
        self.recorder.reset(hand, setup.goal);
        self.observer.reset(q);
        self.td.reset(self.observer.assumed_delay());
        let estimate = self.observer.estimate(&setup.plant);
        let s = learner_state(
            &estimate,
            &previous,
            task.cue(setup.target, &estimate.angle),
        );
        let eval = self.td.evaluation(&self.learner);
        Cursor {
            q,
            hand,
            previous,
            estimate,
            s,
            eval,
        }
    }

    /// The policy stage of step `t`: the learner at `s_t` (learning first
    /// what has become observable, when training), the actor's command plus
    /// the exploration noise, clamped, and the motor noise on it.
    fn policy(
        &mut self,
        setup: &TrialSetup,
        cur: &Cursor,
        t: usize,
        noise: &mut ExplorationNoise,
        rngs: &mut Rngs,
    ) -> Act {
        self.learner.set_state(&cur.s, self.td.slot_mut(cur.eval));
        if setup.learning {
            self.td
                .learn(&mut self.learner, Some(t), Some(cur.eval), true);
        }
        let ev = self.td.forwarded(&self.learner, cur.eval);
        let action = ev.command();
        let value = ev.value();
        let sd = if setup.learning {
            setup.exploration.sd_under(value, setup.criterion)
        } else {
            0.0
        };
        if setup.learning {
            noise.advance(sd, &mut rngs.exploration);
        }
        let command = (action + noise.value()).map(|v| v.clamp(0.0, 1.0));
        let applied = command - action;
        let explore = if sd > 0.0 {
            applied / sd
        } else {
            MotorCommand::zeros()
        };
        let sent = Sent {
            command,
            activation: apply_motor_noise(setup.motor_noise, &command, &mut rngs.motor),
        };
        Act {
            sent,
            applied,
            explore,
            sd,
            value,
        }
    }

    /// The record stage of step `t`: the metrics' sample and, if asked
    /// for, the trace row (its TD error NaN until [`Run::learn_step`]).
    fn record(
        &mut self,
        plant: &Plant,
        cur: &Cursor,
        act: &Act,
        step: &EnvStep,
        t: usize,
        trace: Option<&mut Vec<TraceRow>>,
    ) {
        self.recorder.step(&StepSample {
            mean_activation: act.sent.activation.mean(),
            tension_sum: step.tension.sum(),
            cocontraction: cocontraction(&step.tension),
            exploration_sd: act.sd,
            hand: step.hand,
            in_goal: step.in_goal,
            hand_speed: step.speed,
            reward: step.reward,
            model_error: step.model_error,
            model_step_error: step.model_step_error,
        });
        if let Some(rows) = trace {
            rows.push(TraceRow {
                t: t as f64 * plant.dt,
                state: cur.q.to_array(),
                estimate: cur.estimate.to_array(),
                hand: cur.hand.into(),
                estimated_hand: plant.arm.hand(&cur.estimate.angle).into(),
                command: act.sent.command.into(),
                exploration: act.applied.into(),
                activation: act.sent.activation.into(),
                tension: step.tension.into(),
                reward: step.reward,
                value: act.value,
                td_error: f64::NAN,
            });
        }
    }

    /// The learn stage of a step that did not diverge: the step queued for
    /// its delayed TD update (when training), the cursor moved to
    /// `q_{t+1}`, and a greedy trace's TD error of the step.
    fn learn_step(
        &mut self,
        setup: &TrialSetup,
        cur: &mut Cursor,
        act: &Act,
        step: &EnvStep,
        trace: Option<&mut Vec<TraceRow>>,
    ) {
        let terminal = step.end.is_some();
        if setup.learning {
            self.td.push(cur.eval, act.explore, step.reward, terminal);
            cur.eval = self.td.evaluation(&self.learner);
        }
        cur.q = step.next;
        cur.hand = step.hand;
        cur.previous = act.sent.command;
        cur.estimate = step.estimate;
        let cue = self.config.task.cue(setup.target, &cur.estimate.angle);
        cur.s = learner_state(&cur.estimate, &cur.previous, cue);
        if !setup.learning {
            if let Some(row) = trace.and_then(|rows| rows.last_mut()) {
                row.td_error = self.greedy_td_error(&cur.s, act.value, step.reward, terminal);
            }
        }
    }

    /// The end of a training trial: the updates still pending (the last
    /// state's value bootstrapped after a timeout), then the rollback of a
    /// learner the trial made diverge. Returns the trial's outcome.
    fn learn_at_end(&mut self, rollback: Rollback, cur: &Cursor, outcome: Outcome) -> Outcome {
        let current = if outcome == Outcome::Timeout {
            self.learner.set_state(&cur.s, self.td.slot_mut(cur.eval));
            Some(cur.eval)
        } else {
            None
        };
        self.td.learn(&mut self.learner, None, current, false);
        if rollback.restore_if_diverged(&mut self.learner, self.observer.model_mut()) {
            Outcome::Diverged
        } else {
            outcome
        }
    }

    /// The metrics of the trial just ended with `outcome` under `field`:
    /// the recorder's, the delay estimate, and the forward model's test
    /// error when it is measured on this trial.
    fn trial_metrics(
        &mut self,
        outcome: Outcome,
        field: FieldState,
        learning: bool,
    ) -> TrialMetrics {
        let mut metrics = self.recorder.finish(self.trials_done, outcome);
        let dt_ms = self.config.plant.dt * 1000.0;
        metrics.estimated_delay_ms = self
            .observer
            .delay_estimator()
            .map(|e| e.lag as f64 * dt_ms);
        metrics.field_on = field.on;
        metrics.catch_trial = field.catch;
        let tested = !learning
            || self
                .trials_done
                .is_multiple_of(self.config.forward_model.test_every());
        if tested && self.observer.model_mut().is_some() {
            if field.on {
                self.make_field_test_set();
            }
            let set = match (&self.field_test_set, field.on) {
                (Some((_, set)), true) => set,
                _ => &self.test_set,
            };
            let model = self.observer.model_mut().expect("checked");
            metrics.model_test_error = Some(model.test_error(set));
        }
        metrics
    }
}

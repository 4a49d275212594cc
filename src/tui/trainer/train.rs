//! The lab's side of the one training loop
//! ([`crate::experiment::training`]): its session has no end and
//! autosaves every `--autosave K` trials (`s` saves too), and
//! [`Trainer::train_one`] is one
//! [`Training::step`] of it; the lab's hooks trace the trial when a replay
//! was asked for and count it into the session's totals and curves.

use std::sync::Arc;

use super::curves::CurveBuilder;
use super::{Replay, SessionTotals, Trainer};
use crate::experiment::training::{Stepped, TrainingHooks};
use crate::experiment::{Run, TraceRow};

/// The lab's hooks for one trial: the trace buffer when a replay was asked
/// for, and what the trial is counted into.
struct LabTrial<'a> {
    /// `Some` when the trial is traced for a replay.
    rows: Option<Vec<TraceRow>>,
    /// Only a trial reaching for this target is replayed (`None`: any).
    target: Option<usize>,
    /// Set when the trial was made a replay.
    replayed: bool,
    /// The run's control steps before the trial.
    steps_before: u64,
    totals: &'a mut SessionTotals,
    curves: &'a mut CurveBuilder,
    replay: &'a mut Option<Arc<Replay>>,
    replay_id: &'a mut u64,
    /// Set when the session says an autosave is due.
    autosave_due: &'a mut bool,
}

impl TrainingHooks for LabTrial<'_> {
    fn trace(&mut self) -> Option<&mut Vec<TraceRow>> {
        self.rows.as_mut()
    }

    /// Makes the replay of a traced trial (of the target asked for, if
    /// one was; another's trace is dropped), then counts the trial into
    /// the totals (`done`: the session's trials) and the curves.
    fn trained(&mut self, run: &Run, done: u64) {
        if let (Some(rows), Some(m)) = (self.rows.take(), run.history.last()) {
            let target = m.target.map_or(0, |t| t as usize);
            if self.target.is_none_or(|k| k == target) {
                *self.replay_id += 1;
                let replay = Replay::from_trace(*self.replay_id, run, false, &rows, m.clone());
                *self.replay = Some(Arc::new(replay));
                self.replayed = true;
            }
        }
        self.totals.trials = done;
        self.totals.steps += run.steps_done - self.steps_before;
        if let Some(m) = run.history.last() {
            self.curves.push(m);
        }
    }

    /// Marks the autosave as due: the trainer saves once the hooks are
    /// done ([`Trainer::set_autosave`]).
    fn autosave(&mut self, _run: &Run) {
        *self.autosave_due = true;
    }
}

impl Trainer {
    /// Trains one trial, one step of the lab's session (traced when a
    /// replay was asked for; with a target picked, trials are traced until
    /// one reaches for it, the run's target schedule untouched), then
    /// autosaves when one is due; after [`Request::Quit`](super::Request::Quit)
    /// the session is stopped and nothing is trained.
    pub fn train_one(&mut self) {
        let traced = self.want_trace;
        let steps = self.run.config.task.steps_per_trial();
        let mut hooks = LabTrial {
            rows: traced.then(|| Vec::with_capacity(steps)),
            target: self.replay_target,
            replayed: false,
            steps_before: self.run.steps_done,
            totals: &mut self.totals,
            curves: &mut self.curves,
            replay: &mut self.replay,
            replay_id: &mut self.replay_id,
            autosave_due: &mut self.autosave_due,
        };
        let stepped = self.session.step(&mut self.run, &self.stop, &mut hooks);
        let replayed = hooks.replayed;
        if stepped == Stepped::Trained {
            if replayed {
                self.want_trace = false;
            }
            self.changed = true;
        }
        if std::mem::take(&mut self.autosave_due) {
            self.autosave();
        }
    }
}

#[cfg(test)]
mod tests {
    use super::super::Request;
    use super::*;
    use std::path::PathBuf;

    /// The lab's first trial is traced for its replay, the next is not;
    /// each counts into the totals; after `Quit` a step trains nothing.
    #[test]
    fn the_lab_steps_its_session_until_it_quits() {
        let run = Run::new(crate::preset::load("fig5-no-delay").unwrap());
        let mut t = Trainer::new(run, Vec::new(), None, PathBuf::new());
        t.train_one();
        let first = t.replay.clone().expect("the first trial is replayed");
        assert_eq!(first.frames.len() as u64, t.totals.steps);
        t.train_one();
        assert!(Arc::ptr_eq(&first, t.replay.as_ref().unwrap()));
        assert_eq!((t.totals.trials, t.session.done()), (2, 2));
        assert_eq!(t.totals.steps, t.run.steps_done);
        assert!(!t.handle(Request::Quit));
        t.train_one();
        assert_eq!((t.totals.trials, t.run.trials_done), (2, 2));
    }
}

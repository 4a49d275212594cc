//! The training loop written once: train a run for N more trials, until a
//! stop flag is set, with the caller told of every trial (its progress)
//! and of every autosave due. [`Training::step`] is one trial of it, with
//! the stop check and the autosave decision; [`train`] loops over it for
//! `train` and `sweep run`, the lab's trainer calls it once per trial
//! between its requests. What they save, trace and report is theirs
//! ([`TrainingHooks`]).

use std::sync::atomic::{AtomicBool, Ordering};

use super::run::Run;
use super::trace::TraceRow;

/// How long a session trains and how often it autosaves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Session {
    /// Trials to train in this session.
    pub trials: u64,
    /// Autosave every this many trials (`None`: never).
    pub autosave: Option<u64>,
    /// The trial count autosaves are measured from: an autosave is due
    /// when `trials_done - autosave_from` is a multiple of `autosave`
    /// (0: at the run's multiples; the session's first trial: at the
    /// session's).
    pub autosave_from: u64,
}

impl Session {
    /// A session without an end or autosaves (the lab's: it trains until
    /// it quits, and saves when asked): `u64::MAX` trials, no autosave.
    pub fn endless() -> Self {
        Self {
            trials: u64::MAX,
            autosave: None,
            autosave_from: 0,
        }
    }

    /// Starts the session: no trial of it trained yet.
    pub fn start(self) -> Training {
        Training {
            session: self,
            done: 0,
        }
    }
}

/// How a session ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ended {
    /// Every trial of the session was trained.
    Finished,
    /// The stop flag was seen before a trial: fewer were trained.
    Stopped,
}

/// What one [`Training::step`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stepped {
    /// One trial was trained (and its hooks called).
    Trained,
    /// Nothing was trained: the session has ended.
    Ended(Ended),
}

/// What the caller of [`train`] and [`Training::step`] does between trials.
pub trait TrainingHooks {
    /// Where the next trial records its per-step trace (`None`, the
    /// default: it is not traced).
    fn trace(&mut self) -> Option<&mut Vec<TraceRow>> {
        None
    }
    /// After the `done`-th trial of the session (from 1).
    fn trained(&mut self, run: &Run, done: u64);
    /// An autosave is due (never after the session's last trial: the
    /// caller saves at the end). Errors are the hook's to report; training
    /// goes on.
    fn autosave(&mut self, run: &Run);
}

/// A session under way: the session and the trials of it trained so far.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Training {
    session: Session,
    done: u64,
}

impl Training {
    /// Trials of the session trained so far.
    pub fn done(&self) -> u64 {
        self.done
    }

    /// One step of the session: [`Ended::Finished`] when all its trials
    /// are trained, else [`Ended::Stopped`] when `stop` is set (nothing
    /// trained either way); else trains one trial of `run` (traced into
    /// [`TrainingHooks::trace`]), calls [`TrainingHooks::trained`] and then
    /// [`TrainingHooks::autosave`] when one is due, and returns
    /// [`Stepped::Trained`]. Nothing is saved here: the caller saves the
    /// run once the session ends.
    pub fn step(
        &mut self,
        run: &mut Run,
        stop: &AtomicBool,
        hooks: &mut dyn TrainingHooks,
    ) -> Stepped {
        let session = &self.session;
        if self.done >= session.trials {
            return Stepped::Ended(Ended::Finished);
        }
        if stop.load(Ordering::SeqCst) {
            return Stepped::Ended(Ended::Stopped);
        }
        run.train_trial_traced(hooks.trace());
        self.done += 1;
        hooks.trained(run, self.done);
        let due = session
            .autosave
            .is_some_and(|k| (run.trials_done - session.autosave_from).is_multiple_of(k));
        if due && self.done != session.trials {
            hooks.autosave(run);
        }
        Stepped::Trained
    }
}

/// Trains `run` for `session.trials` trials, checking `stop` before each
/// (a set flag ends the session before the next trial, with
/// [`Ended::Stopped`]), calling [`TrainingHooks::trained`] after every
/// trial and then [`TrainingHooks::autosave`] when one is due: the
/// session's [`Training::step`]s until it ends. Nothing is saved here: the
/// caller saves the run once it ends, either way.
pub fn train(
    run: &mut Run,
    session: &Session,
    stop: &AtomicBool,
    hooks: &mut dyn TrainingHooks,
) -> Ended {
    let mut training = session.start();
    loop {
        if let Stepped::Ended(ended) = training.step(run, stop, hooks) {
            return ended;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Default)]
    struct Log {
        trained: Vec<u64>,
        saved_at: Vec<u64>,
        stop_after: Option<u64>,
    }

    struct Hooks<'a>(&'a mut Log, &'a AtomicBool);

    impl TrainingHooks for Hooks<'_> {
        fn trained(&mut self, run: &Run, done: u64) {
            self.0.trained.push(done);
            if self.0.stop_after == Some(run.trials_done) {
                self.1.store(true, Ordering::SeqCst);
            }
        }
        fn autosave(&mut self, run: &Run) {
            self.0.saved_at.push(run.trials_done);
        }
    }

    fn session(run: &mut Run, s: Session, stop_after: Option<u64>) -> (Ended, Log) {
        let stop = AtomicBool::new(false);
        let mut log = Log {
            stop_after,
            ..Log::default()
        };
        let ended = train(run, &s, &stop, &mut Hooks(&mut log, &stop));
        (ended, log)
    }

    /// Autosaves fall on the multiples counted from `autosave_from`, never
    /// on the last trial; a stop ends the session before the next trial.
    #[test]
    fn autosaves_and_stops_fall_where_the_session_says() {
        let mut run = Run::new(crate::preset::load("fig5-no-delay").unwrap());
        let s = Session {
            trials: 7,
            autosave: Some(3),
            autosave_from: 0,
        };
        let (ended, log) = session(&mut run, s, None);
        assert_eq!(ended, Ended::Finished);
        assert_eq!(log.trained, (1..=7).collect::<Vec<_>>());
        assert_eq!(log.saved_at, [3, 6]);
        // Resumed at 7: counted from the run (9) or from the session (10).
        let s = Session {
            trials: 3,
            autosave: Some(3),
            autosave_from: 0,
        };
        let (_, log) = session(&mut run.clone(), s, None);
        assert_eq!(log.saved_at, [9]);
        let s = Session {
            autosave_from: 7,
            trials: 6,
            ..s
        };
        let (_, log) = session(&mut run.clone(), s, None);
        assert_eq!(log.saved_at, [10]);
        let (ended, log) = session(&mut run, s, Some(9));
        assert_eq!(
            (ended, run.trials_done, log.trained),
            (Ended::Stopped, 9, vec![1, 2])
        );
    }

    /// Hooks that trace every trial when `traced` and keep each trace's
    /// length.
    struct Tracing {
        traced: bool,
        rows: Vec<TraceRow>,
        lengths: Vec<usize>,
        done: Vec<u64>,
    }

    impl TrainingHooks for Tracing {
        fn trace(&mut self) -> Option<&mut Vec<TraceRow>> {
            self.traced.then_some(&mut self.rows)
        }
        fn trained(&mut self, _run: &Run, done: u64) {
            self.lengths.push(std::mem::take(&mut self.rows).len());
            self.done.push(done);
        }
        fn autosave(&mut self, _run: &Run) {}
    }

    /// Stepping a session trains what `train` trains, traced or not; once
    /// its trials are trained, or its stop flag set, a step trains nothing.
    #[test]
    fn steps_train_what_train_trains_and_end_the_session() {
        let fresh = || Run::new(crate::preset::load("fig5-no-delay").unwrap());
        let s = Session {
            trials: 2,
            autosave: None,
            autosave_from: 0,
        };
        let (mut looped, mut stepped) = (fresh(), fresh());
        let (ended, _) = session(&mut looped, s, None);
        assert_eq!(ended, Ended::Finished);
        let stop = AtomicBool::new(false);
        let mut hooks = Tracing {
            traced: true,
            rows: Vec::new(),
            lengths: Vec::new(),
            done: Vec::new(),
        };
        let mut training = s.start();
        assert_eq!(
            training.step(&mut stepped, &stop, &mut hooks),
            Stepped::Trained
        );
        hooks.traced = false;
        assert_eq!(
            training.step(&mut stepped, &stop, &mut hooks),
            Stepped::Trained
        );
        let steps = stepped.config.task.steps_per_trial();
        assert_eq!((hooks.lengths, hooks.done), (vec![steps, 0], vec![1, 2]));
        assert_eq!(
            training.step(&mut stepped, &stop, &mut Hooks(&mut Log::default(), &stop)),
            Stepped::Ended(Ended::Finished)
        );
        assert_eq!((training.done(), stepped.trials_done), (2, 2));
        let last = |r: &Run| r.history.last().cloned();
        assert_eq!(last(&stepped), last(&looped));
        assert_eq!(stepped.steps_done, looped.steps_done);
        // An endless session never finishes; its stop flag ends it.
        let mut endless = Session::endless().start();
        stop.store(true, Ordering::SeqCst);
        let mut log = Log::default();
        assert_eq!(
            endless.step(&mut stepped, &stop, &mut Hooks(&mut log, &stop)),
            Stepped::Ended(Ended::Stopped)
        );
        assert_eq!((endless.done(), stepped.trials_done), (0, 2));
    }
}

//! The training loop written once: train a run for N more trials, until a
//! stop flag is set, with the caller told of every trial (its progress)
//! and of every autosave due. `train` and `sweep run` drive it; what they
//! save, and where they report, is theirs ([`TrainingHooks`]).

use std::sync::atomic::{AtomicBool, Ordering};

use super::run::Run;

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

/// How a session ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ended {
    /// Every trial of the session was trained.
    Finished,
    /// The stop flag was seen before a trial: fewer were trained.
    Stopped,
}

/// What the caller of [`train`] does between trials.
pub trait TrainingHooks {
    /// After the `done`-th trial of the session (from 1).
    fn trained(&mut self, run: &Run, done: u64);
    /// An autosave is due (never after the session's last trial: the
    /// caller saves at the end). Errors are the hook's to report; training
    /// goes on.
    fn autosave(&mut self, run: &Run);
}

/// Trains `run` for `session.trials` trials, checking `stop` before each
/// (a set flag ends the session before the next trial, with
/// [`Ended::Stopped`]), calling [`TrainingHooks::trained`] after every
/// trial and then [`TrainingHooks::autosave`] when one is due. Nothing is
/// saved here: the caller saves the run once it ends, either way.
pub fn train(
    run: &mut Run,
    session: &Session,
    stop: &AtomicBool,
    hooks: &mut dyn TrainingHooks,
) -> Ended {
    for done in 1..=session.trials {
        if stop.load(Ordering::SeqCst) {
            return Ended::Stopped;
        }
        run.train_trial();
        hooks.trained(run, done);
        let due = session
            .autosave
            .is_some_and(|k| (run.trials_done - session.autosave_from).is_multiple_of(k));
        if due && done != session.trials {
            hooks.autosave(run);
        }
    }
    Ended::Finished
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
}

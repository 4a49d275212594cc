//! Reading a sweep's runs for the monitor, without writing anything and
//! without re-reading what has not changed: per run, the state of
//! [`status::of_with`] (done marker, a shared-lock probe that is released
//! at once, the failure file, the checkpoint), its trials from the
//! append-only history (only the bytes appended since the last look are
//! read, and only when its size or time stamp moved), and its latest
//! success rate, reward and force (the last [`WINDOW_TRIALS`] trials; a
//! done run's `result.csv`, read once). Every file is read through
//! [`Confined`]: no link is followed, and what is not a regular file (a
//! FIFO) is never opened for long, so a look never waits.

use std::collections::VecDeque;
use std::io::{Read, Seek, SeekFrom};
use std::path::{Path, PathBuf};
use std::time::SystemTime;

use crate::error::Result;
use crate::experiment::history::parse_row;
use crate::experiment::metrics::WINDOW_TRIALS;
use crate::files::Confined;
use crate::sweep::manifest::{run_files, Layout, Manifest};
use crate::sweep::result::{col, split_line};
use crate::sweep::status::{self, State};

/// A run's latest means (over its last [`WINDOW_TRIALS`] trials).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Latest {
    /// Fraction of trials that reached the goal, 0..1.
    pub success: Option<f64>,
    /// Mean cumulative reward.
    pub reward: Option<f64>,
    /// Mean total muscle force, N.
    pub force: Option<f64>,
}

/// One row of the monitor's table: a run and what its files say now.
#[derive(Clone, Debug, PartialEq)]
pub struct RunRow {
    /// Index in the manifest's runs.
    pub index: usize,
    /// The run's id (its directory under `runs/`).
    pub id: String,
    /// Index in the manifest's conditions.
    pub condition_index: usize,
    /// The condition's name.
    pub condition: String,
    /// The run's seed.
    pub seed: u64,
    /// Trials the run trains.
    pub trials: u64,
    /// Its state.
    pub state: State,
    /// Trials saved so far.
    pub trials_done: u64,
    /// Its latest means.
    pub latest: Latest,
    /// Who holds its lock, or why it failed (or why its trials are
    /// unknown).
    pub note: Option<String>,
    /// Its history could not be read: `trials_done` is not a count.
    pub trials_unknown: bool,
}

impl RunRow {
    /// The rows of `manifest` before anything was read: not started.
    pub fn planned(manifest: &Manifest) -> Vec<RunRow> {
        manifest
            .runs
            .iter()
            .enumerate()
            .map(|(index, r)| RunRow {
                index,
                id: r.id.clone(),
                condition_index: r.condition,
                condition: manifest.conditions[r.condition].name.clone(),
                seed: r.seed,
                trials: r.trials,
                state: State::NotStarted,
                trials_done: 0,
                latest: Latest::default(),
                note: None,
                trials_unknown: false,
            })
            .collect()
    }
}

/// A file's size and time stamp: when both are unchanged it is not read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct Stamp {
    len: u64,
    modified: Option<SystemTime>,
}

/// What has been read of an append-only history file: every byte up to
/// `scanned`, its complete rows counted, the last [`WINDOW_TRIALS`] kept
/// for the means, and the row being written (no line break yet) kept until
/// its end arrives. Read through a fixed buffer: a row of any length is one
/// row, and memory does not grow with the file.
#[derive(Clone, Debug, Default)]
pub struct HistoryTail {
    stamp: Option<Stamp>,
    scanned: u64,
    /// Where the row being read began.
    line_start: u64,
    /// Its first [`MAX_LINE`] bytes, and its length so far.
    partial: Vec<u8>,
    partial_len: u64,
    /// Complete rows after the header.
    pub rows: u64,
    window: VecDeque<(bool, f64, f64)>,
    sums: (u64, f64, f64),
    /// Why the file could not be read at the last look (`rows` then is
    /// what was read before, not the file's count).
    pub error: Option<String>,
}

/// The most read from a history at one look (more is read at the next).
const READ_CHUNK: u64 = 64 << 20;
/// The buffer a history is read through.
const BUFFER: usize = 64 << 10;
/// The longest row parsed for the means (a row is about 250 bytes; a
/// longer one is counted, not parsed).
const MAX_LINE: usize = 4096;

impl HistoryTail {
    /// Reads what was appended to `rel` (below `root`) since the last call
    /// (nothing when its size and time stamp are unchanged; from the start
    /// when it shrank). No file is no rows; a file that cannot be read (or
    /// is not a regular file: no link is followed) sets
    /// [`HistoryTail::error`].
    pub fn refresh(&mut self, root: &Confined, rel: &Path) {
        let path = root.shown(rel);
        let Some(meta) = root.metadata(rel) else {
            *self = Self::default();
            return;
        };
        if !meta.is_file() {
            self.error = Some(format!(
                "{}: the history is not a regular file",
                path.display()
            ));
            self.stamp = None;
            return;
        }
        let now = Stamp {
            len: meta.len(),
            modified: meta.modified().ok(),
        };
        if Some(now) == self.stamp && self.error.is_none() {
            return;
        }
        if now.len < self.scanned {
            *self = Self::default();
        }
        match self.read_from(root, rel) {
            Ok(()) => {
                self.error = None;
                // Everything up to the file's end was looked at: until it
                // changes, there is nothing new.
                self.stamp = (self.scanned == now.len).then_some(now);
            }
            Err(e) => {
                self.error = Some(format!("{}: cannot read the history: {e}", path.display()));
                self.stamp = None;
            }
        }
    }

    /// Reads at most [`READ_CHUNK`] bytes from `scanned` on.
    fn read_from(&mut self, root: &Confined, rel: &Path) -> std::io::Result<()> {
        let mut file = match root.open_read(rel) {
            Ok(Some(f)) => f,
            Ok(None) => return Ok(()),
            Err(e) => return Err(std::io::Error::other(e.to_string())),
        };
        file.seek(SeekFrom::Start(self.scanned))?;
        let mut file = file.take(READ_CHUNK);
        let mut buf = vec![0u8; BUFFER];
        loop {
            let n = match file.read(&mut buf) {
                Ok(0) => return Ok(()),
                Ok(n) => n,
                Err(e) if e.kind() == std::io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(e),
            };
            let mut rest = &buf[..n];
            while !rest.is_empty() {
                let end = rest.iter().position(|&b| b == b'\n');
                let piece = &rest[..end.unwrap_or(rest.len())];
                let room = MAX_LINE.saturating_sub(self.partial.len()).min(piece.len());
                self.partial.extend_from_slice(&piece[..room]);
                self.partial_len += piece.len() as u64;
                self.scanned += piece.len() as u64;
                match end {
                    Some(e) => {
                        self.scanned += 1;
                        self.line_done();
                        rest = &rest[e + 1..];
                    }
                    None => rest = &[],
                }
            }
        }
    }

    /// A complete line was read: the header, or a row.
    fn line_done(&mut self) {
        let line = std::mem::take(&mut self.partial);
        let len = std::mem::take(&mut self.partial_len);
        let start = std::mem::replace(&mut self.line_start, self.scanned);
        if start == 0 && line.starts_with(b"trial,") {
            return;
        }
        self.rows += 1;
        if len as usize <= MAX_LINE {
            if let Some(m) = std::str::from_utf8(&line).ok().and_then(parse_row) {
                self.push((m.reached, m.cumulative_reward, m.total_muscle_force));
            }
        }
        self.partial = line;
        self.partial.clear();
    }

    fn push(&mut self, v: (bool, f64, f64)) {
        self.window.push_back(v);
        self.sums.0 += u64::from(v.0);
        self.sums.1 += v.1;
        self.sums.2 += v.2;
        if self.window.len() > WINDOW_TRIALS {
            if let Some(old) = self.window.pop_front() {
                self.sums.0 -= u64::from(old.0);
                self.sums.1 -= old.1;
                self.sums.2 -= old.2;
            }
        }
    }

    /// The means of the last [`WINDOW_TRIALS`] rows read.
    pub fn latest(&self) -> Latest {
        let n = self.window.len();
        if n == 0 {
            return Latest::default();
        }
        let n = n as f64;
        Latest {
            success: Some(self.sums.0 as f64 / n),
            reward: Some(self.sums.1 / n),
            force: Some(self.sums.2 / n),
        }
    }
}

/// The latest means of a finished run's `result.csv` (`rel` below
/// `root`; its `last_*` columns); `None` when it cannot be read.
pub fn result_latest(root: &Confined, rel: &Path) -> Option<Latest> {
    let text = root.read_opt(rel, 1 << 20, "run result").ok()??;
    let mut lines = text.lines();
    let header = split_line(lines.next()?);
    let row = split_line(lines.next()?);
    let get = |name: &str| {
        let i = header.iter().position(|h| h == name)?;
        row.get(i)?.parse::<f64>().ok()
    };
    Some(Latest {
        success: get(col::LAST_SUCCESS_RATE),
        reward: get(col::LAST_CUMULATIVE_REWARD),
        force: get(col::LAST_TOTAL_MUSCLE_FORCE),
    })
}

#[derive(Clone, Debug, Default)]
struct RunCache {
    history: HistoryTail,
    /// A done run's means, read once.
    result: Option<Latest>,
}

/// Watches the runs of one sweep directory.
pub struct Watcher {
    root: Confined,
    manifest: Manifest,
    cache: Vec<RunCache>,
    rows: Vec<RunRow>,
}

impl Watcher {
    /// A watcher of `dir`, planned as `manifest` (exit code 2 when `dir`
    /// is not a directory).
    pub fn new(dir: &Path, manifest: Manifest) -> Result<Self> {
        Ok(Self {
            root: Confined::new(dir)?,
            cache: vec![RunCache::default(); manifest.runs.len()],
            rows: RunRow::planned(&manifest),
            manifest,
        })
    }

    /// Looks at every run again; returns the table.
    pub fn poll(&mut self) -> &[RunRow] {
        let root = &self.root;
        for ((spec, cache), row) in self
            .manifest
            .runs
            .iter()
            .zip(&mut self.cache)
            .zip(&mut self.rows)
        {
            if row.state == State::Done {
                continue;
            }
            let history = &mut cache.history;
            let s = status::of_with(root, spec, |root, rel| {
                history.refresh(root, rel);
                match &history.error {
                    Some(e) => Err(e.clone()),
                    None => Ok(history.rows),
                }
            });
            row.state = s.state;
            row.trials_done = s.trials_done;
            row.trials_unknown = s.count_error.is_some();
            row.note = s.error.or(s.count_error).or(s.holder);
            row.latest = if s.state == State::Done {
                let result = Layout::run_file(&spec.id, run_files::RESULT);
                match result_latest(root, &result) {
                    Some(l) => *cache.result.insert(l),
                    None => {
                        cache.history.refresh(root, &history_of(&spec.id));
                        cache.history.latest()
                    }
                }
            } else {
                cache.history.latest()
            };
        }
        &self.rows
    }
}

fn history_of(id: &str) -> PathBuf {
    crate::experiment::history::history_path(&Layout::run_file(id, run_files::CHECKPOINT))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::metrics::CSV_HEADER;
    use crate::experiment::{Outcome, TrialMetrics};
    use std::fs::File;
    use std::io::Write;

    fn row(trial: u64, reached: bool, reward: f64, force: f64) -> String {
        let m = TrialMetrics {
            trial,
            steps: 10,
            outcome: Outcome::Timeout,
            cumulative_reward: reward,
            reached,
            final_distance: 1.0,
            total_muscle_force: force,
            mean_activation: 0.5,
            exploration_sd: 0.1,
            ..TrialMetrics::default()
        };
        format!("{}\n", m.csv_row())
    }

    #[test]
    fn a_history_is_read_as_it_grows_and_a_half_written_row_waits() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("h");
        let root = Confined::new(dir.path()).unwrap();
        let h = Path::new("h");
        let mut tail = HistoryTail::default();
        tail.refresh(&root, h);
        assert_eq!(tail.rows, 0);
        assert_eq!(tail.latest(), Latest::default());

        let first = row(0, true, 10.0, 100.0);
        let second = row(1, false, 20.0, 300.0);
        let mut f = File::create(&path).unwrap();
        write!(f, "{CSV_HEADER}\n{first}{}", &second[..20]).unwrap();
        f.flush().unwrap();
        tail.refresh(&root, h);
        assert_eq!(tail.rows, 1);
        assert_eq!(tail.latest().success, Some(1.0));

        write!(f, "{}", &second[20..]).unwrap();
        f.flush().unwrap();
        tail.refresh(&root, h);
        assert_eq!(tail.rows, 2);
        let l = tail.latest();
        assert_eq!(l.success, Some(0.5));
        assert_eq!(l.reward, Some(15.0));
        assert_eq!(l.force, Some(200.0));

        // Rewritten shorter (a fresh start): read again from the start.
        std::fs::write(&path, format!("{CSV_HEADER}\n")).unwrap();
        tail.refresh(&root, h);
        assert_eq!(tail.rows, 0);
    }

    #[test]
    fn garbage_and_truncated_files_are_read_without_panicking() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("h");
        let root = Confined::new(dir.path()).unwrap();
        let h = Path::new("h");
        for bytes in [
            &b""[..],
            b"\n\n\n",
            b"trial,steps\n1,2,3\n\xff\xfe\n",
            b"no line break",
        ] {
            std::fs::write(&path, bytes).unwrap();
            let mut tail = HistoryTail::default();
            tail.refresh(&root, h);
            let _ = tail.latest();
        }
        std::fs::write(&path, "id,last_success_rate\nx,").unwrap();
        assert_eq!(result_latest(&root, h).unwrap().success, None);
        std::fs::write(&path, "").unwrap();
        assert_eq!(result_latest(&root, h), None);
    }

    /// A row longer than every buffer is one row; a history that is a
    /// directory is an error, not a count.
    #[test]
    fn a_long_row_is_one_row_and_an_unreadable_history_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let root = Confined::new(dir.path()).unwrap();
        let h = Path::new("h");
        let long = format!("{}\n", "9".repeat(3 * BUFFER + 11));
        let text = format!(
            "{CSV_HEADER}\n{}{long}{}",
            row(0, true, 1.0, 2.0),
            row(2, true, 1.0, 2.0)
        );
        std::fs::write(dir.path().join(h), &text).unwrap();
        let mut tail = HistoryTail::default();
        tail.refresh(&root, h);
        assert_eq!((tail.rows, tail.error.clone()), (3, None));
        assert_eq!(tail.latest().success, Some(1.0));
        let not_a_file = Path::new("d");
        std::fs::create_dir(dir.path().join(not_a_file)).unwrap();
        let mut tail = HistoryTail::default();
        tail.refresh(&root, not_a_file);
        assert!(tail
            .error
            .as_deref()
            .unwrap()
            .contains("not a regular file"));
        assert_eq!(
            status::history_rows(&root, h),
            Ok(3),
            "status counts the same rows"
        );
        assert!(status::history_rows(&root, not_a_file).is_err());
        assert_eq!(status::history_rows(&root, Path::new("none")), Ok(0));
    }

    #[test]
    fn the_window_keeps_the_last_trials_only() {
        let mut tail = HistoryTail::default();
        for i in 0..(WINDOW_TRIALS + 10) {
            tail.push((i >= 10, 1.0, 2.0));
        }
        assert_eq!(tail.latest().success, Some(1.0));
    }
}

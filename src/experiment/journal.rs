//! A run's per-trial history in bounded memory: the first and the latest
//! [`WINDOW_TRIALS`] trials are kept (all the summaries and the criterion's
//! switch need), every row's CSV text goes to a spool file that is unlinked
//! as soon as it is made (so it vanishes with the process), and whatever
//! needs the whole history (the checkpoint's history file, the metrics CSV,
//! the learning curves) streams it from there. Memory does not grow with
//! the number of trials.

use std::fs::{File, OpenOptions};
use std::io::{self, BufRead, BufReader, Read, Write};
use std::os::unix::fs::FileExt;
use std::sync::atomic::{AtomicU64, Ordering};

use super::history::{fnv1a, parse_row, EMPTY_HASH};
use super::metrics::TrialMetrics;
use crate::config::WINDOW_TRIALS;

/// Bytes of rows buffered in memory before they go to the spool file.
const FLUSH_AT: usize = 64 << 10;

/// The rows of a run and the windows of its trials kept in memory.
#[derive(Debug)]
pub struct Journal {
    /// The first [`WINDOW_TRIALS`] trials (fewer in a shorter run).
    first: Vec<TrialMetrics>,
    /// The latest trials, at most `2 * WINDOW_TRIALS` (the older half is
    /// dropped when it is full), so the last window is one slice.
    recent: Vec<TrialMetrics>,
    len: usize,
    /// FNV-1a over every row's text.
    hash: u64,
    spool: Spool,
    /// The row being written (reused: a trial allocates nothing here).
    row: String,
}

/// The rows' text: a prefix in an unlinked temp file, the rest in memory
/// (all in memory when no temp file can be made).
#[derive(Debug, Default)]
struct Spool {
    file: Option<File>,
    /// Bytes in the file.
    flushed: u64,
    buf: Vec<u8>,
    /// The first write to the file that failed (its rows are lost).
    error: Option<String>,
    /// No temp file could be made: the rows stay in `buf`.
    in_memory: bool,
}

impl Spool {
    fn push(&mut self, row: &str) {
        if self.error.is_some() {
            return;
        }
        self.buf.extend_from_slice(row.as_bytes());
        if self.buf.len() >= FLUSH_AT && !self.in_memory {
            self.flush();
        }
    }

    fn flush(&mut self) {
        if self.error.is_some() || self.buf.is_empty() {
            return;
        }
        if self.file.is_none() {
            match spool_file() {
                Ok(f) => self.file = Some(f),
                Err(_) => {
                    self.in_memory = true;
                    return;
                }
            }
        }
        let file = self.file.as_ref().expect("just made");
        match file.write_all_at(&self.buf, self.flushed) {
            Ok(()) => {
                self.flushed += self.buf.len() as u64;
                self.buf.clear();
            }
            Err(e) => {
                self.error = Some(format!(
                    "cannot keep the run's history in a temp file in {}: {e}",
                    std::env::temp_dir().display()
                ))
            }
        }
    }

    fn bytes(&self) -> u64 {
        self.flushed + self.buf.len() as u64
    }
}

/// A new temp file in the temp directory, already unlinked.
fn spool_file() -> io::Result<File> {
    static SEQ: AtomicU64 = AtomicU64::new(0);
    let dir = std::env::temp_dir();
    for _ in 0..100 {
        let n = SEQ.fetch_add(1, Ordering::Relaxed);
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.subsec_nanos());
        let path = dir.join(format!(
            ".musclelab-journal-{}-{n}-{nanos}",
            std::process::id()
        ));
        match OpenOptions::new()
            .read(true)
            .write(true)
            .create_new(true)
            .open(&path)
        {
            Ok(f) => {
                let _ = std::fs::remove_file(&path);
                return Ok(f);
            }
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => continue,
            Err(e) => return Err(e),
        }
    }
    Err(io::Error::other("no free temp file name"))
}

impl Default for Journal {
    fn default() -> Self {
        Self::new()
    }
}

impl Clone for Journal {
    /// A copy with rows of its own (the spool is copied, in chunks).
    fn clone(&self) -> Self {
        let mut copy = Self {
            first: self.first.clone(),
            recent: self.recent.clone(),
            len: self.len,
            hash: self.hash,
            spool: Spool::default(),
            row: String::new(),
        };
        let mut reader = self.reader(0);
        let mut chunk = vec![0; FLUSH_AT];
        loop {
            match reader.read(&mut chunk) {
                Ok(0) => break,
                Ok(n) => {
                    copy.spool.buf.extend_from_slice(&chunk[..n]);
                    if copy.spool.buf.len() >= FLUSH_AT && !copy.spool.in_memory {
                        copy.spool.flush();
                    }
                }
                Err(e) => {
                    copy.spool.error = Some(e.to_string());
                    break;
                }
            }
        }
        copy.spool.error = copy.spool.error.or_else(|| self.spool.error.clone());
        copy
    }
}

impl Journal {
    /// No trials yet.
    pub fn new() -> Self {
        Self {
            first: Vec::new(),
            recent: Vec::new(),
            len: 0,
            hash: EMPTY_HASH,
            spool: Spool::default(),
            row: String::new(),
        }
    }

    /// Appends the newest trial. After the first, a trial allocates
    /// nothing here (the buffers are made to their full size then).
    pub fn push(&mut self, m: TrialMetrics) {
        if self.recent.capacity() == 0 {
            self.first.reserve_exact(WINDOW_TRIALS);
            self.recent.reserve_exact(2 * WINDOW_TRIALS);
            self.row.reserve(1024);
            self.spool.buf.reserve_exact(FLUSH_AT + 1024);
        }
        self.row.clear();
        m.write_csv_row(&mut self.row);
        self.row.push('\n');
        self.hash = fnv1a(self.hash, self.row.as_bytes());
        self.spool.push(&self.row);
        if self.first.len() < WINDOW_TRIALS {
            self.first.push(m.clone());
        }
        if self.recent.len() == 2 * WINDOW_TRIALS {
            self.recent.drain(..WINDOW_TRIALS);
        }
        self.recent.push(m);
        self.len += 1;
    }

    /// Trials in the history.
    pub fn len(&self) -> usize {
        self.len
    }

    /// `true` before the first trial.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The latest trial.
    pub fn last(&self) -> Option<&TrialMetrics> {
        self.recent.last()
    }

    /// The first [`WINDOW_TRIALS`] trials (all of a shorter run).
    pub fn first_window(&self) -> &[TrialMetrics] {
        &self.first
    }

    /// The last [`WINDOW_TRIALS`] trials (all of a shorter run), oldest first.
    pub fn last_window(&self) -> &[TrialMetrics] {
        &self.recent[self.recent.len().saturating_sub(WINDOW_TRIALS)..]
    }

    /// FNV-1a of every row's text ([`super::history::rows`] of all trials).
    pub fn hash(&self) -> u64 {
        self.hash
    }

    /// Bytes of the rows' text.
    pub fn bytes(&self) -> u64 {
        self.spool.bytes()
    }

    /// The rows' text from byte `from` on (each row `csv_row` and a line
    /// break), streamed; a lost spool is an error at the first read.
    pub fn reader(&self, from: u64) -> impl BufRead + '_ {
        BufReader::with_capacity(
            FLUSH_AT,
            SpoolReader {
                spool: &self.spool,
                pos: from,
            },
        )
    }

    /// Copies the rows' text from byte `from` on into `out`.
    pub fn copy_rows(&self, from: u64, out: &mut (impl Write + ?Sized)) -> io::Result<u64> {
        io::copy(&mut self.reader(from), out)
    }

    /// FNV-1a of the rows' first `bytes` bytes (streamed).
    pub fn prefix_hash(&self, bytes: u64) -> io::Result<u64> {
        let mut reader = self.reader(0).take(bytes);
        let mut hash = EMPTY_HASH;
        loop {
            let chunk = reader.fill_buf()?;
            if chunk.is_empty() {
                return Ok(hash);
            }
            hash = fnv1a(hash, chunk);
            let n = chunk.len();
            reader.consume(n);
        }
    }

    /// Calls `f` with every trial, oldest first (parsed back from the rows:
    /// the same values, bit for bit).
    pub fn for_each(&self, mut f: impl FnMut(TrialMetrics)) -> io::Result<()> {
        let mut reader = self.reader(0);
        let mut line = String::new();
        loop {
            line.clear();
            if reader.read_line(&mut line)? == 0 {
                return Ok(());
            }
            let m = parse_row(line.trim_end_matches('\n'))
                .ok_or_else(|| io::Error::other("the run's history spool is damaged"))?;
            f(m);
        }
    }

    /// Every trial, in memory (for tests and small runs only).
    pub fn to_vec(&self) -> Vec<TrialMetrics> {
        let mut all = Vec::new();
        self.for_each(|m| all.push(m))
            .expect("the run's history spool reads back");
        all
    }
}

/// Reads a spool: the file's bytes, then the buffer's.
struct SpoolReader<'a> {
    spool: &'a Spool,
    pos: u64,
}

impl Read for SpoolReader<'_> {
    fn read(&mut self, out: &mut [u8]) -> io::Result<usize> {
        let spool = self.spool;
        if let Some(e) = &spool.error {
            return Err(io::Error::other(e.clone()));
        }
        let n = if self.pos < spool.flushed {
            let file = spool.file.as_ref().expect("flushed bytes are in the file");
            let want = out.len().min((spool.flushed - self.pos) as usize);
            let n = file.read_at(&mut out[..want], self.pos)?;
            if n == 0 {
                return Err(io::Error::other("the run's history spool is shorter"));
            }
            n
        } else {
            let at = (self.pos - spool.flushed) as usize;
            let rest = spool.buf.get(at..).unwrap_or(&[]);
            let n = rest.len().min(out.len());
            out[..n].copy_from_slice(&rest[..n]);
            n
        };
        self.pos += n as u64;
        Ok(n)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::metrics::summary::tests::trial;

    /// The journal keeps two windows, whatever the run's length, and gives
    /// back every row as written, through the spool file.
    #[test]
    fn memory_stays_bounded_and_every_row_reads_back() {
        let mut j = Journal::new();
        let mut text = String::new();
        let n = 5 * WINDOW_TRIALS + 17;
        for i in 0..n as u64 {
            let m = trial(i);
            text.push_str(&m.csv_row());
            text.push('\n');
            j.push(m);
            assert!(j.recent.len() <= 2 * WINDOW_TRIALS);
            assert!(j.first.len() <= WINDOW_TRIALS);
        }
        assert!(j.spool.flushed > 0, "rows went to the spool file");
        assert!(j.spool.buf.len() < FLUSH_AT);
        assert_eq!(j.len(), n);
        assert_eq!(j.bytes(), text.len() as u64);
        assert_eq!(j.hash(), fnv1a(EMPTY_HASH, text.as_bytes()));
        let mut back = Vec::new();
        j.copy_rows(0, &mut back).unwrap();
        assert_eq!(back, text.as_bytes());
        let mut tail = Vec::new();
        j.copy_rows(100, &mut tail).unwrap();
        assert_eq!(tail, text.as_bytes()[100..]);
        let last = j.last_window();
        assert_eq!(last.len(), WINDOW_TRIALS);
        assert_eq!(last[0].trial, (n - WINDOW_TRIALS) as u64);
        assert_eq!(j.last().unwrap().trial, n as u64 - 1);
        assert_eq!(
            j.first_window().last().unwrap().trial,
            WINDOW_TRIALS as u64 - 1
        );
        let all = j.to_vec();
        assert_eq!(all.len(), n);
        assert_eq!(all[1234], trial(1234));
        let copy = j.clone();
        assert_eq!(copy.to_vec(), all);
        assert_eq!(copy.hash(), j.hash());
    }
}

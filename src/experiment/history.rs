//! The append-only per-trial history beside a checkpoint (`x.ckpt.history`):
//! the metrics CSV's header, then one row per trial (every float written
//! with Rust's shortest round-trip form, so a row parses back to the same
//! bits). A save appends the trials since the last save; the checkpoint
//! snapshot says how many rows it covers and their FNV-1a hash, so rows
//! beyond it (a crash between the two writes) are ignored and a history of
//! another run is refused.

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

use super::metrics::table::{self, header_of_first, index_of, Metric, COLUMNS, METRICS};
use super::metrics::{TrialMetrics, CSV_HEADER};
use crate::files;

pub use super::metrics::table::parse_row;

/// What this musclelab does with the history of an older one.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Older {
    /// It lacks only trailing optional columns: read with those cells
    /// empty, and rewritten whole at the next save.
    Read,
    /// It lacks columns that cannot be recomputed from its rows: refused
    /// with a message naming them.
    Refused,
}

/// The first columns added since the older headers that are refused (each
/// older header: the table's columns before it). Any other header made of
/// the table's first columns, every later one optional (a metric appended
/// since), is read.
const REFUSED: [Metric; 2] = [table::LATERAL_ERROR, table::PEAK_SPEED];

/// The table's columns from `n` on are all optional (empty in an older
/// history that lacks them).
fn optional_from(n: usize) -> bool {
    METRICS[n..].iter().all(Metric::is_optional)
}

/// The older header `header` is, if any: how many columns it has and what
/// to do with it.
fn older_header(header: &[u8]) -> Option<(usize, Older)> {
    (1..COLUMNS.len()).rev().find_map(|n| {
        let what = if optional_from(n) {
            Older::Read
        } else if REFUSED.iter().any(|m| index_of(m) == n) {
            Older::Refused
        } else {
            return None;
        };
        (header == format!("{}\n", header_of_first(n)).as_bytes()).then_some((n, what))
    })
}

/// The message refusing an older history of `n` columns: the columns added
/// after them up to the next older header's (`a, b and c`).
fn refused(label: &str, n: usize) -> String {
    let next_refused = REFUSED.iter().map(index_of).filter(|&k| k > n).min();
    let first_read = (n + 1..COLUMNS.len()).find(|&k| optional_from(k));
    let end = next_refused
        .into_iter()
        .chain(first_read)
        .min()
        .unwrap_or(COLUMNS.len());
    let added = &COLUMNS[n..end];
    let names = match added.split_last() {
        Some((last, [])) => last.to_string(),
        Some((last, rest)) => format!("{} and {last}", rest.join(", ")),
        None => String::new(),
    };
    format!(
        "{label}: this history was written by an older musclelab, without the metrics \
         {names}, which cannot be recomputed from it: continue that run with the musclelab \
         that wrote it, or train it again with this one"
    )
}

/// The longest row read (a row is about 250 bytes).
const MAX_ROW: u64 = 4096;
/// FNV-1a's offset basis: the hash of no rows.
pub const EMPTY_HASH: u64 = 0xcbf2_9ce4_8422_2325;

/// The history file of the checkpoint whose real path is `checkpoint`.
pub fn history_path(checkpoint: &Path) -> PathBuf {
    let mut name = checkpoint.file_name().unwrap_or_default().to_os_string();
    name.push(".history");
    checkpoint.with_file_name(name)
}

/// FNV-1a of `bytes`, continued from `hash`.
pub fn fnv1a(mut hash: u64, bytes: &[u8]) -> u64 {
    for b in bytes {
        hash ^= u64::from(*b);
        hash = hash.wrapping_mul(0x0100_0000_01b3);
    }
    hash
}

/// How much of a history file a snapshot covers: `trials` rows, ending at
/// byte `bytes` (the header included), with FNV-1a `hash` over the rows.
/// `legacy`: the file has the header of an older musclelab (without
/// `estimated_delay_ms` or `model_step_error`), so a save rewrites it whole
/// rather than append.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HistoryMark {
    pub trials: u64,
    pub bytes: u64,
    pub hash: u64,
    pub legacy: bool,
}

impl HistoryMark {
    /// The mark of a file holding the header only.
    pub fn empty() -> Self {
        Self {
            trials: 0,
            bytes: CSV_HEADER.len() as u64 + 1,
            hash: EMPTY_HASH,
            legacy: false,
        }
    }

    /// The mark after appending `rows` (text of `n` rows).
    pub fn extended(self, rows: &str, n: u64) -> Self {
        Self {
            trials: self.trials + n,
            bytes: self.bytes + rows.len() as u64,
            hash: fnv1a(self.hash, rows.as_bytes()),
            legacy: self.legacy,
        }
    }
}

/// The rows of `history`, each ending in a newline.
pub fn rows(history: &[TrialMetrics]) -> String {
    let mut text = String::with_capacity(history.len() * 256);
    for m in history {
        text.push_str(&m.csv_row());
        text.push('\n');
    }
    text
}

/// Reads the first `trials` rows of the history file `path`, one at a time
/// (memory does not grow with them, whatever `trials` says), handing each
/// to `visit`, and checks their hash against `hash`; later rows are not
/// read. The message says what is wrong (with the line, for a bad row).
pub fn read(
    path: &Path,
    trials: u64,
    hash: u64,
    mut visit: impl FnMut(TrialMetrics),
) -> Result<HistoryMark, String> {
    let label = path.display();
    // A finished sweep run's history compressed by `sweep compact` reads
    // as the plain file.
    let file = files::open_plain_or_gz(path, u64::MAX, "history").map_err(|e| e.to_string())?;
    let mut reader = BufReader::new(file);
    let mut line = Vec::new();
    let mut lines = 0u64;
    let mut next = |line: &mut Vec<u8>| -> Result<bool, String> {
        line.clear();
        let n = (&mut reader)
            .take(MAX_ROW)
            .read_until(b'\n', line)
            .map_err(|e| format!("{label}: cannot read the history: {e}"))?;
        lines += 1;
        if n as u64 == MAX_ROW && !line.ends_with(b"\n") {
            return Err(format!(
                "{label}:{lines}: a line longer than {MAX_ROW} bytes: not a musclelab history row"
            ));
        }
        Ok(n > 0 && line.ends_with(b"\n"))
    };
    let complete = next(&mut line)?;
    let older = if complete { older_header(&line) } else { None };
    if let Some((n, Older::Refused)) = older {
        return Err(refused(&label.to_string(), n));
    }
    if older.is_none() && (!complete || line != format!("{CSV_HEADER}\n").as_bytes()) {
        return Err(format!(
            "{label}: not a musclelab history (its first line is not the metrics header)"
        ));
    }
    let mut mark = HistoryMark::empty();
    let missing = older.map_or(0, |(n, _)| {
        mark.bytes = header_of_first(n).len() as u64 + 1;
        mark.legacy = true;
        COLUMNS.len() - n
    });
    let pad = ",".repeat(missing);
    while mark.trials < trials {
        if !next(&mut line)? {
            return Err(format!(
                "{label}: the history has {} complete rows but the checkpoint covers {trials} trials",
                mark.trials
            ));
        }
        let text = std::str::from_utf8(&line[..line.len() - 1]).unwrap_or("");
        let parsed = if missing > 0 {
            parse_row(&format!("{text}{pad}"))
        } else {
            parse_row(text)
        };
        let m = parsed.ok_or_else(|| format!("{label}:{}: not a metrics row", mark.trials + 2))?;
        visit(m);
        mark.trials += 1;
        mark.bytes += line.len() as u64;
        mark.hash = fnv1a(mark.hash, &line);
    }
    if mark.hash != hash {
        return Err(format!(
            "{label}: the history does not belong to this checkpoint (its first {trials} rows differ from the ones the checkpoint was saved with)"
        ));
    }
    Ok(mark)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::metrics::summary::tests::trial;

    /// A history with an older header that lacks only trailing optional
    /// columns reads back with those cells empty, and is marked for a
    /// rewrite; its rows' hash is the one of the bytes as they are.
    #[test]
    fn older_headers_without_trailing_optional_columns_read_with_them_empty() {
        let dir = tempfile::tempdir().unwrap();
        let pre_step_error = "trial,steps,outcome,cumulative_reward,reached,time_to_goal_s,held_goal,final_distance_cm,total_muscle_force_n,modeling_error_cm,max_modeling_error_cm,model_test_error,straightness_cm,endpoint_rms_speed_cm_s,speed_peaks,min_jerk_r,mean_activation,exploration_sd,peak_speed_cm_s,peak_to_mean_speed,straightness_ratio,endpoint_vibration_cm,cocontraction_n,lateral_error_cm,field_on,catch_trial,estimated_delay_ms";
        let pre_delay = pre_step_error.trim_end_matches(",estimated_delay_ms");
        let pre_oscillation = format!("{pre_step_error},model_step_error");
        let pre_in_goal = format!("{pre_oscillation},oscillation_cm,oscillation_hz");
        for (header, keep) in [
            (pre_in_goal.as_str(), 30),
            (pre_oscillation.as_str(), 28),
            (pre_step_error, 27),
            (pre_delay, 26),
        ] {
            let mut history: Vec<TrialMetrics> = (0..3).map(trial).collect();
            for m in &mut history {
                m.model_step_error = Some(0.5);
                m.oscillation = Some(2.0);
                m.oscillation_hz = Some(0.8);
                m.in_goal_error = Some(0.1);
                if keep == 26 {
                    m.estimated_delay_ms = Some(100.0);
                }
            }
            let rows: String = history
                .iter()
                .map(|m| {
                    let row = m.csv_row();
                    row.split(',').take(keep).collect::<Vec<_>>().join(",") + "\n"
                })
                .collect();
            let path = dir.path().join(format!("h{keep}"));
            std::fs::write(&path, format!("{header}\n{rows}")).unwrap();
            let hash = fnv1a(EMPTY_HASH, rows.as_bytes());
            let mut read_back = Vec::new();
            let mark = read(&path, 3, hash, |m| read_back.push(m)).unwrap();
            let read = read_back;
            assert!(mark.legacy);
            assert_eq!(mark.bytes, (header.len() + 1 + rows.len()) as u64);
            for (r, m) in read.iter().zip(&history) {
                assert_eq!(r.model_step_error, m.model_step_error.filter(|_| keep > 27));
                let oscillation = (m.oscillation, m.oscillation_hz);
                let kept = if keep > 28 { oscillation } else { (None, None) };
                assert_eq!((r.oscillation, r.oscillation_hz), kept);
                assert_eq!(r.in_goal_error, None);
                assert_eq!(
                    r.estimated_delay_ms,
                    m.estimated_delay_ms.filter(|_| keep > 26)
                );
                assert_eq!(r.lateral_error, m.lateral_error);
            }
        }
    }

    /// Histories of older musclelabs without columns that cannot be
    /// recomputed are refused with a message naming those columns.
    #[test]
    fn older_headers_without_recomputable_columns_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let pre_field = "trial,steps,outcome,cumulative_reward,reached,time_to_goal_s,held_goal,final_distance_cm,total_muscle_force_n,modeling_error_cm,max_modeling_error_cm,model_test_error,straightness_cm,endpoint_rms_speed_cm_s,speed_peaks,min_jerk_r,mean_activation,exploration_sd,peak_speed_cm_s,peak_to_mean_speed,straightness_ratio,endpoint_vibration_cm,cocontraction_n";
        let old = pre_field.split(',').take(18).collect::<Vec<_>>().join(",");
        for (header, names) in [
            (
                old.as_str(),
                "peak_speed_cm_s, peak_to_mean_speed, straightness_ratio, \
                 endpoint_vibration_cm and cocontraction_n",
            ),
            (pre_field, "lateral_error_cm, field_on and catch_trial"),
        ] {
            let path = dir.path().join("h");
            std::fs::write(&path, format!("{header}\n")).unwrap();
            let e = read(&path, 0, EMPTY_HASH, |_| {}).unwrap_err();
            assert_eq!(
                e,
                format!(
                    "{}: this history was written by an older musclelab, without the metrics \
                     {names}, which cannot be recomputed from it: continue that run with the \
                     musclelab that wrote it, or train it again with this one",
                    path.display()
                )
            );
        }
        // The current header reads.
        let path = dir.path().join("h");
        std::fs::write(&path, format!("{CSV_HEADER}\n")).unwrap();
        assert_eq!(read(&path, 0, EMPTY_HASH, |_| {}), Ok(HistoryMark::empty()));
        // Nor does a header that lacks a column every trial has (here
        // `catch_trial`), nor one of no musclelab.
        let pre_catch = format!("{pre_field},lateral_error_cm,field_on");
        for header in [pre_catch.as_str(), "trial,steps"] {
            std::fs::write(&path, format!("{header}\n")).unwrap();
            assert!(read(&path, 0, EMPTY_HASH, |_| {})
                .unwrap_err()
                .contains("not a musclelab history"));
        }
    }
}

//! The per-step trace CSV of greedy trials (`eval --trace`, the
//! `-greedy.csv` files of `reproduce`): one writer for both.

use super::{TraceRow, TRACE_HEADER};

/// A trace CSV being written: the header of [`TRACE_HEADER`], then a row
/// per step of each trial added.
#[derive(Clone, Debug)]
pub struct TraceCsv {
    text: String,
    numbered: bool,
}

impl TraceCsv {
    /// The trace of one trial: the columns of [`TRACE_HEADER`].
    pub fn single() -> Self {
        Self::with_header(false)
    }

    /// The traces of several trials: a `trial` column (the trial's index),
    /// then the columns of [`TRACE_HEADER`].
    pub fn numbered() -> Self {
        Self::with_header(true)
    }

    fn with_header(numbered: bool) -> Self {
        let mut text = String::new();
        if numbered {
            text.push_str("trial,");
        }
        text.push_str(TRACE_HEADER);
        text.push('\n');
        Self { text, numbered }
    }

    /// Adds the rows of trial `trial` (its index shows only in a numbered
    /// trace).
    pub fn push(&mut self, trial: u64, rows: &[TraceRow]) {
        self.text.reserve(rows.len() * 600);
        for row in rows {
            if self.numbered {
                self.text.push_str(&trial.to_string());
                self.text.push(',');
            }
            self.text.push_str(&row.csv_row());
            self.text.push('\n');
        }
    }

    /// The CSV text.
    pub fn as_str(&self) -> &str {
        &self.text
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::Run;

    #[test]
    fn a_numbered_trace_has_the_trial_first_and_a_single_one_does_not() {
        let mut run = Run::new(crate::preset::load("fig5-no-delay").unwrap());
        let mut rows = Vec::new();
        run.greedy_trial(0, Some(&mut rows));
        let mut single = TraceCsv::single();
        single.push(0, &rows);
        let mut numbered = TraceCsv::numbered();
        numbered.push(0, &rows[..2]);
        numbered.push(7, &rows[..1]);
        let lines: Vec<&str> = single.as_str().lines().collect();
        assert_eq!(lines[0], TRACE_HEADER);
        assert_eq!(lines.len(), rows.len() + 1);
        assert_eq!(lines[1], rows[0].csv_row());
        let lines: Vec<&str> = numbered.as_str().lines().collect();
        assert_eq!(lines[0], format!("trial,{TRACE_HEADER}"));
        assert_eq!(lines[1], format!("0,{}", rows[0].csv_row()));
        assert_eq!(lines[3], format!("7,{}", rows[0].csv_row()));
        assert_eq!(lines.len(), 4);
        assert!(numbered.as_str().ends_with('\n'));
    }
}

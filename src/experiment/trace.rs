//! The per-step trace of a trial (docs/REFERENCE.md "Trace CSV"): what `eval
//! --trace`, the lab's replay and `reproduce`'s greedy CSVs show, and the
//! one writer of its CSV.

/// One row of a per-step trace (docs/REFERENCE.md "Trace CSV").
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

/// A trace CSV being written: the header of [`TRACE_HEADER`], then a row
/// per step of each trial added.
#[derive(Clone, Debug)]
pub struct TraceCsv {
    text: String,
    numbered: bool,
    /// A `target` column after `trial` (the traces of a task of several
    /// targets).
    targeted: bool,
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

    /// The traces of several trials of a task of several targets: a
    /// `trial` and a `target` column (each trial's target, zero-based),
    /// then the columns of [`TRACE_HEADER`].
    pub fn numbered_by_target() -> Self {
        let mut csv = Self::with_header(true);
        csv.text.insert_str("trial,".len(), "target,");
        csv.targeted = true;
        csv
    }

    fn with_header(numbered: bool) -> Self {
        let mut text = String::new();
        if numbered {
            text.push_str("trial,");
        }
        text.push_str(TRACE_HEADER);
        text.push('\n');
        Self {
            text,
            numbered,
            targeted: false,
        }
    }

    /// Adds the rows of trial `trial` (its index shows only in a numbered
    /// trace).
    pub fn push(&mut self, trial: u64, rows: &[TraceRow]) {
        self.push_to(trial, 0, rows);
    }

    /// Adds the rows of trial `trial`, which reached for target `target`
    /// (shown only in a trace [`numbered_by_target`](Self::numbered_by_target)).
    pub fn push_to(&mut self, trial: u64, target: usize, rows: &[TraceRow]) {
        self.text.reserve(rows.len() * 600);
        for row in rows {
            if self.numbered {
                self.text.push_str(&trial.to_string());
                self.text.push(',');
            }
            if self.targeted {
                self.text.push_str(&target.to_string());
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

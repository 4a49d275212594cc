//! The per-trial metric table: one row per column of the metrics CSV (and
//! of a checkpoint's history), in column order. The CSV header and rows,
//! the history parser and the checkpoint's finiteness checks all come from
//! it; the summaries over a set of trials (`summary.rs`) name their metric
//! by its row here.
//!
//! Adding a per-trial metric: a field of [`TrialMetrics`] (computed in
//! `Recorder::finish` or where the trial is run), and its row in the
//! `metrics!` invocation below (a test fails while a field has no row).

use std::fmt::Write;

use super::{Outcome, TrialMetrics};

/// A metric's value as its field holds it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Value {
    /// A counter (`trial`, `steps`, `speed_peaks`).
    Count(u64),
    /// A number every trial has.
    Real(f64),
    /// A number some trials have (an empty cell where not).
    Maybe(Option<f64>),
    /// A yes/no metric (`0` or `1` in the CSV).
    Flag(bool),
    /// How the trial ended.
    Outcome(Outcome),
}

impl Value {
    /// The value as a number to average: counters as they are, flags as 0
    /// or 1; `None` for an absent value and for the outcome.
    pub fn number(self) -> Option<f64> {
        match self {
            Value::Count(n) => Some(n as f64),
            Value::Real(v) => Some(v),
            Value::Maybe(v) => v,
            Value::Flag(b) => Some(f64::from(u8::from(b))),
            Value::Outcome(_) => None,
        }
    }
}

/// What `checkpoint check` requires of a metric in a checkpoint's history.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Check {
    /// Rules of its own in `checkpoint_check` (the counters, the outcome
    /// and the flags tied to it).
    Own,
    /// Finite (where the trial has it).
    Finite,
    /// Finite and in `[0, 1]`.
    Unit,
    /// Finite where the trial has it, unless the trial diverged.
    FiniteUnlessDiverged,
    /// Not checked.
    Unchecked,
}

/// One per-trial metric: its field, CSV column, unit and check, and how
/// its cell is written and read.
#[derive(Clone, Copy)]
pub struct Metric {
    /// The field of [`TrialMetrics`] (the name `checkpoint check` quotes).
    pub name: &'static str,
    /// The column of the metrics CSV.
    pub column: &'static str,
    /// The unit of the values (empty: dimensionless, a count or a flag).
    pub unit: &'static str,
    /// What a checkpoint's history must hold.
    pub check: Check,
    /// The trial's value of the metric.
    pub value: fn(&TrialMetrics) -> Value,
    write: fn(&TrialMetrics, &mut String),
    parse: fn(&mut TrialMetrics, &str) -> Option<()>,
}

impl std::fmt::Debug for Metric {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.column)
    }
}

impl Metric {
    /// Appends the trial's cell (Rust's shortest round-trip form for
    /// numbers, `0`/`1` for flags, nothing for an absent value).
    pub fn write_cell(&self, m: &TrialMetrics, out: &mut String) {
        (self.write)(m, out)
    }

    /// Some trials lack the metric (an empty cell).
    pub fn is_optional(&self) -> bool {
        matches!((self.value)(&TrialMetrics::default()), Value::Maybe(_))
    }

    /// Sets the metric of `m` from a cell [`Metric::write_cell`] wrote;
    /// `None` for a cell it cannot have written.
    pub fn parse_cell(&self, m: &mut TrialMetrics, cell: &str) -> Option<()> {
        (self.parse)(m, cell)
    }
}

/// A field type the table holds: its [`Value`] and its CSV cell.
trait Cell: Sized {
    fn value(&self) -> Value;
    fn write(&self, out: &mut String);
    fn parse(cell: &str) -> Option<Self>;
}

impl Cell for u64 {
    fn value(&self) -> Value {
        Value::Count(*self)
    }
    fn write(&self, out: &mut String) {
        let _ = write!(out, "{self}");
    }
    fn parse(cell: &str) -> Option<Self> {
        cell.parse().ok()
    }
}

impl Cell for u32 {
    fn value(&self) -> Value {
        Value::Count(u64::from(*self))
    }
    fn write(&self, out: &mut String) {
        let _ = write!(out, "{self}");
    }
    fn parse(cell: &str) -> Option<Self> {
        cell.parse().ok()
    }
}

impl Cell for f64 {
    fn value(&self) -> Value {
        Value::Real(*self)
    }
    fn write(&self, out: &mut String) {
        let _ = write!(out, "{self}");
    }
    fn parse(cell: &str) -> Option<Self> {
        cell.parse().ok()
    }
}

impl Cell for Option<f64> {
    fn value(&self) -> Value {
        Value::Maybe(*self)
    }
    fn write(&self, out: &mut String) {
        if let Some(v) = self {
            let _ = write!(out, "{v}");
        }
    }
    fn parse(cell: &str) -> Option<Self> {
        if cell.is_empty() {
            Some(None)
        } else {
            cell.parse().ok().map(Some)
        }
    }
}

impl Cell for Option<u32> {
    fn value(&self) -> Value {
        Value::Maybe(self.map(f64::from))
    }
    fn write(&self, out: &mut String) {
        if let Some(v) = self {
            let _ = write!(out, "{v}");
        }
    }
    fn parse(cell: &str) -> Option<Self> {
        if cell.is_empty() {
            Some(None)
        } else {
            cell.parse().ok().map(Some)
        }
    }
}

impl Cell for bool {
    fn value(&self) -> Value {
        Value::Flag(*self)
    }
    fn write(&self, out: &mut String) {
        out.push(if *self { '1' } else { '0' });
    }
    fn parse(cell: &str) -> Option<Self> {
        match cell {
            "0" => Some(false),
            "1" => Some(true),
            _ => None,
        }
    }
}

impl Cell for Outcome {
    fn value(&self) -> Value {
        Value::Outcome(*self)
    }
    fn write(&self, out: &mut String) {
        let _ = write!(out, "{self:?}");
    }
    fn parse(cell: &str) -> Option<Self> {
        match cell {
            "Timeout" => Some(Outcome::Timeout),
            "LeftWorkingArea" => Some(Outcome::LeftWorkingArea),
            "Diverged" => Some(Outcome::Diverged),
            _ => None,
        }
    }
}

/// Defines a constant per row and [`METRICS`], the rows in order.
macro_rules! metrics {
    ($($id:ident: $field:ident, $column:literal, $unit:literal, $check:ident;)*) => {
        $(
            #[doc = concat!("The `", $column, "` column ([`TrialMetrics::", stringify!($field), "`]).")]
            pub const $id: Metric = Metric {
                name: stringify!($field),
                column: $column,
                unit: $unit,
                check: Check::$check,
                value: |m| Cell::value(&m.$field),
                write: |m, out| Cell::write(&m.$field, out),
                parse: |m, cell| {
                    m.$field = Cell::parse(cell)?;
                    Some(())
                },
            };
        )*
        /// Every per-trial metric, in the order of the CSV's columns.
        pub const METRICS: &[Metric] = &[$($id),*];
    };
}

// Constant: field, CSV column, unit, check.
metrics! {
    TRIAL: trial, "trial", "", Own;
    STEPS: steps, "steps", "", Own;
    OUTCOME: outcome, "outcome", "", Own;
    CUMULATIVE_REWARD: cumulative_reward, "cumulative_reward", "", Finite;
    REACHED: reached, "reached", "", Own;
    TIME_TO_GOAL: time_to_goal, "time_to_goal_s", "s", Finite;
    HELD_GOAL: held_goal, "held_goal", "", Own;
    FINAL_DISTANCE: final_distance, "final_distance_cm", "cm", Finite;
    TOTAL_MUSCLE_FORCE: total_muscle_force, "total_muscle_force_n", "N", Finite;
    MODELING_ERROR: modeling_error, "modeling_error_cm", "cm", FiniteUnlessDiverged;
    MAX_MODELING_ERROR: max_modeling_error, "max_modeling_error_cm", "cm", FiniteUnlessDiverged;
    MODEL_TEST_ERROR: model_test_error, "model_test_error", "", FiniteUnlessDiverged;
    STRAIGHTNESS: straightness, "straightness_cm", "cm", Finite;
    ENDPOINT_RMS_SPEED: endpoint_rms_speed, "endpoint_rms_speed_cm_s", "cm/s", Finite;
    SPEED_PEAKS: speed_peaks, "speed_peaks", "", Own;
    MIN_JERK_R: min_jerk_r, "min_jerk_r", "", Finite;
    MEAN_ACTIVATION: mean_activation, "mean_activation", "", Unit;
    EXPLORATION_SD: exploration_sd, "exploration_sd", "", Unit;
    PEAK_SPEED: peak_speed, "peak_speed_cm_s", "cm/s", Finite;
    PEAK_TO_MEAN_SPEED: peak_to_mean_speed, "peak_to_mean_speed", "", Finite;
    STRAIGHTNESS_RATIO: straightness_ratio, "straightness_ratio", "", Finite;
    ENDPOINT_VIBRATION: endpoint_vibration, "endpoint_vibration_cm", "cm", Finite;
    COCONTRACTION: cocontraction, "cocontraction_n", "N", Finite;
    LATERAL_ERROR: lateral_error, "lateral_error_cm", "cm", Unchecked;
    FIELD_ON: field_on, "field_on", "", Unchecked;
    CATCH_TRIAL: catch_trial, "catch_trial", "", Unchecked;
    ESTIMATED_DELAY_MS: estimated_delay_ms, "estimated_delay_ms", "ms", Unchecked;
    MODEL_STEP_ERROR: model_step_error, "model_step_error", "", Unchecked;
    OSCILLATION: oscillation, "oscillation_cm", "cm", Finite;
    OSCILLATION_HZ: oscillation_hz, "oscillation_hz", "Hz", Finite;
    IN_GOAL_ERROR: in_goal_error, "in_goal_error_cm2", "cm²", FiniteUnlessDiverged;
    MOVEMENT_TIME: movement_time, "movement_time_s", "s", Finite;
    TARGET: target, "target", "", Unchecked;
}

/// The table's columns, in order.
pub const COLUMNS: [&str; METRICS.len()] = {
    let mut columns = [""; METRICS.len()];
    let mut i = 0;
    while i < METRICS.len() {
        columns[i] = METRICS[i].column;
        i += 1;
    }
    columns
};

/// The length of `parts` joined with `sep` between them.
pub const fn joined_len(parts: &[&str], sep: &str) -> usize {
    let mut len = 0;
    let mut i = 0;
    while i < parts.len() {
        if i > 0 {
            len += sep.len();
        }
        len += parts[i].len();
        i += 1;
    }
    len
}

/// The bytes of `parts` joined with `sep` between them; `N` must be their
/// [`joined_len`].
pub const fn joined<const N: usize>(parts: &[&str], sep: &str) -> [u8; N] {
    let mut out = [0u8; N];
    let mut at = 0;
    let mut i = 0;
    while i < parts.len() {
        if i > 0 {
            at = copy_into(&mut out, at, sep.as_bytes());
        }
        at = copy_into(&mut out, at, parts[i].as_bytes());
        i += 1;
    }
    assert!(at == N, "N is not the joined length");
    out
}

/// Copies `bytes` into `out` from `at`; the index after them.
const fn copy_into<const N: usize>(out: &mut [u8; N], mut at: usize, bytes: &[u8]) -> usize {
    let mut k = 0;
    while k < bytes.len() {
        out[at] = bytes[k];
        at += 1;
        k += 1;
    }
    at
}

/// A `&'static str` made at compile time from constant string slices
/// joined with a separator: `const_join!(","; A, B)`.
macro_rules! const_join {
    ($sep:expr; $($part:expr),+ $(,)?) => {{
        const PARTS: &[&str] = &[$($part),+];
        const LEN: usize = $crate::experiment::metrics::table::joined_len(PARTS, $sep);
        const BYTES: [u8; LEN] = $crate::experiment::metrics::table::joined(PARTS, $sep);
        match ::core::str::from_utf8(&BYTES) {
            Ok(s) => s,
            Err(_) => panic!("not UTF-8"),
        }
    }};
}
pub(crate) use const_join;

/// Column names of the metrics CSV, in the order of
/// [`TrialMetrics::csv_row`]: the table's columns.
pub const CSV_HEADER: &str = {
    const LEN: usize = joined_len(&COLUMNS, ",");
    const BYTES: [u8; LEN] = joined(&COLUMNS, ",");
    match std::str::from_utf8(&BYTES) {
        Ok(s) => s,
        Err(_) => panic!("not UTF-8"),
    }
};

/// The header of the table's first `n` columns (a history of an older
/// musclelab, written before the later columns were added).
pub fn header_of_first(n: usize) -> String {
    COLUMNS[..n].join(",")
}

/// The index of `metric` in [`METRICS`].
pub fn index_of(metric: &Metric) -> usize {
    METRICS
        .iter()
        .position(|m| m.column == metric.column)
        .expect("every metric constant is a row of METRICS")
}

/// Parses a row written by [`TrialMetrics::csv_row`]: one cell per row of
/// the table; `None` for anything else.
pub fn parse_row(row: &str) -> Option<TrialMetrics> {
    let mut m = TrialMetrics::default();
    let mut cells = row.split(',');
    for metric in METRICS {
        metric.parse_cell(&mut m, cells.next()?)?;
    }
    cells.next().is_none().then_some(m)
}

#[cfg(test)]
mod tests;

//! Tests of the per-trial metrics' CSV rows.

use super::table::Value;
use super::*;

/// The row as `format!` writes the table's values: counters and numbers
/// in Rust's shortest round-trip form, flags as `0`/`1`, the outcome's
/// name, empty cells for absent values (the format this crate always
/// wrote).
fn csv_row_reference(m: &TrialMetrics) -> String {
    let cells: Vec<String> = METRICS
        .iter()
        .map(|metric| match (metric.value)(m) {
            Value::Count(n) => n.to_string(),
            Value::Real(v) => v.to_string(),
            Value::Maybe(v) => opt(v),
            Value::Flag(b) => u8::from(b).to_string(),
            Value::Outcome(o) => format!("{o:?}"),
        })
        .collect();
    cells.join(",")
}

/// The row written into a buffer is the row `format!` made, optional
/// cells present or not.
#[test]
fn rows_written_into_a_buffer_are_the_formatted_rows() {
    let mut m = summary::tests::trial(3);
    for k in 0..4 {
        m.modeling_error = (k % 2 == 0).then_some(0.25 * k as f64);
        m.model_test_error = (k > 1).then_some(1e-7);
        m.estimated_delay_ms = (k == 3).then_some(120.0);
        m.model_step_error = (k == 1).then_some(f64::NAN);
        m.peak_to_mean_speed = (k != 2).then_some(1.0 / 3.0);
        m.min_jerk_r = (k == 0).then_some(-0.5);
        m.time_to_goal = (k == 3).then_some(0.31);
        assert_eq!(m.csv_row(), csv_row_reference(&m));
    }
}

#[test]
fn a_dead_policy_has_every_muscle_nearly_off() {
    let mut m = summary::tests::trial(0);
    assert!(!m.is_dead_policy());
    m.mean_activation = 0.019;
    assert!(m.is_dead_policy());
}

//! Tests tying the lists still written by hand (the struct's fields,
//! REFERENCE.md's column lists) to the metric table.

use super::*;
use crate::experiment::metrics::summary::{self, STATS};

const REFERENCE: &str = include_str!("../../../../docs/REFERENCE.md");

/// The comma-separated names in REFERENCE.md's backquoted list that starts
/// right after `intro`.
fn reference_list(intro: &str) -> Vec<String> {
    let at = REFERENCE.find(intro).unwrap_or_else(|| panic!("{intro:?}")) + intro.len();
    let end = REFERENCE[at..]
        .find('`')
        .expect("the list's closing backquote");
    REFERENCE[at..at + end]
        .split(',')
        .map(|name| name.trim().to_string())
        .collect()
}

/// Every field of `TrialMetrics` is a row of the table, and the other way
/// round (the fields as serde names them).
#[test]
fn every_field_is_a_row() {
    let value = serde_json::to_value(TrialMetrics::default()).unwrap();
    let mut fields: Vec<&str> = value
        .as_object()
        .unwrap()
        .keys()
        .map(String::as_str)
        .collect();
    let mut names: Vec<&str> = METRICS.iter().map(|m| m.name).collect();
    fields.sort_unstable();
    names.sort_unstable();
    assert_eq!(fields, names);
}

#[test]
fn names_and_columns_are_unique_and_the_header_is_the_columns() {
    for (i, a) in METRICS.iter().enumerate() {
        for b in &METRICS[i + 1..] {
            assert_ne!(a.name, b.name);
            assert_ne!(a.column, b.column);
        }
        assert_eq!(index_of(a), i);
    }
    assert_eq!(CSV_HEADER, COLUMNS.join(","));
    assert_eq!(header_of_first(COLUMNS.len()), CSV_HEADER);
    assert_eq!(header_of_first(3), "trial,steps,outcome");
}

/// REFERENCE.md's list of the metrics CSV's columns is the table's.
#[test]
fn the_reference_lists_the_csv_columns() {
    let listed = reference_list("**Metrics CSV** (`train --metrics`): one row per trial: `");
    assert_eq!(listed, COLUMNS);
}

/// REFERENCE.md's list of `eval --json`'s keys is the summary table's (in
/// the order `eval` prints them), after `trials`.
#[test]
fn the_reference_lists_the_eval_keys() {
    let listed = reference_list("`--json` prints `");
    let mut keys = vec!["trials"];
    keys.extend(summary::eval_order().filter_map(|s| s.shown.eval));
    assert_eq!(listed, keys);
}

/// Each check applies to the kind of value it is written for: `[0, 1]` to
/// numbers every trial has, "finite unless diverged" to optional ones (the
/// passes of `checkpoint check`).
#[test]
fn checks_fit_their_metrics() {
    for m in METRICS {
        match m.check {
            Check::Unit => assert!(!m.is_optional(), "{}", m.column),
            Check::FiniteUnlessDiverged => assert!(m.is_optional(), "{}", m.column),
            Check::Finite => assert!(
                matches!(
                    (m.value)(&TrialMetrics::default()),
                    Value::Real(_) | Value::Maybe(_)
                ),
                "{}",
                m.column
            ),
            Check::Own | Check::Unchecked => {}
        }
    }
}

/// Rows round-trip through the parser, optional cells present or not; a
/// row with a cell too many or too few, or a bad cell, is refused.
#[test]
fn rows_parse_back_and_bad_rows_are_refused() {
    let mut m = summary::tests::trial(7);
    m.outcome = Outcome::Diverged;
    m.estimated_delay_ms = Some(0.1 + 0.2);
    m.model_step_error = Some(f64::MIN_POSITIVE);
    assert_eq!(parse_row(&m.csv_row()), Some(m.clone()));
    m.time_to_goal = None;
    m.min_jerk_r = None;
    assert_eq!(parse_row(&m.csv_row()), Some(m.clone()));
    let row = m.csv_row();
    assert_eq!(parse_row(&format!("{row},")), None);
    assert_eq!(parse_row(row.rsplit_once(',').unwrap().0), None);
    assert_eq!(parse_row(&row.replacen("Diverged", "Lost", 1)), None);
    assert_eq!(parse_row(&row.replacen(",1,", ",2,", 1)), None);
}

/// Every summary names a row of the table; the columns of `runs.csv` are
/// unique.
#[test]
fn summaries_name_rows_of_the_table() {
    for stat in &STATS {
        assert_eq!(METRICS[index_of(&stat.metric)].name, stat.metric.name);
    }
    let columns = summary::SUMMARY_COLUMNS;
    for (i, a) in columns.iter().enumerate() {
        assert!(!columns[i + 1..].contains(a), "{a}");
    }
}

//! A condition's SVG figures under `figures/`: the greedy hand paths, the
//! greedy tangential-speed profiles and the learning curves of its seeds.

use super::job::{RunRecord, CURVE_WINDOW};
use super::results::ConditionReport;
use super::svg::{self, Chart, Circle, Mark, Series};

fn seed_series(c: &ConditionReport, points: impl Fn(&RunRecord) -> &[(f64, f64)]) -> Vec<Series> {
    c.runs
        .iter()
        .map(|r| Series {
            label: format!("seed {}", r.summary.seed),
            points: points(r).to_vec(),
        })
        .collect()
}

/// File names of a condition's figures under `figures/`.
pub fn file_names(condition: &str) -> [String; 3] {
    [
        format!("{condition}-path.svg"),
        format!("{condition}-speed.svg"),
        format!("{condition}-curves.svg"),
    ]
}

/// A condition's figures, `(file name, SVG)`: the greedy hand path, the
/// greedy tangential-speed profile, and the learning curves (reward and
/// total muscle force, moving averages).
pub fn render(c: &ConditionReport) -> Vec<(String, String)> {
    let [path_file, speed_file, curves_file] = file_names(&c.name);
    let path = Chart {
        title: format!("{}: greedy hand path", c.name),
        x_label: "x (cm)".into(),
        y_label: "y (cm)".into(),
        series: seed_series(c, |r| &r.path),
        circles: vec![Circle {
            centre: c.goal,
            radius: c.goal_radius,
            label: "goal".into(),
        }],
        marks: vec![Mark {
            at: c.start,
            label: "start".into(),
        }],
        equal_aspect: true,
        y_from_zero: false,
    };
    let speed = Chart {
        title: format!("{}: greedy tangential speed", c.name),
        x_label: "time (s)".into(),
        y_label: "hand speed (cm/s)".into(),
        series: seed_series(c, |r| &r.speed),
        y_from_zero: true,
        ..Chart::default()
    };
    let reward = Chart {
        title: format!("{}: reward per trial ({CURVE_WINDOW}-trial mean)", c.name),
        x_label: "trial".into(),
        y_label: "cumulative reward".into(),
        series: seed_series(c, |r| &r.reward_curve),
        ..Chart::default()
    };
    let force = Chart {
        title: format!("{}: total muscle force ({CURVE_WINDOW}-trial mean)", c.name),
        x_label: "trial".into(),
        y_label: "total muscle force (N)".into(),
        series: seed_series(c, |r| &r.force_curve),
        y_from_zero: true,
        ..Chart::default()
    };
    vec![
        (path_file, svg::document(&[path])),
        (speed_file, svg::document(&[speed])),
        (curves_file, svg::document(&[reward, force])),
    ]
}

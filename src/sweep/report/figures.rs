//! A gathered sweep's figures, `(file name, SVG)`: each condition's
//! learning curves (the mean over seeds with a 95% band), greedy hand paths
//! and speed profiles, and the overview; and their writing into
//! `figures/`.

use std::path::Path;

use crate::error::Result;
use crate::files::Confined;
use crate::preset;
use crate::sweep::gather::{read_numbers, Gathered};
use crate::sweep::manifest::{run_files, Layout};
use crate::sweep::result::CURVE_WINDOW;
use crate::sweep::stats::Stat;
use crate::sweep::svg::{self, Chart, Circle, Mark, Series};

/// The stem of condition `i`'s figure files: its runs' id without the seed.
pub fn figure_stem(g: &Gathered, i: usize) -> String {
    g.manifest
        .runs
        .iter()
        .find(|r| r.condition == i)
        .map(|r| {
            let suffix = format!("-seed{}", r.seed);
            r.id.strip_suffix(&suffix).unwrap_or(&r.id).to_string()
        })
        .unwrap_or_else(|| format!("c{i}"))
}

/// The figure files of condition `i`: curves, path, speed.
pub fn figure_files(g: &Gathered, i: usize) -> [String; 3] {
    let stem = figure_stem(g, i);
    [
        format!("{stem}-curves.svg"),
        format!("{stem}-path.svg"),
        format!("{stem}-speed.svg"),
    ]
}

/// Mean and 95% band over runs of curves sampled at the same points.
pub fn banded(label: &str, curves: &[Vec<Vec<f64>>], column: usize, scale: f64) -> Series {
    let len = curves.iter().map(Vec::len).min().unwrap_or(0);
    let mut points = Vec::new();
    let mut band = Vec::new();
    for k in 0..len {
        let x = curves[0][k][0];
        let v: Vec<f64> = curves
            .iter()
            .map(|c| scale * c[k][column])
            .filter(|v| v.is_finite())
            .collect();
        if let Some(s) = Stat::of(&v) {
            points.push((x, s.mean));
            if s.n > 1 {
                band.push((x, s.lo, s.hi));
            }
        }
    }
    Series {
        label: label.to_string(),
        points,
        band,
    }
}

/// Each finished run's curves of condition `i`.
fn curves_of(g: &Gathered, layout: &Layout, i: usize) -> Vec<Vec<Vec<f64>>> {
    g.rows_of(i)
        .map(|r| read_numbers(&layout.run_dir(&r.run.id).join(run_files::CURVES)))
        .filter(|c| !c.is_empty())
        .collect()
}

/// The goal circles (every target of a task of several) and the start
/// mark of a run's task, in cm, for a hand path chart (none without a
/// configuration).
pub fn goal_and_start(config: Option<&crate::config::Config>) -> (Vec<Circle>, Vec<Mark>) {
    let Some(c) = config else {
        return (Vec::new(), Vec::new());
    };
    let goals = c.task.goals();
    let circles = goals
        .iter()
        .enumerate()
        .map(|(k, goal)| Circle {
            centre: (100.0 * goal.centre[0], 100.0 * goal.centre[1]),
            radius: 100.0 * goal.radius,
            label: if goals.len() == 1 {
                "goal".into()
            } else {
                "targets (numbered)".into()
            },
            tag: (goals.len() > 1).then(|| k.to_string()),
        })
        .collect();
    (
        circles,
        vec![Mark {
            at: (100.0 * c.task.start()[0], 100.0 * c.task.start()[1]),
            label: "start".into(),
        }],
    )
}

/// Every figure, `(file name, SVG)`: for each condition with a finished
/// run, its curves, hand paths and speed profiles (in that order), then
/// the overview when there was any.
pub fn figures(g: &Gathered, dir: &Path) -> Vec<(String, String)> {
    let layout = Layout::new(dir);
    let mut out = Vec::new();
    let mut overview_success = Vec::new();
    let mut overview_force = Vec::new();
    for (i, c) in g.manifest.conditions.iter().enumerate() {
        let Some(first) = g.rows_of(i).next() else {
            continue;
        };
        let curves = curves_of(g, &layout, i);
        overview_success.push(banded(&c.name, &curves, 2, 100.0));
        overview_force.push(banded(&c.name, &curves, 3, 1.0));
        let [curves_file, path_file, speed_file] = figure_files(g, i);
        out.push((curves_file, svg::document(&curve_charts(&c.name, &curves))));
        let config = preset::load(
            &layout
                .run_dir(&first.run.id)
                .join(run_files::PRESET)
                .display()
                .to_string(),
        )
        .ok();
        let (paths, speeds, each_target) = paths_and_speeds(g, &layout, i, config.as_ref());
        let what = if each_target {
            "greedy hand paths to each target"
        } else {
            "greedy hand path"
        };
        let path = path_chart(&format!("{}: {what}", c.name), paths, config.as_ref());
        out.push((path_file, svg::document(&[path])));
        let what = if each_target {
            "greedy tangential speed to each target"
        } else {
            "greedy tangential speed"
        };
        let speed = speed_chart(&format!("{}: {what}", c.name), speeds);
        out.push((speed_file, svg::document(&[speed])));
    }
    if !overview_success.is_empty() {
        let charts = overview_charts(overview_success, overview_force);
        out.push(("overview.svg".to_string(), svg::document(&charts)));
    }
    out
}

/// Condition `name`'s learning curves over its runs' `curves`: reward per
/// trial, success rate, total muscle force, each the seeds' mean with its
/// 95% band.
fn curve_charts(name: &str, curves: &[Vec<Vec<f64>>]) -> [Chart; 3] {
    let n = curves.len();
    let label = format!(
        "mean of {n} seed{} (95% band)",
        if n == 1 { "" } else { "s" }
    );
    let chart = |title: &str, y: &str, col: usize, scale: f64| Chart {
        title: format!("{name}: {title} ({CURVE_WINDOW}-trial mean)"),
        x_label: "trial".into(),
        y_label: y.into(),
        series: vec![banded(&label, curves, col, scale)],
        y_from_zero: col != 1,
        ..Chart::default()
    };
    [
        chart("reward per trial", "cumulative reward", 1, 1.0),
        chart("success rate", "success (%)", 2, 100.0),
        chart("total muscle force", "total muscle force (N)", 3, 1.0),
    ]
}

/// Each finished run of condition `i`, one series a seed: its greedy hand
/// path (x, y in cm) and its tangential speed over time. In a task of
/// several targets (`config`), a run's series holds a greedy trial to each
/// target (trial `k` to target `k`, those `reproduce`'s claims judge),
/// replayed from its checkpoint and lifted between targets; true when
/// every run's were (a run whose checkpoint cannot be read shows its one
/// greedy trial of `path.csv`).
fn paths_and_speeds(
    g: &Gathered,
    layout: &Layout,
    i: usize,
    config: Option<&crate::config::Config>,
) -> (Vec<Series>, Vec<Series>, bool) {
    let several = config.is_some_and(|c| c.task.target_count() > 1);
    let mut each_target = several;
    let mut paths = Vec::new();
    let mut speeds = Vec::new();
    for r in g.rows_of(i) {
        let dir = layout.run_dir(&r.run.id);
        let per_target = several.then(|| greedy_paths(&dir)).flatten();
        each_target &= per_target.is_some();
        let trials = per_target.unwrap_or_else(|| vec![read_numbers(&dir.join(run_files::PATH))]);
        let lifted = |f: &dyn Fn(&Vec<f64>) -> (f64, f64)| {
            let mut points = Vec::new();
            for (k, rows) in trials.iter().enumerate() {
                if k > 0 {
                    points.push((f64::NAN, f64::NAN));
                }
                points.extend(rows.iter().map(f));
            }
            points
        };
        let label = format!("seed {}", r.run.seed);
        paths.push(Series {
            label: label.clone(),
            points: lifted(&|p| (p[1], p[2])),
            ..Series::default()
        });
        speeds.push(Series {
            label,
            points: lifted(&|p| (p[0], p[3])),
            ..Series::default()
        });
    }
    let each_target = each_target && !paths.is_empty();
    (paths, speeds, each_target)
}

/// The greedy trials of the run in `dir` to each of its targets, as
/// `path.csv`'s rows, from its checkpoint (`None` if it cannot be read).
fn greedy_paths(dir: &Path) -> Option<Vec<Vec<Vec<f64>>>> {
    let mut loaded = crate::experiment::checkpoint::load(&dir.join(run_files::CHECKPOINT)).ok()?;
    let run = &mut loaded.run;
    let n = run.config.task.target_count();
    let mut out = Vec::with_capacity(n);
    for k in 0..n {
        let mut trace = Vec::new();
        run.greedy_trial_to(k as u64, k, Some(&mut trace));
        let rows = crate::sweep::result::path_rows(&run.config.plant.arm, &trace);
        out.push(rows.into_iter().map(Vec::from).collect());
    }
    Some(out)
}

/// A chart of greedy hand paths titled `title`, on equal axes with the task's
/// goal and start from `config` (none without one).
fn path_chart(title: &str, paths: Vec<Series>, config: Option<&crate::config::Config>) -> Chart {
    let (circles, marks) = goal_and_start(config);
    Chart {
        title: title.to_string(),
        x_label: "x (cm)".into(),
        y_label: "y (cm)".into(),
        series: paths,
        circles,
        marks,
        equal_aspect: true,
        ..Chart::default()
    }
}

/// A chart of greedy tangential speed profiles titled `title`.
fn speed_chart(title: &str, speeds: Vec<Series>) -> Chart {
    Chart {
        title: title.to_string(),
        x_label: "time (s)".into(),
        y_label: "hand speed (cm/s)".into(),
        series: speeds,
        y_from_zero: true,
        ..Chart::default()
    }
}

/// The overview: success rate, then total muscle force, one banded series
/// a condition.
fn overview_charts(success: Vec<Series>, force: Vec<Series>) -> [Chart; 2] {
    [
        Chart {
            title: format!("success rate by condition ({CURVE_WINDOW}-trial mean, 95% band)"),
            x_label: "trial".into(),
            y_label: "success (%)".into(),
            series: success,
            y_from_zero: true,
            ..Chart::default()
        },
        Chart {
            title: format!("total muscle force by condition ({CURVE_WINDOW}-trial mean, 95% band)"),
            x_label: "trial".into(),
            y_label: "total muscle force (N)".into(),
            series: force,
            y_from_zero: true,
            ..Chart::default()
        },
    ]
}

/// Writes `(file name, SVG)` figures into `dir/figures/` (made if need
/// be, a real directory); returns the file names written. A symlink or
/// anything but a regular file in their way is refused (exit code 2).
pub fn write_figures(dir: &Path, figures: Vec<(String, String)>) -> Result<Vec<String>> {
    let root = Confined::new(dir)?;
    let figures_dir = Path::new("figures");
    root.create_dir_all(figures_dir)?;
    let mut written = Vec::new();
    for (file, svg) in figures {
        root.write(&figures_dir.join(&file), svg)?;
        written.push(file);
    }
    Ok(written)
}

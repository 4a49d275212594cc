//! The reproduction's own figures, beside each condition's: Fig. 9's
//! greedy path and speed profile against the `c = 0` control's and Fig. 7's,
//! Fig. 10's six muscle forces, and Fig. 11's two total-force curves, each
//! the mean over the seeds with its 95% band.

use std::path::Path;

use super::beyond;
use super::claims::beyond::CURL;
use super::claims::{FIG11, FIG7, FIG9, FIG9_C0};
use crate::config::FieldSchedule;
use crate::experiment::metrics::mean;
use crate::experiment::TrialMetrics;
use crate::sweep::gather::{read_numbers, Gathered};
use crate::sweep::manifest::{run_files, Layout};
use crate::sweep::report::{banded, goal_and_start, HELD};
use crate::sweep::result::CURVE_WINDOW;
use crate::sweep::svg::{self, Chart, Series};

/// The figures' file names (under `figures/`), in the order drawn.
pub const FILES: [&str; 4] = [
    "fig9-path.svg",
    "fig9-speed.svg",
    "fig10-muscle-forces.svg",
    "fig11-total-force.svg",
];

/// The figure beyond the paper (under `figures/`): curl-field adaptation.
pub const CURL_FILE: &str = "curl-adaptation.svg";
/// Its caption.
pub const CURL_CAPTION: &str = "Curl-field adaptation: lateral error at peak speed from each seed's null-field path, and the forward model's on-trial error, per 100 trials (mean over the seeds, 95% band), from trial 10,000 on; the field acts from trial 15,000 to 24,999";

/// Trials per point of the curl figure.
const CURL_BIN: u64 = 100;

/// The figures' captions in the report, in the order of [`FILES`].
pub const CAPTIONS: [&str; 4] = [
    "Fig. 9 against the c = 0 control and Fig. 7: greedy hand paths of the seeds whose reach held",
    "Fig. 9 against the c = 0 control and Fig. 7: greedy tangential speed, mean over the seeds whose reach held (95% band)",
    "Fig. 10: the six muscle forces of the greedy trial, with and without the criterion",
    "Fig. 11: total muscle force over the trials, signal-dependent and constant noise, and the c = 0 control",
];

/// The run directories of condition `name` whose reach held (success over
/// the last 1,000 trials at least [`HELD`]), or of all its finished runs.
fn run_dirs(g: &Gathered, layout: &Layout, name: &str, held_only: bool) -> Vec<std::path::PathBuf> {
    let Some(i) = g.manifest.conditions.iter().position(|c| c.name == name) else {
        return Vec::new();
    };
    let held = g.held_seeds(name, HELD);
    g.rows_of(i)
        .filter(|r| !held_only || held.contains(&r.run.seed))
        .map(|r| layout.run_dir(&r.run.id))
        .collect()
}

/// `label` with how many seeds it is drawn from ("held": the seeds whose
/// reach held).
fn of_seeds(label: &str, n: usize, held_only: bool) -> String {
    let what = if held_only { " held" } else { "" };
    format!("{label}, {n}{what} seed{}", if n == 1 { "" } else { "s" })
}

/// Columns `names` of a CSV with a header, as rows of numbers (empty when
/// the file or a column is missing).
fn columns(path: &Path, names: &[&str]) -> Vec<Vec<f64>> {
    let text = crate::files::read_no_follow(path, 1 << 40).unwrap_or_default();
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let Some(idx) = names
        .iter()
        .map(|n| header.iter().position(|h| h == n))
        .collect::<Option<Vec<usize>>>()
    else {
        return Vec::new();
    };
    lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            idx.iter()
                .map(|&k| {
                    cells
                        .get(k)
                        .and_then(|c| c.parse().ok())
                        .unwrap_or(f64::NAN)
                })
                .collect()
        })
        .collect()
}

/// The reproduction's figures, `(file name, SVG)`, in the order of
/// [`FILES`] with [`CURL_FILE`] before the last; a figure whose conditions
/// did not run is left out.
pub fn figures(g: &Gathered, dir: &Path) -> Vec<(String, String)> {
    let layout = Layout::new(dir);
    let mut out = path_figures(g, &layout);
    out.extend(force_figure(g, &layout));
    if let Some(svg) = curl_figure(g, dir) {
        out.push((CURL_FILE.to_string(), svg));
    }
    out.extend(effort_figure(g, &layout));
    out
}

/// Fig. 9 against the control and Fig. 7: the greedy hand paths and the
/// speed profiles of the seeds whose reach held ([`FILES`]' first two),
/// or nothing when none of these conditions ran.
fn path_figures(g: &Gathered, layout: &Layout) -> Vec<(String, String)> {
    let mut out = Vec::new();
    let compared = [FIG7, FIG9_C0, FIG9];
    let mut paths = Vec::new();
    let mut speeds = Vec::new();
    for name in compared {
        let dirs = run_dirs(g, layout, name, true);
        if dirs.is_empty() {
            continue;
        }
        let runs: Vec<Vec<Vec<f64>>> = dirs
            .iter()
            .map(|d| read_numbers(&d.join(run_files::PATH)))
            .filter(|r| !r.is_empty())
            .collect();
        let label = of_seeds(name, runs.len(), true);
        // path.csv: t, hand x, hand y (cm), speed (cm/s).
        speeds.push(banded(&label, &runs, 3, 1.0));
        let series = runs
            .iter()
            .zip(&dirs)
            .map(|(r, d)| Series {
                label: d
                    .file_name()
                    .map(|f| {
                        f.to_string_lossy()
                            .rsplit('-')
                            .next()
                            .unwrap_or("")
                            .to_string()
                    })
                    .unwrap_or_default(),
                points: r.iter().map(|p| (p[1], p[2])).collect(),
                ..Series::default()
            })
            .collect();
        let config =
            crate::preset::load(&dirs[0].join(run_files::PRESET).display().to_string()).ok();
        let (circles, marks) = goal_and_start(config.as_ref());
        paths.push(Chart {
            title: format!("{label}: greedy hand paths"),
            x_label: "x (cm)".into(),
            y_label: "y (cm)".into(),
            series,
            circles,
            marks,
            equal_aspect: true,
            ..Chart::default()
        });
    }
    if !paths.is_empty() {
        out.push((FILES[0].to_string(), svg::document(&paths)));
        out.push((
            FILES[1].to_string(),
            svg::document(&[Chart {
                title: "greedy tangential speed: mean over the seeds (95% band)".into(),
                x_label: "time (s)".into(),
                y_label: "hand speed (cm/s)".into(),
                series: speeds,
                y_from_zero: true,
                ..Chart::default()
            }]),
        ));
    }
    out
}

/// Fig. 10: the six muscle forces of the greedy trial, with and without
/// the criterion ([`FILES`]' third), or `None` when neither ran.
fn force_figure(g: &Gathered, layout: &Layout) -> Option<(String, String)> {
    let muscles = ["T1", "T2", "T3", "T4", "T5", "T6"];
    let mut charts = Vec::new();
    for name in [FIG9, FIG9_C0] {
        let dirs = run_dirs(g, layout, name, true);
        let runs: Vec<Vec<Vec<f64>>> = dirs
            .iter()
            .map(|d| {
                let mut names = vec!["t"];
                names.extend(muscles);
                columns(&d.join(run_files::GREEDY), &names)
            })
            .filter(|r| !r.is_empty())
            .collect();
        if runs.is_empty() {
            continue;
        }
        let series = (1..=muscles.len())
            .map(|k| banded(&format!("muscle {k}"), &runs, k, 1.0))
            .collect();
        charts.push(Chart {
            title: format!("{}: greedy muscle forces", of_seeds(name, runs.len(), true)),
            x_label: "time (s)".into(),
            y_label: "muscle force (N)".into(),
            series,
            y_from_zero: true,
            ..Chart::default()
        });
    }
    (!charts.is_empty()).then(|| (FILES[2].to_string(), svg::document(&charts)))
}

/// Fig. 11: total muscle force over the trials, every seed ([`FILES`]'
/// last), or `None` when none of its conditions ran.
fn effort_figure(g: &Gathered, layout: &Layout) -> Option<(String, String)> {
    let mut series = Vec::new();
    for name in [FIG9, FIG11, FIG9_C0] {
        let runs: Vec<Vec<Vec<f64>>> = run_dirs(g, layout, name, false)
            .iter()
            .map(|d| read_numbers(&d.join(run_files::CURVES)))
            .filter(|r| !r.is_empty())
            .collect();
        if !runs.is_empty() {
            // curves.csv: trial, reward, success rate, total force.
            series.push(banded(&of_seeds(name, runs.len(), false), &runs, 3, 1.0));
        }
    }
    if series.is_empty() {
        return None;
    }
    let chart = Chart {
        title: format!("total muscle force ({CURVE_WINDOW}-trial mean over the seeds, 95% band)"),
        x_label: "trial".into(),
        y_label: "total muscle force (N)".into(),
        series,
        y_from_zero: true,
        ..Chart::default()
    };
    Some((FILES[3].to_string(), svg::document(&[chart])))
}

/// The curl-adaptation figure: per seed and bin of [`CURL_BIN`] trials,
/// the mean lateral error minus the seed's null-field mean (reaches, and
/// catch trials apart) and the mean `model_step_error` of the reaches.
/// None when no run has a bin, or when a run's preset cannot be read or
/// has no force-field schedule; a run without its metrics or its
/// null-field mean is left out.
fn curl_figure(g: &Gathered, dir: &Path) -> Option<String> {
    let layout = Layout::new(dir);
    let mut runs = Vec::new();
    for d in run_dirs(g, &layout, CURL, false) {
        let schedule = curl_schedule(&d)?;
        let Some(h) = beyond::read_history(&d.join(run_files::METRICS)) else {
            continue;
        };
        let Some(&(_, reference)) = beyond::field_phases(&h, schedule)
            .iter()
            .find(|(k, _)| *k == "curl_null_lat")
        else {
            continue;
        };
        let rows = curl_bins(&h, schedule, reference);
        if !rows.is_empty() {
            runs.push(rows);
        }
    }
    if runs.is_empty() {
        return None;
    }
    Some(svg::document(&curl_charts(&runs)))
}

/// The force-field schedule of the run in directory `d`, from its preset
/// (None when the preset cannot be read or parsed, or has none).
fn curl_schedule(d: &Path) -> Option<FieldSchedule> {
    let text =
        crate::files::read_no_follow(&d.join(run_files::PRESET), crate::files::PRESET_LIMIT)?;
    crate::preset::parse(&text, "preset.ron")
        .ok()?
        .task
        .force_field_schedule()
}

/// A run's history `h` in bins of [`CURL_BIN`] trials, from a third of
/// the null-field phase before the field goes on (so the model's first
/// learning does not set the scale): per bin, its middle trial, the mean
/// lateral error minus `reference` of the reaches and of the catch
/// trials, and 1e4 x the reaches' mean `model_step_error` (NaN for none).
fn curl_bins(h: &[TrialMetrics], schedule: FieldSchedule, reference: f64) -> Vec<Vec<f64>> {
    let from = (schedule.on - schedule.on / 3) as usize;
    h.get(from..)
        .unwrap_or_default()
        .chunks(CURL_BIN as usize)
        .map(|bin| {
            let shift = |catch: bool| {
                mean(
                    bin.iter()
                        .filter(|m| m.catch_trial == catch)
                        .map(|m| m.lateral_error - reference),
                )
                .unwrap_or(f64::NAN)
            };
            let model = mean(
                bin.iter()
                    .filter(|m| !m.catch_trial)
                    .filter_map(|m| m.model_step_error),
            );
            let x = bin[0].trial as f64 + CURL_BIN as f64 / 2.0;
            vec![
                x,
                shift(false),
                shift(true),
                1e4 * model.unwrap_or(f64::NAN),
            ]
        })
        .collect()
}

/// The curl figure's two charts over the seeds' binned `runs` (see
/// [`curl_bins`]): the lateral error of reaches and catch trials, then
/// the forward model's on-trial error.
fn curl_charts(runs: &[Vec<Vec<f64>>]) -> [Chart; 2] {
    let n = runs.len();
    let lateral = Chart {
        title: format!(
            "{}: lateral error from the null-field path",
            of_seeds(CURL, n, false)
        ),
        x_label: "trial".into(),
        y_label: "lateral error - null-field mean (cm)".into(),
        series: vec![
            banded("reaches (field on its phase)", runs, 1, 1.0),
            banded("catch trials (field off)", runs, 2, 1.0),
        ],
        ..Chart::default()
    };
    let model = Chart {
        title: format!(
            "{}: forward model's on-trial error",
            of_seeds(CURL, n, false)
        ),
        x_label: "trial".into(),
        y_label: "model_step_error x 1e4".into(),
        series: vec![banded("reaches", runs, 3, 1.0)],
        y_from_zero: true,
        ..Chart::default()
    };
    [lateral, model]
}

/// Writes [`figures`] into `dir/figures/`; returns the files written.
pub fn write(g: &Gathered, dir: &Path) -> crate::error::Result<Vec<String>> {
    crate::sweep::report::write_figures(dir, figures(g, dir))
}

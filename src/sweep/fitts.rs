//! Fitts' law across a sweep's conditions (`analysis: Fitts` in the sweep
//! file; docs/MODEL.md section 7): the conditions that set the goal (an
//! override of one of [`GOAL_PATHS`]; `reproduce` has others beside them)
//! are grouped by what they set besides it, and per group the runs' movement
//! time is fitted by least squares as `a + b·ID`, `ID = log2(2D/W)`, `D`
//! the start-to-goal distance and `W = 2r` the goal's width. Each run is
//! one point (once its reach held: success over the last 1,000 trials at
//! least [`HELD`]), twice: its mean `movement_time_s` over the last 1,000
//! training trials (`last_movement_time_s`, the trials that entered the
//! goal) and its greedy trial's (`greedy_movement_time_s`).

use std::fmt::Write;
use std::path::Path;

use super::file::{compact, Analysis};
use super::gather::Gathered;
use super::manifest::{run_files, Layout};
use super::report::{cell, show, Extra, HELD};
use super::result::{self, col};
use super::stats::t_quantile_975;
use crate::config::MotorNoise;
use crate::preset;

/// The override paths that move the goal: conditions that differ only in
/// these are one group of the fit.
pub const GOAL_PATHS: [&str; 2] = ["task.goal", "task.goal_radius"];

/// The directory-level file of the fits.
pub const CSV: &str = "fitts.csv";
/// The figure's file name under `figures/`.
pub const FIGURE: &str = "fitts.svg";

/// A least-squares line `y = intercept + slope·x` over `n` points, with
/// 95% intervals (Student's t, n - 2 degrees of freedom; `None` for two
/// points).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Line {
    pub n: usize,
    pub intercept: f64,
    pub slope: f64,
    /// The coefficient of determination, `1 - SSE/SST` (1 for a perfect
    /// fit, also when every `y` is the same).
    pub r2: f64,
    pub intercept_ci: Option<(f64, f64)>,
    pub slope_ci: Option<(f64, f64)>,
}

/// The least-squares line through `points` `(x, y)`; `None` for fewer than
/// two points or when every `x` is the same. Sums are taken in the order
/// given.
pub fn fit_line(points: &[(f64, f64)]) -> Option<Line> {
    let n = points.len();
    if n < 2 {
        return None;
    }
    let nf = n as f64;
    let mx = points.iter().map(|p| p.0).sum::<f64>() / nf;
    let my = points.iter().map(|p| p.1).sum::<f64>() / nf;
    let sxx: f64 = points.iter().map(|p| (p.0 - mx) * (p.0 - mx)).sum();
    let sxy: f64 = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum();
    let syy: f64 = points.iter().map(|p| (p.1 - my) * (p.1 - my)).sum();
    if sxx <= 0.0 || !sxx.is_finite() {
        return None;
    }
    let slope = sxy / sxx;
    let intercept = my - slope * mx;
    let sse: f64 = points
        .iter()
        .map(|p| (p.1 - intercept - slope * p.0).powi(2))
        .sum();
    let r2 = if syy > 0.0 { 1.0 - sse / syy } else { 1.0 };
    let (intercept_ci, slope_ci) = if n > 2 {
        let s2 = sse / (nf - 2.0);
        let t = t_quantile_975(nf - 2.0);
        let se_b = (s2 / sxx).sqrt();
        let se_a = (s2 * (1.0 / nf + mx * mx / sxx)).sqrt();
        (
            Some((intercept - t * se_a, intercept + t * se_a)),
            Some((slope - t * se_b, slope + t * se_b)),
        )
    } else {
        (None, None)
    };
    Some(Line {
        n,
        intercept,
        slope,
        r2,
        intercept_ci,
        slope_ci,
    })
}

/// Fitts' index of difficulty, bits: `log2(2D/W)`.
pub fn index_of_difficulty(distance: f64, width: f64) -> f64 {
    (2.0 * distance / width).log2()
}

/// A condition's goal: `D` and `W = 2r`, cm, and its index of difficulty.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Geometry {
    pub distance_cm: f64,
    pub width_cm: f64,
    pub id_bits: f64,
}

/// The movement times a fit is made of: a column of `runs.csv`.
pub const MEASURES: [(&str, &str); 2] = [
    (col::LAST_MOVEMENT_TIME, "last 1,000"),
    (col::GREEDY_MOVEMENT_TIME, "greedy"),
];

/// One group: conditions that differ only in the goal, their runs' points
/// `(ID, movement time)` per measure of [`MEASURES`] and the fits.
#[derive(Clone, Debug)]
pub struct Group {
    /// What the group's conditions set besides the goal (`path=value`, or
    /// the base preset when nothing).
    pub label: String,
    /// The motor noise of the group's first condition (the same in every
    /// condition of a group unless its base presets differ in it).
    pub noise: MotorNoise,
    /// Indices of the manifest's conditions, with their goal.
    pub conditions: Vec<(usize, Geometry)>,
    pub points: [Vec<(f64, f64)>; 2],
    pub fits: [Option<Line>; 2],
    /// Finished runs left out because their reach did not hold (success
    /// over the last 1,000 trials below [`HELD`]).
    pub not_held: usize,
    /// Finished runs of the group's conditions, held or not.
    pub finished: usize,
}

/// The Fitts analysis of a gathered sweep.
#[derive(Clone, Debug)]
pub struct Fitts {
    pub groups: Vec<Group>,
}

/// The goal and the motor noise of condition `i`, from its first run's
/// preset (`None` when it cannot be read).
fn geometry(g: &Gathered, layout: &Layout, i: usize) -> Option<(Geometry, MotorNoise)> {
    let run = g.manifest.runs.iter().find(|r| r.condition == i)?;
    let path = layout.run_dir(&run.id).join(run_files::PRESET);
    let config = preset::load(&path.display().to_string()).ok()?;
    let goal = config.task.goal(0);
    let distance_cm = 100.0 * (goal.centre - config.task.start()).norm();
    let width_cm = 200.0 * goal.radius;
    let geometry = Geometry {
        distance_cm,
        width_cm,
        id_bits: index_of_difficulty(distance_cm, width_cm),
    };
    Some((geometry, config.motor_noise))
}

/// Whether condition `i` sets the goal (overrides one of [`GOAL_PATHS`]).
fn sets_goal(g: &Gathered, i: usize) -> bool {
    g.manifest.conditions[i]
        .overrides
        .iter()
        .any(|(p, _)| GOAL_PATHS.contains(&p.as_str()))
}

/// Condition `i`'s group key: its base and its overrides other than the
/// goal's, as `path=value`.
fn group_key(g: &Gathered, i: usize) -> (String, Vec<String>) {
    let c = &g.manifest.conditions[i];
    let rest = c
        .overrides
        .iter()
        .filter(|(p, _)| !GOAL_PATHS.contains(&p.as_str()))
        .map(|(p, v)| format!("{p}={}", compact(v)))
        .collect();
    (c.base.clone(), rest)
}

impl Fitts {
    /// The analysis of the sweep gathered as `g` from `dir`, when its file
    /// asked for it (`analysis: Fitts`).
    pub fn of_sweep(g: &Gathered, dir: &Path) -> Option<Fitts> {
        (g.manifest.analysis == Some(Analysis::Fitts)).then(|| Fitts::of(g, dir))
    }

    /// The groups of the conditions of `g` that set the goal (whose sweep
    /// directory is `dir`), in the order of their first condition, and
    /// their fits.
    pub fn of(g: &Gathered, dir: &Path) -> Fitts {
        let layout = Layout::new(dir);
        let mut keys: Vec<(String, Vec<String>)> = Vec::new();
        let mut groups: Vec<Group> = Vec::new();
        for (i, c) in g.manifest.conditions.iter().enumerate() {
            if !sets_goal(g, i) {
                continue;
            }
            let Some((geo, noise)) = geometry(g, &layout, i) else {
                continue;
            };
            let key = group_key(g, i);
            let k = keys.iter().position(|k| *k == key).unwrap_or_else(|| {
                keys.push(key.clone());
                groups.push(Group {
                    label: label(&key),
                    noise,
                    conditions: Vec::new(),
                    points: [Vec::new(), Vec::new()],
                    fits: [None, None],
                    not_held: 0,
                    finished: 0,
                });
                keys.len() - 1
            });
            let held = g.held_seeds(&c.name, HELD);
            let group = &mut groups[k];
            group.conditions.push((i, geo));
            let finished = g.rows_of(i).count();
            group.finished += finished;
            group.not_held += finished - held.len();
            for (m, (column, _)) in MEASURES.iter().enumerate() {
                let values = g.values(&c.name, column);
                let kept = values.iter().filter(|(seed, _)| held.contains(seed));
                group.points[m].extend(kept.map(|(_, v)| (geo.id_bits, *v)));
            }
        }
        for group in &mut groups {
            group.fits = [fit_line(&group.points[0]), fit_line(&group.points[1])];
        }
        Fitts { groups }
    }

    /// `fitts.csv`: per group and measure, the runs fitted, the conditions,
    /// the intercept and slope with their 95% intervals, and r² (empty
    /// cells where there is no fit or no interval).
    pub fn csv(&self) -> String {
        let mut out = String::from(
            "group,measure,runs,runs_not_held,conditions,intercept_s,intercept_ci95_low,intercept_ci95_high,slope_s_per_bit,slope_ci95_low,slope_ci95_high,r2\n",
        );
        let num = |v: Option<f64>| v.map(|v| v.to_string()).unwrap_or_default();
        for group in &self.groups {
            for (m, (column, _)) in MEASURES.iter().enumerate() {
                let fit = group.fits[m];
                let _ = writeln!(
                    out,
                    "{},{column},{},{},{},{},{},{},{},{},{},{}",
                    result::cell(&group.label),
                    group.points[m].len(),
                    group.not_held,
                    group.conditions.len(),
                    num(fit.map(|f| f.intercept)),
                    num(fit.and_then(|f| f.intercept_ci).map(|c| c.0)),
                    num(fit.and_then(|f| f.intercept_ci).map(|c| c.1)),
                    num(fit.map(|f| f.slope)),
                    num(fit.and_then(|f| f.slope_ci).map(|c| c.0)),
                    num(fit.and_then(|f| f.slope_ci).map(|c| c.1)),
                    num(fit.map(|f| f.r2)),
                );
            }
        }
        out
    }

    /// What the analysis writes into the sweep directory: [`CSV`] and the
    /// figure [`FIGURE`].
    pub fn outputs(&self) -> Extra {
        Extra {
            files: vec![(CSV.to_string(), self.csv())],
            figures: vec![(FIGURE.to_string(), figure(self))],
        }
    }

    /// The report's section: the fits' table, the figure, and each
    /// condition's goal and movement times. Links are relative to the
    /// sweep directory, each prefixed with `links`.
    pub fn markdown(&self, g: &Gathered, links: &str) -> String {
        let mut out = format!(
            "## Fitts' law\n\nPer group of conditions that differ only in the goal (`task.goal`, `task.goal_radius`), the least-squares line `movement_time_s = a + b·ID` over the runs, `ID = log2(2D/W)` (`D` the start-to-goal distance, `W` twice the goal's radius). Each run whose reach held (success over the last 1,000 trials at least 90%; the others are counted as not held and left out: a rare lucky entry is not a learned movement) is one point: its mean movement time over the last 1,000 training trials (over the trials that entered the goal), and, as a second fit, its greedy trial's (a run whose greedy trial never entered the goal has none). Intervals: 95%, Student's t with n - 2 degrees of freedom. Per group: [`{CSV}`]({links}{CSV}).\n\n| group | movement time | runs | not held | conditions | intercept a (s) | slope b (s/bit) | r² |\n|---|---|---|---|---|---|---|---|\n"
        );
        for group in &self.groups {
            for (m, (_, measure)) in MEASURES.iter().enumerate() {
                let (a, b, r2) = match group.fits[m] {
                    Some(f) => (
                        with_ci(f.intercept, f.intercept_ci),
                        with_ci(f.slope, f.slope_ci),
                        format!("{:.3}", f.r2),
                    ),
                    None => ("n/a".into(), "n/a".into(), "n/a".into()),
                };
                let _ = writeln!(
                    out,
                    "| `{}` | {measure} | {} | {} | {} | {a} | {b} | {r2} |",
                    cell(&group.label),
                    group.points[m].len(),
                    group.not_held,
                    group.conditions.len()
                );
            }
        }
        let _ = writeln!(
            out,
            "\n![movement time against the index of difficulty]({links}figures/{FIGURE})\n\n| condition | group | D (cm) | W (cm) | ID (bits) | movement time, last 1,000 (s) | greedy movement time (s) |\n|---|---|---|---|---|---|---|"
        );
        for group in &self.groups {
            for (i, geo) in &group.conditions {
                let name = &g.manifest.conditions[*i].name;
                let stat = |column: &str| show(g.condition(name).and_then(|c| c.get(column)), 3);
                let _ = writeln!(
                    out,
                    "| `{}` | `{}` | {:.1} | {:.1} | {:.2} | {} | {} |",
                    cell(name),
                    cell(&group.label),
                    geo.distance_cm,
                    geo.width_cm,
                    geo.id_bits,
                    stat(col::LAST_MOVEMENT_TIME),
                    stat(col::GREEDY_MOVEMENT_TIME),
                );
            }
        }
        out.push('\n');
        out
    }
}

/// A group's label from its key: the overrides besides the goal, or the
/// base preset when there are none.
fn label((base, rest): &(String, Vec<String>)) -> String {
    if rest.is_empty() {
        base.clone()
    } else {
        rest.join(", ")
    }
}

/// `v [lo, hi]` with 3 decimals (`v` alone without an interval).
fn with_ci(v: f64, ci: Option<(f64, f64)>) -> String {
    match ci {
        Some((lo, hi)) => format!("{v:.3} [{lo:.3}, {hi:.3}]"),
        None => format!("{v:.3} (2 points)"),
    }
}

mod figure;
pub use figure::figure;

#[cfg(test)]
mod tests;

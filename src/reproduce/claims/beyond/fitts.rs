//! The Fitts' law claim beyond the paper, decided on the least-squares fits
//! of [`crate::sweep::fitts`] per motor noise.

use crate::config::MotorNoise;
use crate::reproduce::claims::{ClaimVerdict, Verdict};
use crate::sweep::fitts::{Fitts, Line, MEASURES};

/// The name `--only` selects the Fitts grid by, and the claim's.
pub const FITTS: &str = "fitts";

/// Whether a motor noise is of one kind.
type IsNoise = fn(&MotorNoise) -> bool;

/// The three motor noises of the Fitts grid, in the order the claim names
/// them: whether a group's noise is this one, and what it is called.
const FITTS_NOISES: [(IsNoise, &str); 3] = [
    (
        |n| matches!(n, MotorNoise::SignalDependent(_)),
        "signal-dependent",
    ),
    (|n| matches!(n, MotorNoise::Constant(_)), "constant"),
    (|n| matches!(n, MotorNoise::Off), "none"),
];

/// A fit as `b [lo, hi] s/bit (n runs, r² x)`, or why there is none.
fn show_slope(fit: Option<Line>, runs_not_held: usize) -> String {
    match fit {
        Some(f) => {
            let ci = f.slope_ci.map_or_else(
                || " (2 points, no interval)".to_string(),
                |(lo, hi)| format!(" [{lo:.4}, {hi:.4}]"),
            );
            format!(
                "b = {:.4}{ci} s/bit, a = {:.3} s ({} runs, {runs_not_held} not held, r² {:.2})",
                f.slope, f.intercept, f.n, f.r2
            )
        }
        None => format!("no fit ({runs_not_held} runs not held)"),
    }
}

/// Fitts' law: under signal-dependent noise the movement time grows with the
/// index of difficulty (the slope's 95% interval above 0), and faster than
/// under constant noise or none (larger slopes, on the fits' estimates).
pub fn fitts_law(fitts: Option<&Fitts>) -> ClaimVerdict {
    let claim = "under signal-dependent motor noise the movement time grows with the index of difficulty, movement_time_s = a + b·log2(2D/W) with b > 0, and more steeply than under constant noise or none";
    let criterion = "on the fits of the mean movement time over each held run's last 1,000 trials (runs with success >= 90% there): the slope b under signal-dependent noise has its 95% interval above 0 and is larger than b under constant noise and under none (the greedy trials' fits are shown beside)";
    let not_run = |why: &str| ClaimVerdict {
        figure: "Fitts",
        claim,
        criterion,
        measured: format!("not run: {FITTS}: {why}"),
        verdict: Verdict::NotRun,
    };
    let Some(f) = fitts.filter(|f| !f.groups.is_empty()) else {
        return not_run("not selected");
    };
    if f.groups.iter().all(|g| g.finished == 0) {
        return not_run("no run of the grid has finished");
    }
    let group = |is: IsNoise| f.groups.iter().find(|g| is(&g.noise));
    let fit = |is: IsNoise, m: usize| group(is).and_then(|g| g.fits[m]);
    let (sd, others) = (FITTS_NOISES[0].0, &FITTS_NOISES[1..]);
    let slope = |is, m| fit(is, m).map_or(f64::NAN, |l: Line| l.slope);
    let above_zero = fit(sd, 0)
        .and_then(|l| l.slope_ci)
        .is_some_and(|(lo, _)| lo > 0.0);
    let steeper = others.iter().all(|(is, _)| slope(sd, 0) > slope(*is, 0));
    let mut parts = Vec::new();
    for (m, (_, measure)) in MEASURES.iter().enumerate() {
        for (is, name) in FITTS_NOISES {
            let text = match group(is) {
                Some(g) => show_slope(g.fits[m], g.not_held),
                None => "not in the grid".to_string(),
            };
            parts.push(format!("{measure}, {name}: {text}"));
        }
    }
    ClaimVerdict {
        figure: "Fitts",
        claim,
        criterion,
        measured: parts.join("; "),
        verdict: Verdict::of(above_zero && steeper),
    }
}

//! The shape metrics of a trial (docs/REFERENCE.md "Metrics CSV"): the peak
//! and peak-to-mean ratio of the tangential speed, the vibration of the end
//! point around its own low-pass-filtered path, and the co-contraction of
//! the antagonist pairs. Pure functions of the samples the `Recorder`
//! keeps; none allocates.

use nalgebra::Vector2;

use crate::sim::Tension;

/// Fraction of the peak speed above which the hand counts as moving
/// ([`peak_to_mean_speed`]).
pub const MOVING_FRACTION: f64 = 0.05;
/// Peak speed below which the hand never moved, m/s (0.1 cm/s): no
/// peak-to-mean ratio.
pub const STILL_PEAK: f64 = 0.001;
/// The trailing window the endpoint vibration is evaluated on, s.
pub const VIBRATION_WINDOW: f64 = 0.5;
/// Width of the centred moving average the vibration is measured against,
/// s: two periods of 5 Hz ([`endpoint_vibration`]).
pub const VIBRATION_AVERAGE: f64 = 0.4;

/// The largest of `speed` (0 for none).
pub fn peak_speed(speed: &[f64]) -> f64 {
    speed.iter().copied().fold(0.0, f64::max)
}

/// Peak over mean tangential speed of a movement sampled at a fixed rate
/// (docs/MODEL.md section 7).
///
/// The movement starts at the first sample whose speed is at least
/// [`MOVING_FRACTION`] of the trial's peak, moved back while the speed
/// keeps falling (to the onset, where the hand was at rest). It ends at
/// `entry`, the first sample with the hand in the goal, moved on while the
/// speed keeps falling (the deceleration the hand enters the goal in); a
/// hand that never enters the goal ends at the last sample at least
/// [`MOVING_FRACTION`] of the peak, moved on the same way. So vibration in
/// the goal after the arrival is not part of the movement. The mean is the
/// trapezoidal time average of the speed over the movement and the peak
/// its largest sample. A sampled minimum-jerk reach gives 1.875 (Flash &
/// Hogan 1985). `None` when the peak is below [`STILL_PEAK`].
pub fn peak_to_mean_speed(speed: &[f64], entry: Option<usize>) -> Option<f64> {
    let peak = peak_speed(speed);
    if peak < STILL_PEAK {
        return None;
    }
    let threshold = MOVING_FRACTION * peak;
    let mut first = speed.iter().position(|&v| v >= threshold)?;
    let mut last = match entry {
        Some(e) if e < speed.len() => e.max(first),
        _ => speed.iter().rposition(|&v| v >= threshold)?,
    };
    while first > 0 && speed[first - 1] < speed[first] {
        first -= 1;
    }
    while last + 1 < speed.len() && speed[last + 1] < speed[last] {
        last += 1;
    }
    if first == last {
        return Some(1.0);
    }
    let window = &speed[first..=last];
    let area: f64 = window.windows(2).map(|w| 0.5 * (w[0] + w[1])).sum();
    Some(peak_speed(window) / (area / (last - first) as f64))
}

/// The signed perpendicular distance of the hand from the line from
/// `start` to `goal` at the sample of peak tangential speed (the first, if
/// several share it), in the units of `hand`; positive to the left of the
/// start-to-goal direction (docs/MODEL.md section 7). `hand[k]` and `speed[k]`
/// are the same sample; 0 for no samples.
pub fn lateral_error(
    start: &Vector2<f64>,
    goal: &Vector2<f64>,
    hand: &[Vector2<f64>],
    speed: &[f64],
) -> f64 {
    let mut peak = 0;
    for (k, &v) in speed.iter().enumerate() {
        if v > speed[peak] {
            peak = k;
        }
    }
    let Some(p) = hand.get(peak) else {
        return 0.0;
    };
    let axis = goal - start;
    let rel = p - start;
    (axis[0] * rel[1] - axis[1] * rel[0]) / axis.norm()
}

/// `Σ_pairs min(T_flexor, T_extensor)` over the three antagonist pairs
/// (shoulder, elbow, bi-articular: `T1/T2`, `T3/T4`, `T5/T6`), N.
pub fn cocontraction(tension: &Tension) -> f64 {
    tension[0].min(tension[1]) + tension[2].min(tension[3]) + tension[4].min(tension[5])
}

/// Samples in the vibration window at control step `dt`.
pub fn vibration_window_samples(dt: f64) -> usize {
    ((VIBRATION_WINDOW / dt).round() as usize).max(1)
}

/// Half-width, in samples, of the vibration's moving average at control
/// step `dt`.
pub fn vibration_half_width(dt: f64) -> usize {
    (0.5 * VIBRATION_AVERAGE / dt).round() as usize
}

/// The endpoint vibration of the hand path `hand` (sampled every `dt` from
/// the trial's start, where the hand is at rest), in the units of `hand`:
/// the RMS, over the last [`VIBRATION_WINDOW`] (`m = round(0.5/dt)`
/// samples, or all of a shorter trial), of the distance between the hand
/// and its low-pass-filtered path.
///
/// The filter is a centred moving average over [`VIBRATION_AVERAGE`]
/// (`2h + 1` samples, `h = round(0.2/dt)`). Its gain at frequency `f` is
/// `sinc(f W) = sin(π f W)/(π f W)`, so the fraction `1 - sinc(f W)` of an
/// oscillation stays in the residual: all of it at 2.5, 5, 7.5 and 10 Hz
/// (the gain's zeros), at least 77% from 2 Hz up (at most 122%, at 3.6 Hz),
/// under 20% below 1 Hz; a constant and a linear drift are reproduced
/// exactly, and its memory is finite: a reach that ended `h` samples before
/// the window does not count at all. Where the average reaches past the
/// trial, the path is continued: before the start by the start position
/// (the trial starts at rest), after the end by the least-squares line
/// through the last `2h + 1` samples (a drift or a rest goes on; no
/// oscillation is invented). The average's sum slides along the window
/// (O(window + average) per trial); sums in a fixed order, no allocation.
pub fn endpoint_vibration(hand: &[Vector2<f64>], dt: f64) -> f64 {
    let n = hand.len();
    if n == 0 {
        return 0.0;
    }
    let m = vibration_window_samples(dt).min(n);
    let h = vibration_half_width(dt);
    // Positions relative to the start (a still hand is exactly 0).
    let origin = hand[0];
    // The least-squares line `centre + slope (j - j_mean)` through the last
    // `fit` samples, `j` counted from the first of them.
    let fit = (2 * h + 1).min(n);
    let first_fit = n - fit;
    let j_mean = (fit - 1) as f64 / 2.0;
    let centre = hand[first_fit..]
        .iter()
        .fold(Vector2::zeros(), |s, x| s + (x - origin))
        / fit as f64;
    let (mut sxx, mut sxy) = (0.0, Vector2::zeros());
    for (j, x) in hand[first_fit..].iter().enumerate() {
        let d = j as f64 - j_mean;
        sxx += d * d;
        sxy += (x - origin - centre) * d;
    }
    let slope = if sxx > 0.0 {
        sxy / sxx
    } else {
        Vector2::zeros()
    };
    let at = |i: isize| -> Vector2<f64> {
        if i < 0 {
            Vector2::zeros()
        } else if (i as usize) < n {
            hand[i as usize] - origin
        } else {
            centre + slope * ((i as usize - first_fit) as f64 - j_mean)
        }
    };
    // The average's sum over `[i - h, i + h]`, slid along the window.
    let h = h as isize;
    let first = (n - m) as isize;
    let mut window = Vector2::zeros();
    for k in (first - h)..=(first + h) {
        window += at(k);
    }
    let width = (2 * h + 1) as f64;
    let mut sum = 0.0;
    for i in first..n as isize {
        if i > first {
            window += at(i + h) - at(i - h - 1);
        }
        sum += (at(i) - window / width).norm_squared();
    }
    (sum / m as f64).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;

    const DT: f64 = 0.01;
    /// Samples of a 1.5 s trial at 10 ms, both ends included.
    const N: usize = 151;

    /// The minimum-jerk position fraction at `tau` in [0, 1] (clamped).
    fn min_jerk(tau: f64) -> f64 {
        let t = tau.clamp(0.0, 1.0);
        t * t * t * (10.0 - 15.0 * t + 6.0 * t * t)
    }

    /// A 25 cm minimum-jerk reach along x from `onset` lasting `duration`.
    fn reach(onset: f64, duration: f64) -> Vec<Vector2<f64>> {
        (0..N)
            .map(|i| Vector2::new(0.25 * min_jerk((i as f64 * DT - onset) / duration), 0.30))
            .collect()
    }

    fn vibration(path: &[Vector2<f64>]) -> f64 {
        endpoint_vibration(path, DT)
    }

    /// A hand at rest at `centre` plus `amplitude sin(2π hz t + phase)`
    /// along the direction `(1, 1)/√2`.
    fn sinusoid(centre: Vector2<f64>, amplitude: f64, hz: f64, phase: f64) -> Vec<Vector2<f64>> {
        let direction = Vector2::new(1.0, 1.0).normalize();
        (0..N)
            .map(|i| {
                let t = i as f64 * DT;
                centre + direction * amplitude * (2.0 * std::f64::consts::PI * hz * t + phase).sin()
            })
            .collect()
    }

    #[test]
    fn a_sampled_minimum_jerk_reach_has_peak_to_mean_1_875() {
        // 0.5 s, 0.6 s and 0.73 s reaches inside a 1.5 s trial at rest
        // before and after; the speed is the analytic one, sampled.
        for (onset, duration) in [(0.2, 0.5), (0.1, 0.6), (0.3, 0.73)] {
            let speed: Vec<f64> = (0..N)
                .map(|i| {
                    let tau = (i as f64 * DT - onset) / duration;
                    if (0.0..=1.0).contains(&tau) {
                        0.25 / duration * 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau)
                    } else {
                        0.0
                    }
                })
                .collect();
            let r = peak_to_mean_speed(&speed, None).unwrap();
            assert!((r - 1.875).abs() < 1e-2, "{onset} {duration}: {r}");
            assert!((peak_speed(&speed) - 1.875 * 0.25 / duration).abs() < 0.01);
        }
    }

    #[test]
    fn peak_to_mean_is_one_at_constant_speed_and_none_for_a_still_hand() {
        assert!((peak_to_mean_speed(&[0.2; 50], None).unwrap() - 1.0).abs() < 1e-12);
        assert_eq!(peak_to_mean_speed(&[0.0; 50], None), None);
        assert_eq!(peak_to_mean_speed(&[0.0, 0.0009, 0.0], None), None);
        assert_eq!(peak_to_mean_speed(&[], None), None);
        // A triangle 0, 1, 2, 1, 0: mean 1, peak 2.
        assert_eq!(
            peak_to_mean_speed(&[0.0, 0.0, 1.0, 2.0, 1.0, 0.0, 0.0], None),
            Some(2.0)
        );
        // A slow creep below 5% of the peak after the reach, the speed
        // rising again, is not part of the movement.
        let v = [0.0, 1.0, 2.0, 1.0, 0.0, 0.05, 0.05, 0.05];
        assert_eq!(peak_to_mean_speed(&v, None), Some(2.0));
    }

    #[test]
    fn vibration_in_the_goal_after_the_arrival_is_not_part_of_the_movement() {
        // A triangle reach 0, 1, 2, 1, 0 entering the goal at the sample
        // of speed 1 on the way down, then oscillating at 0.5 in the goal.
        let mut v = vec![0.0, 1.0, 2.0, 1.0, 0.0];
        v.extend([0.5, 0.0].repeat(20));
        assert_eq!(peak_to_mean_speed(&v, Some(3)), Some(2.0));
        // Without the entry the oscillation counts: a lower mean, a larger
        // ratio.
        assert!(peak_to_mean_speed(&v, None).unwrap() > 4.0);
        // A minimum-jerk reach entering a goal before it stops still gives
        // 1.875: the deceleration it enters the goal in is kept.
        let speed: Vec<f64> = (0..N)
            .map(|i| {
                let tau = (i as f64 * DT - 0.2) / 0.6;
                if (0.0..=1.0).contains(&tau) {
                    30.0 * tau * tau * (1.0 - tau) * (1.0 - tau)
                } else {
                    0.0
                }
            })
            .collect();
        let entry = (0.2 + 0.8 * 0.6) / DT;
        let r = peak_to_mean_speed(&speed, Some(entry as usize)).unwrap();
        assert!((r - 1.875).abs() < 1e-2, "{r}");
    }

    #[test]
    fn cocontraction_sums_the_smaller_tension_of_each_pair() {
        let t = Tension::from([10.0, 4.0, 3.0, 7.0, 0.0, 5.0]);
        assert_eq!(cocontraction(&t), 7.0);
        assert_eq!(cocontraction(&Tension::repeat(100.0)), 300.0);
    }

    #[test]
    fn a_still_hand_does_not_vibrate() {
        let still = vec![Vector2::new(0.1, 0.3); N];
        assert_eq!(vibration(&still), 0.0);
        assert_eq!(vibration(&still[..1]), 0.0);
        assert_eq!(vibration(&[]), 0.0);
    }

    #[test]
    fn a_5_hz_oscillation_of_amplitude_a_gives_a_over_root_2_wherever_it_is() {
        let a = 0.01;
        let expected = a / std::f64::consts::SQRT_2;
        let goal = Vector2::new(0.25, 0.30);
        for phase in [0.0, 1.0, 2.0, 3.0] {
            let at_goal = vibration(&sinusoid(goal, a, 5.0, phase));
            // Within 5% (the end of the trial, where the average is taken
            // over the fitted line, costs up to 3.5%).
            assert!(
                (at_goal / expected - 1.0).abs() < 0.05,
                "{phase}: {at_goal} vs {expected}"
            );
            // Short of the goal: the same oscillation, the same number.
            let short = vibration(&sinusoid(Vector2::new(0.18, 0.33), a, 5.0, phase));
            assert!((short - at_goal).abs() < 1e-9 * a, "{short} vs {at_goal}");
        }
        // 10 Hz is counted in full, 2 Hz mostly, a slow 0.5 Hz sway hardly.
        for (hz, low, high) in [(10.0, 0.95, 1.05), (2.0, 0.6, 1.0), (0.5, 0.0, 0.1)] {
            let v = vibration(&sinusoid(goal, a, hz, 0.0)) / expected;
            assert!((low..=high).contains(&v), "{hz} Hz: {v}");
        }
    }

    #[test]
    fn a_reach_that_ends_at_rest_before_the_window_does_not_vibrate() {
        // 25 cm in 0.6 s, at rest from 0.7 s; the window is the last 0.5 s.
        assert!(vibration(&reach(0.1, 0.6)) < 1e-12);
        // Ending 0.1 s before the window (within the average's reach):
        // under 0.1 mm.
        let v = vibration(&reach(0.3, 0.6));
        assert!(v < 1e-4, "{v} m");
    }

    #[test]
    fn a_slow_drift_is_not_vibration() {
        // 2 cm/s in a straight line over the whole trial.
        let drift: Vec<Vector2<f64>> = (0..N)
            .map(|i| Vector2::new(0.2 + 0.02 * i as f64 * DT, 0.3 - 0.01 * i as f64 * DT))
            .collect();
        let v = vibration(&drift);
        assert!(v < 1e-9, "{v} m");
        // An exponential approach, 5 cm with a 0.3 s time constant: under
        // 0.1 mm.
        let approach: Vec<Vector2<f64>> = (0..N)
            .map(|i| Vector2::new(0.05 * (1.0 - (-(i as f64 * DT) / 0.3).exp()), 0.3))
            .collect();
        let v = vibration(&approach);
        assert!(v < 1e-4, "{v} m");
    }

    #[test]
    fn a_trial_shorter_than_the_window_uses_what_there_is() {
        let a = 0.01;
        let short = &sinusoid(Vector2::new(0.25, 0.30), a, 5.0, 0.0)[..31];
        let v = vibration(short);
        assert!(
            v.is_finite() && v > 0.5 * a / std::f64::consts::SQRT_2 && v < a,
            "{v}"
        );
    }

    /// Hand-made paths for the default task (start (0, 0.30), goal
    /// (0.25, 0.30)): a bulge up (y > 0.30, to the left of the rightward
    /// reach) is positive, a bulge down negative, taken where the speed
    /// peaks, not where the bulge does.
    #[test]
    fn the_lateral_error_is_signed_left_of_the_reach_at_peak_speed() {
        let (start, goal) = (Vector2::new(0.0, 0.30), Vector2::new(0.25, 0.30));
        let path = |offsets: &[f64]| -> Vec<Vector2<f64>> {
            offsets
                .iter()
                .enumerate()
                .map(|(k, dy)| Vector2::new(0.05 * k as f64, 0.30 + dy))
                .collect()
        };
        let speed = [0.0, 0.2, 0.5, 0.3, 0.1, 0.0];
        let up = path(&[0.0, 0.01, 0.02, 0.03, 0.01, 0.0]);
        assert!((lateral_error(&start, &goal, &up, &speed) - 0.02).abs() < 1e-12);
        let down = path(&[0.0, -0.01, -0.015, -0.03, -0.01, 0.0]);
        assert!((lateral_error(&start, &goal, &down, &speed) + 0.015).abs() < 1e-12);
        // The same path walked the other way (goal to start): the sides swap.
        assert!((lateral_error(&goal, &start, &up, &speed) + 0.02).abs() < 1e-12);
        // A reach straight up (start (0.1, 0.2) to (0.1, 0.4)): left is -x.
        let (s2, g2) = (Vector2::new(0.1, 0.2), Vector2::new(0.1, 0.4));
        let left = [s2, Vector2::new(0.07, 0.3), g2];
        let e = lateral_error(&s2, &g2, &left, &[0.0, 1.0, 0.0]);
        assert!((e - 0.03).abs() < 1e-12, "{e}");
        // On the line, at rest, or with no samples: 0.
        let line = path(&[0.0; 6]);
        assert_eq!(lateral_error(&start, &goal, &line, &speed), 0.0);
        assert_eq!(lateral_error(&start, &goal, &up, &[0.0; 6]), 0.0);
        assert_eq!(lateral_error(&start, &goal, &[], &[]), 0.0);
    }
}

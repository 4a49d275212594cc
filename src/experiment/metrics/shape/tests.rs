//! Tests of the shape metrics.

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

/// The count of peaks as it was written before [`SpeedPeaks`] gave their
/// indices (the reference the iterator must agree with).
fn speed_peaks_reference(speed: &[f64]) -> u32 {
    let top = speed.iter().copied().fold(0.0, f64::max);
    let h = (0.1 * top).max(0.01);
    let mut peaks = 0;
    let mut valley = f64::INFINITY;
    let mut candidate: Option<f64> = None;
    for &v in speed {
        match candidate {
            None if v < valley => valley = v,
            None if v - valley >= h => candidate = Some(v),
            None => {}
            Some(c) if v > c => candidate = Some(v),
            Some(c) if c - v >= h => {
                peaks += 1;
                candidate = None;
                valley = v;
            }
            Some(_) => {}
        }
    }
    peaks + u32::from(candidate.is_some())
}

#[test]
fn speed_peaks_are_indexed_at_their_first_top_sample() {
    // Two peaks (at 2, the first of the two 0.5s, and at 6) and a ripple
    // of less than 10% of the top that is no peak.
    let v = [0.0, 0.3, 0.5, 0.5, 0.1, 0.2, 0.4, 0.38, 0.39, 0.0];
    assert_eq!(SpeedPeaks::new(&v).collect::<Vec<_>>(), [2, 6]);
    assert_eq!(speed_peaks(&v), 2);
    // A rise with no fall after it is a peak at the end of the trial.
    assert_eq!(SpeedPeaks::new(&[0.0, 0.1, 0.2]).collect::<Vec<_>>(), [2]);
    // Below 1 cm/s nothing is a peak.
    assert_eq!(SpeedPeaks::new(&[0.0, 0.009, 0.0]).next(), None);
    assert_eq!(SpeedPeaks::new(&[]).next(), None);
}

#[test]
fn speed_peaks_count_as_the_reference_does() {
    // Pseudo-random profiles (a fixed LCG): bumps, ripples and plateaus.
    let mut state = 12_345u64;
    let mut next = || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    for _ in 0..500 {
        let n = (next() * 60.0) as usize;
        let scale = [0.005, 0.05, 1.0][(next() * 3.0) as usize];
        let speed: Vec<f64> = (0..n)
            .map(|_| (next() * 4.0).floor() / 4.0 * scale)
            .collect();
        assert_eq!(
            speed_peaks(&speed),
            speed_peaks_reference(&speed),
            "{speed:?}"
        );
    }
}

/// Samples of a 3 s trial at 10 ms (the oscillation tests'), both ends
/// included.
const LONG: usize = 301;
/// The sample of the speed peak of the oscillation tests' trials; their
/// window starts 100 ms (10 samples) later.
const PEAK: usize = 20;

/// A trial of [`LONG`] samples whose speed peaks at sample [`PEAK`] (a
/// triangle) and whose hand, from the window's start, follows `offset(t)`
/// (m, along `(1, 1)/√2` from `centre`, `t` from the window's start).
fn oscillating(offset: impl Fn(f64) -> f64) -> (Vec<Vector2<f64>>, Vec<f64>) {
    let centre = Vector2::new(0.25, 0.30);
    let direction = Vector2::new(1.0, 1.0).normalize();
    let first = PEAK + 10;
    let hand = (0..LONG)
        .map(|k| {
            let t = k.saturating_sub(first) as f64 * DT;
            centre + direction * offset(t)
        })
        .collect();
    let speed = (0..LONG)
        .map(|k| (1.0 - (k as f64 - PEAK as f64).abs() / 10.0).max(0.0))
        .collect();
    (hand, speed)
}

fn measure(hand: &[Vector2<f64>], speed: &[f64]) -> Oscillation {
    oscillation(hand, speed, DT, &mut Vec::new())
}

/// An oscillation that ends at an extreme, `A cos(2π f (T_end - t))`: the
/// distance from the final point `A (1 - cos)` has the oscillation's own
/// frequency; its RMS is `A sqrt(3/2 - 2 sinc_1 + sinc_2 / 4)` over the
/// window (`sinc_1 = sin(ωT)/(ωT)`, `sinc_2 = sin(2ωT)/(ωT)`).
#[test]
fn an_oscillation_ending_at_an_extreme_shows_at_its_own_frequency() {
    let a = 0.01;
    let m = LONG - PEAK - 10;
    let span = (m - 1) as f64 * DT;
    for hz in [0.8, 6.0] {
        let omega = 2.0 * std::f64::consts::PI * hz;
        let (hand, speed) = oscillating(|t| a * (omega * (span - t)).cos());
        let o = measure(&hand, &speed);
        assert!((o.hz - hz).abs() < 0.1, "{hz} Hz: {}", o.hz);
        let w = omega * m as f64 * DT;
        let analytic = a * (1.5 - 2.0 * w.sin() / w + (2.0 * w).sin() / (4.0 * w)).sqrt();
        assert!(
            (o.rms / analytic - 1.0).abs() < 0.01,
            "{hz} Hz: {o:?} vs {analytic}"
        );
    }
}

/// A damped oscillation about the final point, `A e^{-t/τ} sin(2π f t)`
/// ending at a zero crossing: the unsigned distance `|x|` has two bumps a
/// cycle, so `oscillation_hz` is twice the frequency while the decay is
/// slow; the RMS is the analytic `sqrt(mean A² e^{-2t/τ} sin²(ωt))`. A
/// fast decay puts the largest power at the window's lowest frequency.
#[test]
fn a_damped_oscillation_about_the_final_point_shows_at_twice_its_frequency() {
    let a = 0.01;
    // 250 samples after the window's start: 2 cycles of 0.8 Hz, 15 of 6.
    let trial = PEAK + 10 + 251;
    let span = 250.0 * DT;
    for (hz, tau, expected) in [(0.8, 3.0, 1.6), (0.8, 2.0, 1.6), (6.0, 3.0, 12.0)] {
        let omega = 2.0 * std::f64::consts::PI * hz;
        let (hand, speed) = oscillating(|t| a * (-t / tau).exp() * (omega * t).sin());
        let o = measure(&hand[..trial], &speed[..trial]);
        assert!((o.hz - expected).abs() < 0.1, "{hz} Hz, τ {tau}: {}", o.hz);
        let (p, q) = (2.0 / tau, 2.0 * omega);
        let integral = |t: f64| {
            let e = (-p * t).exp();
            -e / (2.0 * p) - 0.5 * e * (q * (q * t).sin() - p * (q * t).cos()) / (p * p + q * q)
        };
        let analytic = a * ((integral(span) - integral(0.0)) / span).sqrt();
        assert!(
            (o.rms / analytic - 1.0).abs() < 0.01,
            "{hz} Hz: {o:?} vs {analytic}"
        );
    }
    let (hand, speed) = oscillating(|t| a * (-t / 0.3).exp() * (5.0 * t).sin());
    let o = measure(&hand[..trial], &speed[..trial]);
    assert!((o.hz - 1.0 / (251.0 * DT)).abs() < 1e-9, "{}", o.hz);
}

#[test]
fn a_still_hand_or_an_empty_window_does_not_oscillate() {
    let still = vec![Vector2::new(0.1, 0.3); LONG];
    // No speed peak: no window.
    assert_eq!(measure(&still, &[0.0; LONG]), Oscillation::default());
    // A peak, then the hand still: distance 0, a flat signal.
    let (hand, speed) = oscillating(|_| 0.0);
    assert_eq!(measure(&hand, &speed), Oscillation::default());
    // A trial that ends within 100 ms of its first peak.
    let (hand, speed) = oscillating(|t| 0.01 * t);
    let o = measure(&hand[..PEAK + 10], &speed[..PEAK + 10]);
    assert_eq!(o, Oscillation::default());
    assert_eq!(measure(&[], &[]), Oscillation::default());
    // One sample in the window: its distance is 0.
    let o = measure(&hand[..PEAK + 11], &speed[..PEAK + 11]);
    assert_eq!(o, Oscillation::default());
}

/// Goertzel's recurrence gives the periodogram's sum itself.
#[test]
fn the_periodogram_is_the_direct_sum() {
    let signal: Vec<f64> = (0..137)
        .map(|k| (0.3 * k as f64).sin() + 0.01 * k as f64)
        .collect();
    let mean = signal.iter().sum::<f64>() / signal.len() as f64;
    for cycles in [0.003, 0.05, 0.25, 0.4999] {
        let w = -2.0 * std::f64::consts::PI * cycles;
        let (re, im) = signal
            .iter()
            .enumerate()
            .fold((0.0, 0.0), |(re, im), (k, v)| {
                let phase = w * k as f64;
                (re + (v - mean) * phase.cos(), im + (v - mean) * phase.sin())
            });
        let direct = re * re + im * im;
        let goertzel = periodogram(&signal, mean, cycles);
        assert!(
            (goertzel - direct).abs() <= 1e-9 * direct.max(1.0),
            "{cycles}: {goertzel} vs {direct}"
        );
    }
}

/// The dominant frequency is the arg max of [`periodogram`] over the grid,
/// frequency by frequency (the side-by-side evaluation changes no value).
#[test]
fn the_dominant_frequency_is_the_arg_max_of_the_periodogram() {
    for (n, hz) in [(137, 3.3), (271, 0.8), (30, 12.0), (2, 1.0), (9, 40.0)] {
        let signal: Vec<f64> = (0..n)
            .map(|k| {
                (2.0 * std::f64::consts::PI * hz * k as f64 * DT)
                    .sin()
                    .abs()
            })
            .collect();
        let mean = signal.iter().sum::<f64>() / n as f64;
        let lowest = 1.0 / (n as f64 * DT);
        let (mut best, mut power) = (0.0, 0.0);
        for j in 0u32.. {
            let f = lowest + f64::from(j) * OSCILLATION_HZ_STEP;
            if f > 0.5 / DT {
                break;
            }
            let p = periodogram(&signal, mean, f * DT);
            if p > power {
                (best, power) = (f, p);
            }
        }
        assert_eq!(
            dominant_frequency(&signal, DT).to_bits(),
            best.to_bits(),
            "{n} {hz}"
        );
    }
}

#[test]
fn the_movement_time_runs_from_onset_to_the_first_goal_entry() {
    // Still for 10 samples, then speeds 1..=10 and down again: the peak is
    // 10, so the onset (5% of it, 0.5) is sample 10 (speed 1).
    let mut speed = vec![0.0; 10];
    speed.extend((1..=10).map(f64::from));
    speed.extend((0..10).rev().map(f64::from));
    let dt = 0.01;
    // The goal entered at sample 25: 15 samples after the onset.
    let t = movement_time(&speed, Some(25), dt).unwrap();
    assert!((t - 0.15).abs() < 1e-12, "{t}");
    // Never entered: none.
    assert_eq!(movement_time(&speed, None, dt), None);
    // Entered before the hand reached 5% of its later peak: 0, not negative.
    assert_eq!(movement_time(&speed, Some(5), dt), Some(0.0));
    // An onset at the very entry sample: 0.
    assert_eq!(movement_time(&speed, Some(10), dt), Some(0.0));
    // A threshold of 5% exactly counts as moving (0.5 of a peak of 10).
    let mut half = speed.clone();
    half[10] = 0.5;
    let t = movement_time(&half, Some(25), dt).unwrap();
    assert!((t - 0.15).abs() < 1e-12, "{t}");
    half[10] = 0.49;
    let t = movement_time(&half, Some(25), dt).unwrap();
    assert!((t - 0.14).abs() < 1e-12, "{t}");
}

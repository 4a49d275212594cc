//! The fit against its definitions: sample by sample, and one candidate
//! at a time (the implementation before the lanes), byte for byte.

// The moments are indexed by their power (`for q in 0..4`).
#![allow(clippy::needless_range_loop)]

use super::candidates::Profile;
use super::*;

/// The definition, summed sample by sample (the implementation before
/// the closed form): the reference of [`min_jerk_fit`].
fn min_jerk_fit_direct(speed: &[f64], dt: f64) -> Option<f64> {
    let shape = |t: f64, onset: f64, duration: f64| {
        let tau = (t - onset) / duration;
        if (0.0..=1.0).contains(&tau) {
            30.0 * tau * tau * (1.0 - tau) * (1.0 - tau)
        } else {
            0.0
        }
    };
    let n = speed.len();
    if n < 4 {
        return None;
    }
    let length = (n - 1) as f64 * dt;
    let mean = speed.iter().sum::<f64>() / n as f64;
    let var: f64 = speed.iter().map(|v| (v - mean) * (v - mean)).sum();
    if var <= 1e-12 {
        return None;
    }
    let mut best: Option<f64> = None;
    let mut onset = 0.0;
    while onset <= 0.5 + 1e-9 && onset < length {
        let mut duration = 0.2;
        while onset + duration <= length + 1e-9 {
            let first = (onset / dt).ceil() as usize;
            let last = (((onset + duration) / dt).floor() as usize).min(n - 1);
            let (mut sm, mut smm, mut svm) = (0.0, 0.0, 0.0);
            for (k, v) in speed.iter().enumerate().take(last + 1).skip(first) {
                let m = shape(k as f64 * dt, onset, duration);
                sm += m;
                smm += m * m;
                svm += v * m;
            }
            let cov = svm - sm * mean;
            let m_var = smm - sm * sm / n as f64;
            if m_var > 1e-12 {
                let r = cov / (var * m_var).sqrt();
                best = Some(best.map_or(r, |b: f64| b.max(r)));
            }
            duration += 0.05;
        }
        onset += 0.05;
    }
    best
}

/// The candidates one at a time (the implementation before the lanes):
/// [`min_jerk_fit`] must give its bytes.
fn min_jerk_fit_scalar(speed: &[f64], dt: f64) -> Option<f64> {
    let Profile { mean, var, .. } = Profile::of(speed, dt)?;
    let n = speed.len();
    let length = (n - 1) as f64 * dt;
    // The power sums of the window of each duration, kept from one onset to
    // the next (the windows of a duration have the same length but for
    // rounding; checked).
    const KEPT: usize = 64;
    let mut kept = [(usize::MAX, [0.0; 9]); KEPT];
    let mut best: Option<f64> = None;
    let mut onset = 0.0;
    while onset <= 0.5 + 1e-9 && onset < length {
        // The shape is zero outside [onset, onset + duration]: sum there.
        let first = (onset / dt).ceil() as usize;
        // `moments[q] = Σ_{u < next_u} v_{first+u} u^q`, grown with the duration.
        let mut moments = [0.0; 5];
        let mut next_u = 0;
        let mut u = 0.0;
        let mut duration = 0.2;
        let mut index = 0;
        while onset + duration <= length + 1e-9 {
            let last = (((onset + duration) / dt).floor() as usize).min(n - 1);
            if last >= first {
                let window = last - first;
                while next_u <= window {
                    let v = speed[first + next_u];
                    let u2 = u * u;
                    let powers = [u, u2, u2 * u, u2 * u2];
                    moments[0] += v;
                    for q in 0..4 {
                        moments[q + 1] += v * powers[q];
                    }
                    next_u += 1;
                    u += 1.0;
                }
                let sums = match kept.get_mut(index) {
                    Some(slot) => {
                        move_power_sums(slot, window);
                        slot.1
                    }
                    None => power_sums(window),
                };
                // τ = a u + b on the window's samples.
                let a = dt / duration;
                let b = (first as f64 * dt - onset) / duration;
                let shape = min_jerk_polynomial_scalar(a, b);
                let squared = square_scalar(&shape);
                let sm: f64 = (0..5).map(|q| shape[q] * sums[q]).sum();
                let svm: f64 = (0..5).map(|q| shape[q] * moments[q]).sum();
                let smm: f64 = (0..9).map(|s| squared[s] * sums[s]).sum();
                let cov = svm - sm * mean;
                let m_var = smm - sm * sm / n as f64;
                // A window whose correlation is below the best so far by
                // far more than its rounding (a relative 1e-9) cannot
                // change the maximum: its square root and division are
                // skipped (the result is the same to the bit).
                let beaten = best.is_some_and(|b| {
                    b > 0.0 && (cov <= 0.0 || cov * cov < b * b * (var * m_var) * (1.0 - 1e-9))
                });
                if m_var > 1e-12 && !beaten {
                    let r = cov / (var * m_var).sqrt();
                    best = Some(best.map_or(r, |b: f64| b.max(r)));
                }
            }
            duration += 0.05;
            index += 1;
        }
        onset += 0.05;
    }
    best
}

/// Coefficients in `u` of `30 τ² (1-τ)²` with `τ = a u + b`.
fn min_jerk_polynomial_scalar(a: f64, b: f64) -> [f64; 5] {
    // τ (1-τ) = b(1-b) + a(1-2b) u - a² u²
    let p = [b * (1.0 - b), a * (1.0 - 2.0 * b), -a * a];
    let sq = [
        p[0] * p[0],
        2.0 * p[0] * p[1],
        p[1] * p[1] + 2.0 * p[0] * p[2],
        2.0 * p[1] * p[2],
        p[2] * p[2],
    ];
    sq.map(|c| 30.0 * c)
}

/// Coefficients of the square of a polynomial of degree 4.
fn square_scalar(c: &[f64; 5]) -> [f64; 9] {
    let t = c.map(|x| 2.0 * x);
    [
        c[0] * c[0],
        t[0] * c[1],
        t[0] * c[2] + c[1] * c[1],
        t[0] * c[3] + t[1] * c[2],
        t[0] * c[4] + t[1] * c[3] + c[2] * c[2],
        t[1] * c[4] + t[2] * c[3],
        t[2] * c[4] + c[3] * c[3],
        t[3] * c[4],
        c[4] * c[4],
    ]
}

/// A pseudo-random profile: a bump plus wiggles, `n` samples.
fn profile(n: usize, seed: u64) -> Vec<f64> {
    let mut x = seed
        .wrapping_mul(6364136223846793005)
        .wrapping_add(1442695040888963407);
    let mut next = move || {
        x = x
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (x >> 11) as f64 / (1u64 << 53) as f64
    };
    let (centre, width, wiggle) = (0.3 + 0.5 * next(), 0.1 + 0.3 * next(), next());
    (0..n)
        .map(|k| {
            let t = k as f64 / n as f64;
            let bump = (-((t - centre) / width).powi(2)).exp();
            (bump + 0.2 * wiggle * (37.0 * t).sin() + 0.05 * next()).max(0.0)
        })
        .collect()
}

#[test]
fn the_lanes_give_the_bytes_of_one_candidate_at_a_time_on_every_path() {
    let paths = [Path::Portable, Path::Avx2];
    // The last two are longer than the kept durations (past 3.35 s).
    let cases = [
        (151, 0.01),
        (120, 0.01),
        (45, 0.01),
        (300, 0.005),
        (200, 0.007),
        (800, 0.005),
        (500, 0.01),
        (90, 0.02),
        (30, 0.05),
    ];
    for (n, dt) in cases {
        for seed in 0..40 {
            let v = profile(n, seed);
            let want = min_jerk_fit_scalar(&v, dt).map(f64::to_bits);
            for path in paths.into_iter().filter(|p| p.available()) {
                let got = min_jerk_fit_on(path, &v, dt).map(f64::to_bits);
                assert_eq!(got, want, "n={n} dt={dt} seed={seed} {path:?}");
            }
        }
    }
    // A sinusoid, whose many near-equal candidates exercise the skip,
    // and profiles with a NaN or an infinite speed.
    let sine: Vec<f64> = (0..151).map(|k| (k as f64 * 0.05).sin().abs()).collect();
    let mut odd = Vec::new();
    for bad in [f64::NAN, f64::INFINITY] {
        for at in [0, 40, 150] {
            let mut v = profile(151, at as u64);
            v[at] = bad;
            odd.push(v);
        }
    }
    for v in std::iter::once(&sine).chain(&odd) {
        let want = min_jerk_fit_scalar(v, 0.01).map(f64::to_bits);
        for path in paths.into_iter().filter(|p| p.available()) {
            assert_eq!(min_jerk_fit_on(path, v, 0.01).map(f64::to_bits), want);
        }
    }
}

#[test]
fn power_sums_match_the_sums() {
    for l in 0..400usize {
        let sums = power_sums(l);
        for (s, &got) in sums.iter().enumerate() {
            let want: f64 = (0..=l).map(|u| (u as f64).powi(s as i32)).sum();
            assert!(
                (got - want).abs() <= 1e-14 * want.abs(),
                "s={s} L={l}: {got} vs {want}"
            );
        }
    }
}

#[test]
fn the_closed_form_agrees_with_the_sample_by_sample_definition() {
    for (n, dt) in [
        (151, 0.01),
        (120, 0.01),
        (60, 0.01),
        (90, 0.02),
        (300, 0.005),
        (200, 0.007),
    ] {
        for seed in 0..20 {
            let v = profile(n, seed);
            let (fast, direct) = (min_jerk_fit(&v, dt), min_jerk_fit_direct(&v, dt));
            let (Some(f), Some(d)) = (fast, direct) else {
                panic!("n={n} dt={dt} seed={seed}: {fast:?} vs {direct:?}");
            };
            assert!(
                (f - d).abs() <= 1e-9,
                "n={n} dt={dt} seed={seed}: {f} vs {d}"
            );
        }
    }
}

#[test]
fn a_minimum_jerk_profile_fits_perfectly() {
    let dt = 0.01;
    let (onset, duration) = (0.1, 0.6);
    let v: Vec<f64> = (0..151)
        .map(|k| {
            let tau = (k as f64 * dt - onset) / duration;
            if (0.0..=1.0).contains(&tau) {
                0.5 * 30.0 * tau * tau * (1.0 - tau) * (1.0 - tau)
            } else {
                0.0
            }
        })
        .collect();
    let r = min_jerk_fit(&v, dt).unwrap();
    assert!((r - 1.0).abs() < 1e-9, "{r}");
}

#[test]
fn a_still_or_short_profile_has_no_fit() {
    assert_eq!(min_jerk_fit(&[0.0; 100], 0.01), None);
    assert_eq!(min_jerk_fit(&[0.0, 1.0, 0.0], 0.01), None);
}

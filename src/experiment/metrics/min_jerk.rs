//! The minimum-jerk fit of a tangential speed profile (MODEL.md section 5):
//! how bell-shaped a reach is, in O(1) per candidate profile.

// A batch's lanes are read back by index (`for k in 0..batch.len`).
#![allow(clippy::needless_range_loop)]

use crate::simd::{self, F64x4, Path, Quad, QUAD};

/// Pearson correlation of `speed` (sampled every `dt` from 0) with the
/// best-fitting minimum-jerk profile `30 τ² (1-τ)²`, `τ = (t - t0)/T` in
/// `[0, 1]` (0 outside), over onsets `t0` 0-0.5 s and durations `T` from
/// 0.2 s to the trial's length, in 50 ms steps. `None` for a still hand.
///
/// Each candidate costs O(1): on its samples `k = first + u`, `u = 0..=L`,
/// the profile is a polynomial of degree 4 in `u`, so its sums against the
/// speeds and against itself come from running sums `Σ v u^q` (one pass
/// over the samples per onset) and the power sums `Σ u^s` (closed form).
/// The candidates of an onset are evaluated four at a time, side by side
/// (one AVX2 register on the AVX2 path), and offered to the maximum in
/// order.
pub fn min_jerk_fit(speed: &[f64], dt: f64) -> Option<f64> {
    min_jerk_fit_on(simd::path(), speed, dt)
}

/// [`min_jerk_fit`] on a given path (which must be available). Every path
/// gives the same bytes: the candidates' lanes do the same IEEE operations
/// in the same order, unfused.
pub fn min_jerk_fit_on(path: Path, speed: &[f64], dt: f64) -> Option<f64> {
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2")]
    unsafe fn avx2(speed: &[f64], dt: f64) -> Option<f64> {
        fit::<simd::Avx>(speed, dt)
    }
    match path {
        #[cfg(target_arch = "x86_64")]
        Path::Avx2 => {
            assert!(Path::Avx2.available(), "this CPU has no AVX2");
            // SAFETY: the CPU has AVX2 (checked just above).
            unsafe { avx2(speed, dt) }
        }
        _ => fit::<F64x4>(speed, dt),
    }
}

/// Up to [`QUAD`] candidates of one onset, waiting to be evaluated, one
/// row each (a row is read back value by value: loading a register's
/// worth of values stored one by one just before would stall the CPU).
struct Batch {
    len: usize,
    duration: F64x4,
    /// Candidate `k`'s window's power sums are `kept[rows[k]].1`.
    rows: [usize; QUAD],
    /// `moments[k][q] = Σ v u^q` over candidate `k`'s window.
    moments: [[f64; 5]; QUAD],
}

/// What every candidate of a profile shares.
struct Profile {
    dt: f64,
    n: f64,
    mean: f64,
    var: f64,
}

impl Profile {
    /// `speed`'s mean and sum of squared deviations; `None` for fewer than
    /// 4 samples or a still hand.
    fn of(speed: &[f64], dt: f64) -> Option<Self> {
        let n = speed.len();
        if n < 4 {
            return None;
        }
        let mean = speed.iter().sum::<f64>() / n as f64;
        let var: f64 = speed.iter().map(|v| (v - mean) * (v - mean)).sum();
        // (A NaN sum goes on, as it always has: its fit is `None` below.)
        if var <= 1e-12 {
            return None;
        }
        Some(Self {
            dt,
            n: n as f64,
            mean,
            var,
        })
    }
}

#[inline(always)]
fn fit<V: Quad>(speed: &[f64], dt: f64) -> Option<f64> {
    let profile = Profile::of(speed, dt)?;
    let n = speed.len();
    let length = (n - 1) as f64 * dt;
    // The power sums of the window of each duration, kept from one onset to
    // the next (the windows of a duration have the same length but for
    // rounding; checked).
    // The rows past `KEPT` hold the power sums of longer durations, one per
    // lane of a batch.
    const KEPT: usize = 64;
    let mut kept = [(usize::MAX, [0.0; 9]); KEPT + QUAD];
    let mut batch = Batch {
        len: 0,
        duration: [1.0; QUAD],
        rows: [0; QUAD],
        moments: [[0.0; 5]; QUAD],
    };
    let mut best: Option<f64> = None;
    let mut onset = 0.0;
    while onset <= 0.5 + 1e-9 && onset < length {
        // The shape is zero outside [onset, onset + duration]: sum there.
        let first = (onset / dt).ceil() as usize;
        // τ = a u + b on a window's samples, b = offset / duration.
        let offset = first as f64 * dt - onset;
        // `moments[q] = Σ_{u < next_u} v_{first+u} u^q`, grown with the duration.
        let mut moments = [0.0; 5];
        let mut next_u = 0;
        let mut duration = 0.2;
        let mut index = 0;
        while onset + duration <= length + 1e-9 {
            // `as usize` floors a non-negative quotient, and saturates
            // (to 0) what `floor` would have made negative.
            let last = (((onset + duration) / dt) as usize).min(n - 1);
            if last >= first {
                let window = last - first;
                if next_u <= window {
                    let samples = &speed[first + next_u..=first + window];
                    for (u, &v) in (next_u..).zip(samples) {
                        let powers = powers(u);
                        moments[0] += v;
                        for q in 0..4 {
                            moments[q + 1] += v * powers[q];
                        }
                    }
                    next_u = window + 1;
                }
                let k = batch.len;
                let row = if index < KEPT {
                    move_power_sums(&mut kept[index], window);
                    index
                } else {
                    kept[KEPT + k] = (window, power_sums(window));
                    KEPT + k
                };
                batch.duration[k] = duration;
                batch.rows[k] = row;
                batch.moments[k] = moments;
                batch.len += 1;
                if batch.len == QUAD {
                    settle::<V>(&mut batch, &kept, offset, &profile, &mut best);
                }
            }
            duration += 0.05;
            index += 1;
        }
        settle::<V>(&mut batch, &kept, offset, &profile, &mut best);
        onset += 0.05;
    }
    best
}

/// `[u, u², u³, u⁴]`, from a table made at compile time by the same
/// operations for the first samples of a window.
#[inline(always)]
fn powers(u: usize) -> [f64; 4] {
    const fn row(u: usize) -> [f64; 4] {
        let u = u as f64;
        let u2 = u * u;
        [u, u2, u2 * u, u2 * u2]
    }
    const ROWS: usize = 512;
    static TABLE: [[f64; 4]; ROWS] = {
        let mut table = [[0.0; 4]; ROWS];
        let mut u = 0;
        while u < ROWS {
            table[u] = row(u);
            u += 1;
        }
        table
    };
    match TABLE.get(u) {
        Some(row) => *row,
        None => row(u),
    }
}

/// Evaluates the batch's candidates side by side, then offers their
/// correlations to `best` in the order they were found; empties the batch.
#[inline(always)]
fn settle<V: Quad>(
    batch: &mut Batch,
    kept: &[(usize, [f64; 9])],
    offset: f64,
    profile: &Profile,
    best: &mut Option<f64>,
) {
    if batch.len == 0 {
        return;
    }
    let duration = V::load(batch.duration);
    let a = V::splat(profile.dt).div(duration);
    let b = V::splat(offset).div(duration);
    let shape = min_jerk_polynomial(a, b);
    let squared = square(&shape);
    // The sums run in index order from -0.0, as `Iterator::sum` does.
    let dot = |c: &[V], x: &dyn Fn(usize) -> V| {
        let mut sum = V::splat(-0.0);
        for (q, c) in c.iter().enumerate() {
            sum = sum.add(c.mul(x(q)));
        }
        sum
    };
    let sums = |s: usize| V::load(std::array::from_fn(|k| kept[batch.rows[k]].1[s]));
    let moments = |q: usize| V::load(std::array::from_fn(|k| batch.moments[k][q]));
    let sm = dot(&shape, &sums);
    let svm = dot(&shape, &moments);
    let smm = dot(&squared, &sums);
    let cov = svm.sub(sm.mul(V::splat(profile.mean))).store();
    let m_var = smm.sub(sm.mul(sm).div(V::splat(profile.n))).store();
    let var = profile.var;
    for k in 0..batch.len {
        let (cov, m_var) = (cov[k], m_var[k]);
        // A candidate whose correlation is below the best so far by far
        // more than its rounding (a relative 1e-9) cannot change the
        // maximum: its square root and division are skipped (the result is
        // the same to the bit).
        let beaten = best.is_some_and(|b| {
            b > 0.0 && (cov <= 0.0 || cov * cov < b * b * (var * m_var) * (1.0 - 1e-9))
        });
        if m_var > 1e-12 && !beaten {
            let r = cov / (var * m_var).sqrt();
            *best = Some(best.map_or(r, |b: f64| b.max(r)));
        }
    }
    batch.len = 0;
}

/// Coefficients in `u` of `30 τ² (1-τ)²` with `τ = a u + b`.
#[inline(always)]
fn min_jerk_polynomial<V: Quad>(a: V, b: V) -> [V; 5] {
    let (one, two, thirty) = (V::splat(1.0), V::splat(2.0), V::splat(30.0));
    // τ (1-τ) = b(1-b) + a(1-2b) u - a² u²
    let p0 = b.mul(one.sub(b));
    let p1 = a.mul(one.sub(two.mul(b)));
    let p2 = a.neg().mul(a);
    [
        p0.mul(p0),
        two.mul(p0).mul(p1),
        p1.mul(p1).add(two.mul(p0).mul(p2)),
        two.mul(p1).mul(p2),
        p2.mul(p2),
    ]
    .map(|c| thirty.mul(c))
}

/// Coefficients of the square of a polynomial of degree 4.
#[inline(always)]
fn square<V: Quad>(c: &[V; 5]) -> [V; 9] {
    let t = c.map(|x| V::splat(2.0).mul(x));
    [
        c[0].mul(c[0]),
        t[0].mul(c[1]),
        t[0].mul(c[2]).add(c[1].mul(c[1])),
        t[0].mul(c[3]).add(t[1].mul(c[2])),
        t[0].mul(c[4]).add(t[1].mul(c[3])).add(c[2].mul(c[2])),
        t[1].mul(c[4]).add(t[2].mul(c[3])),
        t[2].mul(c[4]).add(c[3].mul(c[3])),
        t[3].mul(c[4]),
        c[4].mul(c[4]),
    ]
}

/// Moves `(L, power_sums(L))` to `l`, term by term when `l` is near.
#[inline(always)]
fn move_power_sums(kept: &mut (usize, [f64; 9]), l: usize) {
    if kept.0 == l {
        return;
    }
    if kept.0 == usize::MAX || kept.0.abs_diff(l) > 4 {
        *kept = (l, power_sums(l));
        return;
    }
    let powers = |u: usize| {
        let x = u as f64;
        let mut p = [1.0; 9];
        for s in 1..9 {
            p[s] = p[s - 1] * x;
        }
        p
    };
    while kept.0 < l {
        kept.0 += 1;
        for (sum, p) in kept.1.iter_mut().zip(powers(kept.0)) {
            *sum += p;
        }
    }
    while kept.0 > l {
        for (sum, p) in kept.1.iter_mut().zip(powers(kept.0)) {
            *sum -= p;
        }
        kept.0 -= 1;
    }
}

/// `Σ_{u=0}^{L} u^s` for `s = 0..=8` (`0^0 = 1`), by Faulhaber's formulas.
fn power_sums(l: usize) -> [f64; 9] {
    let x = l as f64;
    let mut p = [1.0; 10];
    for i in 1..10 {
        p[i] = p[i - 1] * x;
    }
    [
        x + 1.0,
        (p[2] + p[1]) / 2.0,
        (2.0 * p[3] + 3.0 * p[2] + p[1]) / 6.0,
        (p[4] + 2.0 * p[3] + p[2]) / 4.0,
        (6.0 * p[5] + 15.0 * p[4] + 10.0 * p[3] - p[1]) / 30.0,
        (2.0 * p[6] + 6.0 * p[5] + 5.0 * p[4] - p[2]) / 12.0,
        (6.0 * p[7] + 21.0 * p[6] + 21.0 * p[5] - 7.0 * p[3] + p[1]) / 42.0,
        (3.0 * p[8] + 12.0 * p[7] + 14.0 * p[6] - 7.0 * p[4] + 2.0 * p[2]) / 24.0,
        (10.0 * p[9] + 45.0 * p[8] + 60.0 * p[7] - 42.0 * p[5] + 20.0 * p[3] - 3.0 * p[1]) / 90.0,
    ]
}

#[cfg(test)]
mod tests {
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
}

//! The minimum-jerk fit of a tangential speed profile (docs/MODEL.md section 5):
//! how bell-shaped a reach is, in O(1) per candidate profile.

// The moments are indexed by their power (`for q in 0..4`).
#![allow(clippy::needless_range_loop)]

mod candidates;
mod power_sums;

use crate::simd::{self, F64x4, Path, Quad, QUAD};
use candidates::{settle, Batch, Profile};
use power_sums::{move_power_sums, power_sums, powers};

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

#[cfg(test)]
mod tests;

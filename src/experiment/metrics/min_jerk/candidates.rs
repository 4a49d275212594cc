//! The candidates of one onset, evaluated side by side: the profile's
//! polynomial, its sums against the speeds and itself, the correlation.

// A batch's lanes are read back by index (`for k in 0..batch.len`).
#![allow(clippy::needless_range_loop)]

use crate::simd::{F64x4, Quad, QUAD};

/// Up to [`QUAD`] candidates of one onset, waiting to be evaluated, one
/// row each (a row is read back value by value: loading a register's
/// worth of values stored one by one just before would stall the CPU).
pub(super) struct Batch {
    pub(super) len: usize,
    pub(super) duration: F64x4,
    /// Candidate `k`'s window's power sums are `kept[rows[k]].1`.
    pub(super) rows: [usize; QUAD],
    /// `moments[k][q] = Σ v u^q` over candidate `k`'s window.
    pub(super) moments: [[f64; 5]; QUAD],
}

/// What every candidate of a profile shares.
pub(super) struct Profile {
    pub(super) dt: f64,
    pub(super) n: f64,
    pub(super) mean: f64,
    pub(super) var: f64,
}

impl Profile {
    /// `speed`'s mean and sum of squared deviations; `None` for fewer than
    /// 4 samples or a still hand.
    pub(super) fn of(speed: &[f64], dt: f64) -> Option<Self> {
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

/// Evaluates the batch's candidates side by side, then offers their
/// correlations to `best` in the order they were found; empties the batch.
#[inline(always)]
pub(super) fn settle<V: Quad>(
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

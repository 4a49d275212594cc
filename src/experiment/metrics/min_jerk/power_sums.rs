//! The sums over a window's samples that do not depend on the speeds:
//! powers of the sample index and their sums (closed form, or moved term
//! by term from a window of nearly the same length).

// The power sums are indexed by their exponent (`for s in 1..9`).
#![allow(clippy::needless_range_loop)]

/// `[u, u², u³, u⁴]`, from a table made at compile time by the same
/// operations for the first samples of a window.
#[inline(always)]
pub(super) fn powers(u: usize) -> [f64; 4] {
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

/// Moves `(L, power_sums(L))` to `l`, term by term when `l` is near.
#[inline(always)]
pub(super) fn move_power_sums(kept: &mut (usize, [f64; 9]), l: usize) {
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
pub(super) fn power_sums(l: usize) -> [f64; 9] {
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

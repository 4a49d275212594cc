//! Matrix-vector products over blocks of lanes: one running sum per row,
//! over the even and the odd columns in two chains.

// The kernels spell out their lanes (`for k in 0..LANES`): that loop is the
// lane structure every path shares.
#![allow(clippy::needless_range_loop)]

use super::math::sigmoid_all;
use crate::simd::{Lanes, LANES};

/// `out[i] = Σ_j a[i, j]·x[j]` for the column-major `a` of `blocks` blocks
/// per column (`out.len()` rows of them real). Each row is one lane: its
/// sum runs over the even columns and over the odd columns in order, then
/// adds the two (two chains halve the wait on each addition). With
/// `sigmoid`, the logistic function of each sum (on whole blocks, the
/// padding rows' values computed and dropped: no scalar tail).
#[inline(always)]
pub(super) fn gemv(a: &[Lanes], blocks: usize, x: &[f32], sigmoid: bool, out: &mut [f32]) {
    debug_assert_eq!(a.len(), blocks * x.len());
    debug_assert!(out.len() <= blocks * LANES);
    by_blocks!(blocks, gemv_block(a, blocks, x, sigmoid, out));
}

/// Blocks `b0..b0 + M` of [`gemv`].
#[inline(always)]
pub(super) fn gemv_block<const M: usize>(
    b0: usize,
    a: &[Lanes],
    blocks: usize,
    x: &[f32],
    sigmoid: bool,
    out: &mut [f32],
) {
    let mut even = [[0.0; LANES]; M];
    let mut odd = [[0.0; LANES]; M];
    let pairs = a.chunks_exact(2 * blocks);
    let tail = pairs.remainder();
    if b0 == 0 && blocks == M {
        // Whole columns: slices of constant length, no bounds to check.
        for (two, xs) in a.chunks_exact(2 * M).zip(x.chunks_exact(2)) {
            let c0: &[Lanes; M] = two[..M].try_into().expect("M blocks");
            let c1: &[Lanes; M] = two[M..].try_into().expect("M blocks");
            gemv_pair(&mut even, &mut odd, c0, c1, xs);
        }
    } else {
        for (two, xs) in pairs.zip(x.chunks_exact(2)) {
            let c0: &[Lanes; M] = two[b0..b0 + M].try_into().expect("M blocks");
            let c1: &[Lanes; M] = two[blocks + b0..blocks + b0 + M]
                .try_into()
                .expect("M blocks");
            gemv_pair(&mut even, &mut odd, c0, c1, xs);
        }
    }
    if !tail.is_empty() {
        let c: &[Lanes; M] = tail[b0..b0 + M].try_into().expect("M blocks");
        let xj = x[x.len() - 1];
        for m in 0..M {
            for k in 0..LANES {
                even[m][k] += c[m].0[k] * xj;
            }
        }
    }
    let mut sum = [0.0; LANES * 6];
    for m in 0..M {
        for k in 0..LANES {
            sum[m * LANES + k] = even[m][k] + odd[m][k];
        }
    }
    if sigmoid {
        sigmoid_all(&mut sum[..M * LANES]);
    }
    let r0 = b0 * LANES;
    let real = out.len().saturating_sub(r0).min(M * LANES);
    out[r0..r0 + real].copy_from_slice(&sum[..real]);
}

/// Two [`gemv`]s of whole matrices (`MA` and `MC` blocks a column) with
/// as many columns, each followed by the sigmoid, in one loop over the
/// columns: each row's operations are those of [`gemv_block`].
#[inline(always)]
pub(super) fn gemv2<const MA: usize, const MC: usize>(
    a: &[Lanes],
    xa: &[f32],
    out_a: &mut [f32],
    c: &[Lanes],
    xc: &[f32],
    out_c: &mut [f32],
) {
    debug_assert_eq!(xa.len(), xc.len());
    debug_assert_eq!(a.len(), MA * xa.len());
    debug_assert_eq!(c.len(), MC * xc.len());
    let mut even_a = [[0.0; LANES]; MA];
    let mut odd_a = [[0.0; LANES]; MA];
    let mut even_c = [[0.0; LANES]; MC];
    let mut odd_c = [[0.0; LANES]; MC];
    let pairs = a
        .chunks_exact(2 * MA)
        .zip(c.chunks_exact(2 * MC))
        .zip(xa.chunks_exact(2).zip(xc.chunks_exact(2)));
    for ((ta, tc), (ya, yc)) in pairs {
        for m in 0..MA {
            for k in 0..LANES {
                even_a[m][k] += ta[m].0[k] * ya[0];
                odd_a[m][k] += ta[MA + m].0[k] * ya[1];
            }
        }
        for m in 0..MC {
            for k in 0..LANES {
                even_c[m][k] += tc[m].0[k] * yc[0];
                odd_c[m][k] += tc[MC + m].0[k] * yc[1];
            }
        }
    }
    if xa.len() % 2 == 1 {
        let (ta, ya) = (&a[a.len() - MA..], xa[xa.len() - 1]);
        let (tc, yc) = (&c[c.len() - MC..], xc[xc.len() - 1]);
        for m in 0..MA {
            for k in 0..LANES {
                even_a[m][k] += ta[m].0[k] * ya;
            }
        }
        for m in 0..MC {
            for k in 0..LANES {
                even_c[m][k] += tc[m].0[k] * yc;
            }
        }
    }
    let mut sum = [0.0; LANES * 8];
    for m in 0..MA {
        for k in 0..LANES {
            sum[m * LANES + k] = even_a[m][k] + odd_a[m][k];
        }
    }
    for m in 0..MC {
        for k in 0..LANES {
            sum[(MA + m) * LANES + k] = even_c[m][k] + odd_c[m][k];
        }
    }
    sigmoid_all(&mut sum[..(MA + MC) * LANES]);
    out_a.copy_from_slice(&sum[..out_a.len()]);
    out_c.copy_from_slice(&sum[MA * LANES..MA * LANES + out_c.len()]);
}

/// Two columns of [`gemv_block`]: the even one into `even`, the odd one into `odd`.
#[inline(always)]
fn gemv_pair<const M: usize>(
    even: &mut [[f32; LANES]; M],
    odd: &mut [[f32; LANES]; M],
    c0: &[Lanes; M],
    c1: &[Lanes; M],
    xs: &[f32],
) {
    for m in 0..M {
        for k in 0..LANES {
            even[m][k] += c0[m].0[k] * xs[0];
            odd[m][k] += c1[m].0[k] * xs[1];
        }
    }
}

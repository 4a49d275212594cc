//! Back-propagation: the deltas of both layers of a network at a pass.

// The kernels spell out their lanes (`for k in 0..LANES`): that loop is the
// lane structure every path shares.
#![allow(clippy::needless_range_loop)]

use crate::learn::weights::{Pass, Weights};
use crate::simd::LANES;

/// The deltas of both layers for `Σ_i g_i·out_i` (their padding stays 0):
/// `d_out = g ⊙ out'`, `d_hidden = (W2[:, ..H]ᵀ d_out) ⊙ h(1-h)`, each sum
/// over the outputs in order.
#[inline(always)]
pub(super) fn backprop(w: &Weights, pass: &mut Pass, sigmoid_output: bool, g: &[f64]) {
    let n_out = w.output.nrows();
    let output = pass.output.as_slice();
    for i in 0..n_out {
        let (o, gi) = (output[i], g[i] as f32);
        pass.output_grad[i / LANES].0[i % LANES] = if sigmoid_output {
            gi * (o * (1.0 - o))
        } else {
            gi
        };
    }
    // Each hidden delta sums over the real outputs in order, from +0. (The
    // padding rows' deltas are +0, so their terms would add ±0, which
    // leaves a sum that starts at +0 unchanged: skipping them keeps the
    // bytes.)
    match n_out % LANES {
        0 => hidden_deltas::<0>(w, pass),
        1 => hidden_deltas::<1>(w, pass),
        2 => hidden_deltas::<2>(w, pass),
        3 => hidden_deltas::<3>(w, pass),
        4 => hidden_deltas::<4>(w, pass),
        5 => hidden_deltas::<5>(w, pass),
        6 => hidden_deltas::<6>(w, pass),
        _ => hidden_deltas::<7>(w, pass),
    }
}

/// `d_hidden` of [`backprop`] for `TAIL` real rows in the last output
/// block (0: every block is full).
#[inline(always)]
fn hidden_deltas<const TAIL: usize>(w: &Weights, pass: &mut Pass) {
    let blocks = w.output.blocks_per_column();
    let full = w.output.nrows() / LANES;
    let w_out = w.output.blocks().chunks_exact(blocks);
    let hidden = &pass.hidden.as_slice()[..w.hidden.nrows()];
    let hidden_grad = pass.hidden_grad.iter_mut().flat_map(|b| &mut b.0);
    let (d_full, d_tail) = pass.output_grad.split_at(full);
    for ((dh, col), &h) in hidden_grad.zip(w_out).zip(hidden) {
        let mut s = 0.0;
        for (wb, db) in col.iter().zip(d_full) {
            for k in 0..LANES {
                s += wb.0[k] * db.0[k];
            }
        }
        if TAIL > 0 {
            let (wb, db) = (&col[full].0, &d_tail[0].0);
            for k in 0..TAIL {
                s += wb[k] * db[k];
            }
        }
        *dh = s * (h * (1.0 - h));
    }
}

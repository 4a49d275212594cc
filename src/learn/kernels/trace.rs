//! The TD(λ) trace update and the gradient accumulation: a sweep over
//! each layer's weights after back-propagation.

// The kernels spell out their lanes (`for k in 0..LANES`): that loop is the
// lane structure every path shares.
#![allow(clippy::needless_range_loop)]

use super::backprop::backprop;
use crate::learn::weights::{Pass, Weights};
use crate::simd::{Lanes, LANES};

/// Back-propagation, then `e ← decay·e + ∇_w; w += step·e`, layer by layer.
#[inline(always)]
pub(super) fn trace_update_body(
    w: &mut Weights,
    e: &mut Weights,
    pass: &mut Pass,
    sigmoid_output: bool,
    g: &[f64],
    decay: f64,
    step: f64,
) {
    backprop(w, pass, sigmoid_output, g);
    let (decay, step) = (decay as f32, step as f32);
    sweep(
        w.output.blocks_mut(),
        e.output.blocks_mut(),
        &pass.output_grad,
        pass.hidden.as_slice(),
        decay,
        step,
    );
    sweep(
        w.hidden.blocks_mut(),
        e.hidden.blocks_mut(),
        &pass.hidden_grad,
        pass.input.as_slice(),
        decay,
        step,
    );
}

/// The body of `kernels::accumulate_gradient`.
#[inline(always)]
pub(super) fn accumulate_gradient_body(
    w: &Weights,
    acc: &mut Weights,
    pass: &mut Pass,
    sigmoid_output: bool,
    g: &[f64],
    decay: f64,
) {
    backprop(w, pass, sigmoid_output, g);
    let decay = decay as f32;
    accumulate(
        acc.output.blocks_mut(),
        &pass.output_grad,
        pass.hidden.as_slice(),
        decay,
    );
    accumulate(
        acc.hidden.blocks_mut(),
        &pass.hidden_grad,
        pass.input.as_slice(),
        decay,
    );
}

/// `e ← decay·e + d xᵀ; w += step·e` over column-major matrices of
/// `d.len()` blocks per column (`d`'s padding 0 keeps theirs 0).
#[inline(always)]
pub(super) fn sweep(
    w: &mut [Lanes],
    e: &mut [Lanes],
    d: &[Lanes],
    x: &[f32],
    decay: f32,
    step: f32,
) {
    let blocks = d.len();
    debug_assert_eq!(w.len(), blocks * x.len());
    debug_assert_eq!(e.len(), w.len());
    by_blocks!(blocks, sweep_block(w, e, d, x, decay, step));
}

/// Blocks `b0..b0 + M` of [`sweep`].
#[inline(always)]
fn sweep_block<const M: usize>(
    b0: usize,
    w: &mut [Lanes],
    e: &mut [Lanes],
    d: &[Lanes],
    x: &[f32],
    decay: f32,
    step: f32,
) {
    let blocks = d.len();
    let d: [Lanes; M] = d[b0..b0 + M].try_into().expect("M blocks");
    let columns = w.chunks_exact_mut(blocks).zip(e.chunks_exact_mut(blocks));
    if b0 == 0 && blocks == M {
        // Whole columns: slices of constant length, no bounds to check.
        for ((wc, ec), &xj) in columns.zip(x) {
            sweep_column(
                wc.try_into().expect("M blocks"),
                ec.try_into().expect("M blocks"),
                &d,
                xj,
                decay,
                step,
            );
        }
    } else {
        for ((wc, ec), &xj) in columns.zip(x) {
            sweep_column(
                (&mut wc[b0..b0 + M]).try_into().expect("M blocks"),
                (&mut ec[b0..b0 + M]).try_into().expect("M blocks"),
                &d,
                xj,
                decay,
                step,
            );
        }
    }
}

/// One column's blocks of [`sweep_block`].
#[inline(always)]
fn sweep_column<const M: usize>(
    wc: &mut [Lanes; M],
    ec: &mut [Lanes; M],
    d: &[Lanes; M],
    xj: f32,
    decay: f32,
    step: f32,
) {
    for m in 0..M {
        let (w0, e0) = (wc[m].0, ec[m].0);
        let mut e1 = [0.0; LANES];
        let mut w1 = [0.0; LANES];
        for k in 0..LANES {
            e1[k] = decay * e0[k] + d[m].0[k] * xj;
            w1[k] = w0[k] + step * e1[k];
        }
        ec[m] = Lanes(e1);
        wc[m] = Lanes(w1);
    }
}

/// `acc ← decay·acc + d xᵀ`, as [`sweep`] without the weights.
#[inline(always)]
fn accumulate(acc: &mut [Lanes], d: &[Lanes], x: &[f32], decay: f32) {
    let blocks = d.len();
    debug_assert_eq!(acc.len(), blocks * x.len());
    for (ac, &xj) in acc.chunks_exact_mut(blocks).zip(x) {
        for (a, di) in ac.iter_mut().zip(d) {
            for k in 0..LANES {
                a.0[k] = decay * a.0[k] + di.0[k] * xj;
            }
        }
    }
}

//! The trace update fused with the next forward passes: each new weight
//! multiplied into the passes while it is in a register.

// The kernels spell out their lanes (`for k in 0..LANES`): that loop is the
// lane structure every path shares.
#![allow(clippy::needless_range_loop)]

use super::backprop::backprop;
use super::forward::forward_body;
use super::math::sigmoid_all;
use super::trace::trace_update_body;
use crate::learn::matrix::Matrix;
use crate::learn::weights::{Pass, Weights};
use crate::simd::{Lanes, LANES};

/// The body of `kernels::trace_update_forward`.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
pub(super) fn trace_update_forward_body(
    w: &mut Weights,
    e: &mut Weights,
    pass: &mut Pass,
    sigmoid_output: bool,
    g: &[f64],
    decay: f64,
    step: f64,
    fwd: &mut [&mut Pass],
) {
    match fwd.len() {
        1 => trace_update_forward_n::<1>(w, e, pass, sigmoid_output, g, decay, step, fwd),
        2 => trace_update_forward_n::<2>(w, e, pass, sigmoid_output, g, decay, step, fwd),
        _ => {
            trace_update_body(w, e, pass, sigmoid_output, g, decay, step);
            for p in fwd {
                forward_body(w, sigmoid_output, p);
            }
        }
    }
}

/// [`trace_update_forward_body`] for `F` passes: the deltas from the old
/// weights, then the hidden layer (swept, its new weights times each
/// pass's input), then the output layer on each pass's new hidden values.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn trace_update_forward_n<const F: usize>(
    w: &mut Weights,
    e: &mut Weights,
    pass: &mut Pass,
    sigmoid_output: bool,
    g: &[f64],
    decay: f64,
    step: f64,
    fwd: &mut [&mut Pass],
) {
    backprop(w, pass, sigmoid_output, g);
    let (decay, step) = (decay as f32, step as f32);
    let n_hidden = w.hidden.nrows();
    let mut passes = fwd.iter_mut();
    let mut io: [(&[f32], &mut [f32]); F] = std::array::from_fn(|_| {
        let Pass { input, hidden, .. } = &mut **passes.next().expect("F passes");
        (input.as_slice(), &mut hidden.as_mut_slice()[..n_hidden])
    });
    sweep_forward_layer(
        &mut w.hidden,
        &mut e.hidden,
        &pass.hidden_grad,
        pass.input.as_slice(),
        (decay, step),
        true,
        &mut io,
    );
    let mut passes = fwd.iter_mut();
    let mut io: [(&[f32], &mut [f32]); F] = std::array::from_fn(|_| {
        let Pass { hidden, output, .. } = &mut **passes.next().expect("F passes");
        (hidden.as_slice(), output.as_mut_slice())
    });
    let (d, x) = (&pass.output_grad, pass.hidden.as_slice());
    sweep_forward_layer(
        &mut w.output,
        &mut e.output,
        d,
        x,
        (decay, step),
        sigmoid_output,
        &mut io,
    );
}

/// One layer of [`trace_update_forward_n`]: [`sweep_forward_block`] over
/// its blocks, at most 3 a column at a time (with one or two passes along,
/// one chain's sums and the deltas then stay in the 16 AVX2 registers).
#[inline(always)]
fn sweep_forward_layer<const F: usize>(
    w: &mut Matrix,
    e: &mut Matrix,
    d: &[Lanes],
    x: &[f32],
    (decay, step): (f32, f32),
    sigmoid: bool,
    io: &mut [(&[f32], &mut [f32]); F],
) {
    let blocks = w.blocks_per_column();
    let (w, e) = (w.blocks_mut(), e.blocks_mut());
    by_blocks_of!(
        3,
        blocks,
        sweep_forward_block[F](w, e, d, x, decay, step, sigmoid, io)
    );
}

/// Blocks `b0..b0 + M` of [`sweep`](super::trace::sweep) over a layer, and of the product of
/// its new weights with each pass's input `io[f].0` into `io[f].1` (as in
/// [`gemv_block`](super::gemv::gemv_block): even and odd columns in two chains, the last odd column
/// into the even one, their sum, then the sigmoid when `sigmoid`).
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn sweep_forward_block<const M: usize, const F: usize>(
    b0: usize,
    w: &mut [Lanes],
    e: &mut [Lanes],
    d: &[Lanes],
    x: &[f32],
    decay: f32,
    step: f32,
    sigmoid: bool,
    io: &mut [(&[f32], &mut [f32]); F],
) {
    let blocks = d.len();
    let cols = x.len();
    debug_assert_eq!(w.len(), blocks * cols);
    debug_assert_eq!(e.len(), w.len());
    let d: [Lanes; M] = d[b0..b0 + M].try_into().expect("M blocks");
    let xs: [&[f32]; F] = std::array::from_fn(|f| {
        assert_eq!(io[f].0.len(), cols, "a pass's inputs");
        io[f].0
    });
    let mut even = [[[0.0f32; LANES]; M]; F];
    let mut odd = [[[0.0f32; LANES]; M]; F];
    let c = (&d, decay, step);
    // The even columns, then the odd ones: only one chain's sums are live
    // in each loop, so three blocks of two passes' sums fit the registers
    // (each weight is still swept once).
    let pairs = w
        .chunks_exact_mut(2 * blocks)
        .zip(e.chunks_exact_mut(2 * blocks));
    for (p, (wp, ep)) in pairs.enumerate() {
        let j = 2 * p;
        sweep_forward_column(wp, ep, b0, x[j], c, xs.map(|x| x[j]), &mut even);
    }
    let pairs = w
        .chunks_exact_mut(2 * blocks)
        .zip(e.chunks_exact_mut(2 * blocks));
    for (p, (wp, ep)) in pairs.enumerate() {
        let j = 2 * p + 1;
        let (w1, e1) = (&mut wp[blocks..], &mut ep[blocks..]);
        sweep_forward_column(w1, e1, b0, x[j], c, xs.map(|x| x[j]), &mut odd);
    }
    if cols % 2 == 1 {
        let (j, last) = (cols - 1, (cols - 1) * blocks);
        let y = xs.map(|x| x[j]);
        sweep_forward_column(&mut w[last..], &mut e[last..], b0, x[j], c, y, &mut even);
    }
    let r0 = b0 * LANES;
    for f in 0..F {
        let mut sum = [0.0; LANES * 3];
        for m in 0..M {
            for k in 0..LANES {
                sum[m * LANES + k] = even[f][m][k] + odd[f][m][k];
            }
        }
        if sigmoid {
            sigmoid_all(&mut sum[..M * LANES]);
        }
        let out = &mut *io[f].1;
        let real = out.len().saturating_sub(r0).min(M * LANES);
        out[r0..r0 + real].copy_from_slice(&sum[..real]);
    }
}

/// One column's blocks `b0..b0 + M` of [`sweep_forward_block`]: the sweep
/// with `x_j` and `(d, decay, step)`, then `acc[f] += w_new·y[f]`. The
/// sweep is `trace.rs`'s `sweep_column`, written again so that each new block is
/// multiplied while in a register (calling it and reading the blocks back
/// costs 80 instructions a fig5 step).
#[inline(always)]
fn sweep_forward_column<const M: usize, const F: usize>(
    wc: &mut [Lanes],
    ec: &mut [Lanes],
    b0: usize,
    xj: f32,
    (d, decay, step): (&[Lanes; M], f32, f32),
    y: [f32; F],
    acc: &mut [[[f32; LANES]; M]; F],
) {
    let wc: &mut [Lanes; M] = (&mut wc[b0..b0 + M]).try_into().expect("M blocks");
    let ec: &mut [Lanes; M] = (&mut ec[b0..b0 + M]).try_into().expect("M blocks");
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
        for f in 0..F {
            for k in 0..LANES {
                acc[f][m][k] += w1[k] * y[f];
            }
        }
    }
}

//! The learner's numerical kernels (the forward pass and the TD(λ) trace
//! update of a network), and the one place that chooses how they run.
//!
//! Each kernel is written once, as an `#[inline(always)]` body in plain Rust
//! over explicit blocks of lanes, and compiled twice: as it is (the portable
//! path: SSE2 on any x86-64, or whatever the target has), and inside a
//! `#[target_feature(enable = "avx2")]` wrapper, where the same operations
//! become 4-lane instructions. The path is chosen once per process, in
//! [`crate::simd`]: AVX2 when the CPU has it, unless `MUSCLELAB_SIMD=off`.
//!
//! One file per kernel family: `forward.rs` (the forward passes),
//! `trace.rs` (the TD(λ) trace update and the gradient accumulation),
//! `fused.rs` (the trace update fused with the next forward passes), on
//! `gemv.rs` (matrix-vector products), `backprop.rs` (the deltas),
//! `math.rs` (`exp`, the sigmoid) and `blocks.rs` (walking a column in
//! register-sized groups of blocks).
//!
//! The networks compute in single precision (f32: 8 lanes per AVX2
//! register); the receptive fields, the plant and everything outside the
//! networks stay f64.
//!
//! Every path gives the same bytes. Matrices are column-major, so a
//! matrix-vector product keeps one running sum per row (rows are the
//! lanes), summed over the columns in order; other sums run in index order;
//! nothing is fused (no FMA: Rust never contracts `a*b + c`, and no path
//! enables the `fma` feature). So each path performs the same IEEE
//! operations in the same order; the tests below and `tests/simd.rs` check
//! it byte for byte.

// The kernels spell out their lanes (`for k in 0..LANES`): that loop is the
// lane structure every path shares.
#![allow(clippy::needless_range_loop)]

#[macro_use]
mod blocks;
mod backprop;
mod forward;
mod fused;
mod gemv;
mod math;
mod trace;

pub use math::{exp, exp_f32, sigmoid};

use crate::learn::weights::{Pass, Weights};
use crate::simd::{path, Path};
use forward::{forward_body, forward_pair_body};
use fused::trace_update_forward_body;
use math::exp_all_body;
use trace::accumulate_gradient_body;

/// Defines `pub(super) fn $name(args)` on the process's path and
/// `fn $name_on(path, args)` on a given one, both running `$body`.
macro_rules! kernel {
    ($(#[$doc:meta])* fn $name:ident / $on:ident => $body:ident ($($arg:ident: $ty:ty),* $(,)?)) => {
        $(#[$doc])*
        #[allow(clippy::too_many_arguments)]
        pub(super) fn $name($($arg: $ty),*) {
            $on(path(), $($arg),*)
        }

        /// The same kernel on a given path (which must be available).
        #[allow(clippy::too_many_arguments)]
        pub(super) fn $on(path: Path, $($arg: $ty),*) {
            #[cfg(target_arch = "x86_64")]
            #[target_feature(enable = "avx2")]
            #[allow(clippy::too_many_arguments)]
            unsafe fn avx2($($arg: $ty),*) {
                $body($($arg),*)
            }
            match path {
                #[cfg(target_arch = "x86_64")]
                Path::Avx2 => {
                    assert!(Path::Avx2.available(), "this CPU has no AVX2");
                    // SAFETY: the CPU has AVX2 (checked just above; `path()`
                    // only ever picks it after the same check).
                    unsafe { avx2($($arg),*) }
                }
                _ => $body($($arg),*),
            }
        }
    };
}

kernel! {
    /// Forward pass of a one-hidden-layer network on `pass.input`.
    fn forward / forward_on => forward_body(w: &Weights, sigmoid_output: bool, pass: &mut Pass)
}

kernel! {
    /// Forward passes of two networks with as many inputs (the actor and
    /// the critic on the same receptive fields): the same operations as two
    /// [`forward`]s, their hidden layers in one sweep over the columns (so
    /// that the two sums' latencies overlap).
    fn forward_pair / forward_pair_on => forward_pair_body(
        wa: &Weights,
        sigmoid_a: bool,
        pa: &mut Pass,
        wc: &Weights,
        sigmoid_c: bool,
        pc: &mut Pass,
    )
}

kernel! {
    /// Back-propagation of `Σ_i g_i·out_i` at the point of `pass`, then
    /// `e ← decay·e + ∇_w Σ_i g_i·out_i; w += step·e`, layer by layer; then a
    /// [`forward`] of each pass of `fwd` (their inputs written; none for the
    /// plain update) with the updated weights, each product taken as its
    /// weights are written: the same operations in the same order as the
    /// update followed by the passes, so the same bytes, in one sweep over
    /// each layer instead of one plus one per pass.
    fn trace_update_forward / trace_update_forward_on => trace_update_forward_body(
        w: &mut Weights,
        e: &mut Weights,
        pass: &mut Pass,
        sigmoid_output: bool,
        g: &[f64],
        decay: f64,
        step: f64,
        fwd: &mut [&mut Pass],
    )
}

kernel! {
    /// Back-propagation of `Σ_i g_i·out_i` at the point of `pass`, then
    /// `acc ← decay·acc + ∇_w Σ_i g_i·out_i`.
    fn accumulate_gradient / accumulate_gradient_on => accumulate_gradient_body(
        w: &Weights,
        acc: &mut Weights,
        pass: &mut Pass,
        sigmoid_output: bool,
        g: &[f64],
        decay: f64,
    )
}

kernel! {
    /// `e^x` ([`exp`]) of every element, in place.
    fn exp_all / exp_all_on => exp_all_body(v: &mut [f64])
}

#[cfg(test)]
mod tests;

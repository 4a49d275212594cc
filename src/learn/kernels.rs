//! The learner's numerical kernels (the forward pass and the TD(λ) trace
//! update of a network), and the one place that chooses how they run.
//!
//! Each kernel is written once, as an `#[inline(always)]` body in plain Rust
//! over explicit blocks of lanes, and compiled twice: as it is (the portable
//! path: SSE2 on any x86-64, or whatever the target has), and inside a
//! `#[target_feature(enable = "avx2")]` wrapper, where the same operations
//! become 4-lane instructions. The path is chosen once per process
//! ([`path`]): AVX2 when the CPU has it, unless `MUSCLELAB_SIMD=off`.
//!
//! Every path gives the same bytes. Matrices are column-major, so a
//! matrix-vector product keeps one running sum per row (rows are the
//! lanes), summed over the columns in order; other sums run in index order;
//! nothing is fused (no FMA: Rust never contracts `a*b + c`, and no path
//! enables the `fma` feature). So each path performs the same IEEE
//! operations in the same order; the tests below and `tests/simd.rs` check
//! it byte for byte.

use std::sync::OnceLock;

use super::network::{sigmoid, Pass, Weights};

/// A way of running the kernels.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Path {
    /// Plain code for the build target (SSE2 on x86-64).
    Portable,
    /// The same code compiled for AVX2 (x86-64 only).
    Avx2,
}

impl Path {
    /// Short name, as `musclelab bench` prints it (`simd=avx2`).
    pub fn name(self) -> &'static str {
        match self {
            Path::Portable => "portable",
            Path::Avx2 => "avx2",
        }
    }

    /// `true` when this CPU can run the path.
    pub fn available(self) -> bool {
        match self {
            Path::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Path::Avx2 => std::arch::is_x86_feature_detected!("avx2"),
            #[cfg(not(target_arch = "x86_64"))]
            Path::Avx2 => false,
        }
    }
}

/// The environment variable that forces the portable path (`off`).
pub const SIMD_VARIABLE: &str = "MUSCLELAB_SIMD";

/// The path this process uses, chosen on first use: the fastest one the CPU
/// has, or [`Path::Portable`] when `MUSCLELAB_SIMD=off`.
pub fn path() -> Path {
    static PATH: OnceLock<Path> = OnceLock::new();
    *PATH.get_or_init(|| {
        let off = std::env::var_os(SIMD_VARIABLE).is_some_and(|v| v == "off");
        if !off && Path::Avx2.available() {
            Path::Avx2
        } else {
            Path::Portable
        }
    })
}

/// Defines `pub(super) fn $name(args)` on the process's path and
/// `fn $name_on(path, args)` on a given one, both running `$body`.
macro_rules! kernel {
    ($(#[$doc:meta])* fn $name:ident / $on:ident => $body:ident ($($arg:ident: $ty:ty),* $(,)?)) => {
        $(#[$doc])*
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

/// Lanes of the widest path (AVX2: 4 × f64). Weight columns are padded to
/// a multiple of it, and the kernels work in whole blocks of it on every
/// path.
pub const LANES: usize = 4;

kernel! {
    /// Forward pass of a one-hidden-layer network on `pass.input`.
    fn forward / forward_on => forward_body(w: &Weights, sigmoid_output: bool, pass: &mut Pass)
}

kernel! {
    /// Back-propagation of `Σ_i g_i·out_i` at the point of `pass`, then
    /// `e ← decay·e + ∇_w Σ_i g_i·out_i; w += step·e`, layer by layer.
    fn trace_update / trace_update_on => trace_update_body(
        w: &mut Weights,
        e: &mut Weights,
        pass: &mut Pass,
        sigmoid_output: bool,
        g: &[f64],
        decay: f64,
        step: f64,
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

#[inline(always)]
fn forward_body(w: &Weights, sigmoid_output: bool, pass: &mut Pass) {
    let n_hidden = w.hidden.nrows();
    let hidden = &mut pass.hidden.as_mut_slice()[..n_hidden];
    gemv(
        w.hidden.padded(),
        w.hidden.stride(),
        pass.input.as_slice(),
        hidden,
    );
    sigmoid_all(hidden);
    let output = pass.output.as_mut_slice();
    gemv(
        w.output.padded(),
        w.output.stride(),
        pass.hidden.as_slice(),
        output,
    );
    if sigmoid_output {
        sigmoid_all(output);
    }
}

#[inline(always)]
fn trace_update_body(
    w: &mut Weights,
    e: &mut Weights,
    pass: &mut Pass,
    sigmoid_output: bool,
    g: &[f64],
    decay: f64,
    step: f64,
) {
    backprop(w, pass, sigmoid_output, g);
    sweep(
        w.output.padded_mut(),
        e.output.padded_mut(),
        &pass.output_grad,
        pass.hidden.as_slice(),
        decay,
        step,
    );
    sweep(
        w.hidden.padded_mut(),
        e.hidden.padded_mut(),
        &pass.hidden_grad,
        pass.input.as_slice(),
        decay,
        step,
    );
}

#[inline(always)]
fn accumulate_gradient_body(
    w: &Weights,
    acc: &mut Weights,
    pass: &mut Pass,
    sigmoid_output: bool,
    g: &[f64],
    decay: f64,
) {
    backprop(w, pass, sigmoid_output, g);
    accumulate(
        acc.output.padded_mut(),
        &pass.output_grad,
        pass.hidden.as_slice(),
        decay,
    );
    accumulate(
        acc.hidden.padded_mut(),
        &pass.hidden_grad,
        pass.input.as_slice(),
        decay,
    );
}

/// The deltas of both layers for `Σ_i g_i·out_i` (their padding stays 0):
/// `d_out = g ⊙ out'`, `d_hidden = (W2[:, ..H]ᵀ d_out) ⊙ h(1-h)`, each sum
/// over the outputs in order.
#[inline(always)]
fn backprop(w: &Weights, pass: &mut Pass, sigmoid_output: bool, g: &[f64]) {
    let n_out = w.output.nrows();
    let out_grad = &mut pass.output_grad[..n_out];
    for ((d, &gi), &o) in out_grad.iter_mut().zip(g).zip(pass.output.as_slice()) {
        *d = if sigmoid_output {
            gi * (o * (1.0 - o))
        } else {
            gi
        };
    }
    let n_hidden = w.hidden.nrows();
    let hidden = &pass.hidden.as_slice()[..n_hidden];
    let w_out = &w.output.padded()[..n_hidden * w.output.stride()];
    for ((dh, col), &h) in pass
        .hidden_grad
        .iter_mut()
        .zip(w_out.chunks_exact(w.output.stride()))
        .zip(hidden)
    {
        let mut s = 0.0;
        for (&wi, &di) in col.iter().zip(out_grad.iter()) {
            s += wi * di;
        }
        *dh = s * (h * (1.0 - h));
    }
}

/// Runs `$block::<N>(r0, args..)` over rows `0..stride` (a multiple of
/// [`LANES`]) in blocks of at most 24 rows, whose sums stay in registers.
macro_rules! by_blocks {
    ($stride:expr, $block:ident($($arg:expr),* $(,)?)) => {{
        let stride: usize = $stride;
        let mut r = 0;
        while stride - r > 24 {
            $block::<24>(r, $($arg),*);
            r += 24;
        }
        match stride - r {
            0 => {}
            4 => $block::<4>(r, $($arg),*),
            8 => $block::<8>(r, $($arg),*),
            12 => $block::<12>(r, $($arg),*),
            16 => $block::<16>(r, $($arg),*),
            20 => $block::<20>(r, $($arg),*),
            24 => $block::<24>(r, $($arg),*),
            _ => unreachable!("the stride is a multiple of LANES"),
        }
    }};
}

/// `out[i] = Σ_j a[i, j]·x[j]` for the padded column-major `a` (`stride`
/// rows per column, `out.len()` of them real): one running sum per row, over
/// the columns in order.
#[inline(always)]
fn gemv(a: &[f64], stride: usize, x: &[f64], out: &mut [f64]) {
    debug_assert_eq!(a.len(), stride * x.len());
    debug_assert!(out.len() <= stride);
    by_blocks!(stride, gemv_block(a, stride, x, out));
}

/// Rows `r0..r0 + N` of [`gemv`].
#[inline(always)]
fn gemv_block<const N: usize>(r0: usize, a: &[f64], stride: usize, x: &[f64], out: &mut [f64]) {
    let mut acc = [0.0; N];
    for (col, &xj) in a.chunks_exact(stride).zip(x) {
        let c: &[f64; N] = col[r0..r0 + N].try_into().expect("N rows");
        for k in 0..N {
            acc[k] += c[k] * xj;
        }
    }
    let real = out.len().min(r0 + N).saturating_sub(r0);
    out[r0..r0 + real].copy_from_slice(&acc[..real]);
}

/// The logistic function on every element.
#[inline(always)]
fn sigmoid_all(v: &mut [f64]) {
    for x in v {
        *x = sigmoid(*x);
    }
}

/// `e ← decay·e + d xᵀ; w += step·e` over padded column-major matrices
/// with `d.len()` rows of storage (a multiple of [`LANES`]; `d`'s padding 0
/// keeps theirs 0).
#[inline(always)]
fn sweep(w: &mut [f64], e: &mut [f64], d: &[f64], x: &[f64], decay: f64, step: f64) {
    let stride = d.len();
    debug_assert_eq!(w.len(), stride * x.len());
    debug_assert_eq!(e.len(), w.len());
    by_blocks!(stride, sweep_block(w, e, d, x, decay, step));
}

/// Rows `r0..r0 + N` of [`sweep`].
#[inline(always)]
fn sweep_block<const N: usize>(
    r0: usize,
    w: &mut [f64],
    e: &mut [f64],
    d: &[f64],
    x: &[f64],
    decay: f64,
    step: f64,
) {
    let stride = d.len();
    let d: [f64; N] = d[r0..r0 + N].try_into().expect("N rows");
    for ((wc, ec), &xj) in w
        .chunks_exact_mut(stride)
        .zip(e.chunks_exact_mut(stride))
        .zip(x)
    {
        let wc: &mut [f64; N] = (&mut wc[r0..r0 + N]).try_into().expect("N rows");
        let ec: &mut [f64; N] = (&mut ec[r0..r0 + N]).try_into().expect("N rows");
        // Everything loaded before anything is stored: whole-register
        // operations, no alias checks.
        let (w0, e0) = (*wc, *ec);
        let mut e1 = [0.0; N];
        let mut w1 = [0.0; N];
        for k in 0..N {
            e1[k] = decay * e0[k] + d[k] * xj;
            w1[k] = w0[k] + step * e1[k];
        }
        *ec = e1;
        *wc = w1;
    }
}

/// `acc ← decay·acc + d xᵀ`, as [`sweep`] without the weights.
#[inline(always)]
fn accumulate(acc: &mut [f64], d: &[f64], x: &[f64], decay: f64) {
    let stride = d.len();
    debug_assert_eq!(acc.len(), stride * x.len());
    for (ac, &xj) in acc.chunks_exact_mut(stride).zip(x) {
        for (a, &di) in ac.iter_mut().zip(d) {
            *a = decay * *a + di * xj;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::learn::{Matrix, Network, Output};
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    /// Forward and trace updates of a network of the given shape, repeated,
    /// on the given path: every intermediate's bytes.
    fn run(path: Path, inputs: usize, hidden: usize, outputs: usize, kind: Output) -> Vec<u64> {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut net = Network::new(inputs, hidden, outputs, kind, 0.5, 0.7, &mut rng);
        let mut trace = Weights::zeros(inputs, hidden, outputs);
        let mut pass = net.pass();
        let mut out = Vec::new();
        for _ in 0..20 {
            for x in pass.input_mut() {
                *x = rng.random_range(-1.0..1.0);
            }
            forward_on(path, &net.weights, kind == Output::Sigmoid, &mut pass);
            out.extend(bits(pass.hidden.as_slice()));
            out.extend(bits(pass.output.as_slice()));
            let g: Vec<f64> = (0..outputs).map(|_| rng.random_range(-1.0..1.0)).collect();
            trace_update_on(
                path,
                &mut net.weights,
                &mut trace,
                &mut pass,
                kind == Output::Sigmoid,
                &g,
                0.693,
                0.1,
            );
            out.extend(bits(&net.weights.flatten()));
            out.extend(bits(&trace.flatten()));
        }
        out
    }

    #[test]
    fn every_available_path_gives_the_portable_paths_bytes() {
        for path in [Path::Avx2] {
            if !path.available() {
                eprintln!("{} not available here: not compared", path.name());
                continue;
            }
            for (i, h, o, kind) in [
                (86, 18, 6, Output::Sigmoid),
                (86, 12, 1, Output::Linear),
                (6, 12, 4, Output::Linear),
                (5, 37, 3, Output::Sigmoid),
                (1, 1, 1, Output::Linear),
            ] {
                assert!(
                    run(path, i, h, o, kind) == run(Path::Portable, i, h, o, kind),
                    "{} differs from portable for {i}-{h}-{o}",
                    path.name()
                );
            }
        }
    }

    #[test]
    fn the_matrix_vector_product_sums_each_row_in_column_order() {
        // 1 to 61 rows: every block size, padded rows and several blocks
        for rows in [1, 3, 4, 7, 18, 19, 24, 25, 61] {
            let cols = 7;
            let values: Vec<f64> = (0..rows * cols).map(|k| (k as f64 * 0.37).sin()).collect();
            let a = Matrix::from_column_slice(rows, cols, &values);
            let x: Vec<f64> = (0..cols).map(|j| 1.0 / (j as f64 + 1.5)).collect();
            let mut out = vec![0.0; rows];
            gemv(a.padded(), a.stride(), &x, &mut out);
            for i in 0..rows {
                let mut s = 0.0;
                for j in 0..cols {
                    s += a[(i, j)] * x[j];
                }
                assert_eq!(out[i].to_bits(), s.to_bits(), "row {i} of {rows}");
            }
        }
    }
}

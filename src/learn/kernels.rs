//! The learner's numerical kernels (the forward pass and the TD(λ) trace
//! update of a network), and the one place that chooses how they run.
//!
//! Each kernel is written once, as an `#[inline(always)]` body in plain Rust
//! over explicit blocks of lanes, and compiled twice: as it is (the portable
//! path: SSE2 on any x86-64, or whatever the target has), and inside a
//! `#[target_feature(enable = "avx2")]` wrapper, where the same operations
//! become 4-lane instructions. The path is chosen once per process
//! ([`path`]): AVX2 when the CPU has it, unless `MUSCLELAB_SIMD=off`
//! (values: [`SIMD_VALUES`], any case; the commands that train refuse any
//! other value, [`check_env`]).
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

use std::sync::OnceLock;

use super::network::{Matrix, Pass, Weights};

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

/// The environment variable that chooses the path: `auto` (or unset, or
/// empty) for the fastest one the CPU has, `off` (or `portable`) for the
/// portable path, `avx2` for AVX2; any case.
pub const SIMD_VARIABLE: &str = "MUSCLELAB_SIMD";

/// The values [`SIMD_VARIABLE`] accepts, as the messages list them.
pub const SIMD_VALUES: &str = "auto, off (or portable), avx2";

/// What [`SIMD_VARIABLE`] asks for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Choice {
    /// The fastest path the CPU has.
    Auto,
    /// This path.
    Only(Path),
}

/// Reads a value of [`SIMD_VARIABLE`] (any case, spaces around ignored;
/// empty is `auto`); anything else is an error naming the variable, the
/// value and the accepted values.
pub fn parse_choice(value: &str) -> Result<Choice, String> {
    match value.trim().to_ascii_lowercase().as_str() {
        "" | "auto" => Ok(Choice::Auto),
        "off" | "portable" => Ok(Choice::Only(Path::Portable)),
        "avx2" => Ok(Choice::Only(Path::Avx2)),
        _ => Err(format!(
            "{SIMD_VARIABLE}={value:?} is not a kernel path: use one of {SIMD_VALUES}, or leave it unset"
        )),
    }
}

/// The choice the environment makes (unset: `auto`); see [`parse_choice`].
pub fn choice_from_env() -> Result<Choice, String> {
    match std::env::var_os(SIMD_VARIABLE) {
        None => Ok(Choice::Auto),
        Some(v) => match v.to_str() {
            Some(text) => parse_choice(text),
            None => Err(format!(
                "{SIMD_VARIABLE}={v:?} is not a kernel path: use one of {SIMD_VALUES}, or leave it unset"
            )),
        },
    }
}

/// The path a choice gives on this CPU: `auto` the fastest available, a
/// named path itself when available, the portable path otherwise.
pub fn resolve(choice: Choice) -> Path {
    match choice {
        Choice::Only(p) if p.available() => p,
        Choice::Only(_) => Path::Portable,
        Choice::Auto if Path::Avx2.available() => Path::Avx2,
        Choice::Auto => Path::Portable,
    }
}

/// Checks [`SIMD_VARIABLE`] before a command trains: a value it does not
/// accept, or a path this CPU cannot run, is bad input (exit code 2) naming
/// the variable. Returns the path the process will use.
pub fn check_env() -> crate::Result<Path> {
    let choice = choice_from_env().map_err(crate::Error::input)?;
    if let Choice::Only(p) = choice {
        if !p.available() {
            return Err(crate::Error::input(format!(
                "{SIMD_VARIABLE}={}: this CPU cannot run that path; use auto or off",
                p.name()
            )));
        }
    }
    Ok(resolve(choice))
}

/// The path this process uses, chosen on first use from [`SIMD_VARIABLE`]
/// (see [`resolve`]; a value it does not accept counts as `auto` here: the
/// commands refuse it before they train, with [`check_env`]).
pub fn path() -> Path {
    static PATH: OnceLock<Path> = OnceLock::new();
    *PATH.get_or_init(|| resolve(choice_from_env().unwrap_or(Choice::Auto)))
}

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

/// Runs `$block::<M, G..>(b0, args..)` over the blocks `0..blocks` of a
/// column, at most `$max` (1 to 3) blocks at a time.
macro_rules! by_blocks_of {
    ($max:literal, $blocks:expr, $block:ident[$($g:ty),*]($($arg:expr),* $(,)?)) => {{
        let blocks: usize = $blocks;
        let mut b = 0;
        while blocks - b > $max {
            $block::<$max, $($g),*>(b, $($arg),*);
            b += $max;
        }
        match blocks - b {
            0 => {}
            1 => $block::<1, $($g),*>(b, $($arg),*),
            2 if $max >= 2 => $block::<2, $($g),*>(b, $($arg),*),
            _ => $block::<$max, $($g),*>(b, $($arg),*),
        }
    }};
}

/// Lanes of the widest path (AVX2: 8 × f32). Weight columns are stored in
/// aligned blocks of this many rows, and the kernels work in whole blocks
/// on every path.
pub const LANES: usize = 8;

/// One aligned block of [`LANES`] values: the unit of the kernels (one
/// AVX2 register, two SSE2 registers).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub struct Lanes(pub [f32; LANES]);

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

#[inline(always)]
fn exp_all_body(v: &mut [f64]) {
    for x in v {
        *x = exp(*x);
    }
}

#[inline(always)]
fn forward_body(w: &Weights, sigmoid_output: bool, pass: &mut Pass) {
    let n_hidden = w.hidden.nrows();
    let hidden = &mut pass.hidden.as_mut_slice()[..n_hidden];
    gemv(
        w.hidden.blocks(),
        w.hidden.blocks_per_column(),
        pass.input.as_slice(),
        true,
        hidden,
    );
    let output = pass.output.as_mut_slice();
    gemv(
        w.output.blocks(),
        w.output.blocks_per_column(),
        pass.hidden.as_slice(),
        sigmoid_output,
        output,
    );
}

#[inline(always)]
fn forward_pair_body(
    wa: &Weights,
    sigmoid_a: bool,
    pa: &mut Pass,
    wc: &Weights,
    sigmoid_c: bool,
    pc: &mut Pass,
) {
    let (ba, bc) = (wa.hidden.blocks_per_column(), wc.hidden.blocks_per_column());
    let (na, nc) = (wa.hidden.nrows(), wc.hidden.nrows());
    let ha = &mut pa.hidden.as_mut_slice()[..na];
    let hc = &mut pc.hidden.as_mut_slice()[..nc];
    let (xa, xc) = (pa.input.as_slice(), pc.input.as_slice());
    let (a, c) = (wa.hidden.blocks(), wc.hidden.blocks());
    macro_rules! pair {
        ($(($ma:literal, $mc:literal)),*) => {
            match (ba, bc) {
                $(($ma, $mc) if xa.len() == xc.len() => {
                    gemv2::<$ma, $mc>(a, xa, ha, c, xc, hc)
                })*
                _ => {
                    gemv(a, ba, xa, true, ha);
                    gemv(c, bc, xc, true, hc);
                }
            }
        };
    }
    pair!(
        (1, 1),
        (1, 2),
        (1, 3),
        (2, 1),
        (2, 2),
        (2, 3),
        (3, 1),
        (3, 2),
        (3, 3),
        (4, 1),
        (4, 2),
        (4, 3)
    );
    for (w, sigmoid, pass) in [(wa, sigmoid_a, pa), (wc, sigmoid_c, pc)] {
        gemv(
            w.output.blocks(),
            w.output.blocks_per_column(),
            pass.hidden.as_slice(),
            sigmoid,
            pass.output.as_mut_slice(),
        );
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

#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn trace_update_forward_body(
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

/// The deltas of both layers for `Σ_i g_i·out_i` (their padding stays 0):
/// `d_out = g ⊙ out'`, `d_hidden = (W2[:, ..H]ᵀ d_out) ⊙ h(1-h)`, each sum
/// over the outputs in order.
#[inline(always)]
fn backprop(w: &Weights, pass: &mut Pass, sigmoid_output: bool, g: &[f64]) {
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

/// Runs `$block::<M>(b0, args..)` over the blocks `0..blocks` of a column,
/// at most 6 blocks (24 rows) at a time, whose values stay in registers.
macro_rules! by_blocks {
    ($blocks:expr, $block:ident($($arg:expr),* $(,)?)) => {{
        let blocks: usize = $blocks;
        let mut b = 0;
        while blocks - b > 6 {
            $block::<6>(b, $($arg),*);
            b += 6;
        }
        match blocks - b {
            0 => {}
            1 => $block::<1>(b, $($arg),*),
            2 => $block::<2>(b, $($arg),*),
            3 => $block::<3>(b, $($arg),*),
            4 => $block::<4>(b, $($arg),*),
            5 => $block::<5>(b, $($arg),*),
            _ => $block::<6>(b, $($arg),*),
        }
    }};
}

/// `out[i] = Σ_j a[i, j]·x[j]` for the column-major `a` of `blocks` blocks
/// per column (`out.len()` rows of them real). Each row is one lane: its
/// sum runs over the even columns and over the odd columns in order, then
/// adds the two (two chains halve the wait on each addition). With
/// `sigmoid`, the logistic function of each sum (on whole blocks, the
/// padding rows' values computed and dropped: no scalar tail).
#[inline(always)]
fn gemv(a: &[Lanes], blocks: usize, x: &[f32], sigmoid: bool, out: &mut [f32]) {
    debug_assert_eq!(a.len(), blocks * x.len());
    debug_assert!(out.len() <= blocks * LANES);
    by_blocks!(blocks, gemv_block(a, blocks, x, sigmoid, out));
}

/// Blocks `b0..b0 + M` of [`gemv`].
#[inline(always)]
fn gemv_block<const M: usize>(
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
fn gemv2<const MA: usize, const MC: usize>(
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

/// The logistic function on every element.
#[inline(always)]
fn sigmoid_all(v: &mut [f32]) {
    for x in v {
        *x = sigmoid(*x);
    }
}

/// The logistic function `1 / (1 + e^-x)` in f32, with [`exp_f32`].
#[inline(always)]
pub fn sigmoid(x: f32) -> f32 {
    1.0 / (1.0 + exp_f32(-x))
}

/// `e^x` in f32 for the sigmoid, within 2 units in the last place over the
/// normal range, in plain IEEE arithmetic (no FMA, no table, no branch,
/// no division), so that it gives the same bits on every machine and path
/// and compiles to 8-lane code in a loop. Cephes' `expf`: `x = k ln2 + r`
/// with `|r| ≤ ln2/2`, `e^r` from a polynomial of degree 7, then `2^k`.
/// The argument is clamped to `[-87.3, 88.7]`, where the result is a
/// normal number (below, e^x is at most 1.2e-38, above 3.3e38: the
/// sigmoid rounds to 1 or to a value below 3e-39 either way); NaN stays NaN.
#[inline(always)]
pub fn exp_f32(x: f32) -> f32 {
    const LOG2E: f32 = std::f32::consts::LOG2_E;
    // ln 2 in two parts (the high part exact in 9 bits, so that k·C1 is
    // exact for |k| < 2^15).
    const C1: f32 = 0.693_359_4;
    const C2: f32 = -2.121_944_4e-4;
    const P0: f32 = 1.987_569_1e-4;
    const P1: f32 = 1.398_199_9e-3;
    const P2: f32 = 8.333_452e-3;
    const P3: f32 = 4.166_579_6e-2;
    const P4: f32 = 1.666_666_5e-1;
    const P5: f32 = 0.5; // Cephes: 5.0000001201e-1, which rounds to 0.5
                         // Adding 1.5·2^23 rounds to an integer (ties to even) and leaves it in
                         // the low bits of the mantissa.
    const SHIFT: f32 = 12_582_912.0;
    let x = x.clamp(-87.3, 88.7);
    let shifted = x * LOG2E + SHIFT;
    let k = shifted - SHIFT;
    let r = (x - k * C1) - k * C2;
    let r2 = r * r;
    let p = (((((P0 * r + P1) * r + P2) * r + P3) * r + P4) * r + P5) * r2 + r + 1.0;
    // k is in [-126, 128]: 2^k as one power of two, except k = 128 (x near
    // 88.7), done as 2·2^127.
    let k_bits = shifted.to_bits().wrapping_sub(SHIFT.to_bits()) as i32;
    let top = i32::from(k_bits > 127);
    let biased = k_bits.wrapping_sub(top).wrapping_add(127) as u32;
    let scale = f32::from_bits(biased.wrapping_shl(23));
    p * scale * (1.0 + top as f32)
}

/// `e^x` to within one unit in the last place, in plain IEEE arithmetic
/// (no FMA, no table, no branch), so that it gives the same bits on every
/// machine and path, and compiles to vector code where it is called in a
/// loop. The algorithm of fdlibm's `e_exp.c`: `x = k ln2 + r` with
/// `|r| ≤ ln2/2`, `e^r` from a rational approximation, then `2^k`. NaN
/// stays NaN; it overflows to `inf` above 709.78 and underflows to 0 below
/// -745.13 (through the subnormals, as libm does).
#[inline(always)]
pub fn exp(x: f64) -> f64 {
    const LOG2E: f64 = std::f64::consts::LOG2_E;
    // fdlibm's constants, bit for bit: ln 2 in two parts (the high part's
    // last 32 bits zero, so that k·LN2_HI is exact) and the coefficients of
    // the rational approximation on [-ln2/2, ln2/2].
    const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000);
    const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76);
    const P1: f64 = f64::from_bits(0x3fc5_5555_5555_553e);
    const P2: f64 = f64::from_bits(0xbf66_c16c_16be_bd93);
    const P3: f64 = f64::from_bits(0x3f11_566a_af25_de2c);
    const P4: f64 = f64::from_bits(0xbebb_bd41_c5d2_6bf1);
    const P5: f64 = f64::from_bits(0x3e66_3769_72be_a4d0);
    // Adding 1.5·2^52 rounds to an integer (ties to even) and leaves it in
    // the low bits of the mantissa.
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    // Beyond these e^x is inf or 0 in f64; clamping keeps k in range (and a
    // NaN passes through: both comparisons are false).
    let x = x.clamp(-746.0, 710.0);
    let shifted = x * LOG2E + SHIFT;
    let k = shifted - SHIFT;
    let hi = x - k * LN2_HI;
    let lo = k * LN2_LO;
    let r = hi - lo;
    let t = r * r;
    let c = r - t * (P1 + t * (P2 + t * (P3 + t * (P4 + t * P5))));
    let y = 1.0 - ((lo - (r * c) / (2.0 - c)) - hi);
    // 2^k as two exact powers of two, so that neither overflows nor
    // underflows before the last product rounds: k = k1 + k2 with
    // k2 = ±100 near the ends of the range.
    let k2 = if k > 1000.0 {
        100.0
    } else if k < -1000.0 {
        -100.0
    } else {
        0.0
    };
    let k1_bits = ((k - k2) + SHIFT).to_bits().wrapping_sub(SHIFT.to_bits());
    let scale1 = f64::from_bits(k1_bits.wrapping_add(1023) << 52);
    let scale2 = if k2 > 0.0 {
        POW2_100
    } else if k2 < 0.0 {
        POW2_MINUS_100
    } else {
        1.0
    };
    y * scale1 * scale2
}

const POW2_100: f64 = f64::from_bits((1023 + 100) << 52);
const POW2_MINUS_100: f64 = f64::from_bits((1023 - 100) << 52);

/// `e ← decay·e + d xᵀ; w += step·e` over column-major matrices of
/// `d.len()` blocks per column (`d`'s padding 0 keeps theirs 0).
#[inline(always)]
fn sweep(w: &mut [Lanes], e: &mut [Lanes], d: &[Lanes], x: &[f32], decay: f32, step: f32) {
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

/// Blocks `b0..b0 + M` of [`sweep`] over a layer, and of the product of
/// its new weights with each pass's input `io[f].0` into `io[f].1` (as in
/// [`gemv_block`]: even and odd columns in two chains, the last odd column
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
/// sweep is [`sweep_column`]'s, written again so that each new block is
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

#[cfg(test)]
mod tests;

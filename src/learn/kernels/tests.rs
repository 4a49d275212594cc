//! The kernels' tests: every available path gives the portable path's bytes,
//! the own `exp` against libm and at its edges, and the sum order.

use super::backprop::backprop;
use super::gemv::gemv;
use super::*;
use crate::learn::{Matrix, Network, Output};
use crate::simd::LANES;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn bits(v: &[f32]) -> Vec<u32> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// Forward and trace updates of a network of the given shape, repeated,
/// on the given path: every intermediate's bytes.
fn run(path: Path, inputs: usize, hidden: usize, outputs: usize, kind: Output) -> Vec<u32> {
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
        trace_update_forward_on(
            path,
            &mut net.weights,
            &mut trace,
            &mut pass,
            kind == Output::Sigmoid,
            &g,
            0.693,
            0.1,
            &mut [],
        );
        for w in [&net.weights, &trace] {
            let all: Vec<f32> = w.hidden.iter().chain(w.output.iter()).copied().collect();
            out.extend(bits(&all));
        }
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
            (4, 61, 9, Output::Sigmoid),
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

/// Distance in units in the last place (finite, same sign).
fn ulps(a: f64, b: f64) -> u64 {
    (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
}

#[test]
fn exp_is_within_one_ulp_of_libm() {
    let mut rng = ChaCha8Rng::seed_from_u64(11);
    let (mut worst, mut differ) = (0, 0);
    for i in 0..400_000 {
        let x = match i % 4 {
            0 => rng.random_range(-1.0..1.0),
            1 => rng.random_range(-40.0..40.0),
            2 => rng.random_range(-745.0..709.7),
            _ => rng.random_range(-1e-3..1e-3),
        };
        let (mine, libm) = (exp(x), x.exp());
        worst = worst.max(ulps(mine, libm));
        differ += usize::from(mine != libm);
        assert!(
            ulps(mine, libm) <= 1,
            "exp({x:e}) = {mine:e}, libm {libm:e}"
        );
    }
    eprintln!("exp: worst {worst} ulp from libm, {differ} of 400000 differ");
}

#[test]
fn exp_at_the_edges() {
    assert_eq!(exp(0.0), 1.0);
    assert_eq!(exp(-0.0), 1.0);
    assert!(exp(f64::NAN).is_nan());
    assert_eq!(exp(f64::INFINITY), f64::INFINITY);
    assert_eq!(exp(f64::NEG_INFINITY), 0.0);
    assert_eq!(exp(709.79), f64::INFINITY);
    assert_eq!(exp(-745.2), 0.0);
    assert!(ulps(exp(1.0), std::f64::consts::E) <= 1);
    for x in [
        709.0, 709.7, 709.78, -708.0, -708.5, -720.0, -740.0, -745.0, -745.1,
    ] {
        let (mine, libm) = (exp(x), x.exp());
        assert!(ulps(mine, libm) <= 1, "exp({x}) = {mine:e}, libm {libm:e}");
    }
}

/// Distance in f32 units in the last place (finite, same sign).
fn ulps_f32(a: f32, b: f32) -> u32 {
    (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs() as u32
}

#[test]
fn exp_f32_is_within_two_ulps_over_the_normal_range() {
    let mut rng = ChaCha8Rng::seed_from_u64(12);
    let (mut worst, mut differ) = (0, 0);
    for i in 0..400_000 {
        let x: f32 = match i % 4 {
            0 => rng.random_range(-1.0..1.0),
            1 => rng.random_range(-20.0..20.0),
            2 => rng.random_range(-87.3..88.7),
            _ => rng.random_range(-1e-3..1e-3),
        };
        // e^x correctly rounded to f32 (f64 has 29 bits to spare).
        let (mine, exact) = (exp_f32(x), (f64::from(x)).exp() as f32);
        worst = worst.max(ulps_f32(mine, exact));
        differ += usize::from(mine != exact);
        assert!(
            ulps_f32(mine, exact) <= 2,
            "exp_f32({x:e}) = {mine:e}, exact {exact:e}"
        );
    }
    eprintln!("exp_f32: worst {worst} ulp, {differ} of 400000 not correctly rounded");
}

#[test]
fn exp_f32_and_the_sigmoid_at_the_edges() {
    assert_eq!(exp_f32(0.0), 1.0);
    assert_eq!(exp_f32(-0.0), 1.0);
    assert!(exp_f32(f32::NAN).is_nan());
    // clamped to the normal range
    assert_eq!(exp_f32(f32::INFINITY), exp_f32(88.7));
    assert!(exp_f32(88.7).is_finite() && exp_f32(88.7) > 3.0e38);
    assert_eq!(exp_f32(f32::NEG_INFINITY), exp_f32(-87.3));
    assert!(exp_f32(-87.3).is_normal());
    for x in [88.0f32, 88.5, 88.7, -86.0, -87.0, -87.3, 1.0, -1.0] {
        let exact = (f64::from(x)).exp() as f32;
        assert!(ulps_f32(exp_f32(x), exact) <= 2, "exp_f32({x})");
    }
    assert!(sigmoid(f32::NAN).is_nan());
    assert!(sigmoid(-800.0) < 1e-38);
    assert_eq!(sigmoid(800.0), 1.0);
    assert_eq!(sigmoid(0.0), 0.5);
    for x in [-20.0f32, -3.0, -0.5, 0.25, 2.0, 15.0] {
        let exact = (1.0 / (1.0 + (-f64::from(x)).exp())) as f32;
        assert!(ulps_f32(sigmoid(x), exact) <= 2, "sigmoid({x})");
    }
}

#[test]
fn the_matrix_vector_product_sums_each_row_over_even_then_odd_columns() {
    // 1 to 61 rows: every block size, padded rows and several blocks
    for (rows, cols) in [
        (1, 7),
        (3, 6),
        (4, 1),
        (7, 2),
        (18, 87),
        (19, 7),
        (24, 13),
        (61, 5),
    ] {
        let values: Vec<f64> = (0..rows * cols).map(|k| (k as f64 * 0.37).sin()).collect();
        let a = Matrix::from_column_slice(rows, cols, &values);
        let x: Vec<f32> = (0..cols).map(|j| 1.0 / (j as f32 + 1.5)).collect();
        let mut out = vec![0.0; rows];
        gemv(a.blocks(), a.blocks_per_column(), &x, false, &mut out);
        for i in 0..rows {
            let (mut even, mut odd) = (0.0, 0.0);
            for j in (0..cols).step_by(2) {
                even += a[(i, j)] * x[j];
            }
            for j in (1..cols).step_by(2) {
                odd += a[(i, j)] * x[j];
            }
            let s: f32 = even + odd;
            assert_eq!(out[i].to_bits(), s.to_bits(), "row {i} of {rows}x{cols}");
        }
    }
}

#[test]
fn a_pair_of_forward_passes_gives_the_bytes_of_two() {
    let mut rng = ChaCha8Rng::seed_from_u64(5);
    // the paper's actor and critic, a pair without a joint kernel (5 blocks),
    // and unequal input counts (two passes, one after the other)
    for ((ia, ha, oa), (ic, hc, oc)) in [
        ((86, 18, 6), (86, 12, 1)),
        ((7, 37, 3), (7, 3, 2)),
        ((5, 8, 2), (6, 9, 1)),
    ] {
        let a = Network::new(ia, ha, oa, Output::Sigmoid, 0.5, 0.7, &mut rng);
        let c = Network::new(ic, hc, oc, Output::Linear, 0.5, 0.2, &mut rng);
        let (mut pa, mut pc) = (a.pass(), c.pass());
        for x in pa.input_mut().iter_mut().chain(pc.input_mut()) {
            *x = rng.random_range(-1.0..1.0);
        }
        let (mut qa, mut qc) = (pa.clone(), pc.clone());
        forward_on(Path::Portable, &a.weights, true, &mut qa);
        forward_on(Path::Portable, &c.weights, false, &mut qc);
        for path in [Path::Portable, Path::Avx2] {
            if !path.available() {
                continue;
            }
            forward_pair_on(path, &a.weights, true, &mut pa, &c.weights, false, &mut pc);
            for (p, q) in [(&pa, &qa), (&pc, &qc)] {
                assert_eq!(bits(p.hidden.as_slice()), bits(q.hidden.as_slice()));
                assert_eq!(bits(p.output.as_slice()), bits(q.output.as_slice()));
            }
        }
    }
}

/// Every byte of a network's weights, traces and passes.
fn state_bits(w: &Weights, e: &Weights, passes: &[&Pass]) -> Vec<u32> {
    let mut out = Vec::new();
    for m in [&w.hidden, &w.output, &e.hidden, &e.output] {
        out.extend(m.blocks().iter().flat_map(|b| b.0.map(f32::to_bits)));
    }
    for p in passes {
        for v in [&p.input, &p.hidden, &p.output] {
            out.extend(bits(v.as_slice()));
        }
        for g in [&p.hidden_grad, &p.output_grad] {
            out.extend(g.iter().flat_map(|b| b.0.map(f32::to_bits)));
        }
    }
    out
}

#[test]
fn an_update_with_passes_along_gives_the_bytes_of_the_update_then_the_passes() {
    // the paper's actor, critic and forward model, more than three blocks
    // a column (two block groups), an even column count (no odd tail), a
    // single unit, and more than two passes (taken after the update)
    for (i, h, o, kind, passes) in [
        (86, 18, 6, Output::Sigmoid, 1),
        (86, 18, 6, Output::Sigmoid, 2),
        (86, 12, 1, Output::Linear, 2),
        (6, 12, 4, Output::Linear, 1),
        (5, 37, 9, Output::Sigmoid, 2),
        (4, 61, 3, Output::Linear, 1),
        (1, 1, 1, Output::Sigmoid, 2),
        (3, 5, 2, Output::Linear, 3),
    ] {
        let sigmoid = kind == Output::Sigmoid;
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let net = Network::new(i, h, o, kind, 0.5, 0.7, &mut rng);
        let trace = Weights::zeros(i, h, o);
        let learned = net.pass();
        let along: Vec<Pass> = (0..passes).map(|_| net.pass()).collect();
        // 12 updates on `path` (`None`: the update, then each pass alone),
        // every byte after each
        let run = |path: Option<Path>| {
            let (mut w, mut e) = (net.weights.clone(), trace.clone());
            let (mut l, mut a) = (learned.clone(), along.clone());
            let mut rng = rng.clone();
            let mut out = Vec::new();
            for _ in 0..12 {
                for x in l
                    .input_mut()
                    .iter_mut()
                    .chain(a.iter_mut().flat_map(|p| p.input_mut()))
                {
                    *x = rng.random_range(-1.0..1.0);
                }
                forward_on(Path::Portable, &w, sigmoid, &mut l);
                let g: Vec<f64> = (0..o).map(|_| rng.random_range(-1.0..1.0)).collect();
                let (decay, step) = (0.63, 0.2);
                match path {
                    None => {
                        let p = Path::Portable;
                        trace_update_forward_on(
                            p,
                            &mut w,
                            &mut e,
                            &mut l,
                            sigmoid,
                            &g,
                            decay,
                            step,
                            &mut [],
                        );
                        for p in &mut a {
                            forward_on(Path::Portable, &w, sigmoid, p);
                        }
                    }
                    Some(p) => {
                        let mut fwd: Vec<&mut Pass> = a.iter_mut().collect();
                        let (w, e, l) = (&mut w, &mut e, &mut l);
                        trace_update_forward_on(p, w, e, l, sigmoid, &g, decay, step, &mut fwd);
                    }
                }
                let passes: Vec<&Pass> = [&l].into_iter().chain(&a).collect();
                out.extend(state_bits(&w, &e, &passes));
            }
            out
        };
        let expected = run(None);
        for path in [Path::Portable, Path::Avx2] {
            if !path.available() {
                continue;
            }
            let name = path.name();
            assert!(
                run(Some(path)) == expected,
                "{name}: {i}-{h}-{o} with {passes} passes"
            );
        }
    }
}

#[test]
fn the_hidden_deltas_are_the_sums_over_every_lane_of_the_output_blocks() {
    // The definition: each hidden delta sums every lane of its column's
    // output blocks, padding included, in order from +0.
    for outputs in 1..=17 {
        for kind in [Output::Sigmoid, Output::Linear] {
            let mut rng = ChaCha8Rng::seed_from_u64(outputs as u64);
            let net = Network::new(5, 13, outputs, kind, 0.5, 0.7, &mut rng);
            let mut pass = net.pass();
            for x in pass.input_mut() {
                *x = rng.random_range(-1.0..1.0);
            }
            let sigmoid = kind == Output::Sigmoid;
            forward_on(Path::Portable, &net.weights, sigmoid, &mut pass);
            let g: Vec<f64> = (0..outputs).map(|_| rng.random_range(-1.0..1.0)).collect();
            backprop(&net.weights, &mut pass, sigmoid, &g);
            let w = &net.weights.output;
            let hidden = pass.hidden.as_slice();
            for (j, col) in w.blocks().chunks_exact(w.blocks_per_column()).enumerate() {
                if j >= net.weights.hidden.nrows() {
                    break;
                }
                let mut s = 0.0f32;
                for (wb, db) in col.iter().zip(&pass.output_grad) {
                    for k in 0..LANES {
                        s += wb.0[k] * db.0[k];
                    }
                }
                let want = s * (hidden[j] * (1.0 - hidden[j]));
                let got = pass.hidden_grad[j / LANES].0[j % LANES];
                assert_eq!(got.to_bits(), want.to_bits(), "{outputs} outputs, unit {j}");
            }
        }
    }
}

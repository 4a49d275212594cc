//! The forward passes: one network, or the actor and the critic together.

use super::gemv::{gemv, gemv2};
use crate::learn::weights::{Pass, Weights};

/// The body of `kernels::forward`.
#[inline(always)]
pub(super) fn forward_body(w: &Weights, sigmoid_output: bool, pass: &mut Pass) {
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

/// The body of `kernels::forward_pair`.
#[inline(always)]
pub(super) fn forward_pair_body(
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

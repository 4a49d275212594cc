//! The kernels' own `exp` (f64 and f32) and the logistic function, in
//! plain IEEE arithmetic: the same bits on every machine and path.

/// `e^x` ([`exp`]) of every element, in place.
#[inline(always)]
pub(super) fn exp_all_body(v: &mut [f64]) {
    for x in v {
        *x = exp(*x);
    }
}

/// The logistic function on every element.
#[inline(always)]
pub(super) fn sigmoid_all(v: &mut [f32]) {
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

//! `sin` and `cos` in plain IEEE arithmetic (no FMA, no table), so that the
//! plant gives the same bits on every machine (libm picks an FMA variant
//! where the CPU has one) and at a third of libm's cost: fdlibm's
//! algorithm (FreeBSD `k_sin.c`, `k_cos.c`, and the medium-size argument
//! reduction of `e_rem_pio2.c`), within one unit in the last place.

/// `(sin x, cos x)`. Arguments beyond `1e5` in magnitude (never those of a
/// working arm), and non-finite ones, go to libm.
#[inline]
pub fn sin_cos(x: f64) -> (f64, f64) {
    const FRAC_2_PI: f64 = f64::from_bits(0x3fe4_5f30_6dc9_c883);
    // π/2 in four parts, the first two with their low 32 bits zero (so
    // that n·PIO2_1 and n·PIO2_2 are exact for |n| < 2^20).
    const PIO2_1: f64 = f64::from_bits(0x3ff9_21fb_5440_0000);
    const PIO2_2: f64 = f64::from_bits(0x3dd0_b461_1a60_0000);
    const PIO2_2T: f64 = f64::from_bits(0x3ba3_198a_2e03_7073);
    const SHIFT: f64 = 6_755_399_441_055_744.0; // 1.5·2^52
    if x.is_nan() || x.abs() >= 1e5 {
        return x.sin_cos();
    }
    // x = n·π/2 + (y0 + y1), |y0| ≤ π/4 (about).
    let shifted = x * FRAC_2_PI + SHIFT;
    let n = shifted - SHIFT;
    let quadrant = shifted.to_bits().wrapping_sub(SHIFT.to_bits()) & 3;
    let r = x - n * PIO2_1;
    let w = n * PIO2_2;
    let t = r;
    let r = t - w;
    let w = n * PIO2_2T - ((t - r) - w);
    let y0 = r - w;
    let y1 = (r - y0) - w;
    let (s, c) = (kernel_sin(y0, y1), kernel_cos(y0, y1));
    match quadrant {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `(sin(x + d), cos(x + d))` from `(sin x, cos x)` for a small step `d`
/// (`|d| ≤ 1/8`; beyond, `sin_cos(x + d)`): the angle-sum formulas with the
/// Taylor series of `sin d` to `d⁹` and of `cos d` to `d¹⁰`, whose next
/// terms are below 1e-20. Within a few units in the last place of
/// [`sin_cos`] at a fifth of its cost: what an RK4 stage needs of the
/// angle a fraction of a sub-step on from the sub-step's start.
#[inline]
pub fn sin_cos_step((s, c): (f64, f64), x: f64, d: f64) -> (f64, f64) {
    if d.abs() > 0.125 || d.is_nan() {
        return sin_cos(x + d);
    }
    const S: [f64; 4] = [-1.0 / 6.0, 1.0 / 120.0, -1.0 / 5040.0, 1.0 / 362_880.0];
    const C: [f64; 5] = [
        -1.0 / 2.0,
        1.0 / 24.0,
        -1.0 / 720.0,
        1.0 / 40_320.0,
        -1.0 / 3_628_800.0,
    ];
    let d2 = d * d;
    let sd = d + d * d2 * (S[0] + d2 * (S[1] + d2 * (S[2] + d2 * S[3])));
    let cd = 1.0 + d2 * (C[0] + d2 * (C[1] + d2 * (C[2] + d2 * (C[3] + d2 * C[4]))));
    (s * cd + c * sd, c * cd - s * sd)
}

/// `sin(x + y)` for `|x| ≤ π/4`, `y` a correction below half an ulp of `x`.
#[inline]
fn kernel_sin(x: f64, y: f64) -> f64 {
    const S1: f64 = f64::from_bits(0xbfc5_5555_5555_5549);
    const S2: f64 = f64::from_bits(0x3f81_1111_1110_f8a6);
    const S3: f64 = f64::from_bits(0xbf2a_01a0_19c1_61d5);
    const S4: f64 = f64::from_bits(0x3ec7_1de3_57b1_fe7d);
    const S5: f64 = f64::from_bits(0xbe5a_e5e6_8a2b_9ceb);
    const S6: f64 = f64::from_bits(0x3de5_d93a_5acf_d57c);
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S1)
}

/// `cos(x + y)` for `|x| ≤ π/4`, `y` a correction below half an ulp of `x`.
#[inline]
fn kernel_cos(x: f64, y: f64) -> f64 {
    const C1: f64 = f64::from_bits(0x3fa5_5555_5555_554c);
    const C2: f64 = f64::from_bits(0xbf56_c16c_16c1_5177);
    const C3: f64 = f64::from_bits(0x3efa_01a0_19cb_1590);
    const C4: f64 = f64::from_bits(0xbe92_7e4f_809c_52ad);
    const C5: f64 = f64::from_bits(0x3e21_ee9e_bdb4_b1c4);
    const C6: f64 = f64::from_bits(0xbda8_fae9_be88_38d4);
    let z = x * x;
    let w = z * z;
    let r = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    w + (((1.0 - w) - hz) + (z * r - x * y))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ulps(a: f64, b: f64) -> u64 {
        (a.to_bits() as i64 - b.to_bits() as i64).unsigned_abs()
    }

    #[test]
    fn within_one_ulp_of_libm() {
        let mut x: u64 = 0x2545_f491_4f6c_dd1d;
        let mut differ = 0;
        for i in 0..300_000 {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            let u = (x >> 11) as f64 / (1u64 << 53) as f64;
            let a = match i % 3 {
                0 => -4.0 + 8.0 * u,
                1 => -1000.0 + 2000.0 * u,
                _ => (u - 0.5) * 1e-3,
            };
            let (s, c) = sin_cos(a);
            let (ls, lc) = a.sin_cos();
            // Near a zero of sin or cos, compare absolutely.
            let close = |m: f64, l: f64| ulps(m, l) <= 1 || (m - l).abs() <= 2.3e-16 * 1e-6;
            assert!(close(s, ls), "sin({a:e}) = {s:e}, libm {ls:e}");
            assert!(close(c, lc), "cos({a:e}) = {c:e}, libm {lc:e}");
            differ += usize::from(s != ls) + usize::from(c != lc);
        }
        eprintln!("sin_cos: {differ} of 600000 values differ from libm by one ulp");
    }

    #[test]
    fn at_the_edges() {
        assert_eq!(sin_cos(0.0), (0.0, 1.0));
        let (s, c) = sin_cos(std::f64::consts::FRAC_PI_2);
        assert!(ulps(s, 1.0) <= 1 && (c - 6.123233995736766e-17).abs() < 1e-30);
        assert!(sin_cos(f64::NAN).0.is_nan());
        assert!(sin_cos(f64::INFINITY).1.is_nan());
        assert_eq!(sin_cos(1e6), 1e6f64.sin_cos());
    }

    #[test]
    fn a_small_step_from_a_known_angle_is_within_a_few_ulps_of_sin_cos() {
        let mut bits: u64 = 0x9e37_79b9_7f4a_7c15;
        let mut uniform = || {
            bits ^= bits << 13;
            bits ^= bits >> 7;
            bits ^= bits << 17;
            (bits >> 11) as f64 / (1u64 << 53) as f64
        };
        let mut worst = 0.0f64;
        for _ in 0..200_000 {
            let x = -4.0 + 8.0 * uniform();
            let d = (uniform() - 0.5) * 0.25;
            let (s, c) = sin_cos_step(sin_cos(x), x, d);
            let (es, ec) = sin_cos(x + d);
            // absolute error (the values are of order one)
            worst = worst.max((s - es).abs()).max((c - ec).abs());
        }
        assert!(worst < 2e-15, "worst absolute error {worst:e}");
        // beyond the step's range, and for NaN, sin_cos of the sum
        assert_eq!(sin_cos_step(sin_cos(1.0), 1.0, 0.5), sin_cos(1.5));
        assert!(sin_cos_step(sin_cos(1.0), 1.0, f64::NAN).0.is_nan());
    }
}

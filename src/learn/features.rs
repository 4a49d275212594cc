//! The Gaussian front end of the Gauss-Sigmoid network (Shibata & Ito):
//! one row of 1-D Gaussian receptive fields per input dimension.

use super::kernels;

/// One row: centres evenly spread over `[lo, hi]` with a common width.
#[derive(Clone, Debug, PartialEq)]
pub struct FieldRow {
    pub count: usize,
    pub lo: f64,
    pub hi: f64,
    /// Width as a multiple of the spacing between centres.
    pub width: f64,
}

impl FieldRow {
    fn spacing(&self) -> f64 {
        if self.count > 1 {
            (self.hi - self.lo) / (self.count - 1) as f64
        } else {
            self.hi - self.lo
        }
    }
}

/// Maps a state vector to receptive-field activations
/// `φ_j = exp(-½ ((x_d - c_j) / w_d)²)`.
#[derive(Clone, Debug, PartialEq)]
pub struct GaussianFeatures {
    /// For each input dimension, its row.
    rows: Vec<FieldRow>,
    /// For each row, `exp(-d²)` with `d` its centre spacing in widths.
    shrink: Vec<f64>,
    /// For each row, the constants of [`GaussianFeatures::compute`].
    consts: Vec<RowConsts>,
    len: usize,
}

/// What [`GaussianFeatures::compute`] needs of a row, computed once (the
/// same expressions, so the same values).
#[derive(Clone, Copy, Debug, PartialEq)]
struct RowConsts {
    lo: f64,
    /// The centre spacing times the width factor: one width.
    width: f64,
    /// The centre spacing in widths, `1 / width factor`.
    d: f64,
    /// `0.5 d²`.
    half_d2: f64,
    /// The last centre's index.
    last: f64,
}

/// Rows whose `exp` [`GaussianFeatures::compute`] takes in one call (the
/// paper's learner has 10).
pub const ROWS_AT_ONCE: usize = 10;

/// `x` rounded to an integer, ties to even, without a libm call (adding
/// and taking away 1.5·2^52 rounds in the current mode); beyond ±2^51, and
/// for NaN, `x` itself (the caller clamps it).
#[inline]
fn round_to_integer(x: f64) -> f64 {
    const SHIFT: f64 = 6_755_399_441_055_744.0;
    if x.abs() < 2.0e15 {
        (x + SHIFT) - SHIFT
    } else {
        x
    }
}

/// The element type [`GaussianFeatures::compute`] writes: f64, or f32 (the
/// networks' inputs), rounded from the f64 value.
pub trait Field: Copy {
    fn from_f64(v: f64) -> Self;
}

impl Field for f64 {
    fn from_f64(v: f64) -> Self {
        v
    }
}

impl Field for f32 {
    fn from_f64(v: f64) -> Self {
        v as f32
    }
}

impl GaussianFeatures {
    /// `rows[d]` is the row of input dimension `d`.
    pub fn new(rows: Vec<FieldRow>) -> Self {
        let len = rows.iter().map(|r| r.count).sum();
        let shrink = rows
            .iter()
            .map(|r| {
                let d = 1.0 / r.width;
                kernels::exp(-d * d)
            })
            .collect();
        let consts = rows
            .iter()
            .map(|r| {
                let d = 1.0 / r.width;
                RowConsts {
                    lo: r.lo,
                    width: r.spacing() * r.width,
                    d,
                    half_d2: 0.5 * d * d,
                    last: (r.count - 1) as f64,
                }
            })
            .collect();
        Self {
            rows,
            shrink,
            consts,
            len,
        }
    }

    /// Number of receptive fields (the sigmoid layer's inputs).
    pub fn len(&self) -> usize {
        self.len
    }

    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The rows, one per input dimension.
    pub fn rows(&self) -> &[FieldRow] {
        &self.rows
    }

    /// Number of input dimensions.
    pub fn inputs(&self) -> usize {
        self.rows.len()
    }

    /// Writes the activations of `x` into `out[..len]` (computed in f64).
    ///
    /// Along a row the centres are evenly spaced, so with `z_j` the distance
    /// to centre `j` in widths, `φ_{j±1} = φ_j · exp(±z_j d - d²/2)` with
    /// `d` the spacing in widths: three `exp` per row instead of one per
    /// field, walking outward from the nearest centre (where `φ` is largest,
    /// so values that underflow are truly negligible). The `exp` of up to
    /// [`ROWS_AT_ONCE`] rows are taken together (one vector kernel call).
    pub fn compute<T: Field>(&self, x: &[f64], out: &mut [T]) {
        debug_assert_eq!(x.len(), self.rows.len());
        let mut k = 0;
        let chunks = self
            .rows
            .chunks(ROWS_AT_ONCE)
            .zip(self.shrink.chunks(ROWS_AT_ONCE))
            .zip(self.consts.chunks(ROWS_AT_ONCE));
        for (((rows, shrink), consts), x) in chunks.zip(x.chunks(ROWS_AT_ONCE)) {
            // Per row: the nearest centre, and the arguments of its three exp.
            let mut nearest = [0usize; ROWS_AT_ONCE];
            let mut e = [0.0; 3 * ROWS_AT_ONCE];
            for (i, (c, &xd)) in consts.iter().zip(x).enumerate() {
                let d = c.d; // centre spacing in widths
                let z0 = (xd - c.lo) / c.width; // from centre 0
                nearest[i] = round_to_integer(z0 / d).clamp(0.0, c.last) as usize;
                let z = z0 - nearest[i] as f64 * d;
                e[3 * i] = -0.5 * z * z;
                // φ_{j+1}/φ_j = exp(z_j d - d²/2) upward, φ_{j-1}/φ_j =
                // exp(-z_j d - d²/2) downward, shrinking by exp(-d²) a step.
                e[3 * i + 1] = z * d - c.half_d2;
                e[3 * i + 2] = -z * d - c.half_d2;
            }
            kernels::exp_all(&mut e[..3 * rows.len()]);
            for (i, (row, &q)) in rows.iter().zip(shrink).enumerate() {
                let n = row.count;
                let cells = &mut out[k..k + n];
                let j0 = nearest[i];
                cells[j0] = T::from_f64(e[3 * i]);
                let (mut phi, mut ratio) = (e[3 * i], e[3 * i + 1]);
                for cell in &mut cells[j0 + 1..] {
                    phi *= ratio;
                    *cell = T::from_f64(phi);
                    ratio *= q;
                }
                let (mut phi, mut ratio) = (e[3 * i], e[3 * i + 2]);
                for cell in cells[..j0].iter_mut().rev() {
                    phi *= ratio;
                    *cell = T::from_f64(phi);
                    ratio *= q;
                }
                k += n;
            }
        }
    }
}

//! The Gaussian front end of the Gauss-Sigmoid network (Shibata & Ito):
//! one row of 1-D Gaussian receptive fields per input dimension.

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
    len: usize,
}

impl GaussianFeatures {
    /// `rows[d]` is the row of input dimension `d`.
    pub fn new(rows: Vec<FieldRow>) -> Self {
        let len = rows.iter().map(|r| r.count).sum();
        Self { rows, len }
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

    /// Writes the activations of `x` into `out[..len]`.
    ///
    /// Along a row the centres are evenly spaced, so with `z_j` the distance
    /// to centre `j` in widths, `φ_{j±1} = φ_j · exp(±z_j d - d²/2)` with
    /// `d` the spacing in widths: three `exp` per row instead of one per
    /// field, walking outward from the nearest centre (where `φ` is largest,
    /// so values that underflow are truly negligible).
    pub fn compute(&self, x: &[f64], out: &mut [f64]) {
        debug_assert_eq!(x.len(), self.rows.len());
        let mut k = 0;
        for (row, &xd) in self.rows.iter().zip(x) {
            let n = row.count;
            let spacing = row.spacing();
            let d = 1.0 / row.width; // centre spacing in widths
            let z0 = (xd - row.lo) / (spacing * row.width); // from centre 0
            let nearest = (z0 / d).round().clamp(0.0, (n - 1) as f64) as usize;
            let z = z0 - nearest as f64 * d;
            let q = (-d * d).exp();
            let cells = &mut out[k..k + n];
            cells[nearest] = (-0.5 * z * z).exp();
            // upward: φ_{j+1}/φ_j = exp(z_j d - d²/2), shrinking by q each step
            let mut ratio = (z * d - 0.5 * d * d).exp();
            for j in nearest + 1..n {
                cells[j] = cells[j - 1] * ratio;
                ratio *= q;
            }
            // downward: φ_{j-1}/φ_j = exp(-z_j d - d²/2)
            let mut ratio = (-z * d - 0.5 * d * d).exp();
            for j in (0..nearest).rev() {
                cells[j] = cells[j + 1] * ratio;
                ratio *= q;
            }
            k += n;
        }
    }
}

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

    /// Number of input dimensions.
    pub fn inputs(&self) -> usize {
        self.rows.len()
    }

    /// Writes the activations of `x` into `out[..len]`.
    pub fn compute(&self, x: &[f64], out: &mut [f64]) {
        debug_assert_eq!(x.len(), self.rows.len());
        let mut k = 0;
        for (row, &xd) in self.rows.iter().zip(x) {
            let spacing = row.spacing();
            let inv_w = 1.0 / (spacing * row.width);
            for j in 0..row.count {
                let z = (xd - (row.lo + spacing * j as f64)) * inv_w;
                out[k] = (-0.5 * z * z).exp();
                k += 1;
            }
        }
    }
}

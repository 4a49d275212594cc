//! The storage of a weight matrix: column-major, each column padded with
//! zeros to a whole number of SIMD lanes, so that the kernels work on whole
//! blocks of lanes. Outside `learn` it reads like a plain column-major
//! matrix of `rows x cols`: the padding never shows.

use std::ops::{Index, IndexMut};

use super::kernels::LANES;

/// A `rows x cols` matrix, column-major, columns padded to [`LANES`].
#[derive(Clone, Debug, PartialEq)]
pub struct Matrix {
    rows: usize,
    cols: usize,
    /// Rows rounded up to a multiple of [`LANES`]; the padding rows are 0.
    stride: usize,
    data: Vec<f64>,
}

impl Matrix {
    /// All zeros.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        let stride = rows.div_ceil(LANES) * LANES;
        Self {
            rows,
            cols,
            stride,
            data: vec![0.0; stride * cols],
        }
    }

    /// From the elements in column-major order (`values.len() == rows * cols`).
    pub fn from_column_slice(rows: usize, cols: usize, values: &[f64]) -> Self {
        assert_eq!(values.len(), rows * cols, "a {rows}x{cols} matrix");
        let mut m = Self::zeros(rows, cols);
        for (j, column) in values.chunks_exact(rows.max(1)).enumerate().take(cols) {
            m.column_mut(j).copy_from_slice(column);
        }
        m
    }

    pub fn nrows(&self) -> usize {
        self.rows
    }

    pub fn ncols(&self) -> usize {
        self.cols
    }

    /// Number of elements, `rows * cols`.
    pub fn len(&self) -> usize {
        self.rows * self.cols
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Column `j`.
    pub fn column(&self, j: usize) -> &[f64] {
        &self.data[j * self.stride..j * self.stride + self.rows]
    }

    /// Column `j`, to write.
    pub fn column_mut(&mut self, j: usize) -> &mut [f64] {
        &mut self.data[j * self.stride..j * self.stride + self.rows]
    }

    /// The elements in column-major order.
    pub fn iter(&self) -> impl Iterator<Item = &f64> + '_ {
        self.data
            .chunks_exact(self.stride.max(1))
            .flat_map(move |c| &c[..self.rows])
    }

    /// The elements in column-major order, to write.
    pub fn iter_mut(&mut self) -> impl Iterator<Item = &mut f64> + '_ {
        let rows = self.rows;
        self.data
            .chunks_exact_mut(self.stride.max(1))
            .flat_map(move |c| &mut c[..rows])
    }

    /// The elements in column-major order, as a vector.
    pub fn to_column_major(&self) -> Vec<f64> {
        self.iter().copied().collect()
    }

    /// Sets every element to `v`.
    pub fn fill(&mut self, v: f64) {
        self.iter_mut().for_each(|x| *x = v);
    }

    /// Rows of the storage, a multiple of [`LANES`].
    pub(super) fn stride(&self) -> usize {
        self.stride
    }

    /// The storage, padding included (`stride * cols` values).
    pub(super) fn padded(&self) -> &[f64] {
        &self.data
    }

    /// The storage, padding included: the caller keeps the padding 0.
    pub(super) fn padded_mut(&mut self) -> &mut [f64] {
        &mut self.data
    }
}

/// Element `(row, column)`.
impl Index<(usize, usize)> for Matrix {
    type Output = f64;
    fn index(&self, (i, j): (usize, usize)) -> &f64 {
        assert!(i < self.rows, "row {i} of {}", self.rows);
        &self.data[j * self.stride + i]
    }
}

impl IndexMut<(usize, usize)> for Matrix {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f64 {
        assert!(i < self.rows, "row {i} of {}", self.rows);
        &mut self.data[j * self.stride + i]
    }
}

/// Element `k` in column-major order.
impl Index<usize> for Matrix {
    type Output = f64;
    fn index(&self, k: usize) -> &f64 {
        &self[(k % self.rows, k / self.rows)]
    }
}

impl IndexMut<usize> for Matrix {
    fn index_mut(&mut self, k: usize) -> &mut f64 {
        let rows = self.rows;
        &mut self[(k % rows, k / rows)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_major_order_round_trips_and_the_padding_stays_zero() {
        let values: Vec<f64> = (0..5 * 3).map(|k| k as f64 + 1.0).collect();
        let mut m = Matrix::from_column_slice(5, 3, &values);
        assert_eq!(m.to_column_major(), values);
        assert_eq!(m[(1, 2)], 12.0);
        assert_eq!(m[11], 12.0);
        assert_eq!(m.column(1), &[6.0, 7.0, 8.0, 9.0, 10.0]);
        m.fill(-1.0);
        assert_eq!(m.len(), 15);
        assert_eq!(m.stride() % LANES, 0);
        let padding: Vec<f64> = m
            .padded()
            .chunks_exact(m.stride())
            .flat_map(|c| c[5..].to_vec())
            .collect();
        assert!(padding.iter().all(|&p| p == 0.0));
    }
}

//! The storage of a weight matrix: column-major, each column a whole number
//! of aligned blocks of [`LANES`] values (the rows past the last padded with
//! zeros), so that the kernels work on whole aligned vectors. Outside
//! `learn` it reads like a plain column-major `rows x cols` matrix: the
//! padding never shows. The elements are f32 (the networks' precision);
//! they convert to and from f64 exactly (checkpoints store them as f64).

use std::ops::{Index, IndexMut};

use crate::simd::{Lanes, LANES};

/// A `rows x cols` matrix, column-major, columns padded to blocks of
/// [`LANES`].
#[derive(Clone, Debug, PartialEq)]
pub struct Matrix {
    rows: usize,
    cols: usize,
    /// Blocks per column, `ceil(rows / LANES)`; the padding rows are 0.
    blocks: usize,
    data: Vec<Lanes>,
}

impl Matrix {
    /// All zeros.
    pub fn zeros(rows: usize, cols: usize) -> Self {
        let blocks = rows.div_ceil(LANES);
        Self {
            rows,
            cols,
            blocks,
            data: vec![Lanes::default(); blocks * cols],
        }
    }

    /// From the elements in column-major order (`values.len() == rows * cols`),
    /// each rounded to f32 (exact for values that came from
    /// [`Matrix::to_column_major`]).
    pub fn from_column_slice(rows: usize, cols: usize, values: &[f64]) -> Self {
        assert_eq!(values.len(), rows * cols, "a {rows}x{cols} matrix");
        let mut m = Self::zeros(rows, cols);
        for (x, v) in m.iter_mut().zip(values) {
            *x = *v as f32;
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

    /// The elements of column `j`.
    pub fn column(&self, j: usize) -> impl Iterator<Item = &f32> + '_ {
        self.data[j * self.blocks..(j + 1) * self.blocks]
            .iter()
            .flat_map(|b| &b.0)
            .take(self.rows)
    }

    /// The elements in column-major order.
    pub fn iter(&self) -> impl Iterator<Item = &f32> + '_ {
        (0..self.cols).flat_map(move |j| self.column(j))
    }

    /// The elements in column-major order, to write.
    pub fn iter_mut(&mut self) -> impl Iterator<Item = &mut f32> + '_ {
        let rows = self.rows;
        self.data
            .chunks_exact_mut(self.blocks.max(1))
            .flat_map(move |c| c.iter_mut().flat_map(|b| &mut b.0).take(rows))
    }

    /// The elements in column-major order, as a vector of f64 (exact).
    pub fn to_column_major(&self) -> Vec<f64> {
        self.iter().map(|&x| f64::from(x)).collect()
    }

    /// Sets every element to `v`.
    pub fn fill(&mut self, v: f32) {
        self.iter_mut().for_each(|x| *x = v);
    }

    /// Blocks per column.
    pub(super) fn blocks_per_column(&self) -> usize {
        self.blocks
    }

    /// The storage, padding included (`blocks_per_column * cols` blocks).
    pub(super) fn blocks(&self) -> &[Lanes] {
        &self.data
    }

    /// The storage, padding included: the caller keeps the padding 0.
    pub(super) fn blocks_mut(&mut self) -> &mut [Lanes] {
        &mut self.data
    }
}

/// Element `(row, column)`.
impl Index<(usize, usize)> for Matrix {
    type Output = f32;
    fn index(&self, (i, j): (usize, usize)) -> &f32 {
        assert!(i < self.rows, "row {i} of {}", self.rows);
        &self.data[j * self.blocks + i / LANES].0[i % LANES]
    }
}

impl IndexMut<(usize, usize)> for Matrix {
    fn index_mut(&mut self, (i, j): (usize, usize)) -> &mut f32 {
        assert!(i < self.rows, "row {i} of {}", self.rows);
        &mut self.data[j * self.blocks + i / LANES].0[i % LANES]
    }
}

/// Element `k` in column-major order.
impl Index<usize> for Matrix {
    type Output = f32;
    fn index(&self, k: usize) -> &f32 {
        &self[(k % self.rows, k / self.rows)]
    }
}

impl IndexMut<usize> for Matrix {
    fn index_mut(&mut self, k: usize) -> &mut f32 {
        let rows = self.rows;
        &mut self[(k % rows, k / rows)]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn column_major_order_round_trips_and_the_padding_stays_zero() {
        let rows = LANES + 3;
        let values: Vec<f64> = (0..rows * 3).map(|k| k as f64 + 1.0).collect();
        let mut m = Matrix::from_column_slice(rows, 3, &values);
        assert_eq!(m.to_column_major(), values);
        assert_eq!(m[(1, 2)], (2 * rows + 2) as f32);
        assert_eq!(m[2 * rows + 1], (2 * rows + 2) as f32);
        assert_eq!(
            m.column(1).copied().collect::<Vec<_>>(),
            (rows + 1..=2 * rows).map(|v| v as f32).collect::<Vec<_>>()
        );
        m.fill(-1.0);
        assert_eq!(m.len(), rows * 3);
        assert_eq!(m.blocks().len(), 2 * 3);
        let padding: Vec<f32> = m
            .blocks()
            .chunks_exact(2)
            .flat_map(|c| c[1].0[3..].to_vec())
            .collect();
        assert!(padding.iter().all(|&p| p == 0.0));
        assert_eq!(
            m.blocks().as_ptr() as usize % std::mem::align_of::<Lanes>(),
            0
        );
    }

    #[test]
    fn f32_elements_round_trip_through_f64_exactly() {
        let values = [0.1f32, -1.0e-30, 3.4e38, 1.0 / 3.0, -0.0];
        let wide: Vec<f64> = values.iter().map(|&v| f64::from(v)).collect();
        let m = Matrix::from_column_slice(5, 1, &wide);
        assert_eq!(m.to_column_major(), wide);
        let bits: Vec<u32> = m.iter().map(|v| v.to_bits()).collect();
        assert_eq!(bits, values.map(f32::to_bits));
    }
}

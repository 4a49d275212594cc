//! The networks' unit of work: an aligned block of f32 lanes.

/// Lanes of the widest path (AVX2: 8 × f32). Weight columns are stored in
/// aligned blocks of this many rows, and the kernels work in whole blocks
/// on every path.
pub const LANES: usize = 8;

/// One aligned block of [`LANES`] values: the unit of the kernels (one
/// AVX2 register, two SSE2 registers).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[repr(C, align(32))]
pub struct Lanes(pub [f32; LANES]);

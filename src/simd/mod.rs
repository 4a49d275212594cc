//! The CPU paths and the lane types the numerical code shares: which path
//! runs (AVX2 when the CPU has it, unless [`SIMD_VARIABLE`] says otherwise:
//! [`path`], [`check_env`]) and the blocks of lanes its kernels work on
//! ([`Lanes`] for the networks' f32, [`Quad`] for four f64 side by side).
//!
//! Every path gives the same bytes: a lane type's operations are the same
//! IEEE operations lane by lane, unfused, whichever path compiles them.
//! This module imports nothing else of the crate; `learn` and
//! `experiment` build their kernels on it.

mod lanes;
mod path;
mod quad;

pub use lanes::{Lanes, LANES};
pub use path::{
    check_env, choice_from_env, parse_choice, path, resolve, Choice, Path, SIMD_VALUES,
    SIMD_VARIABLE,
};
#[cfg(target_arch = "x86_64")]
pub(crate) use quad::Avx;
pub(crate) use quad::{F64x4, Quad, QUAD};

//! Four f64 lanes side by side: plain arrays on the portable path, one
//! AVX register on the AVX2 path (the minimum-jerk fit's candidates).

/// Lanes of a [`Quad`] (one AVX2 register of f64).
pub const QUAD: usize = 4;

/// One value per lane of a [`Quad`].
pub type F64x4 = [f64; QUAD];

/// Four f64 lanes and the IEEE operations on them, lane by lane, unfused:
/// every implementation gives the same bytes.
pub trait Quad: Copy {
    fn splat(x: f64) -> Self;
    fn load(x: F64x4) -> Self;
    fn store(self) -> F64x4;
    fn add(self, y: Self) -> Self;
    fn sub(self, y: Self) -> Self;
    fn mul(self, y: Self) -> Self;
    fn div(self, y: Self) -> Self;
    fn neg(self) -> Self;
}

/// The binary operations of a [`Quad`] implementation, lane by lane: on
/// arrays by an operator, on AVX registers by an intrinsic.
macro_rules! binary {
    (array: $($name:ident => $op:tt),*) => {
        $(
            #[inline(always)]
            fn $name(self, y: Self) -> Self {
                std::array::from_fn(|k| self[k] $op y[k])
            }
        )*
    };
    (avx: $($name:ident => $op:ident),*) => {
        $(
            #[inline(always)]
            fn $name(self, y: Self) -> Self {
                Avx(unsafe { $op(self.0, y.0) })
            }
        )*
    };
}

/// The portable lanes: plain arrays.
impl Quad for F64x4 {
    #[inline(always)]
    fn splat(x: f64) -> Self {
        [x; QUAD]
    }
    #[inline(always)]
    fn load(x: F64x4) -> Self {
        x
    }
    #[inline(always)]
    fn store(self) -> F64x4 {
        self
    }
    binary!(array: add => +, sub => -, mul => *, div => /);
    #[inline(always)]
    fn neg(self) -> Self {
        self.map(|x| -x)
    }
}

#[cfg(target_arch = "x86_64")]
pub use avx::Avx;

#[cfg(target_arch = "x86_64")]
mod avx {
    use std::arch::x86_64::*;

    use super::{F64x4, Quad};

    /// The AVX lanes of one 256-bit register. Used only inside the AVX2
    /// path, where the CPU has the instructions (checked by the caller that
    /// chooses the path: `min_jerk_fit_on`, the only user).
    #[derive(Clone, Copy)]
    pub struct Avx(__m256d);

    // SAFETY (every method): the intrinsics need AVX, which the only
    // caller's path has checked; loads and stores go through `[f64; 4]`.
    impl Quad for Avx {
        #[inline(always)]
        fn splat(x: f64) -> Self {
            Avx(unsafe { _mm256_set1_pd(x) })
        }
        #[inline(always)]
        fn load(x: F64x4) -> Self {
            Avx(unsafe { _mm256_set_pd(x[3], x[2], x[1], x[0]) })
        }
        #[inline(always)]
        fn store(self) -> F64x4 {
            let mut out = [0.0; 4];
            unsafe { _mm256_storeu_pd(out.as_mut_ptr(), self.0) };
            out
        }
        binary!(avx: add => _mm256_add_pd, sub => _mm256_sub_pd, mul => _mm256_mul_pd, div => _mm256_div_pd);
        #[inline(always)]
        fn neg(self) -> Self {
            Avx(unsafe { _mm256_xor_pd(self.0, _mm256_set1_pd(-0.0)) })
        }
    }
}

//! Six mono- and bi-articular muscles with activation-dependent stiffness,
//! viscosity and rest length (paper eq. 1-8).

use nalgebra::{SMatrix, SVector, Vector2};

/// Muscle activations `u ∈ [0,1]⁶`: 1/2 shoulder flexor/extensor,
/// 3/4 elbow flexor/extensor, 5/6 bi-articular flexor/extensor.
pub type Activation = SVector<f64, 6>;
/// Muscle tensions, N.
pub type Tension = SVector<f64, 6>;
/// Muscle Jacobian `G` (6x2), `dl = G dθ` (paper eq. 8).
pub type MuscleJacobian = SMatrix<f64, 6, 2>;

/// Short names of the six muscles, in order.
pub const MUSCLE_NAMES: [&str; 6] = [
    "shoulder flexor",
    "shoulder extensor",
    "elbow flexor",
    "elbow extensor",
    "biarticular flexor",
    "biarticular extensor",
];

/// Parameters of the muscle model (paper eq. 2-5 and the moment arms of eq. 8).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MuscleParams {
    /// Moment arms `d1..d8`, m: `d1, d2` shoulder monoarticular, `d3, d4`
    /// elbow monoarticular, `d5, d6` bi-articular at the shoulder, `d7, d8`
    /// bi-articular at the elbow.
    pub moment_arms: [f64; 8],
    /// `k0`, N/m.
    pub stiffness_base: f64,
    /// `k`, N/m per unit activation.
    pub stiffness_gain: f64,
    /// `b0`, N s/m.
    pub viscosity_base: f64,
    /// `b`, N s/m per unit activation.
    pub viscosity_gain: f64,
    /// `r`, m of rest-length shortening per unit activation.
    pub rest_length_gain: f64,
}

impl MuscleParams {
    /// The constant muscle Jacobian `G` of paper eq. 8.
    pub fn jacobian(&self) -> MuscleJacobian {
        let d = &self.moment_arms;
        MuscleJacobian::from_row_slice(&[
            -d[0], 0.0, //
            d[1], 0.0, //
            0.0, -d[2], //
            0.0, d[3], //
            -d[4], -d[6], //
            d[5], d[7],
        ])
    }

    /// Muscle tensions, pull-only (paper eq. 1-5):
    /// `T_i = max(0, K_i ((G(θ-θ_ref))_i + r u_i) + B_i (G θ̇)_i)`, where
    /// `stretch = G(θ-θ_ref)` and `stretch_rate = G θ̇`.
    #[inline]
    pub fn tension(
        &self,
        stretch: &SVector<f64, 6>,
        stretch_rate: &SVector<f64, 6>,
        u: &Activation,
    ) -> Tension {
        Tension::from_fn(|i, _| {
            let k = self.stiffness_base + self.stiffness_gain * u[i];
            let b = self.viscosity_base + self.viscosity_gain * u[i];
            (k * (stretch[i] + self.rest_length_gain * u[i]) + b * stretch_rate[i]).max(0.0)
        })
    }
}

/// Joint torques from muscle tensions, `τ = -Gᵀ T` (paper eq. 7).
#[inline]
pub fn joint_torque(jacobian: &MuscleJacobian, tension: &Tension) -> Vector2<f64> {
    -(jacobian.transpose() * tension)
}

//! A force field at the hand (docs/MODEL.md section 7): `F = B v`, `v = J(θ) θ̇`
//! the hand velocity, and the joint torque `J(θ)ᵀ F` it adds to the
//! muscles' (inside every RK4 evaluation, see [`super::Plant`]).

use nalgebra::{Matrix2, Vector2};
use serde::{Deserialize, Serialize};

use super::arm::{ArmParams, ArmState};
use super::trig::sin_cos;

/// The force field of a task (`task.force_field` of a preset), N s/m.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub enum ForceField {
    /// No field.
    #[default]
    Off,
    /// A curl field `B = b [[0, 1], [-1, 0]]`: `F = b (v_y, -v_x)`,
    /// clockwise of the velocity for `b > 0`; it does no work.
    Curl(f64),
    /// A viscous field `F = B v`, `B` given row by row `[[b11, b12], [b21, b22]]`.
    Viscous(#[serde(with = "rows")] [[f64; 2]; 2]),
}

/// A 2x2 matrix as the list of its rows, `[[b11, b12], [b21, b22]]` (serde
/// writes fixed-size arrays as tuples).
mod rows {
    use serde::de::Error;
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(m: &[[f64; 2]; 2], s: S) -> Result<S::Ok, S::Error> {
        s.collect_seq(m.iter().map(|row| row.to_vec()))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<[[f64; 2]; 2], D::Error> {
        let rows = Vec::<Vec<f64>>::deserialize(d)?;
        match rows.as_slice() {
            [a, b] if a.len() == 2 && b.len() == 2 => Ok([[a[0], a[1]], [b[0], b[1]]]),
            _ => Err(D::Error::custom(
                "a viscous field is two rows of two numbers, [[b11, b12], [b21, b22]]",
            )),
        }
    }
}

impl ForceField {
    /// `true` for [`ForceField::Off`].
    pub fn is_off(&self) -> bool {
        *self == ForceField::Off
    }

    /// The matrix `B` (`None` when off).
    pub fn matrix(&self) -> Option<Matrix2<f64>> {
        match *self {
            ForceField::Off => None,
            ForceField::Curl(b) => Some(Matrix2::new(0.0, b, -b, 0.0)),
            ForceField::Viscous(m) => Some(Matrix2::new(m[0][0], m[0][1], m[1][0], m[1][1])),
        }
    }

    /// The coefficients of `B` (none when off).
    pub fn coefficients(&self) -> Vec<f64> {
        self.matrix()
            .map(|m| m.iter().copied().collect())
            .unwrap_or_default()
    }
}

impl ArmParams {
    /// The kinematic Jacobian `J(θ)` of the hand, `ẋ = J θ̇`.
    pub fn hand_jacobian(&self, angle: &Vector2<f64>) -> Matrix2<f64> {
        let (l1, l2) = (self.upper_arm.length, self.forearm.length);
        let (s1, c1) = sin_cos(angle[0]);
        let (s12, c12) = sin_cos(angle[0] + angle[1]);
        Matrix2::new(-l1 * s1 - l2 * s12, -l2 * s12, l1 * c1 + l2 * c12, l2 * c12)
    }

    /// The joint torque `J(θ)ᵀ B J(θ) θ̇` of the field `B` at `state`.
    #[inline]
    pub fn field_torque(&self, state: &ArmState, field: &Matrix2<f64>) -> Vector2<f64> {
        let j = self.hand_jacobian(&state.angle);
        j.transpose() * (field * (j * state.velocity))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::sim::LinkParams;

    fn arm() -> ArmParams {
        let link = |mass, centre_of_mass, inertia| LinkParams {
            mass,
            length: 0.35,
            centre_of_mass,
            inertia,
        };
        ArmParams {
            upper_arm: link(1.59, 0.18, 1.63e-2),
            forearm: link(1.44, 0.21, 1.64e-2),
        }
    }

    /// θ = (0.3, 1.6) rad, θ̇ = (1, -2) rad/s, b = 13 N s/m, by hand:
    /// sin 0.3 = 0.295520, cos 0.3 = 0.955336, sin 1.9 = 0.946300,
    /// cos 1.9 = -0.323290, so with l1 = l2 = 0.35 m
    /// J = [[-0.434637, -0.331205], [0.221216, -0.113151]],
    /// v = J θ̇ = (0.227773, 0.447519) m/s,
    /// F = b (v_y, -v_x) = (5.817749, -2.961048) N,
    /// Jᵀ F = (-3.183642, -1.591821) N m.
    #[test]
    fn the_curl_torque_matches_a_hand_computed_case() {
        let arm = arm();
        let state = ArmState {
            angle: Vector2::new(0.3, 1.6),
            velocity: Vector2::new(1.0, -2.0),
        };
        let j = arm.hand_jacobian(&state.angle);
        let want_j = Matrix2::new(-0.434637, -0.331205, 0.221216, -0.113151);
        assert!((j - want_j).abs().max() < 1e-6, "{j}");
        let v = j * state.velocity;
        assert!((v - Vector2::new(0.227773, 0.447519)).abs().max() < 1e-6);
        assert!((v - arm.hand_velocity(&state)).abs().max() < 1e-15);
        let b = ForceField::Curl(13.0).matrix().unwrap();
        let f = b * v;
        assert!((f - Vector2::new(5.817749, -2.961048)).abs().max() < 1e-6);
        let tau = arm.field_torque(&state, &b);
        assert!(
            (tau - Vector2::new(-3.183642, -1.591821)).abs().max() < 1e-6,
            "{tau}"
        );
    }

    #[test]
    fn a_curl_is_the_viscous_field_of_its_matrix_and_off_has_none() {
        let b = 13.0;
        assert_eq!(
            ForceField::Curl(b).matrix(),
            ForceField::Viscous([[0.0, b], [-b, 0.0]]).matrix()
        );
        assert_eq!(ForceField::Off.matrix(), None);
        assert!(ForceField::Off.is_off() && ForceField::default().is_off());
        assert_eq!(
            ForceField::Viscous([[1.0, 2.0], [3.0, 4.0]]).matrix(),
            Some(Matrix2::new(1.0, 2.0, 3.0, 4.0))
        );
    }
}

//! Rigid two-link arm in the horizontal plane (paper eq. 11-12, Table I).

use nalgebra::{Matrix2, Vector2};

use super::trig::sin_cos;

/// Mass properties of one link.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinkParams {
    /// Mass, kg.
    pub mass: f64,
    /// Length from joint to joint (or to the hand), m.
    pub length: f64,
    /// Distance from the proximal joint to the centre of mass, m.
    pub centre_of_mass: f64,
    /// Moment of inertia about the centre of mass, kg m².
    pub inertia: f64,
}

/// The two links: upper arm (shoulder to elbow) and forearm (elbow to hand).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmParams {
    pub upper_arm: LinkParams,
    pub forearm: LinkParams,
}

/// Joint state `q = (θ1, θ2, θ̇1, θ̇2)`: `θ1` is the upper-arm angle from +x,
/// `θ2` the elbow angle relative to the upper arm.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ArmState {
    pub angle: Vector2<f64>,
    pub velocity: Vector2<f64>,
}

impl ArmState {
    /// At rest in the given posture.
    pub fn at_rest(angle: Vector2<f64>) -> Self {
        Self {
            angle,
            velocity: Vector2::zeros(),
        }
    }

    /// `true` when all four components are finite.
    pub fn is_finite(&self) -> bool {
        self.angle
            .iter()
            .chain(self.velocity.iter())
            .all(|v| v.is_finite())
    }

    /// The state as `[θ1, θ2, θ̇1, θ̇2]`.
    pub fn to_array(&self) -> [f64; 4] {
        [
            self.angle[0],
            self.angle[1],
            self.velocity[0],
            self.velocity[1],
        ]
    }

    /// Inverse of [`ArmState::to_array`].
    pub fn from_array(q: [f64; 4]) -> Self {
        Self {
            angle: Vector2::new(q[0], q[1]),
            velocity: Vector2::new(q[2], q[3]),
        }
    }
}

impl ArmParams {
    /// Hand position `(x, y)` for joint angles `θ` (forward kinematics).
    pub fn hand(&self, angle: &Vector2<f64>) -> Vector2<f64> {
        let (l1, l2) = (self.upper_arm.length, self.forearm.length);
        let (s1, c1) = sin_cos(angle[0]);
        let (s12, c12) = sin_cos(angle[0] + angle[1]);
        Vector2::new(l1 * c1 + l2 * c12, l1 * s1 + l2 * s12)
    }

    /// Elbow position for joint angles `θ`.
    pub fn elbow(&self, angle: &Vector2<f64>) -> Vector2<f64> {
        let l1 = self.upper_arm.length;
        let (s1, c1) = sin_cos(angle[0]);
        Vector2::new(l1 * c1, l1 * s1)
    }

    /// Hand velocity for a joint state (the kinematic Jacobian times `θ̇`).
    pub fn hand_velocity(&self, state: &ArmState) -> Vector2<f64> {
        let (l1, l2) = (self.upper_arm.length, self.forearm.length);
        let (t1, t12) = (state.angle[0], state.angle[0] + state.angle[1]);
        let (w1, w2) = (state.velocity[0], state.velocity[1]);
        let ((s1, c1), (s12, c12)) = (sin_cos(t1), sin_cos(t12));
        Vector2::new(
            -l1 * s1 * w1 - l2 * s12 * (w1 + w2),
            l1 * c1 * w1 + l2 * c12 * (w1 + w2),
        )
    }

    /// Distance range of the hand from the shoulder, `(|l1 - l2|, l1 + l2)`.
    pub fn reach_annulus(&self) -> (f64, f64) {
        let (l1, l2) = (self.upper_arm.length, self.forearm.length);
        ((l1 - l2).abs(), l1 + l2)
    }

    /// Joint angles that put the hand at `hand`, on the elbow-positive branch
    /// (`0 < θ2 < π`); `None` if the point is outside the reachable annulus.
    pub fn inverse_kinematics(&self, hand: &Vector2<f64>) -> Option<Vector2<f64>> {
        let (l1, l2) = (self.upper_arm.length, self.forearm.length);
        let r2 = hand.norm_squared();
        let cos2 = (r2 - l1 * l1 - l2 * l2) / (2.0 * l1 * l2);
        if !(cos2 > -1.0 && cos2 < 1.0) {
            return None;
        }
        let theta2 = cos2.acos();
        let theta1 = hand[1].atan2(hand[0]) - (l2 * theta2.sin()).atan2(l1 + l2 * theta2.cos());
        Some(Vector2::new(theta1, theta2))
    }

    /// Inertia matrix `M(θ2)` (paper eq. 12).
    pub fn mass_matrix(&self, theta2: f64) -> Matrix2<f64> {
        self.mass_matrix_at(sin_cos(theta2).1)
    }

    /// [`ArmParams::mass_matrix`] from `cos θ2`.
    #[inline]
    fn mass_matrix_at(&self, c: f64) -> Matrix2<f64> {
        let (u, f) = (&self.upper_arm, &self.forearm);
        let (l1, s1, s2) = (u.length, u.centre_of_mass, f.centre_of_mass);
        let m11 = u.mass * s1 * s1
            + u.inertia
            + f.mass * (l1 * l1 + s2 * s2 + 2.0 * l1 * s2 * c)
            + f.inertia;
        let m12 = f.mass * (s2 * s2 + l1 * s2 * c) + f.inertia;
        let m22 = f.mass * s2 * s2 + f.inertia;
        Matrix2::new(m11, m12, m12, m22)
    }

    /// Velocity-product torques (Coriolis and centrifugal) of paper eq. 11,
    /// with `h = -m2 l1 s2 sin θ2`.
    pub fn velocity_torques(&self, state: &ArmState) -> Vector2<f64> {
        self.velocity_torques_at(state, sin_cos(state.angle[1]).0)
    }

    /// [`ArmParams::velocity_torques`] from `sin θ2`.
    #[inline]
    fn velocity_torques_at(&self, state: &ArmState, sin2: f64) -> Vector2<f64> {
        let h = -self.forearm.mass * self.upper_arm.length * self.forearm.centre_of_mass * sin2;
        let (w1, w2) = (state.velocity[0], state.velocity[1]);
        Vector2::new(h * w2 * w2 + 2.0 * h * w1 * w2, -h * w1 * w1)
    }

    /// Joint accelerations under joint torques `τ`: solves eq. 11 for `θ̈`.
    #[inline]
    pub fn acceleration(&self, state: &ArmState, torque: &Vector2<f64>) -> Vector2<f64> {
        self.acceleration_at(state, torque, sin_cos(state.angle[1]))
    }

    /// [`ArmParams::acceleration`] from `(sin θ2, cos θ2)`.
    #[inline]
    pub fn acceleration_at(
        &self,
        state: &ArmState,
        torque: &Vector2<f64>,
        (sin2, cos2): (f64, f64),
    ) -> Vector2<f64> {
        let m = self.mass_matrix_at(cos2);
        let rhs = torque - self.velocity_torques_at(state, sin2);
        // M is symmetric positive definite: solve the 2x2 system directly.
        let det = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
        Vector2::new(
            (m[(1, 1)] * rhs[0] - m[(0, 1)] * rhs[1]) / det,
            (m[(0, 0)] * rhs[1] - m[(1, 0)] * rhs[0]) / det,
        )
    }

    /// Kinetic energy `½ θ̇ᵀ M θ̇`, J.
    pub fn kinetic_energy(&self, state: &ArmState) -> f64 {
        0.5 * state
            .velocity
            .dot(&(self.mass_matrix(state.angle[1]) * state.velocity))
    }
}

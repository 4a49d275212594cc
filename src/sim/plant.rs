//! The plant: arm plus muscles under a zero-order-hold command, integrated
//! with classic RK4 (docs/MODEL.md section 1).

use nalgebra::{Matrix2, Vector2};

use super::arm::{ArmParams, ArmState};
use super::field::ForceField;
use super::muscle::{joint_torque, Activation, MuscleJacobian, MuscleParams, Tension};
use super::trig::{sin_cos, sin_cos_step};

/// Everything needed to advance the arm by one control step. Plain `Copy`
/// data; the Jacobian is derived once from the muscle parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Plant {
    pub arm: ArmParams,
    pub muscles: MuscleParams,
    /// Reference posture `θ_ref`: muscle lengths are measured from here.
    pub reference_posture: Vector2<f64>,
    /// Control step, s (the command is held constant over it).
    pub dt: f64,
    /// RK4 sub-steps per control step.
    pub substeps: u32,
    /// A sub-step in which a muscle goes slack or taut (the `max(0, ·)`
    /// kink, where RK4 loses its order) is redone in this many pieces.
    pub kink_refinement: u32,
    /// The force field `B` at the hand (`None`: no field): its torque
    /// `J(θ)ᵀ B J(θ) θ̇` is part of every RK4 evaluation (docs/MODEL.md 7).
    pub field: Option<Matrix2<f64>>,
    jacobian: MuscleJacobian,
}

/// The coefficients of each muscle under a constant command: `K_i`, `B_i`
/// and the rest-length shortening `r u_i` (paper eq. 2-4).
#[derive(Clone, Copy, Debug)]
struct Drive {
    stiffness: [f64; 6],
    viscosity: [f64; 6],
    rest_shortening: [f64; 6],
}

/// Time derivative of the state: `(θ̇, θ̈)`.
#[derive(Clone, Copy, Debug)]
struct Derivative {
    angle: Vector2<f64>,
    velocity: Vector2<f64>,
}

impl Plant {
    pub fn new(
        arm: ArmParams,
        muscles: MuscleParams,
        reference_posture: Vector2<f64>,
        dt: f64,
        substeps: u32,
        kink_refinement: u32,
    ) -> Self {
        Self {
            arm,
            muscles,
            reference_posture,
            dt,
            substeps,
            kink_refinement,
            field: None,
            jacobian: muscles.jacobian(),
        }
    }

    /// The plant with the force field `field` at the hand (`Off`: none).
    pub fn with_field(self, field: ForceField) -> Self {
        Self {
            field: field.matrix(),
            ..self
        }
    }

    /// The muscle Jacobian `G`.
    pub fn jacobian(&self) -> &MuscleJacobian {
        &self.jacobian
    }

    /// Muscle tensions at `state` under activation `u` (paper eq. 1-5).
    #[inline]
    pub fn tension(&self, state: &ArmState, u: &Activation) -> Tension {
        Tension::from(self.pulls(&self.drive(u), state).map(|p| p.max(0.0)))
    }

    /// Joint torques the muscles produce at `state` under `u` (paper eq. 7);
    /// the force field's, if any, is not included ([`Plant::field_torque`]).
    #[inline]
    pub fn torque(&self, state: &ArmState, u: &Activation) -> Vector2<f64> {
        joint_torque(&self.jacobian, &self.tension(state, u))
    }

    /// The joint torque of the force field at `state` (zero without one).
    pub fn field_torque(&self, state: &ArmState) -> Vector2<f64> {
        self.field
            .map_or_else(Vector2::zeros, |b| self.arm.field_torque(state, &b))
    }

    /// The per-muscle coefficients of eq. 2-4 under the command `u`, which
    /// a control step holds constant.
    #[inline]
    fn drive(&self, u: &Activation) -> Drive {
        let m = &self.muscles;
        Drive {
            stiffness: std::array::from_fn(|i| m.stiffness_base + m.stiffness_gain * u[i]),
            viscosity: std::array::from_fn(|i| m.viscosity_base + m.viscosity_gain * u[i]),
            rest_shortening: std::array::from_fn(|i| m.rest_length_gain * u[i]),
        }
    }

    /// The muscles' pulls before the pull-only clamp,
    /// `K_i ((G(θ-θ_ref))_i + r u_i) + B_i (G θ̇)_i` (eq. 1, [`MuscleParams::tension`]).
    #[inline]
    fn pulls(&self, d: &Drive, state: &ArmState) -> [f64; 6] {
        let stretch = self.jacobian * (state.angle - self.reference_posture);
        let rate = self.jacobian * state.velocity;
        std::array::from_fn(|i| {
            d.stiffness[i] * (stretch[i] + d.rest_shortening[i]) + d.viscosity[i] * rate[i]
        })
    }

    /// `(θ̇, θ̈)` at `state`, from its pulls.
    #[inline(always)]
    fn derivative(&self, state: &ArmState, pulls: &[f64; 6], elbow: (f64, f64)) -> Derivative {
        let tension = Tension::from(pulls.map(|p| p.max(0.0)));
        let mut torque = joint_torque(&self.jacobian, &tension);
        if let Some(field) = &self.field {
            torque += self.arm.field_torque(state, field);
        }
        Derivative {
            angle: state.velocity,
            velocity: self.arm.acceleration_at(state, &torque, elbow),
        }
    }

    /// One classic RK4 step of length `h` under a constant command.
    pub fn rk4(&self, s: &ArmState, u: &Activation, h: f64) -> ArmState {
        let d = self.drive(u);
        self.rk4_from(&d, s, &self.pulls(&d, s), h, sin_cos(s.angle[1]))
            .0
    }

    /// [`Plant::rk4`] from the pulls at `s` (the first stage's) and `elbow`,
    /// the sine and cosine of its elbow angle; also gives the end state's.
    /// Each stage's are the angle-sum formulas from `elbow`
    /// ([`sin_cos_step`]), so a sub-step takes no `sin_cos` of its own.
    #[inline(always)]
    fn rk4_from(
        &self,
        d: &Drive,
        s: &ArmState,
        pulls: &[f64; 6],
        h: f64,
        elbow: (f64, f64),
    ) -> (ArmState, (f64, f64)) {
        let k1 = self.derivative(s, pulls, elbow);
        let k2 = self.stage(d, s, &k1, h * 0.5, elbow);
        let k3 = self.stage(d, s, &k2, h * 0.5, elbow);
        let k4 = self.stage(d, s, &k3, h, elbow);
        let sixth = h / 6.0;
        let turn = (k1.angle + (k2.angle + k3.angle) * 2.0 + k4.angle) * sixth;
        let end = ArmState {
            angle: s.angle + turn,
            velocity: s.velocity
                + (k1.velocity + (k2.velocity + k3.velocity) * 2.0 + k4.velocity) * sixth,
        };
        (end, sin_cos_step(elbow, s.angle[1], turn[1]))
    }

    /// The derivative at `s + hf·k` (an RK4 stage), from `elbow`, the
    /// sine and cosine of `s`'s elbow angle.
    #[inline(always)]
    fn stage(
        &self,
        d: &Drive,
        s: &ArmState,
        k: &Derivative,
        hf: f64,
        elbow: (f64, f64),
    ) -> Derivative {
        let q = ArmState {
            angle: s.angle + k.angle * hf,
            velocity: s.velocity + k.velocity * hf,
        };
        let trig = sin_cos_step(elbow, s.angle[1], k.angle[1] * hf);
        self.derivative(&q, &self.pulls(d, &q), trig)
    }

    /// Which muscles are slack (their unclamped tension is negative), as bits.
    #[inline]
    fn slack_pattern(pulls: &[f64; 6]) -> u8 {
        (0..6).fold(0u8, |bits, i| bits | (u8::from(pulls[i] < 0.0) << i))
    }

    /// Advances the arm by one control step `dt` with the command `u` held
    /// constant (zero-order hold), in `substeps` RK4 sub-steps; a sub-step
    /// across which a muscle goes slack or taut is redone in
    /// `kink_refinement` pieces. (The pulls at the end of a sub-step give
    /// both its slack pattern and the next sub-step's first stage.)
    pub fn step(&self, state: &ArmState, u: &Activation) -> ArmState {
        self.step_with_tension(state, u).0
    }

    /// [`Plant::step`], also giving the tensions at `state` under `u`
    /// (computed once: the first RK4 stage's pulls, clamped).
    pub fn step_with_tension(&self, state: &ArmState, u: &Activation) -> (ArmState, Tension) {
        let h = self.dt / f64::from(self.substeps);
        let d = self.drive(u);
        let mut s = *state;
        let mut pulls = self.pulls(&d, &s);
        let tension = Tension::from(pulls.map(|p| p.max(0.0)));
        let mut pattern = Self::slack_pattern(&pulls);
        // Once a control step, then carried from sub-step to sub-step.
        let mut elbow = sin_cos(s.angle[1]);
        for _ in 0..self.substeps {
            let (next, next_elbow) = self.rk4_from(&d, &s, &pulls, h, elbow);
            let next_pulls = self.pulls(&d, &next);
            let next_pattern = Self::slack_pattern(&next_pulls);
            if next_pattern == pattern || self.kink_refinement <= 1 {
                (s, elbow) = (next, next_elbow);
                pulls = next_pulls;
            } else {
                let hr = h / f64::from(self.kink_refinement);
                for _ in 0..self.kink_refinement {
                    (s, elbow) = self.rk4_from(&d, &s, &self.pulls(&d, &s), hr, elbow);
                }
                pulls = self.pulls(&d, &s);
            }
            pattern = next_pattern;
        }
        (s, tension)
    }

    /// Mechanical energy: kinetic plus the elastic energy of the stretched
    /// muscles, `Σ ½ K_i max(0, x_i)²` with `x_i` the stretch beyond the
    /// activation-dependent rest length. Under a constant command it never
    /// grows: the viscosity and slackening only take energy out.
    pub fn energy(&self, state: &ArmState, u: &Activation) -> f64 {
        let stretch = self.jacobian * (state.angle - self.reference_posture);
        let m = &self.muscles;
        let elastic: f64 = (0..6)
            .map(|i| {
                let k = m.stiffness_base + m.stiffness_gain * u[i];
                let x = (stretch[i] + m.rest_length_gain * u[i]).max(0.0);
                0.5 * k * x * x
            })
            .sum();
        self.arm.kinetic_energy(state) + elastic
    }
}

//! The plant: arm plus muscles under a zero-order-hold command, integrated
//! with classic RK4 (MODEL.md section 1).

use nalgebra::Vector2;

use super::arm::{ArmParams, ArmState};
use super::muscle::{joint_torque, Activation, MuscleJacobian, MuscleParams, Tension};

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
    jacobian: MuscleJacobian,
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
            jacobian: muscles.jacobian(),
        }
    }

    /// The muscle Jacobian `G`.
    pub fn jacobian(&self) -> &MuscleJacobian {
        &self.jacobian
    }

    /// Muscle tensions at `state` under activation `u` (paper eq. 1-5).
    #[inline]
    pub fn tension(&self, state: &ArmState, u: &Activation) -> Tension {
        let stretch = self.jacobian * (state.angle - self.reference_posture);
        let rate = self.jacobian * state.velocity;
        self.muscles.tension(&stretch, &rate, u)
    }

    /// Joint torques the muscles produce at `state` under `u` (paper eq. 7).
    #[inline]
    pub fn torque(&self, state: &ArmState, u: &Activation) -> Vector2<f64> {
        joint_torque(&self.jacobian, &self.tension(state, u))
    }

    #[inline]
    fn derivative(&self, state: &ArmState, u: &Activation) -> Derivative {
        let torque = self.torque(state, u);
        Derivative {
            angle: state.velocity,
            velocity: self.arm.acceleration(state, &torque),
        }
    }

    /// One classic RK4 step of length `h` under a constant command.
    #[inline]
    pub fn rk4(&self, s: &ArmState, u: &Activation, h: f64) -> ArmState {
        self.rk4_from(s, self.derivative(s, u), u, h)
    }

    /// [`Plant::rk4`] with the first stage's derivative `k1` at `s` given.
    #[inline]
    fn rk4_from(&self, s: &ArmState, k1: Derivative, u: &Activation, h: f64) -> ArmState {
        let advance = |d: &Derivative, f: f64| ArmState {
            angle: s.angle + d.angle * (h * f),
            velocity: s.velocity + d.velocity * (h * f),
        };
        let k2 = self.derivative(&advance(&k1, 0.5), u);
        let k3 = self.derivative(&advance(&k2, 0.5), u);
        let k4 = self.derivative(&advance(&k3, 1.0), u);
        let sixth = h / 6.0;
        ArmState {
            angle: s.angle + (k1.angle + (k2.angle + k3.angle) * 2.0 + k4.angle) * sixth,
            velocity: s.velocity
                + (k1.velocity + (k2.velocity + k3.velocity) * 2.0 + k4.velocity) * sixth,
        }
    }

    /// Which muscles are slack (their unclamped tension is negative), as bits.
    #[inline]
    fn slack_pattern(&self, state: &ArmState, u: &Activation) -> u8 {
        let stretch = self.jacobian * (state.angle - self.reference_posture);
        let rate = self.jacobian * state.velocity;
        let m = &self.muscles;
        (0..6).fold(0u8, |bits, i| {
            let k = m.stiffness_base + m.stiffness_gain * u[i];
            let b = m.viscosity_base + m.viscosity_gain * u[i];
            let pull = k * (stretch[i] + m.rest_length_gain * u[i]) + b * rate[i];
            bits | (u8::from(pull < 0.0) << i)
        })
    }

    /// Advances the arm by one control step `dt` with the command `u` held
    /// constant (zero-order hold), in `substeps` RK4 sub-steps; a sub-step
    /// across which a muscle goes slack or taut is redone in
    /// `kink_refinement` pieces.
    pub fn step(&self, state: &ArmState, u: &Activation) -> ArmState {
        self.step_with_tension(state, u).0
    }

    /// [`Plant::step`], also giving the tensions at `state` under `u`
    /// (computed once: they are the first RK4 stage's).
    pub fn step_with_tension(&self, state: &ArmState, u: &Activation) -> (ArmState, Tension) {
        let h = self.dt / f64::from(self.substeps);
        let tension = self.tension(state, u);
        let mut k1 = Some(Derivative {
            angle: state.velocity,
            velocity: self
                .arm
                .acceleration(state, &joint_torque(&self.jacobian, &tension)),
        });
        let mut s = *state;
        let mut pattern = self.slack_pattern(&s, u);
        for _ in 0..self.substeps {
            let first = k1.take().unwrap_or_else(|| self.derivative(&s, u));
            let next = self.rk4_from(&s, first, u, h);
            let next_pattern = self.slack_pattern(&next, u);
            s = if next_pattern == pattern || self.kink_refinement <= 1 {
                next
            } else {
                let hr = h / f64::from(self.kink_refinement);
                (0..self.kink_refinement).fold(s, |s, _| self.rk4(&s, u, hr))
            };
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

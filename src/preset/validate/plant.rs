//! The arm's links and the muscles (paper Table I, eq. 1-8).

use super::{fixed, point};
use crate::config::{check, non_negative, positive, ReferencePosture, Task};
use crate::preset::file::{ArmFile, LinkFile, MusclesFile};
use crate::sim::{ArmParams, LinkParams, MuscleParams};
use nalgebra::Vector2;

fn link(field: &str, l: &LinkFile) -> Result<LinkParams, String> {
    positive(&format!("{field}.mass"), l.mass)?;
    positive(&format!("{field}.length"), l.length)?;
    positive(&format!("{field}.inertia"), l.inertia)?;
    non_negative(&format!("{field}.centre_of_mass"), l.centre_of_mass)?;
    check(
        l.centre_of_mass <= l.length,
        &format!("{field}.centre_of_mass"),
        &format!("must be at most the link's length {} m", l.length),
        l.centre_of_mass,
    )?;
    Ok(LinkParams {
        mass: l.mass,
        length: l.length,
        centre_of_mass: l.centre_of_mass,
        inertia: l.inertia,
    })
}

/// The `arm` and `muscles` sections.
pub fn arm_and_muscles(a: &ArmFile, m: &MusclesFile) -> Result<(ArmParams, MuscleParams), String> {
    let arm = ArmParams {
        upper_arm: link("arm.upper_arm", &a.upper_arm)?,
        forearm: link("arm.forearm", &a.forearm)?,
    };
    let moment_arms: [f64; 8] = fixed("muscles.moment_arms", &m.moment_arms)?;
    for (i, d) in moment_arms.iter().enumerate() {
        positive(&format!("muscles.moment_arms[{i}]"), *d)?;
    }
    non_negative("muscles.stiffness_base", m.stiffness_base)?;
    non_negative("muscles.stiffness_gain", m.stiffness_gain)?;
    non_negative("muscles.viscosity_base", m.viscosity_base)?;
    non_negative("muscles.viscosity_gain", m.viscosity_gain)?;
    non_negative("muscles.rest_length_gain", m.rest_length_gain)?;
    let muscles = MuscleParams {
        moment_arms,
        stiffness_base: m.stiffness_base,
        stiffness_gain: m.stiffness_gain,
        viscosity_base: m.viscosity_base,
        viscosity_gain: m.viscosity_gain,
        rest_length_gain: m.rest_length_gain,
    };
    Ok((arm, muscles))
}

/// `muscles.reference_posture`.
pub fn reference_posture(m: &MusclesFile) -> Result<ReferencePosture, String> {
    Ok(match &m.reference_posture {
        None => ReferencePosture::Start,
        Some(p) => ReferencePosture::Angles(point("muscles.reference_posture", p)?),
    })
}

/// The joint angles the reference posture stands for in `task`.
pub fn resolve(reference: ReferencePosture, task: &Task) -> Vector2<f64> {
    match reference {
        ReferencePosture::Start => task.start_posture(),
        ReferencePosture::Angles(p) => p,
    }
}

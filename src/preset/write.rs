//! A [`Config`] written back as the [`PresetFile`] that validates to it:
//! what checkpoints store and `musclelab presets show` prints (that one
//! without ron's raw identifiers: [`without_raw_identifiers`]).

use super::file::{
    ArmFile, CriterionScheduleFile, ExplorationFile, FieldRowFile, ForwardModelFile, LearnerFile,
    LinkFile, MusclesFile, PresetFile, ReceptiveFieldsFile, RewardFile, SensingFile, TargetsFile,
    TaskFile, WorkingAreaFile, PRESET_VERSION,
};
use crate::config::{Config, CriterionSchedule, Exploration, ReferencePosture};
use crate::learn::FieldRow;
use crate::sim::LinkParams;
use crate::task::{Goal, TargetLayout, Targets, TaskVariant};

impl From<&LinkParams> for LinkFile {
    fn from(l: &LinkParams) -> Self {
        Self {
            mass: l.mass,
            length: l.length,
            centre_of_mass: l.centre_of_mass,
            inertia: l.inertia,
        }
    }
}

impl From<&FieldRow> for FieldRowFile {
    fn from(r: &FieldRow) -> Self {
        Self {
            count: r.count,
            range: vec![r.lo, r.hi],
            width: r.width,
        }
    }
}

impl From<&Exploration> for ExplorationFile {
    fn from(e: &Exploration) -> Self {
        Self {
            initial_sd: e.initial_sd(),
            final_sd: e.final_sd(),
            full_value: e.full_value(),
            time_constant: e.time_constant(),
            with_criterion: e.with_criterion(),
        }
    }
}

impl From<&CriterionSchedule> for CriterionScheduleFile {
    fn from(c: &CriterionSchedule) -> Self {
        Self {
            initial: c.initial(),
            final_: c.final_(),
            start: c.start(),
            after_success: c.after_success(),
            ramp_trials: c.ramp_trials(),
        }
    }
}

impl From<&Config> for PresetFile {
    /// The file that validates to `config` (every field written out).
    fn from(config: &Config) -> Self {
        let plant = &config.plant;
        let m = &plant.muscles;
        let l = &config.learner;
        let rows = l.features().rows();
        let f = &config.forward_model;
        Self {
            version: PRESET_VERSION,
            name: config.name.clone(),
            description: config.description.clone(),
            seed: config.seed,
            arm: ArmFile {
                upper_arm: (&plant.arm.upper_arm).into(),
                forearm: (&plant.arm.forearm).into(),
            },
            muscles: MusclesFile {
                moment_arms: m.moment_arms.to_vec(),
                stiffness_base: m.stiffness_base,
                stiffness_gain: m.stiffness_gain,
                viscosity_base: m.viscosity_base,
                viscosity_gain: m.viscosity_gain,
                rest_length_gain: m.rest_length_gain,
                reference_posture: match config.reference_posture {
                    ReferencePosture::Start => None,
                    ReferencePosture::Angles(p) => Some(vec![p[0], p[1]]),
                },
            },
            task: task_file(config),
            sensing: SensingFile {
                delay: config.sensing.delay(),
                estimator: config.sensing.estimator(),
                delay_estimate: config.sensing.delay_estimate().into(),
                delay_change: config.sensing.delay_change().map(Into::into),
            },
            motor_noise: config.motor_noise.into(),
            reward: RewardFile {
                criterion_weight: (&config.reward.criterion_weight()).into(),
                error_unit: config.reward.error_unit(),
                effort_weight: config.reward.effort_weight(),
            },
            learner: LearnerFile {
                discount: l.params().discount,
                trace_decay: l.params().trace_decay,
                actor_rate: l.params().actor_rate,
                critic_rate: l.params().critic_rate,
                actor_hidden: l.actor_hidden(),
                critic_hidden: l.critic_hidden(),
                init_weight: l.init_weight(),
                actor_output_bias: l.actor_output_bias(),
                critic_output_bias: l.critic_output_bias(),
                receptive_fields: ReceptiveFieldsFile {
                    shoulder_angle: (&rows[0]).into(),
                    elbow_angle: (&rows[1]).into(),
                    angular_velocity: (&rows[2]).into(),
                    activation: (&rows[4]).into(),
                    shoulder_to_target: rows.get(10).map(Into::into),
                    elbow_to_target: rows.get(11).map(Into::into),
                },
                exploration: (&l.exploration()).into(),
                rates_with_criterion: l.rates_with_criterion(),
            },
            forward_model: ForwardModelFile {
                hidden: f.hidden(),
                rate: f.params().rate,
                init_weight: f.init_weight(),
                input_centre: f.params().input_centre.to_vec(),
                input_scale: f.params().input_scale.to_vec(),
                target_scale: f.params().target_scale.to_vec(),
                test_transitions: f.test_transitions(),
                test_every: f.test_every(),
            },
            trials: config.trials,
        }
    }
}

/// The `task` section that validates to `config`'s task (with the plant's
/// integration settings, which the file keeps there).
fn task_file(config: &Config) -> TaskFile {
    let plant = &config.plant;
    let task = &config.task;
    let wa = task.working_area();
    let goal = task.goal(0);
    let targets = match task.variant() {
        TaskVariant::SingleReach(_) => None,
        TaskVariant::Targets(t) => Some(targets_file(t, task.goals())),
    };
    TaskFile {
        start: vec![task.start()[0], task.start()[1]],
        goal: vec![goal.centre[0], goal.centre[1]],
        goal_radius: goal.radius,
        trial_duration: task.trial_duration(),
        control_step: plant.dt,
        substeps: plant.substeps,
        kink_refinement: plant.kink_refinement,
        working_area: WorkingAreaFile {
            x: vec![wa.x.0, wa.x.1],
            y: vec![wa.y.0, wa.y.1],
            elbow: vec![wa.elbow.0, wa.elbow.1],
        },
        force_field: task.force_field(),
        force_field_schedule: task.force_field_schedule(),
        reward_from: task.reward_from(),
        targets,
    }
}

/// `task.targets` as it was given: the centre-out shorthand, or the list.
fn targets_file(targets: &Targets, goals: &[Goal]) -> TargetsFile {
    match targets.layout() {
        TargetLayout::CentreOut {
            n,
            distance,
            radius,
        } => TargetsFile::CentreOut {
            n,
            distance,
            radius,
        },
        TargetLayout::Listed => TargetsFile::Goals(
            goals
                .iter()
                .map(|g| ((g.centre[0], g.centre[1]), g.radius))
                .collect(),
        ),
    }
}

/// `text` (RON) with ron's raw identifiers `r#None` written `None`: ron
/// writes an enum variant named `None` raw (it could be read as
/// `Option::None`), though a preset field reads `None` as the variant all
/// the same. Strings are left as they are. What `presets show` prints;
/// checkpoints and hashes keep ron's own text.
pub fn without_raw_identifiers(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut in_string = false;
    let mut escaped = false;
    let mut rest = text;
    while let Some(c) = rest.chars().next() {
        if in_string {
            in_string = escaped || c != '"';
            escaped = !escaped && c == '\\';
        } else if c == '"' {
            in_string = true;
        } else if let Some(after) = rest.strip_prefix("r#None") {
            let before_ok = !out.ends_with(|p: char| p.is_alphanumeric() || p == '_');
            let after_ok = !after.starts_with(|n: char| n.is_alphanumeric() || n == '_');
            if before_ok && after_ok {
                out.push_str("None");
                rest = after;
                continue;
            }
        }
        out.push(c);
        rest = &rest[c.len_utf8()..];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::without_raw_identifiers;

    #[test]
    fn raw_none_is_written_none_outside_strings_only() {
        assert_eq!(
            without_raw_identifiers("(estimator: r#None, name: \"r#None \\\" r#None\")"),
            "(estimator: None, name: \"r#None \\\" r#None\")"
        );
        assert_eq!(
            without_raw_identifiers("[r#None,r#Nonex,xr#None]"),
            "[None,r#Nonex,xr#None]"
        );
    }

    #[test]
    fn every_embedded_preset_shown_reads_back_to_the_same_config() {
        for (name, _) in super::super::EMBEDDED {
            let config = super::super::load(name).unwrap();
            let shown = without_raw_identifiers(&super::super::to_ron(&config));
            assert!(!shown.contains("r#"), "{name}");
            assert_eq!(super::super::parse(&shown, name).unwrap(), config, "{name}");
        }
    }
}

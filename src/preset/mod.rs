//! Presets: the RON files of `presets/`, embedded in the binary, and their
//! validation into a [`Config`] that cannot hold bad values.

mod file;

use std::path::Path;

use nalgebra::Vector2;

pub use file::{
    ArmFile, CriterionSchedule, Estimator, ExplorationFile, FieldRowFile, ForwardModelFile,
    ForwardModelVariant, LearnerFile, LinkFile, MotorNoise, MusclesFile, PresetFile,
    ReceptiveFieldsFile, RewardFile, SensingFile, TaskFile, WorkingAreaFile, PRESET_VERSION,
};

use crate::error::{Error, Result};
use crate::learn::{FieldRow, ForwardModelParams, GaussianFeatures, LearnerParams};
use crate::sim::{ArmParams, LinkParams, MuscleParams, Plant};

/// The preset `musclelab` opens when none is named.
pub const DEFAULT_PRESET: &str = "fig7-delay200-model";

/// The presets shipped in `presets/`, embedded: `(name, RON text)`.
pub const EMBEDDED: &[(&str, &str)] = &[
    (
        "fig5-no-delay",
        include_str!("../../presets/fig5-no-delay.ron"),
    ),
    (
        "fig6-delay50-nomodel",
        include_str!("../../presets/fig6-delay50-nomodel.ron"),
    ),
    (
        "fig6-delay100-nomodel",
        include_str!("../../presets/fig6-delay100-nomodel.ron"),
    ),
    (
        "fig6-delay200-nomodel",
        include_str!("../../presets/fig6-delay200-nomodel.ron"),
    ),
    (
        "fig7-delay200-model",
        include_str!("../../presets/fig7-delay200-model.ron"),
    ),
    (
        "fig9-mme-delay100",
        include_str!("../../presets/fig9-mme-delay100.ron"),
    ),
    (
        "fig11-constant-noise",
        include_str!("../../presets/fig11-constant-noise.ron"),
    ),
];

/// The reaching task, validated, in SI units and control steps.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Task {
    pub start: Vector2<f64>,
    pub goal: Vector2<f64>,
    pub goal_radius: f64,
    /// Joint angles with the hand at `start`.
    pub start_posture: Vector2<f64>,
    /// Control steps per trial.
    pub steps_per_trial: usize,
    pub working_area: WorkingArea,
}

/// The working area `S`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WorkingArea {
    pub x: (f64, f64),
    pub y: (f64, f64),
    pub elbow: (f64, f64),
}

impl WorkingArea {
    /// `true` when the hand at `hand` with elbow angle `theta2` is inside `S`.
    pub fn contains(&self, hand: &Vector2<f64>, theta2: f64) -> bool {
        hand[0] >= self.x.0
            && hand[0] <= self.x.1
            && hand[1] >= self.y.0
            && hand[1] <= self.y.1
            && theta2 > self.elbow.0
            && theta2 < self.elbow.1
    }
}

/// Sensing: delay in control steps and the estimator mode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Sensing {
    pub delay_steps: usize,
    pub estimator: Estimator,
}

/// The learner's settings, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct Learner {
    pub params: LearnerParams,
    pub features: GaussianFeatures,
    pub actor_hidden: usize,
    pub critic_hidden: usize,
    pub init_weight: f64,
    pub actor_output_bias: f64,
    pub critic_output_bias: f64,
    pub exploration: ExplorationFile,
}

/// The forward model's settings, validated.
#[derive(Clone, Debug, PartialEq)]
pub struct ForwardModelConfig {
    pub params: ForwardModelParams,
    pub hidden: usize,
    pub init_weight: f64,
    pub test_transitions: usize,
}

/// A validated preset: everything a run needs, in the types the library uses.
#[derive(Clone, Debug, PartialEq)]
pub struct Config {
    pub name: String,
    pub description: String,
    pub seed: u64,
    pub plant: Plant,
    pub task: Task,
    pub sensing: Sensing,
    pub motor_noise: MotorNoise,
    pub reward: RewardFile,
    pub learner: Learner,
    pub forward_model: ForwardModelConfig,
    /// Trials of a paper-scale run.
    pub trials: u64,
    /// The file this was validated from (what checkpoints store).
    pub file: PresetFile,
}

/// Where a preset's text came from, for messages.
fn source_label(spec: &str, embedded: bool) -> String {
    if embedded {
        format!("preset `{spec}`")
    } else {
        spec.to_string()
    }
}

/// The RON text of an embedded preset.
pub fn embedded(name: &str) -> Option<&'static str> {
    EMBEDDED.iter().find(|(n, _)| *n == name).map(|(_, t)| *t)
}

/// Loads a preset by embedded name or by path, and validates it.
pub fn load(spec: &str) -> Result<Config> {
    let (text, label) = match embedded(spec) {
        Some(text) => (text.to_string(), source_label(spec, true)),
        None => {
            let path = Path::new(spec);
            if !path.exists() {
                let names: Vec<&str> = EMBEDDED.iter().map(|(n, _)| *n).collect();
                return Err(Error::input(format!(
                    "no preset named `{spec}` and no file at that path (presets: {})",
                    names.join(", ")
                )));
            }
            let text = std::fs::read_to_string(path)
                .map_err(|e| Error::input(format!("{spec}: cannot read: {e}")))?;
            (text, source_label(spec, false))
        }
    };
    parse(&text, &label)
}

/// Parses and validates preset text; `label` names its source in messages.
pub fn parse(text: &str, label: &str) -> Result<Config> {
    let file = parse_file(text, label)?;
    validate(file).map_err(|e| Error::input(format!("{label}: {e}")))
}

/// Parses preset text without validating it.
pub fn parse_file(text: &str, label: &str) -> Result<PresetFile> {
    ron::from_str::<PresetFile>(text).map_err(|e| {
        Error::input(format!(
            "{label}:{}:{}: {}",
            e.span.start.line, e.span.start.col, e.code
        ))
    })
}

/// Renders a preset as pretty RON.
pub fn to_ron(file: &PresetFile) -> String {
    let config = ron::ser::PrettyConfig::new()
        .struct_names(false)
        .compact_arrays(true);
    ron::ser::to_string_pretty(file, config).expect("preset types always serialise")
}

fn check(ok: bool, field: &str, what: &str, value: impl std::fmt::Debug) -> Result<(), String> {
    if ok {
        Ok(())
    } else {
        Err(format!("`{field}` {what}, got {value:?}"))
    }
}

fn positive(field: &str, v: f64) -> Result<(), String> {
    check(
        v.is_finite() && v > 0.0,
        field,
        "must be a positive number",
        v,
    )
}

fn non_negative(field: &str, v: f64) -> Result<(), String> {
    check(v.is_finite() && v >= 0.0, field, "must be a number >= 0", v)
}

/// A list field that must have exactly `N` entries.
fn fixed<const N: usize>(field: &str, v: &[f64]) -> Result<[f64; N], String> {
    v.try_into()
        .map_err(|_| format!("`{field}` must have {N} entries, got {}", v.len()))
}

/// `true` when `x` is a whole multiple of `step` (to rounding error).
fn is_multiple(x: f64, step: f64) -> bool {
    let n = (x / step).round();
    (x - n * step).abs() <= 1e-9 * step.max(x.abs())
}

fn link(field: &str, l: &LinkFile) -> Result<LinkParams, String> {
    positive(&format!("{field}.mass"), l.mass)?;
    positive(&format!("{field}.length"), l.length)?;
    positive(&format!("{field}.inertia"), l.inertia)?;
    non_negative(&format!("{field}.centre_of_mass"), l.centre_of_mass)?;
    Ok(LinkParams {
        mass: l.mass,
        length: l.length,
        centre_of_mass: l.centre_of_mass,
        inertia: l.inertia,
    })
}

/// Checks every field and builds the [`Config`]. The message names the
/// offending field and quotes its value.
pub fn validate(file: PresetFile) -> Result<Config, String> {
    check(
        file.version == PRESET_VERSION,
        "version",
        &format!("must be {PRESET_VERSION}"),
        file.version,
    )?;
    check(
        !file.name.trim().is_empty(),
        "name",
        "must not be empty",
        &file.name,
    )?;
    let arm = ArmParams {
        upper_arm: link("arm.upper_arm", &file.arm.upper_arm)?,
        forearm: link("arm.forearm", &file.arm.forearm)?,
    };
    let m = &file.muscles;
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

    let t = &file.task;
    let dt = t.control_step;
    check(
        dt.is_finite() && dt > 0.0 && dt <= 0.1,
        "task.control_step",
        "must be in (0, 0.1] s",
        dt,
    )?;
    check(
        (1..=1000).contains(&t.substeps),
        "task.substeps",
        "must be in 1..=1000",
        t.substeps,
    )?;
    check(
        (1..=1000).contains(&t.kink_refinement),
        "task.kink_refinement",
        "must be in 1..=1000",
        t.kink_refinement,
    )?;
    check(
        t.trial_duration.is_finite() && t.trial_duration > 0.0 && t.trial_duration <= 60.0,
        "task.trial_duration",
        "must be in (0, 60] s",
        t.trial_duration,
    )?;
    check(
        is_multiple(t.trial_duration, dt),
        "task.trial_duration",
        &format!("must be a multiple of the control step {dt} s"),
        t.trial_duration,
    )?;
    let (inner, outer) = arm.reach_annulus();
    let reachable = |field: &str, p: &[f64]| -> Result<Vector2<f64>, String> {
        let p: [f64; 2] = fixed(field, p)?;
        let v = Vector2::new(p[0], p[1]);
        check(
            v.iter().all(|c| c.is_finite()) && v.norm() > inner && v.norm() < outer,
            field,
            &format!("must lie inside the reachable annulus {inner:.3} m < |p| < {outer:.3} m"),
            p,
        )?;
        Ok(v)
    };
    let start = reachable("task.start", &t.start)?;
    let goal = reachable("task.goal", &t.goal)?;
    positive("task.goal_radius", t.goal_radius)?;
    let w = &t.working_area;
    let interval = |field: &str, r: &[f64]| -> Result<(f64, f64), String> {
        let r: [f64; 2] = fixed(field, r)?;
        check(
            r[0].is_finite() && r[1].is_finite() && r[0] < r[1],
            field,
            "must be [min, max] with min < max",
            r,
        )?;
        Ok((r[0], r[1]))
    };
    let working_area = WorkingArea {
        x: interval("task.working_area.x", &w.x)?,
        y: interval("task.working_area.y", &w.y)?,
        elbow: interval("task.working_area.elbow", &w.elbow)?,
    };
    check(
        working_area.elbow.0 >= 0.0 && working_area.elbow.1 <= std::f64::consts::PI,
        "task.working_area.elbow",
        "must lie within [0, π]",
        &w.elbow,
    )?;
    let start_posture = arm
        .inverse_kinematics(&start)
        .ok_or_else(|| format!("`task.start` is not reachable, got {:?}", &t.start))?;
    check(
        working_area.contains(&start, start_posture[1]),
        "task.start",
        "must lie inside the working area",
        &t.start,
    )?;
    let reference_posture = match &m.reference_posture {
        None => start_posture,
        Some(p) => {
            let p: [f64; 2] = fixed("muscles.reference_posture", p)?;
            check(
                p.iter().all(|c| c.is_finite()),
                "muscles.reference_posture",
                "must be finite",
                p,
            )?;
            Vector2::new(p[0], p[1])
        }
    };

    let s = &file.sensing;
    check(
        s.delay.is_finite() && (0.0..=2.0).contains(&s.delay),
        "sensing.delay",
        "must be in [0, 2] s",
        s.delay,
    )?;
    check(
        is_multiple(s.delay, dt),
        "sensing.delay",
        &format!("must be a multiple of the control step {dt} s"),
        s.delay,
    )?;
    let delay_steps = (s.delay / dt).round() as usize;
    check(
        !(delay_steps > 0 && s.estimator == Estimator::None),
        "sensing.estimator",
        "`None` means no delay; with a delay use `Delayed` or `ForwardModel(..)`",
        s.estimator,
    )?;

    match file.motor_noise {
        MotorNoise::Off => {}
        MotorNoise::SignalDependent(k) | MotorNoise::Constant(k) => {
            check(
                k.is_finite() && (0.0..=1.0).contains(&k),
                "motor_noise",
                "level must be in [0, 1]",
                k,
            )?;
        }
    }
    let r = &file.reward;
    let c = &r.criterion_weight;
    non_negative("reward.criterion_weight.initial", c.initial)?;
    non_negative("reward.criterion_weight.final", c.final_)?;
    check(
        (0.0..=1.0).contains(&c.after_success),
        "reward.criterion_weight.after_success",
        "must be in [0, 1]",
        c.after_success,
    )?;
    positive("reward.error_unit", r.error_unit)?;

    let learner = validate_learner(&file.learner, dt)?;
    let forward_model = validate_forward_model(&file.forward_model)?;
    check(
        (1..=10_000_000).contains(&file.trials),
        "trials",
        "must be in 1..=10000000",
        file.trials,
    )?;

    let steps_per_trial = (t.trial_duration / dt).round() as usize;
    Ok(Config {
        name: file.name.clone(),
        description: file.description.clone(),
        seed: file.seed,
        plant: Plant::new(
            arm,
            muscles,
            reference_posture,
            dt,
            t.substeps,
            t.kink_refinement,
        ),
        task: Task {
            start,
            goal,
            goal_radius: t.goal_radius,
            start_posture,
            steps_per_trial,
            working_area,
        },
        sensing: Sensing {
            delay_steps,
            estimator: s.estimator,
        },
        motor_noise: file.motor_noise,
        reward: file.reward,
        learner,
        forward_model,
        trials: file.trials,
        file,
    })
}

fn validate_learner(l: &LearnerFile, dt: f64) -> Result<Learner, String> {
    check(
        l.discount > 0.0 && l.discount < 1.0,
        "learner.discount",
        "must be in (0, 1)",
        l.discount,
    )?;
    check(
        (0.0..1.0).contains(&l.trace_decay),
        "learner.trace_decay",
        "must be in [0, 1)",
        l.trace_decay,
    )?;
    for (field, rate) in [
        ("learner.actor_rate", l.actor_rate),
        ("learner.critic_rate", l.critic_rate),
    ] {
        check(
            rate.is_finite() && (0.0..=10.0).contains(&rate),
            field,
            "must be in [0, 10]",
            rate,
        )?;
    }
    for (field, n) in [
        ("learner.actor_hidden", l.actor_hidden),
        ("learner.critic_hidden", l.critic_hidden),
    ] {
        check((1..=1000).contains(&n), field, "must be in 1..=1000", n)?;
    }
    check(
        l.init_weight.is_finite() && (0.0..=10.0).contains(&l.init_weight),
        "learner.init_weight",
        "must be in [0, 10]",
        l.init_weight,
    )?;
    for (field, b) in [
        ("learner.actor_output_bias", l.actor_output_bias),
        ("learner.critic_output_bias", l.critic_output_bias),
    ] {
        check(
            b.is_finite() && b.abs() <= 100.0,
            field,
            "must be in [-100, 100]",
            b,
        )?;
    }
    let rf = &l.receptive_fields;
    let row = |field: &str, r: &FieldRowFile| -> Result<FieldRow, String> {
        check(
            (1..=200).contains(&r.count),
            &format!("{field}.count"),
            "must be in 1..=200",
            r.count,
        )?;
        let range: [f64; 2] = fixed(&format!("{field}.range"), &r.range)?;
        check(
            range[0].is_finite() && range[1].is_finite() && range[0] < range[1],
            &format!("{field}.range"),
            "must be [min, max] with min < max",
            range,
        )?;
        positive(&format!("{field}.width"), r.width)?;
        Ok(FieldRow {
            count: r.count,
            lo: range[0],
            hi: range[1],
            width: r.width,
        })
    };
    let f = "learner.receptive_fields";
    let shoulder = row(&format!("{f}.shoulder_angle"), &rf.shoulder_angle)?;
    let elbow = row(&format!("{f}.elbow_angle"), &rf.elbow_angle)?;
    let velocity = row(&format!("{f}.angular_velocity"), &rf.angular_velocity)?;
    let activation = row(&format!("{f}.activation"), &rf.activation)?;
    let mut rows = vec![shoulder, elbow, velocity.clone(), velocity];
    rows.extend(std::iter::repeat_n(activation, 6));
    let e = &l.exploration;
    for (field, sd) in [
        ("learner.exploration.initial_sd", e.initial_sd),
        ("learner.exploration.final_sd", e.final_sd),
    ] {
        check(
            sd.is_finite() && (0.0..=1.0).contains(&sd),
            field,
            "must be in [0, 1]",
            sd,
        )?;
    }
    positive("learner.exploration.full_value", e.full_value)?;
    check(
        e.time_constant.is_finite() && e.time_constant >= dt,
        "learner.exploration.time_constant",
        &format!("must be at least the control step {dt} s"),
        e.time_constant,
    )?;
    Ok(Learner {
        params: LearnerParams {
            discount: l.discount,
            trace_decay: l.trace_decay,
            actor_rate: l.actor_rate,
            critic_rate: l.critic_rate,
        },
        features: GaussianFeatures::new(rows),
        actor_hidden: l.actor_hidden,
        critic_hidden: l.critic_hidden,
        init_weight: l.init_weight,
        actor_output_bias: l.actor_output_bias,
        critic_output_bias: l.critic_output_bias,
        exploration: *e,
    })
}

fn validate_forward_model(f: &ForwardModelFile) -> Result<ForwardModelConfig, String> {
    check(
        (1..=1000).contains(&f.hidden),
        "forward_model.hidden",
        "must be in 1..=1000",
        f.hidden,
    )?;
    check(
        f.rate.is_finite() && (0.0..=10.0).contains(&f.rate),
        "forward_model.rate",
        "must be in [0, 10]",
        f.rate,
    )?;
    check(
        f.init_weight.is_finite() && (0.0..=10.0).contains(&f.init_weight),
        "forward_model.init_weight",
        "must be in [0, 10]",
        f.init_weight,
    )?;
    let input_centre: [f64; 6] = fixed("forward_model.input_centre", &f.input_centre)?;
    check(
        input_centre.iter().all(|v| v.is_finite()),
        "forward_model.input_centre",
        "must be finite",
        input_centre,
    )?;
    let input_scale: [f64; 6] = fixed("forward_model.input_scale", &f.input_scale)?;
    for (i, v) in input_scale.iter().enumerate() {
        positive(&format!("forward_model.input_scale[{i}]"), *v)?;
    }
    let target_scale: [f64; 4] = fixed("forward_model.target_scale", &f.target_scale)?;
    for (i, v) in target_scale.iter().enumerate() {
        positive(&format!("forward_model.target_scale[{i}]"), *v)?;
    }
    check(
        (1..=100_000).contains(&f.test_transitions),
        "forward_model.test_transitions",
        "must be in 1..=100000",
        f.test_transitions,
    )?;
    Ok(ForwardModelConfig {
        params: ForwardModelParams {
            rate: f.rate,
            input_centre,
            input_scale,
            target_scale,
        },
        hidden: f.hidden,
        init_weight: f.init_weight,
        test_transitions: f.test_transitions,
    })
}

impl CriterionSchedule {
    /// The criterion weight `c` at (zero-based) trial `trial`, when the
    /// criterion switched on at trial `on` (`None`: not yet).
    pub fn at(&self, trial: u64, on: Option<u64>) -> f64 {
        match on {
            Some(on) if trial >= on => {
                if self.ramp_trials == 0 {
                    self.final_
                } else {
                    let f = ((trial - on) as f64 / self.ramp_trials as f64).min(1.0);
                    self.initial + (self.final_ - self.initial) * f
                }
            }
            _ => 0.0,
        }
    }

    /// Whether the criterion switches on at trial `trial`, given the success
    /// rate over the last 1,000 trials.
    pub fn switches_on(&self, trial: u64, success_rate: f64) -> bool {
        trial >= self.start && (self.after_success <= 0.0 || success_rate >= self.after_success)
    }
}

//! The learner's settings (the actor-critic, its receptive fields and its
//! exploration, docs/MODEL.md section 3; the forward model's are in
//! `forward_model.rs`); validated by the constructors here (fields
//! private), whose errors name the preset field.

use super::limits::{MAX_FIELDS, MAX_FIELDS_PER_ROW, MAX_HIDDEN};
use super::{check, positive};
use crate::learn::{FieldRow, GaussianFeatures, LearnerParams};

/// The exploration's settings as given, unchecked ([`Exploration::new`]
/// checks them; see [`Exploration`] for what they mean).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExplorationParts {
    pub initial_sd: f64,
    pub final_sd: f64,
    pub full_value: f64,
    pub time_constant: f64,
    pub with_criterion: Option<f64>,
}

/// Low-pass filtered Gaussian exploration noise whose size shrinks as the
/// critic's value rises (docs/MODEL.md 2.3). Built only by
/// [`Exploration::new`] and [`with_initial_sd`](Self::with_initial_sd), so
/// its sds are in `[0, 1]`, its full value positive and its time constant
/// at least the control step.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exploration {
    initial_sd: f64,
    final_sd: f64,
    full_value: f64,
    time_constant: f64,
    with_criterion: Option<f64>,
}

impl Exploration {
    /// The exploration `p` at control step `dt` s: every sd in `[0, 1]`,
    /// `full_value > 0`, `time_constant >= dt` (errors name the
    /// `learner.exploration.*` field).
    pub fn new(p: ExplorationParts, dt: f64) -> Result<Self, String> {
        Self::check_initial_sd(p.initial_sd)?;
        check_sd("learner.exploration.final_sd", p.final_sd)?;
        positive("learner.exploration.full_value", p.full_value)?;
        if let Some(sd) = p.with_criterion {
            check_sd("learner.exploration.with_criterion", sd)?;
        }
        check(
            p.time_constant.is_finite() && p.time_constant >= dt,
            "learner.exploration.time_constant",
            &format!("must be at least the control step {dt} s"),
            p.time_constant,
        )?;
        Ok(Self {
            initial_sd: p.initial_sd,
            final_sd: p.final_sd,
            full_value: p.full_value,
            time_constant: p.time_constant,
            with_criterion: p.with_criterion,
        })
    }

    /// Standard deviation of the filtered noise at low value (paper: 0.2).
    pub fn initial_sd(&self) -> f64 {
        self.initial_sd
    }

    /// Standard deviation at high value (paper: 0.01).
    pub fn final_sd(&self) -> f64 {
        self.final_sd
    }

    /// The scaled value `(1-γ)V̂` at which the sd reaches `final_sd`.
    pub fn full_value(&self) -> f64 {
        self.full_value
    }

    /// Low-pass time constant `τ_n`, s (paper: 0.1).
    pub fn time_constant(&self) -> f64 {
        self.time_constant
    }

    /// The sd once the MME criterion weight is above 0, instead of
    /// [`sd`](Self::sd)'s value-dependent one (`None`: that one throughout).
    pub fn with_criterion(&self) -> Option<f64> {
        self.with_criterion
    }

    /// The noise sd at the scaled value `value`: `initial_sd` at 0 or
    /// below, `final_sd` from `full_value` on, linear between.
    pub fn sd(&self, value: f64) -> f64 {
        let level = (value / self.full_value).clamp(0.0, 1.0);
        self.initial_sd - (self.initial_sd - self.final_sd) * level
    }

    /// The noise sd at the scaled value `value` under criterion weight
    /// `criterion`: [`with_criterion`](Self::with_criterion) when set and
    /// the criterion is on, else [`sd`](Self::sd).
    pub fn sd_under(&self, value: f64, criterion: f64) -> f64 {
        match self.with_criterion {
            Some(sd) if criterion > 0.0 => sd,
            _ => self.sd(value),
        }
    }

    /// The rule an initial sd must pass: in `[0, 1]` (the error names
    /// `learner.exploration.initial_sd`).
    pub fn check_initial_sd(sd: f64) -> Result<(), String> {
        check_sd("learner.exploration.initial_sd", sd)
    }

    /// The exploration with another initial sd (checked by
    /// [`check_initial_sd`](Self::check_initial_sd)).
    pub fn with_initial_sd(self, sd: f64) -> Result<Self, String> {
        Self::check_initial_sd(sd)?;
        Ok(Self {
            initial_sd: sd,
            ..self
        })
    }
}

/// An exploration sd: in `[0, 1]`.
fn check_sd(field: &str, sd: f64) -> Result<(), String> {
    check(
        sd.is_finite() && (0.0..=1.0).contains(&sd),
        field,
        "must be in [0, 1]",
        sd,
    )
}

/// The learner's settings as given, unchecked ([`Learner::new`] checks
/// them; see [`Learner`]'s getters for what they mean).
#[derive(Clone, Debug, PartialEq)]
pub struct LearnerParts {
    pub params: LearnerParams,
    pub actor_hidden: usize,
    pub critic_hidden: usize,
    pub init_weight: f64,
    pub actor_output_bias: f64,
    pub critic_output_bias: f64,
    /// Receptive-field rows of [`FIELD_ROWS`], in that order.
    pub rows: [FieldRow; 4],
    /// The rows of the cue ([`CUE_ROWS`]: how far the shoulder and the
    /// elbow still have to turn to the target's posture), for a task of
    /// several targets; `None`: no cue (a single reach).
    pub cue_rows: Option<[FieldRow; 2]>,
    pub exploration: ExplorationParts,
    /// `(actor, critic)` rates once the criterion is on (`None`: `params`').
    pub rates_with_criterion: Option<(f64, f64)>,
}

/// The receptive-field rows of a learner, as the preset names them under
/// `learner.receptive_fields`: `θ1`, `θ2`, `θ̇` (both joints), `u_{t-1}`
/// (each muscle).
pub const FIELD_ROWS: [&str; 4] = [
    "shoulder_angle",
    "elbow_angle",
    "angular_velocity",
    "activation",
];

/// The receptive-field rows of the cue (how far each joint still has to
/// turn to the target's posture, rad), as the preset names them under
/// `learner.receptive_fields`.
pub const CUE_ROWS: [&str; 2] = ["shoulder_to_target", "elbow_to_target"];

/// The learner's settings. Built only by [`Learner::new`] (and
/// [`with_exploration`](Self::with_exploration)), so every number is in
/// its range and the features within the limits.
#[derive(Clone, Debug, PartialEq)]
pub struct Learner {
    params: LearnerParams,
    features: GaussianFeatures,
    actor_hidden: usize,
    critic_hidden: usize,
    init_weight: f64,
    actor_output_bias: f64,
    critic_output_bias: f64,
    exploration: Exploration,
    rates_with_criterion: Option<(f64, f64)>,
}

impl Learner {
    /// The learner `p` at control step `dt` s: `γ` in (0, 1), `λ` in
    /// [0, 1), rates in [0, 10], hidden units in `1..=MAX_HIDDEN`, initial
    /// weights in [0, 10], output biases in [-100, 100], receptive fields
    /// within [`MAX_FIELDS_PER_ROW`] and [`MAX_FIELDS`], the exploration
    /// as [`Exploration::new`] checks it, the rates once the criterion is
    /// on as the rates; errors name the `learner.*` field, checked in the
    /// order of the file.
    pub fn new(p: LearnerParts, dt: f64) -> Result<Self, String> {
        check_params(&p.params)?;
        check_networks(&p)?;
        let features = features(p.rows, p.cue_rows)?;
        let exploration = Exploration::new(p.exploration, dt)?;
        if let Some((actor, critic)) = p.rates_with_criterion {
            let field = "learner.rates_with_criterion";
            check(
                rate_ok(actor),
                field,
                "actor rate must be in [0, 10]",
                actor,
            )?;
            check(
                rate_ok(critic),
                field,
                "critic rate must be in [0, 10]",
                critic,
            )?;
        }
        Ok(Self {
            params: p.params,
            features,
            actor_hidden: p.actor_hidden,
            critic_hidden: p.critic_hidden,
            init_weight: p.init_weight,
            actor_output_bias: p.actor_output_bias,
            critic_output_bias: p.critic_output_bias,
            exploration,
            rates_with_criterion: p.rates_with_criterion,
        })
    }

    /// The `(actor, critic)` learning rates once the criterion weight is
    /// above 0 (`None`: [`params`](Self::params)' throughout).
    pub fn rates_with_criterion(&self) -> Option<(f64, f64)> {
        self.rates_with_criterion
    }

    /// The learner's parameters under criterion weight `criterion`: the
    /// rates of [`rates_with_criterion`](Self::rates_with_criterion) when
    /// set and the criterion is on (`criterion > 0`, as
    /// [`Exploration::sd_under`] decides), else [`params`](Self::params).
    pub fn params_under(&self, criterion: f64) -> LearnerParams {
        match self.rates_with_criterion {
            Some((actor_rate, critic_rate)) if criterion > 0.0 => LearnerParams {
                actor_rate,
                critic_rate,
                ..self.params
            },
            _ => self.params,
        }
    }

    /// Discount, trace decay and the two learning rates.
    pub fn params(&self) -> LearnerParams {
        self.params
    }

    /// The Gaussian receptive fields of the state inputs.
    pub fn features(&self) -> &GaussianFeatures {
        &self.features
    }

    /// Sigmoid hidden units of the actor (paper: 18).
    pub fn actor_hidden(&self) -> usize {
        self.actor_hidden
    }

    /// Sigmoid hidden units of the critic (paper: 12).
    pub fn critic_hidden(&self) -> usize {
        self.critic_hidden
    }

    /// Input→hidden weights start uniform in `[-init_weight, init_weight]`.
    pub fn init_weight(&self) -> f64 {
        self.init_weight
    }

    /// Initial weight of the actor's output bias.
    pub fn actor_output_bias(&self) -> f64 {
        self.actor_output_bias
    }

    /// Initial weight of the critic's output bias.
    pub fn critic_output_bias(&self) -> f64 {
        self.critic_output_bias
    }

    /// The exploration noise.
    pub fn exploration(&self) -> Exploration {
        self.exploration
    }

    /// This learner with the exploration `exploration` (checked by its
    /// constructor).
    pub fn with_exploration(self, exploration: Exploration) -> Self {
        Self {
            exploration,
            ..self
        }
    }
}

/// `γ` in (0, 1), `λ` in [0, 1), both rates in [0, 10].
fn check_params(p: &LearnerParams) -> Result<(), String> {
    check(
        p.discount > 0.0 && p.discount < 1.0,
        "learner.discount",
        "must be in (0, 1)",
        p.discount,
    )?;
    check(
        (0.0..1.0).contains(&p.trace_decay),
        "learner.trace_decay",
        "must be in [0, 1)",
        p.trace_decay,
    )?;
    check_rate("learner.actor_rate", p.actor_rate)?;
    check_rate("learner.critic_rate", p.critic_rate)
}

/// A learning rate: in [0, 10] (the error names `field`).
pub(super) fn check_rate(field: &str, rate: f64) -> Result<(), String> {
    check(rate_ok(rate), field, "must be in [0, 10]", rate)
}

/// `true` for a learning rate in [0, 10].
fn rate_ok(rate: f64) -> bool {
    rate.is_finite() && (0.0..=10.0).contains(&rate)
}

/// Hidden units in `1..=MAX_HIDDEN`, the initial weight in [0, 10], the
/// output biases in [-100, 100].
fn check_networks(p: &LearnerParts) -> Result<(), String> {
    for (field, n) in [
        ("learner.actor_hidden", p.actor_hidden),
        ("learner.critic_hidden", p.critic_hidden),
    ] {
        check_hidden(field, n)?;
    }
    check_init_weight("learner.init_weight", p.init_weight)?;
    for (field, b) in [
        ("learner.actor_output_bias", p.actor_output_bias),
        ("learner.critic_output_bias", p.critic_output_bias),
    ] {
        check(
            b.is_finite() && b.abs() <= 100.0,
            field,
            "must be in [-100, 100]",
            b,
        )?;
    }
    Ok(())
}

/// Hidden units of a network: in `1..=MAX_HIDDEN`.
pub(super) fn check_hidden(field: &str, n: usize) -> Result<(), String> {
    check(
        (1..=MAX_HIDDEN).contains(&n),
        field,
        &format!("must be in 1..={MAX_HIDDEN}"),
        n,
    )
}

/// The bound of a network's initial weights: in [0, 10].
pub(super) fn check_init_weight(field: &str, w: f64) -> Result<(), String> {
    check(
        w.is_finite() && (0.0..=10.0).contains(&w),
        field,
        "must be in [0, 10]",
        w,
    )
}

/// The features of the rows [`FIELD_ROWS`] (the velocity row twice, the
/// activation row six times), then the cue's rows [`CUE_ROWS`] if any:
/// each row's count in `1..=MAX_FIELDS_PER_ROW`, range `lo < hi`, width
/// positive, at most [`MAX_FIELDS`] in all.
fn features(rows: [FieldRow; 4], cue: Option<[FieldRow; 2]>) -> Result<GaussianFeatures, String> {
    let f = "learner.receptive_fields";
    for (name, r) in FIELD_ROWS.iter().zip(&rows) {
        check_row(&format!("{f}.{name}"), r)?;
    }
    for (name, r) in CUE_ROWS.iter().zip(cue.iter().flatten()) {
        check_row(&format!("{f}.{name}"), r)?;
    }
    let [shoulder, elbow, velocity, activation] = rows;
    let cue_total: usize = cue.iter().flatten().map(|r| r.count).sum();
    let total =
        shoulder.count + elbow.count + 2 * velocity.count + 6 * activation.count + cue_total;
    check(
        total <= MAX_FIELDS,
        f,
        &format!(
            "must have at most {MAX_FIELDS} fields in all (shoulder + elbow + 2 x velocity + 6 x activation{})",
            if cue.is_some() { " + shoulder_to_target + elbow_to_target" } else { "" }
        ),
        total,
    )?;
    let mut all = vec![shoulder, elbow, velocity.clone(), velocity];
    all.extend(std::iter::repeat_n(activation, 6));
    all.extend(cue.into_iter().flatten());
    Ok(GaussianFeatures::new(all))
}

/// One receptive-field row named `field`.
fn check_row(field: &str, r: &FieldRow) -> Result<(), String> {
    check(
        (1..=MAX_FIELDS_PER_ROW).contains(&r.count),
        &format!("{field}.count"),
        &format!("must be in 1..={MAX_FIELDS_PER_ROW}"),
        r.count,
    )?;
    check(
        r.lo.is_finite() && r.hi.is_finite() && r.lo < r.hi,
        &format!("{field}.range"),
        "must be [min, max] with min < max",
        [r.lo, r.hi],
    )?;
    positive(&format!("{field}.width"), r.width)
}

#[cfg(test)]
mod tests;

//! The `learner` section: the actor-critic, its receptive fields and its
//! exploration (docs/MODEL.md section 3).

use super::fixed;
use crate::config::limits::{MAX_FIELDS, MAX_FIELDS_PER_ROW, MAX_HIDDEN};
use crate::config::{check, check_sd, positive, Exploration, Learner};
use crate::learn::{FieldRow, GaussianFeatures, LearnerParams};
use crate::preset::file::{FieldRowFile, LearnerFile};

/// The `learner` section, for the control step `dt`.
pub fn learner(l: &LearnerFile, dt: f64) -> Result<Learner, String> {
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
        check(
            (1..=MAX_HIDDEN).contains(&n),
            field,
            &format!("must be in 1..={MAX_HIDDEN}"),
            n,
        )?;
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
            (1..=MAX_FIELDS_PER_ROW).contains(&r.count),
            &format!("{field}.count"),
            &format!("must be in 1..={MAX_FIELDS_PER_ROW}"),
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
    let total = shoulder.count + elbow.count + 2 * velocity.count + 6 * activation.count;
    check(
        total <= MAX_FIELDS,
        f,
        &format!(
            "must have at most {MAX_FIELDS} fields in all (shoulder + elbow + 2 x velocity + 6 x activation)"
        ),
        total,
    )?;
    let mut rows = vec![shoulder, elbow, velocity.clone(), velocity];
    rows.extend(std::iter::repeat_n(activation, 6));
    let e = &l.exploration;
    check_sd("learner.exploration.initial_sd", e.initial_sd)?;
    check_sd("learner.exploration.final_sd", e.final_sd)?;
    positive("learner.exploration.full_value", e.full_value)?;
    if let Some(sd) = e.with_criterion {
        check_sd("learner.exploration.with_criterion", sd)?;
    }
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
        exploration: Exploration {
            initial_sd: e.initial_sd,
            final_sd: e.final_sd,
            full_value: e.full_value,
            time_constant: e.time_constant,
            with_criterion: e.with_criterion,
        },
    })
}

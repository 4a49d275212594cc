//! The `learner` section: the actor-critic, its receptive fields and its
//! exploration (docs/MODEL.md section 3), checked by [`Learner::new`].

use super::fixed;
use crate::config::{ExplorationParts, Learner, LearnerParts, FIELD_ROWS};
use crate::learn::{FieldRow, LearnerParams};
use crate::preset::file::{FieldRowFile, LearnerFile};

/// The `learner` section, for the control step `dt`.
pub fn learner(l: &LearnerFile, dt: f64) -> Result<Learner, String> {
    let rf = &l.receptive_fields;
    let files = [
        &rf.shoulder_angle,
        &rf.elbow_angle,
        &rf.angular_velocity,
        &rf.activation,
    ];
    let mut rows = Vec::with_capacity(4);
    for (name, r) in FIELD_ROWS.iter().zip(files) {
        rows.push(row(&format!("learner.receptive_fields.{name}"), r)?);
    }
    let rows: [FieldRow; 4] = rows.try_into().expect("four rows");
    let e = &l.exploration;
    Learner::new(
        LearnerParts {
            params: LearnerParams {
                discount: l.discount,
                trace_decay: l.trace_decay,
                actor_rate: l.actor_rate,
                critic_rate: l.critic_rate,
            },
            actor_hidden: l.actor_hidden,
            critic_hidden: l.critic_hidden,
            init_weight: l.init_weight,
            actor_output_bias: l.actor_output_bias,
            critic_output_bias: l.critic_output_bias,
            rows,
            rates_with_criterion: l.rates_with_criterion,
            exploration: ExplorationParts {
                initial_sd: e.initial_sd,
                final_sd: e.final_sd,
                full_value: e.full_value,
                time_constant: e.time_constant,
                with_criterion: e.with_criterion,
            },
        },
        dt,
    )
}

/// One receptive-field row named `field`, its range `[min, max]` of two
/// entries (the rest is checked by [`Learner::new`]).
fn row(field: &str, r: &FieldRowFile) -> Result<FieldRow, String> {
    let [lo, hi]: [f64; 2] = fixed(&format!("{field}.range"), &r.range)?;
    Ok(FieldRow {
        count: r.count,
        lo,
        hi,
        width: r.width,
    })
}

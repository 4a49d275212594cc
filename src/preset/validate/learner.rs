//! The `learner` section: the actor-critic, its receptive fields and its
//! exploration (docs/MODEL.md section 3), checked by [`Learner::new`].

use super::fixed;
use crate::config::{ExplorationParts, Learner, LearnerParts, CUE_ROWS, FIELD_ROWS};
use crate::learn::{FieldRow, LearnerParams};
use crate::preset::file::{FieldRowFile, LearnerFile, ReceptiveFieldsFile};
use crate::task::Task;

/// Receptive fields per cue row when the preset leaves it out (odd, so a
/// centre sits on the target's posture).
pub const DEFAULT_CUE_FIELDS: usize = 9;
/// A default cue row spans this many times the largest distance, in that
/// joint, from the start's posture to a target's (room for an overshoot).
pub const DEFAULT_CUE_SPAN: f64 = 1.2;

/// The `learner` section, for the control step `dt` and the task `task`
/// (whose goals give the cue's rows their defaults).
pub fn learner(l: &LearnerFile, dt: f64, task: &Task) -> Result<Learner, String> {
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
    let cue_rows = cue_rows(rf, task)?;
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
            cue_rows,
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

/// The cue's rows (how far the shoulder and the elbow still have to turn
/// to the target's posture) for a task of several targets: as given, or
/// [`DEFAULT_CUE_FIELDS`] fields of width 1 over `±DEFAULT_CUE_SPAN·m`,
/// with `m` the joint's largest distance from the start's posture to a
/// target's. A single reach has none, and may not set them.
fn cue_rows(rf: &ReceptiveFieldsFile, task: &Task) -> Result<Option<[FieldRow; 2]>, String> {
    let given = [&rf.shoulder_to_target, &rf.elbow_to_target];
    if task.target_count() == 1 {
        for (name, r) in CUE_ROWS.iter().zip(given) {
            if r.is_some() {
                return Err(format!(
                    "`learner.receptive_fields.{name}` is only for a task of several targets (`task.targets`)"
                ));
            }
        }
        return Ok(None);
    }
    let start = task.start_posture();
    let mut rows = Vec::with_capacity(2);
    for (joint, (name, r)) in CUE_ROWS.iter().zip(given).enumerate() {
        rows.push(match r {
            Some(r) => row(&format!("learner.receptive_fields.{name}"), r)?,
            None => {
                let m = (0..task.target_count())
                    .filter_map(|k| task.posture(k))
                    .map(|p| (p[joint] - start[joint]).abs())
                    .fold(0.0, f64::max);
                // Targets that share a joint's angle with the start still
                // get a row of some width (0.1 rad, about 3 cm at the hand).
                let half = DEFAULT_CUE_SPAN * m.max(0.1);
                FieldRow {
                    count: DEFAULT_CUE_FIELDS,
                    lo: -half,
                    hi: half,
                    width: 1.0,
                }
            }
        });
    }
    Ok(Some(rows.try_into().expect("two rows")))
}

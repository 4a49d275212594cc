//! The content of a checkpoint, checked as strictly as a preset before a
//! run is rebuilt from it: the networks' shapes, the knob changes, the
//! random streams, the counters and the per-trial history. Every message
//! names the field and quotes the bad value.

use rand_chacha::ChaCha8Rng;

use super::checkpoint_file::{CheckpointFile, KnobChange, NetworkFile};
use super::knob::KnobId;
use super::metrics::table::{Check, METRICS};
use super::metrics::{Outcome, TrialMetrics};
use super::rngs::{Rngs, TargetSchedule};
use crate::config::check as require;
use crate::config::Config;
use crate::learn::Output;
use crate::preset;

/// Most words a training stream may have drawn per control step and per
/// trial: far above what the exploration and motor noises use (6 Gaussian
/// draws a step each), so only a position no run can reach is refused.
const MAX_WORDS_PER_STEP: u128 = 1024;

/// Checks everything in `file` and its `history` (read from the history
/// file) but the format and version (checked first by
/// `CheckpointFile::into_run`), the history's length against `trials_done`
/// and the weights' values (checked there).
pub(crate) fn check(file: &CheckpointFile, history: &RowChecks) -> Result<(), String> {
    let config = preset::validate(file.preset.clone()).map_err(|e| format!("preset: {e}"))?;
    check_networks(file, &config)?;
    check_knob_changes(&file.knob_changes, file.trials_done, config.plant.dt)?;
    check_rngs(file, &config)?;
    if let Some(e) = &history.first_error {
        return Err(e.clone());
    }
    check_steps_sum(history.steps, file.steps_done)
}

/// What the history's rows say, checked one at a time as they are read
/// (nothing kept per row): the first row a trial cannot have, and the sum
/// of the rows' steps.
#[derive(Clone, Debug, Default)]
pub(crate) struct RowChecks {
    pub first_error: Option<String>,
    pub steps: u64,
    rows: u64,
}

/// What a history row is checked against: the preset's task.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) struct TaskShape {
    /// Control steps per trial.
    pub steps_per_trial: usize,
    /// Targets of the task (1 for a single reach).
    pub targets: usize,
}

impl RowChecks {
    /// Checks the next row against the preset's task `shape` (`None`: the
    /// preset is invalid, which [`check`] reports first).
    pub fn add(&mut self, m: &TrialMetrics, shape: Option<TaskShape>) {
        if let (None, Some(shape)) = (&self.first_error, shape) {
            self.first_error = check_trial(self.rows, m, shape).err();
        }
        self.steps += u64::from(m.steps);
        self.rows += 1;
    }
}

/// The shape `(inputs, hidden, outputs, output kind)` of a network.
type Shape = (usize, usize, usize, Output);

fn shape_text(s: Shape) -> String {
    format!("{}x{}x{} {:?}", s.0, s.1, s.2, s.3)
}

/// Each network has the shape the preset makes: inputs x hidden x outputs
/// and the kind of its output units.
fn check_networks(file: &CheckpointFile, config: &Config) -> Result<(), String> {
    let fields = config.learner.features().len();
    let model = (6, config.forward_model.hidden(), 4, Output::Linear);
    let networks = [
        (
            "actor",
            Some(&file.actor),
            (fields, config.learner.actor_hidden(), 6, Output::Sigmoid),
        ),
        (
            "critic",
            Some(&file.critic),
            (fields, config.learner.critic_hidden(), 1, Output::Linear),
        ),
        ("forward_model", file.forward_model.as_ref(), model),
    ];
    for (field, network, want) in networks {
        let Some(n) = network else { continue };
        let got = (n.inputs, n.hidden, n.outputs, n.output);
        if got != want {
            return Err(format!(
                "`{field}`: the network is {} but the preset makes it {}",
                shape_text(got),
                shape_text(want)
            ));
        }
        check_weight_count(field, n)?;
    }
    if file.forward_model.is_none() && config.sensing.uses_model() {
        return Err(
            "`forward_model`: the forward model's weights are missing (the preset's estimator uses it)"
                .to_string(),
        );
    }
    Ok(())
}

fn check_weight_count(field: &str, n: &NetworkFile) -> Result<(), String> {
    let hidden = n.hidden * (n.inputs + 1);
    let output = n.outputs * (n.hidden + 1);
    require(
        n.hidden_weights.len() == hidden,
        &format!("{field}.hidden_weights"),
        &format!("must have {hidden} weights"),
        n.hidden_weights.len(),
    )?;
    require(
        n.output_weights.len() == output,
        &format!("{field}.output_weights"),
        &format!("must have {output} weights"),
        n.output_weights.len(),
    )
}

/// Every knob change names a knob of the lab, holds a value that knob
/// accepts, and comes in trial order at a trial already done.
pub(crate) fn check_knob_changes(
    changes: &[KnobChange],
    trials_done: u64,
    dt: f64,
) -> Result<(), String> {
    let mut last = 0;
    for (i, c) in changes.iter().enumerate() {
        let field = format!("knob_changes[{i}]");
        require(
            c.trial <= trials_done,
            &format!("{field}.trial"),
            &format!("must be at most trials_done ({trials_done})"),
            c.trial,
        )?;
        require(
            c.trial >= last,
            &format!("{field}.trial"),
            &format!("must not be before the change above it (trial {last})"),
            c.trial,
        )?;
        last = c.trial;
        knob_value(&c.knob, &c.value, dt).map_err(|e| format!("`{field}`: {e}"))?;
    }
    Ok(())
}

/// Checks that `value` is a value of knob `knob` (as the lab writes it),
/// with the rules of the `config` constructor the knob goes through.
fn knob_value(knob: &str, value: &str, dt: f64) -> Result<(), String> {
    KnobId::named(knob)?.parse(value, dt).map(|_| ())
}

/// The training streams are the run's: the seed derived from the preset's
/// master seed, the stream numbers of `rngs.rs`, and a position the run's
/// steps could have reached. (`rand_chacha` keeps 68 bits of a word
/// position and drops the rest when it reads one, so a larger position in
/// the file cannot be seen here.)
fn check_rngs(file: &CheckpointFile, config: &Config) -> Result<(), String> {
    let seed = config.seed;
    let fresh = Rngs::new(seed);
    let most = MAX_WORDS_PER_STEP * u128::from(file.steps_done.saturating_add(file.trials_done));
    for (field, got, want) in [
        (
            "rngs.exploration",
            &file.rngs.exploration,
            &fresh.exploration,
        ),
        ("rngs.motor", &file.rngs.motor, &fresh.motor),
    ] {
        check_stream(field, got, want, seed, most)?;
    }
    let scheduled = config.task.force_field_schedule().is_some();
    match &file.rngs.catch {
        Some(got) => {
            require(
                scheduled,
                "rngs.catch",
                "must be absent without `task.force_field_schedule`",
                "a stream",
            )?;
            check_stream("rngs.catch", got, &Rngs::fresh_catch(seed), seed, most)?;
        }
        None => require(
            !scheduled,
            "rngs.catch",
            "must be present with `task.force_field_schedule`",
            "none",
        )?,
    }
    let targets = config.task.target_count();
    match &file.rngs.targets {
        Some(got) => {
            require(
                targets > 1,
                "rngs.targets",
                "must be absent without `task.targets`",
                "a schedule",
            )?;
            let fresh = TargetSchedule::fresh(seed);
            check_stream("rngs.targets.rng", got.rng(), fresh.rng(), seed, most)?;
            require(
                got.fits(targets),
                "rngs.targets.pending",
                &format!("must hold at most {targets} targets, each below {targets}"),
                "other targets",
            )
        }
        None => require(
            targets == 1,
            "rngs.targets",
            "must be present with `task.targets`",
            "none",
        ),
    }
}

fn check_stream(
    field: &str,
    got: &ChaCha8Rng,
    want: &ChaCha8Rng,
    seed: u64,
    most: u128,
) -> Result<(), String> {
    require(
        got.get_seed() == want.get_seed(),
        &format!("{field}.seed"),
        &format!("must be the one derived from the preset's seed {seed}"),
        got.get_seed(),
    )?;
    require(
        got.get_stream() == want.get_stream(),
        &format!("{field}.stream"),
        &format!("must be {}", want.get_stream()),
        got.get_stream(),
    )?;
    require(
        got.get_word_pos() <= most,
        &format!("{field}.word_pos"),
        &format!("must be at most {most} ({MAX_WORDS_PER_STEP} words per step and trial done)"),
        got.get_word_pos(),
    )
}

/// Trial `i` of the per-trial history: trials numbered 0, 1, 2, ... in order, each of
/// at most `steps_per_trial` steps, with metrics a trial can have (finite;
/// a diverged trial's modelling errors may be NaN).
fn check_trial(i: u64, m: &TrialMetrics, shape: TaskShape) -> Result<(), String> {
    {
        let (steps_per_trial, targets) = (shape.steps_per_trial, shape.targets);
        let field = |name: &str| format!("history[{i}].{name}");
        require(
            m.trial == i,
            &field("trial"),
            &format!("must be {i}"),
            m.trial,
        )?;
        require(
            (1..=steps_per_trial as u64).contains(&u64::from(m.steps)),
            &field("steps"),
            &format!("must be in 1..={steps_per_trial} (the preset's steps per trial)"),
            m.steps,
        )?;
        require(
            m.outcome != Outcome::Timeout || m.steps as usize == steps_per_trial,
            &field("steps"),
            &format!("must be {steps_per_trial} in a trial that timed out"),
            m.steps,
        )?;
        require(
            !m.reached || m.outcome == Outcome::Timeout,
            &field("reached"),
            "must be false in a trial that did not run its full duration",
            m.reached,
        )?;
        require(
            !m.held_goal || m.reached,
            &field("held_goal"),
            "must be false in a trial that did not reach the goal",
            m.held_goal,
        )?;
        // Histories written before the `target` column have none.
        require(
            m.target.is_none_or(|t| (t as usize) < targets),
            &field("target"),
            &format!("must be below {targets} (the preset's targets)"),
            m.target.unwrap_or_default(),
        )?;
        require(
            m.speed_peaks <= m.steps,
            &field("speed_peaks"),
            "must be at most the trial's steps",
            m.speed_peaks,
        )?;
        check_values(m, &field)?;
    }
    Ok(())
}

/// The checks of the metric table ([`Check`]) on trial `m`, quoting
/// `field(name)`: finite numbers every trial has, then those in `[0, 1]`,
/// then the finite optional ones, then those a diverged trial may have
/// non-finite.
fn check_values(m: &TrialMetrics, field: &dyn Fn(&str) -> String) -> Result<(), String> {
    let diverged = m.outcome == Outcome::Diverged;
    let pass = |check: Check, optional: bool| {
        METRICS
            .iter()
            .filter(move |metric| metric.check == check && metric.is_optional() == optional)
    };
    for metric in pass(Check::Finite, false) {
        let v = (metric.value)(m).number().unwrap_or(f64::NAN);
        require(v.is_finite(), &field(metric.name), "must be finite", v)?;
    }
    for metric in pass(Check::Unit, false) {
        let v = (metric.value)(m).number().unwrap_or(f64::NAN);
        require(
            v.is_finite() && (0.0..=1.0).contains(&v),
            &field(metric.name),
            "must be in [0, 1]",
            v,
        )?;
    }
    for metric in pass(Check::Finite, true) {
        let v = (metric.value)(m).number();
        require(
            v.is_none_or(f64::is_finite),
            &field(metric.name),
            "must be finite",
            v,
        )?;
    }
    for metric in pass(Check::FiniteUnlessDiverged, true) {
        let v = (metric.value)(m).number();
        require(
            diverged || v.is_none_or(f64::is_finite),
            &field(metric.name),
            "must be finite (outside a diverged trial)",
            v,
        )?;
    }
    Ok(())
}

/// `steps_done` is `sum`, the history's steps.
fn check_steps_sum(sum: u64, steps_done: u64) -> Result<(), String> {
    require(
        steps_done == sum,
        "steps_done",
        &format!("must be the sum of the history's steps ({sum})"),
        steps_done,
    )
}

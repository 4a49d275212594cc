//! The forward model's settings (docs/MODEL.md 2.2), validated by
//! [`ForwardModelConfig::new`] (fields private), whose errors name the
//! `forward_model.*` field.

use super::learner::{check_hidden, check_init_weight, check_rate};
use super::limits::{MAX_CENTRE, MAX_TEST_TRANSITIONS, SCALE_RANGE};
use super::{check, in_range};
use crate::learn::ForwardModelParams;

/// The forward model's settings. Built only by [`ForwardModelConfig::new`],
/// so every number is in its range.
#[derive(Clone, Debug, PartialEq)]
pub struct ForwardModelConfig {
    params: ForwardModelParams,
    hidden: usize,
    init_weight: f64,
    test_transitions: usize,
    test_every: u64,
}

impl ForwardModelConfig {
    /// The forward model: hidden units in `1..=MAX_HIDDEN`, rate and
    /// initial weight in [0, 10], input centres within `±MAX_CENTRE`,
    /// scales in [`SCALE_RANGE`], `1..=MAX_TEST_TRANSITIONS` held-out
    /// transitions measured every `1..=1000000` trials; errors name the
    /// `forward_model.*` field, checked in the order of the file.
    pub fn new(
        params: ForwardModelParams,
        hidden: usize,
        init_weight: f64,
        test_transitions: usize,
        test_every: u64,
    ) -> Result<Self, String> {
        check_hidden("forward_model.hidden", hidden)?;
        check_rate("forward_model.rate", params.rate)?;
        check_init_weight("forward_model.init_weight", init_weight)?;
        check_scales(&params)?;
        check(
            (1..=MAX_TEST_TRANSITIONS).contains(&test_transitions),
            "forward_model.test_transitions",
            &format!("must be in 1..={MAX_TEST_TRANSITIONS}"),
            test_transitions,
        )?;
        check(
            (1..=1_000_000).contains(&test_every),
            "forward_model.test_every",
            "must be in 1..=1000000",
            test_every,
        )?;
        Ok(Self {
            params,
            hidden,
            init_weight,
            test_transitions,
            test_every,
        })
    }

    /// The rate and the input and target scaling.
    pub fn params(&self) -> ForwardModelParams {
        self.params
    }

    /// Sigmoid hidden units (paper: 12).
    pub fn hidden(&self) -> usize {
        self.hidden
    }

    /// Initial weights uniform in `[-init_weight, init_weight]`.
    pub fn init_weight(&self) -> f64 {
        self.init_weight
    }

    /// Held-out plant transitions the one-step error is measured on.
    pub fn test_transitions(&self) -> usize {
        self.test_transitions
    }

    /// Training trials between two measurements of that error.
    pub fn test_every(&self) -> u64 {
        self.test_every
    }
}

/// Input centres within `±MAX_CENTRE`, input and target scales in
/// [`SCALE_RANGE`].
fn check_scales(p: &ForwardModelParams) -> Result<(), String> {
    for (i, v) in p.input_centre.iter().enumerate() {
        in_range(
            &format!("forward_model.input_centre[{i}]"),
            *v,
            -MAX_CENTRE,
            MAX_CENTRE,
        )?;
    }
    let (lo, hi) = SCALE_RANGE;
    for (i, v) in p.input_scale.iter().enumerate() {
        in_range(&format!("forward_model.input_scale[{i}]"), *v, lo, hi)?;
    }
    for (i, v) in p.target_scale.iter().enumerate() {
        in_range(&format!("forward_model.target_scale[{i}]"), *v, lo, hi)?;
    }
    Ok(())
}

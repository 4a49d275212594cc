//! The `forward_model` section: the neural internal model (docs/MODEL.md
//! 2.2), checked by [`ForwardModelConfig::new`].

use super::fixed;
use crate::config::ForwardModelConfig;
use crate::learn::ForwardModelParams;
use crate::preset::file::ForwardModelFile;

/// The `forward_model` section (its lists of the right lengths).
pub fn forward_model(f: &ForwardModelFile) -> Result<ForwardModelConfig, String> {
    let params = ForwardModelParams {
        rate: f.rate,
        input_centre: fixed("forward_model.input_centre", &f.input_centre)?,
        input_scale: fixed("forward_model.input_scale", &f.input_scale)?,
        target_scale: fixed("forward_model.target_scale", &f.target_scale)?,
    };
    ForwardModelConfig::new(
        params,
        f.hidden,
        f.init_weight,
        f.test_transitions,
        f.test_every,
    )
}

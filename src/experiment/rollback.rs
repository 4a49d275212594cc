//! The divergence rollback of a training trial: a trial that makes any
//! weight non-finite is undone and counted as diverged.

use crate::learn::{ActorCritic, ForwardModel, Weights};

/// The weights at the start of a training trial, restored if the trial
/// makes any of them non-finite.
pub(super) struct Rollback {
    actor: Weights,
    critic: Weights,
    model: Option<Weights>,
}

impl Rollback {
    pub fn take(learner: &ActorCritic, model: Option<&ForwardModel>) -> Self {
        Self {
            actor: learner.actor.weights.clone(),
            critic: learner.critic.weights.clone(),
            model: model.map(|m| m.network.weights.clone()),
        }
    }

    /// Restores the weights if any became non-finite; `true` if it did.
    pub fn restore_if_diverged(
        self,
        learner: &mut ActorCritic,
        model: Option<&mut ForwardModel>,
    ) -> bool {
        let model_finite = model.as_ref().is_none_or(|m| m.network.weights.is_finite());
        if learner.is_finite() && model_finite {
            return false;
        }
        learner.actor.weights = self.actor;
        learner.critic.weights = self.critic;
        if let (Some(m), Some(w)) = (model, self.model) {
            m.network.weights = w;
        }
        true
    }
}

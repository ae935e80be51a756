//! What only FRIQ's trainer does: its checkpoints' state, and the Q values a caller reads.

use super::FriqLearner;
use crate::env::EnvSpec;
use crate::rules::RuleId;
use crate::run::{EpisodeRecord, GreedyEvaluation, LearnError, Learner, Trainer};
use rand_pcg::Pcg64;
use serde::{Deserialize, Serialize};

/// What only FRIQ's trainer does: its checkpoints, and the Q values a caller reads.
impl Trainer<FriqLearner> {
    /// Everything of the trainer's own state a checkpoint needs (the learner's rule base is
    /// saved beside it).
    pub fn state(&self) -> TrainerState {
        TrainerState {
            seed: self.seed,
            episode: self.episode,
            total_steps: self.total_steps,
            converged: self.converged,
            previous: self.previous.clone(),
            snapshot: self.snapshot.clone(),
            exploration: self.learner.exploration().clone(),
            update_limit: self.learner.update_limit(),
            recent_rewards: self.recent_rewards.iter().copied().collect(),
            evaluation: self.evaluation.clone(),
            largest_reward: self.learner.largest_reward(),
        }
    }

    /// A trainer that continues from `state` with `learner` (rebuilt from the checkpoint's
    /// rule base): the rest of the run is the same as if it had never stopped.
    pub fn resume(mut learner: FriqLearner, state: TrainerState) -> Self {
        learner.set_update_limit(state.update_limit);
        learner.set_exploration(state.exploration);
        learner.set_largest_reward(state.largest_reward);
        Self {
            protocol: learner.protocol(),
            learner,
            seed: state.seed,
            episode: state.episode,
            total_steps: state.total_steps,
            previous: state.previous,
            snapshot: state.snapshot,
            converged: state.converged,
            recent_rewards: state.recent_rewards.into(),
            evaluation: state.evaluation,
            interrupt: None,
            online: None,
        }
    }

    /// The Q values of every action in `spec`'s environment at `observation`, as the learner
    /// sees it mid-episode (clipped and quantised as the parameters say).
    ///
    /// # Errors
    /// [`LearnError::Five`] for an observation outside the universes (with clipping off) or
    /// of the wrong length.
    pub fn action_values(&mut self, spec: &EnvSpec, observation: &[f64]) -> Result<Vec<f64>, LearnError> {
        let mut state = observation.to_vec();
        self.protocol.prepare(&mut state);
        Ok(self.learner.q_function_mut().action_values(&state, &spec.actions)?)
    }

    /// The greedy action index at `observation`, as the learner sees it mid-episode, and its
    /// Q value (the first of equal ones).
    ///
    /// # Errors
    /// As [`Trainer::action_values`].
    pub fn greedy_action(&mut self, spec: &EnvSpec, observation: &[f64]) -> Result<(usize, f64), LearnError> {
        let mut state = observation.to_vec();
        self.protocol.prepare(&mut state);
        Ok(self.learner.greedy(&state, &spec.actions)?)
    }
}

/// A trainer's state between episodes, as a checkpoint stores it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TrainerState {
    /// The run's seed.
    pub seed: u64,
    /// Episodes run.
    pub episode: usize,
    /// Steps run.
    pub total_steps: usize,
    /// Whether the stop test has passed.
    pub converged: bool,
    /// The last episode's record (the stop test compares with it).
    pub previous: Option<EpisodeRecord>,
    /// Consequents at the end of the last episode, by rule id.
    pub snapshot: Vec<(RuleId, f64)>,
    /// The exploration stream, where it stands.
    pub exploration: Pcg64,
    /// The reference quirk's update limit.
    pub update_limit: usize,
    /// The rewards of the stop test's window, oldest first.
    #[serde(default)]
    pub recent_rewards: Vec<f64>,
    /// The last greedy evaluation of the stop test.
    #[serde(default)]
    pub evaluation: Option<GreedyEvaluation>,
    /// The largest reward of a step so far (`rules.optimistic_start`).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub largest_reward: Option<f64>,
}

pub(crate) fn snapshot(learner: &FriqLearner) -> Vec<(RuleId, f64)> {
    let base = learner.rule_base();
    let mut v: Vec<(RuleId, f64)> = base.ids().iter().copied().zip(base.consequents().iter().copied()).collect();
    v.sort_by_key(|&(id, _)| id);
    v
}

/// Largest |q change| over rules present in both snapshots (both sorted by id).
pub(crate) fn max_change(before: &[(RuleId, f64)], after: &[(RuleId, f64)]) -> f64 {
    let (mut i, mut j, mut max) = (0, 0, 0.0f64);
    while i < before.len() && j < after.len() {
        match before[i].0.cmp(&after[j].0) {
            std::cmp::Ordering::Less => i += 1,
            std::cmp::Ordering::Greater => j += 1,
            std::cmp::Ordering::Equal => {
                max = max.max((after[j].1 - before[i].1).abs());
                i += 1;
                j += 1;
            }
        }
    }
    max
}

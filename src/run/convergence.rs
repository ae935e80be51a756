//! The stop test a run takes after each episode.

use super::LearnError;
use serde::{Deserialize, Serialize};

/// The stop test, run after each episode `k >= 2`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Convergence {
    /// The reference's test: two identical episodes in a row (rules, steps, reward), the
    /// reward above `min_reward`, and no consequent changed by `max_q_change` or more since
    /// the previous episode.
    Reference {
        /// Total episode reward must exceed this.
        min_reward: f64,
        /// The largest consequent change since the previous episode must stay below this.
        max_q_change: f64,
    },
    /// Gymnasium's kind of test, for environments whose random starts never repeat an
    /// episode: the mean reward of the last `window` episodes above `min_reward`.
    MeanReward {
        /// Episodes whose mean reward is tested.
        window: usize,
        /// The mean must exceed this.
        min_reward: f64,
        /// With more than 0, the test also runs this many greedy episodes on fresh
        /// environment seeds when the window passes, and passes only if their mean reward
        /// exceeds `min_reward` too and nine in ten of them succeed
        /// ([`super::GreedyEvaluation::solves`]): "converged" then means that the policy
        /// solves the task with learning off.
        #[serde(default)]
        greedy_episodes: usize,
    },
}

impl Convergence {
    /// The reward an episode (or the window's mean) must exceed.
    pub fn min_reward(&self) -> f64 {
        match self {
            Convergence::Reference { min_reward, .. } | Convergence::MeanReward { min_reward, .. } => *min_reward,
        }
    }

    /// The greedy episodes on fresh seeds the test asks to pass as well (0: none).
    pub fn greedy_episodes(&self) -> usize {
        match self {
            Convergence::Reference { .. } => 0,
            Convergence::MeanReward { greedy_episodes, .. } => *greedy_episodes,
        }
    }

    /// The greedy episodes to run now, if the test asks for them: after an episode whose
    /// window `passed`, or the budget's `last` (for the run's summary).
    pub fn greedy_check_due(&self, passed: bool, last: bool) -> Option<usize> {
        Some(self.greedy_episodes()).filter(|&n| n > 0 && (passed || last))
    }

    /// The episodes whose mean reward the test takes (the reference's test: each episode's
    /// own).
    pub fn window(&self) -> usize {
        match self {
            Convergence::Reference { .. } => 1,
            Convergence::MeanReward { window, .. } => *window,
        }
    }

    /// Whether the test passes after the episode `record`, given the one before it and the
    /// rewards of the episodes before it (`recent`, oldest first, which this updates: the
    /// mean-reward test keeps its window there).
    pub fn passes(
        &self,
        previous: Option<&super::EpisodeRecord>,
        recent: &mut std::collections::VecDeque<f64>,
        record: &super::EpisodeRecord,
    ) -> bool {
        match *self {
            Convergence::Reference { min_reward, max_q_change } => previous.is_some_and(|prev| {
                prev.rules == record.rules
                    && prev.steps == record.steps
                    && prev.reward == record.reward
                    && record.reward > min_reward
                    && record.max_q_change < max_q_change
            }),
            Convergence::MeanReward { window, min_reward, .. } => {
                recent.push_back(record.reward);
                if recent.len() > window {
                    recent.pop_front();
                }
                recent.len() == window && recent.iter().sum::<f64>() / window as f64 > min_reward
            }
        }
    }

    /// Check the ranges.
    ///
    /// # Errors
    /// [`LearnError::InvalidParameter`] naming `convergence.<field>`.
    pub fn check(&self) -> Result<(), LearnError> {
        if !self.min_reward().is_finite() {
            return Err(LearnError::param("convergence.min_reward", "must be finite"));
        }
        match self {
            Convergence::Reference { max_q_change, .. } if !(max_q_change.is_finite() && *max_q_change > 0.0) => {
                Err(LearnError::param("convergence.max_q_change", format!("{max_q_change} must be positive")))
            }
            Convergence::MeanReward { window: 0, .. } => {
                Err(LearnError::param("convergence.window", "must be at least 1"))
            }
            _ => Ok(()),
        }
    }
}

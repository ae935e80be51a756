//! What a learner gives the [`crate::run::Trainer`]: the training loop, the stop test, the
//! greedy check, interrupts and the run's bookkeeping are written once, and FRIQ
//! ([`crate::learn::FriqLearner`]) and the tile-coding baseline
//! ([`crate::baseline::TileSarsa`]) plug into it.

use super::episode::{Agent, EpisodeOutcome, EpisodeProtocol};
use super::{Convergence, GreedyEvaluation, LearnError};
use crate::env::Environment;
use crate::fri::FriError;
use std::sync::atomic::AtomicBool;

/// A learner that runs episode by episode under the [`crate::run::Trainer`].
pub trait Learner: Clone {
    /// What [`Learner::max_change`] compares: the learner's values at the end of an episode.
    type Snapshot: Clone;

    /// The run begins with `seed`: seed the learner's own random streams from it (both
    /// learners: the `exploration` stream).
    fn start(&mut self, seed: u64);
    /// How an episode runs: its step limit and how observations are prepared.
    fn protocol(&self) -> EpisodeProtocol;
    /// Episodes at most.
    fn max_episodes(&self) -> usize;
    /// The stop test.
    fn convergence(&self) -> &Convergence;
    /// Episode `episode` begins.
    fn begin_episode(&mut self, episode: usize);
    /// The action index to take in `state` (exploring as the learner does) and its value.
    ///
    /// # Errors
    /// The interpolation's errors.
    fn act(&mut self, state: &[f64], actions: &[f64]) -> Result<(usize, f64), FriError>;
    /// A step's reward, as soon as the environment gives it: before the action at `s'` is
    /// chosen and the pair before learns from it (FRIQ's `rules.optimistic_start` raises its
    /// start value here). Nothing by default.
    fn observe_reward(&mut self, _reward: f64) {}
    /// Learn from `(s, a) -> r` with value `q_next` at `s'`; `a` is `actions[action]`.
    ///
    /// # Errors
    /// [`LearnError::NotFinite`] naming episode and step, or the interpolation's errors.
    fn learn(
        &mut self,
        state: &[f64],
        action: usize,
        actions: &[f64],
        reward: f64,
        q_next: f64,
    ) -> Result<(), LearnError>;
    /// The episode has ended, with the action set `actions`, as `outcome` says.
    ///
    /// # Errors
    /// The learner's errors at the end of an episode (FRIQ: those of pruning).
    fn end_episode(&mut self, actions: &[f64], outcome: &EpisodeOutcome) -> Result<(), LearnError>;
    /// Its size: rules (FRIQ), features in use (tile coding).
    fn size(&self) -> usize;
    /// Its values as they stand.
    fn snapshot(&self) -> Self::Snapshot;
    /// The largest change of a value between two snapshots.
    fn max_change(before: &Self::Snapshot, after: &Self::Snapshot) -> f64;
    /// Greedy episodes on fresh seeds, learning off, on a copy of the learner (its state
    /// stays its own): the stop test's check.
    ///
    /// # Errors
    /// The interpolation's errors.
    fn evaluate_on_fresh_seeds(
        &self,
        env: &mut dyn Environment,
        protocol: &EpisodeProtocol,
        seed: u64,
        episode: usize,
        episodes: usize,
    ) -> Result<GreedyEvaluation, LearnError>;
    /// The stop test has passed: what the learner does then (FRIQ: prune to what the policy
    /// needs). Returns whether its size changed.
    ///
    /// # Errors
    /// The learner's errors.
    fn after_convergence(&mut self, _actions: &[f64]) -> Result<bool, LearnError> {
        Ok(false)
    }
}

/// A learner in an episode, as the episode protocol drives it: it acts and learns, and an
/// interrupt ends the episode at the next update.
pub(crate) struct Learning<'a, L> {
    pub(crate) learner: &'a mut L,
    pub(crate) interrupt: Option<&'a AtomicBool>,
    pub(crate) episode: usize,
}

impl<L: Learner> Agent for Learning<'_, L> {
    fn act(&mut self, state: &[f64], actions: &[f64]) -> Result<(usize, f64), FriError> {
        self.learner.act(state, actions)
    }

    fn observe_reward(&mut self, reward: f64) {
        self.learner.observe_reward(reward);
    }

    fn learn(
        &mut self,
        state: &[f64],
        action: usize,
        actions: &[f64],
        reward: f64,
        q_next: f64,
    ) -> Result<(), LearnError> {
        super::check_interrupt(self.interrupt, self.episode)?;
        self.learner.learn(state, action, actions, reward, q_next)
    }
}

//! FRIQ's policy with learning off: the episode protocol of a configuration, the greedy agent
//! over a Q-function, and one greedy episode.

use super::{FriqConfig, QFunction};
use crate::env::Environment;
use crate::fri::FriError;
use crate::run::{Agent, EpisodeOutcome, EpisodeProtocol, LearnError, play_episode};

impl FriqConfig {
    /// The protocol of a checked configuration.
    pub fn protocol(&self) -> EpisodeProtocol {
        let config = self;
        EpisodeProtocol {
            max_steps: config.params.episode.max_steps,
            quantise_start: config.params.episode.quantise_start,
            grid: config.observation_grid.clone().filter(|_| config.params.episode.quantise_observations),
            clip: config
                .params
                .episode
                .clip_observations
                .then(|| config.params.interpolation.universes.iter().map(|u| (u.lo, u.hi)).collect()),
            zero_terminal_value: config.params.update.zero_terminal_value,
        }
    }
}

pub(crate) struct Greedy<'a>(pub(crate) &'a mut QFunction);

impl Agent for Greedy<'_> {
    fn act(&mut self, state: &[f64], actions: &[f64]) -> Result<(usize, f64), FriError> {
        self.0.best_action(state, actions)
    }

    fn learn(&mut self, _: &[f64], _: usize, _: &[f64], _: f64, _: f64) -> Result<(), LearnError> {
        Ok(())
    }
}

/// One greedy episode with learning off: how the rule base performs as it is.
///
/// # Errors
/// As a learning episode: an observation outside a universe or not finite.
///
/// # Examples
/// ```
/// use hfriq::env::{Environment, MountainCar};
/// use hfriq::learn::{evaluate_greedy, QFunction};
/// use hfriq::registry::preset;
/// let mut env = MountainCar::new();
/// let config = preset("friq-reference", env.spec()).unwrap().check_for(env.spec()).unwrap();
/// let mut q = QFunction::new(config.corner_rule_base(), config.five().clone()).unwrap();
/// let outcome = evaluate_greedy(&mut env, &config, &mut q, 0).unwrap();
/// assert!(!outcome.succeeded, "the corner rules alone know nothing");
/// assert_eq!(outcome.steps, 1000);
/// ```
pub fn evaluate_greedy(
    env: &mut dyn Environment,
    config: &FriqConfig,
    q: &mut QFunction,
    seed: u64,
) -> Result<EpisodeOutcome, LearnError> {
    play_episode(env, &config.protocol(), Some(seed), 1, &mut Greedy(q))
}

//! Greedy evaluation over fresh environment seeds: what a run's policy does with learning
//! off, as stable-baselines3's `evaluate_policy` reports it. The stop test of the Gymnasium
//! presets asks it to pass too, and a run's summary carries the last one.

use super::LearnError;
use super::episode::{Agent, EpisodeProtocol, play_episode};
use crate::env::Environment;
use serde::{Deserialize, Serialize};

/// How the greedy policy did over episodes on fresh environment seeds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GreedyEvaluation {
    /// After which learning episode it was made.
    pub after_episode: usize,
    /// Greedy episodes run.
    pub episodes: usize,
    /// Their mean total reward.
    pub mean_reward: f64,
    /// The standard deviation of their total rewards (over the episodes, not a sample's).
    pub sd_reward: f64,
    /// Their mean length.
    pub mean_steps: f64,
    /// How many succeeded as the environment counts success (the goal reached; the pole up
    /// at the end; any episode of Pendulum).
    pub successes: usize,
}

impl GreedyEvaluation {
    /// Whether it shows a solved task: the mean reward above `min_reward` and at least nine
    /// episodes in ten succeeding.
    pub fn solves(&self, min_reward: f64) -> bool {
        self.mean_reward > min_reward && self.successes * 10 >= self.episodes * 9
    }
}

/// The environment seed of greedy episode `i` of the evaluation after learning episode
/// `episode` of a run with seed `seed`: a named stream of its own, so evaluating never moves
/// a learning stream, and each evaluation meets start states learning has not.
pub fn evaluation_seed(seed: u64, episode: usize, i: usize) -> u64 {
    crate::seeds::derive_seed(seed, &format!("greedy-evaluation/{episode}/{i}"))
}

/// Run `episodes` greedy episodes of `agent` in `env` on fresh seeds ([`evaluation_seed`]),
/// then put the environment's random stream back where it was, so that learning goes on as
/// if no evaluation had been made.
pub(crate) fn evaluate_on_fresh_seeds(
    env: &mut dyn Environment,
    protocol: &EpisodeProtocol,
    seed: u64,
    after_episode: usize,
    episodes: usize,
    agent: &mut impl Agent,
) -> Result<GreedyEvaluation, LearnError> {
    let stream = env.random_state();
    let mut rewards = Vec::with_capacity(episodes);
    let (mut steps, mut successes) = (0usize, 0usize);
    for i in 0..episodes {
        let outcome = play_episode(env, protocol, Some(evaluation_seed(seed, after_episode, i)), after_episode, agent)?;
        rewards.push(outcome.reward);
        steps += outcome.steps;
        successes += usize::from(outcome.succeeded);
    }
    if let Some(stream) = stream {
        env.set_random_state(stream);
    }
    let n = episodes.max(1) as f64;
    let mean_reward = rewards.iter().sum::<f64>() / n;
    let sd_reward = (rewards.iter().map(|r| (r - mean_reward).powi(2)).sum::<f64>() / n).sqrt();
    Ok(GreedyEvaluation { after_episode, episodes, mean_reward, sd_reward, mean_steps: steps as f64 / n, successes })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::gym::GymMountainCar;
    use crate::learn::Greedy;
    use crate::learn::QFunction;

    #[test]
    fn an_evaluation_leaves_the_environments_stream_where_it_was() {
        let mut env = GymMountainCar::new();
        let spec = env.spec().clone();
        let config = crate::registry::preset("friq-dense", &spec).unwrap().check_for(&spec).unwrap();
        let mut q = QFunction::new(config.corner_rule_base(), config.five().clone()).unwrap();
        let mut observation = [0.0; 2];
        env.reset(Some(3), &mut observation);
        let before = env.random_state();
        let protocol = config.protocol();
        let e = evaluate_on_fresh_seeds(&mut env, &protocol, 3, 1, 4, &mut Greedy(&mut q)).unwrap();
        assert_eq!(env.random_state(), before);
        assert_eq!((e.episodes, e.after_episode), (4, 1));
        // The grid's flat start knows nothing: every episode runs out of time.
        assert_eq!((e.successes, e.mean_reward, e.mean_steps, e.sd_reward), (0, -200.0, 200.0, 0.0));
        assert!(!e.solves(-150.0));
        let of_ten = |successes, mean_reward| GreedyEvaluation { episodes: 10, successes, mean_reward, ..e.clone() };
        assert!(of_ten(9, -120.0).solves(-150.0));
        assert!(!of_ten(8, -120.0).solves(-150.0), "nine in ten must succeed");
        assert!(!of_ten(10, -160.0).solves(-150.0), "and the mean reward pass");
    }
}

//! One episode of the protocol of docs/design.md §3.1, written once for learning and for greedy evaluation.

use super::{FriqConfig, LearnError, ObservationGrid, QFunction};
use crate::env::Environment;
use crate::fri::FriError;
use serde::Serialize;

/// How an episode is played: its length and how observations are quantised.
#[derive(Debug, Clone)]
pub struct EpisodeProtocol {
    max_steps: usize,
    quantise_start: bool,
    grid: Option<ObservationGrid>,
    /// `(lo, hi)` per state dimension when observations are clipped into the universes.
    clip: Option<Vec<(f64, f64)>>,
    zero_terminal_value: bool,
}

impl EpisodeProtocol {
    /// The protocol of a checked configuration.
    pub fn of(config: &FriqConfig) -> Self {
        Self {
            max_steps: config.params.episode.max_steps,
            quantise_start: config.params.episode.quantise_start,
            grid: config.observation_grid.clone(),
            clip: config
                .params
                .episode
                .clip_observations
                .then(|| config.params.interpolation.universes.iter().map(|u| (u.lo, u.hi)).collect()),
            zero_terminal_value: config.params.update.zero_terminal_value,
        }
    }

    fn clip(&self, state: &mut [f64]) {
        if let Some(bounds) = &self.clip {
            for (x, &(lo, hi)) in state.iter_mut().zip(bounds) {
                *x = x.clamp(lo, hi);
            }
        }
    }

    fn quantise(&self, state: &mut [f64]) {
        if let Some(grid) = &self.grid {
            grid.quantise(state);
        }
    }
}

/// What an episode gave.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EpisodeOutcome {
    /// Steps taken.
    pub steps: usize,
    /// Total reward.
    pub reward: f64,
    /// Whether it ended in a terminal state.
    pub terminated: bool,
    /// Whether it succeeded as the environment counts success ([`crate::env::Terminal`]: the
    /// goal reached; the pole still up at the end; any episode of Pendulum).
    pub succeeded: bool,
}

/// Something that acts, and perhaps learns, in an episode.
pub(crate) trait Agent {
    /// The action index to take in `state` and its Q value.
    fn act(&mut self, state: &[f64], actions: &[f64]) -> Result<(usize, f64), FriError>;
    /// Learn from `(s, a) -> r` with greedy value `q_next` at `s'`.
    fn learn(&mut self, state: &[f64], action: f64, reward: f64, q_next: f64) -> Result<(), LearnError>;
}

/// Play one episode: `a = act(s)`; each step `s' = step(a)`, `a' = act(s')`,
/// `learn(s, a, r, Q(s', a'))`, `s = s'`, `a = a'`; until a terminal state, a truncation or
/// `max_steps`.
pub(crate) fn play_episode(
    env: &mut dyn Environment,
    protocol: &EpisodeProtocol,
    reset_seed: Option<u64>,
    episode: usize,
    agent: &mut impl Agent,
) -> Result<EpisodeOutcome, LearnError> {
    let actions = env.spec().actions.clone();
    let n = env.spec().observation.len();
    let (mut state, mut next) = (vec![0.0; n], vec![0.0; n]);
    env.reset(reset_seed, &mut state);
    check_observation(&state, episode, 0)?;
    protocol.clip(&mut state);
    if protocol.quantise_start {
        protocol.quantise(&mut state);
    }
    let interpolation = |step: usize| move |source| LearnError::Interpolation { episode, step, source };
    let mut action = agent.act(&state, &actions).map_err(interpolation(0))?.0;
    let terminal = env.spec().terminal;
    let mut outcome = EpisodeOutcome { steps: 0, reward: 0.0, terminated: false, succeeded: terminal.succeeded(false) };
    for step in 1..=protocol.max_steps {
        let result = env.step(action, &mut next);
        check_observation(&next, episode, step)?;
        protocol.clip(&mut next);
        protocol.quantise(&mut next);
        let (next_action, mut q_next) = agent.act(&next, &actions).map_err(interpolation(step))?;
        if result.terminated && protocol.zero_terminal_value {
            q_next = 0.0;
        }
        // The learner names a TD update that is not finite itself.
        agent.learn(&state, actions[action], result.reward, q_next).map_err(|e| match e {
            LearnError::Five(source) => LearnError::Interpolation { episode, step, source },
            other => other,
        })?;
        outcome.steps = step;
        outcome.reward += result.reward;
        state.copy_from_slice(&next);
        action = next_action;
        if result.terminated || result.truncated {
            outcome.terminated = result.terminated;
            outcome.succeeded = terminal.succeeded(result.terminated);
            break;
        }
    }
    Ok(outcome)
}

fn check_observation(obs: &[f64], episode: usize, step: usize) -> Result<(), LearnError> {
    match obs.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(k) => Err(LearnError::NotFinite { episode, step, what: format!("observation[{k}] = {}", obs[k]) }),
    }
}

struct Greedy<'a>(&'a mut QFunction);

impl Agent for Greedy<'_> {
    fn act(&mut self, state: &[f64], actions: &[f64]) -> Result<(usize, f64), FriError> {
        self.0.best_action(state, actions)
    }

    fn learn(&mut self, _: &[f64], _: f64, _: f64, _: f64) -> Result<(), LearnError> {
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
/// use hfriq::presets::preset;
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
    play_episode(env, &EpisodeProtocol::of(config), Some(seed), 1, &mut Greedy(q))
}

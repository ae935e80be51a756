//! One episode of the protocol of docs/design.md §3.1, written once for learning and for greedy evaluation.

use super::{LearnError, ObservationGrid};
use crate::env::{Environment, StepOutcome};
use crate::fri::FriError;
use serde::Serialize;

/// How an episode is played: its length and how observations are quantised.
#[derive(Debug, Clone)]
pub struct EpisodeProtocol {
    pub(crate) max_steps: usize,
    pub(crate) quantise_start: bool,
    pub(crate) grid: Option<ObservationGrid>,
    /// `(lo, hi)` per state dimension when observations are clipped into the universes.
    pub(crate) clip: Option<Vec<(f64, f64)>>,
    pub(crate) zero_terminal_value: bool,
}

impl EpisodeProtocol {
    /// The protocol of a learner that sees observations as they come (no clipping, no
    /// grid): `max_steps` per episode, a terminal state worth 0.
    pub(crate) fn plain(max_steps: usize) -> Self {
        Self { max_steps, quantise_start: false, grid: None, clip: None, zero_terminal_value: true }
    }

    /// What the learner sees of an observation in the middle of an episode: clipped into the
    /// universes and quantised, as the parameters say.
    pub fn prepare(&self, observation: &mut [f64]) {
        self.clip(observation);
        self.quantise(observation);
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
    /// Whether it ended without one: the environment's time limit or `max_steps`.
    pub truncated: bool,
    /// Whether it ended at the goal (a terminal state of an environment whose terminal states
    /// are goals, [`crate::env::Terminal::Goal`]).
    pub reached_goal: bool,
    /// Whether it succeeded as the environment counts success ([`crate::env::Terminal`]: the
    /// goal reached; the pole still up at the end; any episode of Pendulum).
    pub succeeded: bool,
}

impl EpisodeOutcome {
    /// The record of episode `episode` that ended so, with `rules` (or features) at its end
    /// and its largest consequent change, after the stop test `test` has judged it against
    /// the `previous` record and the rewards of the `recent` episodes (both updated); returns
    /// the record and whether the test passed.
    pub(crate) fn judge(
        &self,
        episode: usize,
        rules: usize,
        max_q_change: f64,
        test: &super::Convergence,
        previous: &mut Option<super::EpisodeRecord>,
        recent: &mut std::collections::VecDeque<f64>,
    ) -> (super::EpisodeRecord, bool) {
        let record = super::EpisodeRecord {
            episode,
            steps: self.steps,
            reward: self.reward,
            rules,
            max_q_change,
            reached_goal: self.reached_goal,
            terminated: self.terminated,
            truncated: self.truncated,
        };
        let passed = test.passes(previous.as_ref(), recent, &record);
        *previous = Some(record.clone());
        (record, passed)
    }
}

/// Something that acts, and perhaps learns, in an episode.
pub(crate) trait Agent {
    /// The action index to take in `state` and its Q value.
    fn act(&mut self, state: &[f64], actions: &[f64]) -> Result<(usize, f64), FriError>;
    /// A step's reward, before the action at `s'` is chosen (see `Learner::observe_reward`).
    fn observe_reward(&mut self, _reward: f64) {}
    /// Learn from `(s, a) -> r` with greedy value `q_next` at `s'`; `a` is `actions[action]`.
    fn learn(
        &mut self,
        state: &[f64],
        action: usize,
        actions: &[f64],
        reward: f64,
        q_next: f64,
    ) -> Result<(), LearnError>;
}

/// One episode as it unfolds: the state the learner sees, the action chosen for it, and what
/// the episode has given so far. [`play_episode`] drives it with an [`Environment`]; a loop
/// outside (a Python agent's `act` and `observe`) drives it with transitions of its own, so
/// the protocol is written once.
#[derive(Debug, Clone)]
pub(crate) struct EpisodeRun {
    episode: usize,
    state: Vec<f64>,
    next: Vec<f64>,
    action: usize,
    outcome: EpisodeOutcome,
}

impl EpisodeRun {
    /// Start episode `episode` at `observation` (the environment's reset): check, clip and
    /// perhaps quantise it, and choose the first action.
    pub(crate) fn start(
        protocol: &EpisodeProtocol,
        episode: usize,
        observation: &[f64],
        actions: &[f64],
        terminal: crate::env::Terminal,
        agent: &mut impl Agent,
    ) -> Result<Self, LearnError> {
        check_observation(observation, episode, 0)?;
        let mut state = observation.to_vec();
        protocol.clip(&mut state);
        if protocol.quantise_start {
            protocol.quantise(&mut state);
        }
        let action =
            agent.act(&state, actions).map_err(|source| LearnError::Interpolation { episode, step: 0, source })?.0;
        let outcome = EpisodeOutcome {
            steps: 0,
            reward: 0.0,
            terminated: false,
            truncated: false,
            reached_goal: false,
            succeeded: terminal.succeeded(false, observation),
        };
        Ok(Self { episode, next: state.clone(), state, action, outcome })
    }

    /// The action index to take now.
    pub(crate) fn action(&self) -> usize {
        self.action
    }

    /// What the episode has given so far.
    pub(crate) fn outcome(&self) -> EpisodeOutcome {
        self.outcome
    }

    /// Take the step the action led to: `result` and the new `observation`. The next action
    /// is chosen, the learner learns from the transition, and the state moves on. Returns
    /// whether the episode has ended (a terminal state, a truncation, or `max_steps`).
    pub(crate) fn advance(
        &mut self,
        protocol: &EpisodeProtocol,
        result: StepOutcome,
        observation: &[f64],
        actions: &[f64],
        terminal: crate::env::Terminal,
        agent: &mut impl Agent,
    ) -> Result<bool, LearnError> {
        let (episode, step) = (self.episode, self.outcome.steps + 1);
        check_observation(observation, episode, step)?;
        // Refused before anything learns from it: an optimistic start would raise the whole
        // Q-function by it.
        if !result.reward.is_finite() {
            let what = format!("the environment's reward {}", result.reward);
            return Err(LearnError::NotFinite { episode, step, what });
        }
        self.next.copy_from_slice(observation);
        protocol.clip(&mut self.next);
        protocol.quantise(&mut self.next);
        agent.observe_reward(result.reward);
        let (next_action, mut q_next) =
            agent.act(&self.next, actions).map_err(|source| LearnError::Interpolation { episode, step, source })?;
        if result.terminated && protocol.zero_terminal_value {
            q_next = 0.0;
        }
        // The learner names a TD update that is not finite itself.
        agent.learn(&self.state, self.action, actions, result.reward, q_next).map_err(|e| match e {
            LearnError::Five(source) => LearnError::Interpolation { episode, step, source },
            other => other,
        })?;
        self.outcome.steps = step;
        self.outcome.reward += result.reward;
        std::mem::swap(&mut self.state, &mut self.next);
        self.action = next_action;
        if result.terminated || result.truncated {
            self.outcome.terminated = result.terminated;
            self.outcome.truncated = !result.terminated;
            self.outcome.reached_goal = result.terminated && terminal == crate::env::Terminal::Goal;
            self.outcome.succeeded = terminal.succeeded(result.terminated, observation);
            return Ok(true);
        }
        self.outcome.truncated = step >= protocol.max_steps;
        if self.outcome.truncated {
            self.outcome.succeeded = terminal.succeeded(false, observation);
        }
        Ok(self.outcome.truncated)
    }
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
    let terminal = env.spec().terminal;
    let mut observation = vec![0.0; env.spec().observation.len()];
    env.reset(reset_seed, &mut observation);
    let mut run = EpisodeRun::start(protocol, episode, &observation, &actions, terminal, agent)?;
    loop {
        let result = env.step(run.action(), &mut observation);
        if run.advance(protocol, result, &observation, &actions, terminal, agent)? {
            return Ok(run.outcome());
        }
    }
}

fn check_observation(obs: &[f64], episode: usize, step: usize) -> Result<(), LearnError> {
    match obs.iter().position(|x| !x.is_finite()) {
        None => Ok(()),
        Some(k) => Err(LearnError::NotFinite { episode, step, what: format!("observation[{k}] = {}", obs[k]) }),
    }
}

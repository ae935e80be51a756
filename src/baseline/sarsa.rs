use super::{TileCoder, TileSarsaConfig};
use crate::env::Environment;
use crate::fri::FriError;
use crate::learn::EligibilityTraces;
use crate::run::{
    Agent, Convergence, EpisodeOutcome, EpisodeProtocol, GreedyEvaluation, LearnError, Learner, evaluate_on_fresh_seeds,
};
use rand::RngExt;
use rand_pcg::Pcg64;

/// Linear Sarsa(λ) over binary tile features with replacing traces (Sutton and Barto, 2nd
/// ed., §12.7): `δ = r + γ Q(s', a') − Q(s, a)`, the traces of the features of `(s, a)` set to
/// 1, every weight moved by `(alpha / tilings) δ z`, the traces decayed by `γ λ`.
///
/// Actions are ε-greedy from the run's `exploration` stream, greedy ties broken at random
/// from it (all actions tie at Q₀ before learning).
#[derive(Debug, Clone)]
pub struct TileSarsa {
    config: TileSarsaConfig,
    coder: TileCoder,
    weights: Vec<f64>,
    traces: EligibilityTraces,
    exploration: Pcg64,
    /// The actions tied for the best (scratch).
    ties: Vec<usize>,
    /// Episode and step of the current update, for its errors.
    episode: usize,
    step: usize,
}

impl TileSarsa {
    /// A learner of `config`; its `exploration` stream is seeded by [`Learner::start`] (with
    /// seed 0 until then).
    pub fn new(config: TileSarsaConfig) -> Self {
        let p = config.params();
        let coder = TileCoder::new(p.tilings, p.bounds.clone(), p.tiles.clone(), p.memory);
        let w0 = p.initial_q / p.tilings as f64;
        Self {
            weights: vec![w0; p.memory],
            traces: EligibilityTraces::new(p.gamma, p.lambda, p.memory),
            coder,
            config,
            exploration: crate::seeds::stream(0, "exploration"),
            ties: Vec::new(),
            episode: 0,
            step: 0,
        }
    }

    /// The configuration.
    pub fn config(&self) -> &TileSarsaConfig {
        &self.config
    }

    /// The weights (one per feature of the table).
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The features in use: the baseline's counterpart of a rule count.
    pub fn features_used(&self) -> usize {
        self.coder.features_used()
    }

    /// Tiles that share a weight by hash because the table was full.
    pub fn collisions(&self) -> u64 {
        self.coder.collisions()
    }

    /// `Q(state, action)`.
    pub fn value(&mut self, state: &[f64], action: usize) -> f64 {
        self.coder.tiles_of(state, action).iter().map(|&i| self.weights[i]).sum()
    }

    /// Start an episode: no traces.
    pub fn begin_episode(&mut self) {
        self.traces.clear();
    }

    /// The greedy action (ties at random) and its value.
    pub fn greedy(&mut self, state: &[f64], actions: usize) -> (usize, f64) {
        let best = self.best_actions(state, actions);
        let pick = if self.ties.len() > 1 {
            self.ties[self.exploration.random_range(0..self.ties.len())]
        } else {
            self.ties[0]
        };
        (pick, best)
    }

    /// The greedy action and its value, ties to the first action: the policy with learning
    /// off, which draws nothing from the exploration stream.
    pub fn greedy_first(&mut self, state: &[f64], actions: usize) -> (usize, f64) {
        let best = self.best_actions(state, actions);
        (self.ties.first().copied().unwrap_or(0), best)
    }

    /// The largest `Q(state, a)` over the `actions`, with the actions that reach it in `ties`.
    fn best_actions(&mut self, state: &[f64], actions: usize) -> f64 {
        let mut best = f64::NEG_INFINITY;
        self.ties.clear();
        for a in 0..actions {
            let q = self.value(state, a);
            if q > best {
                best = q;
                self.ties.clear();
            }
            if q == best {
                self.ties.push(a);
            }
        }
        best
    }

    /// One Sarsa(λ) update of `(state, action) -> reward` with `q_next = Q(s', a')` (0 at a
    /// terminal state).
    ///
    /// # Errors
    /// [`LearnError::NotFinite`] when the TD error is not finite.
    pub fn update(&mut self, state: &[f64], action: usize, reward: f64, q_next: f64) -> Result<f64, LearnError> {
        let p = self.config.params();
        let (gamma, step) = (p.gamma, p.alpha / p.tilings as f64);
        let q = self.value(state, action);
        let td = reward + gamma * q_next - q;
        if !td.is_finite() {
            let what = format!("TD error {td} (reward {reward}, Q(s', a') = {q_next}, Q(s, a) = {q})");
            return Err(LearnError::NotFinite { episode: 0, step: 0, what });
        }
        // The traces were decayed for this step at the end of the one before.
        self.traces.mark_features(self.coder.tiles_of(state, action));
        self.traces.apply_to_and_decay(&mut self.weights, step * td);
        Ok(td)
    }
}

/// The baseline under the [`crate::run::Trainer`], in FRIQ's protocol: ε-greedy actions
/// from its `exploration` stream, its size the features in use, its values the weights.
impl Learner for TileSarsa {
    type Snapshot = Vec<f64>;

    fn start(&mut self, seed: u64) {
        self.exploration = crate::seeds::stream(seed, "exploration");
    }

    fn protocol(&self) -> EpisodeProtocol {
        EpisodeProtocol::plain(self.config.params().max_steps)
    }

    fn max_episodes(&self) -> usize {
        self.config.params().max_episodes
    }

    fn convergence(&self) -> &Convergence {
        &self.config.params().convergence
    }

    fn begin_episode(&mut self, episode: usize) {
        (self.episode, self.step) = (episode, 0);
        TileSarsa::begin_episode(self);
    }

    fn act(&mut self, state: &[f64], actions: &[f64]) -> Result<(usize, f64), FriError> {
        let epsilon = self.config.params().epsilon;
        if epsilon > 0.0 && self.exploration.random::<f64>() < epsilon {
            let a = self.exploration.random_range(0..actions.len());
            return Ok((a, self.value(state, a)));
        }
        Ok(self.greedy(state, actions.len()))
    }

    fn learn(&mut self, state: &[f64], action: usize, _: &[f64], reward: f64, q_next: f64) -> Result<(), LearnError> {
        self.step += 1;
        let (episode, step) = (self.episode, self.step);
        self.update(state, action, reward, q_next).map(|_| ()).map_err(|e| match e {
            LearnError::NotFinite { what, .. } => LearnError::NotFinite { episode, step, what },
            other => other,
        })
    }

    fn end_episode(&mut self, _: &[f64], _: &EpisodeOutcome) -> Result<(), LearnError> {
        Ok(())
    }

    fn size(&self) -> usize {
        self.features_used()
    }

    fn snapshot(&self) -> Vec<f64> {
        self.weights.clone()
    }

    fn max_change(before: &Vec<f64>, after: &Vec<f64>) -> f64 {
        after.iter().zip(before).map(|(a, b)| (a - b).abs()).fold(0.0, f64::max)
    }

    fn evaluate_on_fresh_seeds(
        &self,
        env: &mut dyn Environment,
        protocol: &EpisodeProtocol,
        seed: u64,
        episode: usize,
        episodes: usize,
    ) -> Result<GreedyEvaluation, LearnError> {
        // On a copy: a tile first seen here would otherwise take an index of the table.
        let mut probe = self.clone();
        evaluate_on_fresh_seeds(env, protocol, seed, episode, episodes, &mut GreedyTiles(&mut probe))
    }
}

/// The baseline's greedy policy as an episode agent, learning off.
struct GreedyTiles<'a>(&'a mut TileSarsa);

impl Agent for GreedyTiles<'_> {
    fn act(&mut self, state: &[f64], actions: &[f64]) -> Result<(usize, f64), FriError> {
        Ok(self.0.greedy_first(state, actions.len()))
    }

    fn learn(&mut self, _: &[f64], _: usize, _: &[f64], _: f64, _: f64) -> Result<(), LearnError> {
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::Environment;
    use crate::env::gym::GymMountainCar;

    fn learner() -> TileSarsa {
        let params = crate::registry::baseline(GymMountainCar::new().spec()).unwrap();
        TileSarsa::new(params.check(2).unwrap())
    }

    #[test]
    fn one_update_moves_q_by_alpha_times_the_td_error() {
        let mut l = learner();
        let s = [-0.5, 0.0];
        l.update(&s, 1, -1.0, 0.0).unwrap();
        // alpha 0.5 over 8 tilings, all eight features of (s, 1) traced 1: Q moves by 0.5 δ.
        assert!((l.value(&s, 1) - -0.5).abs() < 1e-12);
        assert_eq!(l.value(&s, 0), 0.0);
    }

    #[test]
    fn traces_carry_a_later_error_back_to_earlier_states_and_episodes_clear_them() {
        let mut l = learner();
        let (s0, s1) = ([-0.5, 0.0], [-0.3, 0.03]);
        l.update(&s0, 0, 0.0, 0.0).unwrap();
        l.update(&s1, 0, -1.0, 0.0).unwrap();
        let carried = l.value(&s0, 0);
        // s0's features kept trace γλ = 0.9 (γ = 1 on Mountain car).
        assert!((carried - -0.5 * 0.9).abs() < 1e-12, "{carried}");
        l.begin_episode();
        let next = l.value(&s1, 0);
        l.update(&s1, 0, -1.0, next).unwrap();
        assert_eq!(l.value(&s0, 0), carried, "a new episode starts without traces");
    }

    #[test]
    fn a_non_finite_td_error_is_an_error() {
        let mut l = learner();
        assert!(matches!(l.update(&[-0.5, 0.0], 0, f64::NAN, 0.0), Err(LearnError::NotFinite { .. })));
    }
}

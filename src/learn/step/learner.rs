use super::{ConsequentStep, EligibilityTraces, InsertionTest};
use crate::env::Environment;
use crate::fri::FriError;
use crate::knowledge::{
    AdviceBootstrap, DistanceMerging, GradientTuning, PruningParams, RuleEditor, prune_redundant, prune_to_policy,
};
use crate::learn::Greedy;
use crate::learn::trainer::{max_change, snapshot};
use crate::learn::{FriqConfig, QFunction, Weights};
use crate::rules::{RuleBase, RuleId, RuleKind};
use crate::run::{
    Convergence, EpisodeOutcome, EpisodeProtocol, GreedyEvaluation, LearnError, Learner, evaluate_on_fresh_seeds,
};
use rand::RngExt;
use rand_pcg::Pcg64;
use std::borrow::Cow;

/// What one learner update did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// The TD update `dQ = alpha (r + gamma Q(s', a') - Q(s, a))`, its TD error clipped to
    /// `±update.max_td_error` if that is set.
    pub dq: f64,
    /// The rule inserted, if one was.
    pub inserted: Option<RuleId>,
}

/// The FRIQ learner: a Q-function and the parts of its learning step, each chosen once from a
/// validated configuration.
///
/// One update (docs/design.md §2, §4, §6.0) computes the TD error and `dQ = alpha TD`. When `dQ` is large
/// (`dQ > dq_upper` or `dQ < dq_lower`) the [`InsertionTest`] may add a rule; where it does
/// not and [`GradientTuning`] is on, the rules near `(s, a)` are tuned and then
/// [`DistanceMerging`] merges those that came close to others. Otherwise the
/// [`ConsequentStep`] moves the consequents of the rules near `(s, a)`.
#[derive(Debug, Clone)]
pub struct FriqLearner {
    config: FriqConfig,
    q: QFunction,
    insertion: InsertionTest,
    consequents: ConsequentStep,
    tuning: Option<GradientTuning>,
    merging: Option<DistanceMerging>,
    /// Redundant-rule removal at the end of an episode, with the grid states it judges on.
    pruning: Option<(PruningParams, Vec<Vec<f64>>)>,
    /// Which grid states the episode visited (for pruning).
    visited: Vec<bool>,
    /// The states off the grid that the episode updated from, with quantised observations:
    /// an unquantised start state (`episode.quantise_start = false`). Pruning keeps the
    /// values there as it keeps those on the episode's path, and the pass at convergence
    /// keeps the greedy action there, so that the episode still starts as it did. Kept from
    /// the end of an episode, where both passes judge on it, to the start of the next.
    off_grid: Vec<Vec<f64>>,
    /// Eligibility traces over the rules, when `update.trace_decay` is not 0.
    traces: Option<EligibilityTraces>,
    /// (s, a) of the current update (scratch).
    point: Vec<f64>,
    /// Episode and step of the current update, for the merge log.
    episode: usize,
    step: usize,
    /// The run's `exploration` stream (ε-greedy actions), seeded by `Learner::start`.
    exploration: Pcg64,
    /// The largest reward of a step so far, when `rules.optimistic_start` is on (the start
    /// value follows from it).
    largest_reward: Option<f64>,
}

impl FriqLearner {
    /// A learner starting from `initial` (the corner rules, perhaps with expert rules).
    ///
    /// # Errors
    /// [`LearnError::Five`] when a rule of `initial` lies outside the universes.
    pub fn new(config: FriqConfig, initial: RuleBase) -> Result<Self, LearnError> {
        let consequents = ConsequentStep::of(&config, initial.len());
        let mut q = QFunction::new(initial, config.five().clone())?;
        // Quantised states repeat, so their weights are worth keeping.
        q.cache_every_state(config.observation_grid().is_some() && config.params.episode.quantise_observations);
        let n = config.five().dims().len();
        let pruning: Option<(PruningParams, Vec<Vec<f64>>)> =
            config.params.pruning.clone().and_then(|p| config.observation_grid().map(|grid| (p, grid.states())));
        Ok(Self {
            insertion: config.insertion.clone(),
            consequents,
            tuning: config.params.tuning.clone().map(GradientTuning::new),
            merging: config.params.merging.clone().map(DistanceMerging::new),
            visited: vec![false; pruning.as_ref().map_or(0, |(_, states)| states.len())],
            off_grid: Vec::new(),
            traces: (config.params.update.trace_decay > 0.0).then(|| {
                let u = &config.params.update;
                // With no weight threshold every rule is traced at every step: one dense pass.
                let traces = if u.weight_threshold == 0.0 { EligibilityTraces::dense } else { EligibilityTraces::new };
                traces(u.gamma, u.trace_decay, q.base().len())
            }),
            pruning,
            config,
            q,
            point: vec![0.0; n],
            episode: 0,
            step: 0,
            exploration: crate::seeds::stream(0, "exploration"),
            largest_reward: None,
        })
    }

    /// The largest reward of a step so far, kept for `rules.optimistic_start` (a checkpoint
    /// keeps it).
    pub fn largest_reward(&self) -> Option<f64> {
        self.largest_reward
    }

    /// Continue with `largest` as the largest reward so far (from a checkpoint).
    pub fn set_largest_reward(&mut self, largest: Option<f64>) {
        self.largest_reward = largest;
    }

    /// The start value the rewards seen allow (`rules.optimistic_start`): `initial_q` until a
    /// positive reward, then that reward times the longest horizon a return sums.
    fn optimistic_value(&self) -> f64 {
        let p = &self.config.params;
        let Some(r) = self.largest_reward.filter(|r| *r > 0.0) else { return p.rules.initial_q };
        let steps = p.episode.max_steps as f64;
        let horizon = if p.update.gamma < 1.0 { (1.0 / (1.0 - p.update.gamma)).min(steps) } else { steps };
        (r * horizon).max(p.rules.initial_q)
    }

    /// The exploration stream, where it stands (a checkpoint keeps it).
    pub fn exploration(&self) -> &Pcg64 {
        &self.exploration
    }

    /// Continue with the exploration stream `exploration` (from a checkpoint).
    pub fn set_exploration(&mut self, exploration: Pcg64) {
        self.exploration = exploration;
    }

    /// The configuration.
    pub fn config(&self) -> &FriqConfig {
        &self.config
    }

    /// The Q-function.
    pub fn q_function(&self) -> &QFunction {
        &self.q
    }

    /// Mutable Q-function (for queries, which use scratch space).
    pub fn q_function_mut(&mut self) -> &mut QFunction {
        &mut self.q
    }

    /// The rule base.
    pub fn rule_base(&self) -> &RuleBase {
        self.q.base()
    }

    /// The reference quirk's current update limit.
    pub fn update_limit(&self) -> usize {
        self.consequents.limit_count()
    }

    /// Restore the reference quirk's update limit (resuming from a checkpoint).
    pub fn set_update_limit(&mut self, limit: usize) {
        self.consequents.restore_limit_count(limit, self.q.base().len());
    }

    /// Start episode `episode` (numbers the steps of the merge log).
    pub fn begin_episode(&mut self, episode: usize) {
        self.episode = episode;
        self.step = 0;
        self.off_grid.clear();
        if let Some(traces) = &mut self.traces {
            traces.clear();
        }
    }

    /// Before a fresh run (not a resumed one): rules that start out close, such as an expert
    /// rule given twice, are one rule, merged at episode 0 if merging is on.
    ///
    /// # Errors
    /// As [`DistanceMerging::merge`].
    pub fn merge_initial(&mut self) -> Result<(), LearnError> {
        if let Some(merging) = &self.merging {
            let all: Vec<usize> = (0..self.q.base().len()).collect();
            for removed in merging.merge(&mut self.q, &all, 0, 0)? {
                self.consequents.limit_mut().on_removed(removed);
            }
        }
        Ok(())
    }

    /// End the current episode, which ended as `outcome` says: fade the experts' advice if its
    /// reward fell short of the stop test's, more slowly if it succeeded all the same
    /// (docs/design.md §5.8), and remove the redundant
    /// learned rules, if pruning is on during learning (`pruning.during_learning`), keeping
    /// the quirk's update limit pointing at the same rules.
    ///
    /// # Errors
    /// [`LearnError::Five`] when a grid state lies outside the universes (cannot happen for a
    /// checked configuration).
    pub fn end_episode(&mut self, actions: &[f64], outcome: &EpisodeOutcome) -> Result<(), LearnError> {
        if let Some(advice) = self.config.params.injection.advice
            && outcome.reward < self.config.params.convergence.min_reward()
            && (advice.grace_episodes == 0 || self.episode > advice.grace_episodes)
        {
            self.q.fade_advice(advice.fade(outcome.succeeded));
        }
        if let Some((params, states)) = &self.pruning
            && params.during_learning
        {
            let five = self.config.five();
            let states = with_off_grid(states, &self.off_grid);
            let visited = with_off_grid(&self.visited, &vec![true; self.off_grid.len()]);
            for removed in prune_redundant(&mut self.q, five, &states, &visited, actions, params)? {
                self.consequents.limit_mut().on_removed(removed);
            }
        }
        self.visited.fill(false);
        Ok(())
    }

    /// A step's reward, before the action at the next state is chosen: with
    /// `rules.optimistic_start`, a reward larger than any before raises the start value, and
    /// the whole Q-function with it, so that `Q(s', a')` and the update of the pair before both
    /// see the raised values (and a terminal `s'` is still worth 0).
    pub fn observe_reward(&mut self, reward: f64) {
        if self.config.params.rules.optimistic_start && self.largest_reward.is_none_or(|r| reward > r) {
            let before = self.optimistic_value();
            let previous = self.largest_reward.replace(reward);
            // A rise that would take a consequent past f64 is not made: the TD update of this
            // step then names the reward that would have caused it.
            let rise = self.optimistic_value() - before;
            let base = self.q.base();
            if !(0..base.len()).all(|i| (base.q(i) + rise).is_finite()) {
                self.largest_reward = previous;
                return;
            }
            self.raise_start_value(before);
        }
    }

    /// Raise the whole Q-function by as much as the start value the rewards seen allow
    /// exceeds `before` (`rules.optimistic_start`): every consequent, the value each expert
    /// rule was injected with and the values recorded with each taught or advising expert, so
    /// that an expert keeps its margin and the validation report judges it from where it now
    /// starts.
    fn raise_start_value(&mut self, before: f64) {
        let after = self.optimistic_value();
        if after <= before {
            return;
        }
        let rise = after - before;
        for i in 0..self.q.base().len() {
            let q = self.q.base().q(i) + rise;
            match self.q.base().injected_q(i) {
                Some(injected) => self.q.reinject(i, q, injected + rise),
                None => self.q.set_q(i, q),
            }
        }
        self.q.raise_taught(rise);
    }

    /// After the stop test has passed: remove the learned rules the policy does not need, if
    /// pruning asks for it (`pruning.converged_tolerance`); returns how many went.
    ///
    /// # Errors
    /// As [`FriqLearner::end_episode`].
    pub fn prune_converged(&mut self, actions: &[f64]) -> Result<usize, LearnError> {
        let Some((params, states)) = &self.pruning else { return Ok(0) };
        let Some(tolerance) = params.converged_tolerance else { return Ok(0) };
        let states = with_off_grid(states, &self.off_grid);
        let removed = prune_to_policy(&mut self.q, self.config.five(), &states, actions, tolerance)?;
        for &i in &removed {
            self.consequents.limit_mut().on_removed(i);
        }
        Ok(removed.len())
    }

    /// The greedy action in `state` and its Q value.
    ///
    /// # Errors
    /// The state outside a universe.
    pub fn greedy(&mut self, state: &[f64], actions: &[f64]) -> Result<(usize, f64), FriError> {
        self.q.best_action(state, actions)
    }

    /// One TD update for the transition `(s, a) -> r, s'` where the greedy value at `s'` is
    /// `q_next` (`Q(s', a')`, computed by the caller's action selection).
    ///
    /// # Errors
    /// [`FriError`] for a point outside its universe; [`LearnError::NotFinite`] when the TD
    /// update, a gradient or a consequent is not finite; [`LearnError::Rules`] if an inserted
    /// rule cannot be built.
    pub fn update(&mut self, state: &[f64], action: f64, reward: f64, q_next: f64) -> Result<StepReport, LearnError> {
        self.step += 1;
        if let Some((_, states)) = &self.pruning
            && let Some(grid) = self.config.observation_grid()
        {
            let index = grid.state_index(state);
            self.visited[index] = true;
            if self.config.params.episode.quantise_observations
                && states[index] != state
                && !self.off_grid.iter().any(|s| s == state)
            {
                self.off_grid.push(state.to_vec());
            }
        }
        let n = self.point.len();
        self.point[..n - 1].copy_from_slice(state);
        self.point[n - 1] = action;
        let p = &self.config.params;
        let mut at = self.q.evaluate(&self.point)?;
        let q_sa = at.value();
        let target = reward + p.update.gamma * q_next;
        let td = p.update.bounded_td(p.update.max_target.map_or(target, |max| target.min(max)) - q_sa);
        let dq = p.update.alpha_at(self.episode) * td;
        if !dq.is_finite() {
            let what = format!("TD update dQ = {dq} (reward {reward}, Q(s', a') = {q_next}, Q(s, a) = {q_sa})");
            return Err(LearnError::NotFinite { episode: self.episode, step: self.step, what });
        }
        if dq > p.insertion.dq_upper || dq < p.insertion.dq_lower {
            self.consequents.limit_mut().on_large_update(at.rules().len());
            let room = p.insertion.max_rules.is_none_or(|max| at.rules().len() < max);
            if room && let Some(rule) = self.insertion.propose(&mut at, &self.point, dq)? {
                // Q + dQ can overflow where dQ alone did not: refused before the base holds it.
                if !rule.q.is_finite() {
                    return Err(self.not_finite(format!("a new rule's consequent Q(s, a) + dQ would be {}", rule.q)));
                }
                let id = self.q.push(RuleKind::Learned, &rule.antecedent, rule.q, None)?;
                // The new rule holds the update at (s, a); the traced rules of the steps
                // before get theirs too.
                if let Some(traces) = &mut self.traces {
                    let new = self.q.base().len() - 1;
                    traces.push(1.0);
                    let result = traces.apply(&mut self.q, dq, Some(new));
                    result.map_err(|(i, v)| self.overflow(i, v))?;
                }
                return Ok(StepReport { dq, inserted: Some(id) });
            }
            if let Some(tuning) = &self.tuning {
                // Tuning moves rules before the consequent update, which takes the weights of
                // before.
                let weights = tuning.leaves_consequents_to_learner().then(|| at.into_weights());
                self.tune_and_merge(weights, q_sa, td, dq)?;
                return Ok(StepReport { dq, inserted: None });
            }
        }
        if let Some(traces) = &mut self.traces {
            let weights = at.into_weights();
            traces.visit(weights.as_slice(), p.update.weight_threshold);
            let result = traces.apply(&mut self.q, dq, None);
            result.map_err(|(index, value)| self.overflow(index, value))?;
            return Ok(StepReport { dq, inserted: None });
        }
        self.consequents.apply(at, dq).map_err(|(index, value)| self.overflow(index, value))?;
        Ok(StepReport { dq, inserted: None })
    }

    /// Tune the rules near the point, give them the consequent update with `weights` if
    /// tuning leaves it to the learner, and merge the moved rules with close ones.
    fn tune_and_merge(&mut self, weights: Option<Weights>, q_sa: f64, td: f64, dq: f64) -> Result<(), LearnError> {
        let Some(tuning) = &self.tuning else { return Ok(()) };
        let moved = tuning.step(&mut self.q, self.insertion.judged_point(&self.point), td).map_err(|e| match e {
            FriError::NotFiniteGradient { index, value } => {
                self.not_finite(format!("the gradient with respect to rule {} is {value}", self.q.base().id(index)))
            }
            other => other.into(),
        })?;
        if let Some(weights) = &weights {
            // Indices are unchanged until the merge.
            self.consequents.apply_with(&mut self.q, weights, q_sa, dq).map_err(|(i, v)| self.overflow(i, v))?;
        }
        if let Some(merging) = &self.merging {
            for removed in merging.merge(&mut self.q, &moved, self.episode, self.step)? {
                self.consequents.limit_mut().on_removed(removed);
            }
        }
        Ok(())
    }

    /// A numerical failure at the current episode and step.
    fn not_finite(&self, what: String) -> LearnError {
        LearnError::NotFinite { episode: self.episode, step: self.step, what }
    }

    /// A consequent update that would make rule `index`'s consequent `value`, not finite.
    fn overflow(&self, index: usize, value: f64) -> LearnError {
        self.not_finite(format!("the consequent of rule {} would become {value}", self.q.base().id(index)))
    }
}

/// `grid` (the grid states, or what pruning records for each) followed by `off_grid` (the
/// episode's states off the grid, or theirs), borrowed as it is when there are none.
fn with_off_grid<'a, T: Clone>(grid: &'a [T], off_grid: &[T]) -> Cow<'a, [T]> {
    if off_grid.is_empty() { Cow::Borrowed(grid) } else { Cow::Owned([grid, off_grid].concat()) }
}

/// FRIQ under the [`crate::run::Trainer`]: ε-greedy actions from its `exploration` stream,
/// its size the rules, its values the consequents by rule id, and once the stop test passes,
/// pruning to what the policy needs (where the parameters ask for it).
impl Learner for FriqLearner {
    type Snapshot = Vec<(RuleId, f64)>;

    fn start(&mut self, seed: u64) {
        self.exploration = crate::seeds::stream(seed, "exploration");
    }

    fn protocol(&self) -> EpisodeProtocol {
        self.config.protocol()
    }

    fn max_episodes(&self) -> usize {
        self.config.params.episode.max_episodes
    }

    fn convergence(&self) -> &Convergence {
        &self.config.params.convergence
    }

    fn begin_episode(&mut self, episode: usize) {
        FriqLearner::begin_episode(self, episode);
    }

    fn act(&mut self, state: &[f64], actions: &[f64]) -> Result<(usize, f64), FriError> {
        let epsilon = self.config.params.episode.epsilon;
        let (greedy, value) = self.greedy(state, actions)?;
        let advised = self.q.base().advice().is_some();
        // With advice bootstrapping from the values alone, the value returned (the next TD
        // target's) is the best without the bonus, whichever action is taken.
        let greedy_value = (advised
            && self.config.params.injection.advice.is_some_and(|a| a.bootstrap == AdviceBootstrap::Greedy))
        .then(|| self.q.last_best_value());
        let explored = (epsilon > 0.0 && self.exploration.random::<f64>() < epsilon)
            .then(|| self.exploration.random_range(0..actions.len()));
        let taken = explored.unwrap_or(greedy);
        if advised {
            self.q.count_taken(actions[taken]);
        }
        match (explored, greedy_value) {
            (_, Some(best)) => Ok((taken, best)),
            (None, None) => Ok((greedy, value)),
            (Some(a), None) => {
                let mut point = state.to_vec();
                point.push(actions[a]);
                self.q.value(&point).map(|q| (a, q))
            }
        }
    }

    fn learn(
        &mut self,
        state: &[f64],
        action: usize,
        actions: &[f64],
        reward: f64,
        q_next: f64,
    ) -> Result<(), LearnError> {
        self.update(state, actions[action], reward, q_next).map(|_| ())
    }

    fn observe_reward(&mut self, reward: f64) {
        FriqLearner::observe_reward(self, reward);
    }

    fn end_episode(&mut self, actions: &[f64], outcome: &EpisodeOutcome) -> Result<(), LearnError> {
        FriqLearner::end_episode(self, actions, outcome)
    }

    fn size(&self) -> usize {
        self.q.base().len()
    }

    fn snapshot(&self) -> Self::Snapshot {
        snapshot(self)
    }

    fn max_change(before: &Self::Snapshot, after: &Self::Snapshot) -> f64 {
        max_change(before, after)
    }

    fn evaluate_on_fresh_seeds(
        &self,
        env: &mut dyn Environment,
        protocol: &EpisodeProtocol,
        seed: u64,
        episode: usize,
        episodes: usize,
    ) -> Result<GreedyEvaluation, LearnError> {
        // On a copy: its state cache then stays the learner's own.
        let mut probe = self.q.clone();
        evaluate_on_fresh_seeds(env, protocol, seed, episode, episodes, &mut Greedy(&mut probe))
    }

    fn after_convergence(&mut self, actions: &[f64]) -> Result<bool, LearnError> {
        Ok(self.prune_converged(actions)? > 0)
    }
}

use super::{ConsequentUpdate, FriqConfig, Insertion, LearnError, QFunction, Shift};
use crate::fri::FriError;
use crate::fri::kernels::keep_within;
use crate::knowledge::{TunedConsequents, merge_close, tune};
use crate::rules::{RuleBase, RuleId, RuleKind};

/// What one learner update did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// The TD update `dQ = alpha (r + gamma Q(s', a') - Q(s, a))`.
    pub dq: f64,
    /// The rule inserted, if one was.
    pub inserted: Option<RuleId>,
}

/// The FRIQ learner: a validated configuration and the Q-function it improves.
///
/// One update (SPEC §3/§4) computes the TD update `dQ`; when it is large (`dQ > dq_upper` or
/// `dQ < dq_lower`) a rule is inserted where the [`Insertion`] rule says, and otherwise the
/// consequents of the rules near `(s, a)` take the update.
#[derive(Debug, Clone)]
pub struct FriqLearner {
    config: FriqConfig,
    q: QFunction,
    /// The reference quirk's rule count: consequent updates touch only the first this many.
    update_limit: usize,
    point: Vec<f64>,
    grid_point: Vec<f64>,
    /// Which rules are close to the point (scratch of the distance insertion test).
    near: Vec<bool>,
    /// Episode and step of the current update, for the merge log.
    episode: usize,
    step: usize,
}

impl FriqLearner {
    /// A learner starting from `initial` (the corner rules, perhaps with expert rules).
    ///
    /// # Errors
    /// [`LearnError::Five`] when a rule of `initial` lies outside the universes.
    pub fn new(config: FriqConfig, initial: RuleBase) -> Result<Self, LearnError> {
        let update_limit = initial.len();
        let mut q = QFunction::new(initial, config.five().clone())?;
        q.cache_every_state(config.observation_grid.is_some());
        let n = config.five().dims().len();
        Ok(Self {
            config,
            q,
            update_limit,
            point: vec![0.0; n],
            grid_point: vec![0.0; n],
            near: Vec::new(),
            episode: 0,
            step: 0,
        })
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
        self.update_limit
    }

    /// Restore the reference quirk's update limit (resuming from a checkpoint).
    pub fn set_update_limit(&mut self, limit: usize) {
        self.update_limit = limit.min(self.q.base().len());
    }

    /// Start episode `episode` (numbers the steps of the merge log).
    pub fn begin_episode(&mut self, episode: usize) {
        self.episode = episode;
        self.step = 0;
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
    /// [`FriError`] for a point outside its universe; [`LearnError::Rules`] if an inserted
    /// rule cannot be built.
    pub fn update(&mut self, state: &[f64], action: f64, reward: f64, q_next: f64) -> Result<StepReport, LearnError> {
        self.step += 1;
        let n = self.point.len();
        self.point[..n - 1].copy_from_slice(state);
        self.point[n - 1] = action;
        let p = &self.config.params;
        let q_sa = self.q.value_and_weights(&self.point)?;
        let td = reward + p.gamma * q_next - q_sa;
        let dq = p.alpha * td;
        if !dq.is_finite() {
            return Err(self
                .not_finite(format!("TD update dQ = {dq} (reward {reward}, Q(s', a') = {q_next}, Q(s, a) = {q_sa})")));
        }
        let large = dq > p.dq_upper || dq < p.dq_lower;
        if large {
            if p.reference_quirk {
                self.update_limit = self.q.base().len();
            }
            if let Some(id) = self.try_insert(q_sa, dq)? {
                return Ok(StepReport { dq, inserted: Some(id) });
            }
            if let Some(tuning) = self.config.params.tuning.clone() {
                let point = self.point.clone();
                // The first rule tuning moves writes the weights of (s, a) out of the cache first.
                let moved = tune(&mut self.q, &point, td, &tuning).map_err(|e| match e {
                    FriError::NotFiniteGradient { index, value } => self.not_finite(format!(
                        "the gradient with respect to rule {} is {value}",
                        self.q.base().id(index)
                    )),
                    other => other.into(),
                })?;
                if tuning.consequents == TunedConsequents::Update {
                    // The weights of (s, a) from before the move: indices are unchanged until the merge.
                    self.update_consequents(q_sa, dq)?;
                }
                self.merge(&moved)?;
                return Ok(StepReport { dq, inserted: None });
            }
        }
        self.update_consequents(q_sa, dq)?;
        Ok(StepReport { dq, inserted: None })
    }

    /// A numerical failure at the current episode and step.
    fn not_finite(&self, what: String) -> LearnError {
        LearnError::NotFinite { episode: self.episode, step: self.step, what }
    }

    /// Merge the rules at `indices` with close ones, if merging is on, keeping the quirk's
    /// update limit pointing at the same rules.
    fn merge(&mut self, indices: &[usize]) -> Result<(), LearnError> {
        let Some(merging) = self.config.params.merging.clone() else {
            return Ok(());
        };
        for removed in merge_close(&mut self.q, indices, &merging, self.episode, self.step)? {
            if removed < self.update_limit {
                self.update_limit -= 1;
            }
        }
        Ok(())
    }

    /// Insert a rule if the insertion rule allows it.
    fn try_insert(&mut self, q_sa: f64, dq: f64) -> Result<Option<RuleId>, LearnError> {
        match &self.config.params.insertion {
            Insertion::Grid => {
                let n = self.point.len();
                if let Some(grids) = &self.config.observation_grid {
                    for ((g, &x), grid) in self.grid_point.iter_mut().zip(&self.point).zip(grids) {
                        *g = grid.snap(x);
                    }
                }
                self.grid_point[n - 1] = self.point[n - 1];
                if self.q.find_rule_at(&self.grid_point).is_some() {
                    return Ok(None);
                }
                let grid_point = self.grid_point.clone();
                let q_new = self.q.value(&grid_point)? + dq;
                let id = self.q.push(RuleKind::Learned, &grid_point, q_new, None)?;
                Ok(Some(id))
            }
            Insertion::Distance { .. } => {
                let closeness = self.config.closeness.as_deref().unwrap_or(&[]);
                let base = self.q.base();
                // A rule is close when it is within `closeness` in every dimension: a box test
                // column by column, which vectorises, rather than rule by rule.
                self.near.clear();
                self.near.resize(base.len(), true);
                for ((column, &x), &c) in base.columns().iter().zip(&self.point).zip(closeness) {
                    keep_within(column, x, c, &mut self.near);
                }
                if self.near.iter().fold(false, |any, &n| any | n) {
                    return Ok(None);
                }
                let dims = base.dimensions();
                let clamped: Vec<f64> = self.point.iter().zip(dims).map(|(&x, d)| x.clamp(d.lo, d.hi)).collect();
                let q_new = if clamped == self.point { q_sa } else { self.q.value(&clamped)? } + dq;
                Ok(Some(self.q.push(RuleKind::Learned, &clamped, q_new, None)?))
            }
        }
    }

    /// Spread `dq` over the rules near `(s, a)` with the weights of the last evaluation there.
    ///
    /// # Errors
    /// [`LearnError::NotFinite`] naming the rule whose consequent would overflow.
    fn update_consequents(&mut self, q_sa: f64, dq: f64) -> Result<(), LearnError> {
        let p = &self.config.params;
        let limit = if p.reference_quirk { self.update_limit } else { usize::MAX };
        let threshold = p.update_weight_threshold;
        let result = match p.update {
            ConsequentUpdate::Reference => self.q.update_weighted(limit, threshold, Shift::From { start: q_sa, dq }),
            ConsequentUpdate::Eq4 => self.q.update_weighted(limit, threshold, Shift::Own { dq }),
        };
        result.map_err(|(index, value)| {
            self.not_finite(format!("the consequent of rule {} would become {value}", self.q.base().id(index)))
        })
    }
}

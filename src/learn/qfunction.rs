use crate::fri::state_cache::{FillScratch, Rules, ScaledActions, StateCache, StateKey};
use crate::fri::{Five, FriError, Gradient, shift_by_weight};
use crate::knowledge::RuleEditor;
use crate::rules::{MergeRecord, Rule, RuleBase, RuleError, RuleId, RuleKind};

/// The Q-function: a rule base, its FIVE interpolator and the rules' coordinates in the vague
/// environment, kept in step, plus scratch buffers so queries do not allocate.
///
/// # Examples
/// ```
/// use hfriq::learn::QFunction;
/// use hfriq::registry::preset;
/// use hfriq::env::{Environment, MountainCar};
/// let env = MountainCar::new();
/// let config = preset("friq-reference", env.spec()).unwrap().check_for(env.spec()).unwrap();
/// let mut q = QFunction::new(config.corner_rule_base(), config.five().clone()).unwrap();
/// // All corner rules have q = 0, so every action ties and the first one wins.
/// assert_eq!(q.best_action(&[-0.5, 0.0], &[-1.0, 0.0, 1.0]).unwrap(), (0, 0.0));
/// ```
#[derive(Debug, Clone)]
pub struct QFunction {
    base: RuleBase,
    five: Five,
    scaled: Vec<Vec<f64>>,
    point: Vec<f64>,
    d2: Vec<f64>,
    /// What the cache's fillings work in.
    fill_scratch: FillScratch,
    /// The normalised weights of the last [`QFunction::value_and_weights`], unless the cache
    /// holds them (its held slot and action: raw weights and their sum, or the rules at the
    /// point).
    weights: Vec<f64>,
    scratch: Vec<f64>,
    /// Bumped whenever a rule appears, goes or moves (not when a consequent changes), so
    /// cached weights know when they are stale.
    version: u64,
    /// Distances and raw weights of the states queried.
    cache: StateCache,
    /// The key of the state being queried (scratch).
    key: StateKey,
    /// The actions of the last query, scaled.
    scaled_actions: ScaledActions,
    /// The advice's bonus of each action at the state being queried (scratch).
    bonus: Vec<f64>,
    /// The taught experts in whose cell the state of the last advised choice lies.
    cell: Vec<usize>,
}

/// How a consequent update moves each rule: by `dq` times its weight, from its own consequent
/// (eq. 4) or from one value for all (the reference's `Q(s, a) + dq w`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Shift {
    /// `q_i + dq w_i`.
    Own {
        /// The TD update `alpha * TD`.
        dq: f64,
    },
    /// `start + dq w_i`.
    From {
        /// The value every moved rule starts from (the reference: `Q(s, a)`).
        start: f64,
        /// The TD update `alpha * TD`.
        dq: f64,
    },
}

impl Shift {
    /// The new consequent of a rule with consequent `q` and weight `w`.
    #[inline]
    pub fn apply(self, q: f64, w: f64) -> f64 {
        match self {
            Shift::Own { dq } => q + dq * w,
            Shift::From { start, dq } => start + dq * w,
        }
    }
}

impl QFunction {
    /// [`RuleBase::reinject`] on the rule base.
    pub(crate) fn reinject(&mut self, index: usize, q: f64, injected: f64) {
        self.base.reinject(index, q, injected);
    }

    /// # Errors
    /// [`FriError`] when a rule lies outside the interpolator's universes or the dimension
    /// counts differ.
    pub fn new(base: RuleBase, five: Five) -> Result<Self, FriError> {
        let scaled = five.scale_columns(base.columns())?;
        let n = five.dims().len();
        Ok(Self {
            base,
            five,
            scaled,
            point: vec![0.0; n],
            d2: Vec::new(),
            fill_scratch: FillScratch::default(),
            weights: Vec::new(),
            scratch: Vec::new(),
            version: 0,
            cache: StateCache::default(),
            key: StateKey::default(),
            scaled_actions: ScaledActions::default(),
            bonus: Vec::new(),
            cell: Vec::new(),
        })
    }

    /// Keep the distances of every state queried (worth it when observations are quantised
    /// and repeat), not only of the last one.
    pub fn cache_every_state(&mut self, on: bool) {
        // Write out weights an update may still take from an entry about to go.
        self.keep_weights();
        self.cache.keep_all(on);
    }

    /// The rule base.
    pub fn base(&self) -> &RuleBase {
        &self.base
    }

    /// The consequents, in rule order, to change in place: the state cache keeps weights,
    /// which consequents do not change.
    pub(crate) fn consequents_mut(&mut self) -> &mut [f64] {
        self.base.consequents_mut()
    }

    /// Give up the rule base.
    pub fn into_base(self) -> RuleBase {
        self.base
    }

    /// The interpolator.
    pub fn five(&self) -> &Five {
        &self.five
    }

    /// Rules' coordinates in the vague environment, one column per dimension.
    pub fn scaled_columns(&self) -> &[Vec<f64>] {
        &self.scaled
    }

    /// `Q(point)`.
    ///
    /// # Errors
    /// The point outside a universe, or an empty rule base.
    pub fn value(&mut self, point: &[f64]) -> Result<f64, FriError> {
        self.five.scale_point(point, &mut self.point)?;
        self.five.squared_distances(&self.point, &self.scaled, &mut self.d2);
        self.base.mask_out_of_reach(&point[..point.len().saturating_sub(1)], &mut self.d2);
        // Its own scratch: `weights` belongs to the last `value_and_weights`.
        self.scratch.resize(self.d2.len(), 0.0);
        self.five.raw_weights(&self.d2, &mut self.scratch);
        Ok(self.five.conclude_weighted(&self.d2, &self.scratch, self.base.consequents())?.value)
    }

    /// `Q(state, a)` for each of `actions`, in order.
    ///
    /// # Errors
    /// As [`QFunction::value`].
    pub fn action_values(&mut self, state: &[f64], actions: &[f64]) -> Result<Vec<f64>, FriError> {
        let mut point: Vec<f64> = state.iter().copied().chain([0.0]).collect();
        let n = point.len();
        actions
            .iter()
            .map(|&a| {
                point[n - 1] = a;
                self.value(&point)
            })
            .collect()
    }

    /// `Q(point)` with the weights a consequent update there takes, as an [`Evaluation`] that
    /// borrows the Q-function: no rule can appear, go or move before the update consumes it.
    /// When the state part of `point` was queried by [`QFunction::best_action`] and no rule
    /// has moved since, its cached weights serve (the learner's update evaluates the state of
    /// the previous step's query).
    ///
    /// # Errors
    /// As [`QFunction::value`].
    pub fn evaluate(&mut self, point: &[f64]) -> Result<Evaluation<'_>, FriError> {
        let value = self.value_and_weights(point)?;
        Ok(Evaluation { q: self, value })
    }

    /// `Q(point)`, remembering its normalised weights (held in the cache, or written out).
    fn value_and_weights(&mut self, point: &[f64]) -> Result<f64, FriError> {
        let n = point.len();
        if n == self.point.len() {
            self.key.set(&point[..n - 1]);
            let version = self.version;
            let cached = self.cache.find(&self.key).and_then(|slot| {
                let entry = self.cache.get(slot);
                let j = entry.action_index(point[n - 1]).filter(|_| entry.is_current(version))?;
                Some((slot, j))
            });
            if let Some((slot, j)) = cached {
                let entry = self.cache.get(slot);
                let q = self.base.consequents();
                // Where the plain sums overflow, the careful path below writes the weights out.
                if let Some(value) = entry.exact_value(j, q).or_else(|| entry.plain(j, q)) {
                    self.cache.hold(Some((slot, j)));
                    return Ok(value);
                }
            }
        }
        self.cache.hold(None);
        let m = self.base.len();
        self.weights.resize(m, 0.0);
        self.five.scale_point(point, &mut self.point)?;
        self.five.squared_distances(&self.point, &self.scaled, &mut self.d2);
        self.base.mask_out_of_reach(&point[..n - 1], &mut self.d2);
        self.five.raw_weights(&self.d2, &mut self.weights);
        Ok(self.five.normalise_weighted(&self.d2, &mut self.weights, self.base.consequents())?.value)
    }

    /// Write the weights of the last evaluation out of the cache into `weights`, so they
    /// survive the entry's going stale or being recycled.
    fn keep_weights(&mut self) {
        if let Some((slot, action)) = self.cache.held() {
            let m = self.base.len();
            self.weights.clear();
            let entry = self.cache.get(slot);
            match entry.share(action) {
                Some(share) => {
                    self.weights.resize(m, 0.0);
                    for &i in entry.exact(action) {
                        self.weights[i] = share;
                    }
                }
                None => {
                    // Written once, not zeroed first: every rule has a weight here.
                    let inverse = entry.inverse_sum(action);
                    self.weights.extend(entry.raw(action).iter().take(m).map(|&r| r * inverse));
                    self.weights.resize(m, 0.0);
                }
            }
        }
        self.cache.hold(None);
    }

    /// Move the consequents of the rules `i < limit` whose normalised weight `w_i` at the last
    /// evaluation exceeds `threshold`, as `shift` says.
    fn update_weighted(&mut self, limit: usize, threshold: f64, shift: Shift) -> Result<(), (usize, f64)> {
        let limit = limit.min(self.base.len());
        let entry = self.cache.held().map(|(slot, action)| (self.cache.get(slot), action));
        // Normalised weights are raw weights times `scale`: the cached raw ones times the
        // inverse of their sum, or our own times 1.
        let share = entry.and_then(|(entry, j)| entry.share(j));
        let (raw, scale) = match (entry, share) {
            (Some((entry, j)), Some(share)) => {
                let mut bad = None;
                if share > threshold {
                    for &i in entry.exact(j).iter().filter(|&&i| i < limit) {
                        let v = shift.apply(self.base.q(i), share);
                        if v.is_finite() {
                            self.base.set_q(i, v);
                        } else {
                            bad = bad.or(Some((i, v)));
                        }
                    }
                }
                return bad.map_or(Ok(()), Err);
            }
            (Some((entry, j)), None) => (entry.raw(j), entry.inverse_sum(j)),
            (None, _) => (&self.weights[..], 1.0),
        };
        Self::shift_by(&mut self.base, raw, scale, limit, threshold, shift)
    }

    /// Move the consequents of the rules `i < limit` whose normalised weight `raw_i * scale`
    /// exceeds `threshold`, as `shift` says; the first that would not be finite keeps its
    /// value and is returned with that value.
    fn shift_by(
        base: &mut RuleBase,
        raw: &[f64],
        scale: f64,
        limit: usize,
        threshold: f64,
        shift: Shift,
    ) -> Result<(), (usize, f64)> {
        let raw = &raw[..limit.min(raw.len())];
        let q = &mut base.consequents_mut()[..raw.len()];
        let (own, start, dq) = match shift {
            Shift::Own { dq } => (true, 0.0, dq),
            Shift::From { start, dq } => (false, start, dq),
        };
        if shift_by_weight(raw, scale, threshold, own, start, dq, q) {
            return Ok(());
        }
        // The bad consequents kept their values: find the first again.
        let bad = q.iter().zip(raw).enumerate().find_map(|(i, (&qi, &r))| {
            let w = r * scale;
            let v = shift.apply(qi, w);
            (w > threshold && !v.is_finite()).then_some((i, v))
        });
        bad.map_or(Ok(()), Err)
    }

    /// The index of the first rule whose antecedent is exactly `point`. When `point` is where
    /// the last evaluation took cached weights, only the rules at distance zero there can be
    /// it (equal coordinates have equal scaled ones), so the search looks at those alone.
    fn find_rule_at(&self, point: &[f64]) -> Option<usize> {
        let n = self.point.len();
        if let (Some((slot, action)), Some((&a, state))) = (self.cache.held(), point.split_last()) {
            let entry = self.cache.get(slot);
            if point.len() == n && entry.is_current(self.version) && entry.is_at(state, action, a) {
                let at_point = |&i: &usize| (0..n).all(|k| self.base.coordinate(i, k) == point[k]);
                return entry.exact(action).iter().copied().find(at_point);
            }
        }
        self.base.find_exact(point)
    }

    /// `Q(point)` and its derivatives with respect to every rule's consequent and antecedent
    /// coordinates (see [`Five::gradient`]).
    ///
    /// # Errors
    /// As [`QFunction::value`].
    pub fn gradient(&mut self, point: &[f64]) -> Result<Gradient, FriError> {
        let state = &point[..point.len().saturating_sub(1)];
        if !self.base.has_local_rules() {
            return self.five.gradient(point, self.base.columns(), self.base.consequents());
        }
        // The rules out of reach take no part: the gradient of the others, zero for them.
        let within: Vec<usize> = (0..self.base.len()).filter(|&i| self.base.reaches_state(i, state)).collect();
        let columns: Vec<Vec<f64>> =
            self.base.columns().iter().map(|column| within.iter().map(|&i| column[i]).collect()).collect();
        let q: Vec<f64> = within.iter().map(|&i| self.base.q(i)).collect();
        let part = self.five.gradient(point, &columns, &q)?;
        let m = self.base.len();
        let mut gradient =
            Gradient { value: part.value, d_consequent: vec![0.0; m], d_antecedent: vec![vec![0.0; m]; columns.len()] };
        for (j, &i) in within.iter().enumerate() {
            gradient.d_consequent[i] = part.d_consequent[j];
            for (all, own) in gradient.d_antecedent.iter_mut().zip(&part.d_antecedent) {
                all[i] = own[j];
            }
        }
        Ok(gradient)
    }

    /// The greedy action for `state`: its index into `actions` and its Q value; ties go to the
    /// first action. Where the base's taught experts are advice, an action's value counts
    /// with its bonus in the choice (the value returned is without it). The state part of
    /// every rule's distance is computed once and shared by all actions.
    ///
    /// # Errors
    /// As [`QFunction::value`]; also when there are no actions.
    pub fn best_action(&mut self, state: &[f64], actions: &[f64]) -> Result<(usize, f64), FriError> {
        let n = self.point.len();
        if state.len() + 1 != n {
            return Err(FriError::DimensionMismatch { expected: n - 1, found: state.len() });
        }
        self.key.set(state);
        let (slot, entry) = self.cache.slot_for(&self.key);
        if !entry.is_fresh(self.version, actions) {
            let scaled_actions = self.scaled_actions.of(actions, &self.five.dims()[n - 1])?;
            let rules = Rules { five: &self.five, scaled: &self.scaled, version: self.version, base: &self.base };
            entry.fill(&rules, state, actions, scaled_actions, &mut self.point, &mut self.fill_scratch)?;
        }
        entry.conclude_all(&self.five, self.base.consequents(), &mut self.scratch)?;
        self.cache.set_last(slot);
        let Some(advice) = self.base.advice() else {
            let mut best: Option<(usize, f64)> = None;
            for (j, &value) in self.scratch.iter().enumerate() {
                if best.is_none_or(|(_, b)| value > b) {
                    best = Some((j, value));
                }
            }
            return best.ok_or(FriError::DimensionMismatch { expected: 1, found: 0 });
        };
        // Advice (docs/design.md §5.8) weighs in the choice alone: the value returned is the
        // action's own.
        self.bonus.resize(actions.len(), 0.0);
        advice.bonuses_and_cell(self.base.taught(), state, actions, &mut self.bonus, &mut self.cell);
        let mut best: Option<(usize, f64, f64)> = None;
        for (j, (&value, &bonus)) in self.scratch.iter().zip(&self.bonus).enumerate() {
            if best.is_none_or(|(_, _, b)| value + bonus > b) {
                best = Some((j, value, value + bonus));
            }
        }
        best.map(|(j, value, _)| (j, value)).ok_or(FriError::DimensionMismatch { expected: 1, found: 0 })
    }

    /// Count a learning step that takes `action` at the state of the last advised
    /// [`QFunction::best_action`], for the experts in whose cell it lies
    /// ([`crate::rules::TaughtExpert::tried`]).
    pub fn count_taken(&mut self, action: f64) {
        for &i in &self.cell {
            self.base.count_tried(i, action);
        }
    }

    /// The largest of the actions' values the last [`QFunction::best_action`] weighed, without
    /// the advice's bonus (what the greedy policy of the values alone would take).
    pub fn last_best_value(&self) -> f64 {
        self.scratch.iter().copied().fold(f64::NEG_INFINITY, f64::max)
    }

    /// The greedy action for `state` and its Q value, as [`QFunction::best_action`], and how
    /// far it leads the next best action in the values the choice weighs (with the advice's
    /// bonus, where the base has advice); infinite with one action.
    ///
    /// # Errors
    /// As [`QFunction::best_action`].
    pub fn best_action_and_lead(&mut self, state: &[f64], actions: &[f64]) -> Result<(usize, f64, f64), FriError> {
        let (best, value) = self.best_action(state, actions)?;
        // `best_action` left every action's value in `scratch`, and with advice its bonus in
        // `bonus`.
        let advised = self.base.advice().is_some();
        let weighed = |j: usize| self.scratch[j] + if advised { self.bonus[j] } else { 0.0 };
        let next = (0..actions.len()).filter(|&j| j != best).map(weighed).fold(f64::NEG_INFINITY, f64::max);
        Ok((best, value, weighed(best) - next))
    }

    /// Before a rule appears, goes or moves: the cached distances go stale. No evaluation can
    /// be alive (it borrows the Q-function), so the held weights are let go.
    fn rules_change(&mut self) {
        self.cache.hold(None);
        self.version += 1;
    }

    /// Append a rule.
    ///
    /// # Errors
    /// [`RuleError::Invalid`] for a point outside the rule ranges, or a universe error.
    pub fn push(
        &mut self,
        kind: RuleKind,
        point: &[f64],
        q: f64,
        injected: Option<Vec<f64>>,
    ) -> Result<RuleId, RuleError> {
        let mut scaled = vec![0.0; point.len()];
        self.five.scale_point(point, &mut scaled).map_err(|e| RuleError::invalid("antecedent", e.to_string()))?;
        self.rules_change();
        let id = self.base.push(kind, point, q, injected)?;
        for (column, s) in self.scaled.iter_mut().zip(scaled) {
            column.push(s);
        }
        Ok(id)
    }

    /// Set the injected antecedent of rule `index`.
    ///
    /// # Panics
    /// When `index` is out of bounds.
    pub fn set_injected(&mut self, index: usize, injected: Option<Vec<f64>>) {
        self.base.set_injected(index, injected);
    }

    /// Record an expert rule taught at `antecedent` with value `q` (see
    /// [`RuleBase::record_taught`]); consequents and weights stay as they are.
    ///
    /// # Errors
    /// As [`RuleBase::record_taught`].
    pub fn record_taught(
        &mut self,
        antecedent: &[f64],
        q: f64,
        start: Vec<(f64, f64)>,
    ) -> Result<crate::rules::RuleId, crate::rules::RuleError> {
        self.base.record_taught(antecedent, q, start)
    }

    /// Add `rise` to the values recorded with the taught experts (see
    /// [`RuleBase::raise_taught`]), as when the whole Q-function rises.
    pub fn raise_taught(&mut self, rise: f64) {
        self.base.raise_taught(rise);
    }

    /// Let the taught experts speak as `advice` in the greedy choice (see
    /// [`RuleBase::set_advice`]); values and weights stay as they are.
    pub fn set_advice(&mut self, advice: Option<crate::rules::ExpertAdvice>) {
        self.base.set_advice(advice);
    }

    /// Multiply the advice's bonus by `factor` (advice that failed fades); without advice,
    /// nothing.
    pub fn fade_advice(&mut self, factor: f64) {
        if let Some(advice) = self.base.advice_mut() {
            advice.bonus *= factor;
        }
    }
}

/// `Q(s, a)` at one point and the weights a consequent update there takes; it borrows the
/// Q-function, so the compiler sees that no rule changes between the evaluation and the update
/// that consumes it.
///
/// # Examples
/// ```
/// use hfriq::env::{Environment, MountainCar};
/// use hfriq::learn::{QFunction, Shift};
/// use hfriq::registry::preset;
/// let env = MountainCar::new();
/// let config = preset("paper", env.spec()).unwrap().check_for(env.spec()).unwrap();
/// let mut q = QFunction::new(config.corner_rule_base(), config.five().clone()).unwrap();
/// let at = q.evaluate(&[-0.5, 0.0, 1.0]).unwrap();
/// assert_eq!(at.value(), 0.0);
/// at.update(usize::MAX, 0.0, Shift::Own { dq: -10.0 }).unwrap();
/// assert!(q.value(&[-0.5, 0.0, 1.0]).unwrap() < 0.0);
/// ```
///
/// A rule added between the evaluation and its update does not compile:
/// ```compile_fail
/// # use hfriq::env::{Environment, MountainCar};
/// # use hfriq::learn::{QFunction, Shift};
/// # use hfriq::registry::preset;
/// # use hfriq::rules::RuleKind;
/// # let env = MountainCar::new();
/// # let config = preset("paper", env.spec()).unwrap().check_for(env.spec()).unwrap();
/// # let mut q = QFunction::new(config.corner_rule_base(), config.five().clone()).unwrap();
/// let at = q.evaluate(&[-0.5, 0.0, 1.0]).unwrap();
/// q.push(RuleKind::Learned, &[-0.5, 0.0, 1.0], 0.0, None).unwrap(); // `q` is borrowed by `at`
/// at.update(usize::MAX, 0.0, Shift::Own { dq: -10.0 }).unwrap();
/// ```
#[derive(Debug)]
pub struct Evaluation<'q> {
    q: &'q mut QFunction,
    value: f64,
}

impl Evaluation<'_> {
    /// `Q(s, a)`.
    pub fn value(&self) -> f64 {
        self.value
    }

    /// The rules as they were evaluated.
    pub fn rules(&self) -> &RuleBase {
        &self.q.base
    }

    /// `Q` at another point, leaving the evaluation's weights as they are.
    ///
    /// # Errors
    /// As [`QFunction::value`].
    pub fn value_elsewhere(&mut self, point: &[f64]) -> Result<f64, FriError> {
        self.q.value(point)
    }

    /// The index of the first rule whose antecedent is exactly `point`; through the cached
    /// distances when `point` is the evaluated one.
    pub fn find_rule_at(&self, point: &[f64]) -> Option<usize> {
        self.q.find_rule_at(point)
    }

    /// The rule-base version: it changes whenever a rule appears, goes or moves.
    pub(crate) fn rules_version(&self) -> u64 {
        self.q.version
    }

    /// Move the consequents of the rules `i < limit` whose normalised weight `w_i` here
    /// exceeds `threshold`, as `shift` says.
    ///
    /// # Errors
    /// The index of the first rule whose new consequent would not be finite, and that value;
    /// such a consequent keeps its old value (the caller stops the run).
    pub fn update(self, limit: usize, threshold: f64, shift: Shift) -> Result<(), (usize, f64)> {
        self.q.update_weighted(limit, threshold, shift)
    }

    /// The normalised weights here, owned, for an update after rules have moved (gradient
    /// tuning moves them before the consequent update that uses the weights of before).
    pub fn into_weights(self) -> Weights {
        self.q.keep_weights();
        Weights(self.q.weights.clone())
    }
}

/// The normalised weights of an [`Evaluation`], kept past it; the rule indices are those of
/// the evaluation, so they serve while no rule has been removed or added.
#[derive(Debug, Clone, PartialEq)]
pub struct Weights(Vec<f64>);

impl Weights {
    /// The normalised weight of each rule, by index.
    pub fn as_slice(&self) -> &[f64] {
        &self.0
    }
}

impl QFunction {
    /// Move the consequents of the rules `i < limit` whose weight in `weights` exceeds
    /// `threshold`, as `shift` says.
    ///
    /// # Errors
    /// As [`Evaluation::update`].
    ///
    /// # Panics
    /// When a rule was removed since `weights` were taken and `limit` reaches past the end.
    pub fn update_with(
        &mut self,
        weights: &Weights,
        limit: usize,
        threshold: f64,
        shift: Shift,
    ) -> Result<(), (usize, f64)> {
        let limit = limit.min(self.base.len());
        Self::shift_by(&mut self.base, &weights.0, 1.0, limit, threshold, shift)
    }
}

/// The rule edits of the knowledge-base optimisation, each keeping the scaled coordinates and
/// the state cache in step with the rules.
impl RuleEditor for QFunction {
    fn base(&self) -> &RuleBase {
        &self.base
    }

    fn value(&mut self, point: &[f64]) -> Result<f64, FriError> {
        QFunction::value(self, point)
    }

    fn gradient(&mut self, point: &[f64]) -> Result<Gradient, FriError> {
        QFunction::gradient(self, point)
    }

    fn set_coordinate(&mut self, index: usize, k: usize, x: f64) -> Result<(), FriError> {
        self.rules_change();
        self.base.set_coordinate(index, k, x);
        self.scaled[k][index] = self.five.dims()[k].scaled(self.base.coordinate(index, k))?;
        Ok(())
    }

    fn set_q(&mut self, index: usize, q: f64) {
        self.base.set_q(index, q);
    }

    fn set_kind(&mut self, index: usize, kind: RuleKind) {
        self.base.set_kind(index, kind);
    }

    fn remove(&mut self, index: usize) -> Rule {
        self.rules_change();
        for column in &mut self.scaled {
            column.remove(index);
        }
        self.base.remove(index)
    }

    fn record_merge(&mut self, record: MergeRecord) {
        self.base.record_merge(record);
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::fri::{ScalingFunction, VagueDimension, VagueMode};
    use crate::rules::Dimension;

    fn q_function(rules: &[([f64; 2], f64)]) -> QFunction {
        q_function_in(VagueMode::Exact, rules)
    }

    fn q_function_in(mode: VagueMode, rules: &[([f64; 2], f64)]) -> QFunction {
        let unit = ScalingFunction::constant(1.0).unwrap();
        let dim = |k| VagueDimension::new(k, 0.0, 1.0, unit.clone(), mode.clone()).unwrap();
        let five = Five::new(vec![dim(0), dim(1)], 2.0).unwrap();
        let mut base = RuleBase::new(vec![Dimension::new("x", 0.0, 1.0), Dimension::new("a", 0.0, 1.0)]).unwrap();
        for (point, q) in rules {
            base.push(RuleKind::Learned, point, *q, None).unwrap();
        }
        QFunction::new(base, five).unwrap()
    }

    #[test]
    fn advice_chooses_its_action_and_the_best_value_without_it_is_kept() {
        use crate::rules::{ExpertAdvice, RuleId, TaughtExpert};
        let mut q = q_function(&[([0.0, 0.0], 4.0), ([0.0, 1.0], 1.0), ([1.0, 0.0], 4.0), ([1.0, 1.0], 1.0)]);
        let mut base = q.base().clone();
        let expert =
            TaughtExpert { id: RuleId(9), antecedent: vec![0.5, 1.0], q: 0.0, start: Vec::new(), tried: Vec::new() };
        base.set_taught(vec![expert]);
        base.set_advice(Some(ExpertAdvice { bonus: 10.0, widths: vec![1.0] }));
        q = QFunction::new(base, q.five().clone()).unwrap();
        let (action, value) = q.best_action(&[0.5], &[0.0, 1.0]).unwrap();
        let best = q.last_best_value();
        let (own, other) = (q.value(&[0.5, 1.0]).unwrap(), q.value(&[0.5, 0.0]).unwrap());
        assert_eq!((action, value), (1, own), "the advised action, with its own value");
        assert!(best == other && other > own, "the greedy value of the values alone: {best} {other} {own}");
        q.fade_advice(0.01);
        assert_eq!(
            q.best_action(&[0.5], &[0.0, 1.0]).unwrap(),
            (0, other),
            "a faded bonus leaves the values to choose"
        );
    }

    #[test]
    fn cached_and_fresh_weights_give_the_same_update() {
        let rules = [([0.0, 0.0], 1.0), ([1.0, 0.0], -2.0), ([0.3, 1.0], 5.0), ([0.9, 1.0], 0.5)];
        let (mut cached, mut fresh) = (q_function(&rules), q_function(&rules));
        let actions = [0.0, 1.0];
        cached.best_action(&[0.4], &actions).unwrap();
        let a = cached.value_and_weights(&[0.4, 1.0]).unwrap();
        let b = fresh.value_and_weights(&[0.4, 1.0]).unwrap();
        assert_eq!(a.to_bits(), b.to_bits());
        cached.update_weighted(usize::MAX, 0.0, Shift::Own { dq: 3.0 }).unwrap();
        fresh.update_weighted(usize::MAX, 0.0, Shift::Own { dq: 3.0 }).unwrap();
        let bits = |q: &QFunction| q.base().consequents().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&cached), bits(&fresh));
        assert_ne!(cached.base().q(2), 5.0, "the near rule moved");
    }

    #[test]
    fn weights_taken_before_a_rule_appears_are_the_ones_an_update_uses() {
        let rules = [([0.0, 0.0], 1.0), ([1.0, 0.0], -2.0), ([0.3, 1.0], 5.0), ([0.9, 1.0], 0.5)];
        let (mut moved, mut still) = (q_function(&rules), q_function(&rules));
        moved.best_action(&[0.4], &[0.0, 1.0]).unwrap();
        let weights = moved.evaluate(&[0.4, 1.0]).unwrap().into_weights();
        still.best_action(&[0.4], &[0.0, 1.0]).unwrap();
        let at = still.evaluate(&[0.4, 1.0]).unwrap();
        // A new rule at the point would take all the weight, were the weights taken again.
        moved.push(RuleKind::Learned, &[0.4, 1.0], 0.0, None).unwrap();
        moved.best_action(&[0.4], &[0.0, 1.0]).unwrap();
        moved.update_with(&weights, usize::MAX, 0.0, Shift::Own { dq: 3.0 }).unwrap();
        at.update(usize::MAX, 0.0, Shift::Own { dq: 3.0 }).unwrap();
        let bits = |q: &QFunction| q.base().consequents().iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&moved)[..4], bits(&still)[..]);
        assert_eq!(moved.base().q(4), 0.0, "the new rule was not there to take a share");
    }

    #[test]
    fn every_action_s_cached_value_is_the_uncached_one_where_some_actions_have_rules_at_the_state() {
        // At state 0.5 the middle action has two rules and the last none; at 1.0 the middle none.
        let rules = [
            ([0.0, 0.0], 1.0),
            ([0.0, 0.5], 2.0),
            ([0.0, 1.0], 3.0),
            ([0.5, 0.0], -1.0),
            ([0.5, 0.5], 4.0),
            ([0.5, 0.5], 6.0),
            ([1.0, 1.0], 0.5),
            ([1.0, 0.0], 2.5),
        ];
        let mut q = q_function(&rules);
        let actions = [0.0, 0.5, 1.0];
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        for state in [0.0, 0.5, 1.0, 0.25, 0.7] {
            q.best_action(&[state], &actions).unwrap();
            let cached = q.scratch.clone();
            let uncached: Vec<f64> = actions.iter().map(|&a| q.value(&[state, a]).unwrap()).collect();
            assert_eq!(bits(&cached), bits(&uncached), "state {state}: {cached:?} against {uncached:?}");
        }
        q.best_action(&[0.5], &actions).unwrap();
        assert_eq!(q.scratch[1], 5.0, "the mean of the two rules at the point");
    }

    #[test]
    fn the_rule_at_a_point_is_found_through_the_cache_as_by_a_scan() {
        let rules = [([0.0, 0.0], 1.0), ([0.4, 1.0], -2.0), ([0.4, 0.0], 5.0), ([0.4, 1.0], 0.5)];
        let mut q = q_function(&rules);
        for point in [[0.4, 1.0], [0.4, 0.0], [0.0, 1.0], [0.7, 0.0]] {
            q.best_action(&point[..1], &[0.0, 1.0]).unwrap();
            q.value_and_weights(&point).unwrap();
            assert_eq!(q.find_rule_at(&point), q.base().find_exact(&point), "{point:?}");
            // Another point than the evaluated one is searched for by a scan.
            assert_eq!(q.find_rule_at(&[0.0, 0.0]), Some(0));
        }
        assert_eq!(q.find_rule_at(&[0.4, 1.0]), Some(1), "the first of two coinciding rules");
    }

    #[test]
    fn in_sampled_mode_a_rule_at_distance_zero_need_not_be_at_the_point() {
        // 0.40 and 0.41 fall on the same sample (step 0.1): both are at distance zero from
        // 0.41, and only the second is there.
        let mut q = q_function_in(VagueMode::Sampled { step: 0.1 }, &[([0.40, 1.0], 1.0), ([0.41, 1.0], 2.0)]);
        q.best_action(&[0.41], &[0.0, 1.0]).unwrap();
        q.value_and_weights(&[0.41, 1.0]).unwrap();
        assert_eq!(q.find_rule_at(&[0.41, 1.0]), Some(1));
        q.best_action(&[0.42], &[0.0, 1.0]).unwrap();
        q.value_and_weights(&[0.42, 1.0]).unwrap();
        assert_eq!(q.find_rule_at(&[0.42, 1.0]), None, "two rules at distance zero, neither at the point");
    }

    #[test]
    fn an_update_that_would_overflow_names_the_rule_and_keeps_it() {
        let mut q = q_function(&[([0.0, 0.0], 1.7e308), ([1.0, 0.0], 0.0)]);
        q.value_and_weights(&[0.2, 0.0]).unwrap();
        let err = q.update_weighted(usize::MAX, 0.0, Shift::Own { dq: 1e308 }).unwrap_err();
        assert_eq!(err.0, 0);
        assert!(err.1.is_infinite());
        assert_eq!(q.base().q(0), 1.7e308, "the overflowing consequent is not written");
        assert!(q.base().consequents().iter().all(|x| x.is_finite()));
    }
}

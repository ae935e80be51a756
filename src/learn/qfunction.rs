use crate::fri::kernels::{lane_dot, lane_sum, shift_consequents, squared_offsets_from};
use crate::fri::{Five, FriError, Gradient};
use crate::rules::{Rule, RuleBase, RuleError, RuleId, RuleKind};
use rustc_hash::FxHashMap;

/// The Q-function: a rule base, its FIVE interpolator and the rules' coordinates in the vague
/// environment, kept in step, plus scratch buffers so queries do not allocate.
///
/// # Examples
/// ```
/// use hfriq::learn::{preset, QFunction};
/// use hfriq::env::{Environment, MountainCar};
/// let env = MountainCar::new();
/// let config = preset("friq-reference", env.spec()).unwrap().check(2, &env.spec().actions).unwrap();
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
    state_d2: Vec<f64>,
    weights: Vec<f64>,
    scratch: Vec<f64>,
    /// Bumped whenever a rule appears, goes or moves (not when a consequent changes), so
    /// cached weights know when they are stale.
    version: u64,
    states: FxHashMap<Vec<u64>, BestActionCache>,
    key: Vec<u64>,
    /// The state of the last best-action query (its key in `states`).
    last: Vec<u64>,
    /// Keep every state's entry (for quantised observations), or only the last two.
    cache_states: bool,
    /// Where the weights of the last [`QFunction::value_and_weights`] are.
    weights_at: WeightsAt,
    /// The state key of `WeightsAt::Cached`.
    weights_key: Vec<u64>,
}

/// Where the normalised weights of the last evaluation are: in a cache entry (raw weights and
/// their sum, or the rules at the point), or written out in `weights`.
#[derive(Debug, Clone, Copy, PartialEq)]
enum WeightsAt {
    Cached { action: usize },
    Own,
}

/// Distances and raw weights from one state, the actions one after the other in one buffer
/// (one long loop keeps more weights in flight than one per action). They depend on the rules'
/// positions only, so they stay good until a rule appears, goes or moves; quantised states
/// repeat, and the learner's next update evaluates one of the points of the last query.
#[derive(Debug, Clone, Default)]
struct BestActionCache {
    version: Option<u64>,
    actions: Vec<f64>,
    /// Rules per action: action `j`'s part of `d2` and `raw` starts at `j * rules`.
    rules: usize,
    d2: Vec<f64>,
    /// Raw weights (infinite where a rule coincides with the point).
    raw: Vec<f64>,
    /// The sum of `raw`, in the lanes the uncached conclusion adds them in.
    sum: Vec<f64>,
    /// Indices of the rules at distance zero.
    exact: Vec<Vec<usize>>,
}

impl BestActionCache {
    /// `Q` of every action into `values`, bit for bit what [`Five::conclude`] gives.
    fn conclude_all(&self, five: &Five, q: &[f64], values: &mut Vec<f64>) -> Result<(), FriError> {
        values.clear();
        for j in 0..self.actions.len() {
            let value = match self.exact_value(j, q).or_else(|| self.plain(j, q)) {
                Some(value) => value,
                None => five.conclude(self.d2(j), q)?.value,
            };
            values.push(value);
        }
        Ok(())
    }

    /// The squared distances of action `j`.
    fn d2(&self, j: usize) -> &[f64] {
        &self.d2[j * self.rules..(j + 1) * self.rules]
    }

    /// The raw weights of action `j`.
    fn raw(&self, j: usize) -> &[f64] {
        &self.raw[j * self.rules..(j + 1) * self.rules]
    }

    /// The mean consequent of the rules at the point of action `j`, if there are any.
    fn exact_value(&self, j: usize, q: &[f64]) -> Option<f64> {
        let exact = &self.exact[j];
        (!exact.is_empty()).then(|| exact.iter().fold(0.0, |s, &i| s + q[i]) / exact.len() as f64)
    }

    /// The weight each rule at the point of action `j` gets, if there are any (eq. 7's first
    /// case: they share it; the others have none).
    fn share(&self, j: usize) -> Option<f64> {
        let exact = &self.exact[j];
        (!exact.is_empty()).then(|| 1.0 / exact.len() as f64)
    }

    /// What turns action `j`'s raw weights into normalised ones: the inverse of their sum, as
    /// [`Five::normalise_weighted`] makes them.
    fn inverse_sum(&self, j: usize) -> f64 {
        1.0 / self.sum[j]
    }

    /// The conclusion of action `j` with the plain weights, when their sums are finite.
    fn plain(&self, j: usize, q: &[f64]) -> Option<f64> {
        Five::plain_value(self.sum[j], lane_dot(self.raw(j), q))
    }

    fn bytes(&self) -> usize {
        8 * (self.d2.len() + self.raw.len() + self.exact.iter().map(Vec::len).sum::<usize>())
    }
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

/// Memory the cached distances may take: quantised observations repeat and are worth keeping,
/// but a large rule base over many grid cells would fill the machine.
const CACHE_BUDGET_BYTES: usize = 64 << 20;

impl QFunction {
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
            state_d2: Vec::new(),
            weights: Vec::new(),
            scratch: Vec::new(),
            version: 0,
            states: FxHashMap::default(),
            key: Vec::new(),
            last: Vec::new(),
            cache_states: false,
            weights_at: WeightsAt::Own,
            weights_key: Vec::new(),
        })
    }

    /// Keep the distances of every state queried (worth it when observations are quantised
    /// and repeat), not only of the last one.
    pub fn cache_every_state(&mut self, on: bool) {
        self.cache_states = on;
    }

    /// The rule base.
    pub fn base(&self) -> &RuleBase {
        &self.base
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
        // Its own scratch: `weights` belongs to the last `value_and_weights`.
        self.scratch.resize(self.d2.len(), 0.0);
        self.five.raw_weights(&self.d2, &mut self.scratch);
        Ok(self.five.conclude_weighted(&self.d2, &self.scratch, self.base.consequents())?.value)
    }

    /// `Q(point)`, remembering its normalised weights for [`QFunction::update_weighted`]. When
    /// the state part of `point` was queried by [`QFunction::best_action`] and no rule has moved
    /// since, its cached weights serve (the learner's update evaluates the state of the
    /// previous step's query).
    ///
    /// # Errors
    /// As [`QFunction::value`].
    pub fn value_and_weights(&mut self, point: &[f64]) -> Result<f64, FriError> {
        let n = point.len();
        if n == self.point.len() {
            self.weights_key.clear();
            self.weights_key.extend(point[..n - 1].iter().map(|x| x.to_bits()));
            let cached = self
                .states
                .get(&self.weights_key[..])
                .filter(|e| e.version == Some(self.version))
                .and_then(|e| e.actions.iter().position(|&a| a == point[n - 1]).map(|j| (e, j)));
            if let Some((entry, j)) = cached {
                let q = self.base.consequents();
                // Where the plain sums overflow, the careful path below writes the weights out.
                let value = entry.exact_value(j, q).or_else(|| entry.plain(j, q));
                if let Some(value) = value {
                    self.weights_at = WeightsAt::Cached { action: j };
                    return Ok(value);
                }
            }
        }
        self.weights_at = WeightsAt::Own;
        let m = self.base.len();
        self.weights.resize(m, 0.0);
        self.five.scale_point(point, &mut self.point)?;
        self.five.squared_distances(&self.point, &self.scaled, &mut self.d2);
        self.five.raw_weights(&self.d2, &mut self.weights);
        Ok(self.five.normalise_weighted(&self.d2, &mut self.weights, self.base.consequents())?.value)
    }

    /// Write the weights of the last [`QFunction::value_and_weights`] out, so they survive rule
    /// moves (gradient tuning moves rules before the consequent update that uses them).
    pub fn keep_weights(&mut self) {
        if let WeightsAt::Cached { action } = self.weights_at {
            let m = self.base.len();
            self.weights.clear();
            self.weights.resize(m, 0.0);
            if let Some(entry) = self.states.get(&self.weights_key[..]) {
                match entry.share(action) {
                    Some(share) => {
                        for &i in &entry.exact[action] {
                            self.weights[i] = share;
                        }
                    }
                    None => {
                        let inverse = entry.inverse_sum(action);
                        for (w, &r) in self.weights.iter_mut().zip(entry.raw(action)) {
                            *w = r * inverse;
                        }
                    }
                }
            }
            self.weights_at = WeightsAt::Own;
        }
    }

    /// Move the consequents of the rules `i < limit` whose normalised weight `w_i` at the last
    /// [`QFunction::value_and_weights`] exceeds `threshold`, as `shift` says.
    ///
    /// # Errors
    /// The index of the first rule whose new consequent would not be finite, and that value;
    /// such a consequent keeps its old value (the caller stops the run).
    pub fn update_weighted(&mut self, limit: usize, threshold: f64, shift: Shift) -> Result<(), (usize, f64)> {
        let limit = limit.min(self.base.len());
        let entry = match self.weights_at {
            WeightsAt::Cached { action } => self.states.get(&self.weights_key[..]).map(|e| (e, action)),
            WeightsAt::Own => None,
        };
        // Normalised weights are raw weights times `scale`: the cached raw ones times the
        // inverse of their sum, or our own times 1.
        let (raw, scale) = match entry {
            Some((entry, j)) if let Some(share) = entry.share(j) => {
                let mut bad = None;
                if share > threshold {
                    for &i in entry.exact[j].iter().filter(|&&i| i < limit) {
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
            Some((entry, j)) => (&entry.raw(j)[..limit], entry.inverse_sum(j)),
            None => (&self.weights[..limit], 1.0),
        };
        let q = &mut self.base.consequents_mut()[..limit];
        let (own, start, dq) = match shift {
            Shift::Own { dq } => (true, 0.0, dq),
            Shift::From { start, dq } => (false, start, dq),
        };
        if shift_consequents(raw, scale, threshold, own, start, dq, q) {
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

    /// `Q(point)` and its derivatives with respect to every rule's consequent and antecedent
    /// coordinates (see [`Five::gradient`]).
    ///
    /// # Errors
    /// As [`QFunction::value`].
    pub fn gradient(&mut self, point: &[f64]) -> Result<Gradient, FriError> {
        self.five.gradient(point, self.base.columns(), self.base.consequents())
    }

    /// The greedy action for `state`: its index into `actions` and its Q value; ties go to the
    /// first action. The state part of every rule's distance is computed once and shared by
    /// all actions.
    ///
    /// # Errors
    /// As [`QFunction::value`]; also when there are no actions.
    pub fn best_action(&mut self, state: &[f64], actions: &[f64]) -> Result<(usize, f64), FriError> {
        let n = self.point.len();
        if state.len() + 1 != n {
            return Err(FriError::DimensionMismatch { expected: n - 1, found: state.len() });
        }
        self.key.clear();
        self.key.extend(state.iter().map(|x| x.to_bits()));
        let version = self.version;
        let fresh = self.states.get(&self.key[..]).filter(|e| e.version == Some(version) && e.actions == actions);
        if let Some(entry) = fresh {
            entry.conclude_all(&self.five, self.base.consequents(), &mut self.scratch)?;
        } else {
            // Concluded before it goes into the cache: no second look-up.
            let recycled = self.make_room();
            let entry = self.distances_at(state, actions, recycled.unwrap_or_default())?;
            entry.conclude_all(&self.five, self.base.consequents(), &mut self.scratch)?;
            self.states.insert(self.key.clone(), entry);
        }
        self.last.clone_from(&self.key);
        let mut best: Option<(usize, f64)> = None;
        for (j, &value) in self.scratch.iter().enumerate() {
            if best.is_none_or(|(_, b)| value > b) {
                best = Some((j, value));
            }
        }
        best.ok_or(FriError::DimensionMismatch { expected: 1, found: 0 })
    }

    /// Take the entry of the state being queried out of the cache for reuse, and keep the cache
    /// bounded: only the last queried state besides it for continuous observations (the update
    /// that follows evaluates it), everything within [`CACHE_BUDGET_BYTES`] for quantised ones.
    fn make_room(&mut self) -> Option<BestActionCache> {
        if let Some(entry) = self.states.remove(&self.key[..]) {
            return Some(entry);
        }
        let full = if self.cache_states {
            let per_entry = self.states.values().next().map_or(0, BestActionCache::bytes);
            per_entry * (self.states.len() + 1) > CACHE_BUDGET_BYTES
        } else {
            self.states.len() >= 2
        };
        if !full {
            return None;
        }
        let keep = self.states.remove(&self.last[..]);
        let recycled = self.states.drain().next().map(|(_, e)| e);
        if let Some(entry) = keep {
            self.states.insert(self.last.clone(), entry);
        }
        recycled
    }

    /// Squared distances and raw weights of every rule from `(state, a)` for each action: the
    /// state part once, shared by the actions.
    fn distances_at(
        &mut self,
        state: &[f64],
        actions: &[f64],
        mut entry: BestActionCache,
    ) -> Result<BestActionCache, FriError> {
        let n = self.point.len();
        let dims = self.five.dims();
        for (k, &x) in state.iter().enumerate() {
            self.point[k] = dims[k].scaled(x)?;
        }
        let m = self.base.len();
        self.five.squared_distances(&self.point[..n - 1], &self.scaled[..n - 1], &mut self.state_d2);
        let action_column = &self.scaled[n - 1];
        entry.version = Some(self.version);
        entry.actions.clear();
        entry.actions.extend_from_slice(actions);
        entry.rules = m;
        // Every element is written below, so buffers of the right length are not cleared.
        entry.d2.resize(m * actions.len(), 0.0);
        entry.raw.resize(m * actions.len(), 0.0);
        entry.exact.resize_with(actions.len(), Vec::new);
        entry.sum.resize(actions.len(), 0.0);
        for (j, &a) in actions.iter().enumerate() {
            let sa = dims[n - 1].scaled(a)?;
            let d2 = &mut entry.d2[j * m..(j + 1) * m];
            let exact = &mut entry.exact[j];
            exact.clear();
            if squared_offsets_from(&self.state_d2, action_column, sa, d2) {
                // A rule at this point decides it: its action's weights go unused.
                exact.extend(d2.iter().enumerate().filter(|(_, d)| **d == 0.0).map(|(i, _)| i));
            }
        }
        self.five.raw_weights(&entry.d2, &mut entry.raw);
        for j in 0..actions.len() {
            // The actions with coinciding rules need no sum.
            entry.sum[j] = if entry.exact[j].is_empty() { lane_sum(entry.raw(j)) } else { 0.0 };
        }
        Ok(entry)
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
        let id = self.base.push(kind, point, q, injected)?;
        self.version += 1;
        for (column, s) in self.scaled.iter_mut().zip(scaled) {
            column.push(s);
        }
        Ok(id)
    }

    /// Set the consequent of rule `index`.
    pub fn set_q(&mut self, index: usize, q: f64) {
        self.base.set_q(index, q);
    }

    /// Set coordinate `k` of rule `index` (clamped into its range).
    ///
    /// # Errors
    /// The clamped value outside the universe (cannot happen for a checked configuration).
    pub fn set_coordinate(&mut self, index: usize, k: usize, x: f64) -> Result<(), FriError> {
        self.base.set_coordinate(index, k, x);
        self.version += 1;
        self.scaled[k][index] = self.five.dims()[k].scaled(self.base.coordinate(index, k))?;
        Ok(())
    }

    /// Change the kind of rule `index`.
    pub fn set_kind(&mut self, index: usize, kind: RuleKind) {
        self.base.set_kind(index, kind);
    }

    /// Set the injected antecedent of rule `index`.
    pub fn set_injected(&mut self, index: usize, injected: Option<Vec<f64>>) {
        self.base.set_injected(index, injected);
    }

    /// Record a merge in the rule base's log.
    pub fn record_merge(&mut self, record: crate::rules::MergeRecord) {
        self.base.record_merge(record);
    }

    /// Remove rule `index`.
    pub fn remove(&mut self, index: usize) -> Rule {
        for column in &mut self.scaled {
            column.remove(index);
        }
        self.version += 1;
        self.base.remove(index)
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::fri::{ScalingFunction, VagueDimension, VagueMode};
    use crate::rules::Dimension;

    fn q_function(rules: &[([f64; 2], f64)]) -> QFunction {
        let unit = ScalingFunction::constant(1.0).unwrap();
        let dim = |k| VagueDimension::new(k, 0.0, 1.0, unit.clone(), VagueMode::Exact).unwrap();
        let five = Five::new(vec![dim(0), dim(1)], 2.0).unwrap();
        let mut base = RuleBase::new(vec![Dimension::new("x", 0.0, 1.0), Dimension::new("a", 0.0, 1.0)]).unwrap();
        for (point, q) in rules {
            base.push(RuleKind::Learned, point, *q, None).unwrap();
        }
        QFunction::new(base, five).unwrap()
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

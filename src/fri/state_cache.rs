//! What the Q-function remembers of the states it was asked about: each state's squared
//! distances and raw weights to every rule, for each action. They depend on the rules'
//! positions only, so they stay good until a rule appears, goes or moves; quantised states
//! repeat, and the learner's next update evaluates one of the points of the last query.

use super::kernels::{lane_dot, lane_sum, squared_offsets_from, zero_positions};
use super::{Five, FriError, VagueDimension};
use rustc_hash::FxHashMap;

/// Memory the cached distances may take: quantised observations repeat and are worth keeping,
/// but a large rule base over many grid cells would fill the machine.
const CACHE_BUDGET_BYTES: usize = 64 << 20;

/// States kept for continuous observations, which rarely repeat: the last query's (the next
/// update evaluates it), the one whose weights an update may still use, and the one being
/// filled.
const RECENT_SLOTS: usize = 3;

/// A state's coordinates, bit for bit: what the cache finds a state by. Compared element by
/// element (two or three words), not through `memcmp` as slices of integers are.
#[derive(Debug, Clone, Default)]
pub(crate) struct StateKey(Vec<u64>);

impl StateKey {
    /// Make this the key of `state`.
    pub(crate) fn set(&mut self, state: &[f64]) {
        self.0.clear();
        self.0.extend(state.iter().map(|x| x.to_bits()));
    }

    /// Whether this is the key of `state`.
    pub(crate) fn is(&self, state: &[f64]) -> bool {
        self.0.len() == state.len() && self.0.iter().zip(state).all(|(&k, x)| k == x.to_bits())
    }
}

impl PartialEq for StateKey {
    fn eq(&self, other: &Self) -> bool {
        // The first coordinates differ for almost every other state: a cheap test first.
        self.0.first() == other.0.first()
            && self.0.len() == other.0.len()
            && self.0.iter().zip(&other.0).all(|(a, b)| a == b)
    }
}

impl Eq for StateKey {}

impl std::hash::Hash for StateKey {
    fn hash<H: std::hash::Hasher>(&self, state: &mut H) {
        // Equal keys have equal words, so they hash alike.
        self.0.hash(state);
    }
}

/// Distances and raw weights from one state, the actions one after the other in one buffer
/// (one long loop keeps more weights in flight than one per action).
#[derive(Debug, Clone, Default)]
pub(crate) struct CachedState {
    /// The state's coordinates, bit for bit.
    key: StateKey,
    /// The rule-base version the distances were computed for; `None` while unfilled.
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

/// The rules as a filling needs them: the interpolator, the rules' scaled coordinates (one
/// column per dimension, the action last) and the rule-base version.
pub(crate) struct Rules<'a> {
    pub five: &'a Five,
    pub scaled: &'a [Vec<f64>],
    pub version: u64,
    /// The rule base, for the rules' reach.
    pub base: &'a crate::rules::RuleBase,
}

/// What a filling works in: the squared distances of the state part, and the rules at
/// distance zero from the state alone.
#[derive(Debug, Clone, Default)]
pub(crate) struct FillScratch {
    state_d2: Vec<f64>,
    at_state: Vec<usize>,
}

/// The actions of a query and their coordinates in the vague environment, scaled once for
/// as long as the actions stay the same.
#[derive(Debug, Clone, Default)]
pub(crate) struct ScaledActions {
    actions: Vec<f64>,
    scaled: Vec<f64>,
}

impl ScaledActions {
    /// The scaled coordinates of `actions` in action dimension `dim`.
    ///
    /// # Errors
    /// An action outside its universe.
    pub(crate) fn of(&mut self, actions: &[f64], dim: &VagueDimension) -> Result<&[f64], FriError> {
        if self.actions != actions {
            self.actions.clear();
            self.scaled.clear();
            for &a in actions {
                self.scaled.push(dim.scaled(a)?);
                self.actions.push(a);
            }
        }
        Ok(&self.scaled)
    }
}

impl CachedState {
    /// Whether the entry holds distances for the rule-base `version`.
    pub(crate) fn is_current(&self, version: u64) -> bool {
        self.version == Some(version)
    }

    /// Whether the entry holds distances for the rule-base `version` and these `actions`.
    pub(crate) fn is_fresh(&self, version: u64, actions: &[f64]) -> bool {
        self.is_current(version) && self.actions == actions
    }

    /// Squared distances and raw weights of every rule from `(state, a)` for each action: the
    /// state part once, shared by the actions, and the rules at distance zero from the state
    /// alone once (both in `scratch`).
    ///
    /// # Errors
    /// A coordinate of `state` or an action outside its universe.
    pub(crate) fn fill(
        &mut self,
        rules: &Rules,
        state: &[f64],
        actions: &[f64],
        scaled_actions: &[f64],
        scaled_state: &mut [f64],
        scratch: &mut FillScratch,
    ) -> Result<(), FriError> {
        let FillScratch { state_d2, at_state } = scratch;
        self.version = None;
        let dims = rules.five.dims();
        let n = dims.len();
        for ((o, &x), dim) in scaled_state.iter_mut().zip(state).zip(dims) {
            *o = dim.scaled(x)?;
        }
        let m = rules.scaled.first().map_or(0, Vec::len);
        rules.five.squared_distances(&scaled_state[..n - 1], &rules.scaled[..n - 1], state_d2);
        rules.base.mask_out_of_reach(state, state_d2);
        let action_column = &rules.scaled[n - 1];
        self.actions.clear();
        self.actions.extend_from_slice(actions);
        self.rules = m;
        // Every element is written below, so buffers of the right length are not cleared.
        self.d2.resize(m * actions.len(), 0.0);
        self.raw.resize(m * actions.len(), 0.0);
        self.exact.resize_with(actions.len(), Vec::new);
        self.sum.resize(actions.len(), 0.0);
        // A rule at distance zero from `(state, a)` is at distance zero from the state too
        // (both parts are at least 0), so the state's zeros, found once, are the candidates of
        // every action. There is one wherever an action has one, so the search is made at most
        // once.
        at_state.clear();
        for (j, &sa) in scaled_actions.iter().enumerate() {
            let d2 = &mut self.d2[j * m..(j + 1) * m];
            let exact = &mut self.exact[j];
            exact.clear();
            if squared_offsets_from(state_d2, action_column, sa, d2) {
                // A rule at this point decides it: its action's weights go unused.
                if at_state.is_empty() {
                    zero_positions(state_d2, at_state);
                }
                exact.extend(at_state.iter().copied().filter(|&i| d2[i] == 0.0));
            }
        }
        rules.five.raw_weights(&self.d2, &mut self.raw);
        for j in 0..actions.len() {
            // The actions with coinciding rules need no sum.
            self.sum[j] = if self.exact[j].is_empty() { lane_sum(self.raw(j)) } else { 0.0 };
        }
        self.version = Some(rules.version);
        Ok(())
    }

    /// `Q` of every action into `values`, bit for bit what [`Five::conclude`] gives.
    ///
    /// # Errors
    /// [`FriError::EmptyRuleBase`] when there are no rules.
    pub(crate) fn conclude_all(&self, five: &Five, q: &[f64], values: &mut Vec<f64>) -> Result<(), FriError> {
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

    /// Whether the entry is for the state with coordinates `state` and has action `action`
    /// at index `j`.
    pub(crate) fn is_at(&self, state: &[f64], j: usize, action: f64) -> bool {
        self.actions.get(j) == Some(&action) && self.key.is(state)
    }

    /// The index of `action` among the entry's actions.
    pub(crate) fn action_index(&self, action: f64) -> Option<usize> {
        self.actions.iter().position(|&a| a == action)
    }

    /// The squared distances of action `j`.
    pub(crate) fn d2(&self, j: usize) -> &[f64] {
        &self.d2[j * self.rules..(j + 1) * self.rules]
    }

    /// The raw weights of action `j`.
    pub(crate) fn raw(&self, j: usize) -> &[f64] {
        &self.raw[j * self.rules..(j + 1) * self.rules]
    }

    /// The indices of the rules at the point of action `j`.
    pub(crate) fn exact(&self, j: usize) -> &[usize] {
        &self.exact[j]
    }

    /// The mean consequent of the rules at the point of action `j`, if there are any.
    pub(crate) fn exact_value(&self, j: usize, q: &[f64]) -> Option<f64> {
        let exact = &self.exact[j];
        (!exact.is_empty()).then(|| exact.iter().fold(0.0, |s, &i| s + q[i]) / exact.len() as f64)
    }

    /// The weight each rule at the point of action `j` gets, if there are any (eq. 7's first
    /// case: they share it; the others have none).
    pub(crate) fn share(&self, j: usize) -> Option<f64> {
        let exact = &self.exact[j];
        (!exact.is_empty()).then(|| 1.0 / exact.len() as f64)
    }

    /// What turns action `j`'s raw weights into normalised ones: the inverse of their sum, as
    /// [`Five::normalise_weighted`] makes them.
    pub(crate) fn inverse_sum(&self, j: usize) -> f64 {
        1.0 / self.sum[j]
    }

    /// The conclusion of action `j` with the plain weights, when their sums are finite.
    pub(crate) fn plain(&self, j: usize, q: &[f64]) -> Option<f64> {
        Five::plain_value(self.sum[j], lane_dot(self.raw(j), q))
    }

    fn bytes(&self) -> usize {
        8 * (self.d2.len() + self.raw.len() + self.exact.iter().map(Vec::len).sum::<usize>())
    }
}

/// The cached states: slots found by their state's bits, through an index when every state
/// is kept (quantised observations), by comparing with the few recent ones otherwise. A slot
/// is refilled in place, so its buffers are allocated once.
#[derive(Debug, Clone)]
pub(crate) struct StateCache {
    slots: Vec<CachedState>,
    index: FxHashMap<StateKey, usize>,
    keep_all: bool,
    /// Bytes the kept states may take.
    budget: usize,
    /// The slot of the last best-action query.
    last: Option<usize>,
    /// The slot of the query before it (the learner's update evaluates that state).
    previous: Option<usize>,
    /// The slot and the action index whose weights the last evaluation took (an update may
    /// still use them).
    held: Option<(usize, usize)>,
}

impl Default for StateCache {
    fn default() -> Self {
        Self {
            slots: Vec::new(),
            index: FxHashMap::default(),
            keep_all: false,
            budget: CACHE_BUDGET_BYTES,
            last: None,
            previous: None,
            held: None,
        }
    }
}

impl StateCache {
    /// Keep every state (within the memory budget), or only the recent ones.
    pub(crate) fn keep_all(&mut self, on: bool) {
        if on != self.keep_all {
            *self = Self { keep_all: on, budget: self.budget, ..Self::default() };
        }
    }

    /// The slot of the state with coordinates `key`, if it is cached.
    pub(crate) fn find(&self, key: &StateKey) -> Option<usize> {
        let is = |s: &CachedState| s.key == *key;
        if !self.keep_all {
            return self.slots.iter().position(is);
        }
        // The learner asks for the last two queries' states most: no hashing for those.
        let recent = [self.last, self.previous].into_iter().flatten().find(|&s| is(&self.slots[s]));
        recent.or_else(|| self.index.get(key).copied())
    }

    /// The entry in `slot`.
    pub(crate) fn get(&self, slot: usize) -> &CachedState {
        &self.slots[slot]
    }

    /// Mark `slot` as the last query's.
    pub(crate) fn set_last(&mut self, slot: usize) {
        if self.last != Some(slot) {
            self.previous = self.last;
            self.last = Some(slot);
        }
    }

    /// Say which slot's weights, of which action index, the last evaluation took, if any.
    pub(crate) fn hold(&mut self, slot_and_action: Option<(usize, usize)>) {
        self.held = slot_and_action;
    }

    /// The slot and the action index whose weights the last evaluation took.
    pub(crate) fn held(&self) -> Option<(usize, usize)> {
        self.held
    }

    /// The slot of [`StateCache::held`].
    fn held_slot(&self) -> Option<usize> {
        self.held.map(|(slot, _)| slot)
    }

    /// The slot for the state `key`, to be filled: its own if it is cached, else a new or
    /// recycled one (never the last query's or the held one), marked unfilled.
    pub(crate) fn slot_for(&mut self, key: &StateKey) -> (usize, &mut CachedState) {
        if let Some(slot) = self.find(key) {
            return (slot, &mut self.slots[slot]);
        }
        let slot = if self.keep_all {
            let per_entry = self.slots.first().map_or(0, CachedState::bytes);
            if per_entry * (self.slots.len() + 1) > self.budget {
                self.keep_only_protected();
            }
            self.index.insert(key.clone(), self.slots.len());
            self.slots.push(CachedState::default());
            self.slots.len() - 1
        } else if self.slots.len() < RECENT_SLOTS {
            self.slots.push(CachedState::default());
            self.slots.len() - 1
        } else {
            // Three slots and at most two protected: one is always free.
            let protected = |i: usize| Some(i) == self.last || Some(i) == self.held_slot();
            (0..RECENT_SLOTS).find(|&i| !protected(i)).unwrap_or(RECENT_SLOTS - 1)
        };
        let entry = &mut self.slots[slot];
        entry.key.clone_from(key);
        entry.version = None;
        (slot, entry)
    }

    /// Drop every kept state but the last query's and the held one (renumbered).
    fn keep_only_protected(&mut self) {
        let mut keep: Vec<usize> = [self.last, self.held_slot()].into_iter().flatten().collect();
        keep.dedup();
        let renumbered = |slot: usize| keep.iter().position(|&k| k == slot);
        self.last = self.last.and_then(renumbered);
        self.held = self.held.and_then(|(slot, action)| Some((renumbered(slot)?, action)));
        self.previous = None;
        let mut old = std::mem::take(&mut self.slots);
        self.slots = keep.iter().map(|&k| std::mem::take(&mut old[k])).collect();
        self.index = self.slots.iter().enumerate().map(|(i, e)| (e.key.clone(), i)).collect();
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// Mark `slot` filled with `bytes / 8` distances, as a filling would.
    fn key(x: u64) -> StateKey {
        let mut key = StateKey::default();
        key.set(&[x as f64]);
        key
    }

    fn filled(cache: &mut StateCache, x: u64, bytes: usize) -> usize {
        let (slot, entry) = cache.slot_for(&key(x));
        entry.version = Some(0);
        entry.d2 = vec![0.0; bytes / 8];
        slot
    }

    #[test]
    fn recent_states_never_recycle_the_last_or_the_held_one() {
        let mut cache = StateCache::default();
        let held = filled(&mut cache, 1, 8);
        cache.hold(Some((held, 0)));
        for x in 2..20 {
            let slot = filled(&mut cache, x, 8);
            cache.set_last(slot);
            assert_eq!(cache.find(&key(1)), Some(held), "the held state stays");
            assert_eq!(cache.find(&key(x)), Some(slot));
            if x > 2 {
                assert!(cache.find(&key(x - 1)).is_some(), "the previous query stays");
            }
        }
        assert_eq!(cache.slots.len(), RECENT_SLOTS);
    }

    #[test]
    fn kept_states_stay_within_the_budget_and_keep_the_protected_ones() {
        let mut cache = StateCache::default();
        cache.keep_all(true);
        cache.budget = 10 * 64;
        let held = filled(&mut cache, 100, 64);
        cache.hold(Some((held, 0)));
        for x in 0..40 {
            let slot = filled(&mut cache, x, 64);
            cache.set_last(slot);
            assert!(cache.slots.len() * 64 <= cache.budget, "{} slots", cache.slots.len());
            let (held, _) = cache.held().unwrap();
            assert_eq!(cache.find(&key(100)), Some(held), "the held state survives, renumbered");
            assert_eq!(cache.get(held).key, key(100));
            assert_eq!(cache.find(&key(x)), Some(slot));
            assert_eq!(cache.index.len(), cache.slots.len());
        }
        // A state seen before comes back to its own slot, unfilled entries aside.
        let again = cache.find(&key(39)).unwrap();
        assert_eq!(cache.slot_for(&key(39)).0, again);
    }
}

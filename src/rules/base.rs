use super::{Dimension, ExpertAdvice, MergeRecord, Rule, RuleError, RuleId, RuleKind, TaughtExpert};

/// The most dimensions (states and the action) a base of corner rules may have: 2^20 corner
/// rules, about a million, already make every conclusion slow.
pub const MAX_CORNER_DIMENSIONS: usize = 20;

/// A sparse fuzzy rule base stored as columns (structure of arrays): `column(k)[i]` is
/// coordinate `k` of rule `i`, so interpolation runs over contiguous memory.
///
/// Ids are handed out in increasing order and never reused, also after a rule is removed.
///
/// # Examples
/// ```
/// use hfriq::rules::{Dimension, RuleBase, RuleKind};
/// let dims = vec![Dimension::new("position", -1.5, 0.5), Dimension::new("force", -1.0, 1.0)];
/// let mut base = RuleBase::with_corners(dims).unwrap();
/// assert_eq!(base.len(), 4);
/// let id = base.push(RuleKind::Learned, &[0.0, 1.0], 5.0, None).unwrap();
/// assert_eq!(base.index_of(id), Some(4));
/// base.remove(0);
/// let next = base.push(RuleKind::Learned, &[0.1, 1.0], 1.0, None).unwrap();
/// assert!(next > id, "ids are never reused");
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct RuleBase {
    dimensions: Vec<Dimension>,
    ids: Vec<RuleId>,
    kinds: Vec<RuleKind>,
    columns: Vec<Vec<f64>>,
    consequents: Vec<f64>,
    injected: Vec<Option<Vec<f64>>>,
    /// Per rule, the consequent it was injected with (see [`Rule::injected_q`]).
    injected_qs: Vec<Option<f64>>,
    /// Per rule, its reach (see [`Rule::reach`]).
    reaches: Vec<Option<Vec<f64>>>,
    /// How many rules have a reach: none, and interpolation takes every rule everywhere.
    local_rules: usize,
    next_id: u64,
    merges: Vec<MergeRecord>,
    /// Expert rules taught to the rules rather than added (see [`TaughtExpert`]).
    taught: Vec<TaughtExpert>,
    /// How the taught experts speak in the greedy choice, when they are advice.
    advice: Option<ExpertAdvice>,
    /// Merges that absorbed a rule other than an expert rule: counted, not kept, so the log
    /// follows the rule count rather than the run's length.
    other_merges: u64,
    /// The environment the rule base was made for, when known.
    env: Option<String>,
    /// The named parameter preset it was learned with, when known.
    preset: Option<String>,
}

impl RuleBase {
    /// An empty rule base over `dimensions` (states first, the action last).
    ///
    /// # Errors
    /// [`RuleError::Invalid`] when there are no dimensions, a name is empty or repeated, a
    /// range is not finite with `lo < hi`, or a term is unnamed, outside the range or out of
    /// increasing order.
    pub fn new(dimensions: Vec<Dimension>) -> Result<Self, RuleError> {
        if dimensions.is_empty() {
            return Err(RuleError::invalid("dimensions", "a rule base needs at least one dimension"));
        }
        for (k, d) in dimensions.iter().enumerate() {
            if d.name.trim().is_empty() || d.name.chars().any(|c| c.is_whitespace() || c == '#') {
                return Err(RuleError::invalid(
                    format!("dimensions[{k}].name"),
                    format!(
                        "'{}' must be a word (no spaces or '#'): expert rules and tables name the dimension by it",
                        d.name
                    ),
                ));
            }
            if let Some(j) = dimensions[..k].iter().position(|other| other.name == d.name) {
                return Err(RuleError::invalid(
                    format!("dimensions[{k}].name"),
                    format!("'{}' is also the name of dimensions[{j}]", d.name),
                ));
            }
            if !(d.lo.is_finite() && d.hi.is_finite() && d.lo < d.hi) {
                return Err(RuleError::invalid(
                    format!("dimensions[{k}] ({})", d.name),
                    format!("range [{}, {}] must be finite with lo < hi", d.lo, d.hi),
                ));
            }
            let mut names = std::collections::HashMap::with_capacity(d.terms.len());
            for (t, term) in d.terms.iter().enumerate() {
                let field = || format!("dimensions[{k}].terms[{t}] ({})", d.name);
                if term.name.trim().is_empty() || term.name.chars().any(|c| c.is_whitespace() || c == '#') {
                    return Err(RuleError::invalid(
                        field(),
                        format!("'{}' must be a word (no spaces or '#')", term.name),
                    ));
                }
                if !(term.value >= d.lo && term.value <= d.hi) {
                    return Err(RuleError::invalid(
                        field(),
                        format!("{} = {} lies outside [{}, {}]", term.name, term.value, d.lo, d.hi),
                    ));
                }
                if t > 0 && term.value <= d.terms[t - 1].value {
                    return Err(RuleError::invalid(
                        field(),
                        format!("{} = {} is not above the term before it", term.name, term.value),
                    ));
                }
                // Expert rules name a value by its term: one name, one value.
                if let Some(&j) = names.get(term.name.as_str()) {
                    return Err(RuleError::invalid(field(), format!("'{}' is also the name of terms[{j}]", term.name)));
                }
                names.insert(term.name.as_str(), t);
            }
        }
        let n = dimensions.len();
        Ok(Self {
            dimensions,
            ids: Vec::new(),
            kinds: Vec::new(),
            columns: vec![Vec::new(); n],
            consequents: Vec::new(),
            injected: Vec::new(),
            injected_qs: Vec::new(),
            reaches: Vec::new(),
            local_rules: 0,
            next_id: 1,
            merges: Vec::new(),
            taught: Vec::new(),
            advice: None,
            other_merges: 0,
            env: None,
            preset: None,
        })
    }

    /// The corner rule base of eq. 3: every combination of each dimension's `lo` and `hi`,
    /// with `q = 0`. The first dimension varies slowest, the last (the action) fastest.
    ///
    /// # Errors
    /// As [`RuleBase::new`].
    pub fn with_corners(dimensions: Vec<Dimension>) -> Result<Self, RuleError> {
        let corners: Vec<(f64, f64)> = dimensions.iter().map(|d| (d.lo, d.hi)).collect();
        Self::with_corners_at(dimensions, &corners)
    }

    /// Corner rules at given per-dimension extremes (the reference takes them from the state
    /// grid and the action set, which may lie inside the ranges).
    ///
    /// # Errors
    /// As [`RuleBase::new`], and [`RuleError::Invalid`] when `corners` has the wrong length, a
    /// corner lies outside its range, or there are more than [`MAX_CORNER_DIMENSIONS`]
    /// dimensions.
    pub fn with_corners_at(dimensions: Vec<Dimension>, corners: &[(f64, f64)]) -> Result<Self, RuleError> {
        let n = dimensions.len();
        if n > MAX_CORNER_DIMENSIONS {
            // Checked before any allocation: 2^n rules, each n coordinates.
            return Err(RuleError::invalid(
                "dimensions",
                format!(
                    "{n} dimensions make 2^{n} corner rules; at most {MAX_CORNER_DIMENSIONS} dimensions (2^{MAX_CORNER_DIMENSIONS} = {} corner rules: {} state dimensions and the action)",
                    1usize << MAX_CORNER_DIMENSIONS,
                    MAX_CORNER_DIMENSIONS - 1
                ),
            ));
        }
        let mut base = Self::new(dimensions)?;
        if corners.len() != n {
            return Err(RuleError::invalid("corners", format!("{} pairs for {n} dimensions", corners.len())));
        }
        let mut point = vec![0.0; n];
        for combination in 0..(1usize << n) {
            for (k, p) in point.iter_mut().enumerate() {
                let upper = combination >> (n - 1 - k) & 1 == 1;
                *p = if upper { corners[k].1 } else { corners[k].0 };
            }
            base.push(RuleKind::Corner, &point, 0.0, None)?;
        }
        Ok(base)
    }

    /// Rebuild a rule base from owned rules (as read from a file), keeping their ids.
    ///
    /// # Errors
    /// [`RuleError::Invalid`] naming the rule and field for a wrong length, a value that is not
    /// finite or lies outside its dimension's range, a duplicate id, or a `next_id` that is not
    /// above every id.
    pub fn from_rules(dimensions: Vec<Dimension>, rules: Vec<Rule>, next_id: u64) -> Result<Self, RuleError> {
        let mut base = Self::new(dimensions)?;
        let mut seen = std::collections::BTreeSet::new();
        for (i, rule) in rules.into_iter().enumerate() {
            base.check_point(&format!("rules[{i}].antecedent"), &rule.antecedent)?;
            if let Some(injected) = &rule.injected {
                base.check_point(&format!("rules[{i}].injected"), injected)?;
            }
            if let Some(reach) = &rule.reach {
                check_reach(&format!("rules[{i}].reach"), reach, base.dimensions.len() - 1)?;
            }
            for (field, q) in [("q", Some(rule.q)), ("injected_q", rule.injected_q)] {
                if let Some(q) = q.filter(|q| !q.is_finite()) {
                    return Err(RuleError::invalid(format!("rules[{i}].{field}"), format!("{q} is not finite")));
                }
            }
            if !seen.insert(rule.id) {
                return Err(RuleError::invalid(format!("rules[{i}].id"), format!("duplicate id {}", rule.id.0)));
            }
            if rule.id.0 >= next_id {
                return Err(RuleError::invalid(
                    format!("rules[{i}].id"),
                    format!("id {} is not below next_id {next_id}", rule.id.0),
                ));
            }
            base.append(rule.id, rule.kind, &rule.antecedent, rule.q, rule.injected);
            let last = base.len() - 1;
            base.set_reach(last, rule.reach);
            base.injected_qs[last] = rule.injected_q;
        }
        base.next_id = next_id;
        Ok(base)
    }

    /// The expert rules taught to the rules, in teaching order.
    pub fn taught(&self) -> &[TaughtExpert] {
        &self.taught
    }

    /// Record an expert rule taught at `antecedent` (state, then action) with value `q`,
    /// under a fresh id, with `start`, the value of each action at its state once taught
    /// (see [`TaughtExpert::start`]).
    ///
    /// # Errors
    /// As [`RuleBase::push`]; [`RuleError::Invalid`] when a start value is not finite.
    pub fn record_taught(&mut self, antecedent: &[f64], q: f64, start: Vec<(f64, f64)>) -> Result<RuleId, RuleError> {
        if let Some((a, v)) = start.iter().find(|(a, v)| !a.is_finite() || !v.is_finite()) {
            return Err(RuleError::invalid("start", format!("Q at action {a} is {v}, not finite")));
        }
        let id = self.fresh_id(antecedent, q)?;
        self.taught.push(TaughtExpert { id, antecedent: antecedent.to_vec(), q, start, tried: Vec::new() });
        Ok(id)
    }

    /// A fresh id for a rule (or taught expert) at `antecedent` with value `q`, once both are
    /// checked.
    fn fresh_id(&mut self, antecedent: &[f64], q: f64) -> Result<RuleId, RuleError> {
        self.check_point("antecedent", antecedent)?;
        if !q.is_finite() {
            return Err(RuleError::invalid("q", format!("{q} is not finite")));
        }
        let id = RuleId(self.next_id);
        self.next_id = self.next_id.checked_add(1).ok_or_else(|| {
            RuleError::invalid("next_id", format!("rule ids are exhausted: {} has no successor", self.next_id))
        })?;
        Ok(id)
    }

    /// Add `rise` to the values recorded with each taught expert (its `q` and its `start`
    /// values), when every value of the base has risen by as much.
    pub fn raise_taught(&mut self, rise: f64) {
        for t in &mut self.taught {
            t.q += rise;
            for (_, v) in &mut t.start {
                *v += rise;
            }
        }
    }

    /// Count one learning step that took `action` in the cell of taught expert `expert` (see
    /// [`TaughtExpert::tried`]).
    pub fn count_tried(&mut self, expert: usize, action: f64) {
        let tried = &mut self.taught[expert].tried;
        match tried.iter_mut().find(|(a, _)| *a == action) {
            Some((_, steps)) => *steps += 1,
            None => tried.push((action, 1)),
        }
    }

    /// Set the taught expert rules (a loaded file's).
    pub fn set_taught(&mut self, taught: Vec<TaughtExpert>) {
        self.taught = taught;
    }

    /// How the taught experts speak in the greedy choice, when they are advice
    /// (`injection.placement = "advised"`).
    pub fn advice(&self) -> Option<&ExpertAdvice> {
        self.advice.as_ref()
    }

    /// The advice, to fade its bonus.
    pub fn advice_mut(&mut self) -> Option<&mut ExpertAdvice> {
        self.advice.as_mut()
    }

    /// Let the taught experts speak as `advice` (or not, with `None`).
    pub fn set_advice(&mut self, advice: Option<ExpertAdvice>) {
        self.advice = advice;
    }

    /// Append a rule with a fresh id.
    ///
    /// # Errors
    /// [`RuleError::Invalid`] when the point has the wrong length, is not finite or lies
    /// outside the ranges, `q` is not finite, or the ids are exhausted (ids are never reused,
    /// so `next_id` cannot wrap around).
    pub fn push(
        &mut self,
        kind: RuleKind,
        antecedent: &[f64],
        q: f64,
        injected: Option<Vec<f64>>,
    ) -> Result<RuleId, RuleError> {
        let id = self.fresh_id(antecedent, q)?;
        self.append(id, kind, antecedent, q, injected);
        Ok(id)
    }

    fn append(&mut self, id: RuleId, kind: RuleKind, antecedent: &[f64], q: f64, injected: Option<Vec<f64>>) {
        self.ids.push(id);
        self.kinds.push(kind);
        for (column, &x) in self.columns.iter_mut().zip(antecedent) {
            column.push(x);
        }
        self.consequents.push(q);
        self.injected.push(injected);
        self.injected_qs.push(None);
        self.reaches.push(None);
    }

    pub(crate) fn check_point(&self, field: &str, point: &[f64]) -> Result<(), RuleError> {
        if point.len() != self.dimensions.len() {
            return Err(RuleError::invalid(
                field,
                format!("has {} coordinates, expected {}", point.len(), self.dimensions.len()),
            ));
        }
        for (k, (&x, d)) in point.iter().zip(&self.dimensions).enumerate() {
            if !x.is_finite() || x < d.lo || x > d.hi {
                return Err(RuleError::invalid(
                    format!("{field}[{k}] ({})", d.name),
                    format!("{x} is outside [{}, {}]", d.lo, d.hi),
                ));
            }
        }
        Ok(())
    }

    /// Remove rule `index`, keeping the order of the others.
    ///
    /// # Panics
    /// When `index` is out of bounds.
    pub fn remove(&mut self, index: usize) -> Rule {
        let rule = self.rule(index);
        self.ids.remove(index);
        self.kinds.remove(index);
        for column in &mut self.columns {
            column.remove(index);
        }
        self.consequents.remove(index);
        self.injected.remove(index);
        self.injected_qs.remove(index);
        if self.reaches.remove(index).is_some() {
            self.local_rules -= 1;
        }
        rule
    }

    /// Rule `index`'s reach: how far from its state, per state dimension, a point may lie and
    /// still take the rule into its interpolation (`None`: everywhere).
    ///
    /// # Panics
    /// When `index` is out of bounds.
    pub fn reach(&self, index: usize) -> Option<&[f64]> {
        self.reaches[index].as_deref()
    }

    /// Set rule `index`'s reach (`None`: everywhere). A reach has one non-negative, finite
    /// half-width per state dimension; this is checked by the readers and the injection.
    ///
    /// # Panics
    /// When `index` is out of bounds.
    pub fn set_reach(&mut self, index: usize, reach: Option<Vec<f64>>) {
        self.local_rules = self.local_rules + usize::from(reach.is_some()) - usize::from(self.reaches[index].is_some());
        self.reaches[index] = reach;
    }

    /// Put the rules whose reach does not take in `state` out of an interpolation at it:
    /// their squared distances `d2` become infinite, their weights zero. Nothing is done
    /// when no rule has a reach.
    pub fn mask_out_of_reach(&self, state: &[f64], d2: &mut [f64]) {
        if self.local_rules > 0 {
            for (i, d) in d2.iter_mut().enumerate() {
                if !self.reaches_state(i, state) {
                    *d = f64::INFINITY;
                }
            }
        }
    }

    /// Whether any rule has a reach.
    pub fn has_local_rules(&self) -> bool {
        self.local_rules > 0
    }

    /// Whether rule `index` takes part in the interpolation at a point with state `state`:
    /// everywhere unless it has a reach, then within it.
    #[inline]
    pub fn reaches_state(&self, index: usize, state: &[f64]) -> bool {
        self.reaches[index].as_ref().is_none_or(|reach| {
            reach.iter().zip(state).zip(&self.columns).all(|((&r, &x), column)| (x - column[index]).abs() <= r)
        })
    }

    /// Number of rules.
    pub fn len(&self) -> usize {
        self.ids.len()
    }

    /// Whether there are no rules.
    pub fn is_empty(&self) -> bool {
        self.ids.is_empty()
    }

    /// The dimensions.
    pub fn dimensions(&self) -> &[Dimension] {
        &self.dimensions
    }

    /// The environment the rule base was made for, when known (a file says it).
    pub fn env(&self) -> Option<&str> {
        self.env.as_deref()
    }

    /// Say which environment the rule base is made for.
    pub fn set_env(&mut self, env: Option<String>) {
        self.env = env;
    }

    /// The named parameter preset the rule base was learned with, when known (a file says it):
    /// the interpolation its values are meant to be read with.
    pub fn preset(&self) -> Option<&str> {
        self.preset.as_deref()
    }

    /// Say which preset the rule base is learned with.
    pub fn set_preset(&mut self, preset: Option<String>) {
        self.preset = preset;
    }

    /// Check that the rule base has `expected` dimensions: the same names in the same order,
    /// the same ranges and the same terms. A rule base made with other parameters (or for
    /// another environment) fails, so its rules are never read on scales they were not made
    /// on.
    ///
    /// # Errors
    /// [`RuleError::Invalid`] naming the first field that differs (`dimensions[0].lo`), with
    /// both values.
    pub fn check_dimensions(&self, expected: &[Dimension]) -> Result<(), RuleError> {
        let found = &self.dimensions;
        let names = |d: &[Dimension]| d.iter().map(|d| d.name.as_str()).collect::<Vec<_>>().join(", ");
        if let Some(k) = (0..found.len().max(expected.len()))
            .find(|&k| found.get(k).map(|d| &d.name) != expected.get(k).map(|d| &d.name))
        {
            return Err(RuleError::invalid(
                format!("dimensions[{k}]"),
                format!("the rule base has dimensions ({}), the parameters ({})", names(found), names(expected)),
            ));
        }
        for (k, (f, e)) in found.iter().zip(expected).enumerate() {
            for (bound, a, b) in [("lo", f.lo, e.lo), ("hi", f.hi, e.hi)] {
                if a != b {
                    return Err(RuleError::invalid(
                        format!("dimensions[{k}].{bound}"),
                        format!(
                            "{} ranges over [{}, {}] in the rule base, [{}, {}] in the parameters",
                            f.name, f.lo, f.hi, e.lo, e.hi
                        ),
                    ));
                }
            }
            if f.terms != e.terms {
                let term =
                    |t: Option<&super::Term>| t.map_or("none".to_string(), |t| format!("{} = {}", t.name, t.value));
                let t = (0..f.terms.len().max(e.terms.len())).find(|&t| f.terms.get(t) != e.terms.get(t)).unwrap_or(0);
                return Err(RuleError::invalid(
                    format!("dimensions[{k}].terms[{t}]"),
                    format!(
                        "{}'s terms differ ({} terms in the rule base, {} in the parameters): {} in the rule base, {} in the parameters",
                        f.name,
                        f.terms.len(),
                        e.terms.len(),
                        term(f.terms.get(t)),
                        term(e.terms.get(t))
                    ),
                ));
            }
        }
        Ok(())
    }

    /// The id the next rule will get.
    pub fn next_id(&self) -> u64 {
        self.next_id
    }

    /// Id of rule `index`.
    ///
    /// # Panics
    /// When `index` is out of bounds.
    pub fn id(&self, index: usize) -> RuleId {
        self.ids[index]
    }

    /// All ids, in rule order.
    pub fn ids(&self) -> &[RuleId] {
        &self.ids
    }

    /// Kind of rule `index`.
    ///
    /// # Panics
    /// When `index` is out of bounds.
    pub fn kind(&self, index: usize) -> RuleKind {
        self.kinds[index]
    }

    /// Change the kind of rule `index` (an expert rule replacing a corner, a merge result).
    ///
    /// # Panics
    /// When `index` is out of bounds.
    pub fn set_kind(&mut self, index: usize, kind: RuleKind) {
        self.kinds[index] = kind;
    }

    /// Coordinate columns, one per dimension.
    pub fn columns(&self) -> &[Vec<f64>] {
        &self.columns
    }

    /// Coordinate `k` of rule `index`.
    ///
    /// # Panics
    /// When `index` or `k` is out of bounds.
    pub fn coordinate(&self, index: usize, k: usize) -> f64 {
        self.columns[k][index]
    }

    /// Set coordinate `k` of rule `index`, clamped into the dimension's range.
    ///
    /// # Panics
    /// When `index` or `k` is out of bounds.
    pub fn set_coordinate(&mut self, index: usize, k: usize, x: f64) {
        let d = &self.dimensions[k];
        self.columns[k][index] = x.clamp(d.lo, d.hi);
    }

    /// The antecedent point of rule `index`.
    ///
    /// # Panics
    /// When `index` is out of bounds.
    pub fn antecedent(&self, index: usize) -> Vec<f64> {
        self.columns.iter().map(|c| c[index]).collect()
    }

    /// Consequents, in rule order.
    pub fn consequents(&self) -> &[f64] {
        &self.consequents
    }

    /// Consequents, in rule order, to change in place.
    pub fn consequents_mut(&mut self) -> &mut [f64] {
        &mut self.consequents
    }

    /// Consequent of rule `index`.
    ///
    /// # Panics
    /// When `index` is out of bounds.
    pub fn q(&self, index: usize) -> f64 {
        self.consequents[index]
    }

    /// Set the consequent of rule `index`.
    ///
    /// # Panics
    /// When `index` is out of bounds.
    pub fn set_q(&mut self, index: usize, q: f64) {
        self.consequents[index] = q;
    }

    /// The injected antecedent of an expert rule.
    ///
    /// # Panics
    /// When `index` is out of bounds.
    pub fn injected(&self, index: usize) -> Option<&[f64]> {
        self.injected[index].as_deref()
    }

    /// The consequent rule `index` was injected with (see [`Rule::injected_q`]).
    ///
    /// # Panics
    /// When `index` is out of bounds.
    pub fn injected_q(&self, index: usize) -> Option<f64> {
        self.injected_qs[index]
    }

    /// Set rule `index`'s consequent to `q` and the value it was injected with to `injected`:
    /// an expert rule in a Q-function that rose as a whole (`rules.optimistic_start`).
    ///
    /// # Panics
    /// When `index` is out of bounds.
    pub(crate) fn reinject(&mut self, index: usize, q: f64, injected: f64) {
        self.consequents[index] = q;
        self.injected_qs[index] = Some(injected);
    }

    /// Set the consequent rule `index` was injected with.
    ///
    /// # Panics
    /// When `index` is out of bounds.
    pub fn set_injected_q(&mut self, index: usize, q: Option<f64>) {
        self.injected_qs[index] = q;
    }

    /// Set the injected antecedent of rule `index`.
    ///
    /// # Panics
    /// When `index` is out of bounds.
    pub fn set_injected(&mut self, index: usize, injected: Option<Vec<f64>>) {
        self.injected[index] = injected;
    }

    /// Index of the rule with `id`.
    pub fn index_of(&self, id: RuleId) -> Option<usize> {
        self.ids.iter().position(|&i| i == id)
    }

    /// Index of the first rule whose antecedent is exactly `point`.
    pub fn find_exact(&self, point: &[f64]) -> Option<usize> {
        // A tight scan of the first column; only its matches look at the others.
        let (first, rest) = self.columns.split_first()?;
        let (&x0, tail) = point.split_first()?;
        first
            .iter()
            .enumerate()
            .filter(|&(_, &c)| c == x0)
            .map(|(i, _)| i)
            .find(|&i| rest.iter().zip(tail).all(|(c, &x)| c[i] == x))
    }

    /// The merges that absorbed an expert rule, in order: the lineage the validation report
    /// follows (an expert rule is absorbed only into an expert rule, eq. 28).
    pub fn merges(&self) -> &[MergeRecord] {
        &self.merges
    }

    /// How many merges absorbed a learned rule (counted, not logged).
    pub fn other_merges(&self) -> u64 {
        self.other_merges
    }

    /// Set the count of [`RuleBase::other_merges`] (as read from a file).
    pub fn set_other_merges(&mut self, count: u64) {
        self.other_merges = count;
    }

    /// Record a merge: logged when it absorbed an expert rule, counted otherwise.
    pub fn record_merge(&mut self, record: MergeRecord) {
        if record.absorbed.injected.is_some() {
            self.merges.push(record);
        } else {
            self.other_merges += 1;
        }
    }

    /// Replace the merge log (as read from a file).
    pub fn set_merges(&mut self, merges: Vec<MergeRecord>) {
        self.merges = merges;
    }

    /// Rule `index` as an owned [`Rule`].
    ///
    /// # Panics
    /// When `index` is out of bounds.
    pub fn rule(&self, index: usize) -> Rule {
        Rule {
            id: self.ids[index],
            kind: self.kinds[index],
            antecedent: self.antecedent(index),
            q: self.consequents[index],
            injected: self.injected[index].clone(),
            injected_q: self.injected_qs[index],
            reach: self.reaches[index].clone(),
        }
    }

    /// All rules, owned, in order.
    pub fn rules(&self) -> Vec<Rule> {
        (0..self.len()).map(|i| self.rule(i)).collect()
    }
}

/// A reach read from a file: one finite, non-negative half-width per state dimension.
fn check_reach(field: &str, reach: &[f64], states: usize) -> Result<(), RuleError> {
    if reach.len() != states {
        return Err(RuleError::invalid(field, format!("has {} half-widths, expected {states}", reach.len())));
    }
    if let Some(k) = reach.iter().position(|r| !(r.is_finite() && *r >= 0.0)) {
        return Err(RuleError::invalid(format!("{field}[{k}]"), format!("{} is not a finite width >= 0", reach[k])));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn dims() -> Vec<Dimension> {
        vec![
            Dimension::new("position", -1.5, 0.345),
            Dimension::new("velocity", -0.07, 0.07),
            Dimension::new("force", -1.0, 1.0),
        ]
    }

    #[test]
    fn corners_are_all_combinations() {
        let base = RuleBase::with_corners(dims()).unwrap();
        assert_eq!(base.len(), 8);
        assert_eq!(base.antecedent(0), vec![-1.5, -0.07, -1.0]);
        assert_eq!(base.antecedent(1), vec![-1.5, -0.07, 1.0]);
        assert_eq!(base.antecedent(7), vec![0.345, 0.07, 1.0]);
        assert!(base.consequents().iter().all(|&q| q == 0.0));
        assert!((0..8).all(|i| base.kind(i) == RuleKind::Corner));
        let ids: Vec<u64> = base.ids().iter().map(|i| i.0).collect();
        assert_eq!(ids, (1..=8).collect::<Vec<_>>());
    }

    #[test]
    fn push_rejects_out_of_range_and_nan() {
        let mut base = RuleBase::with_corners(dims()).unwrap();
        assert!(base.push(RuleKind::Learned, &[0.4, 0.0, 0.0], 0.0, None).is_err());
        assert!(base.push(RuleKind::Learned, &[0.0, 0.0], 0.0, None).is_err());
        assert!(base.push(RuleKind::Learned, &[0.0, 0.0, 0.0], f64::NAN, None).is_err());
        assert_eq!(base.len(), 8);
    }

    #[test]
    fn from_rules_checks_ids() {
        let base = RuleBase::with_corners(dims()).unwrap();
        let mut rules = base.rules();
        assert!(RuleBase::from_rules(dims(), rules.clone(), 9).is_ok());
        assert!(RuleBase::from_rules(dims(), rules.clone(), 8).is_err());
        rules[1].id = rules[0].id;
        assert!(RuleBase::from_rules(dims(), rules, 9).is_err());
    }

    #[test]
    fn corner_rules_are_bounded_before_they_are_made() {
        let dims = |n: usize| (0..n).map(|k| Dimension::new(format!("x{k}"), 0.0, 1.0)).collect::<Vec<_>>();
        assert_eq!(RuleBase::with_corners(dims(3)).unwrap().len(), 8);
        for n in [21, 63, 64, 100] {
            let e = RuleBase::with_corners(dims(n)).unwrap_err().to_string();
            assert!(e.contains(&format!("{n} dimensions make 2^{n} corner rules; at most 20")), "{e}");
        }
    }

    #[test]
    fn merges_of_learned_rules_are_counted_and_those_of_experts_logged() {
        let mut base = RuleBase::with_corners(dims()).unwrap();
        let record = |injected: Option<Vec<f64>>| MergeRecord {
            episode: 1,
            step: 1,
            survivor: RuleId(1),
            absorbed: Rule {
                id: RuleId(9),
                kind: if injected.is_some() { RuleKind::Expert } else { RuleKind::Learned },
                antecedent: vec![0.0, 0.0, 0.0],
                q: 0.0,
                injected,
                injected_q: None,
                reach: None,
            },
        };
        for _ in 0..1000 {
            base.record_merge(record(None));
        }
        base.record_merge(record(Some(vec![0.0, 0.0, 0.0])));
        assert_eq!((base.merges().len(), base.other_merges()), (1, 1000));
    }

    #[test]
    fn exhausted_ids_are_an_error_not_a_wrap() {
        let rules = RuleBase::with_corners(dims()).unwrap().rules();
        let mut base = RuleBase::from_rules(dims(), rules, u64::MAX).unwrap();
        let err = base.push(RuleKind::Learned, &[0.0, 0.0, 0.0], 0.0, None).unwrap_err();
        assert!(err.to_string().contains("exhausted"), "{err}");
        assert_eq!(base.len(), 8, "nothing was added");
        assert_eq!(base.next_id(), u64::MAX);
    }
}

use super::InjectionParams;
use crate::rules::{ExpertBase, RuleBase, RuleError, RuleId, RuleKind};

/// Inject expert rules (eq. 2) into `base` as Q rules (docs/design.md §5.2): antecedent = state and action,
/// `q = q_init` (the paper: `g_max`, the largest reward). A corner rule with the same
/// antecedent is replaced. Each injected rule remembers its injected antecedent.
///
/// Returns the ids of the injected rules, in the experts' order.
///
/// # Errors
/// [`RuleError::Invalid`] when a rule lies outside the ranges or `q_init` is not finite.
///
/// # Examples
/// ```
/// use hfriq::knowledge::inject;
/// use hfriq::rules::{Dimension, ExpertBase, ExpertRule, RuleBase, RuleKind};
/// let dims = vec![Dimension::new("x", -1.0, 1.0), Dimension::new("a", -1.0, 1.0)];
/// let mut base = RuleBase::with_corners(dims).unwrap();
/// let experts = ExpertBase { rules: vec![ExpertRule { state: vec![-1.0], action: 1.0, line: 1 }], allow_conflicts: false };
/// inject(&mut base, &experts, 1000.0).unwrap();
/// assert_eq!(base.len(), 4, "the expert rule replaced the corner (-1, 1)");
/// assert_eq!(base.kind(3), RuleKind::Expert);
/// assert_eq!(base.q(3), 1000.0);
/// ```
pub fn inject(base: &mut RuleBase, experts: &ExpertBase, q_init: f64) -> Result<Vec<RuleId>, RuleError> {
    inject_indexed(base, &mut PointIndex::of(base), experts, q_init)
}

/// [`inject`] with the points of `base` already indexed.
fn inject_indexed(
    base: &mut RuleBase,
    index: &mut PointIndex,
    experts: &ExpertBase,
    q_init: f64,
) -> Result<Vec<RuleId>, RuleError> {
    let mut ids = Vec::with_capacity(experts.rules.len());
    for rule in &experts.rules {
        let mut point = rule.state.clone();
        point.push(rule.action);
        index.take_corner_at(base, &point);
        let id = base.push(RuleKind::Expert, &point, q_init, Some(point.clone()))?;
        base.set_injected_q(base.len() - 1, Some(q_init));
        index.add(&point, id, RuleKind::Expert);
        ids.push(id);
    }
    Ok(ids)
}

/// [`inject`], then with `params.alternatives_q` a learned rule for each other action of
/// `actions` at each expert state, with that consequent (a corner rule there is replaced, any
/// other rule there is kept): the expert's preference of its action at its state. With a
/// `reach` (per state dimension, see [`RuleBase::reach`]) the injected rules speak only within
/// it of their state. Returns the ids of the expert rules.
///
/// # Errors
/// As [`inject`].
///
/// # Examples
/// ```
/// use hfriq::knowledge::{inject_with, InjectionParams};
/// use hfriq::rules::{Dimension, ExpertBase, ExpertRule, RuleBase, RuleKind};
/// let dims = vec![Dimension::new("x", -1.0, 1.0), Dimension::new("a", -1.0, 1.0)];
/// let mut base = RuleBase::with_corners(dims).unwrap();
/// let experts = ExpertBase { rules: vec![ExpertRule { state: vec![0.0], action: 1.0, line: 1 }], allow_conflicts: false };
/// let params = InjectionParams { alternatives_q: Some(-500.0), ..Default::default() };
/// inject_with(&mut base, &experts, 1000.0, &params, &[-1.0, 0.0, 1.0], None).unwrap();
/// assert_eq!(base.len(), 4 + 1 + 2, "the expert and its two alternatives");
/// let at = |a: f64| base.find_exact(&[0.0, a]).map(|i| (base.kind(i), base.q(i)));
/// assert_eq!(at(1.0), Some((RuleKind::Expert, 1000.0)));
/// assert_eq!(at(-1.0), Some((RuleKind::Learned, -500.0)));
/// ```
pub fn inject_with(
    base: &mut RuleBase,
    experts: &ExpertBase,
    q_init: f64,
    params: &InjectionParams,
    actions: &[f64],
    reach: Option<&[f64]>,
) -> Result<Vec<RuleId>, RuleError> {
    let mut index = PointIndex::of(base);
    let ids = inject_indexed(base, &mut index, experts, q_init)?;
    if let Some(reach) = reach {
        // The experts are the last rules pushed, in order (corners removed before them).
        let first = base.len() - ids.len();
        for i in first..base.len() {
            base.set_reach(i, Some(reach.to_vec()));
        }
    }
    let Some(q_other) = params.alternatives_q else { return Ok(ids) };
    for rule in &experts.rules {
        for &a in actions {
            let mut point = rule.state.clone();
            point.push(a);
            if index.take_corner_at(base, &point) {
                continue;
            }
            let id = base.push(RuleKind::Learned, &point, q_other, None)?;
            index.add(&point, id, RuleKind::Learned);
            if let Some(reach) = reach {
                base.set_reach(base.len() - 1, Some(reach.to_vec()));
            }
        }
    }
    Ok(ids)
}

/// The first rule at each point of a rule base, by id and kind, so that injecting n rules
/// looks each point up once instead of scanning the base (n² for large bases).
struct PointIndex(rustc_hash::FxHashMap<Vec<u64>, (RuleId, RuleKind)>);

impl PointIndex {
    fn key(point: &[f64]) -> Vec<u64> {
        // -0 and 0 are one point, as `RuleBase::find_exact` compares them.
        point.iter().map(|&x| if x == 0.0 { 0 } else { x.to_bits() }).collect()
    }

    fn of(base: &RuleBase) -> Self {
        let mut map = rustc_hash::FxHashMap::default();
        for i in 0..base.len() {
            map.entry(Self::key(&base.antecedent(i))).or_insert((base.id(i), base.kind(i)));
        }
        Self(map)
    }

    /// A rule pushed at `point` (after every rule already there).
    fn add(&mut self, point: &[f64], id: RuleId, kind: RuleKind) {
        self.0.entry(Self::key(point)).or_insert((id, kind));
    }

    /// Make room at exactly `point` for an injected rule: the first rule there, if a corner
    /// rule, is removed (an injected rule replaces it, docs/design.md §5.2). Returns whether
    /// another rule is there.
    fn take_corner_at(&mut self, base: &mut RuleBase, point: &[f64]) -> bool {
        let key = Self::key(point);
        match self.0.get(&key) {
            Some(&(id, RuleKind::Corner)) => {
                // Corners come first in a base, so this finds them at once.
                if let Some(i) = base.index_of(id) {
                    base.remove(i);
                }
                self.0.remove(&key);
                false
            }
            Some(_) => true,
            None => false,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rules::{Dimension, ExpertRule};

    /// Injection as a scan of the base for each point: what the index must agree with.
    fn by_scan(base: &mut RuleBase, experts: &ExpertBase, params: &InjectionParams, actions: &[f64]) {
        let take = |base: &mut RuleBase, point: &[f64]| match base.find_exact(point) {
            Some(i) if base.kind(i) == RuleKind::Corner => {
                base.remove(i);
                false
            }
            found => found.is_some(),
        };
        for rule in &experts.rules {
            let point: Vec<f64> = rule.state.iter().copied().chain([rule.action]).collect();
            take(base, &point);
            base.push(RuleKind::Expert, &point, 1000.0, Some(point.clone())).unwrap();
            base.set_injected_q(base.len() - 1, Some(1000.0));
        }
        for rule in &experts.rules {
            for &a in actions {
                let point: Vec<f64> = rule.state.iter().copied().chain([a]).collect();
                if !take(base, &point) {
                    base.push(RuleKind::Learned, &point, params.alternatives_q.unwrap(), None).unwrap();
                }
            }
        }
    }

    #[test]
    fn the_index_injects_as_a_scan_of_the_base_would() {
        let dims = vec![Dimension::new("x", -1.0, 1.0), Dimension::new("a", -1.0, 1.0)];
        let rule = |x: f64, a: f64| ExpertRule { state: vec![x], action: a, line: 0 };
        // A corner point, a rule given twice, -0 beside 0, and states that share alternatives.
        let experts = ExpertBase {
            rules: vec![
                rule(-1.0, 1.0),
                rule(0.5, 0.0),
                rule(0.5, 0.0),
                rule(-0.0, 1.0),
                rule(0.0, -1.0),
                rule(1.0, 1.0),
            ],
            allow_conflicts: true,
        };
        let params = InjectionParams { alternatives_q: Some(-500.0), ..Default::default() };
        let actions = [-1.0, 0.0, 1.0];
        let mut indexed = RuleBase::with_corners(dims.clone()).unwrap();
        inject_with(&mut indexed, &experts, 1000.0, &params, &actions, None).unwrap();
        let mut scanned = RuleBase::with_corners(dims).unwrap();
        by_scan(&mut scanned, &experts, &params, &actions);
        let points = |b: &RuleBase| (0..b.len()).map(|i| (b.kind(i), b.antecedent(i), b.q(i))).collect::<Vec<_>>();
        assert_eq!(points(&indexed), points(&scanned));
    }
}

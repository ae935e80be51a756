use super::InjectionParams;
use crate::knowledge::RuleEditor;
use crate::learn::{QFunction, Shift};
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

/// The most sweeps [`teach`] makes over the expert rules.
const TEACHING_SWEEPS: usize = 200;

/// Teach the expert rules to the rules of `q` without adding any ([`ExpertPlacement::Taught`],
/// docs/design.md §5.7): at each expert state `s` the interpolation is moved toward `q_init`
/// for the expert's action and, with `params.alternatives_q`, toward that value for every
/// other action of `actions`. Each taught expert is recorded in the base
/// ([`RuleBase::taught`]) for the validation report.
///
/// Each target in turn is met by the smallest change of the consequents that meets it (a
/// projection: rule `i` moves by `w_i (target - Q) / Σ w_j²`, the learner's own update with
/// the step that lands on the target), and no consequent leaves the range of the targets
/// and of the consequents before. The sweeps over the targets stop when none is off by more
/// than a millionth of its size, or after `TEACHING_SWEEPS` (200). Targets that the rules can
/// meet within that range are then all met, with the rules far from every expert state left
/// almost as they were; targets that ask for more (two experts close by with different
/// actions, where an unbounded fit would push neighbouring rules thousands apart) end in
/// between.
///
/// [`ExpertPlacement::Taught`]: super::ExpertPlacement::Taught
///
/// # Errors
/// [`RuleError`] when an expert state lies outside the ranges (or the universes).
pub fn teach(
    q: &mut QFunction,
    experts: &ExpertBase,
    q_init: f64,
    params: &InjectionParams,
    actions: &[f64],
) -> Result<(), RuleError> {
    let mut targets = Vec::new();
    for rule in &experts.rules {
        for &a in actions {
            let target = if a == rule.action { Some(q_init) } else { params.alternatives_q };
            if let Some(target) = target {
                targets.push((rule.state.iter().copied().chain([a]).collect::<Vec<f64>>(), target));
            }
        }
    }
    let (lo, hi) = targets
        .iter()
        .map(|t| t.1)
        .chain(q.base().consequents().iter().copied())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), x| (lo.min(x), hi.max(x)));
    for _ in 0..TEACHING_SWEEPS {
        let mut worst: f64 = 0.0;
        for (point, target) in &targets {
            let at = q.evaluate(point).map_err(|e| RuleError::invalid("expert state", e.to_string()))?;
            let off = target - at.value();
            worst = worst.max(off.abs() / target.abs().max(1.0));
            let weights = at.into_weights();
            let norm: f64 = weights.as_slice().iter().map(|w| w * w).sum();
            if norm > 0.0 && off != 0.0 {
                // Every value stays within [lo, hi], so none can stop being finite.
                let _ = q.update_with(&weights, usize::MAX, 0.0, Shift::Own { dq: off / norm });
                for (i, &w) in weights.as_slice().iter().enumerate() {
                    let qi = q.base().q(i);
                    if w > 0.0 && !(lo..=hi).contains(&qi) {
                        q.set_q(i, qi.clamp(lo, hi));
                    }
                }
            }
        }
        if worst <= 1e-6 {
            break;
        }
    }
    for rule in &experts.rules {
        let point: Vec<f64> = rule.state.iter().copied().chain([rule.action]).collect();
        let start = values_at(q, &rule.state, actions)?;
        q.record_taught(&point, q_init, start)?;
    }
    Ok(())
}

/// `Q(s, a)` at `state` for each of `actions`, as (action, value).
fn values_at(q: &mut QFunction, state: &[f64], actions: &[f64]) -> Result<Vec<(f64, f64)>, RuleError> {
    let values = q.action_values(state, actions).map_err(|e| RuleError::invalid("expert state", e.to_string()))?;
    Ok(actions.iter().copied().zip(values).collect())
}

/// Let the expert rules speak to `q` as advice ([`ExpertPlacement::Advised`], docs/design.md
/// §5.8): no rule is added and no value changed; each expert is recorded in the base
/// ([`RuleBase::taught`], with the value `Q(s, A)` had) and near its state its action takes
/// up to `bonus` more in the greedy choice, falling to 0 at `widths` away.
///
/// # Errors
/// [`RuleError::Invalid`] when an expert's state lies outside the ranges.
///
/// # Examples
/// ```
/// use hfriq::fri::{Five, ScalingFunction, VagueDimension, VagueMode};
/// use hfriq::knowledge::advise;
/// use hfriq::learn::QFunction;
/// use hfriq::rules::{Dimension, ExpertBase, ExpertRule, RuleBase};
/// let unit = ScalingFunction::constant(1.0).unwrap();
/// let dim = |k| VagueDimension::new(k, -1.0, 1.0, unit.clone(), VagueMode::Exact).unwrap();
/// let five = Five::new(vec![dim(0), dim(1)], 2.0).unwrap();
/// let dims = vec![Dimension::new("x", -1.0, 1.0), Dimension::new("a", -1.0, 1.0)];
/// let mut q = QFunction::new(RuleBase::with_corners(dims).unwrap(), five).unwrap();
/// let experts = ExpertBase { rules: vec![ExpertRule { state: vec![0.0], action: 1.0, line: 1 }], allow_conflicts: false };
/// assert_eq!(q.best_action(&[0.0], &[-1.0, 1.0]).unwrap().0, 0, "a tie goes to the first action");
/// advise(&mut q, &experts, 5.0, &[0.5], &[-1.0, 1.0]).unwrap();
/// assert_eq!(q.best_action(&[0.0], &[-1.0, 1.0]).unwrap(), (1, 0.0), "chosen with the bonus, worth its own value");
/// assert_eq!(q.best_action(&[0.9], &[-1.0, 1.0]).unwrap().0, 0, "out of its reach");
/// ```
pub fn advise(
    q: &mut QFunction,
    experts: &ExpertBase,
    bonus: f64,
    widths: &[f64],
    actions: &[f64],
) -> Result<(), RuleError> {
    for rule in &experts.rules {
        let point: Vec<f64> = rule.state.iter().copied().chain([rule.action]).collect();
        let value = q.value(&point).map_err(|e| RuleError::invalid("expert state", e.to_string()))?;
        let start = values_at(q, &rule.state, actions)?;
        q.record_taught(&point, value, start)?;
    }
    q.set_advice(Some(crate::rules::ExpertAdvice { bonus, widths: widths.to_vec() }));
    Ok(())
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

    /// The learner of gym-mountain-car's `friq-dense` (a rule at every grid point) and the
    /// environment's actions.
    fn dense_mountain_car() -> (QFunction, Vec<f64>) {
        let spec = crate::registry::make("gym-mountain-car").unwrap().spec().clone();
        let config = crate::registry::preset("friq-dense", &spec).unwrap().check_for(&spec).unwrap();
        (QFunction::new(config.corner_rule_base(), config.five().clone()).unwrap(), spec.actions)
    }

    #[test]
    fn teaching_meets_the_targets_without_adding_a_rule() {
        let (mut q, actions) = dense_mountain_car();
        let before = q.base().clone();
        // One state on the grid, one between grid points.
        let experts = ExpertBase {
            rules: vec![
                ExpertRule { state: vec![before.coordinate(0, 0), before.coordinate(0, 1)], action: 1.0, line: 1 },
                ExpertRule { state: vec![-0.52, 0.013], action: -1.0, line: 2 },
            ],
            allow_conflicts: false,
        };
        let params = InjectionParams { alternatives_q: Some(-100.0), ..Default::default() };
        teach(&mut q, &experts, -40.0, &params, &actions).unwrap();
        assert_eq!(q.base().len(), before.len(), "no rule is added");
        let value = |q: &mut QFunction, rule: &ExpertRule, a: f64| {
            q.value(&rule.state.iter().copied().chain([a]).collect::<Vec<f64>>()).unwrap()
        };
        // On a grid point the targets are met (200 sweeps meet them to a few hundredths).
        for &a in &actions {
            let target = if a == 1.0 { -40.0 } else { -100.0 };
            let v = value(&mut q, &experts.rules[0], a);
            assert!((v - target).abs() < 0.05, "{a}: {v}");
        }
        // Between grid points the range bounds the fit; the expert's action still leads by far.
        let own = value(&mut q, &experts.rules[1], -1.0);
        assert!((own + 40.0).abs() < 0.05, "{own}");
        for a in [0.0, 1.0] {
            let other = value(&mut q, &experts.rules[1], a);
            assert!(other < own - 50.0, "{a}: {other} against {own}");
        }
        let c = q.base().consequents();
        assert!(c.iter().all(|v| (-100.0..=-40.0).contains(v)), "values stay within the targets' range");
        let taught = q.base().taught();
        assert_eq!(taught.len(), 2);
        assert_eq!(taught[1].antecedent, vec![-0.52, 0.013, -1.0]);
        assert!(taught.iter().all(|t| t.id.0 >= before.next_id() && t.q == -40.0), "fresh ids: {taught:?}");
    }

    #[test]
    fn teaching_what_the_rules_already_say_changes_nothing() {
        let (mut q, actions) = dense_mountain_car();
        let before = q.base().consequents().to_vec();
        let experts = ExpertBase {
            rules: vec![ExpertRule { state: vec![-0.3, 0.01], action: 0.0, line: 1 }],
            allow_conflicts: false,
        };
        // Every rule starts at -40: an expert that asks for -40 everywhere asks for nothing.
        let params = InjectionParams { alternatives_q: Some(-40.0), ..Default::default() };
        teach(&mut q, &experts, -40.0, &params, &actions).unwrap();
        assert_eq!(q.base().consequents(), &before[..]);
    }

    #[test]
    fn contradicting_experts_end_in_between_within_the_range() {
        let (mut q, actions) = dense_mountain_car();
        let rule = |action: f64, line| ExpertRule { state: vec![-0.5, 0.0], action, line };
        let experts = ExpertBase { rules: vec![rule(1.0, 1), rule(-1.0, 2)], allow_conflicts: true };
        let params = InjectionParams { alternatives_q: Some(-100.0), ..Default::default() };
        teach(&mut q, &experts, -40.0, &params, &actions).unwrap();
        assert!(q.base().consequents().iter().all(|v| v.is_finite() && (-100.0..=-40.0).contains(v)));
    }
}

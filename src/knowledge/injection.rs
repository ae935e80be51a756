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
    let mut ids = Vec::with_capacity(experts.rules.len());
    for rule in &experts.rules {
        let mut point = rule.state.clone();
        point.push(rule.action);
        take_corner_at(base, &point);
        let id = base.push(RuleKind::Expert, &point, q_init, Some(point.clone()))?;
        base.set_injected_q(base.len() - 1, Some(q_init));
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
    let ids = inject(base, experts, q_init)?;
    let local = |base: &mut RuleBase, id: RuleId| {
        if let (Some(reach), Some(i)) = (reach, base.index_of(id)) {
            base.set_reach(i, Some(reach.to_vec()));
        }
    };
    for &id in &ids {
        local(base, id);
    }
    let Some(q_other) = params.alternatives_q else { return Ok(ids) };
    for rule in &experts.rules {
        for &a in actions {
            let mut point = rule.state.clone();
            point.push(a);
            if take_corner_at(base, &point) {
                continue;
            }
            let id = base.push(RuleKind::Learned, &point, q_other, None)?;
            local(base, id);
        }
    }
    Ok(ids)
}

/// Make room at exactly `point` for an injected rule: the first rule there, if a corner rule,
/// is removed (an injected rule replaces it, docs/design.md §5.2). Returns whether another rule is there.
fn take_corner_at(base: &mut RuleBase, point: &[f64]) -> bool {
    match base.find_exact(point) {
        Some(i) if base.kind(i) == RuleKind::Corner => {
            base.remove(i);
            false
        }
        Some(_) => true,
        None => false,
    }
}

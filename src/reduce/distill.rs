use crate::fri::FriError;
use crate::learn::QFunction;
use crate::rules::{ExpertBase, ExpertRule, RuleBase, RuleKind};

/// How distillation picks the action of a state.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum DistillBy {
    /// The greedy action of the interpolated Q-function at the state (the policy the rule
    /// base acts out).
    Greedy,
    /// The action of the rule with the largest q among the rules at exactly that state.
    RuleQ,
}

/// Distil a rule base into state → action expert rules: one rule for each distinct state of
/// its rules (in order of first appearance), with the action `by` picks. Corner rules' states
/// take part only with `include_corners`.
///
/// # Errors
/// [`FriError`] when a state lies outside the interpolator's universes.
///
/// # Examples
/// ```
/// use hfriq::fri::{Five, ScalingFunction, VagueDimension, VagueMode};
/// use hfriq::learn::QFunction;
/// use hfriq::reduce::{distill, DistillBy};
/// use hfriq::rules::{Dimension, RuleBase, RuleKind};
/// let dims = vec![Dimension::new("x", -1.0, 1.0), Dimension::new("a", -1.0, 1.0)];
/// let mut base = RuleBase::new(dims).unwrap();
/// base.push(RuleKind::Learned, &[0.5, -1.0], 3.0, None).unwrap();
/// base.push(RuleKind::Learned, &[0.5, 1.0], 7.0, None).unwrap();
/// let unit = ScalingFunction::constant(1.0).unwrap();
/// let five = Five::new((0..2).map(|k| VagueDimension::new(k, -1.0, 1.0, unit.clone(), VagueMode::Exact).unwrap()).collect(), 2.0).unwrap();
/// let mut q = QFunction::new(base, five).unwrap();
/// let experts = distill(&mut q, &[-1.0, 1.0], DistillBy::Greedy, false).unwrap();
/// assert_eq!(experts.rules.len(), 1);
/// assert_eq!((experts.rules[0].state.clone(), experts.rules[0].action), (vec![0.5], 1.0));
/// ```
pub fn distill(
    q: &mut QFunction,
    actions: &[f64],
    by: DistillBy,
    include_corners: bool,
) -> Result<ExpertBase, FriError> {
    let base: RuleBase = q.base().clone();
    let n_states = base.dimensions().len() - 1;
    let mut picked: Vec<(Vec<f64>, f64, f64)> = Vec::new(); // (state, action, q)
    for i in 0..base.len() {
        if base.kind(i) == RuleKind::Corner && !include_corners {
            continue;
        }
        let point = base.antecedent(i);
        let state = point[..n_states].to_vec();
        match (by, picked.iter_mut().find(|(s, _, _)| *s == state)) {
            (DistillBy::RuleQ, Some(entry)) if base.q(i) > entry.2 => *entry = (state, point[n_states], base.q(i)),
            (_, Some(_)) => {}
            (DistillBy::RuleQ, None) => picked.push((state, point[n_states], base.q(i))),
            (DistillBy::Greedy, None) => {
                let (a, value) = q.best_action(&state, actions)?;
                picked.push((state, actions[a], value));
            }
        }
    }
    Ok(ExpertBase {
        rules: picked.into_iter().map(|(state, action, _)| ExpertRule { state, action, line: 0 }).collect(),
        allow_conflicts: false,
    })
}

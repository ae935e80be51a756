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
/// take part only with `include_corners`. With [`DistillBy::Greedy`], a state where the
/// greedy action leads the next best by less than `min_margin` is left out (with a positive
/// margin, ties too): a state the learning never settled says nothing, and a dense base's
/// unvisited states would otherwise all speak for its first action.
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
/// let experts = distill(&mut q, &[-1.0, 1.0], DistillBy::Greedy, false, 0.0).unwrap();
/// assert_eq!(experts.rules.len(), 1);
/// assert_eq!((experts.rules[0].state.clone(), experts.rules[0].action), (vec![0.5], 1.0));
/// // Q(0.5, 1) = 7 leads Q(0.5, -1) = 3 by 4.
/// assert_eq!(distill(&mut q, &[-1.0, 1.0], DistillBy::Greedy, false, 4.0).unwrap().rules.len(), 1);
/// assert!(distill(&mut q, &[-1.0, 1.0], DistillBy::Greedy, false, 4.5).unwrap().rules.is_empty());
/// ```
pub fn distill(
    q: &mut QFunction,
    actions: &[f64],
    by: DistillBy,
    include_corners: bool,
    min_margin: f64,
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
                let (a, value, lead) = q.best_action_and_lead(&state, actions)?;
                if min_margin <= 0.0 || lead >= min_margin {
                    picked.push((state, actions[a], value));
                }
            }
        }
    }
    Ok(ExpertBase {
        rules: picked.into_iter().map(|(state, action, _)| ExpertRule { state, action, line: 0 }).collect(),
        allow_conflicts: false,
    })
}

/// The margin `hfriq distill` leaves states out below by default: a hundredth of the range of
/// `base`'s consequents (0 when they are all one value).
///
/// # Examples
/// ```
/// use hfriq::reduce::default_min_margin;
/// use hfriq::rules::{Dimension, RuleBase, RuleKind};
/// let mut base = RuleBase::new(vec![Dimension::new("x", -1.0, 1.0), Dimension::new("a", -1.0, 1.0)]).unwrap();
/// base.push(RuleKind::Learned, &[0.5, -1.0], -40.0, None).unwrap();
/// base.push(RuleKind::Learned, &[0.5, 1.0], 60.0, None).unwrap();
/// assert_eq!(default_min_margin(&base), 1.0);
/// ```
pub fn default_min_margin(base: &RuleBase) -> f64 {
    let (lo, hi) =
        base.consequents().iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &q| (lo.min(q), hi.max(q)));
    if hi > lo { (hi - lo) / 100.0 } else { 0.0 }
}

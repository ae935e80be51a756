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
    match hi - lo {
        span if span.is_finite() && span > 0.0 => span / 100.0,
        // A span of values near the ends of f64 overflows: each end scaled first.
        span if span > 0.0 => hi / 100.0 - lo / 100.0,
        _ => 0.0,
    }
}

/// The states of a lattice `refine` times finer than the rules' own: along each state
/// dimension, the distinct coordinates of `base`'s rules (corner rules' with
/// `include_corners`), each gap between neighbours cut into `refine` equal parts; every
/// combination, the first dimension varying slowest. On a grid base with `refine = 1` these
/// are the grid's states. Between the grid's states the greedy action follows the
/// interpolated values, and a finer lattice keeps more of that policy: on Pendulum, where an
/// advising expert speaks within one grid step, the rule states alone are too coarse to
/// balance (docs/results.md, *Expert rules as advice*).
///
/// # Errors
/// [`DistillError::ZeroRefine`] when `refine` is 0, [`DistillError::TooManyStates`] when the
/// lattice would hold more than `max_states` states.
///
/// # Examples
/// ```
/// use hfriq::reduce::lattice_states;
/// use hfriq::rules::{Dimension, RuleBase, RuleKind};
/// let dims = vec![Dimension::new("x", -1.0, 1.0), Dimension::new("y", -1.0, 1.0), Dimension::new("a", -1.0, 1.0)];
/// let mut base = RuleBase::new(dims).unwrap();
/// base.push(RuleKind::Learned, &[0.0, 0.0, 1.0], 1.0, None).unwrap();
/// base.push(RuleKind::Learned, &[1.0, 0.5, 1.0], 1.0, None).unwrap();
/// let states = lattice_states(&base, 2, false, 100).unwrap();
/// assert_eq!(states.len(), 9);
/// assert_eq!(states[1], vec![0.0, 0.25]);
/// assert!(lattice_states(&base, 2, false, 8).is_err(), "more than 8 states");
/// ```
pub fn lattice_states(
    base: &RuleBase,
    refine: usize,
    include_corners: bool,
    max_states: usize,
) -> Result<Vec<Vec<f64>>, DistillError> {
    if refine == 0 {
        return Err(DistillError::ZeroRefine);
    }
    let n_states = base.dimensions().len().saturating_sub(1);
    let coordinates: Vec<Vec<f64>> = (0..n_states)
        .map(|k| {
            let mut points: Vec<f64> = (0..base.len())
                .filter(|&i| include_corners || base.kind(i) != RuleKind::Corner)
                .map(|i| base.coordinate(i, k))
                .collect();
            points.sort_by(f64::total_cmp);
            points.dedup();
            points
        })
        .collect();
    // Counted before anything is built, so that a huge `refine` fails instead of filling memory.
    let count = coordinates.iter().try_fold(1usize, |n, points| match points.len() {
        0 => Some(0),
        len => (len - 1).checked_mul(refine)?.checked_add(1)?.checked_mul(n),
    });
    match count {
        Some(n) if n <= max_states => {}
        _ => return Err(DistillError::TooManyStates { max: max_states }),
    }
    let axes: Vec<Vec<f64>> = coordinates
        .into_iter()
        .map(|points| {
            let mut axis = Vec::with_capacity((points.len().saturating_sub(1)) * refine + 1);
            for pair in points.windows(2) {
                let step = (pair[1] - pair[0]) / refine as f64;
                axis.extend((0..refine).map(|j| if j == 0 { pair[0] } else { pair[0] + step * j as f64 }));
            }
            axis.extend(points.last());
            axis
        })
        .collect();
    let mut states: Vec<Vec<f64>> = vec![Vec::with_capacity(n_states)];
    for axis in &axes {
        states = states
            .into_iter()
            .flat_map(|prefix| {
                axis.iter().map(move |&x| {
                    let mut state = prefix.clone();
                    state.push(x);
                    state
                })
            })
            .collect();
    }
    Ok(states)
}

/// Distil `q` at the given `states`: at each, the greedy action of the interpolated
/// Q-function, where it leads the next best by at least `min_margin` (see [`distill`]).
///
/// # Errors
/// [`FriError`] when a state lies outside the interpolator's universes or has not one
/// coordinate per state dimension.
///
/// # Examples
/// ```
/// use hfriq::fri::{Five, ScalingFunction, VagueDimension, VagueMode};
/// use hfriq::learn::QFunction;
/// use hfriq::reduce::distill_at;
/// use hfriq::rules::{Dimension, RuleBase, RuleKind};
/// let dims = vec![Dimension::new("x", -1.0, 1.0), Dimension::new("a", -1.0, 1.0)];
/// let mut base = RuleBase::new(dims).unwrap();
/// base.push(RuleKind::Learned, &[-1.0, 1.0], 0.0, None).unwrap();
/// base.push(RuleKind::Learned, &[1.0, 1.0], 10.0, None).unwrap();
/// base.push(RuleKind::Learned, &[-1.0, -1.0], 5.0, None).unwrap();
/// base.push(RuleKind::Learned, &[1.0, -1.0], 5.0, None).unwrap();
/// let unit = ScalingFunction::constant(1.0).unwrap();
/// let five = Five::new((0..2).map(|k| VagueDimension::new(k, -1.0, 1.0, unit.clone(), VagueMode::Exact).unwrap()).collect(), 2.0).unwrap();
/// let mut q = QFunction::new(base, five).unwrap();
/// let experts = distill_at(&mut q, &[vec![-1.0], vec![0.9]], &[-1.0, 1.0], 1.0).unwrap();
/// let actions: Vec<f64> = experts.rules.iter().map(|r| r.action).collect();
/// assert_eq!(actions, [-1.0, 1.0]);
/// ```
pub fn distill_at(
    q: &mut QFunction,
    states: &[Vec<f64>],
    actions: &[f64],
    min_margin: f64,
) -> Result<ExpertBase, FriError> {
    let mut rules = Vec::new();
    for state in states {
        let (a, _, lead) = q.best_action_and_lead(state, actions)?;
        if min_margin <= 0.0 || lead >= min_margin {
            rules.push(ExpertRule { state: state.clone(), action: actions[a], line: 0 });
        }
    }
    Ok(ExpertBase { rules, allow_conflicts: false })
}

/// Why a lattice for [`distill_at`] cannot be made.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum DistillError {
    /// A lattice must refine by at least 1.
    #[error("refine must be at least 1")]
    ZeroRefine,
    /// The lattice would be larger than allowed.
    #[error("the lattice would hold more than {max} states")]
    TooManyStates {
        /// The most states allowed.
        max: usize,
    },
}

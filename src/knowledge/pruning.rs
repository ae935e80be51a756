use super::{PruningParams, RuleEditor};
use crate::fri::{Five, FriError};
use crate::rules::{RuleBase, RuleKind};

/// The squared scaled distances from every point of `states` × `actions` (states major) to
/// every rule of `base`, a row per point: computed once, since pruning only removes rules.
fn distances(base: &RuleBase, five: &Five, states: &[Vec<f64>], actions: &[f64]) -> Result<Vec<Vec<f64>>, FriError> {
    let scaled = five.scale_columns(base.columns())?;
    let mut point = Vec::new();
    let mut scaled_point = vec![0.0; five.dims().len()];
    let mut rows = Vec::with_capacity(states.len() * actions.len());
    for s in states {
        for &a in actions {
            point.clear();
            point.extend_from_slice(s);
            point.push(a);
            five.scale_point(&point, &mut scaled_point)?;
            let mut row = Vec::new();
            five.squared_distances(&scaled_point, &scaled, &mut row);
            base.mask_out_of_reach(s, &mut row);
            rows.push(row);
        }
    }
    Ok(rows)
}

/// The rules `active` without `skip`, as the conclusion at each point sees them.
struct Table<'a> {
    five: &'a Five,
    d2: &'a [Vec<f64>],
    q: &'a [f64],
    actions: usize,
    row: Vec<f64>,
    qs: Vec<f64>,
}

impl Table<'_> {
    /// Q at point `p` over the rules `active` but `skip`.
    fn value(&mut self, p: usize, active: &[usize], skip: Option<usize>) -> Result<f64, FriError> {
        self.row.clear();
        self.qs.clear();
        for &j in active.iter().filter(|&&j| Some(j) != skip) {
            self.row.push(self.d2[p][j]);
            self.qs.push(self.q[j]);
        }
        Ok(self.five.conclude(&self.row, &self.qs)?.value)
    }

    /// Whether, without `skip`, every greedy action is `greedy` and every value within
    /// `tolerance[p]` of `values` (point `p`, states major); stops at the first state that
    /// differs.
    fn keeps(
        &mut self,
        active: &[usize],
        skip: usize,
        values: &[f64],
        greedy: &[usize],
        tolerance: &[f64],
    ) -> Result<bool, FriError> {
        let mut state_values = vec![0.0; self.actions];
        for (s, &g) in greedy.iter().enumerate() {
            for (j, v) in state_values.iter_mut().enumerate() {
                let p = s * self.actions + j;
                *v = self.value(p, active, Some(skip))?;
                if (*v - values[p]).abs() > tolerance[p] {
                    return Ok(false);
                }
            }
            if argmax(&state_values) != g {
                return Ok(false);
            }
        }
        Ok(true)
    }
}

/// The index of the largest value (ties to the first, as the greedy action selection breaks
/// them).
pub(super) fn argmax(values: &[f64]) -> usize {
    let mut best: Option<(usize, f64)> = None;
    for (j, &v) in values.iter().enumerate() {
        if best.is_none_or(|(_, b)| v > b) {
            best = Some((j, v));
        }
    }
    best.map_or(0, |(j, _)| j)
}

/// Remove the redundant learned rules of `editor` (see [`PruningParams`]), newest first, each
/// judged on the base as the removals before it left it: without the rule, the greedy action
/// at every one of `states` is the same and no Q value at `states` × `actions` moves by more
/// than `params.q_tolerance` from what it was before any removal (`params.path_tolerance` at
/// the states whose `visited` flag is set). Returns the indices removed, each as it was at
/// its removal.
///
/// # Errors
/// [`FriError`] when a state lies outside the interpolator's universes.
///
/// # Examples
/// ```
/// use hfriq::fri::{Five, ScalingFunction, VagueDimension, VagueMode};
/// use hfriq::knowledge::{prune_redundant, PruningParams};
/// use hfriq::learn::QFunction;
/// use hfriq::rules::{Dimension, RuleBase, RuleKind};
/// let unit = ScalingFunction::constant(1.0).unwrap();
/// let dim = |k| VagueDimension::new(k, 0.0, 1.0, unit.clone(), VagueMode::Exact).unwrap();
/// let five = Five::new(vec![dim(0), dim(1)], 2.0).unwrap();
/// let mut base = RuleBase::with_corners(vec![Dimension::new("x", 0.0, 1.0), Dimension::new("a", 0.0, 1.0)]).unwrap();
/// // A learned rule that says what the corners already say, and one that matters.
/// base.push(RuleKind::Learned, &[0.5, 0.0], 0.0, None).unwrap();
/// base.push(RuleKind::Learned, &[0.5, 1.0], 100.0, None).unwrap();
/// let mut q = QFunction::new(base, five.clone()).unwrap();
/// let states = vec![vec![0.0], vec![0.5], vec![1.0]];
/// // Without the first, Q(0.5, 0) is about 9.4 instead of 0; the second holds a value of its own.
/// let params = PruningParams { q_tolerance: 20.0, path_tolerance: 1.0, ..PruningParams::default() };
/// let removed = prune_redundant(&mut q, &five, &states, &[false; 3], &[0.0, 1.0], &params).unwrap();
/// assert_eq!(removed, vec![4], "the rule at (0.5, 0) goes; the one at (0.5, 1) stays");
/// ```
pub fn prune_redundant<E: RuleEditor + ?Sized>(
    editor: &mut E,
    five: &Five,
    states: &[Vec<f64>],
    visited: &[bool],
    actions: &[f64],
    params: &PruningParams,
) -> Result<Vec<usize>, FriError> {
    let bound = |s: usize, _greedy: bool| {
        if visited.get(s).copied().unwrap_or(false) { params.path_tolerance } else { params.q_tolerance }
    };
    prune_learned(editor, five, states, actions, bound)
}

/// Remove the learned rules of `editor` that the policy does not need, once learning is over:
/// a rule goes when, without it, the greedy action at every one of `states` is the same and
/// its value moves by at most `tolerance` from what it was before any removal; the other
/// actions' values are free below it. Returns the indices removed, as [`prune_redundant`].
///
/// # Errors
/// [`FriError`] when a state lies outside the interpolator's universes.
///
/// # Examples
/// ```
/// use hfriq::fri::{Five, ScalingFunction, VagueDimension, VagueMode};
/// use hfriq::knowledge::{prune_redundant, prune_to_policy, PruningParams};
/// use hfriq::learn::QFunction;
/// use hfriq::rules::{Dimension, RuleBase, RuleKind};
/// let unit = ScalingFunction::constant(1.0).unwrap();
/// let dim = |k| VagueDimension::new(k, 0.0, 1.0, unit.clone(), VagueMode::Exact).unwrap();
/// let five = Five::new(vec![dim(0), dim(1)], 2.0).unwrap();
/// let mut base = RuleBase::with_corners(vec![Dimension::new("x", 0.0, 1.0), Dimension::new("a", 0.0, 1.0)]).unwrap();
/// // At x = 0.5, action 1 is the better one, held by a rule; action 0's rule only pushes
/// // the worse action's value down.
/// base.push(RuleKind::Learned, &[0.5, 1.0], 100.0, None).unwrap();
/// base.push(RuleKind::Learned, &[0.5, 0.0], -100.0, None).unwrap();
/// let (states, actions) = (vec![vec![0.0], vec![0.5], vec![1.0]], [0.0, 1.0]);
/// let mut q = QFunction::new(base.clone(), five.clone()).unwrap();
/// let params = PruningParams { q_tolerance: 20.0, path_tolerance: 1.0, ..PruningParams::default() };
/// assert!(prune_redundant(&mut q, &five, &states, &[false; 3], &actions, &params).unwrap().is_empty());
/// let mut q = QFunction::new(base, five.clone()).unwrap();
/// assert_eq!(prune_to_policy(&mut q, &five, &states, &actions, 20.0).unwrap(), vec![5]);
/// ```
pub fn prune_to_policy<E: RuleEditor + ?Sized>(
    editor: &mut E,
    five: &Five,
    states: &[Vec<f64>],
    actions: &[f64],
    tolerance: f64,
) -> Result<Vec<usize>, FriError> {
    prune_learned(editor, five, states, actions, |_, greedy| if greedy { tolerance } else { f64::INFINITY })
}

/// Remove learned rules newest first, each judged on the base the removals before it left:
/// without it, every greedy action is the same and the value at each point moves by at most
/// `bound(state, is_greedy_action)`.
fn prune_learned<E: RuleEditor + ?Sized>(
    editor: &mut E,
    five: &Five,
    states: &[Vec<f64>],
    actions: &[f64],
    bound: impl Fn(usize, bool) -> f64,
) -> Result<Vec<usize>, FriError> {
    if states.is_empty() || actions.is_empty() {
        return Ok(Vec::new());
    }
    let base = editor.base();
    let d2 = distances(base, five, states, actions)?;
    let mut table =
        Table { five, d2: &d2, q: base.consequents(), actions: actions.len(), row: Vec::new(), qs: Vec::new() };
    let mut active: Vec<usize> = (0..base.len()).collect();
    let values = (0..d2.len()).map(|p| table.value(p, &active, None)).collect::<Result<Vec<_>, _>>()?;
    let greedy: Vec<usize> = values.chunks(actions.len()).map(argmax).collect();
    let tolerance: Vec<f64> =
        (0..values.len()).map(|p| bound(p / actions.len(), greedy[p / actions.len()] == p % actions.len())).collect();
    let mut gone = Vec::new();
    for i in (0..base.len()).rev() {
        if base.kind(i) == RuleKind::Learned && table.keeps(&active, i, &values, &greedy, &tolerance)? {
            active.retain(|&j| j != i);
            gone.push(i);
        }
    }
    // Descending indices: each is still where it was when it was judged.
    for &i in &gone {
        editor.remove(i);
    }
    Ok(gone)
}

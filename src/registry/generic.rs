//! The presets of an environment hfriq does not ship (a Gymnasium environment driven from
//! Python): `friq`, what the `gym-*` presets share, over the environment's own bounds; and
//! `friq-dense`, the same from a grid of rules with traces, as the `gym-*` tasks learn by
//! default.

use super::gym_shapes::{Dense, dense};
use crate::env::EnvSpec;
use crate::knowledge::InjectionParams;
use crate::learn::{
    ConsequentUpdate, EpisodeParams, FriqParams, Insertion, InsertionParams, InterpolationParams, RuleBaseParams,
    UniverseParams, UpdateParams,
};
use crate::rules::Dimension;
use crate::run::{Convergence, LearnError};

/// Episode length when the environment sets no time limit.
const DEFAULT_MAX_STEPS: usize = 1000;

/// The `friq` preset of any environment with finite observation bounds and at least two
/// actions: universes over the bounds, exact FIVE with every dimension scaled to unit length,
/// a new rule where no rule lies within 1/20 of a range in every dimension (`dQ` beyond ±1),
/// eq. 4 updates of the rules with weight above 0.05, alpha 0.3, gamma 0.99, a terminal state
/// worth 0, greedy actions from corner rules at q = 0, episodes of the environment's time
/// limit (1000 steps without one), at most 1000 of them, and no stop test (its
/// `convergence.min_reward` is the largest number; set one to stop early).
///
/// Each state dimension has the terms `LOW`, `MIDDLE` and `HIGH` (its bounds and their
/// middle); the action dimension a term `A<i>` for action `i`.
///
/// # Errors
/// [`LearnError::InvalidParameter`] naming `observation[k]` for a bound that is not finite or
/// a dimension without width, or `actions` for fewer than two actions.
///
/// # Examples
/// ```
/// use hfriq::env::{ActionSpace, EnvSpec, ObservationDim, Terminal};
/// let spec = EnvSpec {
///     name: "my-env".into(),
///     observation: vec![ObservationDim::new("x", -1.0, 1.0), ObservationDim::new("v", -2.0, 2.0)],
///     action_name: "push".into(),
///     actions: vec![0.0, 1.0],
///     action_space: ActionSpace::Discrete,
///     terminal: Terminal::Goal,
///     time_limit: Some(200),
///     reward_scale: 200.0,
/// };
/// let params = hfriq::registry::generic(&spec).unwrap();
/// assert_eq!(params.episode.max_steps, 200);
/// assert!(params.clone().check_for(&spec).is_ok());
/// let mut unbounded = spec.clone();
/// unbounded.observation[1].hi = f64::INFINITY;
/// assert!(hfriq::registry::generic(&unbounded).unwrap_err().to_string().starts_with("observation[1] (v)"));
/// ```
pub fn generic(spec: &EnvSpec) -> Result<FriqParams, LearnError> {
    let mut dimensions = Vec::with_capacity(spec.observation.len() + 1);
    for (k, o) in spec.observation.iter().enumerate() {
        if !(o.lo.is_finite() && o.hi.is_finite() && o.lo < o.hi) {
            return Err(LearnError::InvalidParameter {
                field: format!("observation[{k}] ({})", o.name),
                reason: format!("bounds [{}, {}] must be finite with lo < hi: give finite bounds for it", o.lo, o.hi),
            });
        }
        let middle = (o.lo + o.hi) / 2.0;
        dimensions
            .push(Dimension::new(&o.name, o.lo, o.hi).with_terms(&["LOW", "MIDDLE", "HIGH"], &[o.lo, middle, o.hi]));
    }
    let mut actions = spec.actions.clone();
    actions.sort_by(f64::total_cmp);
    if actions.len() < 2 || actions.iter().any(|a| !a.is_finite()) || actions.windows(2).any(|w| w[0] == w[1]) {
        return Err(LearnError::InvalidParameter {
            field: "actions".into(),
            reason: format!("{:?}: FRIQ needs at least two distinct finite action values", spec.actions),
        });
    }
    let names: Vec<String> = (0..spec.actions.len()).map(|i| format!("A{i}")).collect();
    let name_refs: Vec<&str> = names.iter().map(String::as_str).collect();
    let (lo, hi) = (actions[0], actions[actions.len() - 1]);
    let mut action = Dimension::new(&spec.action_name, lo, hi).with_terms(&name_refs, &spec.actions);
    action.terms.sort_by(|a, b| a.value.total_cmp(&b.value));
    dimensions.push(action);
    let universes = dimensions
        .iter()
        .map(|d| UniverseParams { lo: d.lo, hi: d.hi, sampled_step: None, scaling: vec![(d.lo, 1.0 / d.length())] })
        .collect();
    let n = dimensions.len();
    Ok(FriqParams {
        episode: EpisodeParams {
            max_steps: spec.time_limit.unwrap_or(DEFAULT_MAX_STEPS),
            max_episodes: 1000,
            epsilon: 0.0,
            observation_grid: None,
            quantise_start: false,
            clip_observations: true,
            quantise_observations: true,
        },
        interpolation: InterpolationParams { lambda: None, universes },
        rules: RuleBaseParams {
            corners: dimensions.iter().map(|d| (d.lo, d.hi)).collect(),
            dimensions,
            initial_q: 0.0,
            grid_start: false,
            optimistic_start: false,
        },
        update: UpdateParams {
            alpha: 0.3,
            gamma: 0.99,
            rule: ConsequentUpdate::Eq4,
            weight_threshold: 0.05,
            update_limit: false,
            zero_terminal_value: true,
            trace_decay: 0.0,
            max_target: None,
            alpha_halved_after: None,
            max_td_error: None,
        },
        insertion: InsertionParams {
            dq_upper: 1.0,
            dq_lower: -1.0,
            test: Insertion::Distance { rates: vec![20.0; n] },
            max_rules: None,
        },
        tuning: None,
        merging: None,
        pruning: None,
        optimised: None,
        injection: InjectionParams::default(),
        convergence: Convergence::MeanReward { window: 20, min_reward: f64::MAX, greedy_episodes: 0 },
    })
}

/// Rules [`generic_dense`] aims at: its grid states times the actions is the largest at most
/// this (the Gymnasium tasks' `friq-dense` bases have 270 to 675).
const DENSE_RULES: f64 = 768.0;

/// Whether [`generic_dense`]'s coarsest grid (2 points a state dimension) keeps within its
/// rules: the default of an environment hfriq does not ship is `friq-dense` where it does,
/// else `friq` (whose base grows only where the agent goes).
pub(super) fn dense_fits(spec: &EnvSpec) -> bool {
    2f64.powi(spec.observation.len() as i32) * spec.actions.len() as f64 <= DENSE_RULES
}

/// The `friq-dense` preset of any environment [`generic`] takes: [`generic`] from a rule at
/// every point of an even grid over the bounds for every action, `n` points per state
/// dimension for the largest `n` (2 to 9) with `n^d` rules per action at most 768 in all
/// (Mountain car's two dimensions and three actions: 9, cart-pole's four and two: 4,
/// Pendulum's three and three: 6, Acrobot's six: 2), and no rule added between the grid
/// points (the insertion test on the grid). Every rule starts at q = 0 and rises with the
/// first positive reward to what the rewards allow (`rules.optimistic_start`), so that the
/// greedy policy tries what it has not whether the environment pays or costs; alpha 0.5,
/// gamma 0.995, traces of decay 0.9 over every rule with a weight, and adjacent actions 5
/// apart in the vague environment (so that a rule of another action takes little weight in
/// `Q(s, a)`). docs/design.md §13.1 measures it against `friq` on the four Gymnasium tasks
/// given as unknown environments (`examples/generic_presets.rs`).
///
/// # Errors
/// As [`generic`].
///
/// # Examples
/// ```
/// use hfriq::env::{ActionSpace, EnvSpec, ObservationDim, Terminal};
/// let spec = EnvSpec {
///     name: "my-env".into(),
///     observation: vec![ObservationDim::new("x", -1.0, 1.0), ObservationDim::new("v", -2.0, 2.0)],
///     action_name: "push".into(),
///     actions: vec![0.0, 1.0],
///     action_space: ActionSpace::Discrete,
///     terminal: Terminal::Goal,
///     time_limit: Some(200),
///     reward_scale: 200.0,
/// };
/// let params = hfriq::registry::generic_dense(&spec).unwrap();
/// let grid = params.episode.observation_grid.as_ref().unwrap();
/// assert_eq!(grid.iter().map(|g| g.points.len()).collect::<Vec<_>>(), [9, 9]);
/// let config = params.check_for(&spec).unwrap();
/// assert_eq!(config.corner_rule_base().len(), 9 * 9 * 2, "a rule at every grid state for every action");
/// ```
pub fn generic_dense(spec: &EnvSpec) -> Result<FriqParams, LearnError> {
    let mut base = generic(spec)?;
    // The grid's test: every grid point has its rules, so none is added between them (a rule
    // there would take its action's whole weight around it and flatten the values).
    base.insertion.test = Insertion::Grid;
    base.update.gamma = 0.995;
    base.rules.optimistic_start = true;
    let d = spec.observation.len();
    let states = DENSE_RULES / spec.actions.len() as f64;
    let per_dimension = (2..=9usize).rev().find(|&n| (n as f64).powi(d as i32) <= states).unwrap_or(2);
    let mut actions = spec.actions.clone();
    actions.sort_by(f64::total_cmp);
    let closest = actions.windows(2).map(|w| w[1] - w[0]).fold(f64::INFINITY, f64::min);
    Ok(dense(
        base,
        Dense {
            counts: vec![per_dimension; d],
            alpha: 0.5,
            trace_decay: 0.9,
            weight_threshold: 0.0,
            initial_q: 0.0,
            action_scaling: Some(5.0 / closest),
            lambda: None,
            injection: InjectionParams::default(),
        },
    ))
}

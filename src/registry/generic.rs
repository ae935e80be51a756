//! The preset `friq` of an environment hfriq does not ship (a Gymnasium environment driven
//! from Python): what the `gym-*` presets share, over the environment's own bounds.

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

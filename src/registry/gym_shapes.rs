//! What the Gymnasium environments' presets are built from. `friq`: universes from the
//! observation bounds (finite bounds where Gymnasium has none), Shepard interpolation in the
//! exact continuous mode with every dimension scaled to unit length, textbook Q-learning
//! targets (a terminal state is worth 0), optimistic corner rules, and a stop test at the
//! return that counts as solving the task. `friq-dense`: the same from a grid of rules, with
//! traces (docs/design.md §10, §13).

use crate::knowledge::{AdviceParams, ExpertPlacement, InjectionParams};
use crate::learn::{
    ConsequentUpdate, EpisodeParams, FriqParams, Insertion, InsertionParams, InterpolationParams, RuleBaseParams,
    UniverseParams, UpdateParams,
};
use crate::rules::Dimension;
use crate::run::{Convergence, GridParams};

/// One dimension of a preset: its name, bounds and linguistic terms for expert files.
pub(super) struct Axis {
    name: &'static str,
    lo: f64,
    hi: f64,
    terms: &'static [(&'static str, f64)],
}

pub(super) const fn axis(name: &'static str, lo: f64, hi: f64, terms: &'static [(&'static str, f64)]) -> Axis {
    Axis { name, lo, hi, terms }
}

/// What differs between the environments' presets.
pub(super) struct Shape {
    pub axes: Vec<Axis>,
    /// Observation grid points per state dimension (evenly spaced over the bounds), or none.
    pub grid: Option<Vec<usize>>,
    pub alpha: f64,
    pub gamma: f64,
    pub max_steps: usize,
    pub max_episodes: usize,
    pub epsilon: f64,
    pub initial_q: f64,
    pub dq: (f64, f64),
    pub insertion_rate: f64,
    /// The stop test: the mean reward of the last `window` episodes above `min_reward`.
    pub min_reward: f64,
    pub window: usize,
}

pub(super) fn evenly(lo: f64, hi: f64, n: usize) -> GridParams {
    let step = (hi - lo) / (n - 1) as f64;
    GridParams::nearest((0..n).map(|i| if i + 1 == n { hi } else { lo + step * i as f64 }).collect(), step)
}

pub(super) fn build(shape: Shape) -> FriqParams {
    let dimensions: Vec<Dimension> = shape
        .axes
        .iter()
        .map(|a| {
            let (names, values): (Vec<&str>, Vec<f64>) = a.terms.iter().copied().unzip();
            Dimension::new(a.name, a.lo, a.hi).with_terms(&names, &values)
        })
        .collect();
    let universes = shape
        .axes
        .iter()
        .map(|a| UniverseParams { lo: a.lo, hi: a.hi, sampled_step: None, scaling: vec![(a.lo, 1.0 / (a.hi - a.lo))] })
        .collect();
    let states = shape.axes.len() - 1;
    let observation_grid = shape
        .grid
        .as_ref()
        .map(|counts| shape.axes[..states].iter().zip(counts).map(|(a, &n)| evenly(a.lo, a.hi, n)).collect());
    let insertion = if observation_grid.is_some() {
        Insertion::Grid
    } else {
        Insertion::Distance { rates: vec![shape.insertion_rate; shape.axes.len()] }
    };
    FriqParams {
        episode: EpisodeParams {
            max_steps: shape.max_steps,
            max_episodes: shape.max_episodes,
            epsilon: shape.epsilon,
            observation_grid,
            quantise_start: true,
            clip_observations: true,
            quantise_observations: true,
        },
        interpolation: InterpolationParams { lambda: None, universes },
        rules: RuleBaseParams {
            corners: shape.axes.iter().map(|a| (a.lo, a.hi)).collect(),
            dimensions,
            initial_q: shape.initial_q,
            grid_start: false,
            optimistic_start: false,
        },
        update: UpdateParams {
            alpha: shape.alpha,
            gamma: shape.gamma,
            rule: ConsequentUpdate::Eq4,
            weight_threshold: 0.05,
            update_limit: false,
            zero_terminal_value: true,
            trace_decay: 0.0,
            max_target: None,
            alpha_halved_after: None,
            max_td_error: None,
        },
        insertion: InsertionParams { dq_upper: shape.dq.1, dq_lower: shape.dq.0, test: insertion, max_rules: None },
        tuning: None,
        merging: None,
        pruning: None,
        optimised: None,
        injection: InjectionParams::default(),
        convergence: Convergence::MeanReward {
            window: shape.window,
            min_reward: shape.min_reward,
            greedy_episodes: GREEDY_EPISODES,
        },
    }
}

/// The greedy episodes on fresh seeds that the stop test asks to pass as well (as many as
/// stable-baselines3's `evaluate_policy` runs by default).
const GREEDY_EPISODES: usize = 10;

pub(super) const SIDES: &[(&str, f64)] = &[("LEFT", -1.0), ("CENTRE", 0.0), ("RIGHT", 1.0)];
pub(super) const SIGNED: &[(&str, f64)] = &[("NEGATIVE", -1.0), ("ZERO", 0.0), ("POSITIVE", 1.0)];

/// What `friq-dense` changes in an environment's `friq` preset.
pub(super) struct Dense {
    /// Grid points per state dimension, evenly spaced over the universe.
    pub counts: Vec<usize>,
    pub alpha: f64,
    pub trace_decay: f64,
    /// The normalised weight a rule needs to take an update (0: every rule takes its share).
    pub weight_threshold: f64,
    /// The consequent of every rule before it learns.
    pub initial_q: f64,
    /// The action dimension's scaling factor, or the unit scaling of `friq` (`1 / length`).
    /// Torques −1, 0 and 1 at factor 5 lie 5 apart: the rules of other actions then take
    /// almost no weight in `Q(s, a)`, which keeps the gap between the actions' values sharp
    /// where the state lies far from every rule.
    pub action_scaling: Option<f64>,
    /// The Shepard exponent, or the number of dimensions.
    pub lambda: Option<f64>,
    /// How expert rules enter the base (with the environment's `expert_q`).
    pub injection: InjectionParams,
}

/// Expert rules taught to the grid's rules (docs/design.md §5.7), the other actions at
/// `alternatives_q` at each expert state.
pub(super) fn taught(alternatives_q: f64) -> InjectionParams {
    InjectionParams { alternatives_q: Some(alternatives_q), placement: ExpertPlacement::Taught, ..Default::default() }
}

/// Expert rules as advice in the greedy choice (docs/design.md §5.8): their action takes
/// `advice.bonus` more at their state, and the bonus fades as `advice` says.
pub(super) fn advised(advice: AdviceParams) -> InjectionParams {
    InjectionParams { placement: ExpertPlacement::Advised, advice: Some(advice), ..Default::default() }
}

/// `friq-dense`: `base` learning on observations as they are, from a rule at every point of
/// a grid of `counts` points per state dimension for every action (each keeps its own
/// optimistic value until visited), with eligibility traces over the rules of decay
/// `trace_decay` and learning rate `alpha` (eq. 4 moves `Q(s, a)` by `alpha TD Σ w_i²`, below
/// `alpha TD` when several rules share the weight, so a larger alpha than a table's).
/// The values are chosen by `experiments/gym-*-dense.toml`; docs/design.md §13 has the
/// measurements.
pub(super) fn dense(mut base: FriqParams, dense: Dense) -> FriqParams {
    let grid = base.interpolation.universes[..dense.counts.len()]
        .iter()
        .zip(&dense.counts)
        .map(|(u, &n)| evenly(u.lo, u.hi, n))
        .collect();
    base.episode.observation_grid = Some(grid);
    base.episode.quantise_observations = false;
    base.rules.grid_start = true;
    base.rules.initial_q = dense.initial_q;
    base.update.alpha = dense.alpha;
    base.update.trace_decay = dense.trace_decay;
    base.update.weight_threshold = dense.weight_threshold;
    base.interpolation.lambda = dense.lambda;
    base.injection = dense.injection;
    if let (Some(factor), Some(action)) = (dense.action_scaling, base.interpolation.universes.last_mut()) {
        action.scaling = vec![(action.lo, factor)];
    }
    base
}

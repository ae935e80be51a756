//! The `friq` preset of each Gymnasium environment: universes from the observation bounds
//! (finite bounds where Gymnasium has none), Shepard interpolation in the exact continuous
//! mode with every dimension scaled to unit length, textbook Q-learning targets (a terminal
//! state is worth 0), optimistic corner rules, and a stop test at the return that counts as
//! solving the task. The README lists the episodes and rules each reaches.

use crate::knowledge::{ExpertPlacement, InjectionParams};
use crate::learn::{
    ConsequentUpdate, Convergence, EpisodeParams, FriqParams, GridParams, Insertion, InsertionParams,
    InterpolationParams, RuleBaseParams, UniverseParams, UpdateParams,
};
use crate::rules::Dimension;

/// One dimension of a preset: its name, bounds and linguistic terms for expert files.
struct Axis {
    name: &'static str,
    lo: f64,
    hi: f64,
    terms: &'static [(&'static str, f64)],
}

const fn axis(name: &'static str, lo: f64, hi: f64, terms: &'static [(&'static str, f64)]) -> Axis {
    Axis { name, lo, hi, terms }
}

/// What differs between the environments' presets.
struct Shape {
    axes: Vec<Axis>,
    /// Observation grid points per state dimension (evenly spaced over the bounds), or none.
    grid: Option<Vec<usize>>,
    alpha: f64,
    gamma: f64,
    max_steps: usize,
    max_episodes: usize,
    epsilon: f64,
    initial_q: f64,
    dq: (f64, f64),
    insertion_rate: f64,
    /// The stop test: the mean reward of the last `window` episodes above `min_reward`.
    min_reward: f64,
    window: usize,
}

fn evenly(lo: f64, hi: f64, n: usize) -> GridParams {
    let step = (hi - lo) / (n - 1) as f64;
    GridParams::nearest((0..n).map(|i| if i + 1 == n { hi } else { lo + step * i as f64 }).collect(), step)
}

fn build(shape: Shape) -> FriqParams {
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

const SIDES: &[(&str, f64)] = &[("LEFT", -1.0), ("CENTRE", 0.0), ("RIGHT", 1.0)];
const SIGNED: &[(&str, f64)] = &[("NEGATIVE", -1.0), ("ZERO", 0.0), ("POSITIVE", 1.0)];

/// `gym-cart-pole`: velocities bounded at ±3 (cart) and ±3.5 rad/s (pole), beyond which a
/// pole has fallen anyway.
pub(super) fn cart_pole() -> FriqParams {
    const ANGLE: f64 = 0.2095;
    build(Shape {
        axes: vec![
            axis("cart_position", -2.4, 2.4, &[("LEFT", -1.2), ("CENTRE", 0.0), ("RIGHT", 1.2)]),
            axis("cart_velocity", -3.0, 3.0, &[("LEFT", -0.5), ("STILL", 0.0), ("RIGHT", 0.5)]),
            axis(
                "pole_angle",
                -ANGLE,
                ANGLE,
                &[("LEFT", -0.1), ("LEFT_A_LITTLE", -0.03), ("UPRIGHT", 0.0), ("RIGHT_A_LITTLE", 0.03), ("RIGHT", 0.1)],
            ),
            axis("pole_velocity", -3.5, 3.5, &[("FALLING_LEFT", -0.5), ("STILL", 0.0), ("FALLING_RIGHT", 0.5)]),
            axis("push", -1.0, 1.0, &[("LEFT", -1.0), ("RIGHT", 1.0)]),
        ],
        grid: Some(vec![3, 3, 7, 7]),
        alpha: 0.3,
        gamma: 0.99,
        max_steps: 500,
        max_episodes: 1000,
        epsilon: 0.0,
        initial_q: 100.0,
        dq: (-2.0, 2.0),
        insertion_rate: 20.0,
        min_reward: 475.0,
        window: 20,
    })
}

/// `gym-mountain-car`: the reference's grid over Gymnasium's bounds.
pub(super) fn mountain_car() -> FriqParams {
    build(Shape {
        axes: vec![
            axis("position", -1.2, 0.6, &[("LEFT", -1.0), ("VALLEY", -0.5), ("RIGHT", 0.3)]),
            axis("velocity", -0.07, 0.07, &[("LEFT", -0.02), ("STILL", 0.0), ("RIGHT", 0.02)]),
            axis("force", -1.0, 1.0, SIDES),
        ],
        grid: Some(vec![10, 7]),
        alpha: 0.3,
        gamma: 1.0,
        max_steps: 200,
        max_episodes: 2000,
        epsilon: 0.0,
        initial_q: 0.0,
        dq: (-0.4, 0.1),
        insertion_rate: 40.0,
        min_reward: -150.0,
        window: 20,
    })
}

/// `gym-acrobot`: the six observations of Acrobot-v1 with its velocity bounds.
pub(super) fn acrobot() -> FriqParams {
    acrobot_within(6.0, 12.0)
}

/// `gym-acrobot` with the universes of the joint velocities at `±velocity1` and
/// `±velocity2` (rad/s); observations beyond them count as at the bound.
fn acrobot_within(velocity1: f64, velocity2: f64) -> FriqParams {
    build(Shape {
        axes: vec![
            axis("cos_theta1", -1.0, 1.0, SIGNED),
            axis("sin_theta1", -1.0, 1.0, SIGNED),
            axis("cos_theta2", -1.0, 1.0, SIGNED),
            axis("sin_theta2", -1.0, 1.0, SIGNED),
            axis("velocity1", -velocity1, velocity1, SIGNED),
            axis("velocity2", -velocity2, velocity2, SIGNED),
            axis("torque", -1.0, 1.0, SIDES),
        ],
        grid: Some(vec![3, 3, 3, 3, 9, 9]),
        alpha: 0.5,
        gamma: 0.99,
        max_steps: 500,
        max_episodes: 1000,
        epsilon: 0.0,
        initial_q: 0.0,
        dq: (-0.3, 0.1),
        insertion_rate: 20.0,
        min_reward: -100.0,
        window: 20,
    })
}

/// `gym-pendulum`: torque −2, 0, 2.
pub(super) fn pendulum() -> FriqParams {
    build(Shape {
        axes: vec![
            axis("cos_theta", -1.0, 1.0, &[("DOWN", -1.0), ("LEVEL", 0.0), ("UP", 1.0)]),
            axis("sin_theta", -1.0, 1.0, SIGNED),
            axis("velocity", -8.0, 8.0, SIGNED),
            axis("torque", -2.0, 2.0, &[("LEFT", -2.0), ("NONE", 0.0), ("RIGHT", 2.0)]),
        ],
        grid: Some(vec![13, 13, 13]),
        alpha: 0.3,
        gamma: 0.98,
        max_steps: 200,
        max_episodes: 1000,
        epsilon: 0.0,
        initial_q: 0.0,
        dq: (-4.0, 1.0),
        insertion_rate: 20.0,
        min_reward: -250.0,
        window: 20,
    })
}

/// What `friq-dense` changes in an environment's `friq` preset.
pub(super) struct Dense {
    /// Grid points per state dimension, evenly spaced over the universe.
    pub counts: &'static [usize],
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
fn taught(alternatives_q: f64) -> InjectionParams {
    InjectionParams { alternatives_q: Some(alternatives_q), placement: ExpertPlacement::Taught, ..Default::default() }
}

/// `friq-dense`: `base` learning on observations as they are, from a rule at every point of
/// a grid of `counts` points per state dimension for every action (each keeps its own
/// optimistic value until visited), with eligibility traces over the rules of decay
/// `trace_decay` and learning rate `alpha` (eq. 4 moves `Q(s, a)` by `alpha TD Σ w_i²`, below
/// `alpha TD` when several rules share the weight, so a larger alpha than a table's).
/// The values are chosen by `experiments/gym-*-dense.toml`; docs/design.md §13 has the
/// measurements.
fn dense(mut base: FriqParams, dense: Dense) -> FriqParams {
    let grid = base.interpolation.universes[..dense.counts.len()]
        .iter()
        .zip(dense.counts)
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

/// `gym-cart-pole`'s `friq-dense`: 3 × 3 × 5 × 5 rules a push, from q = 150 (above the
/// `friq` corners' 100), alpha 0.5 and trace decay 0.6 (docs/design.md §13). Expert rules are taught: their push at 250 (the
/// environment's `expert_q`), the other push held at the grid's 150, so an expert raises the
/// optimism of its action and lowers none.
pub(super) fn cart_pole_dense() -> FriqParams {
    dense(
        cart_pole(),
        Dense {
            counts: &[3, 3, 5, 5],
            alpha: 0.5,
            trace_decay: 0.6,
            weight_threshold: 0.05,
            initial_q: 150.0,
            action_scaling: None,
            lambda: None,
            injection: taught(150.0),
        },
    )
}

/// `gym-mountain-car`'s `friq-dense`: a 10 × 9 grid (the `friq` positions, velocities
/// 0.0175 apart), rules from q = −40 (the value of a state some 40 steps from the goal),
/// forces 5 apart. Expert rules are taught: their force at the grid's −40 (the environment's
/// `expert_q`), the other forces at −100 at their states.
pub(super) fn mountain_car_dense() -> FriqParams {
    dense(
        mountain_car(),
        Dense {
            counts: &[10, 9],
            alpha: 0.8,
            trace_decay: 0.95,
            weight_threshold: 0.0,
            initial_q: -40.0,
            action_scaling: Some(5.0),
            lambda: None,
            injection: taught(-100.0),
        },
    )
}

/// `gym-pendulum`'s `friq-dense`: 5 × 5 × 9 rules a torque.
pub(super) fn pendulum_dense() -> FriqParams {
    dense(
        pendulum(),
        Dense {
            counts: &[5, 5, 9],
            alpha: 0.8,
            trace_decay: 0.9,
            weight_threshold: 0.0,
            initial_q: 0.0,
            action_scaling: None,
            lambda: None,
            injection: InjectionParams::default(),
        },
    )
}

/// `gym-acrobot`'s `friq-dense`: 384 rules, the four corners of each angle's (cos, sin)
/// square, joint velocities at ±3 rad/s (`velocity1`) and ±2 and ±6 (`velocity2`, whose sign
/// a good policy follows), Shepard exponent 2 (smooth between rules this far apart), torques 5
/// apart and every rule at q = 100, optimism that keeps the greedy learner trying until the
/// values are learned. Expert rules are taught: their torque at 100 (the environment's
/// `expert_q`), the others at −100 at their states (added as rules, even a neutral one at the
/// start state stops every run).
pub(super) fn acrobot_dense() -> FriqParams {
    dense(
        acrobot_within(3.0, 6.0),
        Dense {
            counts: &[2, 2, 2, 2, 2, 4],
            alpha: 0.8,
            trace_decay: 0.9,
            weight_threshold: 0.0,
            initial_q: 100.0,
            action_scaling: Some(5.0),
            lambda: Some(2.0),
            injection: taught(-100.0),
        },
    )
}

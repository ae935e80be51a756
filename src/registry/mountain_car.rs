//! Mountain car of the FRIQ-learning framework, the paper's benchmark: its presets (the
//! reference's run, the paper's text, and `hfriq`, under which expert knowledge pays), its
//! units, Table 1's correct expert base and the oracle that judges expert rules.
//!
//! - `friq-reference`: the public FRIQ-learning framework's run (docs/design.md §3), which
//!   reproduces the paper's Table 1 row I: a 10 × 6 observation grid, grid insertion,
//!   `q_i = Q(s, a) + dQ w_i` for rules with weight above 0.05, the update-limit quirk,
//!   alpha 0.5, gamma 1, 1000 steps, sampled FIVE on the reference's grids with `v = 1`.
//! - `friq-reference-plain`: the same without the quirk.
//! - `paper`: the paper's text (docs/design.md §4): alpha 0.5, gamma 0.99, 2000 steps,
//!   continuous observations, distance insertion with `dR = 40`, eq. 4 updates, exact FIVE
//!   with `v = 1`.
//! - `paper-normalised`: `paper` with scaling `v_k = 1 / length_k`, so every dimension counts
//!   alike in the rule distance.
//! - `hfriq`: the expert preset (docs/results.md).

use super::{BuiltinExperts, Entry, Preset};
use crate::env::MountainCar;
use crate::knowledge::{ExpertReach, InjectionParams, PruningParams};
use crate::learn::{
    ConsequentUpdate, EpisodeParams, FriqParams, Insertion, InsertionParams, InterpolationParams, OptimisedGroups,
    RuleBaseParams, UniverseParams, UpdateParams,
};
use crate::rules::Dimension;
use crate::run::{Convergence, GridParams};

/// The registry's name of Mountain car, the paper's benchmark (Table 1 runs on it).
pub const ID: &str = "mountain-car";

/// The built-in correct base of Table 1 (16 rules, each with the correct action in its state).
pub const TABLE1_CORRECT: BuiltinExperts = BuiltinExperts {
    file: "experts/mountain_car/correct.rules",
    text: include_str!("../../experts/mountain_car/correct.rules"),
};

pub(super) const ENTRY: Entry = Entry {
    id: ID,
    about: "Mountain car of the FRIQ-learning framework (the paper's benchmark)",
    gymnasium_id: None,
    make: || Box::new(MountainCar::new()),
    presets: &[
        Preset { name: "friq-reference", make: || mountain_car_reference(true) },
        Preset { name: "friq-reference-plain", make: || mountain_car_reference(false) },
        Preset { name: "paper", make: || mountain_car_paper(false) },
        Preset { name: "paper-normalised", make: || mountain_car_paper(true) },
        Preset { name: "hfriq", make: mountain_car_hfriq },
    ],
    default_preset: "friq-reference",
    expert_preset: "hfriq",
    // `g_max`, above the returns the learner can see, so the expert action wins until
    // learning corrects it (docs/design.md §5.2).
    expert_q: 1000.0,
    experts: Some(TABLE1_CORRECT),
    units: &[("position", "m"), ("velocity", "m/step"), ("force", super::DIMENSIONLESS)],
    baseline: None,
    oracle: Some(crate::knowledge::judge_mountain_car),
};

const POSITION_GRID: [f64; 10] = [-1.5, -1.295, -1.09, -0.885, -0.68, -0.475, -0.27, -0.065, 0.14, 0.345];
const POSITION_TERMS: [&str; 10] =
    ["LEFT8", "LEFT7", "LEFT6", "LEFT5", "LEFT4", "LEFT3", "LEFT2", "LEFT1", "RIGHT1", "RIGHT2"];
const VELOCITY_GRID: [f64; 6] = [-0.07, -0.042, -0.014, 0.014, 0.042, 0.07];
const VELOCITY_TERMS: [&str; 6] = ["LEFT3", "LEFT2", "LEFT1", "RIGHT1", "RIGHT2", "RIGHT3"];
const FORCE_TERMS: [&str; 3] = ["LEFT", "STOPPED", "RIGHT"];

/// `friq-reference` where expert knowledge pays (docs/results.md): a vague environment in
/// which a step of the velocity grid weighs what a step of the position grid does (scaling
/// 0.205 / 0.028 on velocity, 1 on position and force), so an expert rule speaks for the
/// states near it in both, and no bootstrap through the goal, so values cannot run away there.
fn mountain_car_hfriq() -> FriqParams {
    let mut params = mountain_car_reference(true);
    params.interpolation.universes = reference_universes(true, [1.0, HFRIQ_VELOCITY_SCALING, 1.0]);
    params.update.zero_terminal_value = true;
    // Converged means solved: the episode above the reward floor, and the greedy policy after
    // it too (one greedy episode: the start is fixed). The reference's test waits for two
    // identical episodes, which a policy that already reaches the goal takes tens of episodes
    // of optimistic exploration to give (docs/results.md, *A calmer finish*).
    params.convergence = Convergence::MeanReward { window: 1, min_reward: -5000.0, greedy_episodes: 1 };
    // `--optimize` prunes once the stop test passes, to what the policy needs, and not during
    // learning, where a removal cost the episodes that relearnt it; it starts where the
    // unoptimised learner starts, so III differs from II by the optimisation alone
    // (docs/results.md, *Optimisation that never costs an episode*).
    let pruning = PruningParams {
        during_learning: false,
        // What pruning during learning would use (`--set-optimised pruning.during_learning=true`).
        path_tolerance: 1.0,
        converged_tolerance: Some(50.0),
        ..PruningParams::default()
    };
    params.optimised =
        Some(OptimisedGroups { pruning: Some(pruning), quantise_start: Some(false), ..OptimisedGroups::default() });
    params
}

/// The `hfriq` preset's velocity scaling: the position grid's step over the velocity grid's.
const HFRIQ_VELOCITY_SCALING: f64 = 0.205 / 0.028;

fn mountain_car_dimensions() -> Vec<Dimension> {
    vec![
        Dimension::new("position", -1.5, 0.5).with_terms(&POSITION_TERMS, &POSITION_GRID),
        Dimension::new("velocity", -0.07, 0.07).with_terms(&VELOCITY_TERMS, &VELOCITY_GRID),
        Dimension::new("force", -1.0, 1.0).with_terms(&FORCE_TERMS, &[-1.0, 0.0, 1.0]),
    ]
}

/// The reference's FIVE universes: position −2:0.1:2, velocity −0.1:0.005:0.1, action −2:0.1:2.
fn reference_universes(sampled: bool, scaling: [f64; 3]) -> Vec<UniverseParams> {
    [(-2.0, 2.0, 0.1), (-0.1, 0.1, 0.005), (-2.0, 2.0, 0.1)]
        .iter()
        .zip(scaling)
        .map(|(&(lo, hi, step), v)| UniverseParams {
            lo,
            hi,
            sampled_step: sampled.then_some(step),
            scaling: vec![(lo, v)],
        })
        .collect()
}

/// Each expert rule comes with rules for the other actions at its state at -500: the
/// expert's preference kept (30 seeds of Table 1: II.a 27 -> 2 episodes; docs/results.md).
fn mountain_car_injection() -> InjectionParams {
    InjectionParams { alternatives_q: Some(-500.0), reach: ExpertReach::Everywhere, ..Default::default() }
}

fn convergence() -> Convergence {
    Convergence::Reference { min_reward: -5000.0, max_q_change: 500.0 }
}

fn mountain_car_reference(quirk: bool) -> FriqParams {
    FriqParams {
        episode: EpisodeParams {
            max_steps: 1000,
            max_episodes: 2000,
            epsilon: 0.0,
            observation_grid: Some(vec![
                GridParams::nearest(POSITION_GRID.to_vec(), 0.205),
                GridParams::nearest(VELOCITY_GRID.to_vec(), 0.028),
            ]),
            quantise_start: false,
            clip_observations: false,
            quantise_observations: true,
        },
        interpolation: InterpolationParams { lambda: None, universes: reference_universes(true, [1.0; 3]) },
        rules: RuleBaseParams {
            dimensions: mountain_car_dimensions(),
            corners: vec![(-1.5, 0.345), (-0.07, 0.07), (-1.0, 1.0)],
            initial_q: 0.0,
            grid_start: false,
            optimistic_start: false,
        },
        update: UpdateParams {
            alpha: 0.5,
            gamma: 1.0,
            rule: ConsequentUpdate::Reference,
            weight_threshold: 0.05,
            update_limit: quirk,
            zero_terminal_value: false,
            trace_decay: 0.0,
            max_target: None,
            alpha_halved_after: None,
            max_td_error: None,
        },
        insertion: InsertionParams { dq_upper: 1.0, dq_lower: -4.0, test: Insertion::Grid, max_rules: None },
        tuning: None,
        merging: None,
        pruning: None,
        optimised: None,
        injection: mountain_car_injection(),
        convergence: convergence(),
    }
}

fn mountain_car_paper(normalised: bool) -> FriqParams {
    let dimensions = mountain_car_dimensions();
    let scaling = if normalised {
        [1.0 / dimensions[0].length(), 1.0 / dimensions[1].length(), 1.0 / dimensions[2].length()]
    } else {
        [1.0; 3]
    };
    FriqParams {
        episode: EpisodeParams {
            max_steps: 2000,
            max_episodes: 2000,
            epsilon: 0.0,
            observation_grid: None,
            quantise_start: false,
            clip_observations: false,
            quantise_observations: true,
        },
        interpolation: InterpolationParams { lambda: None, universes: reference_universes(false, scaling) },
        rules: RuleBaseParams {
            corners: dimensions.iter().map(|d| (d.lo, d.hi)).collect(),
            dimensions,
            initial_q: 0.0,
            grid_start: false,
            optimistic_start: false,
        },
        update: UpdateParams {
            alpha: 0.5,
            gamma: 0.99,
            rule: ConsequentUpdate::Eq4,
            weight_threshold: 0.0,
            update_limit: false,
            zero_terminal_value: false,
            trace_decay: 0.0,
            max_target: None,
            alpha_halved_after: None,
            max_td_error: None,
        },
        insertion: InsertionParams {
            dq_upper: 1.0,
            dq_lower: -4.0,
            test: Insertion::Distance { rates: vec![40.0; 3] },
            max_rules: None,
        },
        tuning: None,
        merging: None,
        pruning: None,
        optimised: None,
        injection: mountain_car_injection(),
        convergence: convergence(),
    }
}

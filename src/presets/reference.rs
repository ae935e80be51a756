//! The `friq-reference` presets of the FRIQ-learning framework's other two examples, as its
//! C port runs them: cart-pole (4 states, 21 forces) and acrobot (4 states, 3 torques). Both
//! start from a fixed state and never explore, so a run is one deterministic sequence of
//! episodes (cart-pole: 58 episodes, 182 rules; acrobot: 110 episodes, 367 rules).

use crate::env::CART_POLE_ACTIONS;
use crate::knowledge::InjectionParams;
use crate::learn::{
    ConsequentUpdate, Convergence, EpisodeParams, FriqParams, GridParams, Insertion, InsertionParams,
    InterpolationParams, Quantisation, RuleBaseParams, UniverseParams, UpdateParams,
};
use crate::rules::Dimension;
use std::f64::consts::PI;

/// A universe as the C port generates it: `n` points `step` apart, symmetric about zero
/// (`lo = -((n - 1) step) / 2`), sampled, with the constant scaling `steepness`.
fn symmetric_universe(n: u32, step: f64, steepness: f64) -> UniverseParams {
    let lo = -(f64::from(n - 1) * step) / 2.0;
    UniverseParams { lo, hi: -lo, sampled_step: Some(step), scaling: vec![(lo, steepness)] }
}

/// A rule-base dimension whose terms are its rule positions; its range spans them.
fn dimension(name: &str, terms: &[(&str, f64)]) -> Dimension {
    let (names, values): (Vec<&str>, Vec<f64>) = terms.iter().copied().unzip();
    Dimension::new(name, values[0], values[values.len() - 1]).with_terms(&names, &values)
}

/// The corner rules span the first and last term of each dimension.
fn corners(dimensions: &[Dimension]) -> Vec<(f64, f64)> {
    dimensions.iter().map(|d| (d.lo, d.hi)).collect()
}

/// What the two presets share: 1000 steps, no exploration, the reference's consequent update
/// and its update limit, insertion on the terms, and the reference's stop test.
fn reference(
    observation_grid: Vec<GridParams>,
    universes: Vec<UniverseParams>,
    dimensions: Vec<Dimension>,
    alpha: f64,
    max_q_change: f64,
    quirk: bool,
) -> FriqParams {
    FriqParams {
        episode: EpisodeParams {
            max_steps: 1000,
            max_episodes: 1000,
            epsilon: 0.0,
            observation_grid: Some(observation_grid),
            quantise_start: false,
            clip_observations: false,
            quantise_observations: true,
        },
        interpolation: InterpolationParams { lambda: None, universes },
        rules: RuleBaseParams { corners: corners(&dimensions), dimensions, initial_q: 0.0, grid_start: false },
        update: UpdateParams {
            alpha,
            gamma: 1.0,
            rule: ConsequentUpdate::Reference,
            weight_threshold: 0.05,
            update_limit: quirk,
            zero_terminal_value: false,
            trace_decay: 0.0,
            max_target: None,
        },
        insertion: InsertionParams { dq_upper: 1.0, dq_lower: -200.0, test: Insertion::Terms, max_rules: None },
        tuning: None,
        merging: None,
        pruning: None,
        optimised: None,
        injection: InjectionParams::default(),
        convergence: Convergence::Reference { min_reward: 0.0, max_q_change },
    }
}

const SIGNS: [f64; 3] = [-1.0, 0.0, 1.0];

/// Cart-pole: the cart's position and the pole's velocity quantised to their sign, the cart's
/// velocity rounded into [−1, 1], the pole's angle floored to multiples of 3° (π/60) within
/// ±12°; rules on the reference's grids (the angle's at 0.0524 steps, which the quantised
/// angles meet in the universe); a scaling steepness of 21.49 on the angle and 10 on the
/// force; alpha 0.3 and a stop test at a consequent change below 250.
#[allow(clippy::excessive_precision)] // the reference's literals, as written
pub(super) fn cart_pole(quirk: bool) -> FriqParams {
    let degrees_3 = PI / 60.0;
    let sign = GridParams { points: SIGNS.to_vec(), step: 1.0, quantisation: Quantisation::Sign };
    let observation_grid = vec![
        sign.clone(),
        GridParams { points: SIGNS.to_vec(), step: 1.0, quantisation: Quantisation::Round },
        GridParams {
            points: (-4..=4).map(|k| f64::from(k) * degrees_3).collect(),
            step: degrees_3,
            quantisation: Quantisation::Floor,
        },
        sign,
    ];
    let universes = vec![
        symmetric_universe(1001, 0.016, 1.0),
        symmetric_universe(1001, 0.032, 1.0),
        symmetric_universe(1001, 0.0031415926535897933, 21.485917317405871),
        symmetric_universe(1001, 0.016, 1.0),
        // The action's steepness: (21 - 1) / 2 in whole numbers.
        symmetric_universe(1001, 0.008, 10.0),
    ];
    let angle_terms = [
        ("LEFT4", -0.2094),
        ("LEFT3", -0.1571),
        ("LEFT2", -0.1047),
        ("LEFT1", -0.0524),
        ("UPRIGHT", 0.0),
        ("RIGHT1", 0.0524),
        ("RIGHT2", 0.1047),
        ("RIGHT3", 0.1571),
        ("RIGHT4", 0.2094),
    ];
    let force_names = [
        "LEFT10", "LEFT9", "LEFT8", "LEFT7", "LEFT6", "LEFT5", "LEFT4", "LEFT3", "LEFT2", "LEFT1", "NONE", "RIGHT1",
        "RIGHT2", "RIGHT3", "RIGHT4", "RIGHT5", "RIGHT6", "RIGHT7", "RIGHT8", "RIGHT9", "RIGHT10",
    ];
    let force_terms: Vec<(&str, f64)> = force_names.iter().copied().zip(CART_POLE_ACTIONS).collect();
    let dimensions = vec![
        dimension("cart_position", &[("LEFT", -1.0), ("RIGHT", 1.0)]),
        dimension("cart_velocity", &[("LEFTWARD", -1.0), ("STILL", 0.0), ("RIGHTWARD", 1.0)]),
        dimension("pole_angle", &angle_terms),
        dimension("pole_velocity", &[("FALLING_LEFT", -1.0), ("FALLING_RIGHT", 1.0)]),
        dimension("force", &force_terms),
    ];
    reference(observation_grid, universes, dimensions, 0.3, 250.0, quirk)
}

/// Acrobot: each state quantised to the nearest point of its grid (angles at 45° steps within
/// ±90°, velocities −π/4, 0, π/4), as Mountain car's; rules on the same grids; unit scaling;
/// alpha 0.5 and a stop test at a consequent change below 50.
#[allow(clippy::approx_constant)] // the reference's literals, 15 digits of π/4 and π/2
pub(super) fn acrobot(quirk: bool) -> FriqParams {
    let quarter = 0.785398163397448;
    let angles = [-1.570796326794897, -quarter, 0.0, quarter, 1.570796326794897];
    let velocities = [-quarter, 0.0, quarter];
    let observation_grid = vec![
        GridParams::nearest(angles.to_vec(), quarter),
        GridParams::nearest(angles.to_vec(), quarter),
        GridParams::nearest(velocities.to_vec(), quarter),
        GridParams::nearest(velocities.to_vec(), quarter),
    ];
    let universes = vec![
        symmetric_universe(41, 0.1, 1.0),
        symmetric_universe(41, 0.1, 1.0),
        symmetric_universe(41, 0.05, 1.0),
        symmetric_universe(41, 0.05, 1.0),
        symmetric_universe(41, 0.1, 1.0),
    ];
    let angle_names = ["LEFT2", "LEFT1", "DOWN", "RIGHT1", "RIGHT2"];
    let angle_terms: Vec<(&str, f64)> = angle_names.iter().copied().zip(angles).collect();
    let velocity_terms: Vec<(&str, f64)> = ["NEGATIVE", "ZERO", "POSITIVE"].iter().copied().zip(velocities).collect();
    let dimensions = vec![
        dimension("angle_1", &angle_terms),
        dimension("angle_2", &angle_terms),
        dimension("velocity_1", &velocity_terms),
        dimension("velocity_2", &velocity_terms),
        dimension("torque", &[("NEGATIVE", -1.0), ("ZERO", 0.0), ("POSITIVE", 1.0)]),
    ];
    reference(observation_grid, universes, dimensions, 0.5, 50.0, quirk)
}

//! What the `friq-reference` presets of the FRIQ-learning framework's other two examples,
//! cart-pole and acrobot, share, as its C port runs them: no exploration, the reference's
//! update and stop test, insertion on the terms.

use crate::knowledge::InjectionParams;
use crate::learn::{
    ConsequentUpdate, EpisodeParams, FriqParams, Insertion, InsertionParams, InterpolationParams, RuleBaseParams,
    UniverseParams, UpdateParams,
};
use crate::rules::Dimension;
use crate::run::{Convergence, GridParams};

/// A universe as the C port generates it: `n` points `step` apart, symmetric about zero
/// (`lo = -((n - 1) step) / 2`), sampled, with the constant scaling `steepness`.
pub(super) fn symmetric_universe(n: u32, step: f64, steepness: f64) -> UniverseParams {
    let lo = -(f64::from(n - 1) * step) / 2.0;
    UniverseParams { lo, hi: -lo, sampled_step: Some(step), scaling: vec![(lo, steepness)] }
}

/// A rule-base dimension whose terms are its rule positions; its range spans them.
pub(super) fn dimension(name: &str, terms: &[(&str, f64)]) -> Dimension {
    let (names, values): (Vec<&str>, Vec<f64>) = terms.iter().copied().unzip();
    Dimension::new(name, values[0], values[values.len() - 1]).with_terms(&names, &values)
}

/// The corner rules span the first and last term of each dimension.
fn corners(dimensions: &[Dimension]) -> Vec<(f64, f64)> {
    dimensions.iter().map(|d| (d.lo, d.hi)).collect()
}

/// What the two presets share: 1000 steps, no exploration, the reference's consequent update
/// and its update limit, insertion on the terms, and the reference's stop test.
pub(super) fn reference(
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
        rules: RuleBaseParams {
            corners: corners(&dimensions),
            dimensions,
            initial_q: 0.0,
            grid_start: false,
            optimistic_start: false,
        },
        update: UpdateParams {
            alpha,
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
        insertion: InsertionParams { dq_upper: 1.0, dq_lower: -200.0, test: Insertion::Terms, max_rules: None },
        tuning: None,
        merging: None,
        pruning: None,
        optimised: None,
        injection: InjectionParams::default(),
        convergence: Convergence::Reference { min_reward: 0.0, max_q_change },
    }
}

pub(super) const SIGNS: [f64; 3] = [-1.0, 0.0, 1.0];

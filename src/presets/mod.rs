//! Named configurations.
//!
//! - `friq-reference`: the public FRIQ-learning framework's Mountain car run (docs/design.md §3), which
//!   reproduces the paper's Table 1 row I: a 10 × 6 observation grid, grid insertion,
//!   `q_i = Q(s, a) + dQ w_i` for rules with weight above 0.05, the update-limit quirk,
//!   alpha 0.5, gamma 1, 1000 steps, sampled FIVE on the reference's grids with `v = 1`.
//! - `friq-reference-plain`: the same without the quirk.
//! - `paper`: the paper's text (docs/design.md §4): alpha 0.5, gamma 0.99, 2000 steps, continuous
//!   observations, distance insertion with `dR = 40`, eq. 4 updates, exact FIVE with `v = 1`.
//! - `paper-normalised`: `paper` with scaling `v_k = 1 / length_k`, so every dimension counts
//!   alike in the rule distance.
//!
//! On `cart-pole` and `acrobot`, `friq-reference` (and `-plain`) are the framework's runs of
//! those examples, as its C port gives them. Each `gym-*` environment has `friq` and
//! `friq-dense` (docs/design.md §10, §13).

mod generic;
mod gym;
mod reference;

pub use generic::generic;

use crate::env::EnvSpec;
use crate::knowledge::{ExpertReach, InjectionParams, PruningParams};
use crate::learn::{
    ConsequentUpdate, Convergence, EpisodeParams, FriqParams, GridParams, Insertion, InsertionParams,
    InterpolationParams, LearnError, OptimisedGroups, RuleBaseParams, UniverseParams, UpdateParams,
};
use crate::rules::Dimension;

/// The preset names: Mountain car's five, and `friq` and `friq-dense` for each Gymnasium
/// environment.
pub const PRESETS: &[&str] =
    &["friq-reference", "friq-reference-plain", "paper", "paper-normalised", "hfriq", "friq", "friq-dense"];

/// The presets defined for the environment `spec` describes, in [`PRESETS`] order.
pub fn presets_for(spec: &EnvSpec) -> impl Iterator<Item = &'static str> + '_ {
    PRESETS.iter().copied().filter(move |&name| preset_defined(name, spec))
}

/// Whether preset `name` (one of [`PRESETS`]) is defined for the environment `spec` describes.
fn preset_defined(name: &str, spec: &EnvSpec) -> bool {
    matches!(
        (spec.name.as_str(), name),
        ("mountain-car", "friq-reference" | "friq-reference-plain" | "paper" | "paper-normalised" | "hfriq")
            | ("cart-pole" | "acrobot", "friq-reference" | "friq-reference-plain")
    ) || (spec.name.starts_with("gym-") && matches!(name, "friq" | "friq-dense"))
}

/// The preset the environment described by `spec` trains with when none is named: its
/// expert preset when it learns from expert rules (`with_experts`), else its default.
pub fn default_preset(spec: &EnvSpec, with_experts: bool) -> &'static str {
    if with_experts { spec.expert_preset } else { spec.default_preset }
}

const POSITION_GRID: [f64; 10] = [-1.5, -1.295, -1.09, -0.885, -0.68, -0.475, -0.27, -0.065, 0.14, 0.345];
const POSITION_TERMS: [&str; 10] =
    ["LEFT8", "LEFT7", "LEFT6", "LEFT5", "LEFT4", "LEFT3", "LEFT2", "LEFT1", "RIGHT1", "RIGHT2"];
const VELOCITY_GRID: [f64; 6] = [-0.07, -0.042, -0.014, 0.014, 0.042, 0.07];
const VELOCITY_TERMS: [&str; 6] = ["LEFT3", "LEFT2", "LEFT1", "RIGHT1", "RIGHT2", "RIGHT3"];
const FORCE_TERMS: [&str; 3] = ["LEFT", "STOPPED", "RIGHT"];

/// The parameters of preset `name` for the environment described by `spec`.
///
/// # Errors
/// [`LearnError::UnknownPreset`] listing the names, or [`LearnError::PresetNotForEnv`].
///
/// # Examples
/// ```
/// use hfriq::env::{Environment, MountainCar};
/// let p = hfriq::presets::preset("paper", MountainCar::new().spec()).unwrap();
/// assert_eq!((p.update.alpha, p.update.gamma, p.episode.max_steps), (0.5, 0.99, 2000));
/// assert!(hfriq::presets::preset("nope", MountainCar::new().spec()).is_err());
/// ```
pub fn preset(name: &str, spec: &EnvSpec) -> Result<FriqParams, LearnError> {
    if !PRESETS.contains(&name) {
        return Err(LearnError::UnknownPreset {
            name: name.into(),
            suggestion: crate::suggest::did_you_mean(name, presets_for(spec)),
            available: PRESETS.join(", "),
        });
    }
    let for_env = match (spec.name.as_str(), name) {
        ("gym-cart-pole", "friq") => Some(gym::cart_pole()),
        ("gym-mountain-car", "friq") => Some(gym::mountain_car()),
        ("gym-acrobot", "friq") => Some(gym::acrobot()),
        ("gym-pendulum", "friq") => Some(gym::pendulum()),
        ("gym-cart-pole", "friq-dense") => Some(gym::cart_pole_dense()),
        ("gym-mountain-car", "friq-dense") => Some(gym::mountain_car_dense()),
        ("gym-acrobot", "friq-dense") => Some(gym::acrobot_dense()),
        ("gym-pendulum", "friq-dense") => Some(gym::pendulum_dense()),
        ("cart-pole", "friq-reference") => Some(reference::cart_pole(true)),
        ("cart-pole", "friq-reference-plain") => Some(reference::cart_pole(false)),
        ("acrobot", "friq-reference") => Some(reference::acrobot(true)),
        ("acrobot", "friq-reference-plain") => Some(reference::acrobot(false)),
        ("mountain-car", "friq-reference" | "friq-reference-plain" | "paper" | "paper-normalised" | "hfriq") => None,
        _ => {
            let available = presets_for(spec).collect::<Vec<_>>().join(", ");
            return Err(LearnError::PresetNotForEnv { preset: name.into(), env: spec.name.clone(), available });
        }
    };
    if let Some(params) = for_env {
        return Ok(params);
    }
    Ok(match name {
        "friq-reference" => mountain_car_reference(true),
        "friq-reference-plain" => mountain_car_reference(false),
        "paper" => mountain_car_paper(false),
        "hfriq" => mountain_car_hfriq(),
        _ => mountain_car_paper(true),
    })
}

/// `friq-reference` where expert knowledge pays (docs/results.md): a vague environment in
/// which a step of the velocity grid weighs what a step of the position grid does (scaling
/// 0.205 / 0.028 on velocity, 1 on position and force), so an expert rule speaks for the
/// states near it in both, and no bootstrap through the goal, so values cannot run away there.
fn mountain_car_hfriq() -> FriqParams {
    let mut params = mountain_car_reference(true);
    params.interpolation.universes = reference_universes(true, [1.0, HFRIQ_VELOCITY_SCALING, 1.0]);
    params.update.zero_terminal_value = true;
    // `--optimize` prunes so that the next episode does not relearn what went (path tolerance
    // 1), and once the stop test passes keeps only what the policy needs (docs/results.md).
    let pruning = PruningParams { path_tolerance: 1.0, converged_tolerance: Some(50.0), ..PruningParams::default() };
    params.optimised = Some(OptimisedGroups { pruning: Some(pruning), ..OptimisedGroups::default() });
    params
}

/// The `hfriq` preset's velocity scaling: the position grid's step over the velocity grid's.
pub const HFRIQ_VELOCITY_SCALING: f64 = 0.205 / 0.028;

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
/// expert's preference kept (30 seeds of Table 1: II.a 27 -> 2 episodes; see the README).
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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::{ENVIRONMENTS, by_name};

    #[test]
    fn a_mistyped_or_misplaced_preset_is_named_with_what_would_do() {
        let car = by_name("mountain-car").unwrap();
        let e = preset("friq-refrence", car.spec()).unwrap_err().to_string();
        assert!(e.contains("did you mean 'friq-reference'?"), "{e}");
        let e = preset("friq-dense", car.spec()).unwrap_err().to_string();
        assert!(e.contains("its presets: friq-reference, friq-reference-plain, paper, paper-normalised, hfriq"), "{e}");
    }

    #[test]
    fn each_preset_is_for_its_environments_only() {
        for &env in ENVIRONMENTS {
            let environment = by_name(env).unwrap();
            let spec = environment.spec();
            for &name in PRESETS {
                let expected = match (env, name) {
                    (
                        "mountain-car",
                        "friq-reference" | "friq-reference-plain" | "paper" | "paper-normalised" | "hfriq",
                    ) => true,
                    ("cart-pole" | "acrobot", "friq-reference" | "friq-reference-plain") => true,
                    (e, "friq" | "friq-dense") => e.starts_with("gym-"),
                    _ => false,
                };
                let made = preset(name, spec);
                assert_eq!(made.is_ok(), expected, "{name} on {env}: {made:?}");
                assert_eq!(presets_for(spec).any(|p| p == name), expected, "presets_for: {name} on {env}");
                if let Ok(params) = made {
                    params.check_for(spec).unwrap();
                }
            }
        }
    }
}

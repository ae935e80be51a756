//! Cart-pole of the FRIQ-learning framework (4 states, 21 forces), as its C port runs it: it starts
//! from a fixed state and never explores, so a run is one deterministic sequence of episodes
//! (58 episodes, 182 rules).

use super::reference_shapes::{SIGNS, dimension, reference, symmetric_universe};
use super::{Entry, Preset};
use crate::env::CART_POLE_ACTIONS;
use crate::env::CartPole;
use crate::learn::FriqParams;
use crate::run::{GridParams, Quantisation};
use std::f64::consts::PI;

pub(super) const ENTRY: Entry = Entry {
    id: "cart-pole",
    about: "Cart-pole of the FRIQ-learning framework (21 forces, start at x = 1)",
    gymnasium_id: None,
    make: || Box::new(CartPole::new()),
    presets: &[
        Preset { name: "friq-reference", make: || cart_pole(true) },
        Preset { name: "friq-reference-plain", make: || cart_pole(false) },
    ],
    default_preset: "friq-reference",
    expert_preset: "friq-reference",
    // Above every return of the reference run, as Mountain car's `g_max`.
    expert_q: 10000.0,
    experts: None,
    units: &[
        ("cart_position", "m"),
        ("cart_velocity", "m/s"),
        ("pole_angle", "rad"),
        ("pole_velocity", "rad/s"),
        ("force", "× 10 N"),
    ],
    baseline: None,
    oracle: None,
};

/// Cart-pole: the cart's position and the pole's velocity quantised to their sign, the cart's
/// velocity rounded into [−1, 1], the pole's angle floored to multiples of 3° (π/60) within
/// ±12°; rules on the reference's grids (the angle's at 0.0524 steps, which the quantised
/// angles meet in the universe); a scaling steepness of 21.49 on the angle and 10 on the
/// force; alpha 0.3 and a stop test at a consequent change below 250.
#[allow(clippy::excessive_precision)] // the reference's literals, as written
fn cart_pole(quirk: bool) -> FriqParams {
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

//! Acrobot of the FRIQ-learning framework (4 states, 3 torques), as its C port runs it: it starts
//! hanging still and never explores, so a run is one deterministic sequence of episodes
//! (110 episodes, 367 rules).

use super::reference_shapes::{dimension, reference, symmetric_universe};
use super::{Entry, Preset};
use crate::env::Acrobot;
use crate::learn::FriqParams;
use crate::run::GridParams;

pub(super) const ENTRY: Entry = Entry {
    id: "acrobot",
    about: "Acrobot of the FRIQ-learning framework (torque -1, 0, 1, start hanging still)",
    gymnasium_id: None,
    make: || Box::new(Acrobot::new()),
    presets: &[
        Preset { name: "friq-reference", make: || acrobot(true) },
        Preset { name: "friq-reference-plain", make: || acrobot(false) },
    ],
    default_preset: "friq-reference",
    expert_preset: "friq-reference",
    // Above every return of the reference run, as Mountain car's `g_max`.
    expert_q: 1000.0,
    experts: None,
    units: &[
        ("angle_1", "rad"),
        ("angle_2", "rad"),
        ("velocity_1", "rad/s"),
        ("velocity_2", "rad/s"),
        ("torque", "N·m"),
    ],
    baseline: None,
    oracle: None,
};

/// Acrobot: each state quantised to the nearest point of its grid (angles at 45° steps within
/// ±90°, velocities −π/4, 0, π/4), as Mountain car's; rules on the same grids; unit scaling;
/// alpha 0.5 and a stop test at a consequent change below 50.
#[allow(clippy::approx_constant)] // the reference's literals, 15 digits of π/4 and π/2
fn acrobot(quirk: bool) -> FriqParams {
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

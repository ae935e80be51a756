//! Gymnasium's MountainCar-v0: its presets, its shipped expert base and units (the baseline is Sutton and Barto's 8 × 8).

use super::gym_shapes::{Dense, SIDES, Shape, axis, build, dense, taught};
use super::{BuiltinExperts, DIMENSIONLESS, Entry, Preset};
use crate::env::gym::GymMountainCar;
use crate::learn::FriqParams;

pub(super) const ENTRY: Entry = Entry {
    id: "gym-mountain-car",
    about: "Gymnasium MountainCar-v0",
    gymnasium_id: Some("MountainCar-v0"),
    make: || Box::new(GymMountainCar::new()),
    presets: &[Preset { name: "friq", make: mountain_car }, Preset { name: "friq-dense", make: mountain_car_dense }],
    default_preset: "friq-dense",
    expert_preset: "friq-dense",
    // The expert's action is taught at the grid's −40, the other forces at −100 (docs/design.md §5.7).
    expert_q: -40.0,
    experts: Some(BuiltinExperts {
        file: "experts/gym/mountain-car.rules",
        text: include_str!("../../experts/gym/mountain-car.rules"),
    }),
    units: &[("position", "m"), ("velocity", "m/step"), ("force", DIMENSIONLESS)],
    baseline: None,
    oracle: None,
};

/// `gym-mountain-car`: the reference's grid over Gymnasium's bounds.
fn mountain_car() -> FriqParams {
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

/// `gym-mountain-car`'s `friq-dense`: a 10 × 9 grid (the `friq` positions, velocities
/// 0.0175 apart), rules from q = −40 (the value of a state some 40 steps from the goal),
/// forces 5 apart, alpha 1 and trace decay 0.97 (the median steps to the stop test below
/// 8 526, the best tile coder's, on 12 of 12 sets of 10 seeds, where alpha 0.8 and 0.95 were
/// above it on 6; docs/results.md). Expert rules are taught: their force at the grid's −40
/// (the environment's `expert_q`), the other forces at −100 at their states.
fn mountain_car_dense() -> FriqParams {
    dense(
        mountain_car(),
        Dense {
            counts: vec![10, 9],
            alpha: 1.0,
            trace_decay: 0.97,
            weight_threshold: 0.0,
            initial_q: -40.0,
            action_scaling: Some(5.0),
            lambda: None,
            injection: taught(-100.0),
        },
    )
}

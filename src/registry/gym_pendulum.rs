//! Gymnasium's Pendulum-v1 (torque −2, 0, 2): its presets, its shipped expert base and units.

use super::gym_shapes::{Dense, SIGNED, Shape, advised, axis, build, dense};
use super::{BuiltinExperts, DIMENSIONLESS, Entry, Preset};
use crate::env::gym::GymPendulum;
use crate::knowledge::{AdviceBootstrap, AdviceParams};
use crate::learn::FriqParams;

pub(super) const ENTRY: Entry = Entry {
    id: "gym-pendulum",
    about: "Gymnasium Pendulum-v1, torque discretised to -2, 0, 2",
    gymnasium_id: Some("Pendulum-v1"),
    make: || Box::new(GymPendulum::new()),
    presets: &[Preset { name: "friq", make: pendulum }, Preset { name: "friq-dense", make: pendulum_dense }],
    default_preset: "friq-dense",
    expert_preset: "friq-dense",
    // The experts advise (docs/design.md §5.8): their value is unused.
    expert_q: 10.0,
    experts: Some(BuiltinExperts {
        file: "experts/gym/pendulum.rules",
        text: include_str!("../../experts/gym/pendulum.rules"),
    }),
    units: &[("cos_theta", DIMENSIONLESS), ("sin_theta", DIMENSIONLESS), ("velocity", "rad/s"), ("torque", "N·m")],
    baseline: None,
    oracle: None,
};

/// `gym-pendulum`: torque −2, 0, 2.
fn pendulum() -> FriqParams {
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

/// `gym-pendulum`'s `friq-dense`: 5 × 5 × 9 rules a torque, alpha 1 and gamma 0.95 (the
/// median steps to the stop test below the tile-coding baseline's on eight sets of 10 seeds,
/// where alpha 0.8 and gamma 0.98 were not below it on five; docs/results.md). Expert rules
/// advise: their torque counts 300 more in the greedy choice near their state (about the
/// range of the values, 16.3 / (1 − 0.95) at most), fading by 0.5 after every episode that
/// fails the stop test's reward, and by 0.98 when it ends balanced all the same
/// (docs/design.md §5.8; docs/results.md measures bonuses of 100 to 300 and decays of 0.3 to
/// 0.9: under this learner 0.7 let a reversed base cost 1.5 times the learner alone, 0.3 held
/// a distilled base and eight sparse rules back).
fn pendulum_dense() -> FriqParams {
    let mut params = dense(
        pendulum(),
        Dense {
            counts: vec![5, 5, 9],
            alpha: 1.0,
            trace_decay: 0.9,
            weight_threshold: 0.0,
            initial_q: 0.0,
            action_scaling: None,
            lambda: None,
            injection: advised(AdviceParams {
                bonus: 300.0,
                decay: 0.5,
                decay_at_goal: Some(0.98),
                bootstrap: AdviceBootstrap::Chosen,
                grace_episodes: 0,
            }),
        },
    );
    // A shorter horizon: the swing-up's value is what the next few dozen steps bring.
    params.update.gamma = 0.95;
    params
}

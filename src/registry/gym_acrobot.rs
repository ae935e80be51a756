//! Gymnasium's Acrobot-v1: its presets, its shipped expert base, units and the baseline's tiling.

use super::gym_shapes::{Dense, SIDES, SIGNED, Shape, advised, axis, build, dense};
use super::{BuiltinExperts, DIMENSIONLESS, Entry, Preset};
use crate::baseline::TileSarsaParams;
use crate::env::gym::GymAcrobot;
use crate::knowledge::{AdviceBootstrap, AdviceParams};
use crate::learn::FriqParams;

pub(super) const ENTRY: Entry = Entry {
    id: "gym-acrobot",
    about: "Gymnasium Acrobot-v1",
    gymnasium_id: Some("Acrobot-v1"),
    make: || Box::new(GymAcrobot::new()),
    presets: &[Preset { name: "friq", make: acrobot }, Preset { name: "friq-dense", make: acrobot_dense }],
    default_preset: "friq-dense",
    expert_preset: "friq-dense",
    // The experts advise (docs/design.md §5.8): their value is unused.
    expert_q: 100.0,
    experts: Some(BuiltinExperts {
        file: "experts/gym/acrobot.rules",
        text: include_str!("../../experts/gym/acrobot.rules"),
    }),
    units: &[
        ("cos_theta1", DIMENSIONLESS),
        ("sin_theta1", DIMENSIONLESS),
        ("cos_theta2", DIMENSIONLESS),
        ("sin_theta2", DIMENSIONLESS),
        ("velocity1", "rad/s"),
        ("velocity2", "rad/s"),
        ("torque", "N·m"),
    ],
    baseline: Some(baseline),
    oracle: None,
};

/// `gym-acrobot`: the six observations of Acrobot-v1 with its velocity bounds.
fn acrobot() -> FriqParams {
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

/// `gym-acrobot`'s `friq-dense`: 384 rules, the four corners of each angle's (cos, sin)
/// square, joint velocities at ±3 rad/s (`velocity1`) and ±2 and ±6 (`velocity2`, whose sign
/// a good policy follows), Shepard exponent 2 (smooth between rules this far apart), torques 5
/// apart and every rule at q = 100, optimism that keeps the greedy learner trying until the
/// values are learned. Expert rules advise: their torque counts 200 more in the greedy choice
/// near their state, fading by 0.5 after every episode that fails the stop test's reward, by
/// 0.98 if it reached the goal all the same, and the TD updates bootstrap from the best value
/// without the bonus, so that held advice does not drag the values down (docs/design.md
/// §5.8). Added as rules, even a neutral one at the start state stops every run; taught, a
/// second and a reversed base never converge (docs/results.md). The step size falls with the
/// episodes, halved after 60: at a constant 0.8, one run in twelve never settles on a policy
/// that passes the stop test.
fn acrobot_dense() -> FriqParams {
    let mut params = dense(
        acrobot_within(3.0, 6.0),
        Dense {
            counts: vec![2, 2, 2, 2, 2, 4],
            alpha: 0.8,
            trace_decay: 0.9,
            weight_threshold: 0.0,
            initial_q: 100.0,
            action_scaling: Some(5.0),
            lambda: Some(2.0),
            injection: advised(AdviceParams {
                bonus: 200.0,
                decay: 0.5,
                decay_at_goal: Some(0.98),
                bootstrap: AdviceBootstrap::Greedy,
                grace_episodes: 0,
            }),
        },
    );
    params.update.alpha_halved_after = Some(60.0);
    params
}

/// The tile-coding baseline's settings.
fn baseline(friq: &FriqParams) -> TileSarsaParams {
    // 4 tiles on each cos and sin, 8 on each velocity, into 16 384 features, over
    // Acrobot-v1's own velocity bounds (4π, 9π), undiscounted: 4 of 4 seeds converge
    // (median 67 280 steps) where the `friq` bounds and γ = 0.99 give 0.
    let mut params = TileSarsaParams::classic(friq, 4, 16_384);
    params.tiles = vec![4, 4, 4, 4, 8, 8];
    params.gamma = 1.0;
    let pi = std::f64::consts::PI;
    params.bounds[4] = (-4.0 * pi, 4.0 * pi);
    params.bounds[5] = (-9.0 * pi, 9.0 * pi);
    params
}

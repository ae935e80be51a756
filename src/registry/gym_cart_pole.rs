//! Gymnasium's CartPole-v1: its presets, its shipped expert base, units and the baseline's tiling.

use super::gym_shapes::{Dense, Shape, advised, axis, build, dense};
use super::{BuiltinExperts, DIMENSIONLESS, Entry, Preset};
use crate::baseline::TileSarsaParams;
use crate::env::gym::GymCartPole;
use crate::knowledge::{AdviceBootstrap, AdviceParams};
use crate::learn::FriqParams;

pub(super) const ENTRY: Entry = Entry {
    id: "gym-cart-pole",
    about: "Gymnasium CartPole-v1",
    gymnasium_id: Some("CartPole-v1"),
    make: || Box::new(GymCartPole::new()),
    presets: &[Preset { name: "friq", make: cart_pole }, Preset { name: "friq-dense", make: cart_pole_dense }],
    default_preset: "friq-dense",
    expert_preset: "friq-dense",
    // The experts advise (docs/design.md §5.8): their value is unused.
    expert_q: 250.0,
    experts: Some(BuiltinExperts {
        file: "experts/gym/cart-pole.rules",
        text: include_str!("../../experts/gym/cart-pole.rules"),
    }),
    units: &[
        ("cart_position", "m"),
        ("cart_velocity", "m/s"),
        ("pole_angle", "rad"),
        ("pole_velocity", "rad/s"),
        ("push", DIMENSIONLESS),
    ],
    baseline: Some(baseline),
    oracle: None,
};

/// `gym-cart-pole`: velocities bounded at ±3 (cart) and ±3.5 rad/s (pole), beyond which a
/// pole has fallen anyway.
fn cart_pole() -> FriqParams {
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

/// `gym-cart-pole`'s `friq-dense`: 3 × 3 × 5 × 5 rules a push, from q = 150 (above the
/// `friq` corners' 100), alpha 0.8 and trace decay 0.6 (docs/design.md §13), with the TD
/// error bounded at ±50, half the largest return `1 / (1 − γ)`: a large step learns to
/// balance sooner, and the bound keeps one fall from undoing it (docs/results.md, *Cart-pole
/// below the baseline*). Expert rules
/// advise: their push counts 50 more in the greedy choice near their state (a third of the
/// grid's optimism), fading by half after every episode that fails the stop test's reward
/// from the fifth episode on: in the first four the values learn around sparse advice before
/// it balances (docs/design.md §5.8).
fn cart_pole_dense() -> FriqParams {
    let mut params = dense(
        cart_pole(),
        Dense {
            counts: vec![3, 3, 5, 5],
            alpha: 0.8,
            trace_decay: 0.6,
            weight_threshold: 0.05,
            initial_q: 150.0,
            action_scaling: None,
            lambda: None,
            injection: advised(AdviceParams {
                bonus: 50.0,
                decay: 0.5,
                decay_at_goal: None,
                bootstrap: AdviceBootstrap::Chosen,
                grace_episodes: 4,
            }),
        },
    );
    params.update.max_td_error = Some(50.0);
    params
}

/// The tile-coding baseline's settings.
fn baseline(friq: &FriqParams) -> TileSarsaParams {
    // 8 tiles per dimension into 4 096 features, undiscounted, ε = 0.1.
    let mut params = TileSarsaParams::classic(friq, 8, 4096);
    (params.gamma, params.epsilon) = (1.0, 0.1);
    params
}

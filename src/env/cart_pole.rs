use super::{ActionSpace, EnvSpec, Environment, ObservationDim, StepOutcome, Terminal};
use std::f64::consts::PI;

/// Cart-pole of the FRIQ-learning framework's C port: every episode starts at
/// `(x, ẋ, θ, θ̇) = (1, 0, 0, 0)`; one Euler step of 0.02 s under a force of `10 a` for an
/// action value `a` in [−1, 1]; the episode fails when `|x| > 4` or `|θ| > π/4`, with reward
/// `−10000 − 50|x| − 100|θ|`, and otherwise earns `10 − 1000 θ² − 5|x| − 10 θ̇`. No time
/// limit of its own: the learner sets the episode length (1000 steps).
///
/// Every expression is evaluated as the reference brackets it, one rounding per operation,
/// so a run reproduces the reference's bits.
///
/// # Examples
/// ```
/// use hfriq::env::{CartPole, Environment};
/// let mut env = CartPole::new();
/// let mut obs = [0.0; 4];
/// env.reset(None, &mut obs);
/// assert_eq!(obs, [1.0, 0.0, 0.0, 0.0]);
/// let out = env.step(0, &mut obs); // push left with force 10
/// assert!(obs[1] < 0.0 && !out.terminated);
/// assert_eq!(obs[0], 1.0); // the position moves by the old velocity, 0
/// assert!(obs[3] > 0.0); // the pole starts to fall to the right
/// assert_eq!(out.reward, 10.0 - 5.0 - 10.0 * obs[3]);
/// ```
#[derive(Debug, Clone)]
pub struct CartPole {
    spec: EnvSpec,
    state: [f64; 4],
}

/// Twenty-one action values from −1 to 1, as the reference writes them (its decimal
/// literals, which are not all `k / 10`).
pub const CART_POLE_ACTIONS: [f64; 21] = [
    -1.0,
    -0.9,
    -0.8,
    -0.7,
    -0.6,
    -0.5,
    -0.3999999999999999,
    -0.29999999999999992,
    -0.19999999999999995,
    -0.09999999999999998,
    0.0,
    0.09999999999999998,
    0.19999999999999995,
    0.29999999999999992,
    0.3999999999999999,
    0.5,
    0.6,
    0.7,
    0.8,
    0.9,
    1.0,
];

const START: [f64; 4] = [1.0, 0.0, 0.0, 0.0];
const GRAVITY: f64 = 9.8;
const MASS_POLE: f64 = 0.1;
/// `1.0 + 0.1`, which is 1.1000000000000001 in binary64.
const TOTAL_MASS: f64 = 1.0 + MASS_POLE;
const HALF_LENGTH: f64 = 0.5;
const POLEMASS_LENGTH: f64 = MASS_POLE * HALF_LENGTH;
const FORCE_MAG: f64 = 10.0;
const TAU: f64 = 0.02;
const FOUR_THIRDS: f64 = 4.0 / 3.0;
const X_LIMIT: f64 = 4.0;
const ANGLE_LIMIT: f64 = PI / 4.0;

impl CartPole {
    /// A cart at the start state.
    pub fn new() -> Self {
        let spec = EnvSpec {
            name: "cart-pole".into(),
            observation: vec![
                // The failure test ends an episode one step past |x| = 4 and |θ| = π/4, far
                // inside these universes of the reference preset.
                ObservationDim::new("cart_position", -8.0, 8.0),
                ObservationDim::new("cart_velocity", f64::NEG_INFINITY, f64::INFINITY),
                ObservationDim::new("pole_angle", -PI / 2.0, PI / 2.0),
                ObservationDim::new("pole_velocity", f64::NEG_INFINITY, f64::INFINITY),
            ],
            action_name: "force".into(),
            actions: CART_POLE_ACTIONS.to_vec(),
            action_space: ActionSpace::Discrete,
            // The largest return: 1000 steps at 10.
            terminal: Terminal::Failure,
            time_limit: None,
            // A failed episode totals about -14 000, a good one about +5 000.
            reward_scale: 20000.0,
        };
        Self { spec, state: START }
    }
}

impl Default for CartPole {
    fn default() -> Self {
        Self::new()
    }
}

impl Environment for CartPole {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, _seed: Option<u64>, observation: &mut [f64]) {
        self.state = START;
        observation.copy_from_slice(&self.state);
    }

    fn step(&mut self, action: usize, observation: &mut [f64]) -> StepOutcome {
        let [x, x_dot, theta, theta_dot] = self.state;
        let force = self.spec.actions[action] * FORCE_MAG;
        let (sin, cos) = theta.sin_cos();
        let temp = (force + ((POLEMASS_LENGTH * theta_dot) * theta_dot) * sin) / TOTAL_MASS;
        let theta_acc =
            ((GRAVITY * sin) - (cos * temp)) / (HALF_LENGTH * (FOUR_THIRDS - ((MASS_POLE * cos) * cos) / TOTAL_MASS));
        let x_acc = temp - ((POLEMASS_LENGTH * theta_acc) * cos) / TOTAL_MASS;
        self.state = [x + TAU * x_dot, x_dot + TAU * x_acc, theta + TAU * theta_dot, theta_dot + TAU * theta_acc];
        observation.copy_from_slice(&self.state);
        let [x, _, theta, theta_dot] = self.state;
        // The reference's four comparisons (a range test says the same).
        let failed = !(-X_LIMIT..=X_LIMIT).contains(&x) || !(-ANGLE_LIMIT..=ANGLE_LIMIT).contains(&theta);
        let reward = if failed {
            (-10000.0 - 50.0 * x.abs()) - 100.0 * theta.abs()
        } else {
            ((10.0 - (1000.0 * theta) * theta) - 5.0 * x.abs()) - 10.0 * theta_dot
        };
        StepOutcome { reward, terminated: failed, truncated: false }
    }
}

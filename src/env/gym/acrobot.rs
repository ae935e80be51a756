use super::{GymRandom, TimeLimit, as_f32, py_pow2};
use crate::env::{ActionSpace, EnvSpec, Environment, ObservationDim, StepOutcome, Terminal};
use std::f64::consts::PI;

/// Gymnasium's `Acrobot-v1` ("book" dynamics): angles and velocities ~ U(−0.1, 0.1)⁴ rounded
/// to `float32`; one RK4 step of 0.2 s per action (torque −1, 0, +1 on the second joint);
/// angles wrapped to [−π, π], velocities bounded by 4π and 9π; reward −1 a step, 0 on reaching
/// `−cos θ₁ − cos(θ₁ + θ₂) > 1`, which terminates; truncated after 500 steps. Observations are
/// `(cos θ₁, sin θ₁, cos θ₂, sin θ₂, θ̇₁, θ̇₂)`.
///
/// # Examples
/// ```
/// use hfriq::env::{Environment, gym::GymAcrobot};
/// let mut env = GymAcrobot::new();
/// let mut obs = [0.0; 6];
/// env.reset(Some(0), &mut obs);
/// assert!(obs[0] > 0.99); // hanging down: cos θ₁ ≈ 1
/// let out = env.step(2, &mut obs);
/// assert_eq!(out.reward, -1.0);
/// ```
#[derive(Debug, Clone)]
pub struct GymAcrobot {
    spec: EnvSpec,
    random: GymRandom,
    limit: TimeLimit,
    state: [f64; 4],
}

const DT: f64 = 0.2;
const LINK_LENGTH_1: f64 = 1.0;
const LINK_MASS_1: f64 = 1.0;
const LINK_MASS_2: f64 = 1.0;
const LINK_COM_POS_1: f64 = 0.5;
const LINK_COM_POS_2: f64 = 0.5;
const LINK_MOI: f64 = 1.0;
const MAX_VEL_1: f64 = 4.0 * PI;
const MAX_VEL_2: f64 = 9.0 * PI;
const TORQUES: [f64; 3] = [-1.0, 0.0, 1.0];

impl GymAcrobot {
    /// The environment before its first reset.
    pub fn new() -> Self {
        let spec = EnvSpec {
            name: "gym-acrobot".into(),
            observation: vec![
                ObservationDim::new("cos_theta1", -1.0, 1.0),
                ObservationDim::new("sin_theta1", -1.0, 1.0),
                ObservationDim::new("cos_theta2", -1.0, 1.0),
                ObservationDim::new("sin_theta2", -1.0, 1.0),
                ObservationDim::new("velocity1", -MAX_VEL_1, MAX_VEL_1),
                ObservationDim::new("velocity2", -MAX_VEL_2, MAX_VEL_2),
            ],
            action_name: "torque".into(),
            actions: TORQUES.to_vec(),
            action_space: ActionSpace::Discrete,
            terminal: Terminal::Goal,
            time_limit: Some(500),
            // 500 steps at -1
            reward_scale: 500.0,
        };
        Self { spec, random: GymRandom::new(), limit: TimeLimit::new(500), state: [0.0; 4] }
    }

    fn observe(&self, observation: &mut [f64]) {
        let [t1, t2, v1, v2] = self.state;
        for (o, x) in observation.iter_mut().zip([t1.cos(), t1.sin(), t2.cos(), t2.sin(), v1, v2]) {
            *o = as_f32(x);
        }
    }
}

impl Default for GymAcrobot {
    fn default() -> Self {
        Self::new()
    }
}

/// `_dsdt` of the "book" dynamics, in Gymnasium's order of operations.
fn derivatives(y: &[f64; 5]) -> [f64; 5] {
    let (m1, m2, l1, lc1, lc2, i1, i2, g) =
        (LINK_MASS_1, LINK_MASS_2, LINK_LENGTH_1, LINK_COM_POS_1, LINK_COM_POS_2, LINK_MOI, LINK_MOI, 9.8);
    let [theta1, theta2, dtheta1, dtheta2, a] = *y;
    let d1 = m1 * py_pow2(lc1) + m2 * (py_pow2(l1) + py_pow2(lc2) + 2.0 * l1 * lc2 * theta2.cos()) + i1 + i2;
    let d2 = m2 * (py_pow2(lc2) + l1 * lc2 * theta2.cos()) + i2;
    let phi2 = m2 * lc2 * g * (theta1 + theta2 - PI / 2.0).cos();
    let phi1 = -m2 * l1 * lc2 * py_pow2(dtheta2) * theta2.sin()
        - 2.0 * m2 * l1 * lc2 * dtheta2 * dtheta1 * theta2.sin()
        + (m1 * lc1 + m2 * l1) * g * (theta1 - PI / 2.0).cos()
        + phi2;
    let ddtheta2 = (a + d2 / d1 * phi1 - m2 * l1 * lc2 * py_pow2(dtheta1) * theta2.sin() - phi2)
        / (m2 * py_pow2(lc2) + i2 - py_pow2(d2) / d1);
    let ddtheta1 = -(d2 * ddtheta2 + phi1) / d1;
    [dtheta1, dtheta2, ddtheta1, ddtheta2, 0.0]
}

/// Gymnasium's `rk4` over `t = [0, dt]`: one classical Runge–Kutta step.
fn rk4(y0: [f64; 5], dt: f64) -> [f64; 5] {
    let dt2 = dt / 2.0;
    let shifted = |k: &[f64; 5], h: f64| std::array::from_fn(|i| y0[i] + h * k[i]);
    let k1 = derivatives(&y0);
    let k2 = derivatives(&shifted(&k1, dt2));
    let k3 = derivatives(&shifted(&k2, dt2));
    let k4 = derivatives(&shifted(&k3, dt));
    std::array::from_fn(|i| y0[i] + dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]))
}

fn wrap(mut x: f64, m: f64, big_m: f64) -> f64 {
    let diff = big_m - m;
    while x > big_m {
        x -= diff;
    }
    while x < m {
        x += diff;
    }
    x
}

/// Python's `min(max(x, m), M)`.
fn bound(x: f64, m: f64, big_m: f64) -> f64 {
    let low = if m > x { m } else { x };
    if big_m < low { big_m } else { low }
}

impl Environment for GymAcrobot {
    spec_and_stream!();

    fn reset(&mut self, seed: Option<u64>, observation: &mut [f64]) {
        let rng = self.random.reseed(seed);
        for s in &mut self.state {
            *s = as_f32(rng.uniform(-0.1, 0.1));
        }
        self.limit.reset();
        self.observe(observation);
    }

    fn step(&mut self, action: usize, observation: &mut [f64]) -> StepOutcome {
        let [t1, t2, v1, v2] = self.state;
        let next = rk4([t1, t2, v1, v2, TORQUES[action]], DT);
        self.state = [
            wrap(next[0], -PI, PI),
            wrap(next[1], -PI, PI),
            bound(next[2], -MAX_VEL_1, MAX_VEL_1),
            bound(next[3], -MAX_VEL_2, MAX_VEL_2),
        ];
        let [t1, t2, _, _] = self.state;
        let terminated = -t1.cos() - (t2 + t1).cos() > 1.0;
        self.observe(observation);
        StepOutcome { reward: if terminated { 0.0 } else { -1.0 }, terminated, truncated: self.limit.tick() }
    }
}

use super::{GymRandom, TimeLimit, as_f32, py_pow2, py_pow2_f32};
use crate::env::{ActionSpace, EnvSpec, Environment, ObservationDim, StepOutcome, Terminal};
use std::f64::consts::PI;

/// Gymnasium's `Pendulum-v1` (g = 10): θ ~ U(−π, π), θ̇ ~ U(−1, 1); torque clipped to ±2 and
/// used as a `float32`, as Gymnasium's action space holds it; reward
/// `−(θ_n² + 0.1 θ̇² + 0.001 u²)`; never terminates; truncated after 200 steps; an episode
/// succeeds when it ends upright ([`Terminal::Upright`]). Observations
/// are `(cos θ, sin θ, θ̇)`. For FRIQ the torque is discretised: action `i` applies
/// `spec().actions[i]` (−2, 0, 2 N m); [`GymPendulum::step_torque`] takes any torque.
///
/// # Examples
/// ```
/// use hfriq::env::{Environment, gym::GymPendulum};
/// let mut env = GymPendulum::new();
/// let mut obs = [0.0; 3];
/// env.reset(Some(0), &mut obs);
/// let out = env.step_torque(0.5, &mut obs);
/// assert!(out.reward <= 0.0 && !out.terminated);
/// ```
#[derive(Debug, Clone)]
pub struct GymPendulum {
    spec: EnvSpec,
    random: GymRandom,
    limit: TimeLimit,
    theta: f64,
    theta_dot: f64,
}

const MAX_SPEED: f64 = 8.0;
const MAX_TORQUE: f64 = 2.0;
const DT: f64 = 0.05;
const G: f64 = 10.0;
const M: f64 = 1.0;
const L: f64 = 1.0;

/// Gymnasium's `angle_normalize`: numpy's floored remainder.
fn angle_normalize(x: f64) -> f64 {
    let b = 2.0 * PI;
    let mut m = (x + PI) % b;
    if m != 0.0 && (m < 0.0) != (b < 0.0) {
        m += b;
    }
    m - PI
}

impl GymPendulum {
    /// The environment before its first reset.
    pub fn new() -> Self {
        let spec = EnvSpec {
            name: "gym-pendulum".into(),
            observation: vec![
                ObservationDim::new("cos_theta", -1.0, 1.0),
                ObservationDim::new("sin_theta", -1.0, 1.0),
                ObservationDim::new("velocity", -MAX_SPEED, MAX_SPEED),
            ],
            action_name: "torque".into(),
            actions: vec![-2.0, 0.0, 2.0],
            action_space: ActionSpace::Continuous { lo: -MAX_TORQUE, hi: MAX_TORQUE },
            terminal: Terminal::Upright,
            time_limit: Some(200),
            // 200 steps between about -16.3 and 0
            reward_scale: 3300.0,
        };
        Self { spec, random: GymRandom::new(), limit: TimeLimit::new(200), theta: 0.0, theta_dot: 0.0 }
    }

    fn observe(&self, observation: &mut [f64]) {
        observation[0] = as_f32(self.theta.cos());
        observation[1] = as_f32(self.theta.sin());
        observation[2] = as_f32(self.theta_dot);
    }

    /// One step with torque `torque`, rounded to `float32` first as Gymnasium's action space
    /// holds it (`env.step(np.array([torque], dtype=np.float32))`).
    pub fn step_torque(&mut self, torque: f64, observation: &mut [f64]) -> StepOutcome {
        // numpy 2 keeps float32 arithmetic where a Python float meets a float32.
        let u = (torque as f32).clamp(-MAX_TORQUE as f32, MAX_TORQUE as f32);
        let (th, thdot) = (self.theta, self.theta_dot);
        let costs = py_pow2(angle_normalize(th)) + 0.1 * py_pow2(thdot) + f64::from(0.001_f64 as f32 * py_pow2_f32(u));
        let torque_term = f64::from((3.0 / (M * py_pow2(L))) as f32 * u);
        let mut new_thdot = thdot + (3.0 * G / (2.0 * L) * th.sin() + torque_term) * DT;
        new_thdot = new_thdot.clamp(-MAX_SPEED, MAX_SPEED);
        self.theta = th + new_thdot * DT;
        self.theta_dot = new_thdot;
        self.observe(observation);
        StepOutcome { reward: -costs, terminated: false, truncated: self.limit.tick() }
    }
}

impl Default for GymPendulum {
    fn default() -> Self {
        Self::new()
    }
}

impl Environment for GymPendulum {
    spec_and_stream!();

    fn reset(&mut self, seed: Option<u64>, observation: &mut [f64]) {
        let rng = self.random.reseed(seed);
        self.theta = rng.uniform(-PI, PI);
        self.theta_dot = rng.uniform(-1.0, 1.0);
        self.limit.reset();
        self.observe(observation);
    }

    fn step(&mut self, action: usize, observation: &mut [f64]) -> StepOutcome {
        self.step_torque(self.spec.actions[action], observation)
    }

    fn step_continuous(&mut self, value: f64, observation: &mut [f64]) -> Option<StepOutcome> {
        Some(self.step_torque(value, observation))
    }
}

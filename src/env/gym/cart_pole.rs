use super::{GymRandom, TimeLimit, as_f32};
use crate::env::{ActionSpace, EnvSpec, Environment, ObservationDim, StepOutcome, Terminal};

/// Gymnasium's `CartPole-v1`: state ~ U(−0.05, 0.05)⁴; Euler steps of 0.02 s under a push of
/// ±10 N; reward 1 a step (and on the terminating step); terminated when |x| > 2.4 or
/// |θ| > 12°; truncated after 500 steps. Actions 0 and 1 push left and right.
///
/// # Examples
/// ```
/// use hfriq::env::{Environment, gym::GymCartPole};
/// let mut env = GymCartPole::new();
/// let mut obs = [0.0; 4];
/// env.reset(Some(0), &mut obs);
/// let out = env.step(1, &mut obs);
/// assert_eq!((out.reward, out.terminated, out.truncated), (1.0, false, false));
/// ```
#[derive(Debug, Clone)]
pub struct GymCartPole {
    spec: EnvSpec,
    random: GymRandom,
    limit: TimeLimit,
    state: [f64; 4],
    steps_beyond_terminated: Option<usize>,
}

const GRAVITY: f64 = 9.8;
const MASS_POLE: f64 = 0.1;
const TOTAL_MASS: f64 = MASS_POLE + 1.0;
const LENGTH: f64 = 0.5;
const POLEMASS_LENGTH: f64 = MASS_POLE * LENGTH;
const FORCE_MAG: f64 = 10.0;
const TAU: f64 = 0.02;
const X_THRESHOLD: f64 = 2.4;

fn theta_threshold() -> f64 {
    12.0 * 2.0 * std::f64::consts::PI / 360.0
}

impl GymCartPole {
    /// The environment before its first reset.
    pub fn new() -> Self {
        let theta = theta_threshold();
        let spec = EnvSpec {
            name: "gym-cart-pole".into(),
            observation: vec![
                ObservationDim::new("cart_position", -2.0 * X_THRESHOLD, 2.0 * X_THRESHOLD),
                ObservationDim::new("cart_velocity", f64::NEG_INFINITY, f64::INFINITY),
                ObservationDim::new("pole_angle", -2.0 * theta, 2.0 * theta),
                ObservationDim::new("pole_velocity", f64::NEG_INFINITY, f64::INFINITY),
            ],
            action_name: "push".into(),
            actions: vec![-1.0, 1.0],
            action_space: ActionSpace::Discrete,
            terminal: Terminal::Failure,
            time_limit: Some(500),
            // 0 to 500 steps at +1
            reward_scale: 500.0,
        };
        Self {
            spec,
            random: GymRandom::new(),
            limit: TimeLimit::new(500),
            state: [0.0; 4],
            steps_beyond_terminated: None,
        }
    }
}

impl Default for GymCartPole {
    fn default() -> Self {
        Self::new()
    }
}

fn observe(state: &[f64; 4], observation: &mut [f64]) {
    for (o, &s) in observation.iter_mut().zip(state) {
        *o = as_f32(s);
    }
}

impl Environment for GymCartPole {
    spec_and_stream!();

    fn reset(&mut self, seed: Option<u64>, observation: &mut [f64]) {
        let rng = self.random.reseed(seed);
        for s in &mut self.state {
            *s = rng.uniform(-0.05, 0.05);
        }
        self.steps_beyond_terminated = None;
        self.limit.reset();
        observe(&self.state, observation);
    }

    fn step(&mut self, action: usize, observation: &mut [f64]) -> StepOutcome {
        let [x, x_dot, theta, theta_dot] = self.state;
        let force = if action == 1 { FORCE_MAG } else { -FORCE_MAG };
        let (sin, cos) = (theta.sin(), theta.cos());
        let temp = (force + POLEMASS_LENGTH * (theta_dot * theta_dot) * sin) / TOTAL_MASS;
        let theta_acc = (GRAVITY * sin - cos * temp) / (LENGTH * (4.0 / 3.0 - MASS_POLE * (cos * cos) / TOTAL_MASS));
        let x_acc = temp - POLEMASS_LENGTH * theta_acc * cos / TOTAL_MASS;
        self.state = [x + TAU * x_dot, x_dot + TAU * x_acc, theta + TAU * theta_dot, theta_dot + TAU * theta_acc];
        let [x, _, theta, _] = self.state;
        let limit = theta_threshold();
        // Gymnasium's four comparisons (a range test would say the same).
        let terminated = !(-X_THRESHOLD..=X_THRESHOLD).contains(&x) || !(-limit..=limit).contains(&theta);
        let reward = if !terminated {
            1.0
        } else if let Some(beyond) = &mut self.steps_beyond_terminated {
            *beyond += 1;
            0.0
        } else {
            self.steps_beyond_terminated = Some(0);
            1.0
        };
        observe(&self.state, observation);
        StepOutcome { reward, terminated, truncated: self.limit.tick() }
    }
}

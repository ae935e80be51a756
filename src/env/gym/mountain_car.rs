use super::{GymRandom, TimeLimit, as_f32};
use crate::env::{ActionSpace, EnvSpec, Environment, ObservationDim, StepOutcome, Terminal};

/// Gymnasium's `MountainCar-v0`: start at position ~ U(−0.6, −0.4) with zero velocity;
/// `v += (a − 1)·0.001 − 0.0025 cos 3x`, clipped to ±0.07; `x += v`, clipped to [−1.2, 0.6],
/// an inelastic wall on the left; reward −1 a step; terminated at `x >= 0.5` (with `v >= 0`);
/// truncated after 200 steps. Actions 0, 1, 2 push left, not at all, right.
///
/// # Examples
/// ```
/// use hfriq::env::{Environment, gym::GymMountainCar};
/// let mut env = GymMountainCar::new();
/// let mut obs = [0.0; 2];
/// env.reset(Some(42), &mut obs); // gymnasium: env.reset(seed=42)
/// assert_eq!(obs, [-0.4452087879180908, 0.0]); // as Gymnasium prints it
/// ```
#[derive(Debug, Clone)]
pub struct GymMountainCar {
    spec: EnvSpec,
    random: GymRandom,
    limit: TimeLimit,
    position: f64,
    velocity: f64,
}

const FORCE: f64 = 0.001;
const GRAVITY: f64 = 0.0025;
const MIN_POSITION: f64 = -1.2;
const MAX_POSITION: f64 = 0.6;
const MAX_SPEED: f64 = 0.07;
const GOAL_POSITION: f64 = 0.5;

impl GymMountainCar {
    /// The environment before its first reset.
    pub fn new() -> Self {
        let spec = EnvSpec {
            name: "gym-mountain-car".into(),
            observation: vec![
                ObservationDim::new("position", MIN_POSITION, MAX_POSITION),
                ObservationDim::new("velocity", -MAX_SPEED, MAX_SPEED),
            ],
            action_name: "force".into(),
            actions: vec![-1.0, 0.0, 1.0],
            action_space: ActionSpace::Discrete,
            terminal: Terminal::Goal,
            time_limit: Some(200),
            // 200 steps at -1
            reward_scale: 200.0,
        };
        Self { spec, random: GymRandom::new(), limit: TimeLimit::new(200), position: -0.5, velocity: 0.0 }
    }

    fn observe(&self, observation: &mut [f64]) {
        observation[0] = as_f32(self.position);
        observation[1] = as_f32(self.velocity);
    }
}

impl Default for GymMountainCar {
    fn default() -> Self {
        Self::new()
    }
}

impl Environment for GymMountainCar {
    spec_and_stream!();

    fn reset(&mut self, seed: Option<u64>, observation: &mut [f64]) {
        self.position = self.random.reseed(seed).uniform(-0.6, -0.4);
        self.velocity = 0.0;
        self.limit.reset();
        self.observe(observation);
    }

    fn step(&mut self, action: usize, observation: &mut [f64]) -> StepOutcome {
        let push = action as f64 - 1.0;
        // Python's `v += a + b` adds the sum.
        let mut velocity = self.velocity + (push * FORCE + (3.0 * self.position).cos() * (-GRAVITY));
        velocity = velocity.clamp(-MAX_SPEED, MAX_SPEED);
        let mut position = self.position + velocity;
        position = position.clamp(MIN_POSITION, MAX_POSITION);
        if position == MIN_POSITION && velocity < 0.0 {
            velocity = 0.0;
        }
        let terminated = position >= GOAL_POSITION && velocity >= 0.0;
        self.position = position;
        self.velocity = velocity;
        self.observe(observation);
        StepOutcome { reward: -1.0, terminated, truncated: self.limit.tick() }
    }
}

use super::{ActionSpace, EnvSpec, Environment, ObservationDim, StepOutcome, Terminal};

/// Mountain car with the reference framework's physics (docs/design.md §3.2): start at (−0.5, 0);
/// `v' = (v + 0.001 a − 0.0025 cos 3x) · 0.999` clipped to ±0.07, `x' = x + v'`, a wall at
/// −1.5 that stops the car; reward −10 a step and +1000 on reaching `x' >= 0.45`, which ends
/// the episode. No time limit of its own: the learner sets the episode length.
///
/// # Examples
/// ```
/// use hfriq::env::{Environment, MountainCar};
/// let mut env = MountainCar::new();
/// let mut obs = [0.0; 2];
/// env.reset(None, &mut obs);
/// assert_eq!(obs, [-0.5, 0.0]);
/// let out = env.step(2, &mut obs); // push right
/// assert_eq!(out.reward, -10.0);
/// assert!(obs[1] > 0.0);
/// ```
#[derive(Debug, Clone)]
pub struct MountainCar {
    spec: EnvSpec,
    position: f64,
    velocity: f64,
}

impl MountainCar {
    /// Goal position.
    pub const GOAL: f64 = 0.45;
    /// Left wall.
    pub const WALL: f64 = -1.5;
    /// Velocity bound.
    pub const MAX_SPEED: f64 = 0.07;

    /// The state after one step with `force` from `(position, velocity)`: the physics alone,
    /// for planners that look ahead ([`crate::knowledge::MountainCarOracle`]).
    pub fn transition(position: f64, velocity: f64, force: f64) -> (f64, f64) {
        // Left-to-right evaluation, as the reference writes it.
        let mut v = (velocity + 0.001 * force - 0.0025 * (3.0 * position).cos()) * 0.999;
        v = v.clamp(-Self::MAX_SPEED, Self::MAX_SPEED);
        let mut x = position + v;
        if x <= Self::WALL {
            x = Self::WALL;
            v = 0.0;
        }
        (x, v)
    }

    /// A car at the start state.
    pub fn new() -> Self {
        let spec = EnvSpec {
            name: "mountain-car".into(),
            observation: vec![
                ObservationDim { name: "position".into(), lo: Self::WALL, hi: Self::GOAL + Self::MAX_SPEED },
                ObservationDim { name: "velocity".into(), lo: -Self::MAX_SPEED, hi: Self::MAX_SPEED },
            ],
            action_name: "force".into(),
            actions: vec![-1.0, 0.0, 1.0],
            action_space: ActionSpace::Discrete,
            terminal: Terminal::Goal,
            time_limit: None,
            // 1000 steps at -10
            reward_scale: 10000.0,
        };
        Self { spec, position: -0.5, velocity: 0.0 }
    }
}

impl Default for MountainCar {
    fn default() -> Self {
        Self::new()
    }
}

impl Environment for MountainCar {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, _seed: Option<u64>, observation: &mut [f64]) {
        self.position = -0.5;
        self.velocity = 0.0;
        observation[0] = self.position;
        observation[1] = self.velocity;
    }

    fn step(&mut self, action: usize, observation: &mut [f64]) -> StepOutcome {
        let (x, v) = Self::transition(self.position, self.velocity, self.spec.actions[action]);
        self.position = x;
        self.velocity = v;
        observation[0] = x;
        observation[1] = v;
        let terminated = x >= Self::GOAL;
        StepOutcome { reward: if terminated { 1000.0 } else { -10.0 }, terminated, truncated: false }
    }
}

use super::{ActionSpace, EnvSpec, Environment, ObservationDim, StepOutcome, Terminal};
use std::f64::consts::PI;

/// Acrobot of the FRIQ-learning framework's C port: two links hanging from a pivot, a torque
/// of −1, 0 or 1 at the joint between them. Every episode starts hanging still at
/// `(θ1, θ2, θ̇1, θ̇2) = (0, 0, 0, 0)`. A step computes the accelerations once and applies
/// them in four Euler substeps of 0.05 s, clamping the velocities to ±4π and ±9π, then
/// clamps (does not wrap) both angles to [−π, π]. The tip height is `−cos θ1 − cos θ2` (the
/// second angle taken as absolute); reaching 1 ends the episode with reward 1000, every
/// other step costs 10. No time limit of its own: the learner sets the episode length.
///
/// Every expression is evaluated as the reference brackets it, one rounding per operation.
///
/// # Examples
/// ```
/// use hfriq::env::{Acrobot, Environment};
/// let mut env = Acrobot::new();
/// let mut obs = [0.0; 4];
/// env.reset(None, &mut obs);
/// let out = env.step(2, &mut obs); // torque +1
/// assert_eq!((out.reward, out.terminated), (-10.0, false));
/// assert!(obs[3] > 0.0);
/// ```
#[derive(Debug, Clone)]
pub struct Acrobot {
    spec: EnvSpec,
    state: [f64; 4],
}

const MAX_SPEED_1: f64 = 4.0 * PI;
const MAX_SPEED_2: f64 = 9.0 * PI;
const DT: f64 = 0.05;
const SUBSTEPS: usize = 4;
/// `(m2 lc2) g` = 0.5 · 9.8.
const PHI2_GAIN: f64 = 4.9;
/// `(m1 lc1 + m2 l1) g` = 1.5 · 9.8, which is 14.700000000000001 in binary64.
const PHI1_GAIN: f64 = 1.5 * 9.8;
/// `m2 lc2² + I2`.
const INERTIA_2: f64 = 1.25;

impl Acrobot {
    /// An acrobot hanging still.
    pub fn new() -> Self {
        let spec = EnvSpec {
            name: "acrobot".into(),
            observation: vec![
                ObservationDim::new("angle_1", -PI, PI),
                ObservationDim::new("angle_2", -PI, PI),
                ObservationDim::new("velocity_1", -MAX_SPEED_1, MAX_SPEED_1),
                ObservationDim::new("velocity_2", -MAX_SPEED_2, MAX_SPEED_2),
            ],
            action_name: "torque".into(),
            actions: vec![-1.0, 0.0, 1.0],
            action_space: ActionSpace::Discrete,
            terminal: Terminal::Goal,
            time_limit: None,
            // 1000 steps at -10
            reward_scale: 10000.0,
        };
        Self { spec, state: [0.0; 4] }
    }
}

impl Default for Acrobot {
    fn default() -> Self {
        Self::new()
    }
}

impl Environment for Acrobot {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, _seed: Option<u64>, observation: &mut [f64]) {
        self.state = [0.0; 4];
        observation.copy_from_slice(&self.state);
    }

    fn step(&mut self, action: usize, observation: &mut [f64]) -> StepOutcome {
        let torque = self.spec.actions[action];
        let [mut theta1, mut theta2, mut dtheta1, mut dtheta2] = self.state;
        let (s2, c2) = theta2.sin_cos();
        let d1 = ((0.25 + (1.25 + c2)) + 1.0) + 1.0;
        let d2 = (0.25 + 0.5 * c2) + 1.0;
        let phi2 = PHI2_GAIN * ((theta1 + theta2) - PI / 2.0).cos();
        let phi1 = ((-0.5 * dtheta2) * s2) * (dtheta2 - 2.0 * dtheta1) + PHI1_GAIN * (theta1 - PI / 2.0).cos() + phi2;
        let acc2 =
            (((torque + phi1 * (d2 / d1)) - ((0.5 * dtheta1) * dtheta1) * s2) - phi2) / (INERTIA_2 - (d2 * d2) / d1);
        let acc1 = -(d2 * acc2 + phi1) / d1;
        for _ in 0..SUBSTEPS {
            dtheta1 = (dtheta1 + acc1 * DT).clamp(-MAX_SPEED_1, MAX_SPEED_1);
            theta1 += dtheta1 * DT;
            dtheta2 = (dtheta2 + acc2 * DT).clamp(-MAX_SPEED_2, MAX_SPEED_2);
            theta2 += dtheta2 * DT;
        }
        self.state = [theta1.clamp(-PI, PI), theta2.clamp(-PI, PI), dtheta1, dtheta2];
        observation.copy_from_slice(&self.state);
        let [theta1, theta2, ..] = self.state;
        let tip = (0.0 - theta1.cos()) - theta2.cos();
        let reached = tip >= 1.0;
        StepOutcome { reward: if reached { 1000.0 } else { -10.0 }, terminated: reached, truncated: false }
    }
}

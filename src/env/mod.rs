//! Environments behind one Gymnasium-style contract: [`Environment::reset`] and
//! [`Environment::step`], plus an [`EnvSpec`] describing the observation, the discrete action
//! set and the rewards a learner needs.

mod acrobot;
mod cart_pole;
pub mod gym;
mod mountain_car;

pub use acrobot::Acrobot;
pub use cart_pole::{CART_POLE_ACTIONS, CartPole};
pub use mountain_car::MountainCar;

use thiserror::Error;

/// One observation dimension: its name and the bounds its values keep to.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservationDim {
    /// Name (`position`).
    pub name: String,
    /// Smallest value the environment returns.
    pub lo: f64,
    /// Largest value the environment returns.
    pub hi: f64,
}

impl ObservationDim {
    /// A dimension `name` with values in `[lo, hi]` (infinite where the environment sets no bound).
    pub fn new(name: &str, lo: f64, hi: f64) -> Self {
        Self { name: name.into(), lo, hi }
    }
}

/// What reaching a terminal state means.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Terminal {
    /// The goal: an episode succeeds by terminating (Mountain car, Acrobot).
    Goal,
    /// A failure: an episode succeeds by lasting to its end (cart-pole: the pole fell).
    Failure,
    /// The environment never terminates: every episode counts as a success, and success is a
    /// matter of reward.
    Never,
    /// The environment never terminates, and an episode succeeds when it ends with the
    /// pendulum balanced: its last observation `(cos θ, sin θ, θ̇)` with cos θ at least
    /// [`UPRIGHT_COS`] and |θ̇| at most [`UPRIGHT_SPEED`] (Pendulum). A policy that leaves
    /// the pendulum hanging, or spinning through the top, fails there, whatever its mean
    /// reward.
    Upright,
}

/// The least cos θ of a pendulum that [`Terminal::Upright`] counts as upright: within about
/// 26 degrees of the top. Pendulum-v1's episodes that swing up end above 0.95 and those that
/// do not below 0.5 (docs/results.md).
pub const UPRIGHT_COS: f64 = 0.9;

/// The largest angular speed (rad/s) of a pendulum that [`Terminal::Upright`] counts as
/// balanced, so that one spinning through the top at the last step is not.
pub const UPRIGHT_SPEED: f64 = 1.0;

impl Terminal {
    /// A word for an episode that ended in a terminal state.
    pub fn word(self) -> &'static str {
        match self {
            Terminal::Goal => "reached the goal",
            Terminal::Failure => "failed",
            Terminal::Never | Terminal::Upright => "terminated",
        }
    }

    /// Whether an episode that did (`terminated`) or did not end in a terminal state, with
    /// `last_observation` its last observation, succeeded.
    ///
    /// # Examples
    /// ```
    /// use hfriq::env::Terminal;
    /// assert!(Terminal::Goal.succeeded(true, &[0.5, 0.0]));
    /// assert!(!Terminal::Failure.succeeded(true, &[0.1]));
    /// assert!(Terminal::Upright.succeeded(false, &[0.99, 0.1, 0.0]));
    /// assert!(!Terminal::Upright.succeeded(false, &[-0.95, 0.3, 1.0]), "hanging");
    /// assert!(!Terminal::Upright.succeeded(false, &[0.99, 0.1, 6.0]), "spinning through the top");
    /// ```
    pub fn succeeded(self, terminated: bool, last_observation: &[f64]) -> bool {
        match self {
            Terminal::Goal => terminated,
            Terminal::Failure => !terminated,
            Terminal::Never => true,
            Terminal::Upright => match last_observation {
                [cos, _, speed, ..] => *cos >= UPRIGHT_COS && speed.abs() <= UPRIGHT_SPEED,
                _ => false,
            },
        }
    }
}

/// The environment's own action space, as Gymnasium declares it.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ActionSpace {
    /// Actions are the indices of [`EnvSpec::actions`].
    Discrete,
    /// Any value in `[lo, hi]`; [`EnvSpec::actions`] is the discretisation FRIQ uses.
    Continuous {
        /// Smallest value.
        lo: f64,
        /// Largest value.
        hi: f64,
    },
}

/// What an environment looks like from outside.
#[derive(Debug, Clone, PartialEq)]
pub struct EnvSpec {
    /// Registered name (`mountain-car`).
    pub name: String,
    /// The observation dimensions, in order.
    pub observation: Vec<ObservationDim>,
    /// Name of the action dimension (`force`).
    pub action_name: String,
    /// The discrete action set: `step(i)` applies `actions[i]`.
    pub actions: Vec<f64>,
    /// The environment's own action space.
    pub action_space: ActionSpace,
    /// What a terminal state means.
    pub terminal: Terminal,
    /// Steps after which the environment itself truncates an episode, if it does.
    pub time_limit: Option<usize>,
    /// How far apart the total rewards of a bad and a good episode lie (Mountain car: 1000
    /// steps at -10). Tolerances on rewards are fractions of it,
    /// so they follow the environment.
    pub reward_scale: f64,
}

/// What one step returned, besides the observation written into the caller's buffer.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepOutcome {
    /// Immediate reward.
    pub reward: f64,
    /// The episode ended in a terminal state (the goal).
    pub terminated: bool,
    /// The episode was cut by the environment's time limit.
    pub truncated: bool,
}

/// The Gymnasium contract, allocation-free: observations are written into a caller's buffer
/// of `spec().observation.len()` values.
pub trait Environment: Send {
    /// The description of this environment.
    fn spec(&self) -> &EnvSpec;
    /// Start an episode; `seed` reseeds the environment's random stream where it has one.
    fn reset(&mut self, seed: Option<u64>, observation: &mut [f64]);
    /// Apply action number `action` (an index into `spec().actions`).
    fn step(&mut self, action: usize, observation: &mut [f64]) -> StepOutcome;
    /// Apply a value of a continuous action space ([`ActionSpace::Continuous`]); `None` where
    /// the space is discrete.
    fn step_continuous(&mut self, _value: f64, _observation: &mut [f64]) -> Option<StepOutcome> {
        None
    }
    /// The environment's own random stream, where it has one (a checkpoint keeps it so a
    /// resumed run draws the same start states).
    fn random_state(&self) -> Option<rand_pcg::Pcg64> {
        None
    }
    /// Continue from a stream [`Environment::random_state`] returned.
    fn set_random_state(&mut self, _state: rand_pcg::Pcg64) {}
}

/// Errors of the environment room.
#[derive(Debug, Error, Clone, PartialEq)]
#[allow(missing_docs)] // the variant docs name the fields
pub enum EnvError {
    /// No environment has that name.
    #[error("unknown environment '{name}'{suggestion} (available: {available})")]
    Unknown { name: String, suggestion: String, available: String },
}

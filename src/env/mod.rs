//! Environments behind one Gymnasium-style contract: [`Environment::reset`] and
//! [`Environment::step`], plus an [`EnvSpec`] describing the observation, the discrete action
//! set and the rewards a learner needs.

mod mountain_car;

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
    /// The largest immediate reward the environment gives (`g_max` of the paper).
    pub max_reward: f64,
    /// Steps after which the environment itself truncates an episode, if it does.
    pub time_limit: Option<usize>,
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
}

/// Errors of the environment room.
#[derive(Debug, Error, Clone, PartialEq)]
#[allow(missing_docs)] // the variant docs name the fields
pub enum EnvError {
    /// No environment has that name.
    #[error("unknown environment '{name}' (available: {available})")]
    Unknown { name: String, available: String },
}

/// Names of the available environments.
pub const ENVIRONMENTS: &[&str] = &["mountain-car"];

/// The environment registered as `name`.
///
/// # Errors
/// [`EnvError::Unknown`] listing the available names.
pub fn by_name(name: &str) -> Result<Box<dyn Environment>, EnvError> {
    match name {
        "mountain-car" => Ok(Box::new(MountainCar::new())),
        _ => Err(EnvError::Unknown { name: name.to_string(), available: ENVIRONMENTS.join(", ") }),
    }
}

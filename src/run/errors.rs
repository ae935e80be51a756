use crate::fri::FriError;
use crate::rules::RuleError;
use std::sync::atomic::{AtomicBool, Ordering};
use thiserror::Error;

/// Errors of configuring and running a learner.
#[derive(Debug, Error)]
#[allow(missing_docs)] // the variant docs name the fields
pub enum LearnError {
    /// A parameter outside what it allows; names the field.
    #[error("{field}: {reason}")]
    InvalidParameter { field: String, reason: String },
    /// No preset has that name.
    #[error("unknown preset '{name}'{suggestion} (available: {available})")]
    UnknownPreset { name: String, suggestion: String, available: String },
    /// The preset is not defined for the environment.
    #[error("preset '{preset}' is not defined for environment '{env}' (its presets: {available})")]
    PresetNotForEnv { preset: String, env: String, available: String },
    /// A setting's key names no parameter here.
    #[error("'{key}' is not a parameter here{hint}")]
    UnknownSetting { key: String, hint: String },
    /// A run resumed with an episode budget below the episodes it has already run.
    #[error("max_episodes {max_episodes}: the run in {} has already run {episodes} episodes", run.display())]
    BudgetSpent { max_episodes: usize, episodes: usize, run: std::path::PathBuf },
    /// A value became NaN or infinite during learning.
    #[error("numerical failure at episode {episode}, step {step}: {what}")]
    NotFinite { episode: usize, step: usize, what: String },
    /// The run was interrupted inside an episode (the trainer's interrupt flag was set).
    #[error("interrupted during episode {episode}")]
    Interrupted { episode: usize },
    /// Interpolation failed (an observation outside its universe, an empty rule base).
    #[error("interpolation at episode {episode}, step {step}: {source}")]
    Interpolation { episode: usize, step: usize, source: FriError },
    /// Building the FIVE interpolator from the configuration failed.
    #[error("interpolator: {0}")]
    Five(#[from] FriError),
    /// A rule-base error.
    #[error(transparent)]
    Rules(#[from] RuleError),
}

impl LearnError {
    pub(crate) fn param(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::InvalidParameter { field: field.into(), reason: reason.into() }
    }
}

/// [`LearnError::Interrupted`] in `episode` when `flag` is set: the check every learning step
/// makes, so that an interrupt stops a run inside an episode.
///
/// # Errors
/// [`LearnError::Interrupted`] when the flag is set.
pub fn check_interrupt(flag: Option<&AtomicBool>, episode: usize) -> Result<(), LearnError> {
    if flag.is_some_and(|f| f.load(Ordering::Relaxed)) { Err(LearnError::Interrupted { episode }) } else { Ok(()) }
}

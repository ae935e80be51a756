use crate::fri::FriError;
use crate::rules::RuleError;
use std::sync::atomic::{AtomicBool, Ordering};
use thiserror::Error;

/// Errors of configuring and running a learner.
#[derive(Debug, Error)]
#[allow(missing_docs)] // the variant docs name the fields
pub enum LearnError {
    /// A parameter outside what it allows; names the field.
    #[error("{field}: {}", short_numbers(reason))]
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
    #[error("numerical failure at episode {episode}, step {step}: {}", short_numbers(what))]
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

/// `text` with every number of more than 17 digits (an f64 printed in full, such as 1e308's 309
/// digits) in scientific notation.
///
/// # Examples
/// ```
/// let long = format!("{} must lie in [0, 1]", 1e300);
/// assert_eq!(hfriq::run::short_numbers(&long), "1e300 must lie in [0, 1]");
/// assert_eq!(hfriq::run::short_numbers("-2.5e3 and 1234.5"), "-2.5e3 and 1234.5");
/// ```
pub fn short_numbers(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(start) = rest.find(|c: char| c.is_ascii_digit()) {
        out.push_str(&rest[..start]);
        let number = &rest[start..];
        let end = number.find(|c: char| !(c.is_ascii_digit() || c == '.')).unwrap_or(number.len());
        let digits = number[..end].chars().filter(char::is_ascii_digit).count();
        match number[..end].parse::<f64>() {
            Ok(x) if digits > 17 => out.push_str(&format!("{x:e}")),
            _ => out.push_str(&number[..end]),
        }
        rest = &number[end..];
    }
    out.push_str(rest);
    out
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

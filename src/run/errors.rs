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
/// digits) in scientific notation: a number standing alone (not part of a word, an id or a
/// quoted string) whose value is finite; everything else is left as it is.
///
/// # Examples
/// ```
/// let long = format!("{} must lie in [0, 1]", 1e300);
/// assert_eq!(hfriq::run::short_numbers(&long), "1e300 must lie in [0, 1]");
/// assert_eq!(hfriq::run::short_numbers(&format!("Q = -{}.", 1e20)), "Q = -1e20.");
/// for kept in ["-2.5e3 and 1234.5", "\"run-000000000000000000001\"", "abc123456789012345678901", "v1.2.3"] {
///     assert_eq!(hfriq::run::short_numbers(kept), kept);
/// }
/// let huge = "9".repeat(400);
/// assert_eq!(hfriq::run::short_numbers(&huge), huge, "a value beyond f64 is left as written");
/// ```
pub fn short_numbers(text: &str) -> String {
    let chars: Vec<char> = text.chars().collect();
    let mut out = String::with_capacity(text.len());
    let (mut i, mut quoted) = (0, false);
    let part_of_word = |c: char| c.is_alphanumeric() || matches!(c, '_' | '-' | '.' | '/' | '"');
    while i < chars.len() {
        let c = chars[i];
        if c == '"' {
            quoted = !quoted;
        }
        let starts = c.is_ascii_digit()
            && !quoted
            && match i.checked_sub(1).map(|j| chars[j]) {
                None => true,
                // A sign belongs to the number where nothing of a word stands before it.
                Some('-') => i < 2 || !part_of_word(chars[i - 2]),
                Some(p) => !part_of_word(p),
            };
        if !starts {
            out.push(c);
            i += 1;
            continue;
        }
        let mut end = i;
        while end < chars.len() && chars[end].is_ascii_digit() {
            end += 1;
        }
        // A fraction, but not the full stop that ends a sentence.
        if end + 1 < chars.len() && chars[end] == '.' && chars[end + 1].is_ascii_digit() {
            end += 1;
            while end < chars.len() && chars[end].is_ascii_digit() {
                end += 1;
            }
        }
        let token: String = chars[i..end].iter().collect();
        let alone = end == chars.len() || !(chars[end].is_alphanumeric() || matches!(chars[end], '_' | '"'));
        let digits = token.chars().filter(char::is_ascii_digit).count();
        match token.parse::<f64>() {
            Ok(x) if alone && digits > 17 && x.is_finite() => out.push_str(&format!("{x:e}")),
            _ => out.push_str(&token),
        }
        i = end;
    }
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

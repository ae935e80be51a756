use std::path::PathBuf;
use thiserror::Error;

/// Errors of the rule layer: building rule bases and reading or writing rule-base files.
#[derive(Debug, Error)]
#[allow(missing_docs)] // the variant docs name the fields
pub enum RuleError {
    /// A rule or rule base that does not fit its dimensions.
    #[error("{field}: {reason}")]
    Invalid { field: String, reason: String },
    /// A file that could not be read or written.
    #[error("{path}: {source}")]
    Io { path: PathBuf, source: std::io::Error },
    /// A rule-base file whose text is not the expected JSON.
    #[error("{path}:{line}:{column}: {message}")]
    Syntax { path: PathBuf, line: usize, column: usize, message: String },
    /// A rule-base file that parses but whose content is wrong (names the field).
    #[error("{path}: {field}: {reason}")]
    Content { path: PathBuf, field: String, reason: String },
}

impl RuleError {
    pub(crate) fn invalid(field: impl Into<String>, reason: impl Into<String>) -> Self {
        Self::Invalid { field: field.into(), reason: reason.into() }
    }
}

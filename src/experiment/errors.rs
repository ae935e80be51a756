use crate::rules::RuleError;
use crate::run::LearnError;
use std::path::PathBuf;
use thiserror::Error;

/// Errors of planning, running and collecting experiments.
#[derive(Debug, Error)]
#[allow(missing_docs)] // the variant docs name the fields
pub enum ExperimentError {
    /// A run failed.
    #[error("run {case} #{index} (seed {seed}): {source}")]
    Run { case: String, index: usize, seed: u64, source: LearnError },
    /// A rule-base or expert error while setting a run up.
    #[error("run {case} #{index}: {source}")]
    Setup { case: String, index: usize, source: RuleError },
    /// A file that could not be read or written.
    #[error("{path}: {message}")]
    File { path: PathBuf, message: String },
    /// A file that could not be written (a full disk, a missing folder, …).
    #[error("{path}: {source}")]
    Write { path: PathBuf, source: std::io::Error },
    /// An output folder that holds something this experiment must not overwrite.
    #[error("{path}: {message}")]
    Refused { path: PathBuf, message: String },
    /// Stopped by an interrupt: the runs that finished are kept in the output folder.
    #[error("interrupted: {finished} of {planned} runs finished, kept in {}; the same command with --out {} runs the other {}", .path.join("runs.jsonl").display(), .path.display(), planned - finished)]
    Interrupted { path: PathBuf, finished: usize, planned: usize },
    /// A line of a JSONL file that is not what it should be.
    #[error("{path}:{line}: {message}")]
    Line { path: PathBuf, line: usize, message: String },
    /// A bad experiment description (a sweep spec, a shard, …).
    #[error("{0}")]
    Invalid(String),
}

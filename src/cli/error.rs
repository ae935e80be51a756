use hfriq::env::EnvError;
use hfriq::rules::RuleError;
use hfriq::run::LearnError;
use thiserror::Error;

/// What a command can fail with, and the exit code each gets.
#[derive(Debug, Error)]
pub enum CliError {
    /// Bad usage or bad input (exit 2).
    #[error("{0}")]
    Input(String),
    /// A run that failed (exit 1).
    #[error("{0}")]
    Run(String),
    /// Stopped by SIGINT or SIGTERM (exit 130).
    #[error("{0}")]
    Interrupted(String),
    /// The reader of standard output went away (`| head`): the command ends quietly (exit 0).
    #[error("standard output closed")]
    ClosedPipe,
}

impl CliError {
    /// 2 for bad input, 1 for a failed run, 130 for an interrupted one.
    pub fn exit_code(&self) -> u8 {
        match self {
            CliError::Input(_) => 2,
            CliError::Run(_) => 1,
            CliError::Interrupted(_) => 130,
            CliError::ClosedPipe => 0,
        }
    }
}

impl From<LearnError> for CliError {
    fn from(e: LearnError) -> Self {
        match e {
            LearnError::NotFinite { .. } | LearnError::Interpolation { .. } => CliError::Run(e.to_string()),
            LearnError::Interrupted { .. } => CliError::Interrupted(e.to_string()),
            // The budget is the flag's: say it as the user typed it.
            LearnError::BudgetSpent { max_episodes, episodes, run } => CliError::Input(format!(
                "--max-episodes {max_episodes}: the run in {} has already run {episodes} episodes",
                run.display()
            )),
            LearnError::Rules(r) => r.into(),
            other => CliError::Input(other.to_string()),
        }
    }
}

impl From<RuleError> for CliError {
    fn from(e: RuleError) -> Self {
        match e {
            RuleError::Io { ref path, ref source }
                if source.kind() != std::io::ErrorKind::NotFound || path.exists() =>
            {
                super::io_error(source, e.to_string())
            }
            RuleError::Io { path, source } => CliError::Input(format!("{}: {source}", path.display())),
            other => CliError::Input(other.to_string()),
        }
    }
}

impl From<EnvError> for CliError {
    fn from(e: EnvError) -> Self {
        CliError::Input(e.to_string())
    }
}

//! Checkpoints: the full state of a run between two episodes, written atomically, from which
//! a run continues to the same end as if it had never stopped.

use super::{FriqLearner, FriqParams, TrainerState};
use crate::env::Environment;
use crate::rules::{RuleBase, RuleError, parse_rule_base, rule_base_to_json};
use crate::run::{EpisodeRecord, LearnError, Trainer};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The value of a checkpoint's `format` field.
pub const CHECKPOINT_FORMAT: &str = "hfriq-checkpoint";
/// The checkpoint version this build writes and reads.
pub const CHECKPOINT_VERSION: u32 = 2;

/// What a checkpoint holds of a run between two episodes, kept in memory (a rule base, not its
/// JSON text), so a run interrupted inside the next episode can still be checkpointed as it
/// stood before it.
#[derive(Debug, Clone)]
pub struct RunState {
    env: String,
    env_random: Option<rand_pcg::Pcg64>,
    params: FriqParams,
    trainer: TrainerState,
    rule_base: RuleBase,
}

impl RunState {
    /// The state of `trainer` on `env`, between two episodes.
    pub fn of(trainer: &Trainer<FriqLearner>, env: &dyn Environment) -> Self {
        Self {
            env: env.spec().name.clone(),
            env_random: env.random_state(),
            params: trainer.learner().config().params().clone(),
            trainer: trainer.state(),
            rule_base: trainer.learner().rule_base().clone(),
        }
    }
}

/// A run between two episodes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Checkpoint {
    /// [`CHECKPOINT_FORMAT`].
    pub format: String,
    /// [`CHECKPOINT_VERSION`].
    pub version: u32,
    /// Environment name (environments are reset at every episode, so of their state only
    /// their own random stream is kept, in `env_random`).
    pub env: String,
    /// The environment's random stream, where it has one (the Gymnasium environments).
    #[serde(default)]
    pub env_random: Option<rand_pcg::Pcg64>,
    /// The learner's parameters.
    pub params: FriqParams,
    /// The trainer's state.
    pub trainer: TrainerState,
    /// The rule base, as its JSON file (see [`crate::rules`]).
    pub rule_base: String,
    /// Every episode so far.
    pub episodes: Vec<EpisodeRecord>,
    /// The run's checkpoint interval in episodes, kept so a resumed run goes on with it.
    #[serde(default)]
    pub checkpoint_every: Option<u64>,
}

impl Checkpoint {
    /// The checkpoint of `trainer` on `env` after `episodes`.
    pub fn of(trainer: &Trainer<FriqLearner>, env: &dyn Environment, episodes: &[EpisodeRecord]) -> Self {
        Self::of_state(&RunState::of(trainer, env), episodes)
    }

    /// The checkpoint of a run's `state` between two episodes, after `episodes`.
    pub fn of_state(state: &RunState, episodes: &[EpisodeRecord]) -> Self {
        Self {
            format: CHECKPOINT_FORMAT.into(),
            version: CHECKPOINT_VERSION,
            env: state.env.clone(),
            env_random: state.env_random.clone(),
            params: state.params.clone(),
            trainer: state.trainer.clone(),
            rule_base: rule_base_to_json(&state.rule_base),
            episodes: episodes.to_vec(),
            checkpoint_every: None,
        }
    }

    /// Write atomically to `path`.
    ///
    /// # Errors
    /// [`LearnError::Rules`] with [`RuleError::Io`] when it cannot be written.
    pub fn save(&self, path: &Path) -> Result<(), LearnError> {
        let text = serde_json::to_string(self).map_err(|e| LearnError::param("checkpoint", e.to_string()))?;
        crate::write_atomic(path, text.as_bytes()).map_err(|source| RuleError::Io { path: path.into(), source }.into())
    }

    /// Read a checkpoint (its environment then says what to rebuild it with).
    ///
    /// # Errors
    /// [`LearnError::Rules`] naming the file for an unreadable, foreign, newer or malformed
    /// checkpoint.
    pub fn read(path: &Path) -> Result<Self, LearnError> {
        let text = crate::read_text_bounded(path).map_err(|source| RuleError::Io { path: path.into(), source })?;
        Self::parse(&text, path)
    }

    /// Parse the text of a checkpoint; `path` names it in errors.
    ///
    /// # Errors
    /// As [`Checkpoint::read`].
    pub fn parse(text: &str, path: &Path) -> Result<Self, LearnError> {
        let header: serde_json::Value = serde_json::from_str(text).map_err(|e| RuleError::Syntax {
            path: path.into(),
            line: e.line().max(1),
            column: e.column().max(1),
            message: "not a JSON checkpoint".into(),
        })?;
        let content =
            |field: &str, reason: String| RuleError::Content { path: path.into(), field: field.into(), reason };
        if header["format"].as_str() != Some(CHECKPOINT_FORMAT) {
            return Err(content("format", format!("this is not an {CHECKPOINT_FORMAT} file")).into());
        }
        if header["version"].as_u64() != Some(u64::from(CHECKPOINT_VERSION)) {
            return Err(content(
                "version",
                format!("{} is not supported (this build reads {CHECKPOINT_VERSION})", header["version"]),
            )
            .into());
        }
        // From the text, not the value: the random stream's 128-bit state does not fit a JSON value.
        let checkpoint: Checkpoint = serde_json::from_str(text).map_err(|e| content("(checkpoint)", e.to_string()))?;
        checkpoint.agrees_with_itself().map_err(|(field, reason)| content(field, reason))?;
        Ok(checkpoint)
    }

    /// Whether the trainer's state agrees with the episodes recorded (a hand-edited or
    /// truncated checkpoint would resume to a wrong result): the field that does not, and why.
    fn agrees_with_itself(&self) -> Result<(), (&'static str, String)> {
        let t = &self.trainer;
        let n = self.episodes.len();
        // As `--checkpoint-every` takes it: a checkpoint every 0 episodes is none.
        if self.checkpoint_every == Some(0) {
            return Err(("checkpoint_every", "0: a checkpoint interval is at least 1 episode".into()));
        }
        if t.episode != n {
            return Err(("trainer.episode", format!("{} but {n} episodes are recorded", t.episode)));
        }
        if let Some((k, e)) = self.episodes.iter().enumerate().find(|(k, e)| e.episode != k + 1) {
            return Err(("episodes", format!("entry {k} is episode {}, not {}", e.episode, k + 1)));
        }
        let steps: usize = self.episodes.iter().map(|e| e.steps).sum();
        if t.total_steps != steps {
            return Err(("trainer.total_steps", format!("{} but the episodes took {steps}", t.total_steps)));
        }
        if t.previous.as_ref() != self.episodes.last() {
            return Err(("trainer.previous", "is not the last episode recorded".into()));
        }
        if n > self.params.episode.max_episodes {
            return Err((
                "trainer.episode",
                format!("{n} is past episode.max_episodes {}", self.params.episode.max_episodes),
            ));
        }
        if let crate::run::Convergence::MeanReward { window, .. } = self.params.convergence {
            let expected: Vec<f64> = self.episodes.iter().rev().take(window).rev().map(|e| e.reward).collect();
            if t.recent_rewards != expected {
                return Err(("trainer.recent_rewards", "are not the rewards of the last episodes recorded".into()));
            }
        }
        Ok(())
    }

    /// Check that `env`, the environment the checkpoint names, can continue it: an
    /// environment with a random stream of its own needs the stream the checkpoint kept.
    ///
    /// # Errors
    /// [`LearnError::Rules`] naming `env_random` in `path` when it is missing.
    pub fn check_environment(&self, path: &Path, env: &dyn Environment) -> Result<(), LearnError> {
        if env.random_state().is_some() && self.env_random.is_none() {
            return Err(RuleError::Content {
                path: path.into(),
                field: "env_random".into(),
                reason: format!(
                    "{} draws its start states from a random stream, and the checkpoint has none",
                    self.env
                ),
            }
            .into());
        }
        Ok(())
    }

    /// The trainer this checkpoint continues, for an environment with `state_dims` states and
    /// `actions`; `path` names the checkpoint in errors.
    ///
    /// # Errors
    /// [`LearnError::Rules`] naming `rule_base` in `path` for a rule base that does not load
    /// or whose dimensions are not the parameters'; [`LearnError::InvalidParameter`] for
    /// parameters that no longer check.
    pub fn trainer(&self, path: &Path, state_dims: usize, actions: &[f64]) -> Result<Trainer<FriqLearner>, LearnError> {
        let content = |field: String, reason: String| RuleError::Content { path: path.into(), field, reason };
        // The rule base is a JSON text inside the checkpoint: its errors are placed in it.
        let base: RuleBase = parse_rule_base(&self.rule_base, path).map_err(|e| match e {
            RuleError::Syntax { line, column, message, .. } => content(
                "rule_base".into(),
                format!("line {line}, column {column} of the rule base it holds: {message}"),
            ),
            RuleError::Content { field, reason, .. } => content(format!("rule_base: {field}"), reason),
            other => other,
        })?;
        base.check_dimensions(&self.params.rules.dimensions)
            .map_err(|e| content("rule_base".into(), format!("{e} (params.rules)")))?;
        // The checkpoint, its rule base and its parameters speak of one environment.
        if let Some(made_for) = base.env().filter(|&name| name != self.env) {
            return Err(content(
                "env".into(),
                format!("'{}', but the rule base it holds was made for '{made_for}'", self.env),
            )
            .into());
        }
        let config = self.params.clone().check(state_dims, actions).map_err(|e| match e {
            LearnError::InvalidParameter { field, reason } => content(format!("params.{field}"), reason),
            other => content("params".into(), other.to_string()),
        })?;
        let learner = FriqLearner::new(config, base)?;
        // Between episodes the trainer's snapshot is the base's consequents (only a converged
        // run prunes after it): another would fake the next episode's largest change.
        if !self.trainer.converged && self.trainer.snapshot != crate::run::Learner::snapshot(&learner) {
            return Err(content(
                "trainer.snapshot".into(),
                "is not the consequents of the rule base it holds, by rule id".into(),
            )
            .into());
        }
        Ok(Trainer::resume(learner, self.trainer.clone()))
    }
}

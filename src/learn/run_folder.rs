use super::{Checkpoint, FriqLearner, RunState};
use crate::env::Environment;
use crate::rules::{RuleError, save_rule_base};
use crate::run::{EpisodeRecord, JsonlObserver, LearnError, Observer, RunSummary, Trainer};
use std::path::{Path, PathBuf};

/// The checkpoint file in a run's folder.
pub const CHECKPOINT_FILE: &str = "checkpoint.json";

/// The files of a run in its folder: its checkpoint, log, rule base and figures.
pub const RUN_FILES: [&str; 5] = [CHECKPOINT_FILE, "episodes.jsonl", "rules.json", "curves.svg", "policy.svg"];

/// A run's folder: `checkpoint.json` every `every` episodes and whenever the run is stopped,
/// and at its end `episodes.jsonl`, `rules.json` and the last checkpoint, each written
/// atomically. A run resumed from the folder ends in the same files as one never stopped.
#[derive(Debug, Clone)]
pub struct RunFolder {
    dir: PathBuf,
    every: Option<u64>,
    episodes: Vec<EpisodeRecord>,
    /// The run as it stood after the last episode (or at its start).
    last: Option<RunState>,
}

/// A run read back from its folder's checkpoint, ready to go on.
pub struct ResumedRun {
    /// The environment, its random stream where the checkpoint left it.
    pub environment: Box<dyn Environment>,
    /// The trainer, as it stood after the last episode the checkpoint holds.
    pub trainer: Trainer<FriqLearner>,
    /// The episodes run so far.
    pub episodes: Vec<EpisodeRecord>,
    /// The checkpoint interval the run was started with.
    pub checkpoint_every: Option<u64>,
}

impl RunFolder {
    /// The run in the folder `dir`, from its checkpoint: with `max_episodes`, its episode
    /// budget raised (or lowered) to that; `make` makes the environment the checkpoint names
    /// (`hfriq::registry::make`).
    ///
    /// # Errors
    /// [`LearnError::BudgetSpent`] for `max_episodes` below the episodes already run;
    /// the checkpoint's errors ([`Checkpoint::read`], [`Checkpoint::trainer`],
    /// [`Checkpoint::check_environment`]), and `make`'s.
    pub fn resume<E: From<LearnError>>(
        dir: &Path,
        max_episodes: Option<usize>,
        make: impl FnOnce(&str) -> Result<Box<dyn Environment>, E>,
    ) -> Result<ResumedRun, E> {
        let path = dir.join(CHECKPOINT_FILE);
        let mut checkpoint = Checkpoint::read(&path)?;
        if let Some(n) = max_episodes {
            if n < checkpoint.episodes.len() {
                let episodes = checkpoint.episodes.len();
                return Err(LearnError::BudgetSpent { max_episodes: n, episodes, run: dir.into() }.into());
            }
            checkpoint.params.episode.max_episodes = n;
        }
        let mut environment = make(&checkpoint.env)?;
        // The rule base and parameters first: they say which environment the run is on.
        let spec = environment.spec();
        let trainer = checkpoint.trainer(&path, spec.observation.len(), &spec.actions)?;
        checkpoint.check_environment(&path, environment.as_ref())?;
        if let Some(random) = &checkpoint.env_random {
            environment.set_random_state(random.clone());
        }
        Ok(ResumedRun {
            environment,
            trainer,
            episodes: checkpoint.episodes,
            checkpoint_every: checkpoint.checkpoint_every,
        })
    }

    /// The folder `dir` (created if needed) of a run whose `episodes` have already run (none
    /// for a new run; a checkpoint's for a resumed one), checkpointing every `every` episodes.
    /// Temporary files that a killed run left there (of its checkpoint, log, rule base and
    /// figures) are removed.
    ///
    /// # Errors
    /// [`LearnError::Rules`] with [`RuleError::Io`] when the folder cannot be made.
    pub fn create(dir: &Path, every: Option<u64>, episodes: Vec<EpisodeRecord>) -> Result<Self, LearnError> {
        std::fs::create_dir_all(dir).map_err(|source| RuleError::Io { path: dir.into(), source })?;
        for name in RUN_FILES {
            crate::remove_stale_temporaries(dir, name);
        }
        Ok(Self { dir: dir.into(), every, episodes, last: None })
    }

    /// The folder's checkpoint file.
    pub fn checkpoint_path(&self) -> PathBuf {
        self.dir.join(CHECKPOINT_FILE)
    }

    /// Remember the run as it stands, between two episodes (at its start; after each episode
    /// [`RunFolder::after_episode`] does it).
    pub fn remember(&mut self, trainer: &Trainer<FriqLearner>, env: &dyn Environment) {
        self.last = Some(RunState::of(trainer, env));
    }

    /// Write the checkpoint of the run as it was last remembered: after its last whole
    /// episode (so a run interrupted inside an episode resumes from there).
    ///
    /// # Errors
    /// As [`Checkpoint::save`].
    pub fn save_last_checkpoint(&self) -> Result<(), LearnError> {
        match &self.last {
            Some(state) => Checkpoint { checkpoint_every: self.every, ..Checkpoint::of_state(state, &self.episodes) }
                .save(&self.checkpoint_path()),
            None => Ok(()),
        }
    }

    /// The episodes so far.
    pub fn episodes(&self) -> &[EpisodeRecord] {
        &self.episodes
    }

    /// After an episode: keep its record, and write a checkpoint when one is due or the run
    /// is `stopping`.
    ///
    /// # Errors
    /// As [`Checkpoint::save`].
    pub fn after_episode(
        &mut self,
        trainer: &Trainer<FriqLearner>,
        env: &dyn Environment,
        record: &EpisodeRecord,
        stopping: bool,
    ) -> Result<(), LearnError> {
        self.episodes.push(record.clone());
        self.remember(trainer, env);
        let due = self.every.is_some_and(|every| (trainer.episodes() as u64).is_multiple_of(every));
        if due || stopping { self.save_last_checkpoint() } else { Ok(()) }
    }

    /// At the end of the run: `episodes.jsonl` (a line per episode and the summary),
    /// `rules.json` and the last checkpoint.
    ///
    /// # Errors
    /// [`LearnError::Rules`] when a file cannot be written.
    pub fn finish(
        &mut self,
        trainer: &Trainer<FriqLearner>,
        env: &dyn Environment,
        summary: &RunSummary,
    ) -> Result<(), LearnError> {
        let mut log = JsonlObserver::new(Vec::new());
        for record in &self.episodes {
            log.on_episode(record);
        }
        log.on_end(summary);
        let path = self.dir.join("episodes.jsonl");
        let bytes = log.finish().map_err(|source| RuleError::Io { path: path.clone(), source })?;
        crate::write_atomic(&path, &bytes).map_err(|source| RuleError::Io { path, source })?;
        save_rule_base(trainer.learner().rule_base(), &self.dir.join("rules.json"))?;
        self.remember(trainer, env);
        self.save_last_checkpoint()
    }
}

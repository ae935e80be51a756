//! The training loop, written once for every learner that runs episode by episode: FRIQ's
//! [`crate::learn::Trainer`] and the tile-coding baseline's
//! [`crate::baseline::TileSarsaTrainer`] both implement [`EpisodeRunner`] and run by
//! [`run_episodes`], with the same observers, hook and end.

use super::{EpisodeRecord, LearnError, Observer, RunSummary};
use crate::env::Environment;
use serde::Serialize;

/// A learner's run, episode by episode: what the training loop drives.
pub trait EpisodeRunner {
    /// Whether the run is over: converged, or the episode budget spent.
    fn is_done(&self) -> bool;
    /// Run one learning episode and apply the stop test to it.
    ///
    /// # Errors
    /// The learner's errors, such as [`LearnError::NotFinite`] or [`LearnError::Interrupted`].
    fn run_episode(&mut self, env: &mut dyn Environment) -> Result<EpisodeRecord, LearnError>;
    /// The summary of the episodes run so far.
    fn summary(&self) -> RunSummary;
}

/// Why a run ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    /// The stop test passed.
    Converged,
    /// `max_episodes` ran without the stop test passing.
    EpisodeLimit,
    /// The caller stopped it between two episodes (an interrupt); it can be resumed.
    Stopped,
}

/// How a run ended: why, and its summary.
#[derive(Debug, Clone, PartialEq)]
pub struct RunOutcome {
    /// Why it ended.
    pub reason: EndReason,
    /// Its episodes and rules so far.
    pub summary: RunSummary,
}

/// What the hook of [`run_episodes`] tells the loop after an episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Go on.
    Continue,
    /// Stop here, before the next episode.
    Stop,
}

/// Run episodes of `runner` in `env` until it is done, telling `observers` of each, and after
/// each call `after_episode` with the runner and the environment as they stand (to checkpoint
/// them, or to stop early). Returns why the run ended, with its summary; when `after_episode`
/// stopped it, the observers hear no end.
///
/// # Errors
/// What `after_episode` returns, and the errors of [`EpisodeRunner::run_episode`].
pub fn run_episodes<R: EpisodeRunner, E: From<LearnError>>(
    runner: &mut R,
    env: &mut dyn Environment,
    observers: &mut [&mut dyn Observer],
    mut after_episode: impl FnMut(&R, &dyn Environment, &EpisodeRecord) -> Result<Flow, E>,
) -> Result<RunOutcome, E> {
    while !runner.is_done() {
        let record = runner.run_episode(env)?;
        for o in observers.iter_mut() {
            o.on_episode(&record);
        }
        if after_episode(runner, env, &record)? == Flow::Stop {
            return Ok(RunOutcome { reason: EndReason::Stopped, summary: runner.summary() });
        }
    }
    let summary = runner.summary();
    for o in observers.iter_mut() {
        o.on_end(&summary);
    }
    let reason = if summary.converged { EndReason::Converged } else { EndReason::EpisodeLimit };
    Ok(RunOutcome { reason, summary })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::MountainCar;

    /// Episodes of one step; converged at `converge_at`, out of budget at `budget`.
    struct Counting {
        episodes: usize,
        converge_at: usize,
        budget: usize,
    }

    impl EpisodeRunner for Counting {
        fn is_done(&self) -> bool {
            self.episodes >= self.converge_at || self.episodes >= self.budget
        }
        fn run_episode(&mut self, _: &mut dyn Environment) -> Result<EpisodeRecord, LearnError> {
            self.episodes += 1;
            Ok(EpisodeRecord {
                episode: self.episodes,
                steps: 1,
                reward: -1.0,
                rules: 0,
                max_q_change: 0.0,
                reached_goal: false,
                terminated: false,
                truncated: true,
            })
        }
        fn summary(&self) -> RunSummary {
            RunSummary {
                evaluation: None,
                episodes: self.episodes,
                rules: 0,
                converged: self.episodes >= self.converge_at,
                final_steps: 1,
                final_reward: -1.0,
                total_steps: self.episodes,
            }
        }
    }

    #[derive(Default)]
    struct Heard {
        episodes: Vec<usize>,
        ends: usize,
    }

    impl Observer for Heard {
        fn on_episode(&mut self, record: &EpisodeRecord) {
            self.episodes.push(record.episode);
        }
        fn on_end(&mut self, _: &RunSummary) {
            self.ends += 1;
        }
    }

    fn run(converge_at: usize, stop_after: usize) -> (RunOutcome, Heard) {
        let mut runner = Counting { episodes: 0, converge_at, budget: 5 };
        let mut heard = Heard::default();
        let outcome = run_episodes(&mut runner, &mut MountainCar::new(), &mut [&mut heard], |r, _, _| {
            Ok::<_, LearnError>(if r.episodes == stop_after { Flow::Stop } else { Flow::Continue })
        })
        .unwrap();
        (outcome, heard)
    }

    #[test]
    fn the_loop_ends_on_the_stop_test_the_budget_or_the_hook() {
        let (outcome, heard) = run(3, 99);
        assert_eq!(
            (outcome.reason, outcome.summary.episodes, heard.episodes, heard.ends),
            (EndReason::Converged, 3, vec![1, 2, 3], 1)
        );
        let (outcome, heard) = run(99, 99);
        assert_eq!((outcome.reason, outcome.summary.episodes, heard.ends), (EndReason::EpisodeLimit, 5, 1));
        let (outcome, heard) = run(99, 2);
        assert_eq!(
            (outcome.reason, outcome.summary.episodes, heard.episodes, heard.ends),
            (EndReason::Stopped, 2, vec![1, 2], 0)
        );
    }
}

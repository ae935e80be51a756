//! How the training loop of [`crate::run::Trainer::run_until`] ends: why ([`EndReason`]),
//! with its summary ([`RunOutcome`]), and what its hook tells it after an episode ([`Flow`]).

use super::RunSummary;
use serde::Serialize;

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

/// What the hook of [`crate::run::Trainer::run_until`] tells the loop after an episode.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Flow {
    /// Go on.
    Continue,
    /// Stop here, before the next episode.
    Stop,
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::{Environment, MountainCar};
    use crate::fri::FriError;
    use crate::run::{Convergence, EpisodeRecord, GreedyEvaluation, LearnError, Learner, Observer, Trainer};
    use crate::run::{EpisodeOutcome, EpisodeProtocol};

    /// Episodes of one step (Mountain car: reward −10); the stop test is the mean of the last 3 above
    /// `min_reward`, and the budget 5.
    #[derive(Clone)]
    struct OneStep(Convergence);

    impl Learner for OneStep {
        type Snapshot = ();
        fn start(&mut self, _: u64) {}
        fn protocol(&self) -> EpisodeProtocol {
            EpisodeProtocol::plain(1)
        }
        fn max_episodes(&self) -> usize {
            5
        }
        fn convergence(&self) -> &Convergence {
            &self.0
        }
        fn begin_episode(&mut self, _: usize) {}
        fn act(&mut self, _: &[f64], _: &[f64]) -> Result<(usize, f64), FriError> {
            Ok((1, 0.0))
        }
        fn learn(&mut self, _: &[f64], _: usize, _: &[f64], _: f64, _: f64) -> Result<(), LearnError> {
            Ok(())
        }
        fn end_episode(&mut self, _: &[f64], _: &EpisodeOutcome) -> Result<(), LearnError> {
            Ok(())
        }
        fn size(&self) -> usize {
            0
        }
        fn snapshot(&self) {}
        fn max_change(_: &(), _: &()) -> f64 {
            0.0
        }
        fn evaluate_on_fresh_seeds(
            &self,
            _: &mut dyn Environment,
            _: &EpisodeProtocol,
            _: u64,
            _: usize,
            _: usize,
        ) -> Result<GreedyEvaluation, LearnError> {
            Err(LearnError::param("greedy_episodes", "none here"))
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

    fn run(min_reward: f64, stop_after: usize) -> (RunOutcome, Heard) {
        let test = Convergence::MeanReward { window: 3, min_reward, greedy_episodes: 0 };
        let mut trainer = Trainer::new(OneStep(test), 0);
        let mut heard = Heard::default();
        let outcome = trainer
            .run_until(&mut MountainCar::new(), &mut [&mut heard], |t, _, _| {
                Ok::<_, LearnError>(if t.episodes() == stop_after { Flow::Stop } else { Flow::Continue })
            })
            .unwrap();
        (outcome, heard)
    }

    #[test]
    fn the_loop_ends_on_the_stop_test_the_budget_or_the_hook() {
        let (outcome, heard) = run(-20.0, 99);
        assert_eq!(
            (outcome.reason, outcome.summary.episodes, heard.episodes, heard.ends),
            (EndReason::Converged, 3, vec![1, 2, 3], 1)
        );
        let (outcome, heard) = run(0.0, 99);
        assert_eq!((outcome.reason, outcome.summary.episodes, heard.ends), (EndReason::EpisodeLimit, 5, 1));
        let (outcome, heard) = run(0.0, 2);
        assert_eq!(
            (outcome.reason, outcome.summary.episodes, heard.episodes, heard.ends),
            (EndReason::Stopped, 2, vec![1, 2], 0)
        );
    }
}

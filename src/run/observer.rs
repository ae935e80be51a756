use serde::{Deserialize, Serialize};
use std::io::Write;

/// What happened in one episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EpisodeRecord {
    /// Episode number, from 1.
    pub episode: usize,
    /// Steps taken.
    pub steps: usize,
    /// Total reward.
    pub reward: f64,
    /// Rules at the end of the episode.
    pub rules: usize,
    /// Largest consequent change of a rule since the end of the previous episode.
    pub max_q_change: f64,
    /// Whether the episode ended at the goal (Mountain car, Acrobot; never on cart-pole or
    /// Pendulum, which have none).
    pub reached_goal: bool,
    /// Whether it ended in a terminal state (the goal, or the pole fallen).
    #[serde(default)]
    pub terminated: bool,
    /// Whether it ended without one: the environment's time limit or `max_steps`.
    #[serde(default)]
    pub truncated: bool,
}

/// How a run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Episodes run (the episode count of the stop test when converged).
    pub episodes: usize,
    /// Rules at the end.
    pub rules: usize,
    /// Whether the stop test passed.
    pub converged: bool,
    /// Steps of the last episode.
    pub final_steps: usize,
    /// Total reward of the last episode.
    pub final_reward: f64,
    /// Steps over all episodes (learning episodes: greedy evaluations are not counted).
    pub total_steps: usize,
    /// The last greedy evaluation on fresh seeds, where the stop test makes them
    /// (`convergence.greedy_episodes`): at the episode the test passed, or after the last.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub evaluation: Option<super::GreedyEvaluation>,
}

/// Side effects of a run live here, never in the learner: progress, logs, checkpoints.
pub trait Observer {
    /// After each episode.
    fn on_episode(&mut self, record: &EpisodeRecord);
    /// Once, at the end of the run.
    fn on_end(&mut self, summary: &RunSummary);
}

/// Writes one JSON object per episode and a final `{"summary": …}` line.
pub struct JsonlObserver<W: Write> {
    out: W,
    error: Option<std::io::Error>,
}

#[derive(Serialize)]
struct SummaryLine<'a> {
    summary: &'a RunSummary,
}

impl<W: Write> JsonlObserver<W> {
    /// Write to `out`.
    pub fn new(out: W) -> Self {
        Self { out, error: None }
    }

    /// The writer back, or the first write error.
    ///
    /// # Errors
    /// The first I/O error met while writing.
    pub fn finish(mut self) -> std::io::Result<W> {
        if let Some(e) = self.error.take() {
            return Err(e);
        }
        self.out.flush()?;
        Ok(self.out)
    }

    fn line(&mut self, value: &impl Serialize) {
        if self.error.is_some() {
            return;
        }
        let result = serde_json::to_writer(&mut self.out, value)
            .map_err(std::io::Error::from)
            .and_then(|()| self.out.write_all(b"\n"));
        if let Err(e) = result {
            self.error = Some(e);
        }
    }
}

impl<W: Write> Observer for JsonlObserver<W> {
    fn on_episode(&mut self, record: &EpisodeRecord) {
        self.line(record);
    }

    fn on_end(&mut self, summary: &RunSummary) {
        self.line(&SummaryLine { summary });
    }
}

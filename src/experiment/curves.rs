//! An experiment's figures: its learning curves, a panel per case, and a comparison's
//! learners' curves, a panel per task.

use super::runs_file::read_runs;
use super::tables::runs_by_case;
use super::{ExperimentError, LearnerParams, Manifest, PAPER_TABLE1, RunResult};
use crate::plot::{
    CaseCurves, LearnerCurves, PlotError, RewardCurve, RunCurve, TaskCurves, comparison_curves_svg,
    experiment_curves_svg,
};
use crate::run::Convergence;
use std::path::Path;

/// The learning curves of `results` (steps per episode), a panel per case in `order`, with
/// the paper's episodes of `paper` marked (see [`experiment_curves_svg`]).
///
/// # Errors
/// [`PlotError::NoData`] when no run has an episode.
pub fn learning_curves_svg(
    results: &[RunResult],
    order: &[String],
    paper: &[(&str, f64, f64)],
    title: &str,
) -> Result<String, PlotError> {
    let cases: Vec<CaseCurves> = order
        .iter()
        .map(|case| CaseCurves {
            case,
            runs: results
                .iter()
                .filter(|r| &r.case == case)
                .map(|r| RunCurve { steps: &r.steps, converged: r.summary.converged })
                .collect(),
            paper_episodes: paper.iter().find(|p| p.0 == case).map(|p| p.1),
        })
        .collect();
    experiment_curves_svg(&cases, title)
}

/// The learning curves of a comparison (cases named `task/learner`): a panel per task in the
/// manifest's order, its learners over one another, the stop test's mean reward of
/// `manifest`'s parameters against environment steps (see [`comparison_curves_svg`]).
pub(super) fn comparison_curves(results: &[RunResult], manifest: &Manifest, title: &str) -> Result<String, PlotError> {
    let mut tasks: Vec<TaskCurves> = Vec::new();
    for (case, runs) in runs_by_case(results, &manifest.cases) {
        let (task, learner) = case.split_once('/').unwrap_or((case.as_str(), case.as_str()));
        let runs = runs
            .into_iter()
            .map(|r| RewardCurve { steps: &r.steps, rewards: &r.rewards, converged: r.summary.converged })
            .collect();
        let learner = LearnerCurves { learner, runs };
        match tasks.iter_mut().find(|t| t.task == task) {
            Some(t) => t.learners.push(learner),
            None => {
                // A task's learners share its stop test (the baseline takes FRIQ's): its
                // first case's speaks for it.
                let stop = manifest.learners.get(case).map(LearnerParams::convergence);
                tasks.push(TaskCurves {
                    task,
                    learners: vec![learner],
                    window: stop.map_or(1, |c| c.window()),
                    min_reward: stop.map(Convergence::min_reward),
                });
            }
        }
    }
    comparison_curves_svg(&tasks, title)
}

/// The learners' curves of the comparison folder `dir` (its `runs.jsonl` and `config.json`),
/// as [`super::write_outputs`] writes them into `comparison_curves.svg`.
///
/// # Errors
/// [`ExperimentError::File`] or [`ExperimentError::Line`] for a file that cannot be read;
/// [`ExperimentError::Invalid`] for a folder that holds no comparison, or whose runs have no
/// episode rewards.
pub fn comparison_curves_of(dir: &Path) -> Result<String, ExperimentError> {
    let results = read_runs(&dir.join("runs.jsonl"))?;
    let config = Manifest::read(&dir.join("config.json"))?;
    let invalid = |e: String| ExperimentError::Invalid(format!("{}: {e}", dir.display()));
    if config.kind != "compare" {
        return Err(invalid(format!(
            "holds a {} experiment, not a comparison (hfriq experiment compare)",
            config.kind
        )));
    }
    if !have_episode_rewards(&results) {
        return Err(invalid("runs.jsonl: runs without the rewards of their episodes; run the comparison again".into()));
    }
    comparison_curves(&results, &config, &curves_title(COMPARISON_TITLE)).map_err(|e| invalid(e.to_string()))
}

/// The learning curves of the experiment folder `dir` (its `runs.jsonl` and `config.json`),
/// as [`super::write_outputs`] writes them into `learning_curves.svg`.
///
/// # Errors
/// [`ExperimentError::File`] or [`ExperimentError::Line`] for a file that cannot be read;
/// [`ExperimentError::Invalid`] when no run has an episode.
pub fn learning_curves_of(dir: &Path) -> Result<String, ExperimentError> {
    let results = read_runs(&dir.join("runs.jsonl"))?;
    let config = Manifest::read(&dir.join("config.json"))?;
    let folder = dir.file_name().map_or_else(|| dir.display().to_string(), |f| f.display().to_string());
    let (_, title, paper) = naming(&config, &folder);
    learning_curves_svg(&results, &config.cases, paper, &curves_title(&title))
        .map_err(|e| ExperimentError::Invalid(format!("{}: {e}", dir.display())))
}

/// An experiment's figure of its learning curves, a panel per case.
pub(super) const LEARNING_CURVES: &str = "learning_curves.svg";

/// The comparison's figure of its learners' curves, a panel per task.
pub const COMPARISON_CURVES: &str = "comparison_curves.svg";

/// The title of a comparison's table.
pub const COMPARISON_TITLE: &str = "FRIQ, HFRIQ and tile-coding Sarsa(λ) on the Gymnasium tasks";

/// Whether every run has the reward of each of its episodes (a `runs.jsonl` written without
/// them has none).
pub(super) fn have_episode_rewards(results: &[RunResult]) -> bool {
    results.iter().all(|r| r.rewards.len() == r.steps.len())
}

/// The title of an experiment's learning curves.
pub(super) fn curves_title(title: &str) -> String {
    format!("Learning curves of {title}")
}

/// The file name and title of an experiment's tables, and the paper's figures to compare
/// with: `table1` beside the paper's Table 1, or `name` alone.
pub(super) fn naming(config: &Manifest, name: &str) -> (String, String, &'static [(&'static str, f64, f64)]) {
    if config.is_table1() {
        ("table1".into(), "Table 1: FRIQ, HFRIQ and optimised HFRIQ on Mountain car".into(), &PAPER_TABLE1)
    } else {
        (name.into(), name.into(), &[])
    }
}

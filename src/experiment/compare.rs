use super::{ExperimentError, LearnerParams, PlannedExpert, RunResult, RunSpec};
use crate::csv_table::CsvTable;
use crate::registry;
use crate::registry::preset;
use crate::rules::{ExpertBase, ExpertSchema, parse_expert_rules};
use crate::seeds::derive_seed;
use crate::stats::Summary;
use serde::Serialize;
use std::fmt::Write;
use std::path::Path;

/// The learners of the comparison: FRIQ with the preset `friq` (from the corner rules) and
/// `friq-dense` (from a grid of rules, with traces; the Gymnasium tasks' default), HFRIQ (the
/// task's expert preset, `friq-dense`, with the expert rules of `experts/gym/`), and the
/// tile-coding Sarsa(λ) baseline.
pub const COMPARE_LEARNERS: [&str; 4] = ["friq", "friq-dense", "hfriq", "tile-sarsa"];

/// Plan the comparison: for each of `envs`, each learner of [`COMPARE_LEARNERS`] × `seeds`
/// runs, case `<env>/<learner>`. Run `index` of an environment has the seed
/// `derive_seed(base_seed, "compare/<env>/<index>")` for every learner, so the learners meet
/// the same start states, paired.
///
/// # Errors
/// [`ExperimentError::Invalid`] for an environment that is not a Gymnasium task with a
/// built-in expert base ([`registry::gymnasium_tasks`]), a plan beyond [`super::MAX_RUNS`],
/// or a setting that is not a parameter of every FRIQ learner.
///
/// `settings` (dotted path, JSON value) are set in every FRIQ learner's parameters (`friq`,
/// `friq-dense`, HFRIQ); the baseline keeps its own.
pub fn plan_compare(
    envs: &[String],
    seeds: usize,
    base_seed: u64,
    settings: &[(String, serde_json::Value)],
) -> Result<Vec<RunSpec>, ExperimentError> {
    if seeds == 0 {
        return Err(ExperimentError::Invalid("seeds: must be at least 1".into()));
    }
    let runs = seeds.saturating_mul(envs.len()).saturating_mul(COMPARE_LEARNERS.len());
    if runs > super::MAX_RUNS {
        return Err(ExperimentError::Invalid(format!(
            "seeds = {seeds}: a plan of {runs} runs; at most {}",
            super::MAX_RUNS
        )));
    }
    let mut specs = Vec::with_capacity(runs);
    for name in envs {
        let entry = registry::entry(name).map_err(|e| ExperimentError::Invalid(e.to_string()))?;
        let (Some(_), Some(builtin)) = (entry.gymnasium_id, entry.experts) else {
            return Err(ExperimentError::Invalid(format!(
                "env '{name}': the comparison's tasks are {}",
                registry::gymnasium_tasks().join(", ")
            )));
        };
        let environment = (entry.make)();
        let spec = environment.spec();
        let invalid = |e: crate::run::LearnError| ExperimentError::Invalid(e.to_string());
        let params = preset("friq", spec).map_err(invalid)?;
        // HFRIQ learns with the environment's expert preset, the learner `train --expert` uses.
        let with_experts = preset(crate::registry::default_preset(spec, true), spec).map_err(invalid)?;
        let file = format!("{} (built in)", builtin.file);
        let schema = ExpertSchema { dimensions: &params.rules.dimensions, actions: &spec.actions };
        let experts: ExpertBase = parse_expert_rules(builtin.text, Path::new(&file), schema)
            .map_err(|e| ExperimentError::Invalid(e.to_string()))?;
        let planned: Vec<PlannedExpert> =
            experts.rules.iter().map(|r| PlannedExpert { state: r.state.clone(), action: r.action }).collect();
        let baseline = registry::baseline(spec).map_err(|e| ExperimentError::Invalid(e.to_string()))?;
        let dense = preset("friq-dense", spec).map_err(|e| ExperimentError::Invalid(e.to_string()))?;
        for learner in COMPARE_LEARNERS {
            for index in 0..seeds {
                specs.push(RunSpec {
                    version: env!("CARGO_PKG_VERSION").into(),
                    case: format!("{name}/{learner}"),
                    index,
                    seed: derive_seed(base_seed, &format!("compare/{name}/{index}")),
                    env: name.clone(),
                    learner: match learner {
                        "tile-sarsa" => LearnerParams::TileSarsa(baseline.clone()),
                        "friq-dense" => LearnerParams::Friq(Box::new(dense.clone())),
                        "hfriq" => LearnerParams::Friq(Box::new(with_experts.clone())),
                        _ => LearnerParams::Friq(Box::new(params.clone())),
                    },
                    experts: (learner == "hfriq").then(|| planned.clone()),
                    q_init: registry::expert_q(spec),
                });
            }
        }
    }
    if !settings.is_empty() {
        super::settle(&mut specs, |_| settings.to_vec())?;
    }
    Ok(specs)
}

/// One row of the comparison: a task and learner, and what its runs took.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ComparisonRow {
    /// The case, `<env>/<learner>`.
    pub case: String,
    /// Runs.
    pub runs: usize,
    /// Runs that passed the stop test.
    pub converged: usize,
    /// Episodes to the stop test, over the converged runs.
    pub episodes: Summary,
    /// Environment steps to the stop test, over the converged runs.
    pub steps: Summary,
    /// Their median (0 for none): runs of one task can vary widely, a few far from the rest.
    pub steps_median: f64,
    /// Environment steps of every run (those that never passed: their whole budget).
    pub steps_all: Summary,
    /// Rules (FRIQ) or features in use (the baseline) at the end, over all runs.
    pub size: Summary,
    /// Wall time per run in milliseconds, over all runs.
    pub wall_ms: Summary,
    /// The mean reward of each run's last greedy evaluation on fresh seeds, over the runs
    /// that made one.
    pub greedy_reward: Summary,
    /// Greedy episodes on fresh seeds that succeeded, of all the runs' last evaluations.
    pub greedy_successes: usize,
    /// Greedy episodes on fresh seeds, of all the runs' last evaluations.
    pub greedy_episodes: usize,
}

/// The comparison's rows, in `order`.
pub fn comparison_rows(results: &[RunResult], order: &[String]) -> Vec<ComparisonRow> {
    super::tables::runs_by_case(results, order)
        .map(|(case, runs)| {
            let of = |pick: &dyn Fn(&RunResult) -> f64, converged_only: bool| {
                let values: Vec<f64> =
                    runs.iter().filter(|r| !converged_only || r.summary.converged).map(|r| pick(r)).collect();
                Summary::of(&values)
            };
            ComparisonRow {
                case: case.clone(),
                runs: runs.len(),
                converged: runs.iter().filter(|r| r.summary.converged).count(),
                episodes: of(&|r| r.summary.episodes as f64, true),
                steps: of(&|r| r.summary.total_steps as f64, true),
                steps_median: median(runs.iter().filter(|r| r.summary.converged).map(|r| r.summary.total_steps)),
                steps_all: of(&|r| r.summary.total_steps as f64, false),
                size: of(&|r| r.summary.rules as f64, false),
                wall_ms: of(&|r| r.wall_ms, false),
                greedy_reward: Summary::of(
                    &runs
                        .iter()
                        .filter_map(|r| r.summary.evaluation.as_ref().map(|e| e.mean_reward))
                        .collect::<Vec<_>>(),
                ),
                greedy_successes: runs.iter().filter_map(|r| r.summary.evaluation.as_ref()).map(|e| e.successes).sum(),
                greedy_episodes: runs.iter().filter_map(|r| r.summary.evaluation.as_ref()).map(|e| e.episodes).sum(),
            }
        })
        .collect()
}

/// The middle value of `values` (the mean of the two middle ones for an even count), 0 for
/// none.
fn median(values: impl Iterator<Item = usize>) -> f64 {
    let mut sorted: Vec<f64> = values.map(|v| v as f64).collect();
    sorted.sort_by(f64::total_cmp);
    crate::stats::quantile(&sorted, 0.5)
}

/// The comparison in Markdown; "—" where no run passed the stop test.
pub fn comparison_markdown(rows: &[ComparisonRow], title: &str) -> String {
    let mut out = format!("# {title}\n\n");
    // Cases `<task>/<learner>` (a comparison) get a column each.
    let split = rows.iter().all(|r| r.case.contains('/'));
    out.push_str(if split { "| task | learner " } else { "| case " });
    out.push_str(
        "| converged | episodes | environment steps | median steps | steps of all runs | rules / features | greedy on \
         fresh seeds | wall ms |\n",
    );
    out.push_str(if split {
        "|---|---|---|---|---|---|---|---|---|---|\n"
    } else {
        "|---|---|---|---|---|---|---|---|---|\n"
    });
    for r in rows {
        let case = if split { r.case.replacen('/', " | ", 1) } else { r.case.clone() };
        let ms = |s: &Summary| format!("{:.0} ± {:.0}", s.mean, s.sd);
        let passed = |text: String| if r.converged == 0 { "—".to_string() } else { text };
        let _ = writeln!(
            out,
            "| {case} | {} of {} | {} | {} | {} | {} | {} | {} | {:.0} |",
            r.converged,
            r.runs,
            passed(ms(&r.episodes)),
            passed(ms(&r.steps)),
            passed(format!("{:.0}", r.steps_median)),
            ms(&r.steps_all),
            ms(&r.size),
            if r.greedy_episodes == 0 {
                "—".to_string()
            } else {
                format!("{:.1}; {} of {} succeed", r.greedy_reward.mean, r.greedy_successes, r.greedy_episodes)
            },
            r.wall_ms.mean
        );
    }
    out.push_str(
        "\nMean ± sample standard deviation. Episodes, environment steps and their median to the stop test over the \
         converged runs; \
         \"steps of all runs\" counts a run that never passed with its whole budget. Rules for FRIQ and HFRIQ, \
         tile features in use for the baseline. \"Greedy on fresh seeds\": each run's last greedy evaluation \
         (learning off, on environment seeds no learning episode used; the stop test asks it to pass), its mean \
         reward averaged over the runs, and the greedy episodes that succeeded.\n",
    );
    out
}

/// The comparison as CSV (full precision).
pub fn comparison_csv(rows: &[ComparisonRow]) -> String {
    let mut table = CsvTable::new([
        "case",
        "runs",
        "converged",
        "episodes_mean",
        "episodes_sd",
        "steps_mean",
        "steps_sd",
        "steps_median",
        "steps_all_mean",
        "steps_all_sd",
        "size_mean",
        "size_sd",
        "wall_ms_mean",
        "greedy_reward_mean",
        "greedy_successes",
        "greedy_episodes",
    ]);
    for r in rows {
        let mut fields = vec![r.case.clone(), r.runs.to_string(), r.converged.to_string()];
        fields.extend(
            [
                r.episodes.mean,
                r.episodes.sd,
                r.steps.mean,
                r.steps.sd,
                r.steps_median,
                r.steps_all.mean,
                r.steps_all.sd,
                r.size.mean,
                r.size.sd,
                r.wall_ms.mean,
                r.greedy_reward.mean,
            ]
            .iter()
            .map(|x| format!("{x:?}")),
        );
        fields.extend([r.greedy_successes.to_string(), r.greedy_episodes.to_string()]);
        table.row(fields);
    }
    table.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_table_gives_the_median_and_a_dash_where_no_run_passed() {
        assert_eq!(median([9, 1, 5].into_iter()), 5.0);
        assert_eq!(median([4, 1, 2, 10].into_iter()), 3.0);
        assert_eq!(median(std::iter::empty()), 0.0);
        let row = |case: &str, converged: usize, steps: &[f64]| ComparisonRow {
            case: case.into(),
            runs: 3,
            converged,
            episodes: Summary::of(&steps.iter().map(|s| s / 100.0).collect::<Vec<_>>()),
            steps: Summary::of(steps),
            steps_median: median(steps.iter().map(|&s| s as usize)),
            steps_all: Summary::of(&[500.0; 3]),
            size: Summary::of(&[10.0; 3]),
            wall_ms: Summary::of(&[1.0; 3]),
            greedy_reward: Summary::of(&[-120.0, -130.0]),
            greedy_successes: 19,
            greedy_episodes: if converged == 0 { 0 } else { 20 },
        };
        let table = comparison_markdown(&[row("t/a", 3, &[100.0, 200.0, 900.0]), row("t/b", 0, &[])], "T");
        assert!(
            table.contains(
                "| t | a | 3 of 3 | 4 ± 4 | 400 ± 436 | 200 | 500 ± 0 | 10 ± 0 | -125.0; 19 of 20 succeed | 1 |"
            ),
            "{table}"
        );
        assert!(table.contains("| t | b | 0 of 3 | — | — | — | 500 ± 0 | 10 ± 0 | — | 1 |"), "{table}");
        let csv = comparison_csv(&[row("t/a", 3, &[100.0, 200.0, 900.0])]);
        assert!(csv.lines().nth(1).unwrap().contains(",400.0,435.88989435406734,200.0,500.0,"), "{csv}");
    }

    #[test]
    fn every_task_gets_three_learners_paired_by_seed() {
        let envs: Vec<String> = registry::gymnasium_tasks().iter().map(|e| (*e).to_string()).collect();
        let specs = plan_compare(&envs, 2, 0, &[]).unwrap();
        assert_eq!(specs.len(), 4 * 4 * 2);
        for spec in &specs {
            spec.check().unwrap();
            let learner = spec.case.split_once('/').unwrap().1;
            assert_eq!(spec.experts.is_some(), learner == "hfriq", "{}", spec.case);
            assert_eq!(matches!(spec.learner, LearnerParams::TileSarsa(_)), learner == "tile-sarsa", "{}", spec.case);
        }
        let seeds = |case: &str| specs.iter().filter(|s| s.case == case).map(|s| s.seed).collect::<Vec<_>>();
        assert_eq!(seeds("gym-acrobot/friq"), seeds("gym-acrobot/tile-sarsa"));
        assert_ne!(seeds("gym-acrobot/friq"), seeds("gym-pendulum/friq"));
        assert!(plan_compare(&["mountain-car".into()], 1, 0, &[]).is_err());
        assert!(plan_compare(&envs, 0, 0, &[]).is_err());
        let set = [("update.alpha".to_string(), serde_json::json!(0.25))];
        for spec in plan_compare(&envs, 1, 0, &set).unwrap() {
            match &spec.learner {
                LearnerParams::Friq(p) => assert_eq!(p.update.alpha, 0.25, "{}", spec.case),
                LearnerParams::TileSarsa(p) => assert_eq!(p.alpha, 0.5, "the baseline keeps its own"),
            }
        }
        let bad = [("update.alhpa".to_string(), serde_json::json!(0.25))];
        let e = plan_compare(&envs, 1, 0, &bad).unwrap_err().to_string();
        assert!(e.contains("did you mean 'update.alpha'?"), "{e}");
    }
}

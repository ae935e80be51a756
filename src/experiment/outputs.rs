use super::{ExperimentError, Manifest, PAPER_TABLE1, RunResult, Summary};
use crate::csv_table::CsvTable;
use crate::learn::Convergence;
use crate::plot::{
    CaseCurves, LearnerCurves, PlotError, RewardCurve, RunCurve, TaskCurves, comparison_curves_svg,
    experiment_curves_svg,
};
use serde::Serialize;
use std::fmt::Write;
use std::path::Path;

/// One row of a results table: a case and the statistics of its runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CaseRow {
    /// Case label.
    pub case: String,
    /// Runs of the case.
    pub runs: usize,
    /// Runs whose stop test never passed (their episodes and rules are not in the statistics).
    pub not_converged: usize,
    /// Episodes of the converged runs.
    pub episodes: Summary,
    /// Rules of the converged runs.
    pub rules: Summary,
    /// The first episode from which the greedy episode no longer changed, over the converged
    /// runs (the paper's III.a "1" counts this way; the stop test's count is at least 2).
    pub stable_from: Summary,
    /// The paper's figures (episodes, rules), if it has them.
    pub paper: Option<(f64, f64)>,
}

/// The runs of each case of `order` that has any, in that order.
pub(crate) fn runs_by_case<'a>(
    results: &'a [RunResult],
    order: &'a [String],
) -> impl Iterator<Item = (&'a String, Vec<&'a RunResult>)> {
    order.iter().filter_map(|case| {
        let runs: Vec<&RunResult> = results.iter().filter(|r| &r.case == case).collect();
        (!runs.is_empty()).then_some((case, runs))
    })
}

/// Statistics per case, in `order` (cases with no runs are left out).
pub fn case_rows(results: &[RunResult], order: &[String], paper: &[(&str, f64, f64)]) -> Vec<CaseRow> {
    runs_by_case(results, order)
        .map(|(case, runs)| {
            let converged: Vec<&&RunResult> = runs.iter().filter(|r| r.summary.converged).collect();
            let episodes: Vec<f64> = converged.iter().map(|r| r.summary.episodes as f64).collect();
            let rules: Vec<f64> = converged.iter().map(|r| r.summary.rules as f64).collect();
            let stable: Vec<f64> = converged.iter().map(|r| r.stable_from as f64).collect();
            CaseRow {
                case: case.clone(),
                runs: runs.len(),
                not_converged: runs.len() - converged.len(),
                episodes: Summary::of(&episodes),
                rules: Summary::of(&rules),
                stable_from: Summary::of(&stable),
                paper: paper.iter().find(|p| p.0 == case).map(|p| (p.1, p.2)),
            }
        })
        .collect()
}

impl CaseRow {
    /// The row's statistics, in the tables' column order.
    fn numbers(&self) -> [f64; 7] {
        let (e, r) = (&self.episodes, &self.rules);
        [e.mean, e.sd, e.ci95, r.mean, r.sd, r.ci95, self.stable_from.mean]
    }
}

/// The table in Markdown.
pub fn table_markdown(rows: &[CaseRow], title: &str) -> String {
    let mut out = format!("# {title}\n\n");
    // The paper's columns only where the paper has numbers (Table 1), never empty.
    let paper = rows.iter().any(|r| r.paper.is_some());
    out.push_str(
        "| case | runs | not converged | episodes mean | sd | 95% CI | rules mean | sd | 95% CI | stable from |",
    );
    out.push_str(if paper { " paper episodes | paper rules |\n" } else { "\n" });
    out.push_str(if paper {
        "|---|---|---|---|---|---|---|---|---|---|---|---|\n"
    } else {
        "|---|---|---|---|---|---|---|---|---|---|\n"
    });
    for r in rows {
        let [em, esd, eci, rm, rsd, rci, stable] = r.numbers();
        let _ = write!(
            out,
            "| {} | {} | {} | {em:.1} | {esd:.1} | ±{eci:.1} | {rm:.1} | {rsd:.1} | ±{rci:.1} | {stable:.1} |",
            r.case, r.runs, r.not_converged
        );
        if paper {
            let (pe, pr) = r.paper.map_or((String::new(), String::new()), |(e, q)| (format!("{e}"), format!("{q}")));
            let _ = write!(out, " {pe} | {pr} |");
        }
        out.push('\n');
    }
    out.push_str(
        "\nStatistics over the converged runs; a run that never passed the stop test is counted, not averaged.\n",
    );
    out
}

/// The table as CSV (full precision).
pub fn table_csv(rows: &[CaseRow]) -> String {
    let mut table = CsvTable::new([
        "case",
        "runs",
        "not_converged",
        "episodes_mean",
        "episodes_sd",
        "episodes_ci95",
        "rules_mean",
        "rules_sd",
        "rules_ci95",
        "stable_from_mean",
        "paper_episodes",
        "paper_rules",
    ]);
    for r in rows {
        let (pe, pr) = r.paper.map_or((String::new(), String::new()), |(e, q)| (format!("{e:?}"), format!("{q:?}")));
        let mut fields = vec![r.case.clone(), r.runs.to_string(), r.not_converged.to_string()];
        fields.extend(r.numbers().iter().map(|x| format!("{x:?}")));
        fields.extend([pe, pr]);
        table.row(fields);
    }
    table.finish()
}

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
fn comparison_curves(results: &[RunResult], manifest: &Manifest, title: &str) -> Result<String, PlotError> {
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
                let stop = manifest.params.get(case).map(|p| &p.convergence);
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
/// as [`write_outputs`] writes them into `comparison_curves.svg`.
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
/// as [`write_outputs`] writes them into `learning_curves.svg`.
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
const LEARNING_CURVES: &str = "learning_curves.svg";

/// The comparison's figure of its learners' curves, a panel per task.
pub const COMPARISON_CURVES: &str = "comparison_curves.svg";

/// The title of a comparison's table.
pub const COMPARISON_TITLE: &str = "FRIQ, HFRIQ and tile-coding Sarsa(λ) on the Gymnasium tasks";

/// Whether every run has the reward of each of its episodes (a `runs.jsonl` written without
/// them has none).
fn have_episode_rewards(results: &[RunResult]) -> bool {
    results.iter().all(|r| r.rewards.len() == r.steps.len())
}

/// The title of an experiment's learning curves.
fn curves_title(title: &str) -> String {
    format!("Learning curves of {title}")
}

/// The file name and title of an experiment's tables, and the paper's figures to compare
/// with: `table1` beside the paper's Table 1, or `name` alone.
fn naming(config: &Manifest, name: &str) -> (String, String, &'static [(&'static str, f64, f64)]) {
    if config.is_table1() {
        ("table1".into(), "Table 1: FRIQ, HFRIQ and optimised HFRIQ on Mountain car".into(), &PAPER_TABLE1)
    } else {
        (name.into(), name.into(), &[])
    }
}

/// Read `runs.jsonl`.
///
/// # Errors
/// [`ExperimentError::File`] or [`ExperimentError::Line`] naming the line that is not a run.
pub fn read_runs(path: &Path) -> Result<Vec<RunResult>, ExperimentError> {
    read_jsonl(path)
}

/// Read a JSONL file of `T`, one per non-blank line (runs, or a plan's run specs).
///
/// # Errors
/// [`ExperimentError::File`] or [`ExperimentError::Line`] naming the line that is not a `T`.
pub fn read_jsonl<T: serde::de::DeserializeOwned>(path: &Path) -> Result<Vec<T>, ExperimentError> {
    let text = crate::read_text_bounded(path)
        .map_err(|e| ExperimentError::File { path: path.into(), message: e.to_string() })?;
    parse_jsonl(&text, path)
}

fn parse_jsonl<T: serde::de::DeserializeOwned>(text: &str, path: &Path) -> Result<Vec<T>, ExperimentError> {
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            serde_json::from_str(l).map_err(|e| ExperimentError::Line {
                path: path.into(),
                line: i + 1,
                message: e.to_string(),
            })
        })
        .collect()
}

/// The file of an experiment's finished runs in its output folder.
pub const RUNS_FILE: &str = "runs.jsonl";

/// Get the output folder `dir` ready for the experiment `config` and say which of its runs
/// are already done there: an experiment interrupted into `dir` left its finished runs in
/// `runs.jsonl` (a last line cut short by a kill is dropped), and they are not run again.
/// A new or empty folder is created; `config.json` is written into it first, so the folder
/// names its plan from the start. With `force`, the outputs of whatever experiment `dir`
/// holds are removed (those [`write_outputs`] writes for `name`), and it starts afresh.
///
/// # Errors
/// [`ExperimentError::Refused`] for a folder of another experiment (its `config.json` plans
/// other runs or parameters, or comes from another hfriq version) or a folder of other files;
/// [`ExperimentError::Line`] for a run of `runs.jsonl` that does not read or is not in the
/// plan; [`ExperimentError::Write`] when the folder or its files cannot be written.
pub fn prepare_folder(
    dir: &Path,
    name: &str,
    config: &Manifest,
    force: bool,
) -> Result<Vec<RunResult>, ExperimentError> {
    let refused = |message: String| ExperimentError::Refused { path: dir.into(), message };
    let write_error = |path: &Path, source| ExperimentError::Write { path: path.into(), source };
    let config_path = dir.join("config.json");
    let runs_path = dir.join(RUNS_FILE);
    let mut done = Vec::new();
    if dir.exists() && !force {
        if !dir.is_dir() {
            return Err(refused("exists and is not a folder".into()));
        }
        if config_path.exists() {
            let earlier = Manifest::read(&config_path)?;
            if &earlier != config {
                return Err(refused(format!(
                    "holds the results of another experiment (its config.json plans other runs or parameters{}); pass --force to replace them, or choose another --out",
                    if earlier.hfriq_version == config.hfriq_version {
                        String::new()
                    } else {
                        format!(", with hfriq {}", earlier.hfriq_version)
                    }
                )));
            }
            done = read_finished(&runs_path, config)?;
        } else if std::fs::read_dir(dir).map_err(|e| write_error(dir, e))?.next().is_some() {
            return Err(refused(
                "is not empty and holds no experiment (no config.json); pass --force to write into it, or choose another --out".into(),
            ));
        }
    }
    // The files that write_outputs writes from the results (config.json and runs.jsonl are
    // written here).
    let (table, _, _) = naming(config, name);
    let outputs = [
        format!("{table}.md"),
        format!("{table}.csv"),
        LEARNING_CURVES.into(),
        "comparison.md".into(),
        "comparison.csv".into(),
        COMPARISON_CURVES.into(),
    ];
    if force && dir.is_dir() {
        for path in outputs.iter().map(|f| dir.join(f)).filter(|p| p.is_file()) {
            std::fs::remove_file(&path).map_err(|e| write_error(&path, e))?;
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| write_error(dir, e))?;
    // What the atomic writes of a killed command left.
    for file in outputs.iter().map(String::as_str).chain(["config.json", RUNS_FILE]) {
        crate::remove_stale_temporaries(dir, file);
    }
    let config_text = serde_json::to_string_pretty(config).map_err(|e| refused(e.to_string()))?;
    crate::write_atomic(&config_path, format!("{config_text}\n").as_bytes())
        .map_err(|e| write_error(&config_path, e))?;
    crate::write_atomic(&runs_path, runs_jsonl(&done)?.as_bytes()).map_err(|e| write_error(&runs_path, e))?;
    Ok(done)
}

/// The runs of `config`'s plan in `path`, each once; a last line without its newline is a
/// write that a kill cut short, and is left out.
fn read_finished(path: &Path, config: &Manifest) -> Result<Vec<RunResult>, ExperimentError> {
    let text = match crate::read_text_bounded(path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(ExperimentError::File { path: path.into(), message: e.to_string() }),
    };
    let whole = text.rfind('\n').map_or("", |end| &text[..=end]);
    let runs: Vec<RunResult> = parse_jsonl(whole, path)?;
    let planned: std::collections::HashSet<(&str, usize, u64)> =
        config.runs.iter().map(|r| (r.case.as_str(), r.index, r.seed)).collect();
    let mut kept: Vec<RunResult> = Vec::new();
    for (line, r) in runs.into_iter().enumerate() {
        if !planned.contains(&(r.case.as_str(), r.index, r.seed)) {
            return Err(ExperimentError::Line {
                path: path.into(),
                line: line + 1,
                message: format!("run {} #{} (seed {}) is not in the plan of config.json", r.case, r.index, r.seed),
            });
        }
        if !kept.iter().any(|k| k.case == r.case && k.index == r.index) {
            kept.push(r);
        }
    }
    Ok(kept)
}

/// Runs as JSONL, a line each.
fn runs_jsonl(results: &[RunResult]) -> Result<String, ExperimentError> {
    let mut jsonl = String::new();
    for r in results {
        jsonl.push_str(&serde_json::to_string(r).map_err(|e| ExperimentError::Invalid(e.to_string()))?);
        jsonl.push('\n');
    }
    Ok(jsonl)
}

/// Appends finished runs to an output folder's `runs.jsonl` as they come, each line with one
/// write, so that what an interrupted experiment did is on disk.
#[derive(Debug)]
pub struct RunsAppender {
    path: std::path::PathBuf,
    file: std::sync::Mutex<std::fs::File>,
}

impl RunsAppender {
    /// Append to `dir`'s `runs.jsonl` (as [`prepare_folder`] left it).
    ///
    /// # Errors
    /// [`ExperimentError::Write`] when it cannot be opened.
    pub fn open(dir: &Path) -> Result<Self, ExperimentError> {
        let path = dir.join(RUNS_FILE);
        let file = std::fs::OpenOptions::new()
            .append(true)
            .create(true)
            .open(&path)
            .map_err(|source| ExperimentError::Write { path: path.clone(), source })?;
        Ok(Self { path, file: std::sync::Mutex::new(file) })
    }

    /// Append `result` as a line.
    ///
    /// # Errors
    /// [`ExperimentError::Write`] when it cannot be written.
    pub fn append(&self, result: &RunResult) -> Result<(), ExperimentError> {
        use std::io::Write;
        let line = runs_jsonl(std::slice::from_ref(result))?;
        let mut file = self.file.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        file.write_all(line.as_bytes()).map_err(|source| ExperimentError::Write { path: self.path.clone(), source })
    }
}

/// Write the finished runs of an interrupted experiment into `dir`'s `runs.jsonl`, whole and
/// in the order of the plan (`results` is in that order).
///
/// # Errors
/// [`ExperimentError::Write`] when it cannot be written.
pub fn write_finished(dir: &Path, results: &[RunResult]) -> Result<(), ExperimentError> {
    let path = dir.join(RUNS_FILE);
    crate::write_atomic(&path, runs_jsonl(results)?.as_bytes())
        .map_err(|source| ExperimentError::Write { path, source })
}

/// Write `runs.jsonl`, `<name>.md`, `<name>.csv`, `learning_curves.svg` and the manifest
/// `config.json` into `dir` (created if needed), each atomically; the cases in the manifest's
/// order. A sweep adds `comparison.md` and `comparison.csv` (environment steps, rules and
/// wall time per case); a comparison writes those instead of `<name>.*`, and its learners'
/// curves, `comparison_curves.svg`. A Table 1 experiment's tables are `table1.*`, beside the paper's figures.
///
/// # Errors
/// [`ExperimentError::File`] when a file cannot be written.
pub fn write_outputs(
    dir: &Path,
    name: &str,
    results: &[RunResult],
    config: &Manifest,
) -> Result<Vec<CaseRow>, ExperimentError> {
    let (name, title, paper) = naming(config, name);
    let order = &config.cases;
    let file_error = |path: &Path, e: String| ExperimentError::File { path: path.into(), message: e };
    std::fs::create_dir_all(dir).map_err(|source| ExperimentError::Write { path: dir.into(), source })?;
    let write = |file: &str, text: &str| {
        let path = dir.join(file);
        crate::write_atomic(&path, text.as_bytes()).map_err(|source| ExperimentError::Write { path, source })
    };
    write(RUNS_FILE, &runs_jsonl(results)?)?;
    let rows = case_rows(results, order, paper);
    // A comparison's own table is comparison.md (environment steps, the learners' measure).
    if config.kind != "compare" {
        write(&format!("{name}.md"), &table_markdown(&rows, &title))?;
        write(&format!("{name}.csv"), &table_csv(&rows))?;
    }
    let curves = learning_curves_svg(results, order, paper, &curves_title(&title))
        .map_err(|e| file_error(dir, e.to_string()))?;
    write(LEARNING_CURVES, &curves)?;
    // Learners and parameter points differ in environment steps and time, not only episodes.
    if config.kind == "compare" || config.kind == "sweep" {
        let rows = super::comparison_rows(results, order);
        let title = if config.kind == "compare" {
            COMPARISON_TITLE.to_string()
        } else {
            format!("{title}: environment steps and time")
        };
        write("comparison.md", &super::comparison_markdown(&rows, &title))?;
        write("comparison.csv", &super::comparison_csv(&rows))?;
        if config.kind == "compare" {
            if have_episode_rewards(results) {
                let curves = comparison_curves(results, config, &curves_title(&title))
                    .map_err(|e| file_error(dir, e.to_string()))?;
                write(COMPARISON_CURVES, &curves)?;
            } else {
                // Runs read from a runs.jsonl without episode rewards have no curve to draw;
                // a figure of other runs must not stay beside them.
                let stale = dir.join(COMPARISON_CURVES);
                if stale.is_file() {
                    std::fs::remove_file(&stale).map_err(|source| ExperimentError::Write { path: stale, source })?;
                }
            }
        }
    }
    let config_text = serde_json::to_string_pretty(config).map_err(|e| file_error(dir, e.to_string()))?;
    write("config.json", &format!("{config_text}\n"))?;
    Ok(rows)
}

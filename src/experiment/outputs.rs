use super::{ExperimentError, Manifest, PAPER_TABLE1, RunResult, Summary};
use crate::plot::{CaseCurves, PlotError, RunCurve, experiment_curves_svg};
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

/// Statistics per case, in `order` (cases with no runs are left out).
pub fn case_rows(results: &[RunResult], order: &[String], paper: &[(&str, f64, f64)]) -> Vec<CaseRow> {
    order
        .iter()
        .filter_map(|case| {
            let runs: Vec<&RunResult> = results.iter().filter(|r| &r.case == case).collect();
            if runs.is_empty() {
                return None;
            }
            let converged: Vec<&&RunResult> = runs.iter().filter(|r| r.summary.converged).collect();
            let episodes: Vec<f64> = converged.iter().map(|r| r.summary.episodes as f64).collect();
            let rules: Vec<f64> = converged.iter().map(|r| r.summary.rules as f64).collect();
            let stable: Vec<f64> = converged.iter().map(|r| r.stable_from as f64).collect();
            Some(CaseRow {
                case: case.clone(),
                runs: runs.len(),
                not_converged: runs.len() - converged.len(),
                episodes: Summary::of(&episodes),
                rules: Summary::of(&rules),
                stable_from: Summary::of(&stable),
                paper: paper.iter().find(|p| p.0 == case).map(|p| (p.1, p.2)),
            })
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
    out.push_str("| case | runs | not converged | episodes mean | sd | 95% CI | rules mean | sd | 95% CI | stable from | paper episodes | paper rules |\n");
    out.push_str("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
    for r in rows {
        let (pe, pr) = r.paper.map_or((String::new(), String::new()), |(e, q)| (format!("{e}"), format!("{q}")));
        let [em, esd, eci, rm, rsd, rci, stable] = r.numbers();
        let _ = writeln!(
            out,
            "| {} | {} | {} | {em:.1} | {esd:.1} | ±{eci:.1} | {rm:.1} | {rsd:.1} | ±{rci:.1} | {stable:.1} | {pe} | {pr} |",
            r.case, r.runs, r.not_converged
        );
    }
    out.push_str(
        "\nStatistics over the converged runs; a run that never passed the stop test is counted, not averaged.\n",
    );
    out
}

/// The table as CSV (full precision).
pub fn table_csv(rows: &[CaseRow]) -> String {
    let mut out = String::from(
        "case,runs,not_converged,episodes_mean,episodes_sd,episodes_ci95,rules_mean,rules_sd,rules_ci95,stable_from_mean,paper_episodes,paper_rules\n",
    );
    for r in rows {
        let (pe, pr) = r.paper.map_or((String::new(), String::new()), |(e, q)| (format!("{e:?}"), format!("{q:?}")));
        let _ = write!(out, "{},{},{}", r.case, r.runs, r.not_converged);
        for x in r.numbers() {
            let _ = write!(out, ",{x:?}");
        }
        let _ = writeln!(out, ",{pe},{pr}");
    }
    out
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
    let text = std::fs::read_to_string(path)
        .map_err(|e| ExperimentError::File { path: path.into(), message: e.to_string() })?;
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

/// Write `runs.jsonl`, `<name>.md`, `<name>.csv`, `learning_curves.svg` and the manifest
/// `config.json` into `dir` (created if needed), each atomically; the cases in the manifest's
/// order. A Table 1 experiment's tables are `table1.*`, beside the paper's figures.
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
    std::fs::create_dir_all(dir).map_err(|e| file_error(dir, e.to_string()))?;
    let write = |file: &str, text: &str| {
        let path = dir.join(file);
        crate::write_atomic(&path, text.as_bytes()).map_err(|e| file_error(&path, e.to_string()))
    };
    let mut jsonl = String::new();
    for r in results {
        jsonl.push_str(&serde_json::to_string(r).map_err(|e| file_error(dir, e.to_string()))?);
        jsonl.push('\n');
    }
    write("runs.jsonl", &jsonl)?;
    let rows = case_rows(results, order, paper);
    write(&format!("{name}.md"), &table_markdown(&rows, &title))?;
    write(&format!("{name}.csv"), &table_csv(&rows))?;
    let curves = learning_curves_svg(results, order, paper, &curves_title(&title))
        .map_err(|e| file_error(dir, e.to_string()))?;
    write("learning_curves.svg", &curves)?;
    let config_text = serde_json::to_string_pretty(config).map_err(|e| file_error(dir, e.to_string()))?;
    write("config.json", &format!("{config_text}\n"))?;
    Ok(rows)
}

//! An experiment's output folder, written whole: `runs.jsonl`, its tables, its figures and
//! the manifest.

use super::curves::{
    COMPARISON_CURVES, COMPARISON_TITLE, LEARNING_CURVES, comparison_curves, curves_title, have_episode_rewards,
    learning_curves_svg, naming,
};
use super::runs_file::{RUNS_FILE, runs_jsonl};
use super::tables::{CaseRow, case_rows, table_csv, table_markdown};
use super::{ExperimentError, Manifest, RunResult};
use std::path::Path;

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

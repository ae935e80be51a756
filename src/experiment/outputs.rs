use super::{ExperimentError, Manifest, PAPER_TABLE1, RunResult, Summary};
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

/// Steps per episode, median and inter-quartile band per case. A run that has stopped is
/// counted at its last episode's steps (its converged policy) for later episodes.
///
/// # Errors
/// A plotting error as text.
pub fn learning_curves_svg(results: &[RunResult], order: &[String]) -> Result<String, String> {
    use plotters::prelude::*;
    let longest = results.iter().map(|r| r.steps.len()).max().unwrap_or(1).max(2);
    let horizon = longest.min(200);
    let max_steps = results.iter().flat_map(|r| r.steps.iter().copied()).max().unwrap_or(1).max(1) as f64;
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (900, 560)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
            .margin(20)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .caption("steps per episode: median and inter-quartile band", ("sans-serif", 18))
            .build_cartesian_2d(1f64..horizon as f64, 0f64..max_steps * 1.05)
            .map_err(|e| e.to_string())?;
        chart.configure_mesh().x_desc("episode").y_desc("steps").draw().map_err(|e| e.to_string())?;
        for (c, case) in order.iter().enumerate() {
            let runs: Vec<&RunResult> = results.iter().filter(|r| &r.case == case && !r.steps.is_empty()).collect();
            if runs.is_empty() {
                continue;
            }
            let colour = Palette99::pick(c);
            let mut median = Vec::with_capacity(horizon);
            let mut band_low = Vec::with_capacity(horizon);
            let mut band_high = Vec::with_capacity(horizon);
            for e in 0..horizon {
                let mut at: Vec<f64> = runs.iter().map(|r| r.steps[e.min(r.steps.len() - 1)] as f64).collect();
                at.sort_by(f64::total_cmp);
                let q = |p: f64| at[((at.len() - 1) as f64 * p).round() as usize];
                let x = (e + 1) as f64;
                median.push((x, q(0.5)));
                band_low.push((x, q(0.25)));
                band_high.push((x, q(0.75)));
            }
            let polygon: Vec<(f64, f64)> = band_low.iter().copied().chain(band_high.iter().rev().copied()).collect();
            chart.draw_series(std::iter::once(Polygon::new(polygon, colour.mix(0.15)))).map_err(|e| e.to_string())?;
            chart
                .draw_series(LineSeries::new(median, colour.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(case.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 16, y)], colour.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()
            .map_err(|e| e.to_string())?;
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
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
    let (name, title, paper): (&str, &str, &[(&str, f64, f64)]) = if config.is_table1() {
        ("table1", "Table 1: FRIQ, HFRIQ and optimised HFRIQ on Mountain car", &PAPER_TABLE1)
    } else {
        (name, name, &[])
    };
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
    write(&format!("{name}.md"), &table_markdown(&rows, title))?;
    write(&format!("{name}.csv"), &table_csv(&rows))?;
    write("learning_curves.svg", &learning_curves_svg(results, order).map_err(|e| file_error(dir, e))?)?;
    let config_text = serde_json::to_string_pretty(config).map_err(|e| file_error(dir, e.to_string()))?;
    write("config.json", &format!("{config_text}\n"))?;
    Ok(rows)
}

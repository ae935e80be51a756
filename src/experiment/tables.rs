//! An experiment's table of cases: each case's statistics over its runs, as Markdown and CSV.

use super::RunResult;
use crate::csv_table::CsvTable;
use crate::stats::Summary;
use serde::Serialize;
use std::fmt::Write;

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

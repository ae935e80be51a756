//! Humanised display of a rule base: numbers beside linguistic terms, and full-precision CSV.

use super::RuleBase;
use crate::csv_table::CsvTable;
use std::fmt::Write;

/// A readable table: one line per rule, each antecedent shown as its value and its term
/// (`~TERM` when the value lies between terms, nearest shown).
pub fn render_table(base: &RuleBase) -> String {
    let dims = base.dimensions();
    let cell = |k: usize, x: f64| -> String {
        match dims[k].term_of(x) {
            Some((t, true)) => format!("{} ({})", trim(x), t.name),
            Some((t, false)) => format!("{} (~{})", trim(x), t.name),
            None => trim(x),
        }
    };
    let mut rows: Vec<Vec<String>> = Vec::with_capacity(base.len() + 1);
    let mut header = vec!["id".to_string(), "kind".to_string()];
    header.extend(dims.iter().map(|d| d.name.clone()));
    header.push("q".into());
    rows.push(header);
    for i in 0..base.len() {
        let mut row = vec![base.id(i).0.to_string(), base.kind(i).to_string()];
        row.extend((0..dims.len()).map(|k| cell(k, base.coordinate(i, k))));
        row.push(format!("{:.3}", base.q(i)));
        rows.push(row);
    }
    let widths: Vec<usize> =
        (0..rows[0].len()).map(|c| rows.iter().map(|r| r[c].chars().count()).max().unwrap_or(0)).collect();
    let mut out = String::new();
    for row in &rows {
        let line: Vec<String> = row.iter().zip(&widths).map(|(s, &w)| format!("{s:<w$}")).collect();
        let _ = writeln!(out, "{}", line.join("  ").trim_end());
    }
    let _ = writeln!(out, "{} rules", base.len());
    out
}

/// `id,kind,<dimension names>,q` with every number at round-trip precision.
pub fn render_csv(base: &RuleBase) -> String {
    let names = base.dimensions().iter().map(|d| d.name.clone());
    let mut table =
        CsvTable::new(["id".to_string(), "kind".to_string()].into_iter().chain(names).chain(["q".to_string()]));
    for i in 0..base.len() {
        let mut fields = vec![base.id(i).0.to_string(), base.kind(i).to_string()];
        fields.extend((0..base.dimensions().len()).map(|k| format!("{:?}", base.coordinate(i, k))));
        fields.push(format!("{:?}", base.q(i)));
        table.row(fields);
    }
    table.finish()
}

/// A short decimal form of `x` (up to 6 decimals, trailing zeros dropped).
fn trim(x: f64) -> String {
    let s = format!("{x:.6}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rules::{Dimension, RuleKind};

    #[test]
    fn table_shows_terms_and_csv_full_precision() {
        let dims = vec![
            Dimension::new("position", -1.5, 0.5).with_terms(&["LEFT1", "RIGHT1"], &[-0.065, 0.14]),
            Dimension::new("force", -1.0, 1.0).with_terms(&["LEFT", "STOPPED", "RIGHT"], &[-1.0, 0.0, 1.0]),
        ];
        let mut b = RuleBase::new(dims).unwrap();
        b.push(RuleKind::Learned, &[0.14, 0.0], 0.1 + 0.2, None).unwrap();
        b.push(RuleKind::Learned, &[0.0, 1.0], -2.0, None).unwrap();
        let t = render_table(&b);
        assert!(t.contains("0.14 (RIGHT1)"), "{t}");
        assert!(t.contains("0 (~LEFT1)"), "{t}");
        assert!(t.contains("1 (RIGHT)"), "{t}");
        let c = render_csv(&b);
        assert!(c.starts_with("id,kind,position,force,q\n"));
        assert!(c.contains("1,learned,0.14,0.0,0.30000000000000004"), "{c}");
    }
}

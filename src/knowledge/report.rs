//! The expert validation report (paper Tables 2 and 3): what became of each injected rule.

use crate::fri::{Five, FriError};
use crate::rules::{RuleBase, RuleId};
use serde::Serialize;
use std::fmt::Write;

/// What happened to an injected expert rule.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "fate", rename_all = "snake_case")]
pub enum Fate {
    /// Still in the rule base, at its injected antecedent.
    Unchanged,
    /// Still in the rule base, moved by tuning or merging.
    Tuned,
    /// Merged away: it went into the rule `into` (the final survivor of the merge chain),
    /// the `into_number`-th injected rule if that is an injected expert rule.
    Merged {
        /// Id of the rule it ended up in.
        into: RuleId,
        /// Its number among the injected rules (R#), if it is one.
        into_number: Option<usize>,
    },
}

/// One row of the report.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ExpertFate {
    /// Number among the injected rules, in injection order (R#1 …).
    pub number: usize,
    /// The rule's id.
    pub id: RuleId,
    /// The injected antecedent (state, then action).
    pub original: Vec<f64>,
    /// The final antecedent (for a merged rule: where it was when it was merged away).
    pub tuned: Vec<f64>,
    /// The available action nearest to the tuned action coordinate.
    pub tuned_action: f64,
    /// Distance between the original and the tuned antecedent in the continuous vague
    /// environment (the exact integral of the scaling functions).
    pub moved: f64,
    /// What became of it.
    pub fate: Fate,
}

/// The fate of every injected expert rule of `base`, found among its rules and in its merge
/// log, in injection order.
///
/// # Errors
/// [`FriError`] when an antecedent lies outside the interpolator's universes.
pub fn validation_report(base: &RuleBase, five: &Five, actions: &[f64]) -> Result<Vec<ExpertFate>, FriError> {
    // (id, injected, final antecedent, alive)
    let mut injected: Vec<(RuleId, Vec<f64>, Vec<f64>, bool)> = (0..base.len())
        .filter_map(|i| base.injected(i).map(|inj| (base.id(i), inj.to_vec(), base.antecedent(i), true)))
        .collect();
    for m in base.merges() {
        if let Some(inj) = &m.absorbed.injected {
            injected.push((m.absorbed.id, inj.clone(), m.absorbed.antecedent.clone(), false));
        }
    }
    injected.sort_by_key(|r| r.0);
    let number_of = |id: RuleId| injected.iter().position(|r| r.0 == id).map(|p| p + 1);
    let n = five.dims().len();
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    let mut rows = Vec::with_capacity(injected.len());
    for (index, (id, original, tuned, alive)) in injected.iter().enumerate() {
        for (k, dim) in five.dims().iter().enumerate() {
            a[k] = dim.scaled_exact(original[k])?;
            b[k] = dim.scaled_exact(tuned[k])?;
        }
        let moved = a.iter().zip(&b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt();
        let fate = if !alive {
            let into = final_survivor(base, *id);
            Fate::Merged { into, into_number: number_of(into) }
        } else if original == tuned {
            Fate::Unchanged
        } else {
            Fate::Tuned
        };
        let action = tuned[n - 1];
        let tuned_action =
            actions.iter().copied().min_by(|x, y| (x - action).abs().total_cmp(&(y - action).abs())).unwrap_or(action);
        rows.push(ExpertFate {
            number: index + 1,
            id: *id,
            original: original.clone(),
            tuned: tuned.clone(),
            tuned_action,
            moved,
            fate,
        });
    }
    Ok(rows)
}

/// Follow the merge log from `id` to the rule it finally went into.
fn final_survivor(base: &RuleBase, id: RuleId) -> RuleId {
    let mut current = id;
    // Each step follows a strictly later merge, so this ends within the log's length.
    for _ in 0..=base.merges().len() {
        match base.merges().iter().find(|m| m.absorbed.id == current) {
            Some(m) => current = m.survivor,
            None => break,
        }
    }
    current
}

fn fate_text(f: &Fate) -> String {
    match f {
        Fate::Unchanged => "kept unchanged".into(),
        Fate::Tuned => "tuned".into(),
        Fate::Merged { into, into_number: Some(k) } => format!("merged into R#{k} (id {})", into.0),
        Fate::Merged { into, into_number: None } => format!("merged into rule id {}", into.0),
    }
}

fn number(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// The report as a Markdown table; `names` are the antecedent dimensions' names.
pub fn report_markdown(rows: &[ExpertFate], names: &[String], title: &str) -> String {
    let mut out = format!("# {title}\n\n");
    let n = names.len();
    let _ = write!(out, "| R# | id |");
    for name in names {
        let _ = write!(out, " {name} |");
    }
    for name in &names[..n - 1] {
        let _ = write!(out, " tuned {name} |");
    }
    let _ = writeln!(out, " tuned {} | moved | fate |", names[n - 1]);
    let _ = writeln!(out, "|{}", "---|".repeat(2 * n + 4));
    for r in rows {
        let _ = write!(out, "| {} | {} |", r.number, r.id.0);
        for x in &r.original {
            let _ = write!(out, " {} |", number(*x));
        }
        for x in &r.tuned[..n - 1] {
            let _ = write!(out, " {} |", number(*x));
        }
        let _ = writeln!(out, " {} | {} | {} |", number(r.tuned_action), number(r.moved), fate_text(&r.fate));
    }
    let kept = rows.iter().filter(|r| !matches!(r.fate, Fate::Merged { .. })).count();
    let unchanged = rows.iter().filter(|r| r.fate == Fate::Unchanged).count();
    let _ = writeln!(
        out,
        "\n{kept} of {} injected rules remain ({unchanged} unchanged); merged away: {}.",
        rows.len(),
        rows.len() - kept
    );
    out
}

/// The report as CSV with full precision.
pub fn report_csv(rows: &[ExpertFate], names: &[String]) -> String {
    let n = names.len();
    let mut out = String::from("number,id");
    for name in names {
        let _ = write!(out, ",{name}");
    }
    for name in names {
        let _ = write!(out, ",tuned_{name}");
    }
    out.push_str(",tuned_action,moved,fate,into\n");
    for r in rows {
        let _ = write!(out, "{},{}", r.number, r.id.0);
        for x in r.original.iter().chain(&r.tuned) {
            let _ = write!(out, ",{x:?}");
        }
        let (fate, into) = match &r.fate {
            Fate::Unchanged => ("unchanged", String::new()),
            Fate::Tuned => ("tuned", String::new()),
            Fate::Merged { into, .. } => ("merged", into.0.to_string()),
        };
        let _ = writeln!(out, ",{:?},{:?},{fate},{into}", r.tuned_action, r.moved);
    }
    let _ = n;
    out
}

/// An SVG of the state plane (the first two state dimensions): an arrow from each injected
/// rule to where it ended, coloured by its injected action; merged rules end in a cross.
///
/// # Errors
/// A plotting error as text (cannot happen for finite data).
pub fn report_svg(rows: &[ExpertFate], base: &RuleBase, actions: &[f64]) -> Result<String, String> {
    use plotters::prelude::*;
    let dims = base.dimensions();
    let (dx, dy) = (&dims[0], &dims[1.min(dims.len() - 2)]);
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, (720, 540)).into_drawing_area();
        root.fill(&WHITE).map_err(|e| e.to_string())?;
        let mut chart = ChartBuilder::on(&root)
            .margin(30)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .caption("injected expert rules -> tuned", ("sans-serif", 18))
            .build_cartesian_2d(dx.lo..dx.hi, dy.lo..dy.hi)
            .map_err(|e| e.to_string())?;
        chart.configure_mesh().x_desc(dx.name.as_str()).y_desc(dy.name.as_str()).draw().map_err(|e| e.to_string())?;
        let palette = [RED, BLACK, BLUE, GREEN, MAGENTA, CYAN];
        let colour = |a: f64| {
            let i = actions.iter().position(|&x| x == a).unwrap_or(0);
            palette[i % palette.len()]
        };
        for r in rows {
            let c = colour(r.original[dims.len() - 1]);
            let from = (r.original[0], r.original[1.min(dims.len() - 2)]);
            let to = (r.tuned[0], r.tuned[1.min(dims.len() - 2)]);
            chart
                .draw_series(std::iter::once(PathElement::new(vec![from, to], c.stroke_width(2))))
                .map_err(|e| e.to_string())?;
            chart.draw_series(std::iter::once(Circle::new(from, 4, c.filled()))).map_err(|e| e.to_string())?;
            if matches!(r.fate, Fate::Merged { .. }) {
                chart.draw_series(std::iter::once(Cross::new(to, 6, c.stroke_width(2)))).map_err(|e| e.to_string())?;
            } else {
                chart
                    .draw_series(std::iter::once(TriangleMarker::new(to, 5, c.filled())))
                    .map_err(|e| e.to_string())?;
            }
            chart
                .draw_series(std::iter::once(Text::new(
                    format!("R#{}", r.number),
                    from,
                    ("sans-serif", 11).into_font(),
                )))
                .map_err(|e| e.to_string())?;
        }
        root.present().map_err(|e| e.to_string())?;
    }
    Ok(svg)
}

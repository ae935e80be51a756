//! The expert validation report (paper Tables 2 and 3): what became of each injected rule.

use super::pruning::argmax;
use crate::csv_table::CsvTable;
use crate::fri::{Five, FriError};
use crate::rules::{Dimension, RuleBase, RuleId};
use serde::Serialize;
use std::fmt::Write;

/// A rule counts as moved when it left the box of `length_k / MOVED_RATE` around its injected
/// antecedent in some dimension `k`: the paper's insertion distance (dR = 40), inside which the
/// learner itself treats two points as one place.
pub const MOVED_RATE: f64 = 40.0;

/// What became of an injected expert rule, judged against the learned Q-function.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "fate", rename_all = "snake_case")]
pub enum Fate {
    /// Still in the rule base, where it was injected, the learned greedy action at its
    /// injected state is its action, and learning bears it out: its value was updated, and
    /// the base without the rule prefers its action there too.
    Confirmed,
    /// Still in the rule base, where it was injected, and the greedy action at its state is
    /// its action, but on the rule's own word: its value never left the injected one, or only
    /// its own vote holds the action (or both). Or, for a taught or advising expert, the
    /// greedy action there is another whose value never moved from where it started: an
    /// untried action's optimism, no evidence against the expert.
    Unverified {
        /// Whether its value is still the one it was injected with (no update reached it).
        untouched: bool,
        /// The greedy action at its state of the base without the rule, when it is another.
        without_it: Option<f64>,
        /// The greedy action at its state, when it is another whose value there lies within
        /// a hundredth of the range of the base's values of its start value, and started at
        /// least as high as the expert's own.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        untried: Option<f64>,
        /// For a taught or advising expert whose action the greedy choice takes: the evidence
        /// learning did not give.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        lacking: Option<Lacking>,
    },
    /// Still in the rule base, but moved away from where it was injected, or its injected
    /// state now prefers another action (or both).
    Corrected {
        /// Whether it moved (see [`MOVED_RATE`]).
        moved: bool,
        /// The learned greedy action at its injected state, when it is not the rule's action.
        prefers: Option<f64>,
    },
    /// Merged away: it went into the rule `into` (the final survivor of the merge chain),
    /// the `into_number`-th injected rule if that is an injected expert rule.
    Merged {
        /// Id of the rule it ended up in.
        into: RuleId,
        /// Its number among the injected rules (R#), if it is one.
        into_number: Option<usize>,
    },
}

/// The evidence a taught or advising expert lacks to be confirmed (the margin is a hundredth
/// of the range of the base's values, distill's).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Lacking {
    /// Its value at its state moved by no more than the margin: dense traces touched it, and
    /// learning did not reach it.
    Learned,
    /// No learning step took its action in its own cell (an advising expert counts them).
    Taken,
    /// The values prefer its action by no more than the margin: either action will do.
    Preference,
}

impl Lacking {
    fn words(self) -> &'static str {
        match self {
            Lacking::Learned => "value not learned",
            Lacking::Taken => "action never taken in its cell",
            Lacking::Preference => "values barely prefer it",
        }
    }
}

impl Fate {
    /// The fate's one word: `confirmed`, `unverified`, `corrected` or `merged`.
    pub fn word(&self) -> &'static str {
        match self {
            Fate::Confirmed => "confirmed",
            Fate::Unverified { .. } => "unverified",
            Fate::Corrected { .. } => "corrected",
            Fate::Merged { .. } => "merged",
        }
    }

    /// The fate in a few words, for the report and the validation plot: the word, and what
    /// changed or what the evidence lacks, actions named by `action_name`
    /// (`corrected: moved, prefers LEFT`; `unverified: never updated`).
    pub fn describe(&self, action_name: &dyn Fn(f64) -> String) -> String {
        match self {
            Fate::Confirmed => "confirmed".into(),
            Fate::Unverified { untouched, without_it, untried, lacking } => {
                let mut what = Vec::new();
                if *untouched {
                    what.push("never updated".to_string());
                } else if let Some(l) = lacking {
                    what.push(l.words().to_string());
                }
                if let Some(a) = without_it {
                    what.push(format!("without it {}", action_name(*a)));
                }
                if let Some(a) = untried {
                    what.push(format!("{} preferred untried", action_name(*a)));
                }
                format!("unverified: {}", what.join(", "))
            }
            Fate::Corrected { moved, prefers } => {
                let mut what = Vec::new();
                if *moved {
                    what.push("moved".to_string());
                }
                if let Some(a) = prefers {
                    what.push(format!("prefers {}", action_name(*a)));
                }
                format!("corrected: {}", what.join(", "))
            }
            Fate::Merged { into, into_number: Some(k) } => format!("merged into R#{k} (id {})", into.0),
            Fate::Merged { into, into_number: None } => format!("merged into rule id {}", into.0),
        }
    }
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
    /// Its consequent at the end (for a merged rule: when it was merged away).
    pub final_q: f64,
    /// The learned greedy action at its injected state (ties to the first action).
    pub greedy_action: f64,
    /// What became of it.
    pub fate: Fate,
}

impl ExpertFate {
    /// The largest shift of one coordinate from where the rule was injected, as a share (%)
    /// of that dimension's range in `dimensions` (the rule base's), and that dimension.
    ///
    /// # Examples
    /// ```
    /// use hfriq::knowledge::{ExpertFate, Fate};
    /// use hfriq::rules::{Dimension, RuleId};
    /// let dims = [Dimension::new("position", -1.5, 0.5), Dimension::new("velocity", -0.07, 0.07),
    ///             Dimension::new("force", -1.0, 1.0)];
    /// let row = ExpertFate { number: 1, id: RuleId(9), original: vec![-0.5, 0.0, 1.0],
    ///     tuned: vec![-0.48, 0.0, 1.0], tuned_action: 1.0, moved: 0.02, final_q: 10.0,
    ///     greedy_action: 1.0, fate: Fate::Confirmed };
    /// let (k, share) = row.largest_move(&dims);
    /// assert_eq!(k, 0);
    /// assert!((share - 1.0).abs() < 1e-9);
    /// ```
    pub fn largest_move(&self, dimensions: &[Dimension]) -> (usize, f64) {
        (0..dimensions.len().min(self.tuned.len()).min(self.original.len()))
            .map(|k| (k, (self.tuned[k] - self.original[k]).abs() / dimensions[k].length() * 100.0))
            .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
            .unwrap_or((0, 0.0))
    }
}

/// The fate of every injected expert rule of `base`, found among its rules and in its merge
/// log, in injection order; the greedy actions are those of `base` interpolated by `five`
/// over `actions`.
///
/// # Errors
/// [`FriError`] when an antecedent lies outside the interpolator's universes, or `actions` is
/// empty.
pub fn validation_report(base: &RuleBase, five: &Five, actions: &[f64]) -> Result<Vec<ExpertFate>, FriError> {
    struct Injected {
        id: RuleId,
        original: Vec<f64>,
        last: Vec<f64>,
        q: f64,
        injected_q: Option<f64>,
        alive: bool,
    }
    let mut injected: Vec<Injected> = (0..base.len())
        .filter_map(|i| {
            base.injected(i).map(|inj| Injected {
                id: base.id(i),
                original: inj.to_vec(),
                last: base.antecedent(i),
                q: base.q(i),
                injected_q: base.injected_q(i),
                alive: true,
            })
        })
        .collect();
    for m in base.merges() {
        if let Some(inj) = &m.absorbed.injected {
            injected.push(Injected {
                id: m.absorbed.id,
                original: inj.clone(),
                last: m.absorbed.antecedent.clone(),
                q: m.absorbed.q,
                injected_q: m.absorbed.injected_q,
                alive: false,
            });
        }
    }
    injected.sort_by_key(|r| r.id);
    let number_of = |id: RuleId| injected.iter().position(|r| r.id == id).map(|p| p + 1);
    let dims = base.dimensions();
    let n = five.dims().len();
    let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
    let mut rows = Vec::with_capacity(injected.len());
    // Rules with a reach speak only within it: the Q-function knows where (built once).
    // The report judges by the learned values alone: advice (docs/design.md §5.8) would
    // otherwise confirm itself.
    let mut local = base
        .has_local_rules()
        .then(|| {
            let mut unadvised = base.clone();
            unadvised.set_advice(None);
            crate::learn::QFunction::new(unadvised, five.clone())
        })
        .transpose()?;
    for (index, r) in injected.iter().enumerate() {
        for (k, dim) in five.dims().iter().enumerate() {
            a[k] = dim.scaled_exact(r.original[k])?;
            b[k] = dim.scaled_exact(r.last[k])?;
        }
        let moved = a.iter().zip(&b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt();
        let action = r.original[n - 1];
        let greedy_action = greedy_at(base, five, local.as_mut(), &r.original[..n - 1], actions)?;
        let fate = if !r.alive {
            let into = final_survivor(base, r.id);
            Fate::Merged { into, into_number: number_of(into) }
        } else {
            let moved = (0..n).any(|k| (r.last[k] - r.original[k]).abs() > dims[k].length() / MOVED_RATE);
            let prefers = (greedy_action != action).then_some(greedy_action);
            if moved || prefers.is_some() {
                Fate::Corrected { moved, prefers }
            } else {
                // The evidence: an update reached the rule (a base written before injected
                // values were kept says nothing here), and the others agree without it.
                let untouched = r.injected_q.is_some_and(|q| q == r.q);
                let without_it = greedy_without(base, five, r.id, &r.original[..n - 1], actions)?;
                let without_it = (without_it != action).then_some(without_it);
                if untouched || without_it.is_some() {
                    Fate::Unverified { untouched, without_it, untried: None, lacking: None }
                } else {
                    Fate::Confirmed
                }
            }
        };
        let last_action = r.last[n - 1];
        let tuned_action = actions
            .iter()
            .copied()
            .min_by(|x, y| (x - last_action).abs().total_cmp(&(y - last_action).abs()))
            .unwrap_or(last_action);
        rows.push(ExpertFate {
            number: index + 1,
            id: r.id,
            original: r.original.clone(),
            tuned: r.last.clone(),
            tuned_action,
            moved,
            final_q: r.q,
            greedy_action,
            fate,
        });
    }
    // Taught experts are no rules: their word is in the values at their state. Learning bore
    // one out when the greedy action there is its action and the value taught there moved.
    let untried_margin = crate::reduce::default_min_margin(base);
    for t in base.taught() {
        let state = &t.antecedent[..n - 1];
        let action = t.antecedent[n - 1];
        let greedy_action = greedy_at(base, five, local.as_mut(), state, actions)?;
        let final_q = value_at(base, five, local.as_mut(), &t.antecedent)?;
        let fate = if greedy_action != action {
            let mut point = state.to_vec();
            point.push(greedy_action);
            let preferred = value_at(base, five, local.as_mut(), &point)?;
            // Dense traces touch every rule a little: a value counts as learned once it moved
            // by more than a hundredth of the range of the base's values (distill's margin).
            // Only an action that started at least as high as the expert's is optimism: one
            // taught below it (the alternatives) leads only because the expert's value fell.
            let start_of = |action: f64| t.start.iter().find(|(a, _)| *a == action).map(|&(_, v)| v);
            let optimism = match (start_of(greedy_action), start_of(action)) {
                (Some(v), Some(own)) => (preferred - v).abs() <= untried_margin && v >= own - untried_margin,
                _ => false,
            };
            // An advising expert counts the actions learning took in its cell: one never taken
            // there leads only by what reached it from elsewhere.
            let never_taken = !t.tried.is_empty() && t.tried.iter().all(|&(a, _)| a != greedy_action);
            let untried = optimism || never_taken;
            if untried {
                Fate::Unverified {
                    untouched: final_q == t.q,
                    without_it: None,
                    untried: Some(greedy_action),
                    lacking: None,
                }
            } else {
                Fate::Corrected { moved: false, prefers: Some(greedy_action) }
            }
        } else {
            // Evidence for the expert: its value learned (moved by more than the margin, not
            // only touched by dense traces) and, for an advising expert, its action taken in
            // its own cell.
            let learned = (final_q - t.q).abs() > untried_margin;
            let taken = t.tried.is_empty() || t.tried.iter().any(|&(a, count)| a == action && count > 0);
            // ... and the values preferring its action by more than the margin: where every
            // action is worth about the same, either will do and the values say nothing.
            let mut runner_up = f64::NEG_INFINITY;
            for &other in actions.iter().filter(|&&a| a != action) {
                let mut point = state.to_vec();
                point.push(other);
                runner_up = runner_up.max(value_at(base, five, local.as_mut(), &point)?);
            }
            let lacking = if !learned {
                Some(Lacking::Learned)
            } else if !taken {
                Some(Lacking::Taken)
            } else if final_q - runner_up <= untried_margin {
                Some(Lacking::Preference)
            } else {
                None
            };
            match lacking {
                None => Fate::Confirmed,
                lacking => Fate::Unverified { untouched: final_q == t.q, without_it: None, untried: None, lacking },
            }
        };
        rows.push(ExpertFate {
            number: rows.len() + 1,
            id: t.id,
            original: t.antecedent.clone(),
            tuned: t.antecedent.clone(),
            tuned_action: action,
            moved: 0.0,
            final_q,
            greedy_action,
            fate,
        });
    }
    Ok(rows)
}

/// The greedy action of `base` at `state` (ties to the first of `actions`); `local`, the
/// Q-function of a base whose rules have a reach, answers for it.
fn greedy_at(
    base: &RuleBase,
    five: &Five,
    local: Option<&mut crate::learn::QFunction>,
    state: &[f64],
    actions: &[f64],
) -> Result<f64, FriError> {
    if actions.is_empty() {
        return Err(FriError::DimensionMismatch { expected: 1, found: 0 });
    }
    if let Some(q) = local {
        return Ok(actions[q.best_action(state, actions)?.0]);
    }
    let mut point = state.to_vec();
    point.push(0.0);
    let mut values = Vec::with_capacity(actions.len());
    for &a in actions {
        if let Some(last) = point.last_mut() {
            *last = a;
        }
        values.push(five.conclusion(&point, base.columns(), base.consequents())?);
    }
    Ok(actions[argmax(&values)])
}

/// `Q(point)` of `base`; `local`, the Q-function of a base whose rules have a reach, answers
/// for it.
fn value_at(
    base: &RuleBase,
    five: &Five,
    local: Option<&mut crate::learn::QFunction>,
    point: &[f64],
) -> Result<f64, FriError> {
    match local {
        Some(q) => q.value(point),
        None => five.conclusion(point, base.columns(), base.consequents()),
    }
}

/// The greedy action at `state` of `base` without the rule `id`.
fn greedy_without(base: &RuleBase, five: &Five, id: RuleId, state: &[f64], actions: &[f64]) -> Result<f64, FriError> {
    let mut without = base.clone();
    if let Some(i) = without.index_of(id) {
        without.remove(i);
    }
    let mut local =
        without.has_local_rules().then(|| crate::learn::QFunction::new(without.clone(), five.clone())).transpose()?;
    greedy_at(&without, five, local.as_mut(), state, actions)
}

/// How many rules of a report met each fate.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize)]
pub struct FateCounts {
    /// Confirmed on evidence.
    pub confirmed: usize,
    /// Agreeing with the policy on their own word alone.
    pub unverified: usize,
    /// Moved, or their state prefers another action.
    pub corrected: usize,
    /// Merged away.
    pub merged: usize,
}

/// The counts of the four fates.
pub fn fate_counts(rows: &[ExpertFate]) -> FateCounts {
    let count = |word: &str| rows.iter().filter(|r| r.fate.word() == word).count();
    FateCounts {
        confirmed: count("confirmed"),
        unverified: count("unverified"),
        corrected: count("corrected"),
        merged: count("merged"),
    }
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

fn number(x: f64) -> String {
    let s = format!("{x:.4}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

/// The summary line: "k of n expert rules confirmed, u unverified, j corrected, m merged."
pub fn report_summary(rows: &[ExpertFate]) -> String {
    let FateCounts { confirmed, unverified, corrected, merged } = fate_counts(rows);
    format!(
        "{confirmed} of {} expert rules confirmed, {unverified} unverified, {corrected} corrected, {merged} merged.",
        rows.len()
    )
}

/// The report as a Markdown table; `dimensions` are the rule base's. "moved" is the vague
/// distance between the injected and the tuned antecedent, in the scaled units of the vague
/// environment (each dimension's shift times its scaling factor: with `v = 1` the
/// dimensions' own units, with `v = 1/length` fractions of their ranges); "largest move" the
/// largest shift of one coordinate in % of its range.
pub fn report_markdown(rows: &[ExpertFate], dimensions: &[Dimension], title: &str) -> String {
    let mut out = format!("# {title}\n\n");
    let names: Vec<&str> = dimensions.iter().map(|d| d.name.as_str()).collect();
    let n = names.len();
    let _ = write!(out, "| R# | id |");
    for name in &names {
        let _ = write!(out, " {name} |");
    }
    for name in &names[..n - 1] {
        let _ = write!(out, " tuned {name} |");
    }
    let _ = writeln!(
        out,
        " tuned {} | moved (vague distance, scaled units) | largest move (% of its range) | final q | greedy {} at its state | fate |",
        names[n - 1],
        names[n - 1]
    );
    let _ = writeln!(out, "|{}", "---|".repeat(2 * n + 7));
    for r in rows {
        let _ = write!(out, "| {} | {} |", r.number, r.id.0);
        for x in &r.original {
            let _ = write!(out, " {} |", number(*x));
        }
        for x in &r.tuned[..n - 1] {
            let _ = write!(out, " {} |", number(*x));
        }
        let (k, share) = r.largest_move(dimensions);
        let largest = if share < 0.005 { "0".to_string() } else { format!("{share:.2} ({})", names[k]) };
        let _ = writeln!(
            out,
            " {} | {} | {largest} | {:.1} | {} | {} |",
            number(r.tuned_action),
            number(r.moved),
            r.final_q,
            number(r.greedy_action),
            r.fate.describe(&|a| number(a))
        );
    }
    let _ = writeln!(out, "\n{}", report_summary(rows));
    out
}

/// The report as CSV with full precision.
pub fn report_csv(rows: &[ExpertFate], names: &[String]) -> String {
    let header = ["number".to_string(), "id".to_string()]
        .into_iter()
        .chain(names.iter().cloned())
        .chain(names.iter().map(|name| format!("tuned_{name}")))
        .chain(
            ["tuned_action", "moved", "final_q", "greedy_action", "fate", "moved_away", "prefers", "into", "untried"]
                .map(String::from),
        );
    let mut table = CsvTable::new(header);
    for r in rows {
        let untried = match &r.fate {
            Fate::Unverified { untried: Some(a), .. } => format!("{a:?}"),
            _ => String::new(),
        };
        let (moved_away, prefers, into) = match &r.fate {
            Fate::Confirmed => (String::new(), String::new(), String::new()),
            Fate::Unverified { without_it, untried, .. } => {
                (String::new(), untried.or(*without_it).map_or(String::new(), |a| format!("{a:?}")), String::new())
            }
            Fate::Corrected { moved, prefers } => {
                (moved.to_string(), prefers.map_or(String::new(), |a| format!("{a:?}")), String::new())
            }
            Fate::Merged { into, .. } => (String::new(), String::new(), into.0.to_string()),
        };
        let mut fields = vec![r.number.to_string(), r.id.0.to_string()];
        fields.extend(r.original.iter().chain(&r.tuned).map(|x| format!("{x:?}")));
        fields.extend([r.tuned_action, r.moved, r.final_q, r.greedy_action].iter().map(|x| format!("{x:?}")));
        fields.extend([r.fate.word().to_string(), moved_away, prefers, into, untried]);
        table.row(fields);
    }
    table.finish()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fri::{ScalingFunction, VagueDimension, VagueMode};
    use crate::knowledge::advise;
    use crate::learn::QFunction;
    use crate::rules::{ExpertBase, ExpertRule};

    /// A one-dimensional task with actions −1 and 1, its corner rules at 0 (the one at x = 1,
    /// a = 1 at `low`), and an expert advising action 1 at x = 0; then `shift` adds to the
    /// values of action −1's rules.
    fn advised_base(low: f64, shift: f64) -> (RuleBase, Five) {
        advised_and_shifted(low, shift, 0.0)
    }

    /// As [`advised_base`], and `own` added to the values of action 1's rules.
    fn advised_and_shifted(low: f64, shift: f64, own: f64) -> (RuleBase, Five) {
        let unit = ScalingFunction::constant(1.0).unwrap();
        let dim = |k| VagueDimension::new(k, -1.0, 1.0, unit.clone(), VagueMode::Exact).unwrap();
        let five = Five::new(vec![dim(0), dim(1)], 2.0).unwrap();
        let dims = vec![Dimension::new("x", -1.0, 1.0), Dimension::new("a", -1.0, 1.0)];
        let mut corners = RuleBase::with_corners(dims).unwrap();
        let far = corners.find_exact(&[1.0, 1.0]).unwrap();
        corners.set_q(far, low);
        let mut q = QFunction::new(corners, five.clone()).unwrap();
        let experts =
            ExpertBase { rules: vec![ExpertRule { state: vec![0.0], action: 1.0, line: 1 }], allow_conflicts: false };
        advise(&mut q, &experts, 5.0, &[0.5], &[-1.0, 1.0]).unwrap();
        let mut base = q.base().clone();
        for i in 0..base.len() {
            let add = if base.coordinate(i, 1) == -1.0 { shift } else { own };
            base.set_q(i, base.q(i) + add);
        }
        (base, five)
    }

    #[test]
    fn an_untried_action_leading_an_advising_expert_leaves_it_unverified_and_a_learned_one_corrects_it() {
        let fate = |shift| {
            let (base, five) = advised_base(0.0, shift);
            validation_report(&base, &five, &[-1.0, 1.0]).unwrap().remove(0).fate
        };
        // A tie goes to action −1, whose value is still its start: no evidence either way.
        assert_eq!(
            fate(0.0),
            Fate::Unverified { untouched: true, without_it: None, untried: Some(-1.0), lacking: None }
        );
        // Action −1 learned better there: the expert is corrected.
        assert_eq!(fate(10.0), Fate::Corrected { moved: false, prefers: Some(-1.0) });
        // Action −1 learned worse: the values agree with the expert.
        assert_eq!(fate(-10.0).word(), "confirmed");
    }

    #[test]
    fn an_advising_expert_is_confirmed_only_when_its_value_was_learned_its_action_taken_and_clearly_preferred() {
        // At x = 0 a rule of the same action weighs 1 and one of the other 1/5, so
        // Q(0, 1) = (low + 2 own + 0.4 shift) / 2.4 and Q(0, −1) = (2 shift + 0.2 low + 0.4 own) / 2.4;
        // the margin is a hundredth of the range of the rules' values.
        let fate = |low, shift, own, tried: Vec<(f64, u64)>| {
            let (mut base, five) = advised_and_shifted(low, shift, own);
            let mut taught = base.taught().to_vec();
            taught[0].tried = tried;
            base.set_taught(taught);
            validation_report(&base, &five, &[-1.0, 1.0]).unwrap().remove(0).fate
        };
        let both = || vec![(1.0, 4), (-1.0, 2)];
        let lacking = |fate: Fate| match fate {
            Fate::Unverified { lacking, untried: None, without_it: None, .. } => lacking,
            other => panic!("{other:?}"),
        };
        // Its value rose by 20 / 2.4, and leads the other action's by 16 / 2.4.
        assert_eq!(fate(0.0, 0.0, 10.0, both()), Fate::Confirmed);
        // Its action never taken in its cell.
        assert_eq!(lacking(fate(0.0, 0.0, 10.0, vec![(-1.0, 2)])), Some(Lacking::Taken));
        // It leads by 0.4 / 2.4, below the margin 0.195 (values from −9.5 to 10).
        assert_eq!(lacking(fate(-19.5, 0.0, 10.0, both())), Some(Lacking::Preference));
        // The other action fell by 10 and its own value stayed where it was.
        assert_eq!(lacking(fate(0.0, -10.0, 2.0, both())), Some(Lacking::Learned));
        assert_eq!(
            Fate::Unverified { untouched: false, without_it: None, untried: None, lacking: Some(Lacking::Preference) }
                .describe(&|a| format!("{a}")),
            "unverified: values barely prefer it"
        );
    }

    #[test]
    fn an_action_the_values_prefer_but_learning_never_took_in_the_experts_cell_is_no_evidence() {
        let fate = |tried: Vec<(f64, u64)>| {
            let (mut base, five) = advised_base(0.0, 10.0);
            let mut taught = base.taught().to_vec();
            taught[0].tried = tried;
            base.set_taught(taught);
            validation_report(&base, &five, &[-1.0, 1.0]).unwrap().remove(0).fate
        };
        // Action −1 leads by 10, learned elsewhere: taken there, it corrects the expert.
        assert_eq!(fate(vec![(1.0, 4), (-1.0, 3)]), Fate::Corrected { moved: false, prefers: Some(-1.0) });
        assert!(matches!(fate(vec![(1.0, 4)]), Fate::Unverified { untried: Some(a), .. } if a == -1.0));
        // Not counted (a base saved before the counts, or taught rather than advising).
        assert_eq!(fate(Vec::new()), Fate::Corrected { moved: false, prefers: Some(-1.0) });
    }

    #[test]
    fn a_preferred_value_counts_as_learned_once_it_moved_by_more_than_a_hundredth_of_the_range() {
        // The far rule at −1 000 sets the range of the values, so the margin is about 10.
        let fate = |shift| {
            let (base, five) = advised_base(-1000.0, shift);
            validation_report(&base, &five, &[-1.0, 1.0]).unwrap().remove(0).fate
        };
        assert!(matches!(fate(5.0), Fate::Unverified { untried: Some(a), .. } if a == -1.0), "{:?}", fate(5.0));
        assert_eq!(fate(50.0), Fate::Corrected { moved: false, prefers: Some(-1.0) });
    }
}

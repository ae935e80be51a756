//! Expert rules that speak as advice in the greedy choice (`injection.placement = "advised"`,
//! docs/design.md §5.8).

use super::TaughtExpert;
use serde::{Deserialize, Serialize};

/// How the taught experts of a rule base take part in its greedy choice: near an expert's
/// state its action counts as if its value were larger by up to `bonus`. The bonus is
/// largest at the expert's state and falls linearly to 0 at `widths` away (the largest
/// distance over the state dimensions, each in its width); where several experts speak for
/// one action, the strongest counts.
///
/// # Examples
/// ```
/// use hfriq::rules::{ExpertAdvice, RuleId, TaughtExpert};
/// let advice = ExpertAdvice { bonus: 10.0, widths: vec![1.0] };
/// let experts =
///     [TaughtExpert { id: RuleId(7), antecedent: vec![0.0, 1.0], q: 0.0, start: Vec::new(), tried: Vec::new() }];
/// let mut bonus = [0.0; 2];
/// advice.bonuses(&experts, &[0.25], &[-1.0, 1.0], &mut bonus);
/// assert_eq!(bonus, [0.0, 7.5]);
/// advice.bonuses(&experts, &[1.5], &[-1.0, 1.0], &mut bonus);
/// assert_eq!(bonus, [0.0, 0.0], "farther than its width the expert says nothing");
/// ```
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ExpertAdvice {
    /// The advantage, in Q units, of an expert's action at its state (fades during learning).
    pub bonus: f64,
    /// Per state dimension, how far an expert speaks (one grid step).
    pub widths: Vec<f64>,
}

impl ExpertAdvice {
    /// The bonus of each action of `actions` at `state` from `experts` into `out` (of the
    /// actions' length).
    pub fn bonuses(&self, experts: &[TaughtExpert], state: &[f64], actions: &[f64], out: &mut [f64]) {
        self.speak(experts, state, actions, out, |_| {});
    }

    /// As [`ExpertAdvice::bonuses`], and the indices into `experts` of those in whose own cell
    /// `state` lies (within half their reach) into `cell` (cleared first).
    pub fn bonuses_and_cell(
        &self,
        experts: &[TaughtExpert],
        state: &[f64],
        actions: &[f64],
        out: &mut [f64],
        cell: &mut Vec<usize>,
    ) {
        cell.clear();
        self.speak(experts, state, actions, out, |i| cell.push(i));
    }

    fn speak(
        &self,
        experts: &[TaughtExpert],
        state: &[f64],
        actions: &[f64],
        out: &mut [f64],
        mut in_cell: impl FnMut(usize),
    ) {
        out.fill(0.0);
        if self.bonus <= 0.0 {
            return;
        }
        for (i, expert) in experts.iter().enumerate() {
            let (at, action) = expert.antecedent.split_at(state.len());
            let distance =
                state.iter().zip(at).zip(&self.widths).map(|((s, e), w)| (s - e).abs() / w).fold(0.0, f64::max);
            if distance >= 1.0 {
                continue;
            }
            if distance <= 0.5 {
                in_cell(i);
            }
            if let Some(j) = actions.iter().position(|a| *a == action[0]) {
                out[j] = out[j].max(self.bonus * (1.0 - distance));
            }
        }
    }

    /// Whether the advice fits a base of `states` state dimensions: one finite positive
    /// width each and a finite non-negative bonus; otherwise what is wrong.
    pub fn problem(&self, states: usize) -> Option<String> {
        if !(self.bonus.is_finite() && self.bonus >= 0.0) {
            return Some(format!("bonus {} must be a non-negative number", self.bonus));
        }
        if self.widths.len() != states {
            return Some(format!("{} widths for {states} state dimensions", self.widths.len()));
        }
        self.widths.iter().find(|w| !(w.is_finite() && **w > 0.0)).map(|w| format!("width {w} must be positive"))
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use crate::rules::{Dimension, RuleBase, RuleId};

    fn expert(state: f64, action: f64) -> TaughtExpert {
        TaughtExpert {
            id: RuleId(0),
            antecedent: vec![state, 0.0, action],
            q: 0.0,
            start: Vec::new(),
            tried: Vec::new(),
        }
    }

    #[test]
    fn the_strongest_expert_of_an_action_counts_and_every_dimension_bounds_it() {
        let advice = ExpertAdvice { bonus: 8.0, widths: vec![1.0, 0.5] };
        let experts = [expert(0.0, 1.0), expert(0.5, 1.0), expert(0.2, -1.0)];
        let mut out = [0.0; 3];
        advice.bonuses(&experts, &[0.5, 0.0], &[-1.0, 0.0, 1.0], &mut out);
        assert_eq!(out, [8.0 * (1.0 - 0.3), 0.0, 8.0]);
        // The second dimension's width is 0.5: 0.25 away is half of it.
        advice.bonuses(&experts, &[0.5, 0.25], &[-1.0, 0.0, 1.0], &mut out);
        assert_eq!(out, [8.0 * 0.5, 0.0, 8.0 * 0.5]);
        advice.bonuses(&experts, &[0.5, 0.5], &[-1.0, 0.0, 1.0], &mut out);
        assert_eq!(out, [0.0; 3]);
    }

    #[test]
    fn an_expert_whose_cell_holds_the_state_is_named_and_its_tries_counted() {
        let advice = ExpertAdvice { bonus: 8.0, widths: vec![1.0, 0.5] };
        let experts = [expert(0.0, 1.0), expert(0.5, 1.0), expert(0.2, -1.0)];
        let (mut out, mut cell) = ([0.0; 3], vec![7]);
        advice.bonuses_and_cell(&experts, &[0.5, 0.0], &[-1.0, 0.0, 1.0], &mut out, &mut cell);
        // 0.5 from the first expert: within its reach, on its cell's edge; 0.3 from the third.
        assert_eq!((out, cell.clone()), ([8.0 * (1.0 - 0.3), 0.0, 8.0], vec![0, 1, 2]));
        advice.bonuses_and_cell(&experts, &[0.9, 0.0], &[-1.0, 0.0, 1.0], &mut out, &mut cell);
        assert_eq!(cell, vec![1], "0.9 and 0.7 away the first and third still speak, but not in their cells");
        let dims = vec![Dimension::new("x", 0.0, 1.0), Dimension::new("y", 0.0, 1.0), Dimension::new("a", -1.0, 1.0)];
        let mut base = RuleBase::new(dims).unwrap();
        base.set_taught(experts.to_vec());
        for action in [1.0, -1.0, 1.0] {
            base.count_tried(1, action);
        }
        assert_eq!(base.taught()[1].tried, vec![(1.0, 2), (-1.0, 1)]);
        assert!(base.taught()[0].tried.is_empty());
    }

    #[test]
    fn a_faded_bonus_advises_nothing_and_bad_advice_is_named() {
        let experts = [expert(0.0, 1.0)];
        let mut out = [1.0; 2];
        ExpertAdvice { bonus: 0.0, widths: vec![1.0, 1.0] }.bonuses(&experts, &[0.0, 0.0], &[-1.0, 1.0], &mut out);
        assert_eq!(out, [0.0; 2]);
        assert_eq!(ExpertAdvice { bonus: 1.0, widths: vec![1.0, 1.0] }.problem(2), None);
        assert!(ExpertAdvice { bonus: f64::NAN, widths: vec![1.0, 1.0] }.problem(2).unwrap().contains("bonus"));
        assert!(ExpertAdvice { bonus: 1.0, widths: vec![1.0] }.problem(2).unwrap().contains("1 widths"));
        assert!(ExpertAdvice { bonus: 1.0, widths: vec![1.0, 0.0] }.problem(2).unwrap().contains("width 0"));
    }
}

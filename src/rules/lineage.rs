use super::{Rule, RuleId};
use serde::{Deserialize, Serialize};

/// One merge of two close rules (paper 3.2): `absorbed` went into `survivor`, at a step of
/// learning. The absorbed rule is kept whole, so the validation report can say where an
/// injected expert rule went and what it looked like.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MergeRecord {
    /// Episode of the merge (1-based).
    pub episode: usize,
    /// Step within the episode (1-based).
    pub step: usize,
    /// The rule that stayed.
    pub survivor: RuleId,
    /// The rule that went, as it was just before the merge.
    pub absorbed: Rule,
}

/// An expert rule taught to the rules already there (`injection.placement = "taught"`) or
/// advising the greedy choice (`"advised"`) instead of added as one: its id (drawn from the
/// base's ids, so no rule ever has it), its state and action, the value it was taught with or
/// found, the values of every action at its state and, while it advises, the actions learning
/// took in its cell, for the validation report.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TaughtExpert {
    /// Its id.
    pub id: RuleId,
    /// The expert's state, then its action.
    pub antecedent: Vec<f64>,
    /// The value `Q(s, A)` was taught.
    pub q: f64,
    /// `Q(s, a)` at its state for every action, as (action, value), once it was taught or
    /// advised: what the validation report needs to tell a value learned there from one never
    /// touched (an optimistic start). Empty when not recorded.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub start: Vec<(f64, f64)>,
    /// While it advised: how many learning steps took each action in its own cell (within
    /// half the advice's reach of its state), as (action, steps). What tells an action the
    /// values prefer there from one never tried. Empty when not counted.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub tried: Vec<(f64, u64)>,
}

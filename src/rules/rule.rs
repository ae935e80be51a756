use serde::{Deserialize, Serialize};
use std::fmt;

/// A rule's identity: unique within a rule base and never reused, so a tuned or merged rule
/// can be traced back to the rule it was injected as.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(transparent)]
pub struct RuleId(pub u64);

impl fmt::Display for RuleId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "R#{}", self.0)
    }
}

/// Where a rule came from (paper 3.2.1): the corners of eq. 3, an expert (eq. 2), or learning.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum RuleKind {
    /// A corner rule of the state-action space (eq. 3).
    Corner,
    /// An injected expert rule (eq. 2 turned into a Q rule).
    Expert,
    /// A rule the learner inserted.
    Learned,
}

impl fmt::Display for RuleKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            RuleKind::Corner => "corner",
            RuleKind::Expert => "expert",
            RuleKind::Learned => "learned",
        })
    }
}

/// One rule of eq. 1: "if s is S and a is A then Q = q", owned (the rule base stores columns).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Rule {
    /// Unique id.
    pub id: RuleId,
    /// Origin.
    pub kind: RuleKind,
    /// The antecedent point: the state coordinates, then the action.
    pub antecedent: Vec<f64>,
    /// The consequent (Q value).
    pub q: f64,
    /// For an expert rule, the antecedent it was injected with (state and action), kept so its
    /// tuned form can be compared with it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub injected: Option<Vec<f64>>,
    /// For an expert rule, the consequent it was injected with: while `q` is still this, no
    /// update has reached the rule, and what it says is the expert's word alone.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub injected_q: Option<f64>,
    /// For a rule that speaks only near its own state (an injected expert rule and its
    /// alternatives, docs/design.md §5.4): how far, per state dimension, from its state a point
    /// may lie and still take the rule into its interpolation. `None`: everywhere.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub reach: Option<Vec<f64>>,
}

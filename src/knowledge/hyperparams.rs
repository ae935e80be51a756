use serde::{Deserialize, Serialize};

/// Gradient tuning of rule antecedents and consequents near the observation (paper 3.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TuningParams {
    /// Step size `eta` of `x += 2 eta TD dQ/dx` (paper: 0.01).
    pub eta: f64,
    /// Only rules whose normalised weight at the observation exceeds this are tuned.
    pub weight_threshold: f64,
    /// Largest move of an antecedent coordinate in one step, as a fraction of its dimension's
    /// length. Q values are in the hundreds, so a raw gradient step can cross a whole universe;
    /// this bounds it (hfriq's choice: 1/40, the paper's insertion distance).
    pub max_step: f64,
    /// How the tuned rules' consequents change: by the gradient step (eq. 16 as written) or by
    /// the learner's consequent update (eq. 4 or the reference's), which learns at the TD rate
    /// `alpha` rather than `2 eta`.
    pub consequents: TunedConsequents,
}

/// The consequent half of a tuning step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TunedConsequents {
    /// `q += 2 eta TD dQ/dq` (paper eq. 16).
    Gradient,
    /// The learner's consequent update; the gradient step moves the antecedents only.
    Update,
}

impl Default for TuningParams {
    fn default() -> Self {
        Self { eta: 0.01, weight_threshold: 0.05, max_step: 1.0 / 40.0, consequents: TunedConsequents::Update }
    }
}

/// Merging of close rules during learning (paper 3.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MergingParams {
    /// `dR` per antecedent dimension: two rules are close in dimension `k` when they differ by
    /// less than `length_k / rates[k]` (paper: 15).
    pub rates: Vec<f64>,
    /// `dR_q`: close in q when they differ by less than `(max q - min q) / q_rate` (paper: 100).
    pub q_rate: f64,
}

impl MergingParams {
    /// The paper's rates for `dims` antecedent dimensions.
    pub fn paper(dims: usize) -> Self {
        Self { rates: vec![15.0; dims], q_rate: 100.0 }
    }
}

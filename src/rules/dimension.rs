use serde::{Deserialize, Serialize};

/// A named point of a dimension with a linguistic term, such as `LEFT3` for position −1.09.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Term {
    /// The linguistic term.
    pub name: String,
    /// The point it stands for.
    pub value: f64,
}

/// An antecedent dimension as a rule base describes it: its name, its range and its terms.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Dimension {
    /// Name used in tables and expert-rule files (`position`, `velocity`, `force`).
    pub name: String,
    /// Lower bound of the values a rule may take.
    pub lo: f64,
    /// Upper bound of the values a rule may take.
    pub hi: f64,
    /// Linguistic terms, in increasing order of value (may be empty).
    #[serde(default)]
    pub terms: Vec<Term>,
}

impl Dimension {
    /// A dimension without terms.
    pub fn new(name: impl Into<String>, lo: f64, hi: f64) -> Self {
        Self { name: name.into(), lo, hi, terms: Vec::new() }
    }

    /// Attach terms, one per value, in order.
    pub fn with_terms(mut self, names: &[&str], values: &[f64]) -> Self {
        self.terms = names.iter().zip(values).map(|(n, &v)| Term { name: (*n).to_string(), value: v }).collect();
        self
    }

    /// The term of `x`: exact when `x` is a term's value, otherwise the nearest with `exact`
    /// false. `None` when the dimension has no terms.
    pub fn term_of(&self, x: f64) -> Option<(&Term, bool)> {
        let nearest = self.terms.iter().min_by(|a, b| (a.value - x).abs().total_cmp(&(b.value - x).abs()))?;
        Some((nearest, nearest.value == x))
    }

    /// The term named `name` (case-insensitive).
    pub fn term_named(&self, name: &str) -> Option<&Term> {
        self.terms.iter().find(|t| t.name.eq_ignore_ascii_case(name))
    }

    /// The width of the range, `hi - lo`.
    pub fn length(&self) -> f64 {
        self.hi - self.lo
    }
}

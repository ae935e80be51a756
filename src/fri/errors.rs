use thiserror::Error;

/// Errors of the interpolation layer.
#[derive(Debug, Error, Clone, PartialEq)]
#[allow(missing_docs)] // the variant docs name the fields
pub enum FriError {
    /// A scaling function needs at least one point, sorted by strictly increasing `x`.
    #[error("scaling function: {0}")]
    InvalidScaling(String),
    /// A universe must have finite bounds with `lo < hi` (and a positive grid step in sampled mode).
    #[error("universe of dimension {dimension}: {reason}")]
    InvalidUniverse { dimension: usize, reason: String },
    /// The observation lies outside the universe of a dimension.
    #[error("dimension {dimension}: value {value} lies outside the universe [{lo}, {hi}]")]
    OutsideUniverse { dimension: usize, value: f64, lo: f64, hi: f64 },
    /// A value that must be finite was NaN or infinite.
    #[error("dimension {dimension}: value {value} is not finite")]
    NotFinite { dimension: usize, value: f64 },
    /// A derivative of the conclusion with respect to a rule was NaN or infinite.
    #[error("the gradient with respect to rule #{index} (0-based) is {value}")]
    NotFiniteGradient { index: usize, value: f64 },
    /// Interpolation over an empty rule base has no conclusion.
    #[error("the rule base is empty: no conclusion can be drawn")]
    EmptyRuleBase,
    /// The number of coordinates does not match the number of dimensions.
    #[error("expected {expected} coordinates, got {found}")]
    DimensionMismatch { expected: usize, found: usize },
}

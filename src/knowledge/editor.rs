use crate::fri::{FriError, Gradient};
use crate::rules::{MergeRecord, Rule, RuleBase, RuleKind};

/// What the knowledge-base optimisation needs of a Q-function: read its rules, evaluate it and
/// its gradient at a point, and edit rules (move, set q, retype, remove) with the merge log.
///
/// Tuning and merging are written against this narrow interface, so they know nothing of the
/// learner; `learn::QFunction` implements it and keeps its interpolation data in step with
/// every edit.
pub trait RuleEditor {
    /// The rules as they are.
    fn base(&self) -> &RuleBase;

    /// `Q(point)`.
    ///
    /// # Errors
    /// The point outside a universe, or an empty rule base.
    fn value(&mut self, point: &[f64]) -> Result<f64, FriError>;

    /// `Q(point)` and its derivatives with respect to every rule's consequent and antecedent.
    ///
    /// # Errors
    /// As [`RuleEditor::value`].
    fn gradient(&mut self, point: &[f64]) -> Result<Gradient, FriError>;

    /// Move coordinate `k` of rule `index` to `x` (clamped into its range).
    ///
    /// # Errors
    /// The clamped value outside the interpolator's universe.
    ///
    /// # Panics
    /// When `index` or `k` is out of bounds.
    fn set_coordinate(&mut self, index: usize, k: usize, x: f64) -> Result<(), FriError>;

    /// Set the consequent of rule `index`.
    ///
    /// # Panics
    /// When `index` is out of bounds.
    fn set_q(&mut self, index: usize, q: f64);

    /// Change the kind of rule `index`.
    ///
    /// # Panics
    /// When `index` is out of bounds.
    fn set_kind(&mut self, index: usize, kind: RuleKind);

    /// Remove rule `index` and return it (the indices above it shift down by one).
    ///
    /// # Panics
    /// When `index` is out of bounds.
    fn remove(&mut self, index: usize) -> Rule;

    /// Append `record` to the rule base's merge log.
    fn record_merge(&mut self, record: MergeRecord);
}

use crate::fri::{Five, FriError, Gradient};
use crate::rules::{Rule, RuleBase, RuleError, RuleId, RuleKind};

/// The Q-function: a rule base, its FIVE interpolator and the rules' coordinates in the vague
/// environment, kept in step, plus scratch buffers so queries do not allocate.
///
/// # Examples
/// ```
/// use hfriq::learn::{preset, QFunction};
/// use hfriq::env::{Environment, MountainCar};
/// let env = MountainCar::new();
/// let config = preset("friq-reference", env.spec()).unwrap().check(2, &env.spec().actions).unwrap();
/// let mut q = QFunction::new(config.corner_rule_base(), config.five().clone()).unwrap();
/// // All corner rules have q = 0, so every action ties and the first one wins.
/// assert_eq!(q.best_action(&[-0.5, 0.0], &[-1.0, 0.0, 1.0]).unwrap(), (0, 0.0));
/// ```
#[derive(Debug, Clone)]
pub struct QFunction {
    base: RuleBase,
    five: Five,
    scaled: Vec<Vec<f64>>,
    point: Vec<f64>,
    d2: Vec<f64>,
    state_d2: Vec<f64>,
    weights: Vec<f64>,
}

impl QFunction {
    /// # Errors
    /// [`FriError`] when a rule lies outside the interpolator's universes or the dimension
    /// counts differ.
    pub fn new(base: RuleBase, five: Five) -> Result<Self, FriError> {
        let scaled = five.scale_columns(base.columns())?;
        let n = five.dims().len();
        Ok(Self { base, five, scaled, point: vec![0.0; n], d2: Vec::new(), state_d2: Vec::new(), weights: Vec::new() })
    }

    /// The rule base.
    pub fn base(&self) -> &RuleBase {
        &self.base
    }

    /// Give up the rule base.
    pub fn into_base(self) -> RuleBase {
        self.base
    }

    /// The interpolator.
    pub fn five(&self) -> &Five {
        &self.five
    }

    /// Rules' coordinates in the vague environment, one column per dimension.
    pub fn scaled_columns(&self) -> &[Vec<f64>] {
        &self.scaled
    }

    /// `Q(point)`.
    ///
    /// # Errors
    /// The point outside a universe, or an empty rule base.
    pub fn value(&mut self, point: &[f64]) -> Result<f64, FriError> {
        self.five.scale_point(point, &mut self.point)?;
        self.five.squared_distances(&self.point, &self.scaled, &mut self.d2);
        Ok(self.five.conclude(&self.d2, self.base.consequents())?.value)
    }

    /// `Q(point)`, leaving the normalised weights in [`QFunction::weights`].
    ///
    /// # Errors
    /// As [`QFunction::value`].
    pub fn value_and_weights(&mut self, point: &[f64]) -> Result<f64, FriError> {
        self.five.scale_point(point, &mut self.point)?;
        self.five.squared_distances(&self.point, &self.scaled, &mut self.d2);
        self.weights.resize(self.d2.len(), 0.0);
        Ok(self.five.normalised_weights(&self.d2, self.base.consequents(), &mut self.weights)?.value)
    }

    /// `Q(point)` and its derivatives with respect to every rule's consequent and antecedent
    /// coordinates (see [`Five::gradient`]).
    ///
    /// # Errors
    /// As [`QFunction::value`].
    pub fn gradient(&mut self, point: &[f64]) -> Result<Gradient, FriError> {
        self.five.gradient(point, self.base.columns(), self.base.consequents())
    }

    /// The normalised weights of the last [`QFunction::value_and_weights`].
    pub fn weights(&self) -> &[f64] {
        &self.weights
    }

    /// The greedy action for `state`: its index into `actions` and its Q value; ties go to the
    /// first action. The state part of every rule's distance is computed once and shared by
    /// all actions.
    ///
    /// # Errors
    /// As [`QFunction::value`]; also when there are no actions.
    pub fn best_action(&mut self, state: &[f64], actions: &[f64]) -> Result<(usize, f64), FriError> {
        let n = self.point.len();
        if state.len() + 1 != n {
            return Err(FriError::DimensionMismatch { expected: n - 1, found: state.len() });
        }
        let dims = self.five.dims();
        for (k, &x) in state.iter().enumerate() {
            self.point[k] = dims[k].scaled(x)?;
        }
        let m = self.base.len();
        self.state_d2.clear();
        self.state_d2.resize(m, 0.0);
        for (&o, column) in self.point[..n - 1].iter().zip(&self.scaled) {
            for (acc, &c) in self.state_d2.iter_mut().zip(column) {
                let diff = o - c;
                *acc += diff * diff;
            }
        }
        let action_column = &self.scaled[n - 1];
        let mut best: Option<(usize, f64)> = None;
        for (j, &a) in actions.iter().enumerate() {
            let sa = dims[n - 1].scaled(a)?;
            self.d2.clear();
            self.d2.extend(self.state_d2.iter().zip(action_column).map(|(&s, &c)| {
                let diff = sa - c;
                s + diff * diff
            }));
            let value = self.five.conclude(&self.d2, self.base.consequents())?.value;
            if best.is_none_or(|(_, b)| value > b) {
                best = Some((j, value));
            }
        }
        best.ok_or(FriError::DimensionMismatch { expected: 1, found: 0 })
    }

    /// Append a rule.
    ///
    /// # Errors
    /// [`RuleError::Invalid`] for a point outside the rule ranges, or a universe error.
    pub fn push(
        &mut self,
        kind: RuleKind,
        point: &[f64],
        q: f64,
        injected: Option<Vec<f64>>,
    ) -> Result<RuleId, RuleError> {
        let mut scaled = vec![0.0; point.len()];
        self.five.scale_point(point, &mut scaled).map_err(|e| RuleError::invalid("antecedent", e.to_string()))?;
        let id = self.base.push(kind, point, q, injected)?;
        for (column, s) in self.scaled.iter_mut().zip(scaled) {
            column.push(s);
        }
        Ok(id)
    }

    /// Set the consequent of rule `index`.
    pub fn set_q(&mut self, index: usize, q: f64) {
        self.base.set_q(index, q);
    }

    /// Set coordinate `k` of rule `index` (clamped into its range).
    ///
    /// # Errors
    /// The clamped value outside the universe (cannot happen for a checked configuration).
    pub fn set_coordinate(&mut self, index: usize, k: usize, x: f64) -> Result<(), FriError> {
        self.base.set_coordinate(index, k, x);
        self.scaled[k][index] = self.five.dims()[k].scaled(self.base.coordinate(index, k))?;
        Ok(())
    }

    /// Change the kind of rule `index`.
    pub fn set_kind(&mut self, index: usize, kind: RuleKind) {
        self.base.set_kind(index, kind);
    }

    /// Set the injected antecedent of rule `index`.
    pub fn set_injected(&mut self, index: usize, injected: Option<Vec<f64>>) {
        self.base.set_injected(index, injected);
    }

    /// Record a merge in the rule base's log.
    pub fn record_merge(&mut self, record: crate::rules::MergeRecord) {
        self.base.record_merge(record);
    }

    /// Remove rule `index`.
    pub fn remove(&mut self, index: usize) -> Rule {
        for column in &mut self.scaled {
            column.remove(index);
        }
        self.base.remove(index)
    }
}

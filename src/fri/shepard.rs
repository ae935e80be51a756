use super::kernels::{
    add_squared_offsets, inverse_cube, inverse_cubes, inverse_powers, lane_dot, lane_sum, powi_inline, squared_offsets,
    weighted_lane_sums,
};
use super::{FriError, VagueDimension, VagueMode};

/// The FIVE interpolator: one [`VagueDimension`] per antecedent dimension and the Shepard
/// exponent `lambda` (eq. 7).
///
/// Rule points are handed in as columns (`columns[k][i]` is coordinate `k` of rule `i`), so a
/// conclusion over all rules is a loop over contiguous memory.
///
/// # Examples
/// ```
/// use hfriq::fri::{Five, ScalingFunction, VagueDimension, VagueMode};
/// let unit = ScalingFunction::constant(1.0).unwrap();
/// let dim = |k| VagueDimension::new(k, 0.0, 1.0, unit.clone(), VagueMode::Exact).unwrap();
/// let five = Five::new(vec![dim(0), dim(1)], 2.0).unwrap();
/// // Two rules, at (0, 0) with q = 0 and at (1, 1) with q = 10.
/// let columns = [vec![0.0, 1.0], vec![0.0, 1.0]];
/// let q = [0.0, 10.0];
/// let mid = five.conclusion(&[0.5, 0.5], &columns, &q).unwrap();
/// assert!((mid - 5.0).abs() < 1e-12);
/// assert_eq!(five.conclusion(&[1.0, 1.0], &columns, &q).unwrap(), 10.0);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Five {
    dims: Vec<VagueDimension>,
    lambda: f64,
    /// `floor(lambda / 2)` when lambda is a whole number up to 64.
    integer_half_lambda: Option<u32>,
    lambda_is_odd: bool,
}

/// The conclusion at an observation and its derivatives with respect to every rule's
/// consequent and antecedent coordinates (exact mode).
#[derive(Debug, Clone, PartialEq)]
pub struct Gradient {
    /// The interpolated value.
    pub value: f64,
    /// `dQ/dq_i`: the normalised weight of rule `i`.
    pub d_consequent: Vec<f64>,
    /// `dQ/dx_ki`, one column per dimension.
    pub d_antecedent: Vec<Vec<f64>>,
}

/// Result of a conclusion that also reports how it was drawn.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conclusion {
    /// The interpolated value.
    pub value: f64,
    /// How many rules coincide with the observation (their mean is then the conclusion).
    pub exact_matches: usize,
}

impl Five {
    /// # Errors
    /// [`FriError::InvalidUniverse`] when there are no dimensions or `lambda` is not positive
    /// and finite.
    pub fn new(dims: Vec<VagueDimension>, lambda: f64) -> Result<Self, FriError> {
        if dims.is_empty() {
            return Err(FriError::InvalidUniverse { dimension: 0, reason: "no dimensions".into() });
        }
        if !lambda.is_finite() || lambda <= 0.0 {
            return Err(FriError::InvalidUniverse {
                dimension: 0,
                reason: format!("Shepard exponent {lambda} must be positive and finite"),
            });
        }
        let whole = lambda.fract() == 0.0 && lambda <= 64.0;
        let integer_half_lambda = whole.then(|| (lambda / 2.0).floor() as u32);
        let lambda_is_odd = whole && (lambda as i64) % 2 == 1;
        Ok(Self { dims, lambda, integer_half_lambda, lambda_is_odd })
    }

    /// The dimensions.
    pub fn dims(&self) -> &[VagueDimension] {
        &self.dims
    }

    /// The Shepard exponent.
    pub fn lambda(&self) -> f64 {
        self.lambda
    }

    /// Whether every dimension is evaluated exactly (so gradients are meaningful).
    pub fn is_exact(&self) -> bool {
        self.dims.iter().all(|d| matches!(d.mode(), VagueMode::Exact))
    }

    /// Map a point to the vague environment, coordinate by coordinate.
    ///
    /// # Errors
    /// [`FriError::DimensionMismatch`], or the coordinate's error from [`VagueDimension::scaled`].
    pub fn scale_point(&self, point: &[f64], out: &mut [f64]) -> Result<(), FriError> {
        if point.len() != self.dims.len() || out.len() != self.dims.len() {
            return Err(FriError::DimensionMismatch { expected: self.dims.len(), found: point.len() });
        }
        for ((dim, &x), o) in self.dims.iter().zip(point).zip(out.iter_mut()) {
            *o = dim.scaled(x)?;
        }
        Ok(())
    }

    /// The Shepard conclusion (eq. 7) from squared scaled distances `d2` and consequents `q`.
    ///
    /// # Errors
    /// [`FriError::EmptyRuleBase`] when there are no rules.
    pub(crate) fn conclude(&self, d2: &[f64], q: &[f64]) -> Result<Conclusion, FriError> {
        if d2.is_empty() {
            return Err(FriError::EmptyRuleBase);
        }
        let (sw, swq) = weighted_lane_sums(d2, q, |d| self.raw_weight(d));
        // A rule at the observation has an infinite weight, so finite sums mean there is none.
        if let Some(value) = Self::plain_value(sw, swq) {
            return Ok(Conclusion { value, exact_matches: 0 });
        }
        Ok(self.exact_or_relative(d2, q))
    }

    /// `swq / sw` from the sums of the raw weights and of weights times consequents, when both
    /// are finite and there is weight at all; `None` sends the caller to the careful path.
    #[inline]
    pub(crate) fn plain_value(sw: f64, swq: f64) -> Option<f64> {
        (sw.is_finite() && sw > 0.0 && swq.is_finite()).then(|| swq / sw)
    }

    /// The sums of `raw` and of `raw * q`, in the lanes of [`lane_sum`].
    #[inline]
    pub(crate) fn weighted_sums(raw: &[f64], q: &[f64]) -> (f64, f64) {
        (lane_sum(raw), lane_dot(raw, q))
    }

    /// The raw Shepard weights `1 / delta_i^lambda` of squared distances `d2`, into `out`
    /// (for lambda = 3 by [`inverse_cubes`], off the divider). A zero distance gives an
    /// infinite weight, which the conclusion notices.
    pub(crate) fn raw_weights(&self, d2: &[f64], out: &mut [f64]) {
        if self.lambda == 3.0 {
            inverse_cubes(d2, out);
        } else if let Some(half) = self.integer_half_lambda {
            inverse_powers(d2, out, half, self.lambda_is_odd);
        } else {
            for (o, &d) in out.iter_mut().zip(d2) {
                *o = self.raw_weight(d);
            }
        }
    }

    /// The conclusion from squared distances `d2` and their raw weights as
    /// [`Five::raw_weights`] made them: the same value as [`Five::conclude`], without computing
    /// the weights again.
    ///
    /// # Errors
    /// [`FriError::EmptyRuleBase`] when there are no rules.
    #[inline]
    pub(crate) fn conclude_weighted(&self, d2: &[f64], raw: &[f64], q: &[f64]) -> Result<Conclusion, FriError> {
        if d2.is_empty() {
            return Err(FriError::EmptyRuleBase);
        }
        let (sw, swq) = Self::weighted_sums(raw, q);
        if let Some(value) = Self::plain_value(sw, swq) {
            return Ok(Conclusion { value, exact_matches: 0 });
        }
        Ok(self.exact_or_relative(d2, q))
    }

    /// The conclusion when the plain weights fail: the mean of the rules at the observation,
    /// or else weights relative to the nearest rule (never overflowing).
    #[cold]
    fn exact_or_relative(&self, d2: &[f64], q: &[f64]) -> Conclusion {
        if let Some(exact) = Self::exact_match(d2, q) {
            return exact;
        }
        let d2_min = d2.iter().copied().fold(f64::INFINITY, f64::min);
        let (mut sw, mut swq) = (0.0, 0.0);
        for (&d, &qi) in d2.iter().zip(q) {
            let w = self.relative_weight(d, d2_min);
            sw += w;
            swq += w * qi;
        }
        Conclusion { value: swq / sw, exact_matches: 0 }
    }

    /// The mean consequent of the rules at distance zero, if there are any (eq. 7, first case).
    #[inline]
    pub(crate) fn exact_match(d2: &[f64], q: &[f64]) -> Option<Conclusion> {
        // A cheap scan first: in sampled mode most queries have no coinciding rule or one.
        if !d2.contains(&0.0) {
            return None;
        }
        let (count, sum) =
            d2.iter().zip(q).filter(|(d, _)| **d == 0.0).fold((0usize, 0.0), |(c, s), (_, &qi)| (c + 1, s + qi));
        Some(Conclusion { value: sum / count as f64, exact_matches: count })
    }

    /// Turn the raw weights `raw` of squared distances `d2` into normalised weights in place,
    /// and return the conclusion: the same as [`Five::normalised_weights`].
    ///
    /// # Errors
    /// [`FriError::EmptyRuleBase`] when there are no rules.
    #[inline]
    pub(crate) fn normalise_weighted(&self, d2: &[f64], raw: &mut [f64], q: &[f64]) -> Result<Conclusion, FriError> {
        if d2.is_empty() {
            return Err(FriError::EmptyRuleBase);
        }
        let (sw, swq) = Self::weighted_sums(raw, q);
        if let Some(value) = Self::plain_value(sw, swq) {
            // One division, then products: the learner's cached weights are made the same way.
            let inverse = 1.0 / sw;
            for w in raw.iter_mut() {
                *w *= inverse;
            }
            return Ok(Conclusion { value, exact_matches: 0 });
        }
        let conclusion = self.exact_or_relative(d2, q);
        self.fallback_weights(d2, conclusion, raw);
        Ok(conclusion)
    }

    /// Normalised weights `w_i / sum(w)` into `out`; on an exact match the coinciding rules
    /// share the weight equally. Returns the conclusion as [`Five::conclude`] would.
    ///
    /// # Errors
    /// [`FriError::EmptyRuleBase`] when there are no rules.
    pub(crate) fn normalised_weights(&self, d2: &[f64], q: &[f64], out: &mut [f64]) -> Result<Conclusion, FriError> {
        if d2.is_empty() {
            return Err(FriError::EmptyRuleBase);
        }
        self.raw_weights(d2, out);
        self.normalise_weighted(d2, out, q)
    }

    /// Normalised weights on the careful path: shares of the coinciding rules, or relative
    /// weights.
    #[cold]
    fn fallback_weights(&self, d2: &[f64], conclusion: Conclusion, out: &mut [f64]) {
        if conclusion.exact_matches > 0 {
            let share = 1.0 / conclusion.exact_matches as f64;
            for (o, &d) in out.iter_mut().zip(d2) {
                *o = if d == 0.0 { share } else { 0.0 };
            }
            return;
        }
        let d2_min = d2.iter().copied().fold(f64::INFINITY, f64::min);
        let mut sw = 0.0;
        for (o, &d) in out.iter_mut().zip(d2) {
            *o = self.relative_weight(d, d2_min);
            sw += *o;
        }
        for o in out.iter_mut() {
            *o /= sw;
        }
    }

    /// Squared scaled distance between a scaled observation and each rule of scaled columns.
    pub(crate) fn squared_distances(
        &self,
        scaled_observation: &[f64],
        scaled_columns: &[Vec<f64>],
        out: &mut Vec<f64>,
    ) {
        let m = scaled_columns.first().map_or(0, Vec::len);
        // Every element is written by the first dimension, so a buffer of the right length is
        // not cleared; the first dimension's squares are the bits of adding them to zero.
        out.resize(m, 0.0);
        let mut dims = scaled_observation.iter().zip(scaled_columns);
        match dims.next() {
            Some((&o, column)) => squared_offsets(column, o, out),
            None => out.fill(0.0),
        }
        for (&o, column) in dims {
            add_squared_offsets(out, column, o);
        }
    }

    /// The conclusion at a raw observation over rules given as raw columns (eq. 7): the
    /// public conclusion path; the Q-function reaches the same arithmetic through its cache.
    ///
    /// # Errors
    /// As [`Five::scale_point`] (the observation or a rule coordinate outside its universe),
    /// or [`FriError`] for an empty rule base.
    pub fn conclusion(&self, observation: &[f64], columns: &[Vec<f64>], q: &[f64]) -> Result<f64, FriError> {
        let scaled = self.scale_columns(columns)?;
        let mut o = vec![0.0; self.dims.len()];
        self.scale_point(observation, &mut o)?;
        let mut d2 = Vec::new();
        self.squared_distances(&o, &scaled, &mut d2);
        Ok(self.conclude(&d2, q)?.value)
    }

    /// Scale rule columns into the vague environment.
    ///
    /// # Errors
    /// A coordinate outside its universe or not finite.
    pub fn scale_columns(&self, columns: &[Vec<f64>]) -> Result<Vec<Vec<f64>>, FriError> {
        if columns.len() != self.dims.len() {
            return Err(FriError::DimensionMismatch { expected: self.dims.len(), found: columns.len() });
        }
        self.dims.iter().zip(columns).map(|(dim, column)| column.iter().map(|&x| dim.scaled(x)).collect()).collect()
    }

    /// The conclusion and its analytic derivatives with respect to each rule's consequent and
    /// antecedent coordinates, in the continuous vague environment (the exact integral of the
    /// scaling functions, whatever the mode: in sampled mode `V` is a step function whose
    /// derivative says nothing, and tuning needs the direction of its continuous envelope).
    ///
    /// With `D_i` the squared scaled distance and `ŵ_i` the normalised weight,
    /// `dQ/dq_i = ŵ_i` and `dQ/dx_ki = λ (q_i − Q) ŵ_i (V_k(o_k) − V_k(x_ki)) v_k(x_ki) / D_i`.
    /// A rule that coincides with the observation pins the conclusion: the antecedent
    /// derivatives are then zero.
    ///
    /// # Errors
    /// As [`Five::conclusion`].
    pub fn gradient(&self, observation: &[f64], columns: &[Vec<f64>], q: &[f64]) -> Result<Gradient, FriError> {
        if columns.len() != self.dims.len() || observation.len() != self.dims.len() {
            return Err(FriError::DimensionMismatch { expected: self.dims.len(), found: columns.len() });
        }
        let scaled = self
            .dims
            .iter()
            .zip(columns)
            .map(|(dim, column)| column.iter().map(|&x| dim.scaled_exact(x)).collect())
            .collect::<Result<Vec<Vec<f64>>, _>>()?;
        let o =
            self.dims.iter().zip(observation).map(|(dim, &x)| dim.scaled_exact(x)).collect::<Result<Vec<f64>, _>>()?;
        self.gradient_scaled(&o, &scaled, columns, q)
    }

    /// [`Five::gradient`] from an already scaled observation and scaled rule columns (and the
    /// raw columns, where the scaling functions are evaluated).
    ///
    /// # Errors
    /// [`FriError::EmptyRuleBase`] when there are no rules.
    pub(crate) fn gradient_scaled(
        &self,
        scaled_observation: &[f64],
        scaled_columns: &[Vec<f64>],
        columns: &[Vec<f64>],
        q: &[f64],
    ) -> Result<Gradient, FriError> {
        let mut d2 = Vec::new();
        self.squared_distances(scaled_observation, scaled_columns, &mut d2);
        let mut weights = vec![0.0; d2.len()];
        let conclusion = self.normalised_weights(&d2, q, &mut weights)?;
        let value = conclusion.value;
        let d_antecedent = self
            .dims
            .iter()
            .enumerate()
            .map(|(k, dim)| {
                (0..d2.len())
                    .map(|i| {
                        if conclusion.exact_matches > 0 {
                            return 0.0;
                        }
                        let slope = dim.scaling_at(columns[k][i]);
                        let offset = scaled_observation[k] - scaled_columns[k][i];
                        self.lambda * (q[i] - value) * weights[i] * offset * slope / d2[i]
                    })
                    .collect()
            })
            .collect();
        Ok(Gradient { value, d_consequent: weights, d_antecedent })
    }

    /// `1 / delta^lambda`, the same bits as [`Five::raw_weights`] gives.
    #[inline]
    fn raw_weight(&self, d2: f64) -> f64 {
        if self.lambda == 3.0 {
            inverse_cube(d2)
        } else if let Some(half) = self.integer_half_lambda {
            // An integer exponent: products of delta^2, and one square root if it is odd.
            let even = powi_inline(d2, half);
            1.0 / if self.lambda_is_odd { even * d2.sqrt() } else { even }
        } else {
            1.0 / d2.sqrt().powf(self.lambda)
        }
    }

    /// `(delta_min / delta)^lambda`: the weight relative to the nearest rule, never overflowing.
    #[inline]
    fn relative_weight(&self, d2: f64, d2_min: f64) -> f64 {
        (d2_min / d2).powf(self.lambda / 2.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fri::ScalingFunction;

    fn five(mode: VagueMode, lambda: f64) -> Five {
        let unit = ScalingFunction::constant(1.0).unwrap();
        let dims = (0..2).map(|k| VagueDimension::new(k, -1.0, 1.0, unit.clone(), mode.clone()).unwrap()).collect();
        Five::new(dims, lambda).unwrap()
    }

    #[test]
    fn empty_rule_base_is_an_error() {
        let f = five(VagueMode::Exact, 3.0);
        assert_eq!(f.conclude(&[], &[]), Err(FriError::EmptyRuleBase));
        assert_eq!(f.conclude_weighted(&[], &[], &[]), Err(FriError::EmptyRuleBase));
        assert_eq!(f.normalise_weighted(&[], &mut [], &[]), Err(FriError::EmptyRuleBase));
        assert_eq!(f.normalised_weights(&[], &[], &mut []), Err(FriError::EmptyRuleBase));
    }

    #[test]
    fn exact_match_takes_the_mean_of_coinciding_rules() {
        let f = five(VagueMode::Exact, 3.0);
        let c = f.conclude(&[0.0, 0.0, 1.0], &[2.0, 4.0, 100.0]).unwrap();
        assert_eq!(c, Conclusion { value: 3.0, exact_matches: 2 });
        let mut w = [0.0; 3];
        f.normalised_weights(&[0.0, 0.0, 1.0], &[2.0, 4.0, 100.0], &mut w).unwrap();
        assert_eq!(w, [0.5, 0.5, 0.0]);
    }

    #[test]
    fn huge_exponents_and_tiny_distances_stay_finite() {
        let f = five(VagueMode::Exact, 400.0);
        let c = f.conclude(&[1e-300, 4e-300, 1.0], &[1.0, 2.0, 3.0]).unwrap();
        assert!(c.value.is_finite());
        assert!((c.value - 1.0).abs() < 1e-12);
        let c = f.conclude(&[1e10, 4e10], &[1.0, 2.0]).unwrap();
        assert!((c.value - 1.0).abs() < 1e-12);
        let mut w = [0.0; 2];
        f.normalised_weights(&[1e10, 4e10], &[1.0, 2.0], &mut w).unwrap();
        assert!((w[0] + w[1] - 1.0).abs() < 1e-15);
    }
}

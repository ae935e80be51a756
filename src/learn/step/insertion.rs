use crate::fri::kernels::keep_within;
use crate::learn::{LearnError, ObservationGrid, QFunction};
use crate::rules::{RuleId, RuleKind};

/// The insertion test of a learning step: where a large TD update puts a new rule, if
/// anywhere. Built once from a validated configuration.
#[derive(Debug, Clone)]
pub enum InsertionTest {
    /// The reference's test: at the grid point nearest to (s, a) unless a rule is there.
    Grid(GridInsertion),
    /// The paper's test: at (s, a) unless a rule is close in every dimension.
    Distance(DistanceInsertion),
}

impl InsertionTest {
    /// The reference's grid test on `grid`, for antecedents of `dims` dimensions.
    pub fn grid(grid: ObservationGrid, dims: usize) -> Self {
        Self::Grid(GridInsertion { grid, grid_point: vec![0.0; dims] })
    }

    /// The paper's distance test: close means within `closeness[k]` in every dimension `k`.
    pub fn distance(closeness: Vec<f64>) -> Self {
        Self::Distance(DistanceInsertion { closeness, near: Vec::new() })
    }

    /// Insert a rule for the large update `dq` at `point` = (s, a), where `Q(s, a) = q_sa` was
    /// just evaluated; `None` when a rule is already there (or close).
    ///
    /// # Errors
    /// An interpolation error, or a rule that cannot be built.
    pub fn insert(
        &mut self,
        q: &mut QFunction,
        point: &[f64],
        q_sa: f64,
        dq: f64,
    ) -> Result<Option<RuleId>, LearnError> {
        match self {
            Self::Grid(grid) => grid.insert(q, point, dq),
            Self::Distance(distance) => distance.insert(q, point, q_sa, dq),
        }
    }
}

/// The reference's insertion test (SPEC §3): a new rule at the grid point nearest to (s, a)
/// (the observation grid for the states; the action as it is), with `q = Q(grid point) + dQ`,
/// unless a rule has exactly that antecedent.
#[derive(Debug, Clone)]
pub struct GridInsertion {
    grid: ObservationGrid,
    grid_point: Vec<f64>,
}

impl GridInsertion {
    fn insert(&mut self, q: &mut QFunction, point: &[f64], dq: f64) -> Result<Option<RuleId>, LearnError> {
        self.grid_point.copy_from_slice(point);
        self.grid.quantise(&mut self.grid_point);
        if q.find_rule_at(&self.grid_point).is_some() {
            return Ok(None);
        }
        let q_new = q.value(&self.grid_point)? + dq;
        Ok(Some(q.push(RuleKind::Learned, &self.grid_point, q_new, None)?))
    }
}

/// The paper's insertion test (SPEC §4): a new rule at (s, a) (clamped into the rule ranges)
/// with `q = Q(s, a) + dQ`, unless some rule lies within `length_k / dR_k` of it in every
/// dimension `k`.
#[derive(Debug, Clone)]
pub struct DistanceInsertion {
    closeness: Vec<f64>,
    /// Which rules are close to the point (scratch).
    near: Vec<bool>,
}

impl DistanceInsertion {
    fn insert(&mut self, q: &mut QFunction, point: &[f64], q_sa: f64, dq: f64) -> Result<Option<RuleId>, LearnError> {
        let base = q.base();
        // A box test column by column, which vectorises, rather than rule by rule.
        self.near.clear();
        self.near.resize(base.len(), true);
        for ((column, &x), &c) in base.columns().iter().zip(point).zip(&self.closeness) {
            keep_within(column, x, c, &mut self.near);
        }
        if self.near.iter().fold(false, |any, &n| any | n) {
            return Ok(None);
        }
        let clamped: Vec<f64> = point.iter().zip(base.dimensions()).map(|(&x, d)| x.clamp(d.lo, d.hi)).collect();
        let q_new = if clamped == point { q_sa } else { q.value(&clamped)? } + dq;
        Ok(Some(q.push(RuleKind::Learned, &clamped, q_new, None)?))
    }
}

use crate::fri::within_box;
use crate::learn::Evaluation;
use crate::rules::Dimension;
use crate::run::{LearnError, ObservationGrid};
use rustc_hash::FxHashSet;

/// The insertion test of a learning step: where a large TD update puts a new rule, if
/// anywhere. Built once from a validated configuration.
#[derive(Debug, Clone)]
pub enum InsertionTest {
    /// The reference's test: at the grid point nearest to (s, a) unless a rule is there.
    Grid(GridInsertion),
    /// The reference C port's test: at the nearest term values unless a rule is there.
    Terms(TermsInsertion),
    /// The paper's test: at (s, a) unless a rule is close in every dimension.
    Distance(DistanceInsertion),
    /// The paper's test on the grid: at the grid point nearest to (s, a) unless a rule is
    /// close to it in every dimension.
    NearGrid(NearGridInsertion),
}

impl InsertionTest {
    /// The reference's grid test on `grid`, for antecedents of `dims` dimensions.
    pub fn grid(grid: ObservationGrid, dims: usize) -> Self {
        Self::Grid(GridInsertion {
            grid,
            grid_point: vec![0.0; dims],
            known: FxHashSet::default(),
            known_version: None,
        })
    }

    /// The reference C port's test on the term values of `dimensions` (each with terms).
    pub fn terms(dimensions: &[Dimension]) -> Self {
        let values = dimensions.iter().map(|d| d.terms.iter().map(|t| t.value).collect()).collect();
        Self::Terms(TermsInsertion { values, point: vec![0.0; dimensions.len()] })
    }

    /// The paper's distance test: close means within `closeness[k]` in every dimension `k`.
    pub fn distance(closeness: Vec<f64>) -> Self {
        Self::Distance(DistanceInsertion { closeness, near: Vec::new() })
    }

    /// The paper's distance test at the nearest point of `grid`: close means within
    /// `closeness[k]` of the grid point in every dimension `k`.
    pub fn near_grid(grid: ObservationGrid, closeness: Vec<f64>) -> Self {
        let dims = closeness.len();
        Self::NearGrid(NearGridInsertion { grid, grid_point: vec![0.0; dims], closeness, near: Vec::new() })
    }

    /// The rule a large update `dq` at the evaluated point `point` = (s, a) would add;
    /// `None` when a rule is already there (or close).
    ///
    /// # Errors
    /// An interpolation error.
    pub fn propose(&mut self, at: &mut Evaluation<'_>, point: &[f64], dq: f64) -> Result<Option<NewRule>, LearnError> {
        match self {
            Self::Grid(grid) => grid.propose(at, point, dq),
            Self::Terms(terms) => terms.propose(at, point, dq),
            Self::Distance(distance) => distance.propose(at, point, dq),
            Self::NearGrid(near_grid) => near_grid.propose(at, point, dq),
        }
    }

    /// Where the rules near a large update that added no rule are tuned: the point the test
    /// judges, which is the grid point nearest to `point` for [`InsertionTest::NearGrid`] and
    /// `point` itself otherwise. Tuning at an observation off the grid would pull the grid's
    /// rules off it, and the grid's observations would go on tuning them.
    pub fn judged_point<'p>(&'p mut self, point: &'p [f64]) -> &'p [f64] {
        match self {
            Self::NearGrid(near_grid) => near_grid.snap(point),
            _ => point,
        }
    }
}

/// A learned rule an insertion test proposes.
#[derive(Debug, Clone, PartialEq)]
pub struct NewRule {
    /// Where it goes.
    pub antecedent: Vec<f64>,
    /// Its consequent: `Q` there plus the TD update.
    pub q: f64,
}

/// The reference's insertion test (docs/design.md §2.3): a new rule at the grid point nearest to (s, a)
/// (the observation grid for the states; the action as it is), with `q = Q(grid point) + dQ`,
/// unless a rule has exactly that antecedent.
#[derive(Debug, Clone)]
pub struct GridInsertion {
    grid: ObservationGrid,
    grid_point: Vec<f64>,
    /// The grid points found to have a rule (grid state index, action bits), for the rule-base
    /// version `known_version`: a dense grid has a rule at every one, and finding it again at
    /// each large update scanned the base.
    known: FxHashSet<(usize, u64)>,
    known_version: Option<u64>,
}

impl GridInsertion {
    fn propose(&mut self, at: &mut Evaluation<'_>, point: &[f64], dq: f64) -> Result<Option<NewRule>, LearnError> {
        self.grid_point.copy_from_slice(point);
        self.grid.quantise(&mut self.grid_point);
        let version = at.rules_version();
        if self.known_version != Some(version) {
            self.known.clear();
            self.known_version = Some(version);
        }
        let key = (self.grid.state_index(&self.grid_point), self.grid_point.last().map_or(0, |a| a.to_bits()));
        if self.known.contains(&key) {
            return Ok(None);
        }
        if at.find_rule_at(&self.grid_point).is_some() {
            self.known.insert(key);
            return Ok(None);
        }
        let q = at.value_elsewhere(&self.grid_point)? + dq;
        Ok(Some(NewRule { antecedent: self.grid_point.clone(), q }))
    }
}

/// The reference C port's insertion test: each coordinate of (s, a) snapped to the nearest
/// term value of its dimension, the upper one on a tie ([`snap_to_terms`]); a new rule there
/// with `q = Q(snapped point) + dQ`, unless a rule has exactly that antecedent.
#[derive(Debug, Clone)]
pub struct TermsInsertion {
    /// The term values of each dimension, increasing.
    values: Vec<Vec<f64>>,
    point: Vec<f64>,
}

impl TermsInsertion {
    fn propose(&mut self, at: &mut Evaluation<'_>, point: &[f64], dq: f64) -> Result<Option<NewRule>, LearnError> {
        for ((p, &x), values) in self.point.iter_mut().zip(point).zip(&self.values) {
            *p = snap_to_terms(x, values);
        }
        if at.find_rule_at(&self.point).is_some() {
            return Ok(None);
        }
        let q = if self.point == point { at.value() } else { at.value_elsewhere(&self.point)? } + dq;
        Ok(Some(NewRule { antecedent: self.point.clone(), q }))
    }
}

/// The value of increasing `values` nearest to `x`, the upper one on a tie; the first or last
/// beyond the ends. A negative zero goes to a term at zero.
///
/// # Examples
/// ```
/// use hfriq::learn::snap_to_terms;
/// assert_eq!(snap_to_terms(0.0, &[-1.0, 1.0]), 1.0); // a tie: the upper value
/// assert_eq!(snap_to_terms(-0.4, &[-1.0, 0.0, 1.0]), 0.0);
/// assert_eq!(snap_to_terms(7.0, &[-1.0, 1.0]), 1.0);
/// ```
pub fn snap_to_terms(x: f64, values: &[f64]) -> f64 {
    match values.iter().position(|&v| x < v) {
        None => values[values.len() - 1],
        Some(0) => values[0],
        Some(i) => {
            if x - values[i - 1] < values[i] - x {
                values[i - 1]
            } else {
                values[i]
            }
        }
    }
}

/// The paper's insertion test (docs/design.md §4): a new rule at (s, a) (clamped into the rule ranges)
/// with `q = Q(s, a) + dQ`, unless some rule lies within `length_k / dR_k` of it in every
/// dimension `k`.
#[derive(Debug, Clone)]
pub struct DistanceInsertion {
    closeness: Vec<f64>,
    /// Which rules are close to the point (scratch).
    near: Vec<bool>,
}

impl DistanceInsertion {
    fn propose(&mut self, at: &mut Evaluation<'_>, point: &[f64], dq: f64) -> Result<Option<NewRule>, LearnError> {
        let base = at.rules();
        if within_box(base.columns(), point, &self.closeness, &mut self.near) {
            return Ok(None);
        }
        let antecedent: Vec<f64> = point.iter().zip(base.dimensions()).map(|(&x, d)| x.clamp(d.lo, d.hi)).collect();
        let q = if antecedent == point { at.value() } else { at.value_elsewhere(&antecedent)? } + dq;
        Ok(Some(NewRule { antecedent, q }))
    }
}

/// The paper's insertion test on an observation grid: a new rule at the grid point nearest to
/// (s, a), with `q = Q(grid point) + dQ`, unless some rule lies within `length_k / dR_k` of
/// that grid point in every dimension `k`. With every rule on the grid it is
/// [`GridInsertion`]; a rule tuned a little off its grid point still counts as there.
#[derive(Debug, Clone)]
pub struct NearGridInsertion {
    grid: ObservationGrid,
    grid_point: Vec<f64>,
    closeness: Vec<f64>,
    /// Which rules are close to the grid point (scratch).
    near: Vec<bool>,
}

impl NearGridInsertion {
    /// The grid point nearest to `point` (the action as it is).
    fn snap(&mut self, point: &[f64]) -> &[f64] {
        self.grid_point.copy_from_slice(point);
        self.grid.quantise(&mut self.grid_point);
        &self.grid_point
    }

    fn propose(&mut self, at: &mut Evaluation<'_>, point: &[f64], dq: f64) -> Result<Option<NewRule>, LearnError> {
        self.snap(point);
        if within_box(at.rules().columns(), &self.grid_point, &self.closeness, &mut self.near) {
            return Ok(None);
        }
        let q = at.value_elsewhere(&self.grid_point)? + dq;
        Ok(Some(NewRule { antecedent: self.grid_point.clone(), q }))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::fri::{Five, ScalingFunction, VagueDimension, VagueMode};
    use crate::learn::QFunction;
    use crate::run::GridParams;

    /// A 1-D state on the grid {0, 0.5, 1} and actions {0, 1}, its corner rules and one rule
    /// at (0.5, 1) moved a little off its grid point.
    fn setup() -> (QFunction, ObservationGrid) {
        let unit = ScalingFunction::constant(1.0).unwrap();
        let dim = |k| VagueDimension::new(k, 0.0, 1.0, unit.clone(), VagueMode::Exact).unwrap();
        let five = Five::new(vec![dim(0), dim(1)], 2.0).unwrap();
        let mut base =
            crate::rules::RuleBase::with_corners(vec![Dimension::new("x", 0.0, 1.0), Dimension::new("a", 0.0, 1.0)])
                .unwrap();
        base.push(crate::rules::RuleKind::Learned, &[0.51, 1.0], 10.0, None).unwrap();
        let grid = ObservationGrid::new(&[GridParams::nearest(vec![0.0, 0.5, 1.0], 0.5)]).unwrap();
        (QFunction::new(base, five).unwrap(), grid)
    }

    #[test]
    fn near_grid_insertion_puts_an_off_grid_update_at_its_grid_point_unless_a_rule_is_close() {
        let (mut q, grid) = setup();
        let mut test = InsertionTest::near_grid(grid.clone(), vec![0.05, 0.05]);
        // Off the grid at 0.45, action 0: no rule near (0.5, 0), so one goes there.
        let point = [0.45, 0.0];
        let rule = test.propose(&mut q.evaluate(&point).unwrap(), &point, -5.0).unwrap().unwrap();
        assert_eq!(rule.antecedent, vec![0.5, 0.0]);
        assert_eq!(test.judged_point(&point), &[0.5, 0.0], "tuning goes where the test judged");
        let value = q.evaluate(&[0.5, 0.0]).unwrap().value();
        assert_eq!(rule.q, value - 5.0, "Q at the grid point plus the update");
        // At action 1 the tuned rule at 0.51 is close to (0.5, 1): no new rule.
        let point = [0.45, 1.0];
        assert!(test.propose(&mut q.evaluate(&point).unwrap(), &point, -5.0).unwrap().is_none());
        // The grid test wants the exact point, and the distance test the observation.
        let mut exact = InsertionTest::grid(grid, 2);
        let on_grid = exact.propose(&mut q.evaluate(&point).unwrap(), &point, -5.0).unwrap().unwrap();
        assert_eq!(on_grid.antecedent, vec![0.5, 1.0]);
        let mut distance = InsertionTest::distance(vec![0.05, 0.05]);
        let there = distance.propose(&mut q.evaluate(&point).unwrap(), &point, -5.0).unwrap().unwrap();
        assert_eq!((there.antecedent, distance.judged_point(&point)), (vec![0.45, 1.0], &point[..]));
    }

    #[test]
    fn the_grid_test_forgets_a_rule_it_found_once_the_rule_goes() {
        use crate::knowledge::RuleEditor;
        let (mut q, grid) = setup();
        let mut test = InsertionTest::grid(grid, 2);
        // The corner (1, 0) is a grid point with a rule, found twice: once by a search, then
        // as known.
        let point = [0.9, 0.0];
        for _ in 0..2 {
            assert!(test.propose(&mut q.evaluate(&point).unwrap(), &point, -5.0).unwrap().is_none());
        }
        let corner = q.base().find_exact(&[1.0, 0.0]).unwrap();
        RuleEditor::remove(&mut q, corner);
        let rule = test.propose(&mut q.evaluate(&point).unwrap(), &point, -5.0).unwrap().unwrap();
        assert_eq!(rule.antecedent, vec![1.0, 0.0], "the rule there went, so one goes in");
    }
}

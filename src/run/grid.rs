use super::LearnError;
use serde::{Deserialize, Serialize};

/// A grid of points with its step (decimal literals; see [`GridQuantiser`]) and the
/// rule that maps an observation onto it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridParams {
    /// The points, increasing.
    pub points: Vec<f64>,
    /// The spacing of the points.
    pub step: f64,
    /// How an observation is mapped onto the points (the nearest point unless said).
    #[serde(default, skip_serializing_if = "Quantisation::is_nearest")]
    pub quantisation: Quantisation,
}

impl GridParams {
    /// A grid whose observations go to the nearest point.
    pub fn nearest(points: Vec<f64>, step: f64) -> Self {
        Self { points, step, quantisation: Quantisation::Nearest }
    }
}

/// How an observation is mapped onto its grid. The reference's Mountain car and acrobot take
/// the nearest point; its cart-pole quantises each state dimension by a rule of its own, whose
/// results need not be the rule positions (they are measured in the universes like any point).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Quantisation {
    /// The point of index `round((x - first) / step)`, half away from zero, clamped.
    #[default]
    Nearest,
    /// −1 below zero, 1 above, zero as it is; the points must be −1, 0, 1.
    Sign,
    /// `round(x)`, half away from zero, clamped to the first and last point; the points must
    /// be whole numbers a step of 1 apart.
    Round,
    /// `floor(x / step) * step`, clamped to the first and last point; the points must be
    /// whole multiples of the step.
    Floor,
}

impl Quantisation {
    /// Whether this is [`Quantisation::Nearest`] (which parameter files need not name).
    pub fn is_nearest(&self) -> bool {
        *self == Quantisation::Nearest
    }
}

/// Snaps values to a grid given by its points (decimal literals, never accumulated sums) and
/// its step, by the grid's [`Quantisation`]: by default the index `round((x - first) / step)`,
/// half away from zero, clamped at both ends (docs/design.md §3.3). On a tie this is the upper
/// neighbour.
///
/// # Examples
/// ```
/// use hfriq::run::{GridParams, GridQuantiser, Quantisation};
/// let g = GridQuantiser::new(&GridParams::nearest(vec![-0.07, -0.042, -0.014, 0.014, 0.042, 0.07], 0.028), "velocity").unwrap();
/// assert_eq!(g.snap(0.0), 0.014);   // exactly between: the upper neighbour
/// assert_eq!(g.snap(-0.03), -0.042);
/// assert_eq!(g.snap(5.0), 0.07);    // clamped
/// let sign = GridQuantiser::new(&GridParams { points: vec![-1.0, 0.0, 1.0], step: 1.0, quantisation: Quantisation::Sign }, "x").unwrap();
/// assert_eq!((sign.snap(-0.3), sign.snap(0.0), sign.snap(2.5)), (-1.0, 0.0, 1.0));
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct GridQuantiser {
    points: Vec<f64>,
    step: f64,
    quantisation: Quantisation,
}

impl GridQuantiser {
    /// # Errors
    /// [`LearnError::InvalidParameter`] naming `field` when there are no points, they are not
    /// finite and increasing, they are not spaced by `step` (within 1e-9 of a step), or they
    /// are not the points the quantisation produces.
    pub fn new(params: &GridParams, field: &str) -> Result<Self, LearnError> {
        let GridParams { points, step, quantisation } = params;
        if points.is_empty() {
            return Err(LearnError::param(field, "a grid needs at least one point"));
        }
        if points.len() > 1 && !(step.is_finite() && *step > 0.0) {
            return Err(LearnError::param(format!("{field}.step"), format!("{step} must be positive")));
        }
        for (i, &p) in points.iter().enumerate() {
            let expected = points[0] + i as f64 * step;
            if !p.is_finite() || (p - expected).abs() > 1e-9 * step.max(1.0) {
                return Err(LearnError::param(
                    format!("{field}.points[{i}]"),
                    format!("{p} is not the grid point {expected} (first + {i} * step)"),
                ));
            }
        }
        let produced = |i: usize, p: f64| match quantisation {
            Quantisation::Nearest => true,
            Quantisation::Sign => points.len() == 3 && p == i as f64 - 1.0,
            Quantisation::Round => *step == 1.0 && p.fract() == 0.0,
            Quantisation::Floor => (p / step).round() * step == p,
        };
        if let Some((i, &p)) = points.iter().enumerate().find(|&(i, &p)| !produced(i, p)) {
            let want = match quantisation {
                Quantisation::Sign => "sign quantisation needs the points -1, 0, 1",
                Quantisation::Round => "round quantisation needs whole numbers a step of 1 apart",
                _ => "floor quantisation needs whole multiples of the step",
            };
            return Err(LearnError::param(format!("{field}.points[{i}]"), format!("{p}: {want}")));
        }
        Ok(Self { points: points.clone(), step: *step, quantisation: *quantisation })
    }

    /// Index of the grid point `x` is quantised to.
    #[inline]
    pub fn index(&self, x: f64) -> usize {
        if self.points.len() == 1 {
            return 0;
        }
        let at = if self.quantisation == Quantisation::Nearest { x } else { self.snap(x) };
        self.nearest(at)
    }

    /// Index of the grid point nearest to `x`, for a grid of two points or more.
    #[inline]
    fn nearest(&self, x: f64) -> usize {
        self.clamped(round_half_away(((x - self.points[0]) / self.step).clamp(-1e15, 1e15)))
    }

    fn clamped(&self, t: i64) -> usize {
        if t <= 0 { 0 } else { (t as usize).min(self.points.len() - 1) }
    }

    /// The value `x` is quantised to: a grid point, or for [`Quantisation::Sign`] and
    /// [`Quantisation::Round`] a zero of `x`'s sign.
    #[inline]
    pub fn snap(&self, x: f64) -> f64 {
        if self.quantisation == Quantisation::Nearest {
            return if self.points.len() == 1 { self.points[0] } else { self.points[self.nearest(x)] };
        }
        let (first, last) = (self.points[0], self.points[self.points.len() - 1]);
        match self.quantisation {
            Quantisation::Nearest => self.points[self.index(x)],
            Quantisation::Sign if x < 0.0 => -1.0,
            Quantisation::Sign if x > 0.0 => 1.0,
            Quantisation::Sign => x,
            Quantisation::Round => x.round().clamp(first, last),
            Quantisation::Floor => ((x / self.step).floor() * self.step).clamp(first, last),
        }
    }

    /// The grid points.
    pub fn points(&self) -> &[f64] {
        &self.points
    }
}

/// One [`GridQuantiser`] per state dimension: how observations are quantised, written once
/// for the episode protocol and the grid insertion test.
#[derive(Debug, Clone, PartialEq)]
pub struct ObservationGrid {
    dimensions: Vec<GridQuantiser>,
}

impl ObservationGrid {
    /// # Errors
    /// [`LearnError::InvalidParameter`] naming `episode.observation_grid[k]` for a bad grid.
    pub fn new(grids: &[GridParams]) -> Result<Self, LearnError> {
        let dimensions = grids
            .iter()
            .enumerate()
            .map(|(k, g)| GridQuantiser::new(g, &format!("episode.observation_grid[{k}]")))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Self { dimensions })
    }

    /// The quantiser of state dimension `k`.
    ///
    /// # Panics
    /// When `k` is not a state dimension.
    pub fn dimension(&self, k: usize) -> &GridQuantiser {
        &self.dimensions[k]
    }

    /// The number of state dimensions.
    pub fn len(&self) -> usize {
        self.dimensions.len()
    }

    /// Whether it has no dimension.
    pub fn is_empty(&self) -> bool {
        self.dimensions.is_empty()
    }

    /// How many grid states there are (saturating: counted before any is made).
    pub fn state_count(&self) -> usize {
        self.dimensions.iter().fold(1usize, |n, g| n.saturating_mul(g.points().len()))
    }

    /// Every grid state: the cartesian product of the dimensions' points, the last dimension
    /// fastest.
    pub fn states(&self) -> Vec<Vec<f64>> {
        let mut states: Vec<Vec<f64>> = vec![Vec::new()];
        for g in &self.dimensions {
            states = states
                .iter()
                .flat_map(|s| g.points().iter().map(move |&x| s.iter().copied().chain([x]).collect()))
                .collect();
        }
        states
    }

    /// The position in [`ObservationGrid::states`] of the grid state nearest to `state`.
    pub fn state_index(&self, state: &[f64]) -> usize {
        self.dimensions.iter().zip(state).fold(0, |index, (g, &x)| index * g.points().len() + g.index(x))
    }

    /// Snap each coordinate of `state` to its grid point (extra coordinates, such as an action
    /// after the states, stay as they are).
    #[inline]
    pub fn quantise(&self, state: &mut [f64]) {
        for (x, g) in state.iter_mut().zip(&self.dimensions) {
            *x = g.snap(*x);
        }
    }
}

/// `x.round()` (half away from zero) as an integer, for `|x| <= 1e15` (NaN gives 0), without
/// the library call `round` is on baseline x86-64: the truncation and the remainder `x -
/// trunc(x)` are exact below 2^52.
#[inline]
fn round_half_away(x: f64) -> i64 {
    #[allow(clippy::cast_possible_truncation)] // |x| <= 1e15, and NaN goes to 0 as it should
    let whole = x as i64;
    let rest = x - whole as f64;
    whole + i64::from(rest >= 0.5) - i64::from(rest <= -0.5)
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_pcg::Pcg64;

    #[test]
    fn rounding_is_the_library_round() {
        let mut rng = Pcg64::seed_from_u64(7);
        let halves = (-40..40).map(|k| f64::from(k) + 0.5);
        let near = [0.5f64, 1.5, 2.5, -0.5, -2.5].into_iter().flat_map(|h| [h.next_down(), h, h.next_up()]);
        let random = (0..100_000).map(|_| rng.random_range(-1e6..1e6) * 10f64.powi(rng.random_range(-8..9)));
        for x in
            halves.chain(near).chain(random).chain([0.0, -0.0, 0.49999999999999994, 1e15, -1e15, 4503599627370497.0])
        {
            if x.abs() <= 1e15 {
                #[allow(clippy::cast_possible_truncation)]
                let expected = x.round() as i64;
                assert_eq!(round_half_away(x), expected, "{x:e}");
            }
        }
        assert_eq!(round_half_away(f64::NAN), 0);
    }

    #[test]
    fn the_index_clamps_and_ignores_nan() {
        let g =
            GridQuantiser::new(&GridParams::nearest(vec![0.0, 0.5, 1.0], 0.5), "g").unwrap_or_else(|_| unreachable!());
        for (x, i) in [
            (-1e300, 0),
            (-0.3, 0),
            (0.24, 0),
            (0.25, 1),
            (0.74, 1),
            (0.75, 2),
            (1e300, 2),
            (f64::INFINITY, 2),
            (f64::NEG_INFINITY, 0),
            (f64::NAN, 0),
        ] {
            assert_eq!(g.index(x), i, "{x}");
        }
    }
}

use super::{GridParams, LearnError};

/// Snaps values to a grid given by its points (decimal literals, never accumulated sums) and
/// its step: index `round((x - first) / step)`, half away from zero, clamped at both ends
/// (SPEC §3). On a tie this is the upper neighbour.
///
/// # Examples
/// ```
/// use hfriq::learn::{GridParams, GridQuantiser};
/// let g = GridQuantiser::new(&GridParams { points: vec![-0.07, -0.042, -0.014, 0.014, 0.042, 0.07], step: 0.028 }, "velocity").unwrap();
/// assert_eq!(g.snap(0.0), 0.014);   // exactly between: the upper neighbour
/// assert_eq!(g.snap(-0.03), -0.042);
/// assert_eq!(g.snap(5.0), 0.07);    // clamped
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct GridQuantiser {
    points: Vec<f64>,
    step: f64,
}

impl GridQuantiser {
    /// # Errors
    /// [`LearnError::InvalidParameter`] naming `field` when there are no points, they are not
    /// finite and increasing, or they are not spaced by `step` (within 1e-9 of a step).
    pub fn new(params: &GridParams, field: &str) -> Result<Self, LearnError> {
        let GridParams { points, step } = params;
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
        Ok(Self { points: points.clone(), step: *step })
    }

    /// Index of the grid point nearest to `x`.
    #[inline]
    pub fn index(&self, x: f64) -> usize {
        if self.points.len() == 1 {
            return 0;
        }
        let t = ((x - self.points[0]) / self.step).round();
        if t <= 0.0 { 0 } else { (t as usize).min(self.points.len() - 1) }
    }

    /// The grid point nearest to `x`.
    #[inline]
    pub fn snap(&self, x: f64) -> f64 {
        self.points[self.index(x)]
    }

    /// The grid points.
    pub fn points(&self) -> &[f64] {
        &self.points
    }
}

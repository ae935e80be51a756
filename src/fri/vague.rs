use super::{FriError, ScalingFunction};

/// How the vague environment `V_k` of a dimension is evaluated.
#[derive(Debug, Clone, PartialEq)]
pub enum VagueMode {
    /// The reference framework's behaviour: the universe is sampled on a fixed grid with the
    /// given step, `V` is stored at the grid points as cumulative trapezoid sums of `v`, and a
    /// point is measured at its nearest grid point (ties to the lower one).
    Sampled {
        /// Grid step.
        step: f64,
    },
    /// The exact integral of the piecewise-linear scaling function; differentiable, so the
    /// gradient tuning of the knowledge-base optimisation can use it.
    Exact,
}

/// One antecedent dimension of FIVE: a universe `[lo, hi]`, a scaling function and the way its
/// vague environment is evaluated.
///
/// # Examples
/// ```
/// use hfriq::fri::{ScalingFunction, VagueDimension, VagueMode};
/// let unit = ScalingFunction::constant(1.0).unwrap();
/// let sampled = VagueDimension::new(0, -2.0, 2.0, unit.clone(), VagueMode::Sampled { step: 0.1 }).unwrap();
/// // -0.475 is measured at its nearest grid point -0.5.
/// assert_eq!(sampled.scaled(-0.475).unwrap(), sampled.scaled(-0.5).unwrap());
/// let exact = VagueDimension::new(0, -2.0, 2.0, unit, VagueMode::Exact).unwrap();
/// assert!((exact.scaled(-0.475).unwrap() - 1.525).abs() < 1e-12);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct VagueDimension {
    index: usize,
    lo: f64,
    hi: f64,
    scaling: ScalingFunction,
    mode: VagueMode,
    /// Sampled mode: the grid points and `V` at each of them.
    grid: Vec<f64>,
    grid_v: Vec<f64>,
    /// Exact mode: the primitive at `lo`, so that `V(lo) = 0`.
    primitive_lo: f64,
}

impl VagueDimension {
    /// Dimension number `index` (used in error messages) over `[lo, hi]`.
    ///
    /// # Errors
    /// [`FriError::InvalidUniverse`] when the bounds are not finite, `lo >= hi`, or a sampled
    /// step is not positive or does not divide the universe into at most ten million cells.
    pub fn new(index: usize, lo: f64, hi: f64, scaling: ScalingFunction, mode: VagueMode) -> Result<Self, FriError> {
        let invalid = |reason: String| FriError::InvalidUniverse { dimension: index, reason };
        if !lo.is_finite() || !hi.is_finite() || lo >= hi {
            return Err(invalid(format!("bounds [{lo}, {hi}] must be finite with lo < hi")));
        }
        let (mut grid, mut grid_v) = (Vec::new(), Vec::new());
        if let VagueMode::Sampled { step } = mode {
            if !step.is_finite() || step <= 0.0 {
                return Err(invalid(format!("grid step {step} must be positive")));
            }
            let cells = ((hi - lo) / step).round();
            if !(1.0..=1e7).contains(&cells) {
                return Err(invalid(format!("grid step {step} gives {cells} cells")));
            }
            grid = colon_grid(lo, hi, step, cells as usize);
            grid_v = vec![0.0; grid.len()];
            for j in 1..grid.len() {
                let half_width = (grid[j] - grid[j - 1]) / 2.0;
                let v_sum = scaling.value(grid[j - 1]) + scaling.value(grid[j]);
                grid_v[j] = grid_v[j - 1] + half_width * v_sum;
            }
        }
        let primitive_lo = scaling.primitive(lo);
        // Distances are squared and summed over the dimensions: a universe whose scaled length
        // does not square to a finite number would make every conclusion NaN.
        let length = grid_v.last().copied().unwrap_or(0.0).max(scaling.primitive(hi) - primitive_lo);
        if !(length * length * 1e3).is_finite() {
            return Err(invalid(format!(
                "the scaling makes the universe {length} long: too large to measure distances in"
            )));
        }
        Ok(Self { index, lo, hi, scaling, mode, grid, grid_v, primitive_lo })
    }

    /// Lower bound of the universe.
    pub fn lo(&self) -> f64 {
        self.lo
    }

    /// Upper bound of the universe.
    pub fn hi(&self) -> f64 {
        self.hi
    }

    /// The evaluation mode.
    pub fn mode(&self) -> &VagueMode {
        &self.mode
    }

    /// `V(x)`: the position of `x` in the vague environment.
    ///
    /// # Errors
    /// [`FriError::NotFinite`] or [`FriError::OutsideUniverse`].
    pub fn scaled(&self, x: f64) -> Result<f64, FriError> {
        if !x.is_finite() {
            return Err(FriError::NotFinite { dimension: self.index, value: x });
        }
        if x < self.lo || x > self.hi {
            return Err(FriError::OutsideUniverse { dimension: self.index, value: x, lo: self.lo, hi: self.hi });
        }
        Ok(match self.mode {
            VagueMode::Sampled { step } => self.grid_v[self.nearest_grid_index(x, step)],
            VagueMode::Exact => self.scaling.primitive(x) - self.primitive_lo,
        })
    }

    /// `V(x)` by the exact integral whatever the mode: the continuous vague environment that
    /// gradients and distances of moved rules are measured in.
    ///
    /// # Errors
    /// As [`VagueDimension::scaled`].
    pub fn scaled_exact(&self, x: f64) -> Result<f64, FriError> {
        self.scaled(x)?;
        Ok(self.scaling.primitive(x) - self.primitive_lo)
    }

    /// `dV/dx = v(x)`, the scaling at `x` (exact mode's derivative).
    pub fn scaling_at(&self, x: f64) -> f64 {
        self.scaling.value(x)
    }

    /// Nearest grid point of an `x` inside the universe; the lower one on a tie, as a
    /// first-minimum search over `|grid - x|` would give.
    fn nearest_grid_index(&self, x: f64, step: f64) -> usize {
        let last = self.grid.len() - 1;
        let j = (((x - self.lo) / step).floor().max(0.0) as usize).min(last - 1);
        let below = (x - self.grid[j]).abs();
        let above = (x - self.grid[j + 1]).abs();
        if above < below { j + 1 } else { j }
    }
}

/// The points of `lo:step:hi` as MATLAB's colon operator builds them: from the lower end for
/// the first half and from the upper end for the second, so both ends are exact.
fn colon_grid(lo: f64, hi: f64, step: f64, cells: usize) -> Vec<f64> {
    let half = cells / 2;
    (0..=cells)
        .map(|k| {
            if cells.is_multiple_of(2) && k == half {
                (lo + hi) / 2.0
            } else if k < half || (!cells.is_multiple_of(2) && k == half) {
                lo + k as f64 * step
            } else {
                hi - (cells - k) as f64 * step
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn unit() -> ScalingFunction {
        ScalingFunction::constant(1.0).unwrap()
    }

    #[test]
    fn colon_grid_has_exact_ends() {
        let g = colon_grid(-2.0, 2.0, 0.1, 40);
        assert_eq!(g.len(), 41);
        assert_eq!(g[0], -2.0);
        assert_eq!(g[20], 0.0);
        assert_eq!(g[40], 2.0);
    }

    #[test]
    fn sampled_snaps_to_nearest_and_ties_low() {
        let d = VagueDimension::new(0, 0.0, 1.0, unit(), VagueMode::Sampled { step: 0.5 }).unwrap();
        assert_eq!(d.scaled(0.2).unwrap(), 0.0);
        assert_eq!(d.scaled(0.3).unwrap(), 0.5);
        // 0.25 is exactly between 0 and 0.5: the lower point wins.
        assert_eq!(d.scaled(0.25).unwrap(), 0.0);
        assert_eq!(d.scaled(1.0).unwrap(), 1.0);
    }

    #[test]
    fn outside_universe_is_an_error() {
        let d = VagueDimension::new(3, 0.0, 1.0, unit(), VagueMode::Exact).unwrap();
        assert!(matches!(d.scaled(1.5), Err(FriError::OutsideUniverse { dimension: 3, .. })));
        assert!(matches!(d.scaled(f64::NAN), Err(FriError::NotFinite { .. })));
    }

    #[test]
    fn bad_universe_is_rejected() {
        assert!(VagueDimension::new(0, 1.0, 0.0, unit(), VagueMode::Exact).is_err());
        assert!(VagueDimension::new(0, 0.0, 1.0, unit(), VagueMode::Sampled { step: 0.0 }).is_err());
    }
}

use super::FriError;

/// A scaling function `v(x) >= 0`, piecewise linear through sorted points and constant beyond
/// the first and the last point (docs/design.md §1.1).
///
/// # Examples
/// ```
/// use hfriq::fri::ScalingFunction;
/// let v = ScalingFunction::new(vec![(0.0, 1.0), (1.0, 3.0)]).unwrap();
/// assert_eq!(v.value(0.5), 2.0);
/// assert_eq!(v.value(-4.0), 1.0);
/// // The primitive from 0 to 1 is the trapezoid (1 + 3) / 2.
/// assert!((v.primitive(1.0) - v.primitive(0.0) - 2.0).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct ScalingFunction {
    xs: Vec<f64>,
    ss: Vec<f64>,
    /// Integral of `v` from `xs[0]` to `xs[j]`.
    cumulative: Vec<f64>,
}

impl ScalingFunction {
    /// A scaling function through `points` `(x, s)`.
    ///
    /// # Errors
    /// [`FriError::InvalidScaling`] when there are no points, a value is not finite, a scaling
    /// value is negative, or the `x` are not strictly increasing.
    pub fn new(points: Vec<(f64, f64)>) -> Result<Self, FriError> {
        if points.is_empty() {
            return Err(FriError::InvalidScaling("needs at least one point".into()));
        }
        for (i, &(x, s)) in points.iter().enumerate() {
            if !x.is_finite() || !s.is_finite() {
                return Err(FriError::InvalidScaling(format!("point {i} ({x}, {s}) is not finite")));
            }
            if s < 0.0 {
                return Err(FriError::InvalidScaling(format!("point {i} has negative scaling {s}")));
            }
            if i > 0 && points[i - 1].0 >= x {
                return Err(FriError::InvalidScaling(format!(
                    "points must have strictly increasing x (point {i}: {x} after {})",
                    points[i - 1].0
                )));
            }
        }
        let (xs, ss): (Vec<f64>, Vec<f64>) = points.into_iter().unzip();
        let mut cumulative = vec![0.0; xs.len()];
        for j in 1..xs.len() {
            cumulative[j] = cumulative[j - 1] + (xs[j] - xs[j - 1]) * (ss[j] + ss[j - 1]) / 2.0;
        }
        Ok(Self { xs, ss, cumulative })
    }

    /// The constant scaling function `v = s`.
    ///
    /// # Errors
    /// [`FriError::InvalidScaling`] when `s` is negative or not finite.
    pub fn constant(s: f64) -> Result<Self, FriError> {
        Self::new(vec![(0.0, s)])
    }

    /// `v(x)`.
    pub fn value(&self, x: f64) -> f64 {
        let n = self.xs.len();
        if x <= self.xs[0] {
            return self.ss[0];
        }
        if x >= self.xs[n - 1] {
            return self.ss[n - 1];
        }
        let j = self.segment(x);
        let t = (x - self.xs[j]) / (self.xs[j + 1] - self.xs[j]);
        self.ss[j] + t * (self.ss[j + 1] - self.ss[j])
    }

    /// An antiderivative of `v`: the integral of `v` from the first point to `x` (negative left
    /// of it). Differences of it are exact integrals of the piecewise-linear `v`.
    pub fn primitive(&self, x: f64) -> f64 {
        let n = self.xs.len();
        if x <= self.xs[0] {
            return (x - self.xs[0]) * self.ss[0];
        }
        if x >= self.xs[n - 1] {
            return self.cumulative[n - 1] + (x - self.xs[n - 1]) * self.ss[n - 1];
        }
        let j = self.segment(x);
        self.cumulative[j] + (x - self.xs[j]) * (self.ss[j] + self.value(x)) / 2.0
    }

    /// Index `j` of the segment `[xs[j], xs[j+1])` holding an interior `x`.
    fn segment(&self, x: f64) -> usize {
        self.xs.partition_point(|&p| p <= x).saturating_sub(1).min(self.xs.len() - 2)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_bad_points() {
        assert!(ScalingFunction::new(vec![]).is_err());
        assert!(ScalingFunction::new(vec![(0.0, -1.0)]).is_err());
        assert!(ScalingFunction::new(vec![(1.0, 1.0), (0.0, 1.0)]).is_err());
        assert!(ScalingFunction::new(vec![(0.0, f64::NAN)]).is_err());
    }

    #[test]
    fn primitive_is_exact_for_piecewise_linear() {
        let v = ScalingFunction::new(vec![(-1.0, 0.0), (0.0, 2.0), (2.0, 2.0)]).unwrap();
        // Integral from -1 to 0 of the ramp 0..2 is 1; from 0 to 2 of the constant 2 is 4.
        assert!((v.primitive(0.0) - v.primitive(-1.0) - 1.0).abs() < 1e-15);
        assert!((v.primitive(2.0) - v.primitive(0.0) - 4.0).abs() < 1e-15);
        // Beyond the last point v stays 2.
        assert!((v.primitive(3.0) - v.primitive(2.0) - 2.0).abs() < 1e-15);
        // Inside the ramp: integral from -1 to -0.5 of 2(x+1) is 0.25.
        assert!((v.primitive(-0.5) - v.primitive(-1.0) - 0.25).abs() < 1e-15);
    }
}

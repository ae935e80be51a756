//! Statistics of runs: the mean, its confidence interval and quantiles. A leaf room that the
//! experiments and the figures both read.

use serde::Serialize;
use statrs::distribution::{ContinuousCDF, StudentsT};

/// Mean, sample standard deviation and the half-width of the 95% confidence interval of the
/// mean (Student's t), of `n` values.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Summary {
    /// Number of values.
    pub n: usize,
    /// Mean (NaN-free: 0 for no values).
    pub mean: f64,
    /// Sample standard deviation (0 for fewer than two values).
    pub sd: f64,
    /// Half-width of the 95% confidence interval of the mean (0 for fewer than two values).
    pub ci95: f64,
}

impl Summary {
    /// Summarise `values`.
    ///
    /// # Examples
    /// ```
    /// let s = hfriq::stats::Summary::of(&[1.0, 2.0, 3.0]);
    /// assert_eq!((s.n, s.mean, s.sd), (3, 2.0, 1.0));
    /// assert!((s.ci95 - 2.4841).abs() < 1e-3); // t(0.975, 2) = 4.303, / sqrt(3)
    /// ```
    pub fn of(values: &[f64]) -> Self {
        let n = values.len();
        if n == 0 {
            return Self { n, mean: 0.0, sd: 0.0, ci95: 0.0 };
        }
        let mean = values.iter().sum::<f64>() / n as f64;
        if n < 2 {
            return Self { n, mean, sd: 0.0, ci95: 0.0 };
        }
        let var = values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1) as f64;
        let sd = var.sqrt();
        let t = StudentsT::new(0.0, 1.0, (n - 1) as f64).map(|d| d.inverse_cdf(0.975)).unwrap_or(1.96);
        Self { n, mean, sd, ci95: t * sd / (n as f64).sqrt() }
    }
}

/// The `p`-quantile of sorted `values` (linear between the order statistics), 0 for none.
///
/// # Examples
/// ```
/// use hfriq::stats::quantile;
/// assert_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 0.5), 2.5);
/// assert_eq!(quantile(&[], 0.5), 0.0);
/// ```
pub fn quantile(sorted: &[f64], p: f64) -> f64 {
    let Some(last) = sorted.len().checked_sub(1) else { return 0.0 };
    let at = last as f64 * p;
    let (i, f) = (at.floor() as usize, at.fract());
    if i < last { sorted[i] + (sorted[i + 1] - sorted[i]) * f } else { sorted[i] }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quartiles_interpolate_between_runs() {
        assert_eq!(quantile(&[1.0, 2.0, 3.0, 4.0, 5.0], 0.5), 3.0);
        assert_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 0.25), 1.75);
        assert_eq!(quantile(&[7.0], 0.75), 7.0);
    }
}

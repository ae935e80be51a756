//! The two operations over rule columns that the rooms above FIVE need besides a conclusion:
//! a box test (is some rule close to a point?) and the weighted consequent update. Both run on
//! the vectorised kernels of this room.

use super::kernels::{keep_within, shift_consequents};

/// Whether some rule (a row of `columns`, one column per dimension) lies within
/// `half_widths[k]` of `point` in every dimension `k`, tested column by column; `near` is
/// scratch.
///
/// # Examples
/// ```
/// let columns = vec![vec![0.0, 1.0], vec![0.0, 1.0]];
/// let mut near = Vec::new();
/// assert!(hfriq::fri::within_box(&columns, &[0.9, 1.05], &[0.2, 0.2], &mut near));
/// assert!(!hfriq::fri::within_box(&columns, &[0.5, 0.5], &[0.2, 0.2], &mut near));
/// ```
pub fn within_box(columns: &[Vec<f64>], point: &[f64], half_widths: &[f64], near: &mut Vec<bool>) -> bool {
    near.clear();
    near.resize(columns.first().map_or(0, Vec::len), true);
    for ((column, &x), &c) in columns.iter().zip(point).zip(half_widths) {
        keep_within(column, x, c, near);
    }
    near.iter().fold(false, |any, &n| any | n)
}

/// The consequent update `q_i = (q_i or start) + dq w_i` of the rules whose normalised weight
/// `w_i = raw_i * scale` exceeds `threshold` (from their own `q_i` when `own`, else from
/// `start`), where the new value is finite; returns whether every one was (a consequent that
/// would not be keeps its value).
pub fn shift_by_weight(raw: &[f64], scale: f64, threshold: f64, own: bool, start: f64, dq: f64, q: &mut [f64]) -> bool {
    shift_consequents(raw, scale, threshold, own, start, dq, q)
}

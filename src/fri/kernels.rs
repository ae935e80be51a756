//! The arithmetic every Shepard conclusion is made of, written once so that the cached fast
//! paths of the learner and the straightforward [`Five::conclude`](super::Five::conclude) give
//! the same bits.
//!
//! Three choices make these loops fast without making them machine-dependent:
//! - **`delta^-3` off the divider.** `1 / (D sqrt D)` costs a square root and a division in
//!   double precision, both on the CPU's one divider, whose throughput no SIMD width raises
//!   (2.1 ns a weight here with SSE2, AVX2 or AVX-512 alike). [`inverse_cube`] takes
//!   `D^-1/2` in single precision (about 24 bits), refines it with two Newton steps in double
//!   precision and cubes it. Conversion, single-precision square root and division, and
//!   double-precision products and sums are all exactly rounded by IEEE 754, and Rust never
//!   fuses a multiply and an add: every machine gives the same bits. The result is within
//!   8 units in the last place (1.8e-15) of `1 / (D sqrt D)` (tested).
//! - **Sums in eight lanes.** A sum in index order is a chain of dependent additions, one per
//!   4 cycles. [`lane_sum`] and [`lane_dot`] add element `i` into lane `i mod 8` and combine the
//!   lanes in a fixed tree: the same order whatever the SIMD width, and eight chains at once.
//! - **The widest SIMD the CPU has,** chosen at run time (`multiversion`: AVX-512, AVX2, or the
//!   baseline). The lanes and the operations per element are the same in each, so the choice
//!   changes the speed, never a result.

use multiversion::multiversion;

/// Lanes of the partial sums.
pub const LANES: usize = 8;

/// Slices shorter than this run the baseline code inline: the widest code is not worth the
/// indirect call that chooses it.
const WIDE_FROM: usize = 32;

/// A kernel over slices, compiled for each SIMD width and chosen at run time for a long first
/// slice; the body is the same code in each, so every path gives the same bits.
macro_rules! simd_kernel {
    ($(#[$attr:meta])* pub fn $name:ident($first:ident: $fty:ty $(, $arg:ident: $ty:ty)*) $(-> $ret:ty)? $body:block) => {
        $(#[$attr])*
        #[inline]
        pub fn $name($first: $fty $(, $arg: $ty)*) $(-> $ret)? {
            #[inline(always)]
            fn body($first: $fty $(, $arg: $ty)*) $(-> $ret)? $body
            #[multiversion(targets("x86_64+avx512f+avx512vl", "x86_64+avx2"))]
            fn wide($first: $fty $(, $arg: $ty)*) $(-> $ret)? {
                body($first $(, $arg)*)
            }
            if $first.len() < WIDE_FROM { body($first $(, $arg)*) } else { wide($first $(, $arg)*) }
        }
    };
}

/// The smallest and largest `D` the single-precision estimate is used for (it must be a
/// normal `f32`, and `D^-1.5` a normal `f64`). Outside, the weight is `1 / (D sqrt D)` as
/// written, which is infinite at `D = 0`: a rule at the observation.
const FAST_LO: f64 = 1e-30;
const FAST_HI: f64 = 1e30;

/// `D^-3/2`, the Shepard weight `1 / delta^3` of a squared distance `D` (lambda = 3, the
/// weight of every two-state-one-action rule base).
#[inline]
pub fn inverse_cube(d2: f64) -> f64 {
    if in_fast_range(d2) { inverse_cube_fast(d2) } else { 1.0 / (d2 * d2.sqrt()) }
}

simd_kernel! {
    /// [`inverse_cube`] of each squared distance, into `out`. A branch per element would stop the
    /// compiler from vectorising, so the range is checked for the whole slice first.
    pub fn inverse_cubes(d2: &[f64], out: &mut [f64]) {
        if d2.iter().fold(true, |ok, &d| ok & in_fast_range(d)) {
            for (o, &d) in out.iter_mut().zip(d2) {
                *o = inverse_cube_fast(d);
            }
        } else {
            for (o, &d) in out.iter_mut().zip(d2) {
                *o = inverse_cube(d);
            }
        }
    }
}

#[inline(always)]
#[allow(clippy::manual_range_contains)] // `&`, not `&&`: no branch, so the check vectorises
fn in_fast_range(d2: f64) -> bool {
    (d2 >= FAST_LO) & (d2 <= FAST_HI)
}

/// `D^-3/2` for a `D` in the fast range.
#[inline(always)]
fn inverse_cube_fast(d2: f64) -> f64 {
    #[allow(clippy::cast_possible_truncation)] // the estimate is meant to be single precision
    let estimate = f64::from(1.0f32 / (d2 as f32).sqrt());
    let half = 0.5 * d2;
    // Each step squares the relative error: 1e-7, 1.5e-14, then below an ulp. The second adds
    // a small correction to y, so its own rounding is a fraction of an ulp of y.
    let mut y = estimate * (1.5 - half * estimate * estimate);
    y += y * (0.5 - half * y * y);
    y * y * y
}

/// `a^n` by repeated squaring in the order of the runtime's `__powidf2` (which `f64::powi`
/// calls for an exponent known only at run time), so the bits are `powi`'s, without the call.
#[inline(always)]
pub fn powi_inline(mut a: f64, mut n: u32) -> f64 {
    let mut r = 1.0;
    loop {
        if n & 1 == 1 {
            r *= a;
        }
        n >>= 1;
        if n == 0 {
            return r;
        }
        a *= a;
    }
}

/// Elements a block of [`inverse_powers`] raises together: the loop over an exponent's bits
/// runs once a block, and its inner loops vectorise.
const POWER_BLOCK: usize = 64;

/// [`inverse_powers`] for a constant `HALF`.
#[inline(always)]
fn inverse_powers_of<const HALF: u32>(d2: &[f64], out: &mut [f64], odd: bool) {
    if odd {
        for (o, &d) in out.iter_mut().zip(d2) {
            *o = 1.0 / (powi_inline(d, HALF) * d.sqrt());
        }
    } else {
        for (o, &d) in out.iter_mut().zip(d2) {
            *o = 1.0 / powi_inline(d, HALF);
        }
    }
}

simd_kernel! {
    /// `out_i = 1 / (D_i^half sqrt(D_i))` when `odd`, else `1 / D_i^half`: the Shepard weight
    /// `1 / delta^lambda` of squared distances `D` for a whole exponent `lambda = 2 half (+1)`,
    /// each power the bits of [`powi_inline`] (as the scalar weight takes it).
    pub fn inverse_powers(d2: &[f64], out: &mut [f64], half: u32, odd: bool) {
        // The common exponents (lambda 2 to 9) with the exponent a constant: the squaring
        // loop unrolls and the element loop vectorises.
        match half {
            1 => return inverse_powers_of::<1>(d2, out, odd),
            2 => return inverse_powers_of::<2>(d2, out, odd),
            3 => return inverse_powers_of::<3>(d2, out, odd),
            4 => return inverse_powers_of::<4>(d2, out, odd),
            _ => {}
        }
        for (d, o) in d2.chunks(POWER_BLOCK).zip(out.chunks_mut(POWER_BLOCK)) {
            let m = d.len();
            let mut power = [1.0; POWER_BLOCK];
            let mut square = [0.0; POWER_BLOCK];
            square[..m].copy_from_slice(d);
            let mut n = half;
            while n != 0 {
                if n & 1 == 1 {
                    for (p, &s) in power[..m].iter_mut().zip(&square[..m]) {
                        *p *= s;
                    }
                }
                n >>= 1;
                if n != 0 {
                    for s in &mut square[..m] {
                        *s *= *s;
                    }
                }
            }
            if odd {
                for ((o, &p), &x) in o.iter_mut().zip(&power[..m]).zip(d) {
                    *o = 1.0 / (p * x.sqrt());
                }
            } else {
                for (o, &p) in o.iter_mut().zip(&power[..m]) {
                    *o = 1.0 / p;
                }
            }
        }
    }
}

simd_kernel! {
    /// `out_i = (at - column_i)^2`: the first dimension's share of the squared distances (the
    /// bits of adding it to zero).
    pub fn squared_offsets(column: &[f64], at: f64, out: &mut [f64]) {
        for (o, &c) in out.iter_mut().zip(column) {
            let diff = at - c;
            *o = diff * diff;
        }
    }
}

simd_kernel! {
    /// `acc_i += (at - column_i)^2`: one dimension's share of the squared distances.
    pub fn add_squared_offsets(acc: &mut [f64], column: &[f64], at: f64) {
        for (a, &c) in acc.iter_mut().zip(column) {
            let diff = at - c;
            *a += diff * diff;
        }
    }
}

simd_kernel! {
    /// `out_i = base_i + (at - column_i)^2`, and whether any `out_i` is zero (a rule at the point).
    pub fn squared_offsets_from(base: &[f64], column: &[f64], at: f64, out: &mut [f64]) -> bool {
        let mut zero = false;
        for ((o, &b), &c) in out.iter_mut().zip(base).zip(column) {
            let diff = at - c;
            *o = b + diff * diff;
            zero |= *o == 0.0;
        }
        zero
    }
}

/// Elements [`zero_positions`] tests at once.
const ZERO_BLOCK: usize = 16;

simd_kernel! {
    /// The indices `i` where `d2_i` is zero, in increasing order, appended to `out`: a block
    /// is tested without a branch per element (the compiler vectorises it), and only a block
    /// with a zero is searched.
    pub fn zero_positions(d2: &[f64], out: &mut Vec<usize>) {
        for (b, block) in d2.chunks(ZERO_BLOCK).enumerate() {
            if block.iter().fold(false, |zero, &d| zero | (d == 0.0)) {
                out.extend(block.iter().enumerate().filter(|(_, d)| **d == 0.0).map(|(i, _)| b * ZERO_BLOCK + i));
            }
        }
    }
}

simd_kernel! {
    /// `near_i &= |at - column_i| < half_width`: one dimension of a box test over all rules.
    pub fn keep_within(column: &[f64], at: f64, half_width: f64, near: &mut [bool]) {
        for (n, &c) in near.iter_mut().zip(column) {
            *n &= (at - c).abs() < half_width;
        }
    }
}

simd_kernel! {
    /// The consequent update `q_i = (q_i or start) + dq w_i` of the rules whose normalised weight
    /// `w_i = raw_i * scale` exceeds `threshold` (from their own `q_i` when `own`, else from
    /// `start`), where the new value is finite; returns whether every one was.
    pub fn shift_consequents(raw: &[f64], scale: f64, threshold: f64, own: bool, start: f64, dq: f64, q: &mut [f64]) -> bool {
        let mut finite = true;
        for (qi, &r) in q.iter_mut().zip(raw) {
            let w = r * scale;
            let from = if own { *qi } else { start };
            let v = if w > threshold { from + dq * w } else { *qi };
            finite &= v.is_finite();
            *qi = if v.is_finite() { v } else { *qi };
        }
        finite
    }
}

/// The eight lanes combined in a fixed tree.
#[inline(always)]
fn combine(acc: [f64; LANES]) -> f64 {
    ((acc[0] + acc[1]) + (acc[2] + acc[3])) + ((acc[4] + acc[5]) + (acc[6] + acc[7]))
}

simd_kernel! {
    /// `sum x_i`, element `i` in lane `i mod 8`.
    pub fn lane_sum(x: &[f64]) -> f64 {
        let mut acc = [0.0; LANES];
        let chunks = x.chunks_exact(LANES);
        let tail = chunks.remainder();
        for chunk in chunks {
            for t in 0..LANES {
                acc[t] += chunk[t];
            }
        }
        for (a, &v) in acc.iter_mut().zip(tail) {
            *a += v;
        }
        combine(acc)
    }
}

simd_kernel! {
    /// `sum x_i y_i`, in the lanes of [`lane_sum`].
    pub fn lane_dot(x: &[f64], y: &[f64]) -> f64 {
        let m = x.len().min(y.len());
        let (x, y) = (&x[..m], &y[..m]);
        let mut acc = [0.0; LANES];
        let xs = x.chunks_exact(LANES);
        let ys = y.chunks_exact(LANES);
        let (xt, yt) = (xs.remainder(), ys.remainder());
        for (cx, cy) in xs.zip(ys) {
            for t in 0..LANES {
                acc[t] += cx[t] * cy[t];
            }
        }
        for ((a, &u), &v) in acc.iter_mut().zip(xt).zip(yt) {
            *a += u * v;
        }
        combine(acc)
    }
}

/// `(sum w_i, sum w_i q_i)` with `w_i = weight(d2_i)`, without storing the weights: the bits of
/// [`lane_sum`] and [`lane_dot`] over the stored weights.
#[inline]
pub fn weighted_lane_sums(d2: &[f64], q: &[f64], weight: impl Fn(f64) -> f64) -> (f64, f64) {
    let (mut sw, mut swq) = ([0.0; LANES], [0.0; LANES]);
    for (i, (&d, &qi)) in d2.iter().zip(q).enumerate() {
        let w = weight(d);
        sw[i % LANES] += w;
        swq[i % LANES] += w * qi;
    }
    (combine(sw), combine(swq))
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{RngExt, SeedableRng};
    use rand_pcg::Pcg64;

    /// Distance in units of the last place between two positive finite doubles.
    fn ulps(a: f64, b: f64) -> u64 {
        a.to_bits().abs_diff(b.to_bits())
    }

    #[test]
    fn zero_positions_are_every_zero_in_order_across_blocks_and_lengths() {
        for len in [0, 1, 15, 16, 17, 40, 100] {
            let d2: Vec<f64> =
                (0..len).map(|i| if i % 7 == 3 || i == len - 1 { 0.0 } else { i as f64 + 0.5 }).collect();
            let mut out = vec![99];
            zero_positions(&d2, &mut out);
            let expected: Vec<usize> =
                std::iter::once(99).chain((0..len).filter(|&i| i % 7 == 3 || i == len - 1)).collect();
            assert_eq!(out, expected, "length {len}");
        }
    }

    #[test]
    fn inverse_powers_are_the_bits_of_powi() {
        let mut rng = Pcg64::seed_from_u64(11);
        let d2: Vec<f64> =
            (0..300).map(|_| rng.random_range(0.0..10.0) * 10f64.powi(rng.random_range(-60..60))).collect();
        let mut out = vec![0.0; d2.len()];
        for half in 0..9 {
            for odd in [false, true] {
                inverse_powers(&d2, &mut out, half, odd);
                for (&d, &o) in d2.iter().zip(&out) {
                    #[allow(clippy::cast_possible_wrap)] // half < 9
                    let even = d.powi(half as i32);
                    assert_eq!(powi_inline(d, half).to_bits(), even.to_bits(), "{d:e}^{half}");
                    let expected = 1.0 / if odd { even * d.sqrt() } else { even };
                    assert_eq!(o.to_bits(), expected.to_bits(), "{d:e}, half {half}, odd {odd}");
                }
            }
        }
    }

    #[test]
    fn inverse_cube_is_within_8_ulp_of_the_division() {
        let mut rng = Pcg64::seed_from_u64(3);
        let mut worst = 0;
        for _ in 0..200_000 {
            // Over the whole fast range, uniformly in the exponent.
            let d: f64 = 10f64.powf(rng.random_range(-30.0..30.0));
            worst = worst.max(ulps(inverse_cube(d), 1.0 / (d * d.sqrt())));
        }
        for d in [1.0, 0.25, 4.0, 2.0, 1e-30, 1e30, 0.5 + f64::EPSILON] {
            worst = worst.max(ulps(inverse_cube(d), 1.0 / (d * d.sqrt())));
        }
        assert!(worst <= 8, "worst {worst} ulp");
    }

    #[test]
    fn inverse_cube_outside_the_fast_range_is_the_division() {
        for d in [0.0, 9e-31, 1e-300, 5e-324, 2e30, 1e300, f64::MAX, f64::INFINITY] {
            assert_eq!(inverse_cube(d).to_bits(), (1.0 / (d * d.sqrt())).to_bits(), "{d}");
        }
        assert_eq!(inverse_cube(0.0), f64::INFINITY);
        assert!(inverse_cube(f64::NAN).is_nan());
    }

    /// The widest SIMD path this CPU takes gives the bits of the scalar definitions.
    #[test]
    fn the_vector_paths_give_the_scalar_bits() {
        let mut rng = Pcg64::seed_from_u64(5);
        for m in [0, 1, 7, 8, 9, 86, 258, 1000] {
            let d: Vec<f64> = (0..m).map(|_| 10f64.powf(rng.random_range(-6.0..3.0))).collect();
            let mut out = vec![0.0; m];
            inverse_cubes(&d, &mut out);
            assert!(out.iter().zip(&d).all(|(o, &x)| o.to_bits() == inverse_cube(x).to_bits()), "m = {m}");
            let mut lanes = [0.0; LANES];
            let mut dot_lanes = [0.0; LANES];
            for (i, (&x, &o)) in d.iter().zip(&out).enumerate() {
                lanes[i % LANES] += x;
                dot_lanes[i % LANES] += x * o;
            }
            assert_eq!(lane_sum(&d).to_bits(), combine(lanes).to_bits(), "m = {m}");
            assert_eq!(lane_dot(&d, &out).to_bits(), combine(dot_lanes).to_bits(), "m = {m}");
            let (sw, swq) = weighted_lane_sums(&d, &d, inverse_cube);
            assert_eq!((sw.to_bits(), swq.to_bits()), (lane_sum(&out).to_bits(), lane_dot(&out, &d).to_bits()));
            // One distance out of the fast range sends the slice down the scalar path.
            if m > 3 {
                let mut d = d.clone();
                d[3] = 0.0;
                inverse_cubes(&d, &mut out);
                assert!(out.iter().zip(&d).all(|(o, &x)| o.to_bits() == inverse_cube(x).to_bits()));
                assert_eq!(out[3], f64::INFINITY);
            }
        }
    }

    #[test]
    fn squared_offsets_report_a_rule_at_the_point() {
        let mut out = [0.0; 3];
        assert!(!squared_offsets_from(&[1.0, 0.0, 4.0], &[0.0, 1.0, 2.0], 2.0, &mut out));
        assert_eq!(out, [5.0, 1.0, 4.0]);
        assert!(squared_offsets_from(&[1.0, 0.0, 4.0], &[0.0, 1.0, 2.0], 1.0, &mut out));
        let mut acc = [1.0, 2.0];
        add_squared_offsets(&mut acc, &[0.5, -1.0], 1.0);
        assert_eq!(acc, [1.25, 6.0]);
        squared_offsets(&[0.5, -1.0], 1.0, &mut acc);
        assert_eq!(acc, [0.25, 4.0]);
        let mut near = [true, true, false];
        keep_within(&[0.0, 0.5, 0.0], 0.1, 0.2, &mut near);
        assert_eq!(near, [true, false, false]);
    }

    #[test]
    fn lane_sums_add_every_element_once() {
        for m in 0..40 {
            let x: Vec<f64> = (0..m).map(|i| f64::from(1u32 << (i % 20))).collect();
            let y: Vec<f64> = (0..m).map(|i| f64::from(i as u32 + 1)).collect();
            assert_eq!(lane_sum(&x), x.iter().sum::<f64>(), "m = {m}");
            assert_eq!(lane_dot(&x, &y), x.iter().zip(&y).map(|(a, b)| a * b).sum::<f64>(), "m = {m}");
        }
    }

    #[test]
    fn lane_sums_keep_their_order_for_every_length() {
        // 1 + 1e16 - 1e16 depends on the order: lane 0 gets 1 and 1e16, lane 1 gets -1e16.
        let x = [1.0, -1e16, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1e16];
        assert_eq!(lane_sum(&x), (1.0 + 1e16) + -1e16);
    }
}

//! Properties of FIVE interpolation on random rule bases.
#![allow(clippy::needless_range_loop)] // index loops over (rule, dimension) read clearest here

use hfriq::fri::{Five, ScalingFunction, VagueDimension, VagueMode};
use proptest::prelude::*;

use crate::common;

const DIMS: usize = 3;

/// A scaling function through points on the 0.25 grid of [-2, 2].
fn scaling() -> impl Strategy<Value = ScalingFunction> {
    prop::collection::vec(0.2f64..3.0, 3)
        .prop_map(|s| ScalingFunction::new(vec![(-1.0, s[0]), (0.5, s[1]), (1.25, s[2])]).expect("valid scaling"))
}

fn five(mode: VagueMode, scalings: &[ScalingFunction]) -> Five {
    let dims = scalings
        .iter()
        .enumerate()
        .map(|(k, s)| VagueDimension::new(k, -2.0, 2.0, s.clone(), mode.clone()).expect("valid dimension"))
        .collect();
    Five::new(dims, DIMS as f64).expect("valid interpolator")
}

/// Rules as columns, with consequents.
fn rule_base(max_rules: usize) -> impl Strategy<Value = (Vec<Vec<f64>>, Vec<f64>)> {
    (2..max_rules).prop_flat_map(|m| {
        (
            prop::collection::vec(prop::collection::vec(-1.9f64..1.9, m), DIMS),
            prop::collection::vec(-1000.0f64..1000.0, m),
        )
    })
}

fn point() -> impl Strategy<Value = Vec<f64>> {
    prop::collection::vec(-1.9f64..1.9, DIMS)
}

proptest! {
    #![proptest_config(common::seeded(200))]

    #[test]
    fn conclusion_at_a_rule_is_its_consequent(s in prop::collection::vec(scaling(), DIMS), (cols, q) in rule_base(12), pick in 0usize..100) {
        let f = five(VagueMode::Exact, &s);
        let i = pick % q.len();
        let at: Vec<f64> = cols.iter().map(|c| c[i]).collect();
        let others_coincide = (0..q.len()).any(|j| j != i && cols.iter().all(|c| c[j] == c[i]));
        prop_assume!(!others_coincide);
        prop_assert_eq!(f.conclusion(&at, &cols, &q).unwrap(), q[i]);
    }

    #[test]
    fn conclusion_stays_within_the_consequents(s in prop::collection::vec(scaling(), DIMS), (cols, q) in rule_base(30), o in point()) {
        for mode in [VagueMode::Exact, VagueMode::Sampled { step: 0.05 }] {
            let f = five(mode, &s);
            let v = f.conclusion(&o, &cols, &q).unwrap();
            let lo = q.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = q.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            let slack = 1e-9 * (hi - lo).abs().max(1.0);
            prop_assert!(v >= lo - slack && v <= hi + slack, "{} outside [{}, {}]", v, lo, hi);
        }
    }

    #[test]
    fn normalised_weights_sum_to_one(s in prop::collection::vec(scaling(), DIMS), (cols, q) in rule_base(30), o in point()) {
        let f = five(VagueMode::Exact, &s);
        let g = f.gradient(&o, &cols, &q).unwrap();
        let sum: f64 = g.d_consequent.iter().sum();
        prop_assert!((sum - 1.0).abs() < 1e-12, "sum {}", sum);
        prop_assert!(g.d_consequent.iter().all(|&w| w >= 0.0));
    }

    #[test]
    fn derivatives_agree_with_central_differences(s in prop::collection::vec(scaling(), DIMS), (cols, q) in rule_base(8), o in point()) {
        let f = five(VagueMode::Exact, &s);
        // Keep every rule a little away from the observation, where Q is smooth.
        let far = (0..q.len()).all(|i| cols.iter().zip(&o).map(|(c, x)| (c[i] - x).powi(2)).sum::<f64>() > 0.01);
        prop_assume!(far);
        let g = f.gradient(&o, &cols, &q).unwrap();
        let rel = |a: f64, b: f64| (a - b).abs() / a.abs().max(b.abs()).max(1e-3);
        // Q is linear in each consequent: a unit step has no truncation error.
        for i in 0..q.len() {
            let (mut up, mut down) = (q.clone(), q.clone());
            up[i] += 1.0;
            down[i] -= 1.0;
            let fd = (f.conclusion(&o, &cols, &up).unwrap() - f.conclusion(&o, &cols, &down).unwrap()) / 2.0;
            prop_assert!(rel(g.d_consequent[i], fd) < 1e-6, "dq[{}]: {} vs {}", i, g.d_consequent[i], fd);
        }
        // Antecedents: Richardson-extrapolated central differences (error O(h^4)), away from
        // the scaling functions' breakpoints, where V is only once differentiable.
        let h = 1e-3;
        let central = |k: usize, i: usize, h: f64| {
            let (mut up, mut down) = (cols.clone(), cols.clone());
            up[k][i] += h;
            down[k][i] -= h;
            (f.conclusion(&o, &up, &q).unwrap() - f.conclusion(&o, &down, &q).unwrap()) / (2.0 * h)
        };
        for i in 0..q.len() {
            for k in 0..DIMS {
                if [-1.0, 0.5, 1.25].iter().any(|b: &f64| (cols[k][i] - b).abs() < 2.0 * h) {
                    continue;
                }
                let fd = (4.0 * central(k, i, h / 2.0) - central(k, i, h)) / 3.0;
                prop_assert!(rel(g.d_antecedent[k][i], fd) < 1e-6, "dx[{}][{}]: {} vs {}", k, i, g.d_antecedent[k][i], fd);
            }
        }
    }

    #[test]
    fn sampled_matches_exact_on_grid_points(s in prop::collection::vec(scaling(), DIMS), (cols, q) in rule_base(30), o in point()) {
        // Snap everything to the 0.25 grid, on which the scaling functions' breakpoints lie:
        // the trapezoid sums are then exact integrals.
        let snap = |x: f64| (x / 0.25).round() * 0.25;
        let cols: Vec<Vec<f64>> = cols.iter().map(|c| c.iter().map(|&x| snap(x)).collect()).collect();
        let o: Vec<f64> = o.iter().map(|&x| snap(x)).collect();
        let exact = five(VagueMode::Exact, &s).conclusion(&o, &cols, &q).unwrap();
        let sampled = five(VagueMode::Sampled { step: 0.25 }, &s).conclusion(&o, &cols, &q).unwrap();
        prop_assert!((exact - sampled).abs() <= 1e-9 * exact.abs().max(1.0), "{} vs {}", exact, sampled);
    }
}

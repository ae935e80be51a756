//! The expert bases of Table 1 drawn from a correct one: a fragment, a partially wrong base,
//! and a random base. Each draw takes its own named random stream.

use crate::rules::{Dimension, ExpertBase, ExpertRule};

/// The most rules a draw makes (`hfriq experts random --count`): far beyond any expert base,
/// and small enough to hold.
pub const MAX_DRAWN_RULES: usize = 100_000;
use rand::RngExt;
use rand_pcg::Pcg64;

/// `count` rules of `base` drawn without replacement, in their original order (case b).
pub fn fragment(base: &ExpertBase, count: usize, rng: &mut Pcg64) -> ExpertBase {
    let mut picked = rand::seq::index::sample(rng, base.rules.len(), count.min(base.rules.len())).into_vec();
    picked.sort_unstable();
    ExpertBase {
        rules: picked.into_iter().map(|i| base.rules[i].clone()).collect(),
        allow_conflicts: base.allow_conflicts,
    }
}

/// `base` with the actions of `count` rules (drawn without replacement) changed to another
/// action of `actions`, drawn uniformly (case c).
pub fn partial(base: &ExpertBase, count: usize, actions: &[f64], rng: &mut Pcg64) -> ExpertBase {
    let mut out = base.clone();
    let n = base.rules.len();
    for i in rand::seq::index::sample(rng, n, count.min(n)) {
        let others: Vec<f64> = actions.iter().copied().filter(|&a| a != out.rules[i].action).collect();
        if !others.is_empty() {
            out.rules[i].action = others[rng.random_range(0..others.len())];
        }
    }
    out
}

/// `count` rules with random states and actions (case d): each state coordinate one of the
/// dimension's terms (uniform in its range when it has none), the action uniform over
/// `actions`.
pub fn random_base(count: usize, dimensions: &[Dimension], actions: &[f64], rng: &mut Pcg64) -> ExpertBase {
    let states = &dimensions[..dimensions.len() - 1];
    let rules = (0..count)
        .map(|_| ExpertRule {
            state: states
                .iter()
                .map(|d| {
                    if d.terms.is_empty() {
                        rng.random_range(d.lo..=d.hi)
                    } else {
                        d.terms[rng.random_range(0..d.terms.len())].value
                    }
                })
                .collect(),
            action: actions[rng.random_range(0..actions.len())],
            line: 0,
        })
        .collect();
    ExpertBase { rules, allow_conflicts: true }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::seeds::stream;

    fn correct() -> ExpertBase {
        let rules =
            (0..17).map(|i| ExpertRule { state: vec![i as f64 / 10.0 - 1.0], action: 1.0, line: i + 1 }).collect();
        ExpertBase { rules, allow_conflicts: false }
    }

    #[test]
    fn fragment_draws_distinct_rules_in_order() {
        let f = fragment(&correct(), 10, &mut stream(3, "experts-fragment"));
        assert_eq!(f.rules.len(), 10);
        assert!(f.rules.windows(2).all(|w| w[0].line < w[1].line));
        assert_eq!(f, fragment(&correct(), 10, &mut stream(3, "experts-fragment")), "same seed, same draw");
    }

    #[test]
    fn partial_changes_exactly_count_actions() {
        let p = partial(&correct(), 6, &[-1.0, 0.0, 1.0], &mut stream(3, "experts-partial"));
        let changed = p.rules.iter().zip(&correct().rules).filter(|(a, b)| a.action != b.action).count();
        assert_eq!(changed, 6);
    }

    #[test]
    fn random_base_uses_terms_and_actions() {
        let dims =
            [Dimension::new("x", -1.0, 1.0).with_terms(&["L", "R"], &[-0.5, 0.5]), Dimension::new("a", -1.0, 1.0)];
        let r = random_base(17, &dims, &[-1.0, 1.0], &mut stream(1, "experts-random"));
        assert_eq!(r.rules.len(), 17);
        assert!(r.rules.iter().all(|x| (x.state[0] == -0.5 || x.state[0] == 0.5) && x.action.abs() == 1.0));
    }
}

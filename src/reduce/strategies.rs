use crate::env::Environment;
use crate::learn::{FriqConfig, QFunction, evaluate_greedy};
use crate::rules::{RuleBase, RuleId, RuleKind};
use crate::run::{EpisodeOutcome, LearnError};
use serde::{Deserialize, Serialize};

/// The order in which rules are tried for removal.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Strategy {
    /// One rule at a time, smallest |q| first.
    SmallestQ,
    /// One rule at a time, largest |q| first.
    LargestQ,
    /// Try to remove a whole group; when that fails, its two halves, recursively, down to
    /// single rules (starting from the halves of the whole base).
    HalfGroup,
    /// Agglomerative (average-linkage) clustering of the rules in range-normalised antecedent
    /// space; the fewest clusters whose representatives (the member nearest to each cluster's
    /// mean) pass the test. Corner rules are kept.
    Cluster,
}

/// When a reduced base is good enough.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Acceptance {
    /// The greedy episode succeeds (as the environment counts success) with total reward at
    /// least the unreduced base's minus the tolerance.
    NoWorseThan,
    /// The reference framework's test: the episode succeeds, its reward is above the stop
    /// test's `convergence.min_reward` (Mountain car: -5000), its steps are no more than the
    /// unreduced base's, and |reward change| is at most the tolerance.
    Reference,
}

/// The default reward tolerance as a share of [`crate::env::EnvSpec::reward_scale`]: the
/// reference's 1500 on Mountain car's 10 000.
pub const DEFAULT_TOLERANCE_SHARE: f64 = 0.15;

/// Reduction parameters.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ReductionParams {
    /// Removal order.
    pub strategy: Strategy,
    /// Reward tolerance (by default [`DEFAULT_TOLERANCE_SHARE`] of the environment's reward
    /// scale: Mountain car 1500).
    pub tolerance: f64,
    /// Acceptance test.
    pub acceptance: Acceptance,
    /// Whether corner rules may be removed too.
    pub remove_corners: bool,
}

/// What a reduction did.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ReductionReport {
    /// Rules before.
    pub rules_before: usize,
    /// Rules after.
    pub rules_after: usize,
    /// Greedy episode of the unreduced base.
    pub before: EpisodeOutcome,
    /// Greedy episode of the reduced base.
    pub after: EpisodeOutcome,
    /// Evaluation episodes run.
    pub evaluations: usize,
    /// Share of probe states where the reduced base's greedy action is the unreduced one's.
    pub policy_agreement: f64,
}

struct Evaluator<'a> {
    env: &'a mut dyn Environment,
    config: &'a FriqConfig,
    baseline: EpisodeOutcome,
    params: ReductionParams,
    evaluations: usize,
    progress: &'a mut dyn FnMut(usize),
}

impl Evaluator<'_> {
    fn outcome(&mut self, base: &RuleBase) -> Result<EpisodeOutcome, LearnError> {
        self.evaluations += 1;
        (self.progress)(self.evaluations);
        if base.is_empty() {
            return Ok(EpisodeOutcome {
                steps: 0,
                reward: f64::NEG_INFINITY,
                terminated: false,
                truncated: false,
                reached_goal: false,
                succeeded: false,
            });
        }
        let mut q = QFunction::new(base.clone(), self.config.five().clone())?;
        evaluate_greedy(self.env, self.config, &mut q, 0)
    }

    fn accepts(&mut self, base: &RuleBase) -> Result<bool, LearnError> {
        let o = self.outcome(base)?;
        let b = self.baseline;
        let t = self.params.tolerance;
        let min_reward = self.config.params().convergence.min_reward();
        Ok(o.succeeded
            && match self.params.acceptance {
                Acceptance::NoWorseThan => o.reward >= b.reward - t,
                Acceptance::Reference => {
                    o.reward > min_reward && o.steps <= b.steps && (o.reward - b.reward).abs() <= t
                }
            })
    }
}

/// Reduce `base` with learning off, evaluating each candidate by a greedy episode in `env`;
/// `progress` hears the number of evaluations so far.
///
/// # Errors
/// [`LearnError`] when an evaluation episode fails (a rule outside a universe).
pub fn reduce(
    base: &RuleBase,
    config: &FriqConfig,
    env: &mut dyn Environment,
    params: ReductionParams,
    progress: &mut dyn FnMut(usize),
) -> Result<(RuleBase, ReductionReport), LearnError> {
    let mut eval = Evaluator {
        env,
        config,
        baseline: EpisodeOutcome {
            steps: 0,
            reward: 0.0,
            terminated: false,
            truncated: false,
            reached_goal: false,
            succeeded: false,
        },
        params,
        evaluations: 0,
        progress,
    };
    eval.baseline = eval.outcome(base)?;
    let removable: Vec<RuleId> = (0..base.len())
        .filter(|&i| params.remove_corners || base.kind(i) != RuleKind::Corner)
        .map(|i| base.id(i))
        .collect();
    let reduced = match params.strategy {
        Strategy::SmallestQ | Strategy::LargestQ => {
            let mut order = removable;
            let abs_q = |id: &RuleId| base.index_of(*id).map_or(0.0, |i| base.q(i).abs());
            order.sort_by(|a, b| abs_q(a).total_cmp(&abs_q(b)));
            if params.strategy == Strategy::LargestQ {
                order.reverse();
            }
            one_at_a_time(base.clone(), &order, &mut eval)?
        }
        Strategy::HalfGroup => {
            let mut current = base.clone();
            let mid = removable.len() / 2;
            for half in [&removable[..mid], &removable[mid..]] {
                current = half_group(current, half, &mut eval)?;
            }
            current
        }
        Strategy::Cluster => cluster(base, &removable, &mut eval)?,
    };
    let after = eval.outcome(&reduced)?;
    let report = ReductionReport {
        rules_before: base.len(),
        rules_after: reduced.len(),
        before: eval.baseline,
        after,
        evaluations: eval.evaluations,
        policy_agreement: super::policy_agreement(base, &reduced, config, &eval.env.spec().actions.clone())?,
    };
    Ok((reduced, report))
}

fn without(base: &RuleBase, ids: &[RuleId]) -> RuleBase {
    let mut out = base.clone();
    for id in ids {
        if let Some(i) = out.index_of(*id) {
            out.remove(i);
        }
    }
    out
}

fn one_at_a_time(mut current: RuleBase, order: &[RuleId], eval: &mut Evaluator<'_>) -> Result<RuleBase, LearnError> {
    for &id in order {
        let candidate = without(&current, &[id]);
        if eval.accepts(&candidate)? {
            current = candidate;
        }
    }
    Ok(current)
}

fn half_group(current: RuleBase, group: &[RuleId], eval: &mut Evaluator<'_>) -> Result<RuleBase, LearnError> {
    if group.is_empty() {
        return Ok(current);
    }
    let candidate = without(&current, group);
    if eval.accepts(&candidate)? {
        return Ok(candidate);
    }
    if group.len() == 1 {
        return Ok(current);
    }
    let mid = group.len() / 2;
    let current = half_group(current, &group[..mid], eval)?;
    half_group(current, &group[mid..], eval)
}

/// Agglomerative clustering, cut at increasing cluster counts until the representatives pass.
fn cluster(base: &RuleBase, removable: &[RuleId], eval: &mut Evaluator<'_>) -> Result<RuleBase, LearnError> {
    let dims = base.dimensions();
    let points: Vec<Vec<f64>> = removable
        .iter()
        .filter_map(|id| base.index_of(*id))
        .map(|i| (0..dims.len()).map(|k| (base.coordinate(i, k) - dims[k].lo) / dims[k].length()).collect())
        .collect();
    // Rules of different actions never share a cluster: the last coordinate is the action.
    let merges = average_linkage(&points, dims.len() - 1);
    let n = points.len();
    for k in n.saturating_sub(merges.len()).max(1)..=n {
        let clusters = cut(n, &merges, k);
        let keep: Vec<RuleId> = clusters.iter().map(|members| removable[representative(&points, members)]).collect();
        let drop: Vec<RuleId> = removable.iter().copied().filter(|id| !keep.contains(id)).collect();
        let candidate = without(base, &drop);
        if eval.accepts(&candidate)? {
            return Ok(candidate);
        }
    }
    Ok(base.clone())
}

fn distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y) * (x - y)).sum::<f64>().sqrt()
}

/// The merge sequence of average-linkage clustering: pairs of cluster ids, where cluster
/// `n + j` is the one made by merge `j`. Ties go to the lowest pair, so it is deterministic.
fn average_linkage(points: &[Vec<f64>], separate_by: usize) -> Vec<(usize, usize)> {
    let n = points.len();
    let mut members: Vec<Option<Vec<usize>>> = (0..n).map(|i| Some(vec![i])).collect();
    let mut merges = Vec::new();
    while members.iter().filter(|m| m.is_some()).count() > 1 {
        let alive: Vec<usize> = (0..members.len()).filter(|&c| members[c].is_some()).collect();
        let mut best = (f64::INFINITY, usize::MAX, usize::MAX);
        for (x, &a) in alive.iter().enumerate() {
            for &b in &alive[x + 1..] {
                let (ma, mb) = (members[a].as_deref().unwrap_or(&[]), members[b].as_deref().unwrap_or(&[]));
                // Clusters of different actions never merge.
                if ma.is_empty() || mb.is_empty() || points[ma[0]][separate_by] != points[mb[0]][separate_by] {
                    continue;
                }
                let total: f64 = ma
                    .iter()
                    .flat_map(|&i| mb.iter().map(move |&j| (i, j)))
                    .map(|(i, j)| distance(&points[i], &points[j]))
                    .sum();
                let d = total / (ma.len() * mb.len()) as f64;
                if d < best.0 {
                    best = (d, a, b);
                }
            }
        }
        let (_, a, b) = best;
        if a == usize::MAX {
            break; // only clusters of different actions are left
        }
        let mut joined = members[a].take().unwrap_or_default();
        joined.extend(members[b].take().unwrap_or_default());
        members.push(Some(joined));
        merges.push((a, b));
    }
    merges
}

/// The `k` clusters left after the first `n - k` merges, each as its member indices.
fn cut(n: usize, merges: &[(usize, usize)], k: usize) -> Vec<Vec<usize>> {
    let mut members: Vec<Option<Vec<usize>>> = (0..n).map(|i| Some(vec![i])).collect();
    for &(a, b) in merges.iter().take(n.saturating_sub(k)) {
        let mut joined = members[a].take().unwrap_or_default();
        joined.extend(members[b].take().unwrap_or_default());
        members.push(Some(joined));
    }
    members.into_iter().flatten().collect()
}

/// The member nearest to the cluster's mean (the first on a tie).
fn representative(points: &[Vec<f64>], members: &[usize]) -> usize {
    let dims = points.first().map_or(0, Vec::len);
    let mean: Vec<f64> =
        (0..dims).map(|k| members.iter().map(|&i| points[i][k]).sum::<f64>() / members.len() as f64).collect();
    members
        .iter()
        .copied()
        .min_by(|&a, &b| distance(&points[a], &mean).total_cmp(&distance(&points[b], &mean)))
        .unwrap_or(0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn average_linkage_joins_the_nearest_first() {
        let points = vec![vec![0.0, 0.0], vec![0.1, 0.0], vec![1.0, 0.0], vec![1.05, 0.0], vec![1.0, 1.0]];
        let merges = average_linkage(&points, 1);
        assert_eq!(merges.len(), 3, "the rule of the other action stays apart");
        assert_eq!(merges[0], (2, 3));
        assert_eq!(merges[1], (0, 1));
        let two = cut(5, &merges, 3);
        assert_eq!(two, vec![vec![4], vec![2, 3], vec![0, 1]]);
        assert_eq!(representative(&points, &[0, 1]), 0);
    }
}

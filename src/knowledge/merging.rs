use super::MergingParams;
use super::RuleEditor;
use crate::fri::FriError;
use crate::rules::{MergeRecord, RuleKind};

/// Which rule of a close pair survives a merge, and how (paper eq. 28).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum MergeType {
    /// The two become one rule of `kind` at their mean antecedent and mean consequent; the
    /// survivor keeps its id. `first_survives` says which of the pair (as asked) it is.
    Average {
        /// The merged rule's kind.
        kind: RuleKind,
        /// Whether the first rule of the pair survives.
        first_survives: bool,
    },
    /// A corner absorbs a learned rule and stays as it is.
    Absorb {
        /// Whether the first rule of the pair (the corner) survives.
        first_survives: bool,
    },
}

/// Eq. 28: learned + learned → learned (the older id stays); expert + learned → expert (the
/// expert stays); expert + expert → expert (the older id); corner + learned → the corner,
/// unchanged; corner + expert and corner + corner → no merge. `first_older` says whether the
/// first rule has the smaller id.
///
/// # Examples
/// ```
/// use hfriq::knowledge::{merge_type, MergeType};
/// use hfriq::rules::RuleKind::*;
/// assert_eq!(merge_type(Learned, Expert, true), Some(MergeType::Average { kind: Expert, first_survives: false }));
/// assert_eq!(merge_type(Corner, Expert, true), None);
/// ```
pub fn merge_type(first: RuleKind, second: RuleKind, first_older: bool) -> Option<MergeType> {
    use RuleKind::{Corner, Expert, Learned};
    match (first, second) {
        (Learned, Learned) => Some(MergeType::Average { kind: Learned, first_survives: first_older }),
        (Expert, Expert) => Some(MergeType::Average { kind: Expert, first_survives: first_older }),
        (Expert, Learned) => Some(MergeType::Average { kind: Expert, first_survives: true }),
        (Learned, Expert) => Some(MergeType::Average { kind: Expert, first_survives: false }),
        (Corner, Learned) => Some(MergeType::Absorb { first_survives: true }),
        (Learned, Corner) => Some(MergeType::Absorb { first_survives: false }),
        (Corner, _) | (_, Corner) => None,
    }
}

// The merge of `DistanceMerging::merge`, documented there.
fn merge_close<E: RuleEditor + ?Sized>(
    q: &mut E,
    candidates: &[usize],
    params: &MergingParams,
    episode: usize,
    step: usize,
) -> Result<Vec<usize>, FriError> {
    let thresholds: Vec<f64> = q.base().dimensions().iter().zip(&params.rates).map(|(d, r)| d.length() / r).collect();
    let mut pending: Vec<_> = candidates.iter().map(|&i| q.base().id(i)).collect();
    let mut removed = Vec::new();
    while let Some(id) = pending.pop() {
        let Some(c) = q.base().index_of(id) else { continue };
        let consequents = q.base().consequents();
        let (lo, hi) = consequents.iter().fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &x| (a.min(x), b.max(x)));
        let q_threshold = (hi - lo) / params.q_rate;
        let base = q.base();
        let close = (0..base.len()).find(|&p| {
            p != c
                && (base.q(p) - base.q(c)).abs() < q_threshold
                && thresholds
                    .iter()
                    .enumerate()
                    .all(|(k, &t)| (base.coordinate(p, k) - base.coordinate(c, k)).abs() < t)
                && merge_type(base.kind(c), base.kind(p), base.id(c) < base.id(p)).is_some()
        });
        let Some(p) = close else { continue };
        let Some(kind) = merge_type(base.kind(c), base.kind(p), base.id(c) < base.id(p)) else { continue };
        let (survivor, gone) = match kind {
            MergeType::Average { first_survives, .. } | MergeType::Absorb { first_survives } => {
                if first_survives {
                    (c, p)
                } else {
                    (p, c)
                }
            }
        };
        if let MergeType::Average { kind, .. } = kind {
            let n = base.dimensions().len();
            let mean: Vec<f64> = (0..n).map(|k| (base.coordinate(c, k) + base.coordinate(p, k)) / 2.0).collect();
            let q_mean = (base.q(c) + base.q(p)) / 2.0;
            for (k, x) in mean.into_iter().enumerate() {
                q.set_coordinate(survivor, k, x)?;
            }
            q.set_q(survivor, q_mean);
            q.set_kind(survivor, kind);
        }
        let survivor_id = q.base().id(survivor);
        let absorbed = q.remove(gone);
        q.record_merge(MergeRecord { episode, step, survivor: survivor_id, absorbed });
        removed.push(gone);
        // The merged rule may now be close to another.
        pending.push(survivor_id);
    }
    Ok(removed)
}

/// Merging of close rules as one part of the learning step (paper 3.2), built once from its
/// parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct DistanceMerging {
    params: MergingParams,
}

impl DistanceMerging {
    /// Merging with `params` (checked by the learner's parameters).
    pub fn new(params: MergingParams) -> Self {
        Self { params }
    }

    /// Its parameters.
    pub fn params(&self) -> &MergingParams {
        &self.params
    }

    /// Merge every rule of `candidates` (indices) with the rules close to it (paper eq. 24): close
    /// in every antecedent dimension (`|Δx_k| < length_k / rate_k`) and in q
    /// (`|Δq| < (max q − min q) / q_rate`). Each merge is recorded in the rule base's merge log
    /// with `episode` and `step`. Returns the indices removed, each as it was at its removal.
    ///
    /// # Errors
    /// [`FriError`] when a merged antecedent cannot be scaled (cannot happen inside the ranges).
    pub fn merge<E: RuleEditor + ?Sized>(
        &self,
        q: &mut E,
        candidates: &[usize],
        episode: usize,
        step: usize,
    ) -> Result<Vec<usize>, FriError> {
        merge_close(q, candidates, &self.params, episode, step)
    }
}

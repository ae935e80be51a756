use super::{Rule, RuleId};
use serde::{Deserialize, Serialize};

/// One merge of two close rules (paper 3.2): `absorbed` went into `survivor`, at a step of
/// learning. The absorbed rule is kept whole, so the validation report can say where an
/// injected expert rule went and what it looked like.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MergeRecord {
    /// Episode of the merge (1-based).
    pub episode: usize,
    /// Step within the episode (1-based).
    pub step: usize,
    /// The rule that stayed.
    pub survivor: RuleId,
    /// The rule that went, as it was just before the merge.
    pub absorbed: Rule,
}

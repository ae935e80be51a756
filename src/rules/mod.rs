//! Rules and the rule base (SPEC §2): unique ids that are never reused, a kind, an antecedent
//! point (states, then the action), a consequent; the corner rules of eq. 3; the versioned
//! rule-base file format and a humanised display.

mod base;
mod dimension;
mod errors;
mod expert_file;
mod format;
mod lineage;
mod rule;
mod table;

pub use base::RuleBase;
pub use dimension::{Dimension, Term};
pub use errors::RuleError;
pub use expert_file::{
    ExpertBase, ExpertFileError, ExpertRule, ExpertSchema, load_expert_rules, parse_expert_rules, render_expert_rules,
};
pub use format::{FORMAT_NAME, FORMAT_VERSION, load_rule_base, parse_rule_base, rule_base_to_json, save_rule_base};
pub use lineage::MergeRecord;
pub use rule::{Rule, RuleId, RuleKind};
pub use table::{render_csv, render_table};

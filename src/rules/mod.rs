//! Rules and the rule base (docs/design.md §2.1): unique ids that are never reused, a kind, an antecedent
//! point (states, then the action), a consequent; the corner rules of eq. 3; the versioned
//! rule-base file format and a humanised display.

mod advice;
mod base;
mod dimension;
mod errors;
mod expert_file;
mod format;
mod lineage;
mod rule;
mod table;

pub use advice::ExpertAdvice;
pub use base::{MAX_CORNER_DIMENSIONS, RuleBase};
pub use dimension::{Dimension, Term};
pub use errors::RuleError;
pub use expert_file::{
    ExpertBase, ExpertFileError, ExpertRule, ExpertSchema, load_expert_rules, parse_expert_rules, read_expert_rules,
    render_expert_rules,
};
pub use format::{
    FORMAT_NAME, FORMAT_VERSION, ZIP_ENTRY, load_rule_base, load_rule_base_with_rules, parse_rule_base, read_rule_base,
    rule_base_to_json, save_rule_base,
};
pub use lineage::{MergeRecord, TaughtExpert};
pub use rule::{Rule, RuleId, RuleKind};
pub use table::{render_csv, render_table};

/// `bytes` as UTF-8 text, or the line and column (1-based) of the first byte that is not.
fn utf8_text(bytes: &[u8]) -> Result<&str, (usize, usize)> {
    // A byte-order mark, as some editors write it, is not part of the text.
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF").unwrap_or(bytes);
    std::str::from_utf8(bytes).map_err(|e| {
        let prefix = &bytes[..e.valid_up_to()];
        let line = prefix.iter().filter(|&&b| b == b'\n').count() + 1;
        let column = prefix.iter().rev().take_while(|&&b| b != b'\n').count() + 1;
        (line, column)
    })
}

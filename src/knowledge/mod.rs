//! Expert knowledge (HFRIQ) and its optimisation: injecting state → action rules as Q rules,
//! drawing the expert bases of the paper's run cases, gradient tuning of the rules near the
//! observation (paper 3.1), merging of close rules with the rule-type algebra of eq. 28
//! (paper 3.2), and the validation report that says what became of each injected rule.

mod editor;
mod expert_bases;
mod hyperparams;
mod injection;
mod merging;
mod oracle;
mod pruning;
mod report;
mod tuning;

pub use editor::RuleEditor;
pub use expert_bases::{MAX_DRAWN_RULES, fragment, partial, random_base};
pub use hyperparams::{
    AdviceBootstrap, AdviceParams, ExpertPlacement, ExpertReach, InjectionParams, MergingParams, ParamError,
    PruningParams, TunedConsequents, TuningParams,
};
pub use injection::{advise, inject, inject_with, teach};
pub use merging::{DistanceMerging, MergeType, merge_type};
pub use oracle::{Judgement, MountainCarOracle, ORACLE_GRID, judge_mountain_car};
pub use pruning::{prune_redundant, prune_to_policy};
pub use report::{
    ExpertFate, Fate, FateCounts, Lacking, MOVED_RATE, fate_counts, report_csv, report_markdown, report_summary,
    validation_report,
};
pub use tuning::GradientTuning;

//! Experiments: self-contained run specs, seeded by a documented derivation, run by any
//! executor (rayon here; a Slurm array or Ray through `plan` / `run --shard` / `collect`),
//! summarised with honest statistics, tables and plots.
//!
//! A [`RunSpec`] holds everything a run needs (environment, full parameters, the expert
//! rules drawn for it, its seed), and [`run_spec`] is a pure function of it: the same spec
//! gives the same [`RunResult`] on any machine, thread count or shard.

mod compare;
mod curves;
mod errors;
mod executor;
mod manifest;
mod outputs;
mod runs_file;
mod spec;
mod sweep;
mod table1;
mod tables;

pub use compare::{
    COMPARE_LEARNERS, ComparisonRow, comparison_csv, comparison_markdown, comparison_rows, plan_compare,
};
pub use curves::{COMPARISON_CURVES, COMPARISON_TITLE, comparison_curves_of, learning_curves_of, learning_curves_svg};
pub use errors::ExperimentError;
pub use executor::{Execution, MAX_RUNS, execute, execute_until, repeated_run, useful_jobs};
pub use manifest::{
    Manifest, PlannedRun, Shard, TABLE1_SEED_DERIVATION, Table1Settings, case_order, collect_results, utc_timestamp,
};
pub use outputs::write_outputs;
pub use runs_file::{
    RUNS_FILE, RunsAppender, prepare_folder, read_jsonl, read_jsonl_checked, read_jsonl_numbered, read_runs,
    write_finished,
};
pub(crate) use spec::settle;
pub use spec::{LearnerParams, PlannedExpert, RunResult, RunSpec, run_spec, run_spec_until};
pub use sweep::{SweepSpec, plan_sweep};
pub use table1::{
    CorrectBase, PAPER_TABLE1, TABLE1_CASES, TABLE1_ENV, Table1Presets, Table1Request, plan_table1, run_seed,
    table1_correct_name,
};
pub use tables::{CaseRow, case_rows, table_csv, table_markdown};

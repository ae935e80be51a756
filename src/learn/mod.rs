//! FRIQ-learning: Q-learning whose Q-function is a sparse fuzzy rule base interpolated by FIVE.
//!
//! - [`FriqParams`] (unchecked, serialisable) turn into a validated [`FriqConfig`] by
//!   [`FriqParams::check`]; [`crate::registry`] gives the named configurations, and
//!   [`FriqParams::set`] changes one by name.
//! - [`QFunction`] keeps a [`crate::rules::RuleBase`] and its scaled coordinates in step.
//! - [`FriqLearner`] is one learner step (`step/`): the TD error handed to its parts, an
//!   [`InsertionTest`], a [`ConsequentStep`] and the optional tuning and merging. It plugs
//!   into [`crate::run::Trainer`]; FRIQ, HFRIQ and the optimised HFRIQ differ only in
//!   configuration and initial rule base.
//! - [`RunBuilder`] makes a FRIQ run (expert rules injected or taught, a rule base to start
//!   from); [`Checkpoint`] and [`RunFolder`] keep it on disk, resumable.

mod builder;
mod checkpoint;
mod greedy;
mod hyperparams;
mod qfunction;
mod run_folder;
mod settings;
mod step;
mod trainer;

pub use builder::RunBuilder;
pub use checkpoint::{CHECKPOINT_FORMAT, CHECKPOINT_VERSION, Checkpoint, RunState};
pub(crate) use greedy::Greedy;
pub use greedy::evaluate_greedy;
pub use hyperparams::{
    ConsequentUpdate, EpisodeParams, FriqConfig, FriqParams, Insertion, InsertionParams, InterpolationParams,
    OptimisedGroups, RuleBaseParams, UniverseParams, UpdateParams,
};
pub use qfunction::{Evaluation, QFunction, Shift, Weights};
pub use run_folder::{CHECKPOINT_FILE, RUN_FILES, ResumedRun, RunFolder};
pub use settings::{in_json_terms, parse_setting};
pub use step::{
    ConsequentStep, DistanceInsertion, EligibilityTraces, FriqLearner, GridInsertion, InsertionTest, NearGridInsertion,
    NewRule, StepReport, TermsInsertion, UpdateLimit, snap_to_terms,
};
pub use trainer::TrainerState;

//! FRIQ-learning: Q-learning whose Q-function is a sparse fuzzy rule base interpolated by FIVE.
//!
//! - [`FriqParams`] (unchecked, serialisable) turn into a validated [`FriqConfig`] by
//!   [`FriqParams::check`]; [`crate::registry`] gives the named configurations, and
//!   [`FriqParams::set`] changes one by name.
//! - [`QFunction`] keeps a [`crate::rules::RuleBase`] and its scaled coordinates in step.
//! - [`FriqLearner`] is one learner step (`step/`): the TD error handed to its parts, an
//!   [`InsertionTest`], a [`ConsequentStep`] and the optional tuning and merging.
//! - [`Trainer`] runs episodes of any [`Learner`] with any [`crate::env::Environment`], asks
//!   the stop test after each, and tells [`Observer`]s what happened: FRIQ, HFRIQ and the
//!   optimised HFRIQ differ only in configuration and initial rule base, and the tile-coding
//!   baseline ([`crate::baseline::TileSarsa`]) plugs into the same loop.

mod checkpoint;
mod episode;
mod errors;
mod evaluation;
mod grid;
mod hyperparams;
mod learner;
mod observer;
mod qfunction;
mod run;
mod run_folder;
mod settings;
mod step;
mod trainer;
mod training_loop;

pub use checkpoint::{CHECKPOINT_FORMAT, CHECKPOINT_VERSION, Checkpoint, RunState};
pub(crate) use episode::Agent;
pub use episode::{EpisodeOutcome, EpisodeProtocol, evaluate_greedy};
pub use errors::{LearnError, check_interrupt};
pub(crate) use evaluation::evaluate_on_fresh_seeds;
pub use evaluation::{GreedyEvaluation, evaluation_seed};
pub use grid::{GridQuantiser, ObservationGrid};
pub use hyperparams::{
    ConsequentUpdate, Convergence, EpisodeParams, FriqConfig, FriqParams, GridParams, Insertion, InsertionParams,
    InterpolationParams, OptimisedGroups, Quantisation, RuleBaseParams, UniverseParams, UpdateParams,
};
pub use learner::Learner;
pub use observer::{EpisodeRecord, JsonlObserver, Observer, RunSummary};
pub use qfunction::{Evaluation, QFunction, Shift, Weights};
pub use run::RunBuilder;
pub use run_folder::{CHECKPOINT_FILE, RUN_FILES, ResumedRun, RunFolder};
pub use settings::parse_setting;
pub use step::{
    ConsequentStep, DistanceInsertion, EligibilityTraces, FriqLearner, GridInsertion, InsertionTest, NewRule,
    StepReport, TermsInsertion, UpdateLimit, snap_to_terms,
};
pub use trainer::{Trainer, TrainerState};
pub use training_loop::{EndReason, Flow, RunOutcome};

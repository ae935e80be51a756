//! The run machinery every learner shares: the [`Learner`] trait it implements, the
//! [`Trainer`] that runs it episode by episode (the episode protocol, the stop test and its
//! greedy check on fresh seeds, interrupts, why a run stopped), and what a run tells its
//! [`Observer`]s. FRIQ ([`crate::learn::FriqLearner`]) and tile-coding Sarsa(λ)
//! ([`crate::baseline::TileSarsa`]) plug into it, as argmin's solvers into its executor.

mod convergence;
mod episode;
mod errors;
mod evaluation;
mod grid;
mod learner;
mod observer;
mod trainer;
mod training_loop;

pub use convergence::Convergence;
pub(crate) use episode::{Agent, play_episode};
pub use episode::{EpisodeOutcome, EpisodeProtocol};
pub use errors::{LearnError, check_interrupt, short_numbers};
pub(crate) use evaluation::evaluate_on_fresh_seeds;
pub use evaluation::{GreedyEvaluation, evaluation_seed};
pub use grid::{GridParams, GridQuantiser, ObservationGrid, Quantisation};
pub use learner::Learner;
pub use observer::{EpisodeRecord, JsonlObserver, Observer, RunSummary};
pub use trainer::Trainer;
pub use training_loop::{EndReason, Flow, RunOutcome};

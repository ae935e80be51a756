//! # hfriq
//!
//! Fuzzy-rule-interpolation-based Q-learning (FRIQ-learning) and its heuristically accelerated
//! form with expert knowledge (HFRIQ-learning), after Tompa and Kovács, "Knowledge Base
//! Optimization of the HFRIQ-Learning".
//!
//! The crate is laid out by room:
//! - [`fri`]: FIVE interpolation (vague environment, scaled distance, Shepard conclusion).
//! - [`rules`]: rules with unique ids, the rule base, corner rules, file formats.
//! - [`env`]: the [`env::Environment`] trait and the environments.
//! - [`learn`]: parameters and presets, the Q-function, the learner step, the trainer.

#![warn(missing_docs)]

pub mod cli;
pub mod env;
pub mod experiment;
pub mod fri;
pub mod knowledge;
pub mod learn;
pub mod reduce;
pub mod rules;
pub mod seeds;

mod atomic;
pub use atomic::write_atomic;

//! The learner an RL user would pick instead of FRIQ on the Gymnasium tasks: linear
//! Sarsa(λ) over tile coding (Sutton and Barto's classic), run by the same episode protocol,
//! seeding and stop test as FRIQ so that a comparison differs only in the learner.
//!
//! - [`TileSarsaParams`] (unchecked, serialisable) turn into [`TileSarsaConfig`] by
//!   [`TileSarsaParams::check`]; [`crate::registry::baseline`] gives each environment's.
//! - [`TileCoder`]: `tiles3`'s offset tilings and index table.
//! - [`TileSarsa`]: the learner; [`TileSarsaTrainer`] runs its episodes.

mod hyperparams;
mod sarsa;
mod tile_coder;
mod trainer;

pub use hyperparams::{TileSarsaConfig, TileSarsaParams};
pub use sarsa::TileSarsa;
pub use tile_coder::TileCoder;
pub use trainer::TileSarsaTrainer;

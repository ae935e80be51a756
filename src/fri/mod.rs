//! FIVE: fuzzy rule interpolation based on the vague environment (paper eq. 7–8, docs/design.md §1).
//!
//! This room knows nothing of learning: it turns per-dimension scaling functions into a vague
//! environment (the primitive `V_k` of each scaling function), measures scaled distances, and
//! draws the Shepard conclusion, its normalised weights and its gradient over a set of rule
//! points handed in as columns. It also keeps, for the Q-function above it, what it computed
//! for the states it was asked about (`state_cache`). The SIMD arithmetic (`kernels`) is its
//! own; rooms above reach it through [`Five`] and the two column operations of `columns`.

mod columns;
mod errors;
mod kernels;
mod scaling;
mod shepard;
pub(crate) mod state_cache;
mod vague;

pub use columns::{shift_by_weight, within_box};
pub use errors::FriError;
pub use scaling::ScalingFunction;
pub use shepard::{Conclusion, Five, Gradient};
pub use vague::{VagueDimension, VagueMode};

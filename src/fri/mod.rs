//! FIVE: fuzzy rule interpolation based on the vague environment (paper eq. 7–8, SPEC §1).
//!
//! This room knows nothing of learning: it turns per-dimension scaling functions into a vague
//! environment (the primitive `V_k` of each scaling function), measures scaled distances, and
//! draws the Shepard conclusion, its normalised weights and its gradient over a set of rule
//! points handed in as columns.

mod errors;
pub mod kernels;
mod scaling;
mod shepard;
mod vague;

pub use errors::FriError;
pub use scaling::ScalingFunction;
pub use shepard::{Conclusion, Five, Gradient};
pub use vague::{VagueDimension, VagueMode};

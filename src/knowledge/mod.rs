//! Expert knowledge (HFRIQ): injecting state → action rules as Q rules, and drawing the
//! expert bases of the paper's run cases.

mod expert_bases;
mod injection;

pub use expert_bases::{fragment, partial, random_base};
pub use injection::inject;

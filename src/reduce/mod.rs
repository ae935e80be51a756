//! Offline reduction of a learned rule base (paper refs \[32\], \[37\], \[38\]) and distillation of
//! a rule base into state → action expert rules.
//!
//! Reduction runs with learning off: rules are removed in the order a [`Strategy`] gives, and a
//! removal is kept only if a greedy evaluation episode still passes the [`Acceptance`] test
//! against the unreduced base.

mod agreement;
mod distill;
mod strategies;

pub use agreement::policy_agreement;
pub use distill::{DistillBy, DistillError, default_min_margin, distill, distill_at, lattice_states};
pub use strategies::{Acceptance, DEFAULT_TOLERANCE_SHARE, ReductionParams, ReductionReport, Strategy, reduce};

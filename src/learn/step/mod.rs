//! One learning step and its parts. [`FriqLearner::update`] computes the TD error and hands
//! it to values chosen once from the validated parameters: the [`InsertionTest`] (grid or
//! distance), the [`ConsequentStep`] (the reference's shift with its [`UpdateLimit`], or
//! eq. 4), and the knowledge-base optimisation of [`crate::knowledge`] (gradient tuning and
//! distance merging), which edits rules through [`crate::knowledge::RuleEditor`].

mod consequents;
mod insertion;
mod learner;
mod traces;

pub use consequents::{ConsequentStep, UpdateLimit};
pub use insertion::{
    DistanceInsertion, GridInsertion, InsertionTest, NearGridInsertion, NewRule, TermsInsertion, snap_to_terms,
};
pub use learner::{FriqLearner, StepReport};
pub use traces::EligibilityTraces;

//! The learner an RL user would pick instead of FRIQ on the Gymnasium tasks: linear
//! Sarsa(λ) over tile coding (Sutton and Barto's classic), run by the same episode protocol,
//! seeding and stop test as FRIQ so that a comparison differs only in the learner.
//!
//! - [`TileSarsaParams`] (unchecked, serialisable) turn into [`TileSarsaConfig`] by
//!   [`TileSarsaParams::check`]; [`crate::registry::baseline`] gives each environment's.
//! - [`TileCoder`]: `tiles3`'s offset tilings and index table.
//! - [`TileSarsa`]: the learner; it plugs into [`crate::run::Trainer`], which runs FRIQ's
//!   episodes too ([`TileSarsaTrainer`]).

mod hyperparams;
mod sarsa;
mod tile_coder;

pub use hyperparams::{TileSarsaConfig, TileSarsaParams};
pub use sarsa::TileSarsa;
pub use tile_coder::TileCoder;

/// The trainer of the baseline: [`crate::run::Trainer`] over [`TileSarsa`].
pub type TileSarsaTrainer = crate::run::Trainer<TileSarsa>;

impl TileSarsa {
    /// A trainer of `params` for the environment `spec`; `seed` seeds the environment's
    /// first reset and the exploration stream.
    ///
    /// # Errors
    /// [`crate::run::LearnError::InvalidParameter`] naming a field out of range or not
    /// matching `spec`.
    ///
    /// # Examples
    /// ```
    /// use hfriq::baseline::TileSarsa;
    /// use hfriq::env::{Environment, gym::GymMountainCar};
    /// let mut env = GymMountainCar::new();
    /// let mut params = hfriq::registry::baseline(env.spec()).unwrap();
    /// params.max_episodes = 5;
    /// let mut trainer = TileSarsa::trainer(params, env.spec(), 0).unwrap();
    /// let summary = trainer.run(&mut env, &mut []).unwrap();
    /// assert_eq!(summary.episodes, 5);
    /// assert!(summary.rules > 0, "features in use");
    /// ```
    pub fn trainer(
        params: TileSarsaParams,
        spec: &crate::env::EnvSpec,
        seed: u64,
    ) -> Result<TileSarsaTrainer, crate::run::LearnError> {
        Ok(crate::run::Trainer::new(TileSarsa::new(params.check(spec.observation.len())?), seed))
    }
}

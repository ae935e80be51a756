use crate::learn::FriqParams;
use crate::run::{Convergence, LearnError};
use serde::{Deserialize, Serialize};

/// The parameters of the tile-coding Sarsa(λ) baseline, unchecked.
///
/// The defaults of [`TileSarsaParams::classic`] are Sutton and Barto's Mountain car learner
/// (8 tilings, `alpha` 0.5 shared by the tilings, λ = 0.9, replacing traces, greedy from
/// Q₀ = 0); the episode budget, the step limit, γ and the stop test are those of the
/// environment's FRIQ preset, so that both learners are judged alike.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TileSarsaParams {
    /// Offset tilings.
    pub tilings: usize,
    /// Tiles per tiling in each state dimension.
    pub tiles: Vec<usize>,
    /// `[lo, hi]` of each state dimension that the tiles cover (a state outside still gets
    /// tiles, beyond the edge).
    pub bounds: Vec<(f64, f64)>,
    /// Features the weight vector holds; tiles past it share weights by hash.
    pub memory: usize,
    /// Step size of the whole update; each tiling's weight moves by `alpha / tilings`.
    pub alpha: f64,
    /// Trace decay λ.
    pub lambda: f64,
    /// Discount γ.
    pub gamma: f64,
    /// Q of every state and action before learning.
    pub initial_q: f64,
    /// Probability of a uniformly random action (from the run's `exploration` stream).
    pub epsilon: f64,
    /// Steps per episode at most.
    pub max_steps: usize,
    /// Episodes at most.
    pub max_episodes: usize,
    /// The stop test.
    pub convergence: Convergence,
}

impl TileSarsaParams {
    /// The classic learner for the environment whose FRIQ preset is `friq`: tiles over its
    /// state universes, its budget, γ and stop test; `tiles` tiles per dimension and
    /// `memory` features.
    pub fn classic(friq: &FriqParams, tiles: usize, memory: usize) -> Self {
        let bounds: Vec<(f64, f64)> = friq.rules.corners[..friq.rules.corners.len() - 1].to_vec();
        Self {
            tilings: 8,
            tiles: vec![tiles; bounds.len()],
            bounds,
            memory,
            alpha: 0.5,
            lambda: 0.9,
            gamma: friq.update.gamma,
            initial_q: 0.0,
            epsilon: 0.0,
            max_steps: friq.episode.max_steps,
            max_episodes: friq.episode.max_episodes,
            convergence: friq.convergence.clone(),
        }
    }

    /// The classic learner where an environment sets nothing else
    /// ([`crate::registry::baseline`] gives each environment's): 8 tiles per dimension
    /// (Sutton and Barto's Mountain car grid) where there are at most 3 dimensions and 6
    /// beyond; 4 096 features (Sutton and Barto's) up to 2 dimensions, and room for every tile
    /// visited beyond.
    pub fn generic(friq: &FriqParams) -> Self {
        let dims = friq.rules.corners.len() - 1;
        let tiles = if dims <= 3 { 8 } else { 6 };
        let memory = match dims {
            0..=2 => 4096,
            3..=4 => 1 << 16,
            _ => 1 << 20,
        };
        Self::classic(friq, tiles, memory)
    }

    /// Validate against an environment with `state_dims` state dimensions.
    ///
    /// # Errors
    /// [`LearnError::InvalidParameter`] naming the first field out of range.
    ///
    /// # Examples
    /// ```
    /// use hfriq::baseline::TileSarsaParams;
    /// use hfriq::env::{Environment, gym::GymMountainCar};
    /// let mut params = hfriq::registry::baseline(GymMountainCar::new().spec()).unwrap();
    /// params.lambda = 1.5;
    /// let error = params.check(2).unwrap_err().to_string();
    /// assert!(error.contains("lambda"), "{error}");
    /// ```
    pub fn check(self, state_dims: usize) -> Result<TileSarsaConfig, LearnError> {
        let p = &self;
        if p.tilings == 0 || p.tilings > 1024 {
            return Err(LearnError::param("tilings", format!("{} must lie in 1..=1024", p.tilings)));
        }
        if p.tiles.len() != state_dims {
            return Err(LearnError::param(
                "tiles",
                format!("{} values for {state_dims} state dimensions", p.tiles.len()),
            ));
        }
        if let Some(k) = p.tiles.iter().position(|&n| n == 0 || n > 1 << 20) {
            return Err(LearnError::param(format!("tiles[{k}]"), format!("{} must lie in 1..=1048576", p.tiles[k])));
        }
        if p.bounds.len() != state_dims {
            return Err(LearnError::param(
                "bounds",
                format!("{} ranges for {state_dims} state dimensions", p.bounds.len()),
            ));
        }
        if let Some(k) = p.bounds.iter().position(|&(lo, hi)| !(lo.is_finite() && hi.is_finite() && lo < hi)) {
            let (lo, hi) = p.bounds[k];
            return Err(LearnError::param(format!("bounds[{k}]"), format!("[{lo}, {hi}] must be finite with lo < hi")));
        }
        if p.memory == 0 || p.memory > 1 << 26 {
            return Err(LearnError::param("memory", format!("{} must lie in 1..=67108864", p.memory)));
        }
        if !(p.alpha.is_finite() && p.alpha > 0.0) {
            return Err(LearnError::param("alpha", format!("{} must be positive", p.alpha)));
        }
        for (field, x) in [("lambda", p.lambda), ("gamma", p.gamma), ("epsilon", p.epsilon)] {
            if !(0.0..=1.0).contains(&x) {
                return Err(LearnError::param(field, format!("{x} must lie in [0, 1]")));
            }
        }
        if !p.initial_q.is_finite() {
            return Err(LearnError::param("initial_q", format!("{} must be finite", p.initial_q)));
        }
        if p.max_steps == 0 {
            return Err(LearnError::param("max_steps", "must be at least 1"));
        }
        if p.max_episodes == 0 {
            return Err(LearnError::param("max_episodes", "must be at least 1"));
        }
        p.convergence.check()?;
        Ok(TileSarsaConfig { params: self })
    }
}

/// Validated [`TileSarsaParams`].
#[derive(Debug, Clone, PartialEq)]
pub struct TileSarsaConfig {
    params: TileSarsaParams,
}

impl TileSarsaConfig {
    /// The parameters.
    pub fn params(&self) -> &TileSarsaParams {
        &self.params
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::env::Environment;
    use crate::env::gym::GymMountainCar;

    #[test]
    fn out_of_range_fields_are_named() {
        let base = crate::registry::baseline(GymMountainCar::new().spec()).unwrap();
        type Edit = fn(&mut TileSarsaParams);
        let cases: [(&str, Edit); 6] = [
            ("tilings", |p| p.tilings = 0),
            ("tiles[1]", |p| p.tiles[1] = 0),
            ("bounds[0]", |p| p.bounds[0] = (1.0, 1.0)),
            ("alpha", |p| p.alpha = f64::NAN),
            ("gamma", |p| p.gamma = 1.5),
            ("convergence.window", |p| {
                p.convergence = Convergence::MeanReward { window: 0, min_reward: 0.0, greedy_episodes: 0 }
            }),
        ];
        for (field, break_it) in cases {
            let mut p = base.clone();
            break_it(&mut p);
            let error = p.check(2).unwrap_err().to_string();
            assert!(error.contains(field), "{field}: {error}");
        }
    }
}

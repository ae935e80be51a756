//! Learner parameters: [`FriqParams`] as written by a user or a preset, and the validated
//! [`FriqConfig`] that [`FriqParams::check`] turns them into (linfa's params → valid params).

use super::{InsertionTest, LearnError, ObservationGrid};
use crate::fri::{Five, ScalingFunction, VagueDimension, VagueMode};
use crate::knowledge::{MergingParams, TuningParams};
use crate::rules::{Dimension, RuleBase};
use serde::{Deserialize, Serialize};

/// A grid of points with its step (decimal literals; see [`super::GridQuantiser`]).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GridParams {
    /// The points, increasing.
    pub points: Vec<f64>,
    /// The spacing of the points.
    pub step: f64,
}

/// One FIVE universe: bounds, scaling function and evaluation mode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UniverseParams {
    /// Lower bound.
    pub lo: f64,
    /// Upper bound.
    pub hi: f64,
    /// Sampled mode's grid step; `None` for the exact continuous mode.
    pub sampled_step: Option<f64>,
    /// Points `(x, v)` of the piecewise-linear scaling function.
    pub scaling: Vec<(f64, f64)>,
}

/// Where a new rule goes when the TD update is large.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Insertion {
    /// The reference's rule: at the grid point nearest to (s, a) — the observation grid for the
    /// states, the action set for the action — unless a rule already has that antecedent.
    Grid,
    /// The paper's rule: at the observation, unless some rule is close, i.e. within
    /// `length_k / rates[k]` of it in every dimension `k`.
    Distance {
        /// `dR` per antecedent dimension (paper: 40).
        rates: Vec<f64>,
    },
}

/// How consequents take a TD update (the rules whose normalised weight exceeds the threshold).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ConsequentUpdate {
    /// The reference: `q_i = Q(s, a) + dQ * w_i`.
    Reference,
    /// Eq. 4: `q_i += dQ * w_i`.
    Eq4,
}

/// The stop test run after each episode `k >= 2`: without a `window`, the reference's (two
/// identical episodes in a row, reward above `min_reward`, consequents settled); with one,
/// Gymnasium's (the mean reward of the last `window` episodes above `min_reward`), for
/// environments whose random starts never repeat an episode.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ConvergenceParams {
    /// Total episode reward must exceed this.
    pub min_reward: f64,
    /// The largest consequent change since the previous episode must stay below this.
    pub max_q_change: f64,
    /// Episodes whose mean reward is tested, instead of the reference's test (`max_q_change`
    /// then plays no part).
    #[serde(default)]
    pub window: Option<usize>,
}

/// The parameters of FRIQ-learning, unchecked. See the [`super::preset`]s for values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FriqParams {
    /// Learning rate `alpha`.
    pub alpha: f64,
    /// Discount factor `gamma`.
    pub gamma: f64,
    /// Steps per episode.
    pub max_steps: usize,
    /// Episodes at most.
    pub max_episodes: usize,
    /// Probability of a random action (0: greedy, as the reference).
    pub epsilon: f64,
    /// Shepard exponent; `None` for the number of antecedent dimensions.
    pub lambda: Option<f64>,
    /// FIVE universes, one per antecedent dimension (states, then the action).
    pub universes: Vec<UniverseParams>,
    /// Rule-base dimensions: names, the ranges rules keep to, linguistic terms.
    pub dimensions: Vec<Dimension>,
    /// Corner points (min, max) per dimension for the corner rules of eq. 3.
    pub corners: Vec<(f64, f64)>,
    /// Observation grid per state dimension (`None`: observations are used as they are).
    pub observation_grid: Option<Vec<GridParams>>,
    /// Whether the start state of an episode is quantised too (the reference: no).
    pub quantise_start: bool,
    /// Where new rules go.
    pub insertion: Insertion,
    /// A TD update above this inserts a rule.
    pub dq_upper: f64,
    /// A TD update below this inserts a rule.
    pub dq_lower: f64,
    /// How consequents are updated.
    pub update: ConsequentUpdate,
    /// Only rules whose normalised weight exceeds this are updated.
    pub update_weight_threshold: f64,
    /// The reference's quirk: consequent updates touch only the rules that existed at the
    /// most recent large-dQ step (SPEC §3).
    pub reference_quirk: bool,
    /// The stop test.
    pub convergence: ConvergenceParams,
    /// Gradient tuning of the rules near the observation instead of a consequent update, when
    /// a large TD update meets a close rule (paper 3.1); `None`: off.
    #[serde(default)]
    pub tuning: Option<TuningParams>,
    /// Merging of close rules after they move or appear (paper 3.2); `None`: off.
    #[serde(default)]
    pub merging: Option<MergingParams>,
    /// The consequent of the corner rules (eq. 3 uses 0; an optimistic value explores).
    #[serde(default)]
    pub initial_q: f64,
    /// A terminal state is worth 0 in the TD target, as in textbook Q-learning; `false`
    /// bootstraps through it with `Q(s', a')`, as the reference does at the goal.
    #[serde(default)]
    pub zero_terminal_value: bool,
    /// Clip observations into the universes before use (for environments whose observations
    /// have no bounds, such as cart-pole's velocities); `false`: such an observation is an error.
    #[serde(default)]
    pub clip_observations: bool,
}

/// Validated parameters with the interpolator, quantisers and range data built.
#[derive(Debug, Clone)]
pub struct FriqConfig {
    pub(crate) params: FriqParams,
    pub(crate) five: Five,
    pub(crate) observation_grid: Option<ObservationGrid>,
    /// The insertion test the parameters ask for.
    pub(crate) insertion: InsertionTest,
    corner_base: RuleBase,
}

impl FriqParams {
    /// Turn on the knowledge-base optimisation with the paper's values: gradient tuning
    /// (eta 0.01) and merging (dR_S = dR_U = 15, dR_q = 100); grid insertion becomes the
    /// paper's distance test (dR = 40).
    pub fn optimize(&mut self) {
        self.tuning = Some(TuningParams::default());
        self.merging = Some(MergingParams::paper(self.dimensions.len()));
        // Tuned rules leave the grid, so "a rule at this grid point" becomes the paper's "a rule
        // close to this point" (dR_S = dR_U = 40); on the grid the two agree.
        if self.insertion == Insertion::Grid {
            self.insertion = Insertion::Distance { rates: vec![40.0; self.dimensions.len()] };
        }
    }

    /// Validate against the environment `spec` describes ([`FriqParams::check`] with its
    /// observation count and action set).
    ///
    /// # Errors
    /// As [`FriqParams::check`].
    pub fn check_for(self, spec: &crate::env::EnvSpec) -> Result<FriqConfig, LearnError> {
        self.check(spec.observation.len(), &spec.actions)
    }

    /// Validate against an environment with `state_dims` state dimensions and the discrete
    /// `actions`.
    ///
    /// # Errors
    /// [`LearnError::InvalidParameter`] naming the first field that is out of range or
    /// inconsistent.
    pub fn check(self, state_dims: usize, actions: &[f64]) -> Result<FriqConfig, LearnError> {
        let p = self;
        let n = state_dims + 1;
        let in_unit = |field: &str, x: f64| {
            if (0.0..=1.0).contains(&x) {
                Ok(())
            } else {
                Err(LearnError::param(field, format!("{x} must lie in [0, 1]")))
            }
        };
        in_unit("alpha", p.alpha)?;
        in_unit("gamma", p.gamma)?;
        in_unit("epsilon", p.epsilon)?;
        in_unit("update_weight_threshold", p.update_weight_threshold)?;
        if p.max_steps == 0 {
            return Err(LearnError::param("max_steps", "must be at least 1"));
        }
        if p.max_episodes == 0 {
            return Err(LearnError::param("max_episodes", "must be at least 1"));
        }
        if !(p.dq_upper.is_finite() && p.dq_lower.is_finite() && p.dq_lower < p.dq_upper) {
            return Err(LearnError::param(
                "dq_lower",
                format!("{} must be finite and below dq_upper {}", p.dq_lower, p.dq_upper),
            ));
        }
        if !p.convergence.min_reward.is_finite() {
            return Err(LearnError::param("convergence.min_reward", "must be finite"));
        }
        if p.convergence.window == Some(0) {
            return Err(LearnError::param("convergence.window", "must be at least 1"));
        }
        if !(p.convergence.max_q_change.is_finite() && p.convergence.max_q_change > 0.0) {
            return Err(LearnError::param("convergence.max_q_change", "must be positive"));
        }
        for (field, len) in
            [("universes", p.universes.len()), ("dimensions", p.dimensions.len()), ("corners", p.corners.len())]
        {
            if len != n {
                return Err(LearnError::param(
                    field,
                    format!("has {len} entries; the environment needs {n} ({state_dims} states and the action)"),
                ));
            }
        }
        if let Some(t) = &p.tuning {
            if !(t.eta.is_finite() && t.eta > 0.0) {
                return Err(LearnError::param("tuning.eta", format!("{} must be positive", t.eta)));
            }
            in_unit("tuning.weight_threshold", t.weight_threshold)?;
            if !(t.max_step > 0.0 && t.max_step <= 1.0) {
                return Err(LearnError::param("tuning.max_step", format!("{} must lie in (0, 1]", t.max_step)));
            }
        }
        if let Some(m) = &p.merging {
            if m.rates.len() != n {
                return Err(LearnError::param(
                    "merging.rates",
                    format!("has {} rates for {n} dimensions", m.rates.len()),
                ));
            }
            if let Some(r) = m.rates.iter().chain(std::iter::once(&m.q_rate)).find(|r| !(r.is_finite() && **r > 0.0)) {
                return Err(LearnError::param("merging", format!("rate {r} must be positive")));
            }
        }
        let lambda = p.lambda.unwrap_or(n as f64);
        let mut dims = Vec::with_capacity(n);
        for (k, u) in p.universes.iter().enumerate() {
            let scaling = ScalingFunction::new(u.scaling.clone())
                .map_err(|e| LearnError::param(format!("universes[{k}].scaling"), e.to_string()))?;
            let mode = match u.sampled_step {
                Some(step) => VagueMode::Sampled { step },
                None => VagueMode::Exact,
            };
            let dim = VagueDimension::new(k, u.lo, u.hi, scaling, mode)
                .map_err(|e| LearnError::param(format!("universes[{k}]"), e.to_string()))?;
            let d = &p.dimensions[k];
            if d.lo < u.lo || d.hi > u.hi {
                return Err(LearnError::param(
                    format!("dimensions[{k}]"),
                    format!("range [{}, {}] is not inside the universe [{}, {}]", d.lo, d.hi, u.lo, u.hi),
                ));
            }
            dims.push(dim);
        }
        let five = Five::new(dims, lambda).map_err(|e| LearnError::param("lambda", e.to_string()))?;
        let action_dim = &p.dimensions[state_dims];
        if let Some(a) = actions.iter().find(|&&a| a < action_dim.lo || a > action_dim.hi) {
            return Err(LearnError::param(
                format!("dimensions[{state_dims}]"),
                format!("action {a} lies outside the range"),
            ));
        }
        let observation_grid = match &p.observation_grid {
            None => None,
            Some(grids) if grids.len() != state_dims => {
                return Err(LearnError::param(
                    "observation_grid",
                    format!("has {} grids for {state_dims} states", grids.len()),
                ));
            }
            Some(grids) => Some(ObservationGrid::new(grids)?),
        };
        let insertion = match &p.insertion {
            Insertion::Grid => match &observation_grid {
                None => return Err(LearnError::param("insertion", "grid insertion needs an observation_grid")),
                Some(grid) => InsertionTest::grid(grid.clone(), n),
            },
            Insertion::Distance { rates } => {
                if rates.len() != n {
                    return Err(LearnError::param(
                        "insertion.rates",
                        format!("has {} rates for {n} dimensions", rates.len()),
                    ));
                }
                if let Some(r) = rates.iter().find(|r| !(r.is_finite() && **r > 0.0)) {
                    return Err(LearnError::param("insertion.rates", format!("{r} must be positive")));
                }
                InsertionTest::distance(p.dimensions.iter().zip(rates).map(|(d, r)| d.length() / r).collect())
            }
        };
        if !p.initial_q.is_finite() {
            return Err(LearnError::param("initial_q", format!("{} must be finite", p.initial_q)));
        }
        let mut corner_base = RuleBase::with_corners_at(p.dimensions.clone(), &p.corners)
            .map_err(|e| LearnError::param("corners", e.to_string()))?;
        for i in 0..corner_base.len() {
            corner_base.set_q(i, p.initial_q);
        }
        Ok(FriqConfig { params: p, five, observation_grid, insertion, corner_base })
    }
}

impl FriqConfig {
    /// The parameters this configuration was checked from.
    pub fn params(&self) -> &FriqParams {
        &self.params
    }

    /// The FIVE interpolator.
    pub fn five(&self) -> &Five {
        &self.five
    }

    /// The corner rule base of eq. 3 for these parameters.
    pub fn corner_rule_base(&self) -> RuleBase {
        self.corner_base.clone()
    }

    /// The observation grid, when observations are quantised.
    pub fn observation_grid(&self) -> Option<&ObservationGrid> {
        self.observation_grid.as_ref()
    }
}

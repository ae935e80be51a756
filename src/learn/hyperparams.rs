//! Learner parameters: [`FriqParams`] as written by a user or a preset, in groups (the episode
//! protocol, interpolation, the rule base, the update, insertion, tuning, merging, the stop
//! test), and the validated [`FriqConfig`] that [`FriqParams::check`] turns them into (linfa's
//! params → valid params). Each group checks itself; an error names the dotted path of the
//! field as `hfriq params` prints it (`update.alpha: 2 must lie in [0, 1]`).

use super::InsertionTest;
use crate::fri::{Five, ScalingFunction, VagueDimension, VagueMode};
use crate::knowledge::{ExpertReach, InjectionParams, MergingParams, ParamError, PruningParams, TuningParams};
use crate::rules::{Dimension, RuleBase, RuleError, RuleKind};
use crate::run::{Convergence, GridParams, LearnError, ObservationGrid};
use serde::{Deserialize, Serialize};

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
    /// The reference C port's rule: at the nearest linguistic term value of each dimension,
    /// states and action alike (on a tie the upper one), unless a rule already has that
    /// antecedent. Observations quantised off the terms (such as a sign that is zero) still
    /// put their rules on them.
    Terms,
    /// The paper's rule: at the observation, unless some rule is close, i.e. within
    /// `length_k / rates[k]` of it in every dimension `k`.
    Distance {
        /// `dR` per antecedent dimension (paper: 40).
        rates: Vec<f64>,
    },
    /// The paper's rule on an observation grid: at the grid point nearest to (s, a), as
    /// [`Insertion::Grid`], unless some rule is close to that point (within `length_k /
    /// rates[k]` in every dimension `k`), as [`Insertion::Distance`]. What `--optimize` uses
    /// on a grid: a tuned rule near the point counts as there, and an observation off the
    /// grid (an unquantised start state) puts its rule where the unoptimised learner does.
    NearGrid {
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

/// The episode protocol: how long episodes are, how actions are chosen, and what the learner
/// sees of an observation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EpisodeParams {
    /// Steps per episode.
    pub max_steps: usize,
    /// Episodes at most.
    pub max_episodes: usize,
    /// Probability of a random action (0: greedy, as the reference).
    pub epsilon: f64,
    /// Observation grid per state dimension (`None`: observations are used as they are).
    pub observation_grid: Option<Vec<GridParams>>,
    /// Whether the start state of an episode is quantised too (the reference: no).
    pub quantise_start: bool,
    /// Clip observations into the universes before use (for environments whose observations
    /// have no bounds, such as cart-pole's velocities); `false`: such an observation is an error.
    #[serde(default)]
    pub clip_observations: bool,
    /// Whether the learner sees observations quantised by the grid (the reference); `false`:
    /// as they are, the grid only placing new rules, so that the interpolated Q-function and
    /// the policy vary within a grid cell.
    #[serde(default = "yes")]
    pub quantise_observations: bool,
}

fn yes() -> bool {
    true
}

/// FIVE: the Shepard exponent and the universes with their scaling functions.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InterpolationParams {
    /// Shepard exponent; `None` for the number of antecedent dimensions.
    pub lambda: Option<f64>,
    /// FIVE universes, one per antecedent dimension (states, then the action).
    pub universes: Vec<UniverseParams>,
}

/// The rule base: its dimensions and the corner rules it starts from.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RuleBaseParams {
    /// Rule-base dimensions: names, the ranges rules keep to, linguistic terms.
    pub dimensions: Vec<Dimension>,
    /// Corner points (min, max) per dimension for the corner rules of eq. 3.
    pub corners: Vec<(f64, f64)>,
    /// The consequent of the corner rules (eq. 3 uses 0; an optimistic value explores).
    #[serde(default)]
    pub initial_q: f64,
    /// Start from a rule at every observation-grid state for every action too (learned
    /// rules at `initial_q`), not from the corners alone: each grid point then keeps its own
    /// optimistic value until it is visited, where interpolating from visited neighbours
    /// would hand it theirs.
    #[serde(default)]
    pub grid_start: bool,
    /// Raise the start value to what the rewards seen allow, whenever a larger reward is seen
    /// (docs/design.md §13.1). With `r` the largest reward of a step so far, the start value
    /// is `max(0, r) · H`, where `H` is `min(episode.max_steps, 1 / (1 − gamma))`: the most a
    /// return can then be worth (`initial_q` while no reward is positive). When it rises, the
    /// whole Q-function rises by as much as soon as the reward is seen, before the action at
    /// the next state is chosen: every consequent, and the value each expert rule was
    /// injected with. An environment of costs keeps `initial_q`;
    /// one that pays per step starts as optimistic as its rewards allow, without the user
    /// naming their scale.
    #[serde(default)]
    pub optimistic_start: bool,
}

/// The TD update and how consequents take it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct UpdateParams {
    /// Learning rate `alpha`.
    pub alpha: f64,
    /// Discount factor `gamma`.
    pub gamma: f64,
    /// How consequents are updated.
    pub rule: ConsequentUpdate,
    /// Only rules whose normalised weight exceeds this are updated.
    pub weight_threshold: f64,
    /// The reference's quirk: consequent updates touch only the rules that existed at the
    /// most recent large-dQ step (docs/design.md §2.5).
    pub update_limit: bool,
    /// A terminal state is worth 0 in the TD target, as in textbook Q-learning; `false`
    /// bootstraps through it with `Q(s', a')`, as the reference does at the goal.
    #[serde(default)]
    pub zero_terminal_value: bool,
    /// Eligibility traces over the rules (FRIQ(λ)): the decay λ of each rule's trace, which
    /// is set to the rule's weight at every `(s, a)` it takes part in; each TD update then
    /// moves every traced rule by `dQ` times its trace. 0: off (the one-step update).
    #[serde(default)]
    pub trace_decay: f64,
    /// The largest TD target `r + gamma Q(s', a')`: a bound on what any return can be
    /// (Mountain car's: its goal reward, 1000), so that a value bootstrapped through the goal
    /// cannot grow without end (docs/results.md). `None`: no bound.
    #[serde(default)]
    pub max_target: Option<f64>,
    /// A step size that falls with the episodes, `alpha · K / (K + k)` in episode `k` (counted
    /// from 1, so halved after `K`): late episodes refine the values instead of overturning
    /// them, and a run that found its policy settles (docs/results.md, gym-acrobot). `None`:
    /// `alpha` throughout.
    #[serde(default)]
    pub alpha_halved_after: Option<f64>,
    /// The largest TD error an update takes, in either direction (the error is clipped to
    /// `±max_td_error` before it is scaled by `alpha`): with a large `alpha`, one failure
    /// after a run of successes then lowers the values it passes through by a bounded step
    /// instead of undoing what they learned (docs/results.md, *Cart-pole below the
    /// baseline*). `None`: no bound.
    #[serde(default)]
    pub max_td_error: Option<f64>,
}

/// When a TD update is large, and where it then puts a new rule.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InsertionParams {
    /// A TD update above this is large.
    pub dq_upper: f64,
    /// A TD update below this is large.
    pub dq_lower: f64,
    /// Where a new rule goes.
    pub test: Insertion,
    /// The most rules the base may hold: at this size a large update moves consequents
    /// instead of adding a rule, so the base cannot grow without end. `None`: no bound.
    #[serde(default)]
    pub max_rules: Option<usize>,
}

/// The parameters of FRIQ-learning, unchecked, in groups. See [`crate::registry`] for values.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FriqParams {
    /// The episode protocol.
    pub episode: EpisodeParams,
    /// FIVE interpolation.
    pub interpolation: InterpolationParams,
    /// The rule base's dimensions and corner rules.
    pub rules: RuleBaseParams,
    /// The TD update and the consequent update.
    pub update: UpdateParams,
    /// Large updates and where they insert rules.
    pub insertion: InsertionParams,
    /// Gradient tuning of the rules near the observation instead of a consequent update, when
    /// a large TD update meets a close rule (paper 3.1); `None`: off.
    #[serde(default)]
    pub tuning: Option<TuningParams>,
    /// Merging of close rules after they move or appear (paper 3.2); `None`: off.
    #[serde(default)]
    pub merging: Option<MergingParams>,
    /// Removal of redundant learned rules at the end of each episode, on the observation
    /// grid (the grid protocol's rule-base reduction); `None`: off.
    #[serde(default)]
    pub pruning: Option<PruningParams>,
    /// The groups [`FriqParams::optimize`] turns on, where they are set otherwise than their
    /// defaults (a preset whose optimisation differs, such as `hfriq`'s pruning); `None`: the
    /// defaults.
    #[serde(default)]
    pub optimised: Option<OptimisedGroups>,
    /// How expert rules are injected (only used when there are expert rules).
    #[serde(default)]
    pub injection: InjectionParams,
    /// The stop test.
    pub convergence: Convergence,
}

/// The tuning, merging and pruning that `--optimize` turns on, each `None` for its default.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OptimisedGroups {
    /// Gradient tuning (default: [`TuningParams::default`]).
    #[serde(default)]
    pub tuning: Option<TuningParams>,
    /// Merging (default: the paper's rates, [`MergingParams::paper`]).
    #[serde(default)]
    pub merging: Option<MergingParams>,
    /// Pruning, on an observation grid (default: [`PruningParams::default`]).
    #[serde(default)]
    pub pruning: Option<PruningParams>,
    /// Whether an episode's start state is quantised too, on an observation grid (default:
    /// yes, so that every observation is on the grid, as `friq-reference --optimize` has it
    /// since 58d73ed). `false` keeps the
    /// start state the unoptimised learner sees, so that the optimised run solves the same
    /// task and differs from it by the optimisation alone.
    #[serde(default)]
    pub quantise_start: Option<bool>,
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

fn in_unit(field: &str, x: f64) -> Result<(), LearnError> {
    if (0.0..=1.0).contains(&x) { Ok(()) } else { Err(LearnError::param(field, format!("{x} must lie in [0, 1]"))) }
}

/// A group's [`ParamError`] under its group's name.
fn in_group(group: &'static str) -> impl Fn(ParamError) -> LearnError {
    move |e| LearnError::param(format!("{group}.{}", e.field), e.reason)
}

impl EpisodeParams {
    /// Check the ranges and build the observation grid, for `state_dims` state dimensions.
    ///
    /// # Errors
    /// [`LearnError::InvalidParameter`] naming `episode.<field>`.
    pub fn check(&self, state_dims: usize) -> Result<Option<ObservationGrid>, LearnError> {
        in_unit("episode.epsilon", self.epsilon)?;
        if self.max_steps == 0 {
            return Err(LearnError::param("episode.max_steps", "must be at least 1"));
        }
        if self.max_episodes == 0 {
            return Err(LearnError::param("episode.max_episodes", "must be at least 1"));
        }
        match &self.observation_grid {
            None => Ok(None),
            Some(grids) if grids.len() != state_dims => Err(LearnError::param(
                "episode.observation_grid",
                format!("has {} grids for {state_dims} states", grids.len()),
            )),
            Some(grids) => Ok(Some(ObservationGrid::new(grids)?)),
        }
    }
}

impl UpdateParams {
    /// Check the ranges.
    ///
    /// # Errors
    /// [`LearnError::InvalidParameter`] naming `update.<field>`.
    pub fn check(&self) -> Result<(), LearnError> {
        in_unit("update.alpha", self.alpha)?;
        in_unit("update.gamma", self.gamma)?;
        in_unit("update.weight_threshold", self.weight_threshold)?;
        in_unit("update.trace_decay", self.trace_decay)?;
        match self.alpha_halved_after {
            Some(k) if !(k.is_finite() && k > 0.0) => Err(LearnError::param(
                "update.alpha_halved_after",
                format!("{k} must be a positive number of episodes"),
            )),
            _ => Ok(()),
        }?;
        match self.max_td_error {
            Some(m) if !(m.is_finite() && m > 0.0) => {
                Err(LearnError::param("update.max_td_error", format!("{m} must be positive and finite")))
            }
            _ => Ok(()),
        }
    }

    /// The TD error an update takes: `td`, clipped to `±max_td_error` if that is set.
    ///
    /// # Examples
    /// ```
    /// let spec = hfriq::registry::make("gym-cart-pole").unwrap().spec().clone();
    /// let mut update = hfriq::registry::preset("friq-dense", &spec).unwrap().update;
    /// update.max_td_error = Some(50.0);
    /// assert_eq!((update.bounded_td(-100.0), update.bounded_td(20.0)), (-50.0, 20.0));
    /// update.max_td_error = None;
    /// assert_eq!(update.bounded_td(-100.0), -100.0);
    /// ```
    pub fn bounded_td(&self, td: f64) -> f64 {
        self.max_td_error.map_or(td, |m| td.clamp(-m, m))
    }

    /// The step size in episode `episode` (counted from 1): `alpha`, or with
    /// `alpha_halved_after = K`, `alpha · K / (K + episode)`.
    ///
    /// # Examples
    /// ```
    /// let spec = hfriq::registry::make("gym-acrobot").unwrap().spec().clone();
    /// let mut update = hfriq::registry::preset("friq-dense", &spec).unwrap().update;
    /// update.alpha_halved_after = Some(60.0);
    /// assert_eq!(update.alpha_at(60), update.alpha / 2.0);
    /// update.alpha_halved_after = None;
    /// assert_eq!(update.alpha_at(1000), update.alpha);
    /// ```
    pub fn alpha_at(&self, episode: usize) -> f64 {
        match self.alpha_halved_after {
            Some(k) => self.alpha * k / (k + episode as f64),
            None => self.alpha,
        }
    }
}

impl InsertionParams {
    /// Check the ranges and build the insertion test for the rule-base `dimensions`, on the
    /// observation `grid` if there is one.
    ///
    /// # Errors
    /// [`LearnError::InvalidParameter`] naming `insertion.<field>`.
    pub fn check(&self, dimensions: &[Dimension], grid: Option<&ObservationGrid>) -> Result<InsertionTest, LearnError> {
        if !(self.dq_upper.is_finite() && self.dq_lower.is_finite() && self.dq_lower < self.dq_upper) {
            return Err(LearnError::param(
                "insertion.dq_lower",
                format!("{} must be finite and below dq_upper {}", self.dq_lower, self.dq_upper),
            ));
        }
        if self.max_rules == Some(0) {
            return Err(LearnError::param("insertion.max_rules", "must be at least 1"));
        }
        let n = dimensions.len();
        // The distance tests' closeness per dimension, length_k / rates[k].
        let closeness = |rates: &[f64]| -> Result<Vec<f64>, LearnError> {
            if rates.len() != n {
                return Err(LearnError::param(
                    "insertion.test.rates",
                    format!("has {} rates for {n} dimensions", rates.len()),
                ));
            }
            if let Some((k, r)) = rates.iter().enumerate().find(|(_, r)| !(r.is_finite() && **r > 0.0)) {
                return Err(LearnError::param(format!("insertion.test.rates[{k}]"), format!("{r} must be positive")));
            }
            Ok(dimensions.iter().zip(rates).map(|(d, r)| d.length() / r).collect())
        };
        match &self.test {
            Insertion::Grid => match grid {
                None => Err(LearnError::param("insertion.test", "grid insertion needs an episode.observation_grid")),
                Some(grid) => Ok(InsertionTest::grid(grid.clone(), n)),
            },
            Insertion::Terms => match dimensions.iter().position(|d| d.terms.is_empty()) {
                Some(k) => Err(LearnError::param(
                    format!("rules.dimensions[{k}].terms"),
                    "term insertion needs the terms of every dimension",
                )),
                None => Ok(InsertionTest::terms(dimensions)),
            },
            Insertion::Distance { rates } => Ok(InsertionTest::distance(closeness(rates)?)),
            Insertion::NearGrid { rates } => {
                let closeness = closeness(rates)?;
                match grid {
                    Some(grid) => Ok(InsertionTest::near_grid(grid.clone(), closeness)),
                    None => Err(LearnError::param(
                        "insertion.test",
                        "near-grid insertion needs an episode.observation_grid",
                    )),
                }
            }
        }
    }
}

impl InterpolationParams {
    /// Build the interpolator, for rule-base `dimensions` that must lie inside the universes.
    ///
    /// # Errors
    /// [`LearnError::InvalidParameter`] naming `interpolation.<field>` (or `rules.dimensions[k]`
    /// for a dimension outside its universe).
    pub fn check(&self, dimensions: &[Dimension]) -> Result<Five, LearnError> {
        let n = dimensions.len();
        if self.universes.len() != n {
            return Err(LearnError::param(
                "interpolation.universes",
                format!("has {} entries; the rule base has {n} dimensions", self.universes.len()),
            ));
        }
        let mut dims = Vec::with_capacity(n);
        for (k, (u, d)) in self.universes.iter().zip(dimensions).enumerate() {
            let scaling = ScalingFunction::new(u.scaling.clone())
                .map_err(|e| LearnError::param(format!("interpolation.universes[{k}].scaling"), e.to_string()))?;
            let mode = match u.sampled_step {
                Some(step) => VagueMode::Sampled { step },
                None => VagueMode::Exact,
            };
            let dim = VagueDimension::new(k, u.lo, u.hi, scaling, mode)
                .map_err(|e| LearnError::param(format!("interpolation.universes[{k}]"), e.to_string()))?;
            if d.lo < u.lo || d.hi > u.hi {
                return Err(LearnError::param(
                    format!("rules.dimensions[{k}]"),
                    format!("range [{}, {}] is not inside the universe [{}, {}]", d.lo, d.hi, u.lo, u.hi),
                ));
            }
            dims.push(dim);
        }
        let lambda = self.lambda.unwrap_or(n as f64);
        Five::new(dims, lambda).map_err(|e| LearnError::param("interpolation.lambda", e.to_string()))
    }
}

/// The most rules [`RuleBaseParams::grid_start`] may start from, and the most grid states
/// pruning judges after each episode.
const MAX_GRID_START_RULES: usize = 100_000;

impl RuleBaseParams {
    /// Check against an environment with `state_dims` states and the discrete `actions`, and
    /// build the corner rule base of eq. 3.
    ///
    /// # Errors
    /// [`LearnError::InvalidParameter`] naming `rules.<field>`.
    pub fn check(&self, state_dims: usize, actions: &[f64]) -> Result<RuleBase, LearnError> {
        let n = state_dims + 1;
        for (field, len) in [("rules.dimensions", self.dimensions.len()), ("rules.corners", self.corners.len())] {
            if len != n {
                return Err(LearnError::param(
                    field,
                    format!("has {len} entries; the environment needs {n} ({state_dims} states and the action)"),
                ));
            }
        }
        let action_dim = &self.dimensions[state_dims];
        if let Some(a) = actions.iter().find(|&&a| a < action_dim.lo || a > action_dim.hi) {
            return Err(LearnError::param(
                format!("rules.dimensions[{state_dims}]"),
                format!("action {a} lies outside the range"),
            ));
        }
        if !self.initial_q.is_finite() {
            return Err(LearnError::param("rules.initial_q", format!("{} must be finite", self.initial_q)));
        }
        RuleBase::new(self.dimensions.clone()).map_err(|e| match e {
            RuleError::Invalid { field, reason } => LearnError::param(format!("rules.{field}"), reason),
            other => LearnError::param("rules.dimensions", other.to_string()),
        })?;
        for (k, (&(lo, hi), d)) in self.corners.iter().zip(&self.dimensions).enumerate() {
            // Corners that coincide would be duplicate rules, and reversed ones no box at all.
            if !(lo < hi && lo >= d.lo && hi <= d.hi) {
                return Err(LearnError::param(
                    format!("rules.corners[{k}]"),
                    format!("[{lo}, {hi}] must have lo < hi inside {}'s range [{}, {}]", d.name, d.lo, d.hi),
                ));
            }
        }
        let mut corner_base = RuleBase::with_corners_at(self.dimensions.clone(), &self.corners)
            .map_err(|e| LearnError::param("rules.corners", e.to_string()))?;
        for i in 0..corner_base.len() {
            corner_base.set_q(i, self.initial_q);
        }
        Ok(corner_base)
    }
}

impl FriqParams {
    /// Turn on the knowledge-base optimisation with the paper's values: gradient tuning
    /// (eta 0.01) and merging (dR_S = dR_U = 15, dR_q = 100); grid insertion becomes the
    /// paper's distance test (dR = 40), at the nearest grid point where observations are
    /// quantised ([`Insertion::NearGrid`]) and at the observation where they are not. With an
    /// observation grid, redundant learned rules are also removed ([`PruningParams`]: at the
    /// end of each episode, or once the stop test passes), since grid neighbours never come
    /// close enough to merge, and the start state is quantised too, so that every observation
    /// is on the grid (the reference uses it as it is). A group that is already on keeps its values; one
    /// that [`FriqParams::optimised`] sets takes its values from there. Eligibility traces
    /// are turned off: they follow rules by index, which the optimisation moves and removes.
    pub fn optimize(&mut self) {
        let n = self.rules.dimensions.len();
        let groups = self.optimised.clone().unwrap_or_default();
        // Groups already on (parameters from a file) keep their values.
        self.tuning.get_or_insert_with(|| groups.tuning.unwrap_or_default());
        self.merging.get_or_insert_with(|| groups.merging.unwrap_or_else(|| MergingParams::paper(n)));
        if self.episode.observation_grid.is_some() {
            self.pruning.get_or_insert_with(|| groups.pruning.unwrap_or_default());
            self.episode.quantise_start = groups.quantise_start.unwrap_or(true);
        }
        // Tuned rules leave the grid, so "a rule at this grid point" becomes the paper's "a rule
        // close to this grid point" (dR_S = dR_U = 40). Where observations are quantised the
        // point stays the grid point, so an observation off the grid (the start) adds its rule
        // where the unoptimised learner does; a learner that sees observations as they are
        // tests, and tunes, at the observation.
        match self.insertion.test {
            Insertion::Grid if self.episode.quantise_observations => {
                self.insertion.test = Insertion::NearGrid { rates: vec![40.0; n] };
            }
            Insertion::Grid | Insertion::Terms => self.insertion.test = Insertion::Distance { rates: vec![40.0; n] },
            Insertion::Distance { .. } | Insertion::NearGrid { .. } => {}
        }
        // Traces follow rules by index, and the optimisation moves and removes rules: it learns
        // without them (`friq-dense`, the Gymnasium tasks' default, has them).
        self.update.trace_decay = 0.0;
    }

    /// [`FriqParams::optimize`] for the environment `spec` describes: where the parameters
    /// set no pruning of their own, its tolerances are shares of the environment's reward
    /// scale ([`PruningParams::for_reward_scale`]; Mountain car's 10 000 gives the defaults),
    /// so that a task whose returns are fifty times smaller is not pruned as if they were not.
    pub fn optimize_for(&mut self, spec: &crate::env::EnvSpec) {
        let groups = self.optimised.get_or_insert_with(OptimisedGroups::default);
        groups.pruning.get_or_insert_with(|| PruningParams::for_reward_scale(spec.reward_scale));
        self.optimize();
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
    /// `actions`, group by group.
    ///
    /// # Errors
    /// [`LearnError::InvalidParameter`] naming the dotted path of the first field that is out
    /// of range or inconsistent.
    pub fn check(self, state_dims: usize, actions: &[f64]) -> Result<FriqConfig, LearnError> {
        let observation_grid = self.episode.check(state_dims)?;
        let mut corner_base = self.rules.check(state_dims, actions)?;
        if self.rules.grid_start {
            let Some(grid) = &observation_grid else {
                return Err(LearnError::param("rules.grid_start", "needs an episode.observation_grid"));
            };
            // Counted before the states are made: a grid of millions is refused, not built.
            let count = grid.state_count();
            if count.saturating_mul(actions.len()) > MAX_GRID_START_RULES {
                return Err(LearnError::param(
                    "rules.grid_start",
                    format!("{count} grid states × {} actions: at most {MAX_GRID_START_RULES} rules", actions.len()),
                ));
            }
            // The grid points are distinct, so only the corners can already be there.
            let corners = corner_base.len();
            for state in grid.states() {
                for &a in actions {
                    let point: Vec<f64> = state.iter().copied().chain([a]).collect();
                    let at_corner =
                        (0..corners).any(|i| point.iter().enumerate().all(|(k, &x)| corner_base.coordinate(i, k) == x));
                    if !at_corner {
                        corner_base
                            .push(RuleKind::Learned, &point, self.rules.initial_q, None)
                            .map_err(|e| LearnError::param("rules.grid_start", e.to_string()))?;
                    }
                }
            }
        }
        let dimensions = &self.rules.dimensions;
        let five = self.interpolation.check(dimensions)?;
        // Observations are quantised to the grid before they are interpolated: a point outside
        // its universe would fail the first step of a run.
        for (k, (grid, u)) in
            self.episode.observation_grid.iter().flatten().zip(&self.interpolation.universes).enumerate()
        {
            if let Some((i, p)) = grid.points.iter().enumerate().find(|&(_, &p)| p < u.lo || p > u.hi) {
                return Err(LearnError::param(
                    format!("episode.observation_grid[{k}].points[{i}]"),
                    format!("{p} lies outside the universe [{}, {}] (interpolation.universes[{k}])", u.lo, u.hi),
                ));
            }
        }
        self.update.check()?;
        let insertion = self.insertion.check(dimensions, observation_grid.as_ref())?;
        if self.update.trace_decay > 0.0
            && (self.tuning.is_some() || self.merging.is_some() || self.pruning.is_some() || self.update.update_limit)
        {
            // Traces follow rules by index; tuning, merging and pruning move and remove them.
            return Err(LearnError::param(
                "update.trace_decay",
                "traces need tuning, merging, pruning and the update limit off",
            ));
        }
        if self.update.trace_decay > 0.0 && self.update.rule != ConsequentUpdate::Eq4 {
            return Err(LearnError::param("update.trace_decay", "traces need the eq4 consequent update"));
        }
        if let Some(t) = &self.tuning {
            t.check().map_err(in_group("tuning"))?;
        }
        if let Some(m) = &self.merging {
            m.check(dimensions.len()).map_err(in_group("merging"))?;
        }
        if let Some(p) = &self.pruning {
            p.check().map_err(in_group("pruning"))?;
            let Some(grid) = &observation_grid else {
                return Err(LearnError::param("pruning", "needs an episode.observation_grid to judge rules on"));
            };
            if grid.state_count() > MAX_GRID_START_RULES {
                return Err(LearnError::param(
                    "pruning",
                    format!("judges every grid state: {} states; at most {MAX_GRID_START_RULES}", grid.state_count()),
                ));
            }
        }
        if let Some(groups) = &self.optimised {
            if let Some(t) = &groups.tuning {
                t.check().map_err(in_group("optimised.tuning"))?;
            }
            if let Some(m) = &groups.merging {
                m.check(dimensions.len()).map_err(in_group("optimised.merging"))?;
            }
            if let Some(p) = &groups.pruning {
                p.check().map_err(in_group("optimised.pruning"))?;
            }
        }
        self.injection.check().map_err(in_group("injection"))?;
        self.convergence.check()?;
        Ok(FriqConfig { params: self, five, observation_grid, insertion, corner_base })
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

    /// How far from its state, per state dimension, an injected expert rule speaks
    /// (`injection.reach`, docs/design.md §5.4); `None` when everywhere.
    pub fn expert_reach(&self) -> Option<Vec<f64>> {
        (self.params.injection.reach == ExpertReach::Cell).then(|| self.cell_half_widths())
    }

    /// Per state dimension, half the cell an expert rule's state names: half a step of the
    /// observation grid, without a grid half the spacing of the dimension's terms, and
    /// without terms a twentieth of its range.
    pub fn cell_half_widths(&self) -> Vec<f64> {
        let half_spacing = |points: &[f64]| {
            points.windows(2).map(|w| (w[1] - w[0]).abs()).filter(|d| *d > 0.0).fold(f64::INFINITY, f64::min) / 2.0
        };
        let dimensions = &self.params.rules.dimensions;
        (0..dimensions.len() - 1)
            .map(|k| {
                let grid = self.observation_grid().map(|g| half_spacing(g.dimension(k).points()));
                let terms: Vec<f64> = dimensions[k].terms.iter().map(|t| t.value).collect();
                let term_reach = half_spacing(&terms);
                match grid {
                    Some(r) if r.is_finite() => r,
                    _ if term_reach.is_finite() => term_reach,
                    _ => (dimensions[k].hi - dimensions[k].lo) / 20.0,
                }
            })
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use crate::env::{Environment, MountainCar};
    use crate::registry::preset;

    fn error_of(change: impl FnOnce(&mut super::FriqParams)) -> String {
        let env = MountainCar::new();
        let mut params = preset("friq-reference", env.spec()).unwrap_or_else(|_| unreachable!());
        change(&mut params);
        params.check_for(env.spec()).err().map(|e| e.to_string()).unwrap_or_default()
    }

    /// Advice needs its parameters, and they must make sense.
    #[test]
    fn advice_without_its_parameters_or_with_bad_ones_is_refused_by_name() {
        use crate::knowledge::{AdviceParams, ExpertPlacement};
        let e = error_of(|p| p.injection.placement = ExpertPlacement::Advised);
        assert!(e.contains("injection.advice"), "{e}");
        let advice = |bonus, decay| {
            error_of(move |p| {
                p.injection.placement = ExpertPlacement::Advised;
                p.injection.advice = Some(AdviceParams {
                    bonus,
                    decay,
                    decay_at_goal: None,
                    bootstrap: Default::default(),
                    grace_episodes: 0,
                });
            })
        };
        assert_eq!(advice(50.0, 0.9), "");
        assert!(advice(-1.0, 0.9).contains("injection.advice.bonus"));
        assert!(advice(f64::NAN, 0.9).contains("injection.advice.bonus"));
        assert!(advice(50.0, 0.0).contains("injection.advice.decay"));
        assert!(advice(50.0, 1.5).contains("injection.advice.decay"));
        for bad in [0.0, 1.5, f64::NAN] {
            let e = error_of(move |p| {
                p.injection.placement = ExpertPlacement::Advised;
                p.injection.advice = Some(AdviceParams {
                    bonus: 50.0,
                    decay: 0.9,
                    decay_at_goal: Some(bad),
                    bootstrap: Default::default(),
                    grace_episodes: 0,
                });
            });
            assert!(e.contains("injection.advice.decay_at_goal"), "{bad}: {e}");
        }
    }

    /// A grid of 10^8 states is refused when it is checked, before any state is made.
    #[test]
    fn a_grid_too_large_to_start_from_or_prune_on_is_refused_at_once() {
        let env = crate::registry::make("gym-cart-pole").unwrap_or_else(|_| unreachable!());
        let mut params = preset("friq-dense", env.spec()).unwrap_or_else(|_| unreachable!());
        let fine = |lo: f64, hi: f64| {
            let step = (hi - lo) / 99.0;
            super::GridParams::nearest(
                (0..100).map(|i| if i == 99 { hi } else { lo + step * f64::from(i) }).collect(),
                step,
            )
        };
        let ranges: Vec<(f64, f64)> = params.rules.dimensions[..4].iter().map(|d| (d.lo, d.hi)).collect();
        params.episode.observation_grid = Some(ranges.iter().map(|&(lo, hi)| fine(lo, hi)).collect());
        let started = std::time::Instant::now();
        let e = params.clone().check_for(env.spec()).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.starts_with("rules.grid_start: 100000000 grid states × 2 actions: at most 100000"), "{e}");
        params.rules.grid_start = false;
        params.update.trace_decay = 0.0;
        params.pruning = Some(crate::knowledge::PruningParams::default());
        let e = params.check_for(env.spec()).err().map(|e| e.to_string()).unwrap_or_default();
        assert!(e.starts_with("pruning: judges every grid state: 100000000 states"), "{e}");
        // Building 10^8 states would take minutes and gigabytes; counting them, microseconds.
        assert!(started.elapsed().as_secs_f64() < 5.0, "counted, not built");
    }

    #[test]
    fn errors_name_the_dotted_path_of_the_field() {
        assert_eq!(error_of(|p| p.update.alpha = 2.0), "update.alpha: 2 must lie in [0, 1]");
        assert_eq!(
            error_of(|p| p.update.max_td_error = Some(0.0)),
            "update.max_td_error: 0 must be positive and finite"
        );
        assert_eq!(error_of(|p| p.episode.max_steps = 0), "episode.max_steps: must be at least 1");
        assert_eq!(
            error_of(
                |p| p.convergence = super::Convergence::MeanReward { window: 0, min_reward: 0.0, greedy_episodes: 0 }
            ),
            "convergence.window: must be at least 1"
        );
        assert_eq!(
            error_of(|p| {
                p.optimize();
                if let Some(t) = p.tuning.as_mut() {
                    t.eta = -1.0;
                }
            }),
            "tuning.eta: -1 must be positive"
        );
        assert_eq!(
            error_of(|p| {
                p.optimize();
                if let Some(m) = p.merging.as_mut() {
                    m.rates[2] = 0.0;
                }
            }),
            "merging.rates[2]: 0 must be positive"
        );
        assert!(error_of(|p| p.rules.corners.pop().map_or((), |_| ())).starts_with("rules.corners: has 2 entries"));
        assert_eq!(
            error_of(|p| p.rules.corners[0] = (0.0, 0.0)),
            "rules.corners[0]: [0, 0] must have lo < hi inside position's range [-1.5, 0.5]"
        );
        assert_eq!(
            error_of(|p| p.rules.dimensions[1].name = "position".into()),
            "rules.dimensions[1].name: 'position' is also the name of dimensions[0]"
        );
        assert_eq!(
            error_of(|p| p.rules.dimensions[2].terms[1].name = "LEFT".into()),
            "rules.dimensions[2].terms[1] (force): 'LEFT' is also the name of terms[0]"
        );
        assert_eq!(
            error_of(|p| p.episode.observation_grid.as_mut().unwrap()[0].points.iter_mut().for_each(|x| *x += 9.0)),
            "episode.observation_grid[0].points[0]: 7.5 lies outside the universe [-2, 2] (interpolation.universes[0])"
        );
        let huge = error_of(|p| p.interpolation.universes[0].scaling = vec![(-2.0, 1e308)]);
        assert!(huge.starts_with("interpolation.universes[0]:") && huge.contains("too large"), "{huge}");
        assert_eq!(error_of(|_| {}), "", "the preset itself checks");
    }

    #[test]
    fn optimize_tests_insertion_at_the_grid_point_only_where_observations_are_quantised() {
        let car = MountainCar::new();
        let mut quantised = preset("hfriq", car.spec()).unwrap_or_else(|_| unreachable!());
        quantised.optimize();
        assert_eq!(quantised.insertion.test, super::Insertion::NearGrid { rates: vec![40.0; 3] });
        let gym = crate::env::gym::GymMountainCar::new();
        let mut dense = preset("friq-dense", gym.spec()).unwrap_or_else(|_| unreachable!());
        assert!(!dense.episode.quantise_observations && dense.insertion.test == super::Insertion::Grid);
        dense.optimize();
        assert_eq!(dense.insertion.test, super::Insertion::Distance { rates: vec![40.0; 3] });
    }

    #[test]
    fn optimize_for_an_environment_prunes_on_the_scale_of_its_rewards() {
        let env = MountainCar::new();
        let mut plain = preset("friq-reference", env.spec()).unwrap_or_else(|_| unreachable!());
        let mut scaled = plain.clone();
        plain.optimize();
        scaled.optimize_for(env.spec());
        assert_eq!(scaled.pruning, plain.pruning, "Mountain car's scale gives the defaults");
        let gym = crate::env::gym::GymMountainCar::new();
        let mut params = preset("friq-dense", gym.spec()).unwrap_or_else(|_| unreachable!());
        params.optimize_for(gym.spec());
        let pruning = params.pruning.unwrap_or_else(|| unreachable!());
        assert_eq!((pruning.q_tolerance, pruning.path_tolerance), (1.0, 0.2), "returns of -200, not -10 000");
        // A preset's own pruning stays.
        let mut own = preset("hfriq", env.spec()).unwrap_or_else(|_| unreachable!());
        let mut again = own.clone();
        own.optimize();
        again.optimize_for(env.spec());
        assert_eq!(own, again);
    }

    #[test]
    fn optimize_keeps_the_groups_already_on() {
        let env = MountainCar::new();
        let mut params = preset("paper-normalised", env.spec()).unwrap_or_else(|_| unreachable!());
        params.optimize();
        let mut edited = params.clone();
        if let Some(t) = edited.tuning.as_mut() {
            t.max_step = 0.025;
        }
        let mut again = edited.clone();
        again.optimize();
        assert_eq!(again, edited, "a second optimize changes nothing");
    }
}

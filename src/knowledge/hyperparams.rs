use serde::{Deserialize, Serialize};

/// Gradient tuning of rule antecedents and consequents near the observation (paper 3.1).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TuningParams {
    /// Step size `eta` of `x += 2 eta TD dQ/dx` (paper: 0.01).
    pub eta: f64,
    /// Only rules whose normalised weight at the observation exceeds this are tuned.
    pub weight_threshold: f64,
    /// Largest move of an antecedent coordinate in one step, as a fraction of its dimension's
    /// length. Q values are in the hundreds, so a raw gradient step can cross a whole universe;
    /// this bounds it (hfriq's choice: 1/100; with 1/40 tuned rules leave holes that insertion
    /// fills, and `paper-normalised --optimize` grows past 3 000 rules; docs/design.md
    /// §6.1).
    pub max_step: f64,
    /// How the tuned rules' consequents change: by the gradient step (eq. 16 as written) or by
    /// the learner's consequent update (eq. 4 or the reference's), which learns at the TD rate
    /// `alpha` rather than `2 eta`.
    pub consequents: TunedConsequents,
}

/// The consequent half of a tuning step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum TunedConsequents {
    /// `q += 2 eta TD dQ/dq` (paper eq. 16).
    Gradient,
    /// The learner's consequent update; the gradient step moves the antecedents only.
    Update,
}

impl Default for TuningParams {
    fn default() -> Self {
        Self { eta: 0.01, weight_threshold: 0.05, max_step: 1.0 / 100.0, consequents: TunedConsequents::Update }
    }
}

/// Merging of close rules during learning (paper 3.2).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MergingParams {
    /// `dR` per antecedent dimension: two rules are close in dimension `k` when they differ by
    /// less than `length_k / rates[k]` (paper: 15).
    pub rates: Vec<f64>,
    /// `dR_q`: close in q when they differ by less than `(max q - min q) / q_rate` (paper: 100).
    pub q_rate: f64,
}

impl MergingParams {
    /// The paper's rates for `dims` antecedent dimensions.
    pub fn paper(dims: usize) -> Self {
        Self { rates: vec![15.0; dims], q_rate: 100.0 }
    }
}

/// A tuning or merging parameter out of range: its field (within its group) and why.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{field}: {reason}")]
pub struct ParamError {
    /// The field, as `hfriq params` prints it within the group (`eta`, `rates[2]`).
    pub field: String,
    /// What is wrong with its value.
    pub reason: String,
}

fn param_error(field: impl Into<String>, reason: impl Into<String>) -> ParamError {
    ParamError { field: field.into(), reason: reason.into() }
}

impl TuningParams {
    /// Check the ranges.
    ///
    /// # Errors
    /// [`ParamError`] naming the first field out of range.
    pub fn check(&self) -> Result<(), ParamError> {
        if !(self.eta.is_finite() && self.eta > 0.0) {
            return Err(param_error("eta", format!("{} must be positive", self.eta)));
        }
        if !(0.0..=1.0).contains(&self.weight_threshold) {
            return Err(param_error("weight_threshold", format!("{} must lie in [0, 1]", self.weight_threshold)));
        }
        if !(self.max_step > 0.0 && self.max_step <= 1.0) {
            return Err(param_error("max_step", format!("{} must lie in (0, 1]", self.max_step)));
        }
        Ok(())
    }
}

impl MergingParams {
    /// Check against `dims` antecedent dimensions.
    ///
    /// # Errors
    /// [`ParamError`] naming the first field out of range.
    pub fn check(&self, dims: usize) -> Result<(), ParamError> {
        if self.rates.len() != dims {
            return Err(param_error("rates", format!("has {} rates for {dims} dimensions", self.rates.len())));
        }
        if let Some((k, r)) = self.rates.iter().enumerate().find(|(_, r)| !(r.is_finite() && **r > 0.0)) {
            return Err(param_error(format!("rates[{k}]"), format!("{r} must be positive")));
        }
        if !(self.q_rate.is_finite() && self.q_rate > 0.0) {
            return Err(param_error("q_rate", format!("{} must be positive", self.q_rate)));
        }
        Ok(())
    }
}

/// How expert rules become Q rules (HFRIQ, paper eq. 2).
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct InjectionParams {
    /// Beside each expert rule (s, A), a learned rule (s, a') with this consequent for every
    /// other action a' (a corner rule there is replaced; another rule there is kept), so the
    /// expert's preference survives interpolation along the action axis: without them
    /// Q(s, a') is about the expert's own value. `None`: the expert rule alone.
    #[serde(default)]
    pub alternatives_q: Option<f64>,
    /// Where an injected rule and its alternatives take part in the interpolation.
    #[serde(default)]
    pub reach: ExpertReach,
    /// Whether an expert rule becomes a rule of its own or is taught to the rules already
    /// there.
    #[serde(default)]
    pub placement: ExpertPlacement,
    /// With `placement = "advised"`: the bonus the expert's action takes in the greedy
    /// choice near its state, and how it fades after failed episodes.
    #[serde(default)]
    pub advice: Option<AdviceParams>,
}

/// Expert rules as advice in the greedy choice (`placement = "advised"`, docs/design.md
/// §5.8): near an expert's state its action is chosen as if its value were larger by
/// `bonus`, and after every episode whose reward falls short of the stop test's
/// `min_reward`, the bonus is multiplied by `decay`. Advice that solves the task is kept;
/// advice that fails fades, and the learned values decide.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdviceParams {
    /// The advantage, in Q units, of the expert's action at its state; it falls linearly to
    /// 0 one grid step away (the largest distance over the state dimensions, in steps).
    pub bonus: f64,
    /// The factor applied to the bonus after each episode that fails the stop test's reward.
    pub decay: f64,
    /// The factor after such an episode that succeeded all the same, as the environment counts
    /// success ([`crate::env::Terminal`]: the goal reached; on Pendulum, the pendulum
    /// balanced at the end): advice that gets there, only slowly. `decay` when not given.
    #[serde(default)]
    pub decay_at_goal: Option<f64>,
    /// What a TD update bootstraps from at the next state: the value of the action the
    /// advised choice takes there, or the best value without the advice.
    #[serde(default)]
    pub bootstrap: AdviceBootstrap,
    /// The first episodes of a run, in which the advice does not fade: the values around
    /// sparse advice need a few episodes to learn before it can show what it is worth.
    #[serde(default)]
    pub grace_episodes: usize,
}

impl AdviceParams {
    /// The factor applied to the bonus after an episode that failed the stop test's reward
    /// and did or did not succeed.
    pub fn fade(&self, succeeded: bool) -> f64 {
        if succeeded { self.decay_at_goal.unwrap_or(self.decay) } else { self.decay }
    }
}

/// The value at the next state a TD update of an advised learner bootstraps from
/// (docs/design.md §5.8).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum AdviceBootstrap {
    /// The value of the action the advised choice takes: the values learn the policy the
    /// agent follows, so advice that works is learned fast.
    #[default]
    Chosen,
    /// The largest value without the advice (Q-learning's target): the values learn the
    /// greedy policy of the values alone, and held advice cannot drag them below it.
    Greedy,
}

/// How an expert rule enters the Q rule base (docs/design.md §5.7).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ExpertPlacement {
    /// A Q rule at the expert's state and action (eq. 2, the paper's reading).
    #[default]
    Rules,
    /// No rule is added: the rules already there (a dense grid) take the expert's values at
    /// its state by the smallest change of their consequents that makes the interpolation
    /// give them (`Q(s, A) = q_init`, and `Q(s, a') = alternatives_q` for the other actions).
    Taught,
    /// No rule is added and no value changed: the expert speaks in the greedy choice alone,
    /// as a bonus of its action near its state that fades after failed episodes
    /// ([`AdviceParams`]).
    Advised,
}

/// Where an injected expert rule (and its alternatives) speaks (docs/design.md §5.4).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ExpertReach {
    /// At every point, as any rule: its consequent spreads over its neighbours by the
    /// interpolation (the paper's reading).
    #[default]
    Everywhere,
    /// Only within its own cell: half a step of the observation grid each way (without a
    /// grid, half the spacing of the dimension's terms, else a twentieth of its range). "If
    /// position is LEFT3 and velocity is RIGHT1" then says nothing of the other cells.
    Cell,
}

impl InjectionParams {
    /// Check the ranges.
    ///
    /// # Errors
    /// [`ParamError`] naming the field.
    pub fn check(&self) -> Result<(), ParamError> {
        if let Some(q) = self.alternatives_q
            && !q.is_finite()
        {
            return Err(param_error("alternatives_q", format!("{q} must be finite")));
        }
        match (self.placement, self.advice) {
            (ExpertPlacement::Advised, None) => {
                Err(param_error("advice", "placement \"advised\" needs advice: {\"bonus\": …, \"decay\": …}"))
            }
            (_, Some(advice)) if !(advice.bonus.is_finite() && advice.bonus >= 0.0) => {
                Err(param_error("advice.bonus", format!("{} must be a non-negative number", advice.bonus)))
            }
            (_, Some(advice)) if !(advice.decay > 0.0 && advice.decay <= 1.0) => {
                Err(param_error("advice.decay", format!("{} must lie in (0, 1]", advice.decay)))
            }
            (_, Some(AdviceParams { decay_at_goal: Some(decay), .. })) if !(decay > 0.0 && decay <= 1.0) => {
                Err(param_error("advice.decay_at_goal", format!("{decay} must lie in (0, 1]")))
            }
            _ => Ok(()),
        }
    }
}

/// Removal of redundant learned rules at the end of each episode (`during_learning`) and, with
/// `converged_tolerance`, once the stop test passes (the grid protocol's form of the paper's
/// rule-base reduction during learning, 3.2): a learned rule goes when, without
/// it, the greedy action at every observation-grid state is the same and no Q value there
/// moves by more than `q_tolerance`. On the grid the greedy actions decide the trajectory, so
/// the policy is kept; grid neighbours are farther apart than the merging distance, so
/// pairwise merging never meets them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PruningParams {
    /// Whether the pass runs at the end of every episode. Off, pruning is the pass at
    /// convergence alone (`converged_tolerance`): learning then meets the rules the
    /// unoptimised learner has, and no episode relearns what a removal took.
    #[serde(default = "during_learning_default")]
    pub during_learning: bool,
    /// The largest change of a Q value at a grid state that a removal may cause.
    pub q_tolerance: f64,
    /// The largest change at the grid states the episode visited (any action): below the TD
    /// update that inserts a rule, so that the next episode does not put back what was taken.
    pub path_tolerance: f64,
    /// Once the stop test passes, one more pass that keeps the policy alone: a learned rule
    /// goes when, without it, the greedy action at every grid state is the same and its value
    /// moves by at most this much; the other actions' values may move as long as they stay
    /// below it. Learning is over, so nothing relearns what this pass takes. `None`: no pass.
    #[serde(default)]
    pub converged_tolerance: Option<f64>,
}

impl Default for PruningParams {
    fn default() -> Self {
        Self { during_learning: true, q_tolerance: 50.0, path_tolerance: 10.0, converged_tolerance: None }
    }
}

/// Parameter files without `during_learning` prune at every episode.
const fn during_learning_default() -> bool {
    true
}

impl PruningParams {
    /// The default tolerances as shares of `reward_scale`, how far apart the returns of a bad
    /// and a good episode lie: a two-hundredth of it for Q values, a thousandth on the path.
    ///
    /// # Examples
    /// ```
    /// use hfriq::knowledge::PruningParams;
    /// assert_eq!(PruningParams::for_reward_scale(10_000.0), PruningParams::default());
    /// assert_eq!(PruningParams::for_reward_scale(200.0).q_tolerance, 1.0);
    /// ```
    pub fn for_reward_scale(reward_scale: f64) -> Self {
        Self {
            during_learning: true,
            q_tolerance: reward_scale / 200.0,
            path_tolerance: reward_scale / 1000.0,
            converged_tolerance: None,
        }
    }

    /// Check the ranges.
    ///
    /// # Errors
    /// [`ParamError`] naming the field.
    pub fn check(&self) -> Result<(), ParamError> {
        let converged = self.converged_tolerance.map(|t| ("converged_tolerance", t));
        for (field, t) in
            [("q_tolerance", self.q_tolerance), ("path_tolerance", self.path_tolerance)].into_iter().chain(converged)
        {
            if !(t.is_finite() && t >= 0.0) {
                return Err(param_error(field, format!("{t} must be a non-negative number")));
            }
        }
        if !self.during_learning && self.converged_tolerance.is_none() {
            return Err(param_error("during_learning", "false with no converged_tolerance would prune nothing"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pruning_that_would_prune_nothing_is_refused_and_older_files_prune_during_learning() {
        let none = PruningParams { during_learning: false, ..PruningParams::default() };
        assert!(none.check().unwrap_err().to_string().contains("during_learning"));
        let at_the_end = PruningParams { converged_tolerance: Some(50.0), ..none };
        assert!(at_the_end.check().is_ok());
        let old: PruningParams = serde_json::from_str(r#"{"q_tolerance": 50, "path_tolerance": 10}"#).unwrap();
        assert_eq!(old, PruningParams::default());
    }

    #[test]
    fn advice_that_reached_the_goal_fades_by_its_own_factor_when_it_has_one() {
        let mut advice = AdviceParams {
            bonus: 10.0,
            decay: 0.5,
            decay_at_goal: None,
            bootstrap: AdviceBootstrap::Greedy,
            grace_episodes: 0,
        };
        assert_eq!((advice.fade(false), advice.fade(true)), (0.5, 0.5));
        advice.decay_at_goal = Some(0.8);
        assert_eq!((advice.fade(false), advice.fade(true)), (0.5, 0.8));
    }

    #[test]
    fn advice_parameters_written_before_bootstrap_and_decay_at_goal_read_as_before() {
        let advice: AdviceParams = serde_json::from_str(r#"{"bonus": 50.0, "decay": 0.9}"#).unwrap();
        assert_eq!((advice.decay_at_goal, advice.bootstrap), (None, AdviceBootstrap::Chosen));
        let greedy: AdviceParams =
            serde_json::from_str(r#"{"bonus": 1.0, "decay": 1.0, "decay_at_goal": 0.8, "bootstrap": "greedy"}"#)
                .unwrap();
        assert_eq!((greedy.decay_at_goal, greedy.bootstrap), (Some(0.8), AdviceBootstrap::Greedy));
    }
}

use super::ExperimentError;
use crate::baseline::{TileSarsa, TileSarsaParams};
use crate::learn::{FriqParams, RunBuilder};
use crate::registry;
use crate::rules::{ExpertBase, ExpertRule};
use crate::run::{Convergence, EpisodeRecord, LearnError, Observer, RunSummary};
use serde::{Deserialize, Serialize};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;

/// An expert rule as a run spec carries it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlannedExpert {
    /// The state.
    pub state: Vec<f64>,
    /// The action.
    pub action: f64,
}

/// Everything one run needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RunSpec {
    /// The hfriq version that planned it.
    pub version: String,
    /// The case label (`I`, `II.a`, … or a sweep point).
    pub case: String,
    /// Index of the run within its case.
    pub index: usize,
    /// The run's seed (every random stream of the run derives from it).
    pub seed: u64,
    /// Environment name.
    pub env: String,
    /// The learner, with its own parameters.
    pub learner: LearnerParams,
    /// Expert rules injected before learning, if any (FRIQ only).
    pub experts: Option<Vec<PlannedExpert>>,
    /// Their initial consequent.
    pub q_init: f64,
}

/// The learner of a run and its own parameters, each with its budget and stop test.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LearnerParams {
    /// FRIQ (HFRIQ with expert rules).
    Friq(Box<FriqParams>),
    /// The tile-coding Sarsa(λ) baseline.
    TileSarsa(TileSarsaParams),
}

impl LearnerParams {
    /// The stop test its run takes.
    pub fn convergence(&self) -> &Convergence {
        match self {
            LearnerParams::Friq(params) => &params.convergence,
            LearnerParams::TileSarsa(params) => &params.convergence,
        }
    }
}

impl RunSpec {
    /// FRIQ's parameters, where the run learns with FRIQ.
    pub fn friq_params(&self) -> Option<&FriqParams> {
        match &self.learner {
            LearnerParams::Friq(params) => Some(params),
            LearnerParams::TileSarsa(_) => None,
        }
    }

    /// As [`RunSpec::friq_params`], to change them.
    pub fn friq_params_mut(&mut self) -> Option<&mut FriqParams> {
        match &mut self.learner {
            LearnerParams::Friq(params) => Some(params),
            LearnerParams::TileSarsa(_) => None,
        }
    }

    /// Check the run's environment, parameters and `q_init` before it runs.
    ///
    /// # Errors
    /// [`ExperimentError::Invalid`] naming the field.
    pub fn check(&self) -> Result<(), ExperimentError> {
        let environment = registry::make(&self.env).map_err(|e| ExperimentError::Invalid(format!("env: {e}")))?;
        if !self.q_init.is_finite() {
            return Err(ExperimentError::Invalid(format!("q_init: {} is not a finite number", self.q_init)));
        }
        match &self.learner {
            LearnerParams::Friq(params) => {
                params
                    .clone()
                    .check_for(environment.spec())
                    .map_err(|e| ExperimentError::Invalid(format!("learner.friq.{e}")))?;
                // Checked here, not at injection: a bad expert is bad input before any run.
                let (dims, actions) = (&params.rules.dimensions, &environment.spec().actions);
                for (i, expert) in self.experts.iter().flatten().enumerate() {
                    if expert.state.len() + 1 != dims.len() {
                        return Err(ExperimentError::Invalid(format!(
                            "experts[{i}].state: {} values for {} state dimensions",
                            expert.state.len(),
                            dims.len() - 1
                        )));
                    }
                    for (k, (&x, d)) in expert.state.iter().zip(dims).enumerate() {
                        if !(x >= d.lo && x <= d.hi) {
                            return Err(ExperimentError::Invalid(format!(
                                "experts[{i}].state[{k}] ({}): {x} lies outside [{}, {}]",
                                d.name, d.lo, d.hi
                            )));
                        }
                    }
                    if !actions.contains(&expert.action) {
                        return Err(ExperimentError::Invalid(format!(
                            "experts[{i}].action: {} is not one of the environment's actions {actions:?}",
                            expert.action
                        )));
                    }
                }
            }
            LearnerParams::TileSarsa(params) => {
                params
                    .clone()
                    .check(environment.spec().observation.len())
                    .map_err(|e| ExperimentError::Invalid(format!("learner.tile_sarsa.{e}")))?;
                if self.experts.is_some() {
                    return Err(ExperimentError::Invalid("experts: the tile-coding baseline takes none".into()));
                }
            }
        }
        Ok(())
    }
}

/// Set `settings_of(case)` in the FRIQ parameters of each run of `specs` (the baseline keeps
/// its own), then check each case's first run: before any run, so that a value out of range
/// is bad input, not a failed run.
///
/// # Errors
/// [`ExperimentError::Invalid`] naming the case and the setting or parameter.
pub(crate) fn settle(
    specs: &mut [RunSpec],
    settings_of: impl Fn(&str) -> Vec<(String, serde_json::Value)>,
) -> Result<(), ExperimentError> {
    for run in specs.iter_mut() {
        let settings = settings_of(&run.case);
        let case = run.case.clone();
        if let (false, Some(params)) = (settings.is_empty(), run.friq_params_mut()) {
            *params = params.with_settings(&settings).map_err(|e| ExperimentError::Invalid(format!("{case}: {e}")))?;
        }
    }
    for case in super::case_order(specs) {
        if let Some(run) = specs.iter().find(|s| s.case == case) {
            run.check().map_err(|e| ExperimentError::Invalid(format!("case {case}: {e}")))?;
        }
    }
    Ok(())
}

/// What one run gave: its summary (flattened: `episodes`, `rules`, `converged`, … at the top
/// level of its JSON line), its wall time and its learning curve.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunResult {
    /// Case label.
    pub case: String,
    /// Index within the case.
    pub index: usize,
    /// The run's seed.
    pub seed: u64,
    /// How the run ended.
    #[serde(flatten)]
    pub summary: RunSummary,
    /// Wall time of the run in milliseconds (the only field that differs between machines).
    pub wall_ms: f64,
    /// The first episode from which the greedy episode no longer changed.
    pub stable_from: usize,
    /// Steps of every episode, for learning curves.
    pub steps: Vec<usize>,
    /// Reward of every episode, for the comparison's curves (empty when read from a
    /// `runs.jsonl` without the field).
    #[serde(default)]
    pub rewards: Vec<f64>,
}

/// Steps and rewards of every episode.
struct Episodes(Vec<(usize, f64)>);

impl Observer for Episodes {
    fn on_episode(&mut self, record: &EpisodeRecord) {
        self.0.push((record.steps, record.reward));
    }
    fn on_end(&mut self, _: &RunSummary) {}
}

/// The first episode from which every (greedy) episode has the same steps and reward as the
/// last one: when the policy stopped changing (docs/design.md §8.2; the stop test needs two equal
/// episodes, so its count is at least 2).
fn stable_from(episodes: &[(usize, f64)]) -> usize {
    let Some(last) = episodes.last() else { return 0 };
    episodes.len() - episodes.iter().rev().take_while(|e| *e == last).count() + 1
}

/// Run `spec`: a pure function of it, but for `wall_ms`.
///
/// # Errors
/// [`ExperimentError`] for an unknown environment, invalid parameters or experts, or a run
/// that fails.
pub fn run_spec(spec: &RunSpec) -> Result<RunResult, ExperimentError> {
    run_spec_until(spec, None)?.ok_or_else(|| ExperimentError::Invalid("a run without an interrupt stopped".into()))
}

/// Run `spec` as [`run_spec`] does, unless `interrupt` is set first: then the run ends at its
/// next step, and `None` says it did not finish.
///
/// # Errors
/// As [`run_spec`].
pub fn run_spec_until(
    spec: &RunSpec,
    interrupt: Option<&Arc<AtomicBool>>,
) -> Result<Option<RunResult>, ExperimentError> {
    let started = std::time::Instant::now();
    let run_error =
        |source| ExperimentError::Run { case: spec.case.clone(), index: spec.index, seed: spec.seed, source };
    let mut environment = registry::make(&spec.env).map_err(|e| ExperimentError::Invalid(e.to_string()))?;
    let env_spec = environment.spec().clone();
    let mut steps = Episodes(Vec::new());
    let finished = |summary: RunSummary, steps: Episodes| RunResult {
        case: spec.case.clone(),
        index: spec.index,
        seed: spec.seed,
        summary,
        wall_ms: started.elapsed().as_secs_f64() * 1000.0,
        stable_from: stable_from(&steps.0),
        steps: steps.0.iter().map(|e| e.0).collect(),
        rewards: steps.0.iter().map(|e| e.1).collect(),
    };
    let params = match &spec.learner {
        LearnerParams::Friq(params) => params,
        LearnerParams::TileSarsa(params) => {
            let mut trainer = TileSarsa::trainer(params.clone(), &env_spec, spec.seed).map_err(run_error)?;
            if let Some(flag) = interrupt {
                trainer.set_interrupt(Arc::clone(flag));
            }
            return match trainer.run(environment.as_mut(), &mut [&mut steps]) {
                Ok(summary) => Ok(Some(finished(summary, steps))),
                Err(LearnError::Interrupted { .. }) => Ok(None),
                Err(e) => Err(run_error(e)),
            };
        }
    };
    let mut run = RunBuilder::new(FriqParams::clone(params), &env_spec).seed(spec.seed);
    if let Some(experts) = &spec.experts {
        let base = ExpertBase {
            rules: experts.iter().map(|e| ExpertRule { state: e.state.clone(), action: e.action, line: 0 }).collect(),
            allow_conflicts: true,
        };
        run = run.experts(base, spec.q_init);
    }
    let mut trainer = run.build().map_err(|e| match e {
        LearnError::Rules(source) => ExperimentError::Setup { case: spec.case.clone(), index: spec.index, source },
        other => run_error(other),
    })?;
    if let Some(flag) = interrupt {
        trainer.set_interrupt(Arc::clone(flag));
    }
    let summary = match trainer.run(environment.as_mut(), &mut [&mut steps]) {
        Ok(summary) => summary,
        Err(LearnError::Interrupted { .. }) => return Ok(None),
        Err(e) => return Err(run_error(e)),
    };
    Ok(Some(finished(summary, steps)))
}

#[cfg(test)]
mod tests {
    use super::stable_from;

    #[test]
    fn stable_from_counts_the_last_unchanging_stretch() {
        assert_eq!(stable_from(&[(1000, -1.0), (500, -2.0), (300, -3.0), (300, -3.0)]), 3);
        assert_eq!(stable_from(&[(300, -3.0), (300, -3.0)]), 1);
        assert_eq!(stable_from(&[(1000, -1.0), (300, -3.0)]), 2);
        assert_eq!(stable_from(&[]), 0);
    }
}

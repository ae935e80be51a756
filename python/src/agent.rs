//! The agent: hfriq's trainer with its parameters, rule base and episode protocol, driven
//! from Python by a Gymnasium environment, a built-in one, or the caller's own loop.

use crate::env::{PyEnvSpec, PyEnvironment, is_batch, read_observation};
use crate::errors::{
    expert_error, flag, learn_error, parameter_error, parse_error, rule_error, type_name, unsigned, unsigned_or_none,
};
use hfriq::env::{EnvSpec, StepOutcome};
use hfriq::knowledge::validation_report;
use hfriq::learn::{FriqLearner, FriqParams, RunBuilder};
use hfriq::plot::{PlotError, ValidationReport};
use hfriq::registry;
use hfriq::registry::{default_preset, preset};
use hfriq::rules::{
    ExpertSchema, RuleBase, load_expert_rules, load_rule_base_with_rules, parse_expert_rules, rule_base_to_json,
    save_rule_base,
};
use hfriq::run::{EpisodeRecord, Flow, LearnError, Observer, RunSummary, Trainer};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// An episode record as a Python dict.
fn record_dict<'py>(py: Python<'py>, r: &EpisodeRecord) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("episode", r.episode)?;
    d.set_item("steps", r.steps)?;
    d.set_item("reward", r.reward)?;
    d.set_item("rules", r.rules)?;
    d.set_item("max_q_change", r.max_q_change)?;
    d.set_item("terminated", r.terminated)?;
    d.set_item("truncated", r.truncated)?;
    d.set_item("reached_goal", r.reached_goal)?;
    Ok(d)
}

/// Keeps every record, tells a Python callback, and moves a progress bar.
struct Records {
    records: Vec<EpisodeRecord>,
    callback: Option<Py<PyAny>>,
    bar: Option<indicatif::ProgressBar>,
    /// The callback's first error; the run stops at it.
    error: Option<PyErr>,
    interrupt: Arc<AtomicBool>,
}

impl Records {
    fn new(callback: Option<Py<PyAny>>, progress: bool, episodes: u64, interrupt: Arc<AtomicBool>) -> Self {
        let bar = progress.then(|| {
            let bar = indicatif::ProgressBar::new(episodes);
            if let Ok(style) =
                indicatif::ProgressStyle::with_template("{bar:30} {pos}/{len} episodes [{elapsed_precise}] {msg}")
            {
                bar.set_style(style);
            }
            bar
        });
        Self { records: Vec::new(), callback, bar, error: None, interrupt }
    }

    fn finish(&self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

impl Observer for Records {
    fn on_episode(&mut self, record: &EpisodeRecord) {
        self.records.push(record.clone());
        if let Some(bar) = &self.bar {
            bar.inc(1);
            bar.set_message(format!("{} rules, reward {:.1}", record.rules, record.reward));
        }
        if let Some(callback) = &self.callback {
            let result = Python::attach(|py| -> PyResult<()> {
                callback.bind(py).call1((record_dict(py, record)?,))?;
                Ok(())
            });
            if let Err(e) = result {
                self.error.get_or_insert(e);
                self.interrupt.store(true, Ordering::Relaxed);
            }
        }
    }
    fn on_end(&mut self, _: &RunSummary) {}
}

/// The parameters of a new agent: a full parameter set (JSON, as `hfriq params` prints it), or
/// a preset (the environment's default without one, its expert preset with `experts`), then
/// `optimize`, then dotted settings.
fn parameters(
    spec: &EnvSpec,
    experts: bool,
    preset_name: Option<&str>,
    params_json: Option<&str>,
    optimize: bool,
    settings: &[(String, String)],
) -> PyResult<FriqParams> {
    let mut params = match (params_json, preset_name) {
        (Some(text), _) => serde_json::from_str(text).map_err(|e| {
            parse_error(
                format!("params:{}:{}: {e}", e.line(), e.column()),
                "params".into(),
                Some(e.line()),
                Some(e.column()),
            )
        })?,
        // The registry's: an environment hfriq does not ship has `friq`, its generic preset.
        (None, name) => preset(name.unwrap_or(default_preset(spec, experts)), spec).map_err(learn_error)?,
    };
    if optimize {
        params.optimize_for(spec);
    }
    for (key, json) in crate::experiment::parse_settings(settings.to_vec())? {
        params.set(&key, json).map_err(|e| parameter_error(&key, e.to_string()))?;
    }
    Ok(params)
}

/// How an agent learns: a preset or full parameters, settings by dotted path, expert rules
/// (their text or a path) and their q, the seed, the knowledge-base optimisation, and a rule
/// base to start from.
#[pyclass(module = "hfriq._core", frozen, get_all)]
#[derive(Debug, Clone, Default)]
pub struct LearnerConfig {
    /// A preset's name (the environment's default without one).
    pub preset: Option<String>,
    /// Full parameters as JSON, as `hfriq params` prints them.
    pub params: Option<String>,
    /// `(dotted path, JSON value)` settings, applied in order.
    pub settings: Vec<(String, String)>,
    /// The text of a `.rules` file.
    pub experts: Option<String>,
    /// A `.rules` file.
    pub experts_path: Option<PathBuf>,
    /// The expert rules' q (the environment's expert q without one).
    pub q_init: Option<f64>,
    /// The run's seed.
    pub seed: u64,
    /// The knowledge-base optimisation.
    pub optimize: bool,
    /// A rule base to start from instead of the corner rules.
    pub start_from: Option<PathBuf>,
}

#[pymethods]
impl LearnerConfig {
    #[new]
    #[pyo3(signature = (*, preset=None, params=None, settings=Vec::new(), experts=None, experts_path=None,
        q_init=None, seed=None, optimize=false, start_from=None))]
    #[allow(clippy::too_many_arguments)]
    fn new(
        preset: Option<String>,
        params: Option<String>,
        settings: Vec<(String, String)>,
        experts: Option<String>,
        experts_path: Option<PathBuf>,
        q_init: Option<f64>,
        seed: Option<&Bound<'_, PyAny>>,
        optimize: bool,
        start_from: Option<PathBuf>,
    ) -> PyResult<Self> {
        let seed = unsigned_or_none("seed", seed)?.unwrap_or(0);
        Ok(Self { preset, params, settings, experts, experts_path, q_init, seed, optimize, start_from })
    }
}

/// A run's summary so far, read by field.
#[pyclass(module = "hfriq._core", frozen, get_all)]
#[derive(Debug, Clone)]
pub struct Summary {
    /// Episodes run.
    pub episodes: usize,
    /// Rules in the base.
    pub rules: usize,
    /// Whether the stop test has passed.
    pub converged: bool,
    /// Steps of the last episode.
    pub final_steps: usize,
    /// Total reward of the last episode.
    pub final_reward: f64,
    /// Environment steps in all.
    pub total_steps: usize,
}

/// hfriq's learner for one environment, with the state of its run.
#[pyclass(module = "hfriq._core")]
pub struct AgentCore {
    trainer: Trainer<FriqLearner>,
    spec: EnvSpec,
    /// The built-in environment it was made for, if it was.
    builtin: Option<String>,
    interrupt: Arc<AtomicBool>,
}

#[pymethods]
impl AgentCore {
    /// An agent for `env`, a built-in environment's name or the `EnvSpec` of one Python
    /// drives, learning as `learner` says.
    #[staticmethod]
    fn create(env: &Bound<'_, PyAny>, learner: &LearnerConfig) -> PyResult<Self> {
        let (builtin, spec) = if let Ok(env_name) = env.extract::<String>() {
            let spec = registry::make(&env_name).map_err(|e| parameter_error("env", e.to_string()))?.spec().clone();
            (Some(env_name), spec)
        } else if let Ok(spec) = env.extract::<PyRef<'_, PyEnvSpec>>() {
            (None, spec.to_spec()?)
        } else {
            let names: Vec<&str> = registry::entries().map(|e| e.id).collect();
            return Err(pyo3::exceptions::PyTypeError::new_err(format!(
                "env: expected the name of a built-in environment (one of {}), got {}",
                names.join(", "),
                type_name(env)
            )));
        };
        let LearnerConfig { preset, params, settings, experts, experts_path, q_init, seed, optimize, start_from } =
            learner.clone();
        // A built-in environment's preset as it is: the saved rule base names it, so that
        // `hfriq evaluate` and `distill` read it with the same interpolation.
        let preset_as_is = builtin.is_some() && params.is_none() && settings.is_empty();
        let with_experts = experts.is_some() || experts_path.is_some();
        let params = parameters(&spec, with_experts, preset.as_deref(), params.as_deref(), optimize, &settings)?;
        let schema = ExpertSchema { dimensions: &params.rules.dimensions, actions: &spec.actions };
        let expert_base = match (&experts, &experts_path) {
            (Some(text), _) => Some(parse_expert_rules(text, Path::new("<experts>"), schema).map_err(expert_error)?),
            (None, Some(path)) => Some(load_expert_rules(path, schema).map_err(expert_error)?),
            (None, None) => None,
        };
        let mut run = RunBuilder::new(params.clone(), &spec).seed(seed);
        if preset_as_is {
            run = run.preset(preset.as_deref().unwrap_or(default_preset(&spec, with_experts)));
        }
        if let Some(base) = expert_base {
            run = run.experts(base, q_init.unwrap_or_else(|| registry::expert_q(&spec)));
        }
        if let Some(path) = &start_from {
            let base = load_start(path)?;
            let found: Vec<&str> = base.dimensions().iter().map(|d| d.name.as_str()).collect();
            let expected: Vec<&str> = params.rules.dimensions.iter().map(|d| d.name.as_str()).collect();
            if found != expected {
                return Err(parse_error(
                    format!(
                        "{}: dimensions: the rule base has ({}), the environment needs ({})",
                        path.display(),
                        found.join(", "),
                        expected.join(", ")
                    ),
                    path.display().to_string(),
                    None,
                    None,
                ));
            }
            run = run.starting_from(base);
        }
        let mut trainer = run.build().map_err(learn_error)?;
        let interrupt = Arc::new(AtomicBool::new(false));
        trainer.set_interrupt(interrupt.clone());
        Ok(Self { trainer, spec, builtin, interrupt })
    }

    /// The environment's description.
    fn spec(&self) -> PyEnvSpec {
        PyEnvSpec::of(&self.spec)
    }

    /// The parameters, as `hfriq params` prints them.
    fn params_json(&self) -> PyResult<String> {
        serde_json::to_string_pretty(self.trainer.learner().config().params())
            .map_err(|e| crate::errors::RunError::new_err(e.to_string()))
    }

    /// Episodes run so far.
    fn episodes(&self) -> usize {
        self.trainer.episodes()
    }

    /// Whether the run is over (the stop test passed, or the episode budget is spent).
    fn is_done(&self) -> bool {
        self.trainer.is_done()
    }

    /// The run so far: (episodes, rules, converged, final steps, final reward, total steps).
    fn summary(&self) -> Summary {
        let s = self.trainer.summary();
        Summary {
            episodes: s.episodes,
            rules: s.rules,
            converged: s.converged,
            final_steps: s.final_steps,
            final_reward: s.final_reward,
            total_steps: s.total_steps,
        }
    }

    /// The environment the rule base saved at `path` names, if any.
    #[staticmethod]
    fn environment_of(path: PathBuf) -> PyResult<Option<String>> {
        Ok(load_start(&path)?.env().map(str::to_string))
    }

    /// The run's last greedy evaluation on fresh seeds (JSON), where the stop test made one.
    fn evaluation_json(&self) -> Option<String> {
        self.trainer.summary().evaluation.and_then(|e| serde_json::to_string(&e).ok())
    }

    /// Learn on the Python environment `env` (Gymnasium's `reset` and `step`), giving it
    /// `actions[i]` for action `i`, until the stop test passes, the episode budget is spent,
    /// or `max_episodes` more have run, or the episode in which `total_timesteps` more
    /// environment steps were reached has ended (the name `learn` gives it, so that its errors
    /// name it); returns the episodes' records.
    #[pyo3(signature = (env, actions, max_episodes=None, callback=None, progress=false, total_timesteps=None))]
    #[allow(clippy::too_many_arguments)] // Python's keyword arguments
    fn fit<'py>(
        &mut self,
        py: Python<'py>,
        env: Py<PyAny>,
        actions: Vec<Py<PyAny>>,
        max_episodes: Option<&Bound<'_, PyAny>>,
        callback: Option<Py<PyAny>>,
        progress: bool,
        total_timesteps: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let (max_episodes, max_steps) =
            (unsigned_or_none("max_episodes", max_episodes)?, unsigned_or_none("total_timesteps", total_timesteps)?);
        if actions.len() != self.spec.actions.len() {
            return Err(parameter_error(
                "actions",
                format!("{} Gymnasium actions for {} hfriq actions", actions.len(), self.spec.actions.len()),
            ));
        }
        self.interrupt.store(false, Ordering::Relaxed);
        let budget = self.budget(max_episodes);
        // No steps asked for: no episode (stable-baselines3's learn(0) learns nothing).
        if budget == 0 || self.trainer.is_done() || max_steps == Some(0) {
            return Ok(Vec::new());
        }
        let mut python_env = PyEnvironment::new(self.spec.clone(), env, actions, self.interrupt.clone());
        let mut records = Records::new(callback, progress, budget as u64, self.interrupt.clone());
        let (start, start_steps) = (self.trainer.episodes(), self.trainer.summary().total_steps);
        // As in `train`: an interrupt or a failure inside an episode leaves the agent after its
        // last whole one.
        let mut last_whole = self.trainer.clone();
        let outcome = self.trainer.run_until(&mut python_env, &mut [&mut records], |t, _, _| {
            last_whole = t.clone();
            Ok::<_, LearnError>(spent(t, start, budget, start_steps, max_steps))
        });
        records.finish();
        if outcome.is_err() {
            self.trainer = last_whole;
        }
        if let Some(e) = python_env.take_error().or(records.error.take()) {
            return Err(e);
        }
        outcome.map_err(learn_error)?;
        records.records.iter().map(|r| record_dict(py, r)).collect()
    }

    /// Learn on the built-in environment the agent was made for, wholly in Rust with the
    /// interpreter released; Ctrl-C stops it within a tenth of a second. `total_timesteps`
    /// as for `fit`.
    #[pyo3(signature = (max_episodes=None, progress=false, total_timesteps=None))]
    fn train<'py>(
        &mut self,
        py: Python<'py>,
        max_episodes: Option<&Bound<'_, PyAny>>,
        progress: bool,
        total_timesteps: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Vec<Bound<'py, PyDict>>> {
        let (max_episodes, max_steps) =
            (unsigned_or_none("max_episodes", max_episodes)?, unsigned_or_none("total_timesteps", total_timesteps)?);
        let Some(name) = self.builtin.clone() else {
            return Err(parameter_error(
                "env",
                "train runs on a built-in environment; use fit for a Python one".into(),
            ));
        };
        let mut environment = registry::make(&name).map_err(|e| parameter_error("env", e.to_string()))?;
        self.interrupt.store(false, Ordering::Relaxed);
        let budget = self.budget(max_episodes);
        if budget == 0 || self.trainer.is_done() || max_steps == Some(0) {
            return Ok(Vec::new());
        }
        let mut records = Records::new(None, progress, budget as u64, self.interrupt.clone());
        let (start, start_steps) = (self.trainer.episodes(), self.trainer.summary().total_steps);
        let interrupt = self.interrupt.clone();
        // The trainer after its last whole episode: an interrupt or a failure (a numerical one
        // may have left values that are not finite) inside an episode leaves the agent as it
        // stood then, learning and count together, so that it can go on and be saved.
        let mut last_whole = self.trainer.clone();
        let trainer = &mut self.trainer;
        let (outcome, signal) = py.detach(|| {
            std::thread::scope(|scope| {
                let worker = scope.spawn(|| {
                    let outcome = trainer.run_until(environment.as_mut(), &mut [&mut records], |t, _, _| {
                        last_whole = t.clone();
                        Ok::<_, LearnError>(spent(t, start, budget, start_steps, max_steps))
                    });
                    interrupt.store(true, Ordering::Relaxed);
                    outcome
                });
                // Python's signal handlers run on this thread only when it asks.
                let mut signal = None;
                while !worker.is_finished() {
                    std::thread::sleep(Duration::from_millis(20));
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        signal = Some(e);
                        interrupt.store(true, Ordering::Relaxed);
                    }
                }
                let outcome = worker.join().unwrap_or(Err(LearnError::Interrupted { episode: 0 }));
                (outcome, signal)
            })
        });
        records.finish();
        if outcome.is_err() {
            self.trainer = last_whole;
        }
        if let Some(e) = signal {
            return Err(e);
        }
        outcome.map_err(learn_error)?;
        records.records.iter().map(|r| record_dict(py, r)).collect()
    }

    /// The action index for `observation` in an episode the caller drives: the first of a
    /// new episode (its reset observation), or the one chosen at the last `observe`.
    /// The observation is checked either way: mid-episode it is not used, but one that is no
    /// observation is a mistake in the caller's loop.
    fn act(&mut self, observation: Bound<'_, PyAny>) -> PyResult<usize> {
        let obs = self.read("observation", &observation)?;
        if let Some(action) = self.trainer.online_action() {
            return Ok(action);
        }
        self.trainer.start_online_episode(&self.spec, &obs).map_err(learn_error)
    }

    /// One step of the caller's episode: `action` (the one `act` gave) led to `reward` and
    /// `next_observation`. Returns the episode's record when it has ended.
    fn observe<'py>(
        &mut self,
        py: Python<'py>,
        action: &Bound<'_, PyAny>,
        reward: f64,
        next_observation: Bound<'_, PyAny>,
        terminated: &Bound<'_, PyAny>,
        truncated: &Bound<'_, PyAny>,
    ) -> PyResult<Option<Bound<'py, PyDict>>> {
        let action: usize = unsigned("action", action)?;
        let (terminated, truncated) = (flag("terminated", terminated)?, flag("truncated", truncated)?);
        match self.trainer.online_action() {
            None => return Err(crate::errors::value_error("observe: no episode under way; call act first".into())),
            Some(expected) if expected != action => {
                return Err(crate::errors::value_error(format!(
                    "observe: action {action} is not the action act gave ({expected})"
                )));
            }
            Some(_) => {}
        }
        let obs = self.read("next_observation", &next_observation)?;
        self.interrupt.store(false, Ordering::Relaxed);
        let result = StepOutcome { reward, terminated, truncated };
        match self.trainer.online_step(&self.spec, result, &obs).map_err(learn_error)? {
            Some(record) => Ok(Some(record_dict(py, &record)?)),
            None => Ok(None),
        }
    }

    /// The greedy action index at `observation` (learning off).
    fn greedy_action(&mut self, observation: Bound<'_, PyAny>) -> PyResult<usize> {
        let obs = self.read("observation", &observation)?;
        Ok(self.trainer.greedy_action(&self.spec, &obs).map_err(learn_error)?.0)
    }

    /// The greedy action index at `observation`, or the list of them for a batch (a 2-D
    /// array or a sequence of observations, one a row), as stable-baselines3's `predict`.
    fn predict<'py>(&mut self, py: Python<'py>, observation: Bound<'py, PyAny>) -> PyResult<Bound<'py, PyAny>> {
        if !is_batch(&observation) {
            return Ok(self.greedy_action(observation)?.into_pyobject(py)?.into_any());
        }
        let rows = observation.call_method0("tolist").unwrap_or_else(|_| observation.clone());
        let mut actions = Vec::new();
        for (i, row) in rows.try_iter()?.enumerate() {
            let mut obs = vec![0.0; self.spec.observation.len()];
            read_observation(&format!("observation[{i}]"), &row?, &mut obs)?;
            actions.push(self.trainer.greedy_action(&self.spec, &obs).map_err(learn_error)?.0);
        }
        actions.into_pyobject(py)
    }

    /// The Q value of every action at `observation`.
    fn q_values(&mut self, observation: Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        let obs = self.read("observation", &observation)?;
        self.trainer.action_values(&self.spec, &obs).map_err(learn_error)
    }

    /// The rule base as JSON (hfriq's rule-base format).
    fn rules_json(&self) -> String {
        rule_base_to_json(self.trainer.learner().rule_base())
    }

    /// Save the rule base (hfriq's rule-base JSON, written atomically). A missing folder is
    /// said as the CLI says it.
    fn save(&self, path: PathBuf) -> PyResult<()> {
        if let Some(folder) = path.parent().filter(|f| !f.as_os_str().is_empty() && !f.is_dir()) {
            return Err(pyo3::exceptions::PyFileNotFoundError::new_err(format!(
                "{}: the folder {} does not exist",
                path.display(),
                folder.display()
            )));
        }
        save_rule_base(self.trainer.learner().rule_base(), &path).map_err(rule_error)
    }

    /// The validation report of the injected expert rules, as JSON records.
    fn validation_json(&self) -> PyResult<String> {
        let rows = self.validation_rows()?;
        serde_json::to_string(&rows).map_err(|e| crate::errors::RunError::new_err(e.to_string()))
    }

    /// Write the validation report: Markdown at `path`, CSV and SVG beside it.
    #[pyo3(signature = (path, title=None))]
    fn write_report(&self, path: PathBuf, title: Option<String>) -> PyResult<()> {
        let learner = self.trainer.learner();
        let title = title.unwrap_or_else(|| format!("Expert validation report ({})", self.spec.name));
        let report = ValidationReport::of(
            learner.rule_base(),
            learner.config().five(),
            &self.spec.actions,
            &self.spec.name,
            &title,
        )
        .map_err(|e| match e {
            PlotError::NoData(message) => crate::errors::value_error(message),
            other => crate::errors::RunError::new_err(other.to_string()),
        })?;
        report.write(&path).map_err(|(p, e)| {
            pyo3::exceptions::PyOSError::new_err(format!("{}: {}", p.display(), crate::errors::io_reason(&e)))
        })
    }
}

/// The rule base saved at `path`, to start from. One without rules is refused here, as the
/// CLI does: nothing can be concluded from it, and `predict` or `train` would fail later.
fn load_start(path: &Path) -> PyResult<RuleBase> {
    load_rule_base_with_rules(path).map_err(rule_error)
}

/// Whether a call that began at episode `start` and step `start_steps` has spent its
/// `budget` of episodes, or its `max_steps` of environment steps.
fn spent(t: &Trainer<FriqLearner>, start: usize, budget: usize, start_steps: usize, max_steps: Option<usize>) -> Flow {
    let steps = t.summary().total_steps - start_steps;
    if t.episodes() - start >= budget || max_steps.is_some_and(|m| steps >= m) { Flow::Stop } else { Flow::Continue }
}

impl AgentCore {
    /// Episodes a call may run: `max_episodes` (0: none), or what the episode budget leaves.
    fn budget(&self, max_episodes: Option<usize>) -> usize {
        let limit = self.trainer.learner().config().params().episode.max_episodes;
        max_episodes.unwrap_or_else(|| limit.saturating_sub(self.trainer.episodes()))
    }

    /// The observation argument `name`: a single one (a batch is said to be one, where it
    /// would read as an observation whose values are not numbers).
    fn read(&self, name: &str, observation: &Bound<'_, PyAny>) -> PyResult<Vec<f64>> {
        let mut obs = vec![0.0; self.spec.observation.len()];
        read_observation(name, observation, &mut obs).map_err(|e| {
            if is_batch(observation) {
                crate::errors::value_error(format!(
                    "{name}: a single observation of {} values; predict takes a batch",
                    obs.len()
                ))
            } else {
                e
            }
        })?;
        Ok(obs)
    }

    fn validation_rows(&self) -> PyResult<Vec<hfriq::knowledge::ExpertFate>> {
        let learner = self.trainer.learner();
        validation_report(learner.rule_base(), learner.config().five(), &self.spec.actions)
            .map_err(|e| crate::errors::RunError::new_err(e.to_string()))
    }
}

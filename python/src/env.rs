//! Environments across the language boundary: a Python (Gymnasium) environment as an hfriq
//! [`Environment`], so hfriq's own training loop runs on it; and hfriq's built-in
//! environments as Python objects, which `hfriq.make` wraps as `gymnasium.Env`s.

use crate::errors::type_name;
use hfriq::env::{ActionSpace, EnvSpec, Environment, ObservationDim, StepOutcome, Terminal};
use hfriq::registry;
use pyo3::exceptions::PyTypeError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList, PyTuple};
use std::sync::Arc;
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

/// A Python environment with Gymnasium's `reset(seed=...)` and `step(action)`, driven by
/// hfriq's trainer. Step `i` of hfriq's action set passes `actions[i]` to `step` (the
/// Gymnasium action: an index, or an array for a `Box` space).
///
/// Python errors cannot pass through [`Environment`]'s methods: the first one is kept, the
/// interrupt flag set (the trainer stops at its next step), and the caller raises it. Ctrl-C
/// is noticed at every step the same way.
pub struct PyEnvironment {
    spec: EnvSpec,
    env: Py<PyAny>,
    actions: Vec<Py<PyAny>>,
    interrupt: Arc<AtomicBool>,
    error: Mutex<Option<PyErr>>,
}

impl PyEnvironment {
    pub fn new(spec: EnvSpec, env: Py<PyAny>, actions: Vec<Py<PyAny>>, interrupt: Arc<AtomicBool>) -> Self {
        Self { spec, env, actions, interrupt, error: Mutex::new(None) }
    }

    /// The Python error that stopped the run, if one did.
    pub fn take_error(&self) -> Option<PyErr> {
        self.error.lock().ok().and_then(|mut e| e.take())
    }

    fn fail(&self, e: PyErr) {
        if let Ok(mut slot) = self.error.lock() {
            slot.get_or_insert(e);
        }
        self.interrupt.store(true, Ordering::Relaxed);
    }

    fn failed(&self) -> bool {
        self.error.lock().map_or(true, |e| e.is_some())
    }
}

/// An observation (a numpy array or a sequence of numbers), the argument `name`, into `out`.
/// What is not one is a `TypeError` in Python's terms (PyO3's own speaks of `Vec`).
pub fn read_observation(name: &str, obs: &Bound<'_, PyAny>, out: &mut [f64]) -> PyResult<()> {
    let list = obs.call_method0("tolist").unwrap_or_else(|_| obs.clone());
    let values = match list.extract::<Vec<f64>>() {
        Ok(values) => values,
        Err(_) => return Err(not_numbers(name, obs, &list)),
    };
    if values.len() != out.len() {
        return Err(crate::errors::value_error(format!(
            "{name}: an observation of {} values where the environment has {}",
            values.len(),
            out.len()
        )));
    }
    if let Some((k, x)) = values.iter().enumerate().find(|(_, x)| !x.is_finite()) {
        // A grid would snap it to an edge and answer as if it were a state.
        return Err(crate::errors::value_error(format!("{name}[{k}] is {x}: observations must be finite")));
    }
    out.copy_from_slice(&values);
    Ok(())
}

/// Whether `obs` is a batch of observations, one a row: a 2-D array, or a non-empty
/// sequence of sequences (stable-baselines3 tells a batch by its shape too).
pub fn is_batch(obs: &Bound<'_, PyAny>) -> bool {
    let ndim = |x: &Bound<'_, PyAny>| x.getattr("ndim").and_then(|n| n.extract::<usize>()).ok();
    if let Some(n) = ndim(obs) {
        return n == 2;
    }
    let is_sequence = |x: &Bound<'_, PyAny>| x.is_instance_of::<PyList>() || x.is_instance_of::<PyTuple>();
    let is_row = |x: &Bound<'_, PyAny>| is_sequence(x) || ndim(x) == Some(1);
    is_sequence(obs)
        && obs.len().is_ok_and(|n| n > 0)
        && obs.try_iter().is_ok_and(|mut items| items.all(|x| x.is_ok_and(|x| is_row(&x))))
}

/// Why `list` (the observation argument `name`, `obs`, as a list) is not a sequence of
/// numbers: the first item that is no number, or what it is.
fn not_numbers(name: &str, obs: &Bound<'_, PyAny>, list: &Bound<'_, PyAny>) -> PyErr {
    // PyO3 refuses a `str` as a sequence.
    match list.extract::<Vec<Bound<'_, PyAny>>>() {
        Ok(items) => match items.iter().enumerate().find(|(_, x)| x.extract::<f64>().is_err()) {
            Some((k, x)) => PyTypeError::new_err(format!("{name}[{k}]: expected a number, got {}", type_name(x))),
            None => PyTypeError::new_err(format!("{name}: expected a sequence of numbers")),
        },
        Err(_) => PyTypeError::new_err(format!("{name}: expected a sequence of numbers, got {}", type_name(obs))),
    }
}

impl Environment for PyEnvironment {
    fn spec(&self) -> &EnvSpec {
        &self.spec
    }

    fn reset(&mut self, seed: Option<u64>, observation: &mut [f64]) {
        if self.failed() {
            return;
        }
        let result = Python::attach(|py| -> PyResult<()> {
            let kwargs = PyDict::new(py);
            kwargs.set_item("seed", seed)?;
            let out = self.env.bind(py).call_method("reset", (), Some(&kwargs))?;
            let obs = out.cast::<PyTuple>().map_or_else(|_| Ok(out.clone()), |t| t.get_item(0))?;
            read_observation("observation", &obs, observation)
        });
        if let Err(e) = result {
            self.fail(e);
        }
    }

    fn step(&mut self, action: usize, observation: &mut [f64]) -> StepOutcome {
        let ended = StepOutcome { reward: 0.0, terminated: false, truncated: true };
        if self.failed() {
            return ended;
        }
        let result = Python::attach(|py| -> PyResult<StepOutcome> {
            py.check_signals()?;
            let out = self.env.bind(py).call_method1("step", (self.actions[action].bind(py),))?;
            // Gymnasium's five values: an old four-value `step` would have its `done` read
            // as `terminated` and its info dict as `truncated`.
            let expected = "expected Gymnasium's five values (observation, reward, terminated, truncated, info)";
            let t = out
                .cast::<PyTuple>()
                .map_err(|_| PyTypeError::new_err(format!("step() returned a {}: {expected}", type_name(&out))))?;
            if t.len() != 5 {
                return Err(PyTypeError::new_err(format!("step() returned {} values: {expected}", t.len())));
            }
            read_observation("observation", &t.get_item(0)?, observation)?;
            let reward = t.get_item(1)?;
            Ok(StepOutcome {
                reward: reward.extract().map_err(|_| {
                    PyTypeError::new_err(format!("step()'s reward: expected a number, got {}", type_name(&reward)))
                })?,
                terminated: crate::errors::flag("step()'s terminated", &t.get_item(2)?)?,
                truncated: crate::errors::flag("step()'s truncated", &t.get_item(3)?)?,
            })
        });
        result.unwrap_or_else(|e| {
            self.fail(e);
            ended
        })
    }
}

/// What an environment looks like from Python, read by field: its name, observation
/// dimensions, action dimension and values, action space, time limit and what a terminal
/// state means. Python builds one for a Gymnasium environment of its own; a built-in
/// environment gives its own.
#[pyclass(module = "hfriq._core", name = "EnvSpec", frozen, get_all)]
#[derive(Debug, Clone)]
pub struct PyEnvSpec {
    /// The environment's name (a Gymnasium id, or a built-in name).
    pub name: String,
    /// Each observation dimension as `(name, lo, hi)`.
    pub observation: Vec<(String, f64, f64)>,
    /// The action dimension's name.
    pub action_name: String,
    /// The action values FRIQ chooses among.
    pub actions: Vec<f64>,
    /// `(lo, hi)` of a continuous action space, `None` for a discrete one.
    pub continuous: Option<(f64, f64)>,
    /// Steps after which the environment truncates an episode, if it does.
    pub time_limit: Option<usize>,
    /// What a terminal state means: `goal`, `failure`, `never` or `upright` (never
    /// terminates; succeeds when the observation `(cos θ, sin θ, θ̇)` ends with cos θ ≥ 0.9
    /// and |θ̇| ≤ 1).
    pub terminal: String,
}

#[pymethods]
impl PyEnvSpec {
    #[new]
    #[pyo3(signature = (*, name, observation, actions, action_name="action".to_string(), continuous=None,
        time_limit=None, terminal="goal".to_string()))]
    fn new(
        name: String,
        observation: Vec<(String, f64, f64)>,
        actions: Vec<f64>,
        action_name: String,
        continuous: Option<(f64, f64)>,
        time_limit: Option<&Bound<'_, PyAny>>,
        terminal: String,
    ) -> PyResult<Self> {
        let time_limit = crate::errors::unsigned_or_none("time_limit", time_limit)?;
        let spec = Self { name, observation, action_name, actions, continuous, time_limit, terminal };
        spec.to_spec()?;
        Ok(spec)
    }

    fn __repr__(&self) -> String {
        format!("EnvSpec(name={:?}, actions={:?}, time_limit={:?})", self.name, self.actions, self.time_limit)
    }
}

impl PyEnvSpec {
    /// The Python view of `spec`.
    pub fn of(spec: &EnvSpec) -> Self {
        let continuous = match spec.action_space {
            ActionSpace::Discrete => None,
            ActionSpace::Continuous { lo, hi } => Some((lo, hi)),
        };
        let terminal = match spec.terminal {
            Terminal::Goal => "goal",
            Terminal::Failure => "failure",
            Terminal::Never => "never",
            Terminal::Upright => "upright",
        };
        Self {
            name: spec.name.clone(),
            observation: spec.observation.iter().map(|o| (o.name.clone(), o.lo, o.hi)).collect(),
            action_name: spec.action_name.clone(),
            actions: spec.actions.clone(),
            continuous,
            time_limit: spec.time_limit,
            terminal: terminal.into(),
        }
    }

    /// The library's spec of this description.
    ///
    /// # Errors
    /// A `ParameterError` naming `terminal` when it is none of `goal`, `failure`, `never`, `upright`.
    pub fn to_spec(&self) -> PyResult<EnvSpec> {
        custom_spec(
            self.name.clone(),
            self.observation.clone(),
            self.action_name.clone(),
            self.actions.clone(),
            self.continuous,
            self.time_limit,
            &self.terminal,
        )
    }
}

/// An environment Python describes: its name, observation dimensions `(name, lo, hi)`, the
/// action dimension's name, the action values, whether the space is continuous (`(lo, hi)`),
/// its time limit and what termination means (`goal`, `failure`, `never` or `upright`).
fn custom_spec(
    name: String,
    observation: Vec<(String, f64, f64)>,
    action_name: String,
    actions: Vec<f64>,
    continuous: Option<(f64, f64)>,
    time_limit: Option<usize>,
    terminal: &str,
) -> PyResult<EnvSpec> {
    let terminal = match terminal {
        "goal" => Terminal::Goal,
        "failure" => Terminal::Failure,
        "never" => Terminal::Never,
        "upright" => Terminal::Upright,
        other => {
            return Err(crate::errors::parameter_error(
                "terminal",
                format!("terminal: '{other}' is none of goal, failure, never, upright"),
            ));
        }
    };
    if observation.is_empty() {
        // With no state to tell apart, the rule base would be the actions alone.
        return Err(crate::errors::parameter_error(
            "observation",
            "observation: no dimensions; an environment needs at least one".into(),
        ));
    }
    // The trainer hands these to the environment as they are.
    for (i, &a) in actions.iter().enumerate() {
        let outside = continuous.is_some_and(|(lo, hi)| !(lo..=hi).contains(&a));
        if !a.is_finite() || outside {
            let within = continuous.map_or(String::new(), |(lo, hi)| format!(" within the action space [{lo}, {hi}]"));
            return Err(crate::errors::parameter_error(
                "actions",
                format!("actions[{i}]: {a} must be a finite number{within}"),
            ));
        }
    }
    let reward_scale = time_limit.map_or(1000.0, |t| t as f64);
    Ok(EnvSpec {
        name,
        observation: observation.into_iter().map(|(n, lo, hi)| ObservationDim::new(&n, lo, hi)).collect(),
        action_name,
        actions,
        action_space: continuous.map_or(ActionSpace::Discrete, |(lo, hi)| ActionSpace::Continuous { lo, hi }),
        terminal,
        time_limit,
        reward_scale,
    })
}

/// One of hfriq's built-in environments, stepped from Python.
#[pyclass(module = "hfriq._core")]
pub struct BuiltinEnv {
    env: Mutex<Box<dyn Environment>>,
    spec: EnvSpec,
}

#[pymethods]
impl BuiltinEnv {
    #[new]
    fn new(name: &str) -> PyResult<Self> {
        let env = registry::make(name).map_err(|e| crate::errors::parameter_error("env", e.to_string()))?;
        let spec = env.spec().clone();
        Ok(Self { env: Mutex::new(env), spec })
    }

    /// The environment's description.
    fn spec(&self) -> PyEnvSpec {
        PyEnvSpec::of(&self.spec)
    }

    /// Start an episode; returns the observation.
    #[pyo3(signature = (seed=None))]
    fn reset(&self, seed: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<f64>> {
        let seed = crate::errors::unsigned_or_none("seed", seed)?;
        let mut obs = vec![0.0; self.spec.observation.len()];
        self.lock()?.reset(seed, &mut obs);
        Ok(obs)
    }

    /// Apply action number `action`; returns (observation, reward, terminated, truncated).
    fn step(&self, action: &Bound<'_, PyAny>) -> PyResult<(Vec<f64>, f64, bool, bool)> {
        let action: usize = crate::errors::unsigned("action", action)?;
        if action >= self.spec.actions.len() {
            return Err(crate::errors::value_error(format!(
                "action: {action} is not one of the {} actions (0 to {})",
                self.spec.actions.len(),
                self.spec.actions.len().saturating_sub(1)
            )));
        }
        let mut obs = vec![0.0; self.spec.observation.len()];
        let out = self.lock()?.step(action, &mut obs);
        Ok((obs, out.reward, out.terminated, out.truncated))
    }

    /// Apply a value of a continuous action space; returns what `step` returns. A value
    /// outside the space is refused: the environment would clamp it, and a NaN would make
    /// its state NaN.
    fn step_continuous(&self, value: f64) -> PyResult<(Vec<f64>, f64, bool, bool)> {
        if let ActionSpace::Continuous { lo, hi } = self.spec.action_space
            && !(lo..=hi).contains(&value)
        {
            return Err(crate::errors::value_error(format!("action: {value} is not in the action space [{lo}, {hi}]")));
        }
        let mut obs = vec![0.0; self.spec.observation.len()];
        match self.lock()?.step_continuous(value, &mut obs) {
            Some(out) => Ok((obs, out.reward, out.terminated, out.truncated)),
            None => Err(crate::errors::value_error(format!("{} has a discrete action space", self.spec.name))),
        }
    }
}

impl BuiltinEnv {
    fn lock(&self) -> PyResult<std::sync::MutexGuard<'_, Box<dyn Environment>>> {
        self.env.lock().map_err(|_| crate::errors::value_error("the environment's lock is poisoned".into()))
    }
}

/// The names of the built-in environments and a line about each.
#[pyfunction]
pub fn environments() -> Vec<(String, String)> {
    registry::entries().map(|e| (e.id.to_string(), e.about.to_string())).collect()
}

/// The Gymnasium ids hfriq has bit-exact twins of, each with its twin's name
/// (`("CartPole-v1", "gym-cart-pole")`).
#[pyfunction]
pub fn gymnasium_twins() -> Vec<(String, String)> {
    registry::entries().filter_map(|e| e.gymnasium_id.map(|id| (id.to_string(), e.id.to_string()))).collect()
}

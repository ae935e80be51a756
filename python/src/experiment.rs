//! Experiments from Python: plans as JSON run specs (one per run), so that any executor (the
//! local thread pool, or Ray tasks over shards) can run them, and the tables of their results.

use crate::errors::{experiment_error, expert_error, learn_error, parameter_error, unsigned, unsigned_or_none};
use hfriq::experiment::{
    self, COMPARISON_TITLE, CorrectBase, ExperimentError, PAPER_TABLE1, RunResult, RunSpec, SweepSpec, Table1Request,
    case_order, case_rows, comparison_markdown, comparison_rows, execute_until, table_markdown,
};
use hfriq::registry;
use hfriq::registry::preset;
use hfriq::rules::{ExpertSchema, load_expert_rules};
use pyo3::prelude::*;
use std::path::Path;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

/// `(key, JSON text)` settings as the library takes them; a value that is not JSON is named.
pub(crate) fn parse_settings(pairs: Vec<(String, String)>) -> PyResult<Vec<(String, serde_json::Value)>> {
    pairs
        .into_iter()
        .map(|(key, value)| {
            let json = serde_json::from_str(&value)
                .map_err(|e| parameter_error(&key, format!("{key}: {value} is not a JSON value: {e}")))?;
            Ok((key, json))
        })
        .collect()
}

fn to_json<T: serde::Serialize>(value: &T) -> PyResult<String> {
    serde_json::to_string(value).map_err(|e| crate::errors::RunError::new_err(e.to_string()))
}

fn from_json<T: serde::de::DeserializeOwned>(what: &str, text: &str) -> PyResult<T> {
    serde_json::from_str(text).map_err(|e| parameter_error(what, format!("{what}: {e}")))
}

/// The runs of Table 1 as JSON run specs: `seeds` runs of each of its ten cases on Mountain
/// car, case I with `reference_preset` and the others with `preset_name` (Mountain car's
/// `friq-reference` and `hfriq` without them), the correct base from `correct` (the text of a
/// `.rules` file; the repository's `experts/mountain_car/correct.rules` without one), the
/// expert rules at `q_init`, and `settings` (`(key, JSON)`) in every case and
/// `optimised_settings` in III.x, as `hfriq experiment table1` plans them.
#[pyfunction]
#[pyo3(signature = (seeds, base_seed=None, preset_name=None, correct=None, reference_preset=None, q_init=None,
    settings=Vec::new(), optimised_settings=Vec::new()))]
#[allow(clippy::too_many_arguments)]
pub fn plan_table1(
    seeds: &Bound<'_, PyAny>,
    base_seed: Option<&Bound<'_, PyAny>>,
    preset_name: Option<String>,
    correct: Option<String>,
    reference_preset: Option<String>,
    q_init: Option<f64>,
    settings: Vec<(String, String)>,
    optimised_settings: Vec<(String, String)>,
) -> PyResult<Vec<String>> {
    let request = Table1Request {
        seeds: unsigned("seeds", seeds)?,
        base_seed: unsigned_or_none("base_seed", base_seed)?.unwrap_or(0),
        correct: correct.map_or(CorrectBase::BuiltIn, |text| CorrectBase::Text { text, name: "<correct>".into() }),
        preset: preset_name,
        reference_preset,
        q_init,
        set: parse_settings(settings)?,
        set_optimised: parse_settings(optimised_settings)?,
    };
    let (specs, _) = request.plan().map_err(experiment_error)?;
    specs.iter().map(to_json).collect()
}

/// The runs of a sweep (the TOML text of a sweep spec, as `hfriq experiment sweep` reads it,
/// its expert file a path from the working folder) as JSON run specs.
#[pyfunction]
pub fn plan_sweep(spec: &str) -> PyResult<Vec<String>> {
    let sweep: SweepSpec = toml::from_str(spec).map_err(|e| parameter_error("sweep", format!("sweep spec: {e}")))?;
    let experts = match &sweep.expert {
        None => None,
        Some(path) => {
            let environment = registry::make(&sweep.env).map_err(|e| parameter_error("env", e.to_string()))?;
            let params = preset(sweep.preset_name(environment.spec()), environment.spec()).map_err(learn_error)?;
            let schema = ExpertSchema { dimensions: &params.rules.dimensions, actions: &environment.spec().actions };
            Some(load_expert_rules(Path::new(path), schema).map_err(expert_error)?)
        }
    };
    let specs = experiment::plan_sweep(&sweep, experts.as_ref()).map_err(experiment_error)?;
    specs.iter().map(to_json).collect()
}

/// The runs of the comparison as JSON run specs, as `hfriq experiment compare` plans them:
/// `seeds` runs of each learner (`friq`, `friq-dense`, HFRIQ with the expert rules of
/// `experts/gym/`, the tile-coding baseline) on each task of `envs` (the four Gymnasium tasks
/// without it), paired by seed, `settings` (`(key, JSON)`) in every FRIQ learner.
#[pyfunction]
#[pyo3(signature = (seeds, base_seed=None, envs=None, settings=Vec::new()))]
pub fn plan_compare(
    seeds: &Bound<'_, PyAny>,
    base_seed: Option<&Bound<'_, PyAny>>,
    envs: Option<Vec<String>>,
    settings: Vec<(String, String)>,
) -> PyResult<Vec<String>> {
    let (seeds, base_seed) = (unsigned("seeds", seeds)?, unsigned_or_none("base_seed", base_seed)?.unwrap_or(0));
    let envs = envs.unwrap_or_else(|| registry::gymnasium_tasks().iter().map(|e| (*e).to_string()).collect());
    let specs =
        experiment::plan_compare(&envs, seeds, base_seed, &parse_settings(settings)?).map_err(experiment_error)?;
    specs.iter().map(to_json).collect()
}

/// Run JSON run specs on `jobs` threads (0: all cores) with the interpreter released; returns
/// their results as JSON, in the order of the specs, whatever the thread count. Ctrl-C ends
/// the runs under way at their next step and raises `KeyboardInterrupt`.
#[pyfunction]
#[pyo3(signature = (specs, jobs=None))]
pub fn run_specs(py: Python<'_>, specs: Vec<String>, jobs: Option<&Bound<'_, PyAny>>) -> PyResult<Vec<String>> {
    let jobs: usize = unsigned_or_none("jobs", jobs)?.unwrap_or(0);
    let specs: Vec<RunSpec> = specs.iter().map(|s| from_json("run spec", s)).collect::<PyResult<_>>()?;
    let interrupt = Arc::new(AtomicBool::new(false));
    let (execution, signal) = py.detach(|| {
        std::thread::scope(|scope| {
            let worker = scope.spawn(|| execute_until(&specs, jobs, &interrupt, &|_, _| Ok(())));
            // Python's signal handlers run on this thread only when it asks.
            let mut signal = None;
            while !worker.is_finished() {
                std::thread::sleep(Duration::from_millis(20));
                if let Err(e) = Python::attach(|py| py.check_signals()) {
                    signal.get_or_insert(e);
                    interrupt.store(true, Ordering::Relaxed);
                }
            }
            let execution =
                worker.join().unwrap_or(Err(ExperimentError::Invalid("the experiment's worker thread failed".into())));
            (execution, signal)
        })
    });
    if let Some(e) = signal {
        return Err(e);
    }
    execution.map_err(experiment_error)?.results.iter().map(to_json).collect()
}

/// The table of results (JSON) of the runs planned as `specs` (JSON): per case in plan order,
/// runs, runs not converged, episodes, rules and the first stable episode (mean and standard
/// deviation of the converged runs), and for Table 1 the paper's figures. Returns the Markdown
/// table and its rows as JSON.
#[pyfunction]
#[pyo3(signature = (specs, results, title="Results"))]
pub fn case_table(specs: Vec<String>, results: Vec<String>, title: &str) -> PyResult<(String, String)> {
    let (order, results) = parse_runs(&specs, &results)?;
    let rows = case_rows(&results, &order, &PAPER_TABLE1);
    Ok((table_markdown(&rows, title), to_json(&rows)?))
}

/// The comparison table of results (JSON) of the runs planned as `specs` (JSON): per case in
/// plan order, runs, converged runs, episodes and environment steps to the stop test (mean,
/// standard deviation, median), rules or features, wall time, as `hfriq experiment compare`
/// writes `comparison.md`. Returns the Markdown table and its rows as JSON.
#[pyfunction]
#[pyo3(signature = (specs, results, title=COMPARISON_TITLE))]
pub fn comparison_table(specs: Vec<String>, results: Vec<String>, title: &str) -> PyResult<(String, String)> {
    let (order, results) = parse_runs(&specs, &results)?;
    let rows = comparison_rows(&results, &order);
    Ok((comparison_markdown(&rows, title), to_json(&rows)?))
}

/// The cases of the plan `specs` in their order, and the results, by case and index.
fn parse_runs(specs: &[String], results: &[String]) -> PyResult<(Vec<String>, Vec<RunResult>)> {
    let specs: Vec<RunSpec> = specs.iter().map(|s| from_json("run spec", s)).collect::<PyResult<_>>()?;
    let mut results: Vec<RunResult> = results.iter().map(|s| from_json("run result", s)).collect::<PyResult<_>>()?;
    results.sort_by(|a, b| (a.case.as_str(), a.index).cmp(&(b.case.as_str(), b.index)));
    Ok((case_order(&specs), results))
}

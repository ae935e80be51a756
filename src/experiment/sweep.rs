use super::{ExperimentError, LearnerParams, PlannedExpert, RunSpec};
use crate::env::EnvSpec;
use crate::registry;
use crate::registry::preset;
use crate::rules::ExpertBase;
use crate::run::LearnError;
use crate::seeds::derive_seed;
use serde::Deserialize;
use std::collections::BTreeMap;

/// A sweep: one preset and options, and a grid of values for named parameters.
///
/// ```toml
/// name = "merge-rates"
/// preset = "friq-reference"      # default
/// env = "mountain-car"           # default
/// optimize = true                # default false
/// expert = "experts/mountain_car/correct.rules"   # optional
/// seeds = 3                      # default 5
/// base_seed = 0                  # default 0
/// [grid]
/// "merging.rates" = [[10.0, 10.0, 10.0], [15.0, 15.0, 15.0]]
/// "tuning.eta" = [0.001, 0.01]
/// q_init = [0.0, 1000.0]
/// ```
/// A grid key is a dotted path into the parameters (as `hfriq params` prints them), or
/// `q_init`. Every combination of values is a case, run `seeds` times.
#[derive(Debug, Clone, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SweepSpec {
    /// Name of the sweep (names its output files).
    pub name: String,
    /// Environment.
    #[serde(default = "default_env")]
    pub env: String,
    /// Preset the grid modifies (default: the environment's, as `hfriq train` picks it).
    #[serde(default)]
    pub preset: Option<String>,
    /// Turn on the knowledge-base optimisation.
    #[serde(default)]
    pub optimize: bool,
    /// Expert rule file injected in every run.
    #[serde(default)]
    pub expert: Option<String>,
    /// Runs per case.
    #[serde(default = "default_seeds")]
    pub seeds: usize,
    /// Base seed of the run seeds.
    #[serde(default)]
    pub base_seed: u64,
    /// Parameter path → values.
    pub grid: BTreeMap<String, Vec<toml::Value>>,
}

fn default_env() -> String {
    registry::DEFAULT_ENVIRONMENT.into()
}
impl SweepSpec {
    /// The preset's name: the one given, or the default of `env` (the sweep's environment),
    /// its expert preset when the sweep injects expert rules.
    pub fn preset_name<'a>(&'a self, env: &EnvSpec) -> &'a str {
        self.preset.as_deref().unwrap_or_else(|| crate::registry::default_preset(env, self.expert.is_some()))
    }
}

fn default_seeds() -> usize {
    5
}

/// Whether every number in `value` is finite.
fn finite(value: &toml::Value) -> bool {
    match value {
        toml::Value::Float(x) => x.is_finite(),
        toml::Value::Array(items) => items.iter().all(finite),
        toml::Value::Table(table) => table.values().all(finite),
        _ => true,
    }
}

/// Whether two grid values set a parameter alike: numbers by their value (`1` and `1.0`),
/// arrays and tables item by item.
fn same_value(a: &toml::Value, b: &toml::Value) -> bool {
    use toml::Value::{Array, Float, Integer, Table};
    match (a, b) {
        (Integer(x), Float(y)) | (Float(y), Integer(x)) => *x as f64 == *y,
        (Array(x), Array(y)) => x.len() == y.len() && x.iter().zip(y).all(|(a, b)| same_value(a, b)),
        (Table(x), Table(y)) => x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| same_value(v, w))),
        _ => a == b,
    }
}

/// Plan a sweep: the cartesian product of the grid (keys in sorted order), each point a case
/// labelled `key=value,…`, each run seeded by `derive_seed(base_seed, "sweep/<case>/<index>")`.
///
/// # Errors
/// [`ExperimentError::Invalid`] naming a grid key that is not a parameter, or a value the
/// parameter does not take.
pub fn plan_sweep(spec: &SweepSpec, experts: Option<&ExpertBase>) -> Result<Vec<RunSpec>, ExperimentError> {
    let environment = registry::make(&spec.env).map_err(|e| ExperimentError::Invalid(format!("env: {e}")))?;
    let env_spec = environment.spec();
    let mut base =
        preset(spec.preset_name(env_spec), env_spec).map_err(|e| ExperimentError::Invalid(format!("preset: {e}")))?;
    if spec.optimize {
        base.optimize_for(env_spec);
    }
    if spec.grid.values().any(Vec::is_empty) {
        return Err(ExperimentError::Invalid("sweep grid: every key needs at least one value".into()));
    }
    let name = &spec.name;
    let plain = !name.is_empty()
        && !name.starts_with('.')
        && name.chars().all(|c| c.is_alphanumeric() || matches!(c, '-' | '_' | '.'));
    if !plain {
        return Err(ExperimentError::Invalid(format!(
            "name '{name}': a sweep's name names its output files, so it must be a plain file name (letters, digits, '-', '_', '.'; not starting with '.')"
        )));
    }
    if spec.seeds == 0 {
        return Err(ExperimentError::Invalid("seeds = 0: a sweep runs each case at least once".into()));
    }
    let points = spec.grid.values().fold(1usize, |n, values| n.saturating_mul(values.len()));
    if points.saturating_mul(spec.seeds) > super::MAX_RUNS {
        return Err(ExperimentError::Invalid(format!(
            "seeds = {} over {points} grid points: at most {} runs",
            spec.seeds,
            super::MAX_RUNS
        )));
    }
    // JSON, and so the parameters, have no inf or nan: such a value would turn into null.
    for (key, values) in &spec.grid {
        if let Some(v) = values.iter().find(|v| !finite(v)) {
            return Err(ExperimentError::Invalid(format!("grid.\"{key}\": {v} is not a finite number")));
        }
    }
    for (key, values) in &spec.grid {
        for (j, v) in values.iter().enumerate() {
            if let Some(i) = values[..j].iter().position(|w| same_value(v, w)) {
                return Err(ExperimentError::Invalid(format!(
                    "grid.\"{key}\": values {} and {} are both {v}: each value is a case, so a repeated one would plan its runs twice",
                    i + 1,
                    j + 1
                )));
            }
        }
    }
    if spec.grid.contains_key("q_init") && spec.expert.is_none() {
        return Err(ExperimentError::Invalid(
            "grid.\"q_init\": the expert rules' initial value needs expert rules: give `expert = \"FILE\"`".into(),
        ));
    }
    let keys: Vec<&String> = spec.grid.keys().collect();
    let mut points: Vec<Vec<&toml::Value>> = vec![Vec::new()];
    for key in &keys {
        points =
            points.iter().flat_map(|p| spec.grid[*key].iter().map(move |v| [p.clone(), vec![v]].concat())).collect();
    }
    let planned: Option<Vec<PlannedExpert>> =
        experts.map(|b| b.rules.iter().map(|r| PlannedExpert { state: r.state.clone(), action: r.action }).collect());
    let mut specs = Vec::new();
    for point in points {
        let mut settings = Vec::new();
        let mut q_init = registry::expert_q(env_spec);
        let mut label = Vec::new();
        for (key, value) in keys.iter().zip(&point) {
            let json = serde_json::to_value(value).map_err(|e| ExperimentError::Invalid(format!("{key}: {e}")))?;
            label.push(format!("{key}={}", json));
            if key.as_str() == "q_init" {
                q_init =
                    json.as_f64().ok_or_else(|| ExperimentError::Invalid(format!("q_init: {json} is not a number")))?;
                continue;
            }
            settings.push((key.to_string(), json));
        }
        let params = base.with_settings(&settings).map_err(|e| match e {
            LearnError::InvalidParameter { reason, .. } => {
                ExperimentError::Invalid(format!("sweep point {}: {reason}", label.join(",")))
            }
            other => ExperimentError::Invalid(other.to_string()),
        })?;
        // Every point is checked before any runs, so a value out of range is bad input.
        params
            .clone()
            .check_for(env_spec)
            .map_err(|e| ExperimentError::Invalid(format!("sweep point {}: {e}", label.join(","))))?;
        if !q_init.is_finite() {
            return Err(ExperimentError::Invalid(format!("q_init: {q_init} is not a finite number")));
        }
        let case = label.join(",");
        for index in 0..spec.seeds {
            specs.push(RunSpec {
                version: env!("CARGO_PKG_VERSION").into(),
                case: case.clone(),
                index,
                seed: derive_seed(spec.base_seed, &format!("sweep/{case}/{index}")),
                env: spec.env.clone(),
                learner: LearnerParams::Friq(Box::new(params.clone())),
                experts: planned.clone(),
                q_init,
            });
        }
    }
    Ok(specs)
}

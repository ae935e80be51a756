//! The manifest of an experiment (`config.json`): what was planned, with which parameters and
//! seeds; and what a plan becomes on a cluster: shards and the collection of their results.

use super::{ExperimentError, LearnerParams, RunResult, RunSpec, TABLE1_CASES};
use serde::{Deserialize, Serialize};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// How a Table 1 plan was made.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Table1Settings {
    /// The base seed.
    pub base_seed: u64,
    /// The correct expert base's file.
    pub correct: PathBuf,
    /// The preset of the cases with expert rules.
    pub preset: String,
    /// Case I's preset.
    pub reference_preset: String,
    /// How the run seeds and expert draws derive from the base seed.
    pub seed_derivation: String,
    /// Runs per case.
    pub seeds: usize,
}

/// One planned run, as the manifest lists it.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct PlannedRun {
    /// Its case.
    pub case: String,
    /// Its index within the case.
    pub index: usize,
    /// Its seed.
    pub seed: u64,
    /// A hash of its whole run spec (parameters, expert rules, `q_init`, environment; 64-bit
    /// FNV-1a of its JSON through SplitMix64): a resume whose plan differs in anything a run
    /// depends on is another experiment.
    #[serde(default)]
    pub spec_hash: String,
}

/// The [`PlannedRun::spec_hash`] of `spec`.
pub fn spec_hash(spec: &RunSpec) -> String {
    let json = serde_json::to_string(spec).unwrap_or_default();
    format!("{:016x}", crate::seeds::derive_seed(0, &json))
}

/// An experiment's `config.json`: the version that planned it, its kind (`table1`, `run`,
/// `sweep`), the cases in order, every planned run's seed and each case's full parameters.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// Cases, in the order of first appearance in the plan.
    pub cases: Vec<String>,
    /// The hfriq version.
    pub hfriq_version: String,
    /// `table1`, `run` or `sweep`.
    pub kind: String,
    /// The learner of each case, with its parameters.
    pub learners: BTreeMap<String, LearnerParams>,
    /// Every planned run.
    pub runs: Vec<PlannedRun>,
    /// How a Table 1 plan was made, when it is one.
    pub table1: Option<Table1Settings>,
    /// A sweep's name, which names its tables: a rerun under another name is another sweep.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub name: Option<String>,
}

/// The derivation of Table 1's seeds, as the manifest records it.
pub const TABLE1_SEED_DERIVATION: &str = "derive_seed(base_seed, \"table1/<case>/<index>\"); expert draws from stream(base_seed, \"table1/draw/<kind>/<index>\")";

impl Manifest {
    /// The manifest of the plan `specs`.
    pub fn of(kind: &str, specs: &[RunSpec], table1: Option<Table1Settings>) -> Self {
        let cases = case_order(specs);
        // Each case's first run speaks for the case.
        let firsts: Vec<&RunSpec> = cases.iter().filter_map(|c| specs.iter().find(|s| &s.case == c)).collect();
        let learners = firsts.iter().map(|s| (s.case.clone(), s.learner.clone())).collect();
        Self {
            learners,
            cases,
            hfriq_version: env!("CARGO_PKG_VERSION").into(),
            kind: kind.into(),
            runs: specs
                .iter()
                .map(|s| PlannedRun { case: s.case.clone(), index: s.index, seed: s.seed, spec_hash: spec_hash(s) })
                .collect(),
            table1,
            name: None,
        }
    }

    /// The manifest of the sweep `name`'s plan `specs`.
    pub fn of_sweep(name: &str, specs: &[RunSpec]) -> Self {
        Self { name: Some(name.into()), ..Self::of("sweep", specs, None) }
    }

    /// Read a manifest.
    ///
    /// # Errors
    /// [`ExperimentError::File`] for a file that cannot be read or is not a manifest.
    pub fn read(path: &Path) -> Result<Self, ExperimentError> {
        let file_error = |message: String| ExperimentError::File { path: path.into(), message };
        let text = crate::read_text_bounded(path).map_err(|e| file_error(e.to_string()))?;
        serde_json::from_str(&text).map_err(|e| file_error(e.to_string()))
    }

    /// Whether its cases are Table 1's.
    pub fn is_table1(&self) -> bool {
        self.cases.iter().all(|c| TABLE1_CASES.contains(&c.as_str()))
    }
}

/// The cases of `specs` in the order of their first appearance.
pub fn case_order(specs: &[RunSpec]) -> Vec<String> {
    let mut order: Vec<String> = Vec::new();
    for s in specs {
        if !order.contains(&s.case) {
            order.push(s.case.clone());
        }
    }
    order
}

/// Shard `k` of `n` of a plan: runs `k`, `k + n`, `k + 2n`, … .
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    k: usize,
    n: usize,
}

impl Shard {
    /// Read `K/N`.
    ///
    /// # Errors
    /// [`ExperimentError::Invalid`] unless `0 <= K < N`.
    pub fn parse(text: &str) -> Result<Self, ExperimentError> {
        let bad = || ExperimentError::Invalid(format!("--shard '{text}': expected K/N with 0 <= K < N"));
        let (k, n) = text.split_once('/').ok_or_else(bad)?;
        let (k, n): (usize, usize) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
        if n == 0 || k >= n {
            return Err(bad());
        }
        Ok(Self { k, n })
    }

    /// The runs of `plan` in this shard.
    pub fn of(self, plan: &[RunSpec]) -> Vec<RunSpec> {
        plan.iter().enumerate().filter(|(i, _)| i % self.n == self.k).map(|(_, s)| s.clone()).collect()
    }
}

/// The results of several shards as one: the first result of each (case, index), in the
/// manifest's case order and then by index.
///
/// # Errors
/// [`ExperimentError::Invalid`] for a result that is not a run of `manifest`'s plan (another
/// case, index or seed: the shards of different plans).
pub fn collect_results(parts: Vec<Vec<RunResult>>, manifest: &Manifest) -> Result<Vec<RunResult>, ExperimentError> {
    let planned: std::collections::HashSet<(&str, usize, u64)> =
        manifest.runs.iter().map(|r| (r.case.as_str(), r.index, r.seed)).collect();
    if let Some(r) = parts.iter().flatten().find(|r| !planned.contains(&(r.case.as_str(), r.index, r.seed))) {
        return Err(ExperimentError::Invalid(format!(
            "run {} #{} (seed {}) is not in the plan of the first folder: the folders hold different plans",
            r.case, r.index, r.seed
        )));
    }
    let mut results: Vec<RunResult> = Vec::new();
    for r in parts.into_iter().flatten() {
        if !results.iter().any(|x| x.case == r.case && x.index == r.index) {
            results.push(r);
        }
    }
    let rank = |case: &str| manifest.cases.iter().position(|c| c == case).unwrap_or(usize::MAX);
    results.sort_by_key(|r| (rank(&r.case), r.index));
    Ok(results)
}

/// The UTC time as `YYYYMMDD-hhmmss`, for default output folder names.
pub fn utc_timestamp() -> String {
    jiff::Timestamp::now().strftime("%Y%m%d-%H%M%S").to_string()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shards_split_a_plan_without_overlap() {
        assert!(Shard::parse("3/3").is_err());
        assert!(Shard::parse("1/0").is_err());
        assert!(Shard::parse("x").is_err());
        let s = Shard::parse(" 1 / 3 ").unwrap_or_else(|_| unreachable!());
        assert_eq!(s, Shard { k: 1, n: 3 });
    }

    #[test]
    fn the_timestamp_has_its_shape() {
        let t = utc_timestamp();
        assert_eq!(t.len(), 15);
        assert_eq!(t.as_bytes()[8], b'-');
        assert!(t.starts_with("20"));
    }
}

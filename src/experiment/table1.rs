use super::{ExperimentError, LearnerParams, PlannedExpert, RunSpec, TABLE1_SEED_DERIVATION, Table1Settings, settle};
use crate::env::EnvSpec;
use crate::knowledge::{fragment, partial, random_base};
use crate::registry;
use crate::registry::preset;
use crate::rules::{ExpertBase, ExpertSchema, load_expert_rules, parse_expert_rules};
use crate::seeds::{derive_seed, stream};
use std::path::{Path, PathBuf};

/// The run cases of Table 1, in the paper's order, with the neutral control II.0 after case I.
pub const TABLE1_CASES: [&str; 10] = ["I", "II.0", "II.a", "II.b", "II.c", "II.d", "III.a", "III.b", "III.c", "III.d"];

/// The paper's Table 1: (case, episodes, rules). II.0 is hfriq's and has no row there.
pub const PAPER_TABLE1: [(&str, f64, f64); 9] = [
    ("I", 29.0, 110.0),
    ("II.a", 10.0, 124.3),
    ("II.b", 10.4, 114.3),
    ("II.c", 11.7, 120.1),
    ("II.d", 26.6, 124.4),
    ("III.a", 1.0, 79.0),
    ("III.b", 9.0, 81.0),
    ("III.c", 20.0, 88.0),
    ("III.d", 37.0, 86.0),
];

/// Table 1's environment: Mountain car, the paper's benchmark.
pub const TABLE1_ENV: &str = registry::mountain_car::ID;

/// The name the built-in correct base goes by in errors and in the manifest.
pub fn table1_correct_name() -> String {
    format!("{} (built in)", registry::mountain_car::TABLE1_CORRECT.file)
}

/// The learners of Table 1: case I's, and that of the cases with expert rules (II.x, III.x
/// and the neutral control II.0).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Table1Presets {
    /// Case I's preset: the reference's run, without knowledge.
    pub reference: String,
    /// The preset of the cases with expert rules.
    pub experts: String,
}

impl Table1Presets {
    /// The environment's own: its default preset for case I, its expert preset for the rest
    /// (Mountain car: `friq-reference` and `hfriq`).
    pub fn of(spec: &crate::env::EnvSpec) -> Self {
        Self {
            reference: crate::registry::default_preset(spec, false).into(),
            experts: crate::registry::default_preset(spec, true).into(),
        }
    }
}

/// The seed of run `index` of `case`: `derive_seed(base_seed, "table1/<case>/<index>")`
/// (FNV-1a of the name, mixed with the base seed by SplitMix64; see [`derive_seed`]). It does
/// not depend on the thread count, the shard, or the other runs.
pub fn run_seed(base_seed: u64, case: &str, index: usize) -> u64 {
    derive_seed(base_seed, &format!("table1/{case}/{index}"))
}

/// Plan Table 1: every case × `seeds` runs. Case I learns from the corner rules with
/// `presets.reference`; the other cases with `presets.experts`. II.x inject an expert base;
/// III.x inject the same base with the knowledge-base optimisation on. The bases: (0) one
/// neutral rule, the control: a random grid state and action with q = 0, the corner rules'
/// value, and no alternatives, which carries no knowledge but perturbs the run as any rule
/// does; (a) `correct`; (b) 10 of it; (c) it with 6 actions changed; (d) 17 random rules —
/// (0) and (b)–(d) drawn afresh for each index from the stream `table1/draw/<kind>/<index>`
/// of the base seed, the same draw for II and III of one index, so the two are paired.
///
/// # Errors
/// [`ExperimentError::Invalid`] for an unknown environment or preset.
pub fn plan_table1(
    env_name: &str,
    presets: &Table1Presets,
    correct: &ExpertBase,
    seeds: usize,
    base_seed: u64,
) -> Result<Vec<RunSpec>, ExperimentError> {
    if seeds.saturating_mul(TABLE1_CASES.len()) > super::MAX_RUNS {
        return Err(ExperimentError::Invalid(format!(
            "--seeds {seeds}: a plan of {} runs; at most {} runs ({} seeds)",
            seeds.saturating_mul(TABLE1_CASES.len()),
            super::MAX_RUNS,
            super::MAX_RUNS / TABLE1_CASES.len()
        )));
    }
    let environment = registry::make(env_name).map_err(|e| ExperimentError::Invalid(e.to_string()))?;
    let spec = environment.spec();
    let invalid = |e: crate::run::LearnError| ExperimentError::Invalid(e.to_string());
    let reference = preset(&presets.reference, spec).map_err(invalid)?;
    let params = preset(&presets.experts, spec).map_err(invalid)?;
    let mut optimised = params.clone();
    optimised.optimize();
    let mut neutral = params.clone();
    neutral.injection.alternatives_q = None;
    let planned = |base: &ExpertBase| -> Vec<PlannedExpert> {
        base.rules.iter().map(|r| PlannedExpert { state: r.state.clone(), action: r.action }).collect()
    };
    let mut specs = Vec::with_capacity(TABLE1_CASES.len() * seeds);
    for case in TABLE1_CASES {
        for index in 0..seeds {
            let draw = |kind: &str| stream(base_seed, &format!("table1/draw/{kind}/{index}"));
            let random =
                |count: usize, kind: &str| random_base(count, &params.rules.dimensions, &spec.actions, &mut draw(kind));
            let experts = match case.split_once('.').map_or("", |(_, x)| x) {
                "" => None,
                "0" => Some(planned(&random(1, "neutral"))),
                "a" => Some(planned(correct)),
                "b" => Some(planned(&fragment(correct, 10, &mut draw("fragment")))),
                "c" => Some(planned(&partial(correct, 6, &spec.actions, &mut draw("partial")))),
                _ => Some(planned(&random(17, "random"))),
            };
            let params = match case {
                "I" => reference.clone(),
                "II.0" => neutral.clone(),
                _ if case.starts_with("III") => optimised.clone(),
                _ => params.clone(),
            };
            specs.push(RunSpec {
                version: env!("CARGO_PKG_VERSION").into(),
                case: case.into(),
                index,
                seed: run_seed(base_seed, case, index),
                env: env_name.into(),
                learner: LearnerParams::Friq(Box::new(params)),
                experts,
                q_init: if case == "II.0" { neutral.rules.initial_q } else { registry::expert_q(spec) },
            });
        }
    }
    Ok(specs)
}

/// Where Table 1's correct base comes from.
#[derive(Debug, Clone, Default, PartialEq)]
pub enum CorrectBase {
    /// The base built into hfriq (`registry::mountain_car::TABLE1_CORRECT`), so that the
    /// experiment runs from any folder.
    #[default]
    BuiltIn,
    /// The text of a `.rules` file, and the name it goes by in errors and the manifest.
    Text {
        /// The rules.
        text: String,
        /// Their name.
        name: String,
    },
    /// A `.rules` file.
    File(PathBuf),
}

/// What a Table 1 experiment is asked for, as `hfriq experiment table1` and Python's
/// `plan_table1` take it; [`Table1Request::plan`] turns it into the checked run specs.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Table1Request {
    /// Runs of each case.
    pub seeds: usize,
    /// The base seed every run's seed and draw derives from.
    pub base_seed: u64,
    /// The correct expert base (a).
    pub correct: CorrectBase,
    /// The preset of the cases with expert rules (Mountain car's expert preset without one).
    pub preset: Option<String>,
    /// Case I's preset (Mountain car's default without one).
    pub reference_preset: Option<String>,
    /// The expert rules' initial consequent, II.a to III.d (the environment's expert q
    /// without one).
    pub q_init: Option<f64>,
    /// Parameters set in every case, by dotted path.
    pub set: Vec<(String, serde_json::Value)>,
    /// Parameters set in the optimised cases III.x only.
    pub set_optimised: Vec<(String, serde_json::Value)>,
}

impl Table1Request {
    /// The presets the plan takes: the requested ones, else those of `spec`, Mountain car's.
    fn presets(&self, spec: &EnvSpec) -> Table1Presets {
        let own = Table1Presets::of(spec);
        Table1Presets {
            reference: self.reference_preset.clone().unwrap_or(own.reference),
            experts: self.preset.clone().unwrap_or(own.experts),
        }
    }

    /// How the plan was made, as the manifest records it.
    pub fn settings(&self, presets: &Table1Presets) -> Table1Settings {
        Table1Settings {
            base_seed: self.base_seed,
            correct: PathBuf::from(match &self.correct {
                CorrectBase::BuiltIn => table1_correct_name(),
                CorrectBase::Text { name, .. } => name.clone(),
                CorrectBase::File(path) => path.display().to_string(),
            }),
            preset: presets.experts.clone(),
            reference_preset: presets.reference.clone(),
            seed_derivation: TABLE1_SEED_DERIVATION.into(),
            seeds: self.seeds,
        }
    }

    /// The run specs of the request, every case checked before any runs, and the presets.
    ///
    /// # Errors
    /// [`ExperimentError::Invalid`] naming what is wrong: no seeds, a preset, the correct
    /// base (file, line, field), `q_init`, a setting, or a case's parameters.
    pub fn plan(&self) -> Result<(Vec<RunSpec>, Table1Presets), ExperimentError> {
        let invalid = |what: String| ExperimentError::Invalid(what);
        if self.seeds == 0 {
            return Err(invalid("seeds: must be at least 1".into()));
        }
        let environment = registry::make(TABLE1_ENV).map_err(|e| invalid(e.to_string()))?;
        let spec = environment.spec();
        let presets = self.presets(spec);
        preset(&presets.reference, spec).map_err(|e| invalid(format!("reference preset: {e}")))?;
        let params = preset(&presets.experts, spec).map_err(|e| invalid(e.to_string()))?;
        let schema = ExpertSchema { dimensions: &params.rules.dimensions, actions: &spec.actions };
        let correct = match &self.correct {
            CorrectBase::BuiltIn => parse_expert_rules(
                registry::mountain_car::TABLE1_CORRECT.text,
                Path::new(&table1_correct_name()),
                schema,
            ),
            CorrectBase::Text { text, name } => parse_expert_rules(text, Path::new(name), schema),
            CorrectBase::File(path) => load_expert_rules(path, schema),
        }
        .map_err(|e| invalid(e.to_string()))?;
        let mut specs = plan_table1(TABLE1_ENV, &presets, &correct, self.seeds, self.base_seed)?;
        if let Some(q) = self.q_init {
            if !q.is_finite() {
                return Err(invalid(format!("q_init: {q} must be a finite number")));
            }
            specs.iter_mut().filter(|s| s.experts.is_some() && s.case != "II.0").for_each(|s| s.q_init = q);
        }
        settle(&mut specs, |case| {
            let mut changes = self.set.clone();
            if case.starts_with("III") {
                changes.extend(self.set_optimised.iter().cloned());
            }
            changes
        })?;
        Ok((specs, presets))
    }
}

use super::{ExperimentError, PlannedExpert, RunSpec};
use crate::env;
use crate::knowledge::{fragment, partial, random_base};
use crate::presets::preset;
use crate::rules::ExpertBase;
use crate::seeds::{derive_seed, stream};

/// The run cases of the paper's Table 1, in its order.
pub const TABLE1_CASES: [&str; 9] = ["I", "II.a", "II.b", "II.c", "II.d", "III.a", "III.b", "III.c", "III.d"];

/// The paper's Table 1: (case, episodes, rules).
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

/// The seed of run `index` of `case`: `derive_seed(base_seed, "table1/<case>/<index>")`
/// (FNV-1a of the name, mixed with the base seed by SplitMix64; see [`derive_seed`]). It does
/// not depend on the thread count, the shard, or the other runs.
pub fn run_seed(base_seed: u64, case: &str, index: usize) -> u64 {
    derive_seed(base_seed, &format!("table1/{case}/{index}"))
}

/// Plan Table 1: every case × `seeds` runs. Case I learns from the corner rules; II.x inject
/// an expert base; III.x inject the same base with the knowledge-base optimisation on. The
/// bases: (a) `correct`; (b) 10 of it; (c) it with 6 actions changed; (d) 17 random rules —
/// (b)–(d) drawn afresh for each index from the stream `table1/draw/<kind>/<index>` of the
/// base seed, the same draw for II and III of one index, so the two are paired.
///
/// # Errors
/// [`ExperimentError::Invalid`] for an unknown environment or preset.
pub fn plan_table1(
    env_name: &str,
    preset_name: &str,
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
    let environment = env::by_name(env_name).map_err(|e| ExperimentError::Invalid(e.to_string()))?;
    let spec = environment.spec();
    let params = preset(preset_name, spec).map_err(|e| ExperimentError::Invalid(e.to_string()))?;
    let mut optimised = params.clone();
    optimised.optimize();
    let planned = |base: &ExpertBase| -> Vec<PlannedExpert> {
        base.rules.iter().map(|r| PlannedExpert { state: r.state.clone(), action: r.action }).collect()
    };
    let mut specs = Vec::with_capacity(TABLE1_CASES.len() * seeds);
    for case in TABLE1_CASES {
        for index in 0..seeds {
            let draw = |kind: &str| stream(base_seed, &format!("table1/draw/{kind}/{index}"));
            let experts = match case.split_once('.').map_or("", |(_, x)| x) {
                "" => None,
                "a" => Some(planned(correct)),
                "b" => Some(planned(&fragment(correct, 10, &mut draw("fragment")))),
                "c" => Some(planned(&partial(correct, 6, &spec.actions, &mut draw("partial")))),
                _ => Some(planned(&random_base(17, &params.rules.dimensions, &spec.actions, &mut draw("random")))),
            };
            specs.push(RunSpec {
                version: env!("CARGO_PKG_VERSION").into(),
                case: case.into(),
                index,
                seed: run_seed(base_seed, case, index),
                env: env_name.into(),
                params: if case.starts_with("III") { optimised.clone() } else { params.clone() },
                experts,
                q_init: spec.expert_q,
                baseline: None,
            });
        }
    }
    Ok(specs)
}

//! Any bytes given to the expert-rule reader give rules or a located error, never a panic; the
//! rules it accepts print and read back to the same rules.
#![no_main]

use hfriq::env::{Environment, MountainCar};
use hfriq::registry::preset;
use hfriq::rules::{ExpertSchema, parse_expert_rules, read_expert_rules, render_expert_rules};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let env = MountainCar::new();
    let Ok(params) = preset("friq-reference", env.spec()) else { return };
    let schema = ExpertSchema { dimensions: &params.rules.dimensions, actions: &env.spec().actions };
    let path = Path::new("fuzz.rules");
    match read_expert_rules(data, path, schema) {
        Ok(base) => {
            assert!(base.rules.iter().all(|r| r.state.iter().all(|x| x.is_finite()) && r.action.is_finite()));
            let text = render_expert_rules(&base, &params.rules.dimensions, "");
            let again = parse_expert_rules(&text, path, schema).expect("printed rules read back");
            let meaning = |b: &hfriq::rules::ExpertBase| -> Vec<(Vec<f64>, f64)> {
                b.rules.iter().map(|r| (r.state.clone(), r.action)).collect()
            };
            assert_eq!(meaning(&again), meaning(&base));
        }
        Err(e) => assert!(e.line >= 1, "errors name a line: {e}"),
    }
});

//! Property tests of the two readers: any bytes give a value or an error that says where, never a
//! panic; what is accepted is finite and saves back to the same bytes. (`scripts/fuzz.sh` runs
//! the same checks coverage-guided, for longer.)

use hfriq::env::{Environment, MountainCar};
use hfriq::registry::preset;
use hfriq::rules::{ExpertSchema, RuleError, parse_rule_base, read_expert_rules, read_rule_base, rule_base_to_json};
use proptest::prelude::*;

use crate::common;
use std::path::Path;

fn saved_base() -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("experts/mountain_car/correct-reduced.json");
    std::fs::read_to_string(path).unwrap()
}

fn check_rule_base(bytes: &[u8]) {
    let path = Path::new("p.json");
    match read_rule_base(bytes, path) {
        Ok(base) => {
            assert!(base.rules().iter().all(|r| r.q.is_finite() && r.antecedent.iter().all(|x| x.is_finite())));
            let json = rule_base_to_json(&base);
            assert_eq!(rule_base_to_json(&parse_rule_base(&json, path).unwrap()), json);
        }
        Err(RuleError::Syntax { line, column, .. }) => assert!(line >= 1 && column >= 1),
        Err(e) => assert!(e.to_string().contains("p.json"), "errors name the file: {e}"),
    }
}

proptest! {
    #![proptest_config(common::seeded(1000))]

    #[test]
    fn arbitrary_bytes_never_panic_the_rule_base_reader(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        check_rule_base(&bytes);
    }

    /// A saved rule base with a few bytes changed: mostly rejected, sometimes still valid.
    #[test]
    fn damaged_rule_bases_never_panic(edits in proptest::collection::vec((any::<prop::sample::Index>(), any::<u8>()), 1..6)) {
        let mut bytes = saved_base().into_bytes();
        for (at, b) in edits {
            let i = at.index(bytes.len());
            bytes[i] = b;
        }
        check_rule_base(&bytes);
    }

    #[test]
    fn arbitrary_bytes_never_panic_the_expert_reader(bytes in proptest::collection::vec(any::<u8>(), 0..512)) {
        let env = MountainCar::new();
        let params = preset("friq-reference", env.spec()).unwrap();
        let schema = ExpertSchema { dimensions: &params.rules.dimensions, actions: &env.spec().actions };
        if let Err(e) = read_expert_rules(&bytes, Path::new("e.rules"), schema) {
            assert!(e.line >= 1, "{e}");
        }
    }
}

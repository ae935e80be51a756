//! Any bytes given to the rule-base reader give a rule base or a located error, never a panic
//! or a NaN; an accepted base saves and reads back byte for byte.
#![no_main]

use hfriq::rules::{parse_rule_base, read_rule_base, rule_base_to_json};
use libfuzzer_sys::fuzz_target;
use std::path::Path;

fuzz_target!(|data: &[u8]| {
    let path = Path::new("fuzz.json");
    if let Ok(base) = read_rule_base(data, path) {
        assert!(base.rules().iter().all(|r| r.q.is_finite() && r.antecedent.iter().all(|x| x.is_finite())));
        let json = rule_base_to_json(&base);
        let again = parse_rule_base(&json, path).expect("a saved base loads");
        assert_eq!(rule_base_to_json(&again), json);
    }
});

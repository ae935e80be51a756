//! HFRIQ's claims on Mountain car (friq-reference): expert rules that keep their preference
//! speed learning up; the optimisation shrinks the base; the validation report does not
//! confirm a wrong expert rule. The bases are the project's (`experts/mountain_car/`) and
//! hand-written ones (`tests/fixtures/experts/`).
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)] // tests may fail loudly

use hfriq::env::{Environment, MountainCar};
use hfriq::knowledge::{Fate, fate_counts, validation_report};
use hfriq::learn::{RunBuilder, RunSummary};
use hfriq::presets::preset;
use hfriq::rules::{ExpertSchema, RuleBase, load_expert_rules};
use std::path::Path;

/// Case I's episodes and rules (`tests/reference_parity.rs` pins them episode for episode).
const CASE_I: (usize, usize) = (29, 110);

/// A run of `preset` from the expert file `path` (relative to the crate), optimised or not.
fn run(preset_name: &str, path: Option<&str>, optimize: bool) -> (RunSummary, RuleBase) {
    let mut env = MountainCar::new();
    let mut params = preset(preset_name, env.spec()).unwrap();
    if optimize {
        params.optimize();
    }
    let dimensions = params.rules.dimensions.clone();
    let mut run = RunBuilder::new(params, env.spec());
    if let Some(path) = path {
        let schema = ExpertSchema { dimensions: &dimensions, actions: &env.spec().actions };
        let file = Path::new(env!("CARGO_MANIFEST_DIR")).join(path);
        run = run.experts(load_expert_rules(&file, schema).unwrap(), None);
    }
    let mut trainer = run.build().unwrap();
    let summary = trainer.run(&mut env, &mut []).unwrap();
    assert!(summary.converged, "{path:?} optimize={optimize}: {summary:?}");
    (summary, trainer.into_learner().rule_base().clone())
}

fn report(base: &RuleBase) -> Vec<hfriq::knowledge::ExpertFate> {
    let env = MountainCar::new();
    let config = preset("friq-reference", env.spec()).unwrap().check_for(env.spec()).unwrap();
    validation_report(base, config.five(), &env.spec().actions).unwrap()
}

#[test]
fn the_correct_base_speeds_learning_up_and_the_optimisation_shrinks_it() {
    let (ii, _) = run("friq-reference", Some("experts/mountain_car/correct.rules"), false);
    let (iii, base) = run("friq-reference", Some("experts/mountain_car/correct.rules"), true);
    assert_eq!((ii.episodes, ii.rules), (2, 88), "II.a");
    assert_eq!((iii.episodes, iii.rules), (2, 87), "III.a");
    assert!(ii.episodes < CASE_I.0 && iii.episodes <= ii.episodes);
    assert!(iii.rules < ii.rules && iii.rules < CASE_I.1);
    let (confirmed, corrected, merged) = fate_counts(&report(&base));
    assert_eq!(confirmed + corrected + merged, 21);
}

#[test]
fn hand_written_energy_pumping_speeds_learning_up() {
    let (ii, base) = run("friq-reference", Some("tests/fixtures/experts/energy-pumping.rules"), false);
    assert_eq!((ii.episodes, ii.rules), (4, 95));
    assert!(ii.episodes < CASE_I.0);
    let rows = report(&base);
    assert!(rows.iter().all(|r| r.fate == Fate::Confirmed), "a right base is confirmed: {rows:?}");
    let (iii, _) = run("friq-reference", Some("tests/fixtures/experts/energy-pumping.rules"), true);
    assert!(iii.rules < ii.rules, "III {iii:?} vs II {ii:?}");
}

#[test]
fn reversed_experts_are_found_wrong_and_never_confirmed_against_the_policy() {
    for optimize in [false, true] {
        let (_, base) = run("friq-reference", Some("tests/fixtures/experts/energy-pumping-reversed.rules"), optimize);
        let rows = report(&base);
        assert_eq!(rows.len(), 12);
        for r in &rows {
            let action = r.original[2];
            match &r.fate {
                Fate::Confirmed => assert_eq!(r.greedy_action, action, "{r:?}"),
                Fate::Corrected { prefers: Some(a), .. } => assert_ne!(*a, action),
                Fate::Corrected { moved, prefers: None } => assert!(*moved),
                Fate::Merged { .. } => {}
            }
        }
        let (confirmed, corrected, merged) = fate_counts(&rows);
        assert!(corrected + merged > confirmed, "optimize={optimize}: most are found wrong ({rows:?})");
    }
}

#[test]
fn the_continuous_protocol_converges_optimised_with_fewer_rules() {
    let (plain, _) = run("paper-normalised", None, false);
    let (optimised, _) = run("paper-normalised", None, true);
    assert_eq!((plain.episodes, plain.rules), (69, 409));
    assert_eq!((optimised.episodes, optimised.rules), (29, 165));
}

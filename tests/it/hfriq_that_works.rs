//! HFRIQ's claims on Mountain car (friq-reference): expert rules that keep their preference
//! speed learning up; the optimisation shrinks the base; the validation report does not
//! confirm a wrong expert rule. The bases are the project's (`experts/mountain_car/`) and
//! hand-written ones (`tests/fixtures/experts/`).

use hfriq::env::{Environment, MountainCar};
use hfriq::knowledge::{Fate, fate_counts, validation_report};
use hfriq::learn::RunBuilder;
use hfriq::registry::preset;
use hfriq::rules::{ExpertSchema, RuleBase, load_expert_rules};
use hfriq::run::RunSummary;
use std::path::Path;

/// Case I's episodes and rules (`tests/it/reference_parity.rs` pins them episode for episode).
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
        run = run.experts(load_expert_rules(&file, schema).unwrap(), hfriq::registry::expert_q(env.spec()));
    }
    let mut trainer = run.build().unwrap();
    let summary = trainer.run(&mut env, &mut []).unwrap();
    assert!(summary.converged, "{path:?} optimize={optimize}: {summary:?}");
    (summary, trainer.into_learner().rule_base().clone())
}

fn report(base: &RuleBase) -> Vec<hfriq::knowledge::ExpertFate> {
    report_under("friq-reference", base)
}

fn report_under(preset_name: &str, base: &RuleBase) -> Vec<hfriq::knowledge::ExpertFate> {
    let env = MountainCar::new();
    let config = preset(preset_name, env.spec()).unwrap().check_for(env.spec()).unwrap();
    validation_report(base, config.five(), &env.spec().actions).unwrap()
}

#[test]
fn the_correct_base_speeds_learning_up_and_the_optimisation_shrinks_it() {
    let (ii, _) = run("friq-reference", Some("experts/mountain_car/distilled.rules"), false);
    let (iii, base) = run("friq-reference", Some("experts/mountain_car/distilled.rules"), true);
    assert_eq!((ii.episodes, ii.rules), (2, 88), "II.a");
    assert_eq!((iii.episodes, iii.rules), (2, 87), "III.a");
    assert!(ii.episodes < CASE_I.0 && iii.episodes <= ii.episodes);
    assert!(iii.rules < ii.rules && iii.rules < CASE_I.1);
    let counts = fate_counts(&report(&base));
    assert_eq!(counts.confirmed + counts.unverified + counts.corrected + counts.merged, 21);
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
                Fate::Confirmed | Fate::Unverified { .. } => assert_eq!(r.greedy_action, action, "{r:?}"),
                Fate::Corrected { prefers: Some(a), .. } => assert_ne!(*a, action),
                Fate::Corrected { moved, prefers: None } => assert!(*moved),
                Fate::Merged { .. } => {}
            }
        }
        let counts = fate_counts(&rows);
        assert!(
            counts.corrected + counts.merged > counts.confirmed,
            "optimize={optimize}: most are found wrong ({rows:?})"
        );
    }
}

#[test]
fn the_continuous_protocol_converges_optimised_with_fewer_rules() {
    let (plain, _) = run("paper-normalised", None, false);
    let (optimised, _) = run("paper-normalised", None, true);
    assert_eq!((plain.episodes, plain.rules), (69, 409));
    assert_eq!((optimised.episodes, optimised.rules), (29, 165));
}

/// Under `hfriq`, Mountain car's expert preset, the correct base pays on its own and
/// optimised; `--optimize` learns as the unoptimised run does, and once the stop test passes
/// keeps only what the policy needs: the same greedy episode from fewer rules. Converged means solved: after the
/// first episode, the greedy policy reaches the goal.
#[test]
fn under_hfriq_the_correct_base_pays_and_the_optimised_base_is_smaller_with_the_same_policy() {
    let correct = Some("experts/mountain_car/correct.rules");
    let (ii, _) = run("hfriq", correct, false);
    let (iii, base) = run("hfriq", correct, true);
    assert_eq!((ii.episodes, ii.rules), (1, 66), "II.a");
    assert_eq!((iii.episodes, iii.rules), (1, 53), "III.a");
    let mut env = MountainCar::new();
    let mut params = preset("hfriq", env.spec()).unwrap();
    params.optimize();
    let config = params.check_for(env.spec()).unwrap();
    let mut q = hfriq::learn::QFunction::new(base, config.five().clone()).unwrap();
    let greedy = hfriq::learn::evaluate_greedy(&mut env, &config, &mut q, 0).unwrap();
    let tested = iii.evaluation.as_ref().expect("the stop test's greedy episode");
    assert_eq!(
        (greedy.steps as f64, greedy.reward),
        (tested.mean_steps, tested.mean_reward),
        "the pruned base drives the path the stop test passed"
    );
}

/// Under `hfriq`, the optimisation never costs an episode on the grid: rules stay on their grid
/// points, a large update off the grid (the unquantised start) goes to its grid point as in
/// II, and pruning waits for the stop test. So III takes II's episodes on any base without a
/// rule given twice, wrong ones included, and ends smaller.
#[test]
fn under_hfriq_the_optimisation_takes_the_episodes_of_the_unoptimised_run_and_fewer_rules() {
    for path in [
        "tests/fixtures/experts/energy-pumping-reversed.rules",
        "tests/fixtures/experts/energy-pumping.rules",
        "experts/mountain_car/distilled.rules",
    ] {
        let (ii, _) = run("hfriq", Some(path), false);
        let (iii, _) = run("hfriq", Some(path), true);
        assert_eq!(iii.episodes, ii.episodes, "{path}: III {iii:?} vs II {ii:?}");
        assert!(iii.rules < ii.rules, "{path}: III {iii:?} vs II {ii:?}");
    }
}

/// The paper's Table 2 base under `hfriq --optimize`: a rule that no update reached, or whose
/// action only its own vote holds, agrees with the policy on its own word and is reported as
/// unverified, never confirmed.
#[test]
fn a_rule_confirmed_on_its_own_word_is_unverified() {
    let (_, base) = run("hfriq", Some("experts/mountain_car/random.rules"), true);
    let rows = report_under("hfriq", &base);
    let counts = fate_counts(&rows);
    assert_eq!((counts.confirmed, counts.unverified, counts.corrected, counts.merged), (3, 4, 7, 3));
    let mut untouched = 0;
    for r in &rows {
        let never_updated = r.final_q == 1000.0;
        match &r.fate {
            Fate::Confirmed => assert!(!never_updated, "confirmed on no evidence: {r:?}"),
            Fate::Unverified { untouched: u, without_it, .. } => {
                assert_eq!(*u, never_updated, "{r:?}");
                assert!(*u || without_it.is_some_and(|a| a != r.original[2]), "{r:?}");
                untouched += usize::from(*u);
            }
            _ => {}
        }
    }
    assert!(untouched >= 2, "the rules that kept their injected q: {rows:?}");
}

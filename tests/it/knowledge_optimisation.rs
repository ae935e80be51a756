//! Knowledge-base optimisation: the eq. 28 merge algebra row by row, corner rules that never
//! move, tuning steps that shrink the TD error, and the validation report.

use hfriq::env::{Environment, MountainCar};
use hfriq::knowledge::RuleEditor;
use hfriq::knowledge::{
    DistanceMerging, Fate, GradientTuning, MergingParams, TunedConsequents, TuningParams, validation_report,
};
use hfriq::learn::{FriqConfig, QFunction, RunBuilder};
use hfriq::registry::preset;
use hfriq::rules::{ExpertSchema, RuleKind, load_expert_rules};
use proptest::prelude::*;

use crate::common;
use std::path::Path;

fn config(name: &str) -> FriqConfig {
    preset(name, MountainCar::new().spec()).unwrap().check(2, &[-1.0, 0.0, 1.0]).unwrap()
}

/// The corner rules plus two rules of the given kinds near each other (or near corner 1 when
/// `first` is a corner), merged; returns the rule base after.
fn merge_pair(first: RuleKind, second: RuleKind) -> (QFunction, Vec<usize>) {
    let c = config("paper");
    let mut q = QFunction::new(c.corner_rule_base(), c.five().clone()).unwrap();
    let a = if first == RuleKind::Corner {
        0
    } else {
        q.push(first, &[-0.5, 0.0, 1.0], 10.0, (first == RuleKind::Expert).then(|| vec![-0.5, 0.0, 1.0])).unwrap();
        q.base().len() - 1
    };
    let near = if first == RuleKind::Corner { [-1.49, -0.0695, -1.0] } else { [-0.45, 0.002, 1.0] };
    q.push(
        second,
        &near,
        if first == RuleKind::Corner { 0.0 } else { 10.5 },
        (second == RuleKind::Expert).then(|| near.to_vec()),
    )
    .unwrap();
    let b = q.base().len() - 1;
    // Spread the consequents so the q threshold (range / 100) admits the pair.
    q.set_q(7, 1000.0);
    let removed = DistanceMerging::new(MergingParams::paper(3)).merge(&mut q, &[b, a], 1, 1).unwrap();
    (q, removed)
}

#[test]
fn eq28_learned_and_learned_make_a_learned_rule_at_their_mean() {
    let (q, removed) = merge_pair(RuleKind::Learned, RuleKind::Learned);
    assert_eq!(removed.len(), 1);
    let b = q.base();
    let i = b.len() - 1;
    assert_eq!(b.kind(i), RuleKind::Learned);
    assert_eq!(b.id(i).0, 9, "the older id survives");
    assert_eq!(b.antecedent(i), vec![(-0.5 + -0.45) / 2.0, 0.001, 1.0]);
    assert_eq!(b.q(i), 10.25);
    assert_eq!((b.merges().len(), b.other_merges()), (0, 1), "a learned rule's merge is counted, not logged");
}

#[test]
fn eq28_expert_and_learned_make_an_expert_rule() {
    let (q, _) = merge_pair(RuleKind::Learned, RuleKind::Expert);
    let b = q.base();
    let i = b.len() - 1;
    assert_eq!((b.kind(i), b.id(i).0), (RuleKind::Expert, 10), "the expert's id survives, though younger");
    assert_eq!(b.injected(i), Some(&[-0.45, 0.002, 1.0][..]));
    assert_eq!((b.merges().len(), b.other_merges()), (0, 1), "the learned rule went; no expert lineage to log");
}

#[test]
fn eq28_expert_and_expert_make_an_expert_rule_with_the_older_id() {
    let (q, _) = merge_pair(RuleKind::Expert, RuleKind::Expert);
    let b = q.base();
    let i = b.len() - 1;
    assert_eq!((b.kind(i), b.id(i).0), (RuleKind::Expert, 9));
    assert_eq!(b.merges()[0].absorbed.kind, RuleKind::Expert);
}

#[test]
fn eq28_corner_absorbs_a_learned_rule_unchanged() {
    let (q, removed) = merge_pair(RuleKind::Corner, RuleKind::Learned);
    assert_eq!(removed, vec![8]);
    let b = q.base();
    assert_eq!(b.len(), 8);
    assert_eq!(b.antecedent(0), vec![-1.5, -0.07, -1.0]);
    assert_eq!(b.q(0), 0.0);
    assert_eq!(b.other_merges(), 1);
}

#[test]
fn eq28_corner_and_expert_do_not_merge() {
    let (q, removed) = merge_pair(RuleKind::Corner, RuleKind::Expert);
    assert!(removed.is_empty());
    assert_eq!(q.base().len(), 9);
}

/// Rules (position, velocity, action, q), an observation, and a target.
type Case = (Vec<(f64, f64, f64, f64)>, (f64, f64, f64), f64);

fn random_rule_base() -> impl Strategy<Value = Case> {
    (
        prop::collection::vec(
            (-1.5f64..0.5, -0.07f64..0.07, prop::sample::select(vec![-1.0, 0.0, 1.0]), -1000.0f64..1000.0),
            1..20,
        ),
        (-1.5f64..0.5, -0.07f64..0.07, prop::sample::select(vec![-1.0, 0.0, 1.0])),
        -1000.0f64..1000.0,
    )
}

fn build(name: &str, rules: &[(f64, f64, f64, f64)]) -> QFunction {
    let c = config(name);
    let mut q = QFunction::new(c.corner_rule_base(), c.five().clone()).unwrap();
    for (i, &(x, v, a, value)) in rules.iter().enumerate() {
        q.set_q(i % 8, value / 2.0);
        q.push(RuleKind::Learned, &[x, v, a], value, None).unwrap();
    }
    q
}

/// Found by CI: a TD error of 0.003 beside a rule whose velocity slope is 1 900. The clamped
/// full step changed Q by about 7, 2 600 times too far for 8 halvings, and the step gave up.
#[test]
fn a_small_td_error_beside_a_steep_rule_is_still_reduced() {
    let rules = [
        (0.2762586764897214, 0.016378841264634493, -1.0, 440.1057094221778),
        (0.0, -0.06363358330042324, -1.0, 431.64000151299274),
        (0.0, -0.06909848339071435, 0.0, -831.6759863339141),
        (-0.9158178796641077, 0.02724211597447342, 0.0, 46.51624415901615),
        (-0.6266722866690662, -0.045594304442497555, 1.0, -332.2276960665363),
        (-1.3679584899436907, -0.011855646975424567, 0.0, 272.71788184410485),
        (0.0, 0.05181103542370905, -1.0, -664.1114182973787),
        (0.08574145780093409, 0.05465102601878932, 1.0, -716.6547258207029),
    ];
    let mut q = build("paper-normalised", &rules);
    let point = [-0.030919840191500063, -0.06651287222671182, 1.0];
    let target = -87.57255895719398;
    let before = q.value(&point).unwrap();
    let params = TuningParams { consequents: TunedConsequents::Gradient, ..TuningParams::default() };
    let moved = GradientTuning::new(params.clone()).step(&mut q, &point, target - before).unwrap();
    let after = q.value(&point).unwrap();
    assert!(!moved.is_empty());
    assert!((target - after).abs() < (target - before).abs() / 100.0, "{before} -> {after} for {target}");
}

proptest! {
    #![proptest_config(common::seeded(256))]
    #[test]
    fn one_tuning_step_reduces_the_td_error(
        (rules, (x, v, a), target) in random_rule_base(),
        preset_name in prop::sample::select(vec!["paper", "paper-normalised"]),
    ) {
        let mut q = build(preset_name, &rules);
        let point = [x, v, a];
        let before = q.value(&point).unwrap();
        prop_assume!((target - before).abs() > 1e-6);
        let params = TuningParams { consequents: TunedConsequents::Gradient, ..TuningParams::default() };
        let near = q.gradient(&point).unwrap().d_consequent.iter().any(|&w| w > params.weight_threshold);
        let moved = GradientTuning::new(params.clone()).step(&mut q, &point, target - before).unwrap();
        let after = q.value(&point).unwrap();
        prop_assert!((target - after).abs() <= (target - before).abs(), "{} -> {} for target {}", before, after, target);
        if near {
            prop_assert!(!moved.is_empty());
            prop_assert!((target - after).abs() < (target - before).abs(), "{} -> {} for target {}", before, after, target);
        }
    }

    #[test]
    fn corner_antecedents_never_move((rules, (x, v, a), target) in random_rule_base()) {
        let mut q = build("paper", &rules);
        let corners: Vec<Vec<f64>> = (0..8).map(|i| q.base().antecedent(i)).collect();
        let point = [x, v, a];
        for _ in 0..20 {
            let td = target - q.value(&point).unwrap();
            GradientTuning::new(TuningParams::default()).step(&mut q, &point, td).unwrap();
        }
        for (i, c) in corners.iter().enumerate() {
            prop_assert_eq!(&q.base().antecedent(i), c);
            prop_assert_eq!(q.base().kind(i), RuleKind::Corner);
        }
        // Tuned antecedents stay inside their ranges.
        for i in 0..q.base().len() {
            for (k, d) in q.base().dimensions().iter().enumerate() {
                let x = q.base().coordinate(i, k);
                prop_assert!(x >= d.lo && x <= d.hi);
            }
        }
    }
}

fn run_case(expert: Option<&str>, optimize: bool) -> (hfriq::run::RunSummary, hfriq::rules::RuleBase, FriqConfig) {
    let mut env = MountainCar::new();
    let mut params = preset("friq-reference", env.spec()).unwrap();
    if optimize {
        params.optimize();
    }
    let mut run = RunBuilder::new(params, env.spec());
    let config = run.config().unwrap();
    if let Some(name) = expert {
        let path = format!("{}/experts/mountain_car/{name}.rules", env!("CARGO_MANIFEST_DIR"));
        let schema = ExpertSchema { dimensions: &config.params().rules.dimensions, actions: &env.spec().actions };
        run = run.experts(load_expert_rules(Path::new(&path), schema).unwrap(), 1000.0);
    }
    let mut trainer = run.build().unwrap();
    let summary = trainer.run(&mut env, &mut []).unwrap();
    (summary, trainer.into_learner().rule_base().clone(), config)
}

#[test]
fn optimised_learning_from_the_correct_base_is_no_slower_and_smaller() {
    let (ii, _, _) = run_case(Some("correct"), false);
    let (iii, _, _) = run_case(Some("correct"), true);
    assert!(iii.converged && ii.converged);
    assert!(iii.episodes <= ii.episodes, "III.a {iii:?} vs II.a {ii:?}");
    assert!(iii.rules < ii.rules, "III.a {iii:?} vs II.a {ii:?}");
}

#[test]
fn the_report_accounts_for_every_injected_rule() {
    let (_, base, config) = run_case(Some("random"), true);
    let rows = validation_report(&base, config.five(), &[-1.0, 0.0, 1.0]).unwrap();
    assert_eq!(rows.len(), 17);
    assert_eq!(rows.iter().map(|r| r.number).collect::<Vec<_>>(), (1..=17).collect::<Vec<_>>());
    assert_eq!(rows[14].original, vec![-0.885, 0.042, 1.0]);
    for r in &rows {
        match &r.fate {
            Fate::Confirmed | Fate::Unverified { .. } => assert_eq!(r.greedy_action, r.original[2], "{r:?}"),
            Fate::Corrected { moved, prefers } => {
                assert!(*moved || prefers.is_some(), "{r:?}");
                assert_eq!(prefers.is_some(), r.greedy_action != r.original[2], "{r:?}");
            }
            Fate::Merged { into, into_number } => {
                let k = into_number.expect("experts merge into experts");
                assert_eq!(rows[k - 1].id, *into);
                assert!(!matches!(rows[k - 1].fate, Fate::Merged { .. }), "the chain ends at a living rule");
            }
        }
    }
    // R#9 repeats R#1 exactly: one of them must have gone into the other.
    assert!(matches!(rows[8].fate, Fate::Merged { into_number: Some(1), .. }), "{:?}", rows[8]);
}

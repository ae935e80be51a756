//! Expert rule files: parse errors with their places, round trips, the shipped bases, and
//! learning from them.

use hfriq::env::{Environment, MountainCar};
use hfriq::knowledge::inject;
use hfriq::learn::{FriqLearner, FriqParams, QFunction, evaluate_greedy};
use hfriq::registry::preset;
use hfriq::rules::{ExpertBase, ExpertSchema, load_expert_rules, parse_expert_rules, render_expert_rules};
use hfriq::run::Trainer;
use proptest::prelude::*;

use crate::common;
use std::path::Path;

fn params() -> FriqParams {
    preset("friq-reference", MountainCar::new().spec()).unwrap()
}

fn parse(text: &str) -> Result<ExpertBase, hfriq::rules::ExpertFileError> {
    let p = params();
    parse_expert_rules(
        text,
        Path::new("my.rules"),
        ExpertSchema { dimensions: &p.rules.dimensions, actions: &[-1.0, 0.0, 1.0] },
    )
}

/// The error's file, line and column, and that its message contains `what`.
fn assert_error(text: &str, line: usize, column: usize, what: &str) {
    let e = parse(text).unwrap_err();
    let shown = e.to_string();
    assert!(shown.starts_with(&format!("my.rules:{line}:{column}: ")), "{shown}");
    assert!(shown.contains(what), "'{what}' not in: {shown}");
}

#[test]
fn numbers_and_terms_both_read() {
    let b = parse("# a comment\n\nif position is -0.475 and velocity is 0.014 then force is 1\nIF velocity IS right1 AND position IS LEFT3 THEN force IS RIGHT # same\n").unwrap_err();
    assert!(b.message.contains("repeats the rule of line 3"), "{b}");
    let b = parse("if position is -0.475 and velocity is 0.014 then force is 1\nif velocity is LEFT1 and position is LEFT3 then force is STOPPED\n").unwrap();
    assert_eq!(b.rules.len(), 2);
    assert_eq!((b.rules[1].state.clone(), b.rules[1].action, b.rules[1].line), (vec![-0.475, -0.014], 0.0, 2));
}

#[test]
fn each_error_names_file_line_and_column() {
    assert_error("\nif speed is 0 and velocity is 0 then force is 1", 2, 4, "unknown dimension 'speed'");
    assert_error("if position is LEFT9 and velocity is 0 then force is 1", 1, 16, "unknown term 'LEFT9'");
    assert_error(
        "if position is 0.885 and velocity is 0 then force is 1",
        1,
        16,
        "outside the range of position [-1.5, 0.5]",
    );
    assert_error("if position is 0 and velocity is 0 then force is 0.5", 1, 50, "action 0.5 is not in the action set");
    assert_error("if position is 0 then force is 1", 1, 18, "missing dimension velocity");
    assert_error(
        "if position is 0 and velocity is 0 then force is 1\nif velocity is 0 and position is 0 then force is -1",
        2,
        1,
        "different action",
    );
    assert_error("if position 0 and velocity is 0 then force is 1", 1, 13, "expected 'is', found '0'");
    assert_error("if position is 0 and position is 0 then force is 1", 1, 22, "position is given twice");
    assert_error("if position is NaN and velocity is 0 then force is 1", 1, 16, "not a finite number");
    assert_error("if position is 0 and velocity is 0 then force is 1 please", 1, 52, "expected end of rule");
    assert_error("when position is 0", 1, 1, "expected 'if'");
    assert_error("if position is 0 and velocity is", 1, 33, "found end of line");
    assert_error("if position is 0 and force is 1 then velocity is 0", 1, 22, "the action comes after 'then'");
    let e = parse("# nothing here\n").unwrap_err();
    assert!(e.to_string().contains("no rules"), "{e}");
    let long = format!("if position is 0 and velocity is 0 then force is 1 #{}", "x".repeat(5000));
    assert_error(&long, 1, 4097, "longer than 4096");
}

#[test]
fn allow_conflicts_keeps_both() {
    let b = parse("allow conflicts\nif position is 0 and velocity is 0 then force is 1\nif position is 0 and velocity is 0 then force is -1\n").unwrap();
    assert!(b.allow_conflicts);
    assert_eq!(b.rules.len(), 2);
}

#[test]
fn printed_rules_parse_back_to_the_same() {
    let p = params();
    for name in ["correct", "fragment", "partial", "random"] {
        let path = format!("{}/experts/mountain_car/{name}.rules", env!("CARGO_MANIFEST_DIR"));
        let base = load_expert_rules(
            Path::new(&path),
            ExpertSchema { dimensions: &p.rules.dimensions, actions: &[-1.0, 0.0, 1.0] },
        )
        .unwrap();
        let text = render_expert_rules(&base, &p.rules.dimensions, "round trip");
        let mut again = parse(&text).unwrap();
        let lines: Vec<usize> = base.rules.iter().map(|r| r.line).collect();
        for (r, l) in again.rules.iter_mut().zip(lines) {
            r.line = l;
        }
        assert_eq!(again, base, "{name}");
    }
}

#[test]
fn the_papers_table_2_is_shipped_verbatim() {
    let p = params();
    let path = format!("{}/experts/mountain_car/random.rules", env!("CARGO_MANIFEST_DIR"));
    let base = load_expert_rules(
        Path::new(&path),
        ExpertSchema { dimensions: &p.rules.dimensions, actions: &[-1.0, 0.0, 1.0] },
    )
    .unwrap();
    let table: Vec<(f64, f64, f64)> = base.rules.iter().map(|r| (r.state[0], r.state[1], r.action)).collect();
    assert_eq!(
        table,
        [
            (-0.475, 0.0, 1.0),
            (-0.5, 0.0, -1.0),
            (-0.475, -0.014, -1.0),
            (-0.475, 0.014, 0.0),
            (-0.27, 0.0, -1.0),
            (-0.27, -0.014, 0.0),
            (-0.27, 0.0, -1.0),
            (-0.475, -0.042, 1.0),
            (-0.475, 0.0, 1.0),
            (-0.475, 0.0, -1.0),
            (-0.065, 0.0, 0.0),
            (0.14, -0.014, 1.0),
            (-0.27, -0.042, -1.0),
            (-0.885, 0.042, -1.0),
            (-0.885, 0.042, 1.0),
            (-0.065, 0.042, 0.0),
            (-1.09, 0.042, -1.0),
        ]
    );
}

fn experts(name: &str) -> ExpertBase {
    let p = params();
    let path = format!("{}/experts/mountain_car/{name}.rules", env!("CARGO_MANIFEST_DIR"));
    load_expert_rules(Path::new(&path), ExpertSchema { dimensions: &p.rules.dimensions, actions: &[-1.0, 0.0, 1.0] })
        .unwrap()
}

#[test]
fn the_correct_base_alone_reaches_the_goal() {
    let mut env = MountainCar::new();
    let config = params().check(2, &[-1.0, 0.0, 1.0]).unwrap();
    let mut base = config.corner_rule_base();
    inject(&mut base, &experts("distilled"), 1000.0).unwrap();
    let mut q = QFunction::new(base, config.five().clone()).unwrap();
    let outcome = evaluate_greedy(&mut env, &config, &mut q, 0).unwrap();
    assert!(outcome.succeeded, "{outcome:?}");
}

#[test]
fn learning_from_the_correct_base_converges_faster_than_without() {
    let mut env = MountainCar::new();
    let config = params().check(2, &env.spec().actions).unwrap();
    let mut base = config.corner_rule_base();
    let ids = inject(&mut base, &experts("distilled"), 1000.0).unwrap();
    assert_eq!(ids.len(), 21);
    let mut trainer = Trainer::new(FriqLearner::new(config, base).unwrap(), 0);
    let summary = trainer.run(&mut env, &mut []).unwrap();
    assert!(summary.converged);
    assert!(summary.episodes < 29, "{summary:?}");
    // Injected rules keep their kind and injected antecedent.
    let rb = trainer.learner().rule_base();
    let i = rb.index_of(ids[0]).unwrap();
    assert_eq!(rb.kind(i), hfriq::rules::RuleKind::Expert);
    assert_eq!(rb.injected(i), Some(&[-0.475, -0.014, -1.0][..]));
}

proptest! {
    #![proptest_config(common::seeded(256))]
    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,200}") {
        let _ = parse(&text);
    }

    #[test]
    fn rule_shaped_text_never_panics(words in prop::collection::vec(prop::sample::select(vec![
        "if", "and", "then", "is", "position", "velocity", "force", "LEFT3", "RIGHT", "0", "-0.475", "1e9", "nan", "#", "allow", "conflicts", "\n",
    ]), 0..30)) {
        let _ = parse(&words.join(" "));
    }
}

#[test]
fn an_expert_rule_with_a_cell_reach_speaks_only_in_its_own_cell() {
    let env = MountainCar::new();
    let mut local = params();
    local.injection.reach = hfriq::knowledge::ExpertReach::Cell;
    let expert = parse("if position is -0.475 and velocity is 0.014 then force is 1\n").unwrap();
    let q_of = |p: &FriqParams, with_expert: bool, state: [f64; 2]| {
        let mut run = hfriq::learn::RunBuilder::new(p.clone(), env.spec());
        if with_expert {
            run = run.experts(expert.clone(), hfriq::registry::expert_q(env.spec()));
        }
        let mut trainer = run.build().unwrap();
        trainer.action_values(env.spec(), &state).unwrap()
    };
    // In its cell the rule and its alternatives decide.
    assert_eq!(q_of(&local, true, [-0.475, 0.014]), vec![-500.0, -500.0, 1000.0]);
    // One velocity step away, in the next cell, the interpolation is that of the corner rules
    // alone; a rule that speaks everywhere sets that cell's values too.
    assert_eq!(q_of(&local, true, [-0.475, 0.042]), q_of(&local, false, [-0.475, 0.042]));
    assert_ne!(q_of(&params(), true, [-0.475, 0.042]), q_of(&params(), false, [-0.475, 0.042]));
}

#[test]
fn the_oracle_judges_the_shipped_correct_base_rule_by_rule() {
    let p = params();
    let correct = load_expert_rules(
        Path::new("experts/mountain_car/distilled.rules"),
        ExpertSchema { dimensions: &p.rules.dimensions, actions: &[-1.0, 0.0, 1.0] },
    )
    .unwrap();
    let judged = hfriq::knowledge::judge_mountain_car(&correct, &[-1.0, 0.0, 1.0], [0.1025, 0.014], 2);
    let wrong: Vec<usize> =
        correct.rules.iter().zip(&judged).filter(|(_, j)| !j.correct).map(|(r, _)| r.line).collect();
    // Distilled from an interpolated base, five of its 21 rules are wrong on their own, such as
    // "at -0.885 moving right slowly, push left" (43 steps to the goal pushing right, 135 left).
    assert_eq!(wrong, vec![5, 7, 12, 17, 21]);
    let seven = &judged[correct.rules.iter().position(|r| r.line == 7).unwrap()];
    assert_eq!(seven.steps, vec![Some(135), Some(53), Some(43)]);
    assert_eq!(seven.best(), Some(2));
}

#[test]
fn a_bound_on_the_td_target_stops_the_runaway_through_the_goal() {
    let env = MountainCar::new();
    let correct = load_expert_rules(
        Path::new("experts/mountain_car/distilled.rules"),
        ExpertSchema { dimensions: &params().rules.dimensions, actions: &[-1.0, 0.0, 1.0] },
    )
    .unwrap();
    let largest_q = |p: FriqParams| {
        let mut trainer = hfriq::learn::RunBuilder::new(p, env.spec())
            .experts(correct.clone(), hfriq::registry::expert_q(env.spec()))
            .build()
            .unwrap();
        let mut car = MountainCar::new();
        for _ in 0..20 {
            trainer.run_episode(&mut car).unwrap();
        }
        trainer.learner().rule_base().consequents().iter().copied().fold(f64::MIN, f64::max)
    };
    // Bootstrapped through the goal, the goal's cell climbs by about 500 a visit.
    assert!(largest_q(params()) > 2000.0);
    let mut bounded = params();
    bounded.update.max_target = Some(1000.0);
    assert!(largest_q(bounded) <= 1000.0);
}

#[test]
fn minus_zero_is_the_state_zero_so_a_conflict_with_it_is_found() {
    let e = parse("if position is -0.475 and velocity is 0 then force is 1\nif position is -0.475 and velocity is -0 then force is -1\n")
        .unwrap_err();
    assert!(e.to_string().contains("line 1"), "{e}");
    let b = parse("if position is -0.475 and velocity is -0.0 then force is 1\n").unwrap();
    assert!(b.rules[0].state[1].is_sign_positive());
}

#[test]
fn the_checked_base_is_correct_rule_by_rule_and_with_the_hfriq_preset_solves_the_task_at_once() {
    let env = MountainCar::new();
    let p = preset("hfriq", env.spec()).unwrap();
    let schema = ExpertSchema { dimensions: &p.rules.dimensions, actions: &[-1.0, 0.0, 1.0] };
    let checked = load_expert_rules(Path::new("experts/mountain_car/correct.rules"), schema).unwrap();
    assert_eq!(checked.rules.len(), 16);
    let judged = hfriq::knowledge::judge_mountain_car(&checked, &[-1.0, 0.0, 1.0], [0.1025, 0.014], 2);
    assert!(judged.iter().all(|j| j.correct), "{judged:?}");
    // Case II.a of docs/results.md: solved after the first episode, greedily too.
    let mut trainer = hfriq::learn::RunBuilder::new(p, env.spec())
        .experts(checked, hfriq::registry::expert_q(env.spec()))
        .build()
        .unwrap();
    let summary = trainer.run(&mut MountainCar::new(), &mut []).unwrap();
    assert!(summary.converged && summary.episodes == 1, "{summary:?}");
    assert_eq!(summary.rules, 66);
    let greedy = summary.evaluation.as_ref().expect("the stop test's greedy episode");
    assert_eq!((greedy.episodes, greedy.successes), (1, 1), "{greedy:?}");
}

#[test]
fn the_hfriq_preset_is_the_reference_with_velocity_weighed_as_position_no_bootstrap_through_the_goal_and_a_greedy_stop_test()
 {
    let env = MountainCar::new();
    let (reference, hfriq) = (preset("friq-reference", env.spec()).unwrap(), preset("hfriq", env.spec()).unwrap());
    assert_eq!(hfriq.interpolation.universes[1].scaling, vec![(-0.1, 0.205 / 0.028)]);
    assert!(hfriq.update.zero_terminal_value && !reference.update.zero_terminal_value);
    let mut same = hfriq.clone();
    same.interpolation = reference.interpolation.clone();
    same.update.zero_terminal_value = false;
    assert_eq!(
        same.convergence,
        hfriq::run::Convergence::MeanReward { window: 1, min_reward: -5000.0, greedy_episodes: 1 },
        "converged means that the episode and the greedy policy after it both solve the task"
    );
    same.convergence = reference.convergence.clone();
    same.optimised = None;
    assert_eq!(same, reference, "nothing else differs, but what --optimize turns on");
    // Optimised, it prunes only at convergence; the reference prunes after every episode, at
    // the defaults.
    let (mut reference, mut hfriq) = (reference, hfriq);
    reference.optimize();
    hfriq.optimize();
    let pruning = |p: &hfriq::learn::FriqParams| p.pruning.clone().unwrap();
    assert_eq!((pruning(&reference).path_tolerance, pruning(&reference).converged_tolerance), (10.0, None));
    assert_eq!((pruning(&hfriq).during_learning, pruning(&hfriq).converged_tolerance), (false, Some(50.0)));
    assert!(pruning(&reference).during_learning);
    assert_eq!((hfriq.tuning, hfriq.merging), (reference.tuning, reference.merging));
    // It starts where the unoptimised learner starts; the reference quantises the start.
    assert!(!hfriq.episode.quantise_start && reference.episode.quantise_start);
}

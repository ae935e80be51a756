//! The tile-coding Sarsa(λ) baseline against the classic's figures, the command line of
//! `train --learner tile-sarsa` and of `experiment compare`, and FRIQ(λ)'s traces.

use crate::common::hfriq;
use hfriq::baseline::TileSarsa;
use hfriq::env::{
    Environment,
    gym::{GymAcrobot, GymMountainCar},
};
use hfriq::experiment::COMPARE_LEARNERS;
use hfriq::learn::FriqLearner;
use hfriq::registry;
use hfriq::registry::preset;
use hfriq::run::{EpisodeRecord, Observer, RunSummary};

struct Records(Vec<EpisodeRecord>);

impl Observer for Records {
    fn on_episode(&mut self, record: &EpisodeRecord) {
        self.0.push(record.clone());
    }
    fn on_end(&mut self, _: &RunSummary) {}
}

fn mountain_car_run(seed: u64) -> (RunSummary, Vec<EpisodeRecord>) {
    let mut env = GymMountainCar::new();
    let params = registry::baseline(env.spec()).unwrap();
    let mut trainer = TileSarsa::trainer(params, env.spec(), seed).unwrap();
    let mut records = Records(Vec::new());
    let summary = trainer.run(&mut env, &mut [&mut records]).unwrap();
    (summary, records.0)
}

/// Sutton and Barto's learner on MountainCar-v0 reaches the goal first in episode 22 (median
/// of 20 seeds) and ten times in a row by episode 42; ours, over five seeds, alike (measured:
/// first goal 16–22, ten in a row by 43–50); and seed 0 is pinned.
#[test]
fn the_baseline_learns_mountain_car_as_the_classic_does() {
    let mut firsts = Vec::new();
    for seed in 0..5 {
        let (summary, records) = mountain_car_run(seed);
        assert!(summary.converged && summary.episodes < 100, "seed {seed}: {summary:?}");
        let first = records.iter().position(|r| r.reached_goal).unwrap() + 1;
        firsts.push(first);
        let ten_in_a_row = (10..=records.len()).find(|&k| records[k - 10..k].iter().all(|r| r.reached_goal));
        assert!(ten_in_a_row.is_some_and(|k| k <= 60), "seed {seed}: ten goals in a row by {ten_in_a_row:?}");
    }
    firsts.sort_unstable();
    assert!((10..=35).contains(&firsts[2]), "median first goal {firsts:?}");
    let (summary, _) = mountain_car_run(0);
    assert_eq!((summary.episodes, summary.total_steps, summary.rules), (63, 10923, 1296));
}

#[test]
fn train_runs_the_baseline_and_refuses_friq_flags_by_name() {
    let out = hfriq(&["train", "--learner", "tile-sarsa", "--env", "gym-mountain-car", "-q", "--jsonl", "-"]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.lines().count(), 64, "63 episodes and the summary");
    assert!(text.lines().last().unwrap().contains("\"converged\":true"));
    for flag in [&["--optimize"][..], &["--expert", "experts/gym/mountain-car.rules"], &["--preset", "friq"]] {
        let mut args = vec!["train", "--learner", "tile-sarsa", "--env", "gym-mountain-car"];
        args.extend_from_slice(flag);
        let out = hfriq(&args);
        assert_eq!(out.status.code(), Some(2), "{flag:?}");
        assert!(String::from_utf8_lossy(&out.stderr).contains(flag[0]), "{flag:?}");
    }
}

#[test]
fn compare_runs_every_learner_per_task_and_tables_their_steps() {
    let dir = tempfile::tempdir().unwrap();
    let out_dir = dir.path().join("compare");
    let out =
        hfriq(&["experiment", "compare", "--seeds", "2", "--env", "gym-pendulum", "--out", out_dir.to_str().unwrap()]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let table = std::fs::read_to_string(out_dir.join("comparison.md")).unwrap();
    assert!(!out_dir.join("compare.md").exists(), "one table: comparison.md");
    assert!(table.contains("greedy on fresh seeds"), "{table}");
    for learner in COMPARE_LEARNERS.map(|l| format!("| gym-pendulum | {l} |")) {
        assert!(table.contains(&learner), "{learner}: {table}");
    }
    let runs = std::fs::read_to_string(out_dir.join("runs.jsonl")).unwrap();
    assert_eq!(runs.lines().count(), 2 * COMPARE_LEARNERS.len());
    // Each run keeps its episodes' rewards beside their steps, for the curves.
    for line in runs.lines() {
        let run: serde_json::Value = serde_json::from_str(line).unwrap();
        assert_eq!(run["rewards"].as_array().unwrap().len(), run["steps"].as_array().unwrap().len());
    }
    let curves = std::fs::read_to_string(out_dir.join("comparison_curves.svg")).unwrap();
    for text in COMPARE_LEARNERS.map(|l| format!(">\n{l}\n<")).iter().chain(&[">\ngym-pendulum\n<".to_string()]) {
        assert_eq!(curves.matches(text.as_str()).count(), 1, "{text}");
    }
    assert!(curves.contains("stop test: mean of 20 episodes above -250"));
    let out = hfriq(&["experiment", "compare", "--env", "mountain-car", "--out", out_dir.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2), "only the Gymnasium tasks");
}

/// With traces, a TD error reaches the rules of the step before; without, it does not.
#[test]
fn friq_lambda_carries_a_td_error_back_to_the_rules_of_the_step_before() {
    let spec = GymMountainCar::new().spec().clone();
    let learner = |trace_decay: f64| {
        let mut params = preset("friq", &spec).unwrap();
        params.update.trace_decay = trace_decay;
        let config = params.check_for(&spec).unwrap();
        let base = config.corner_rule_base();
        FriqLearner::new(config, base).unwrap()
    };
    let (s0, s1) = ([-1.2, -0.07], [0.6, 0.07]);
    let mut values = Vec::new();
    for trace_decay in [0.0, 0.9] {
        let mut l = learner(trace_decay);
        l.begin_episode(1);
        // dQ = 0.3 · (−0.5) lies inside the insertion thresholds: consequent updates only.
        l.update(&s0, -1.0, 0.0, 0.0).unwrap();
        l.update(&s1, -1.0, -0.5, 0.0).unwrap();
        values.push(l.q_function_mut().value(&[s0[0], s0[1], -1.0]).unwrap());
    }
    assert_eq!(values[0], 0.0, "the one-step update leaves s0 alone");
    assert!(values[1] < -0.1, "the trace of s0's corner rule took the error: {}", values[1]);
    // Traces follow rules by index, which the optimisation moves and removes: asked for
    // together they are refused, and `--optimize` turns them off.
    let mut params = preset("friq", &spec).unwrap();
    params.update.trace_decay = 0.9;
    let mut optimised = params.clone();
    params.tuning = Some(hfriq::knowledge::TuningParams::default());
    let error = params.check_for(&spec).unwrap_err().to_string();
    assert!(error.contains("update.trace_decay"), "{error}");
    optimised.optimize();
    assert_eq!(optimised.update.trace_decay, 0.0);
    assert!(optimised.check_for(&spec).is_ok());
}

/// `friq-dense` starts from a rule at every grid point for every action, learns on the
/// observations as they come, and its runs on Mountain car and Pendulum are pinned (seed 0).
#[test]
fn friq_dense_starts_from_its_grid_and_sees_observations_unquantised() {
    use hfriq::env::gym::GymPendulum;
    use hfriq::learn::RunBuilder;
    let spec = GymMountainCar::new().spec().clone();
    let config = preset("friq-dense", &spec).unwrap().check_for(&spec).unwrap();
    let base = config.corner_rule_base();
    assert_eq!(base.len(), 10 * 9 * 3, "a rule at every grid point and action, the corners among them");
    let mut observation = [-0.5123, 0.00456];
    config.protocol().prepare(&mut observation);
    assert_eq!(observation, [-0.5123, 0.00456], "not quantised");
    let friq = preset("friq", &spec).unwrap().check_for(&spec).unwrap();
    friq.protocol().prepare(&mut observation);
    assert_ne!(observation, [-0.5123, 0.00456], "the friq preset quantises");
    let mut without_grid = preset("friq-dense", &spec).unwrap();
    without_grid.episode.observation_grid = None;
    without_grid.insertion.test = hfriq::learn::Insertion::Distance { rates: vec![10.0; 3] };
    assert!(without_grid.check_for(&spec).unwrap_err().to_string().contains("rules.grid_start"));

    let run = |env: &mut dyn Environment| {
        let spec = env.spec().clone();
        let mut trainer = RunBuilder::new(preset("friq-dense", &spec).unwrap(), &spec).build().unwrap();
        let summary = trainer.run(env, &mut []).unwrap();
        (summary.converged, summary.episodes, summary.rules)
    };
    // Mountain car's window passes at episode 40 and its greedy check of ten fresh seeds at
    // 49; Pendulum's window at 57, its check one later.
    assert_eq!(run(&mut GymMountainCar::new()), (true, 49, 270));
    assert_eq!(run(&mut GymPendulum::new()), (true, 58, 675));
    // Acrobot's step size halves after 60 episodes (66 episodes at a constant alpha).
    assert_eq!(run(&mut GymAcrobot::new()), (true, 67, 384));
}

/// Acrobot's `friq-dense` lets every rule take its share of an update: its 384 rules lie so
/// far apart that a state's normalised weights are spread over many of them, and with the
/// `friq` threshold of 0.05 none learns, so no episode reaches the goal.
#[test]
fn acrobot_dense_learns_only_when_every_rule_takes_its_share() {
    use hfriq::learn::RunBuilder;
    let spec = GymAcrobot::new().spec().clone();
    let params = preset("friq-dense", &spec).unwrap();
    assert_eq!(params.interpolation.universes[6].scaling, vec![(-1.0, 5.0)], "torques 5 apart");
    assert_eq!(params.clone().check_for(&spec).unwrap().corner_rule_base().len(), 2 * 2 * 2 * 2 * 2 * 4 * 3);
    let mut thresholded = params;
    thresholded.update.weight_threshold = 0.05;
    thresholded.episode.max_episodes = 30;
    let summary = RunBuilder::new(thresholded, &spec).build().unwrap().run(&mut GymAcrobot::new(), &mut []).unwrap();
    assert_eq!(summary.total_steps, 30 * 500, "{summary:?}");
}

/// `insertion.max_rules` bounds the rule base: large updates past it move consequents.
#[test]
fn a_rule_bound_stops_the_base_growing() {
    use hfriq::learn::RunBuilder;
    let mut env = GymMountainCar::new();
    let spec = env.spec().clone();
    let mut params = preset("friq", &spec).unwrap();
    params.episode.max_episodes = 40;
    let unbounded = RunBuilder::new(params.clone(), &spec).build().unwrap().run(&mut env, &mut []).unwrap();
    assert!(unbounded.rules > 30, "{unbounded:?}");
    params.insertion.max_rules = Some(30);
    let bounded =
        RunBuilder::new(params.clone(), &spec).build().unwrap().run(&mut GymMountainCar::new(), &mut []).unwrap();
    assert_eq!(bounded.rules, 30);
    params.insertion.max_rules = Some(0);
    assert!(params.check_for(&spec).unwrap_err().to_string().contains("insertion.max_rules"));
}

/// A saved rule base names the preset it was learned with, and `evaluate` reads it with
/// that preset's interpolation unless told otherwise: Mountain car's `friq-dense` base
/// reaches the goal read as it was learned, and not read with `friq`'s unit-scaled forces.
#[test]
fn a_rule_base_is_read_with_the_preset_it_was_learned_with() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("mc.json");
    let path = path.to_str().unwrap();
    let out = hfriq(&["train", "--env", "gym-mountain-car", "--preset", "friq-dense", "-q", "--save", path]);
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(std::fs::read_to_string(path).unwrap().contains("\"preset\": \"friq-dense\""));
    let evaluate = |extra: &[&str]| {
        let mut args = vec!["evaluate", "--rules", path];
        args.extend_from_slice(extra);
        let out = hfriq(&args);
        (out.status.code(), String::from_utf8_lossy(&out.stdout).to_string())
    };
    let (code, text) = evaluate(&[]);
    assert_eq!(code, Some(0), "{text}");
    assert!(text.contains("reached the goal"), "{text}");
    let (code, text) = evaluate(&["--preset", "friq"]);
    assert_eq!(code, Some(1), "{text}");
    assert!(text.contains("did not reach the goal"), "{text}");
    // Read on another environment, a base is not read with its preset (and fails on its
    // dimensions, by name).
    let out = hfriq(&["evaluate", "--rules", path, "--env", "mountain-car"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("gym-mountain-car"));
}

/// A run names its own preset in its rule base, also when it starts from a base that names
/// another: the values are learned with the run's parameters from there on.
#[test]
fn a_run_names_its_own_preset_in_the_rule_base() {
    use hfriq::learn::RunBuilder;
    let spec = GymMountainCar::new().spec().clone();
    let params = preset("friq-dense", &spec).unwrap();
    let mut start = params.clone().check_for(&spec).unwrap().corner_rule_base();
    start.set_preset(Some("friq-dense".into()));
    let preset_of = |run: RunBuilder| run.build().unwrap().learner().rule_base().preset().map(str::to_string);
    let run = || RunBuilder::new(params.clone(), &spec).starting_from(start.clone());
    assert_eq!(preset_of(run()), None, "continued with parameters of no name");
    assert_eq!(preset_of(run().preset("friq-dense")).as_deref(), Some("friq-dense"));
}

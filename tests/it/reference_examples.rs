//! The FRIQ-learning framework's cart-pole and acrobot runs as its C port gives them: episode
//! for episode, and step for step against the reference's traces of the first episodes
//! (`tests/fixtures/reference/`, written by the reference; format in their first line).

use crate::common::hfriq;
use hfriq::env::{Acrobot, CartPole, Environment};
use hfriq::learn::{FriqLearner, RunBuilder};
use hfriq::registry::preset;
use hfriq::run::{EpisodeRecord, Observer, RunSummary};

#[derive(Default)]
struct Log(Vec<EpisodeRecord>);

impl Observer for Log {
    fn on_episode(&mut self, record: &EpisodeRecord) {
        self.0.push(record.clone());
    }
    fn on_end(&mut self, _: &RunSummary) {}
}

fn run(env: &mut dyn Environment) -> (RunSummary, Vec<EpisodeRecord>) {
    let params = preset("friq-reference", env.spec()).unwrap();
    let mut trainer = RunBuilder::new(params, env.spec()).build().unwrap();
    let mut log = Log::default();
    let summary = trainer.run(env, &mut [&mut log]).unwrap();
    (summary, log.0)
}

/// Steps and rules of every episode. The reference gives episodes 1–3 step for step (its
/// traces, checked below), the last episodes, the totals of 33 002 and 21 207 steps and the
/// stop test's consequent changes; the episodes between are pinned as hfriq runs them.
const CART_POLE_STEPS: [usize; 58] = [
    32, 51, 251, 28, 18, 20, 35, 28, 45, 21, 117, 110, 89, 20, 20, 19, 21, 21, 107, 21, 22, 1000, 961, 967, 1000, 170,
    88, 1000, 874, 926, 906, 893, 881, 879, 871, 863, 863, 863, 871, 878, 880, 871, 873, 868, 867, 867, 867, 872, 872,
    883, 869, 914, 862, 860, 927, 1000, 1000, 1000,
];
const CART_POLE_RULES: [usize; 58] = [
    33, 42, 53, 55, 57, 57, 59, 60, 62, 62, 75, 88, 95, 97, 97, 98, 99, 99, 102, 104, 105, 105, 113, 117, 125, 135,
    142, 142, 143, 144, 146, 148, 150, 150, 152, 153, 153, 153, 154, 157, 157, 159, 160, 161, 162, 162, 163, 164, 167,
    168, 170, 174, 175, 180, 182, 182, 182, 182,
];
const ACROBOT_STEPS: [usize; 110] = [
    69, 375, 71, 130, 227, 137, 97, 152, 108, 138, 109, 156, 150, 142, 101, 157, 977, 761, 936, 185, 142, 153, 897,
    919, 182, 732, 839, 764, 1000, 152, 89, 209, 103, 807, 126, 154, 111, 346, 256, 139, 161, 161, 148, 128, 79, 135,
    134, 167, 141, 110, 115, 102, 188, 123, 235, 202, 194, 115, 115, 129, 121, 89, 70, 132, 102, 98, 101, 120, 97, 106,
    115, 122, 57, 94, 117, 144, 117, 132, 101, 107, 107, 107, 155, 146, 126, 83, 96, 142, 61, 183, 213, 74, 95, 56, 73,
    94, 125, 139, 149, 55, 93, 57, 57, 57, 57, 57, 57, 57, 57, 57,
];
const ACROBOT_RULES: [usize; 110] = [
    33, 39, 42, 51, 54, 63, 75, 82, 88, 90, 94, 102, 113, 115, 120, 122, 126, 133, 138, 139, 147, 152, 152, 161, 168,
    172, 178, 182, 182, 185, 188, 191, 195, 202, 209, 211, 212, 220, 229, 236, 243, 244, 245, 246, 247, 252, 256, 259,
    261, 262, 263, 266, 272, 274, 277, 279, 282, 284, 290, 295, 297, 298, 299, 304, 307, 307, 308, 311, 318, 320, 321,
    324, 324, 325, 327, 329, 330, 334, 337, 337, 338, 339, 342, 344, 346, 347, 348, 351, 351, 353, 357, 357, 357, 357,
    358, 358, 358, 361, 366, 366, 367, 367, 367, 367, 367, 367, 367, 367, 367, 367,
];

fn episode(r: &EpisodeRecord) -> (usize, f64, usize) {
    (r.steps, r.reward, r.rules)
}

#[test]
fn cart_pole_converges_after_58_episodes_with_182_rules() {
    let (summary, log) = run(&mut CartPole::new());
    assert!(summary.converged);
    assert_eq!((summary.episodes, summary.rules), (58, 182));
    assert_eq!(log.iter().map(|r| r.steps).sum::<usize>(), 33002);
    assert_eq!(episode(&log[0]), (32, -14310.823782209298, 33));
    for r in &log[55..] {
        assert_eq!(episode(r), (1000, 5010.5751583700285, 182), "episode {}", r.episode);
    }
    // The stop test fails after 57 on the consequents (351.9 >= 250) and passes after 58.
    assert!((log[56].max_q_change - 351.9).abs() < 0.05, "{}", log[56].max_q_change);
    assert!((log[57].max_q_change - 228.1).abs() < 0.05, "{}", log[57].max_q_change);
    assert_eq!(log.iter().map(|r| r.steps).collect::<Vec<_>>(), CART_POLE_STEPS);
    assert_eq!(log.iter().map(|r| r.rules).collect::<Vec<_>>(), CART_POLE_RULES);
    assert_eq!((log[1].reward, log[2].reward), (-13496.62916204838, -12918.566568676968));
}

#[test]
fn acrobot_converges_after_110_episodes_with_367_rules() {
    let (summary, log) = run(&mut Acrobot::new());
    assert!(summary.converged);
    assert_eq!((summary.episodes, summary.rules), (110, 367));
    assert_eq!(log.iter().map(|r| r.steps).sum::<usize>(), 21207);
    assert_eq!(episode(&log[0]), (69, 320.0, 33));
    for r in &log[101..] {
        assert_eq!(episode(r), (57, 440.0, 367), "episode {}", r.episode);
    }
    assert!((log[108].max_q_change - 50.80).abs() < 0.005, "{}", log[108].max_q_change);
    assert_eq!(log.iter().map(|r| r.steps).collect::<Vec<_>>(), ACROBOT_STEPS);
    assert_eq!(log.iter().map(|r| r.rules).collect::<Vec<_>>(), ACROBOT_RULES);
    // Every episode that reaches the goal earns 1000 once and -10 for every other step.
    for r in &log {
        let expected = if r.reached_goal { 1000.0 - 10.0 * (r.steps - 1) as f64 } else { -10.0 * r.steps as f64 };
        assert_eq!(r.reward, expected, "episode {}", r.episode);
    }
    assert!((log[109].max_q_change - 48.70).abs() < 0.005, "{}", log[109].max_q_change);
}

/// One `S` line and the `U` line after it.
struct TraceStep {
    episode: usize,
    step: usize,
    state: Vec<f64>,
    reward: f64,
    terminal: bool,
    quantised: Vec<f64>,
    next_action: usize,
    q_now: f64,
    q_next: f64,
    dq: f64,
    hit: Option<usize>,
    rules: usize,
    inserted_flag: bool,
}

/// `key=value` fields of a trace line; a value runs to the next field (states have four).
fn fields(line: &str) -> Vec<(String, Vec<String>)> {
    let mut out: Vec<(String, Vec<String>)> = Vec::new();
    for word in line.split_whitespace() {
        match word.split_once('=') {
            Some((k, v)) => out.push((k.to_string(), vec![v.to_string()])),
            None => {
                if let Some(last) = out.last_mut() {
                    last.1.push(word.to_string());
                }
            }
        }
    }
    out
}

fn field<'a>(fields: &'a [(String, Vec<String>)], key: &str) -> &'a [String] {
    &fields.iter().find(|(k, _)| k == key).unwrap_or_else(|| panic!("no {key}")).1
}

fn number(s: &str) -> f64 {
    s.parse().unwrap_or_else(|_| panic!("not a number: {s}"))
}

fn read_trace(text: &str) -> (Vec<(usize, usize)>, Vec<TraceStep>) {
    let (mut starts, mut steps) = (Vec::new(), Vec::new());
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    while let Some(line) = lines.next() {
        let words: Vec<&str> = line.split_whitespace().collect();
        match words[0] {
            "E" => starts.push((number(words[1]) as usize, number(&words[3]["a0=".len()..]) as usize)),
            "S" => {
                let s = fields(line);
                let u = fields(lines.next().unwrap());
                let hit = number(&field(&u, "hit")[0]);
                steps.push(TraceStep {
                    episode: number(words[1]) as usize,
                    step: number(words[2]) as usize,
                    state: field(&s, "s").iter().map(|x| number(x)).collect(),
                    reward: number(&field(&s, "r")[0]),
                    terminal: field(&s, "f")[0] == "1",
                    quantised: field(&s, "q").iter().map(|x| number(x)).collect(),
                    next_action: number(&field(&s, "a'")[0]) as usize,
                    q_now: number(&field(&u, "qnow")[0]),
                    q_next: number(&field(&u, "qp")[0]),
                    dq: number(&field(&u, "dq")[0]),
                    hit: (hit >= 0.0).then_some(hit as usize),
                    rules: number(&field(&u, "n")[0]) as usize,
                    inserted_flag: field(&u, "flag")[0] == "1",
                });
            }
            other => panic!("unknown trace line {other}"),
        }
    }
    (starts, steps)
}

fn bits(x: &[f64]) -> Vec<u64> {
    x.iter().map(|v| v.to_bits()).collect()
}

/// The first rule at `point`'s place in the vague environment, as the reference's exact hit.
fn exact_hit(learner: &FriqLearner, point: &[f64]) -> Option<usize> {
    let q = learner.q_function();
    let mut scaled = vec![0.0; point.len()];
    q.five().scale_point(point, &mut scaled).unwrap();
    let columns = q.scaled_columns();
    (0..learner.rule_base().len()).find(|&i| columns.iter().zip(&scaled).all(|(c, &v)| c[i] == v))
}

/// How far a traced value may lie from the reference's, relative to its size (at least 1):
/// the reference takes `D^5` in x87 extended precision and adds the weights in rule order,
/// hfriq in eight lanes, so values differ in their last bits while every decision agrees.
const MAX_DEVIATION: f64 = 1e-12;

/// Replays the reference's episode protocol with the learner step by step and checks every
/// traced quantity for the episodes of the trace: states, rewards, quantised states, actions,
/// exact hits, rule counts and the inserted flag bit for bit, Q values and dQ within
/// [`MAX_DEVIATION`]. Returns the largest deviation seen.
fn replay(env: &mut dyn Environment, trace: &str) -> f64 {
    let mut worst: f64 = 0.0;
    let (starts, steps) = read_trace(trace);
    let params = preset("friq-reference", env.spec()).unwrap();
    let config = params.clone().check_for(env.spec()).unwrap();
    let grid = config.observation_grid().unwrap().clone();
    let mut learner = FriqLearner::new(config.clone(), config.corner_rule_base()).unwrap();
    let actions = env.spec().actions.clone();
    let n = actions.len();
    let mut traced = steps.iter().peekable();
    for &(number, start_action) in &starts {
        let mut state = vec![0.0; env.spec().observation.len()];
        env.reset(None, &mut state);
        learner.begin_episode(number);
        let mut reward = 0.0;
        let (mut action, _) = learner.greedy(&state, &actions).unwrap();
        assert_eq!(action, start_action, "episode {number}: start action");
        while let Some(t) = traced.next_if(|t| t.episode == number) {
            let at = format!("episode {} step {}", t.episode, t.step);
            let mut next = state.clone();
            let out = env.step(action, &mut next);
            assert_eq!(bits(&next), bits(&t.state), "{at}: state");
            assert_eq!(out.reward.to_bits(), t.reward.to_bits(), "{at}: reward");
            assert_eq!(out.terminated, t.terminal, "{at}: terminal");
            grid.quantise(&mut next);
            assert_eq!(bits(&next), bits(&t.quantised), "{at}: quantised state");
            let (next_action, q_next) = learner.greedy(&next, &actions).unwrap();
            assert!(next_action < n);
            assert_eq!(next_action, t.next_action, "{at}: a'");
            let mut point = state.clone();
            point.push(actions[action]);
            assert_eq!(learner.rule_base().len(), t.rules, "{at}: rules");
            assert_eq!(learner.update_limit() < t.rules, t.inserted_flag, "{at}: inserted flag");
            assert_eq!(exact_hit(&learner, &point), t.hit, "{at}: exact hit");
            let q_now = learner.q_function_mut().value(&point).unwrap();
            let report = learner.update(&state, actions[action], out.reward, q_next).unwrap();
            reward += out.reward;
            for (what, ours, theirs) in
                [("Q(s, a)", q_now, t.q_now), ("Q(s', a')", q_next, t.q_next), ("dQ", report.dq, t.dq)]
            {
                let deviation = (ours - theirs).abs() / theirs.abs().max(1.0);
                assert!(deviation <= MAX_DEVIATION, "{at}: {what} {ours} vs {theirs}");
                worst = worst.max(deviation);
            }
            state = next;
            action = next_action;
        }
        let outcome = hfriq::run::EpisodeOutcome {
            steps: 0,
            reward,
            terminated: false,
            truncated: false,
            reached_goal: false,
            succeeded: false,
        };
        learner.end_episode(&actions, &outcome).unwrap();
    }
    assert!(traced.next().is_none(), "trace steps left over");
    worst
}

#[test]
fn cart_pole_follows_the_reference_trace_step_for_step() {
    let worst = replay(&mut CartPole::new(), include_str!("../fixtures/reference/cartpole_trace_ep1-3.txt"));
    println!("cart-pole: largest relative deviation of Q and dQ {worst:e}");
}

#[test]
fn acrobot_follows_the_reference_trace_step_for_step() {
    let worst = replay(&mut Acrobot::new(), include_str!("../fixtures/reference/acrobot_trace_ep1-2.txt"));
    println!("acrobot: largest relative deviation of Q and dQ {worst:e}");
}

#[test]
fn acrobot_vague_environment_is_the_reference_table() {
    let env = Acrobot::new();
    let config = preset("friq-reference", env.spec()).unwrap().check_for(env.spec()).unwrap();
    let dims = config.five().dims();
    let table = include_str!("../fixtures/reference/acrobot_universes.txt");
    let mut checked = 0;
    for line in table.lines().filter(|l| !l.starts_with('#')) {
        let w: Vec<&str> = line.split_whitespace().collect();
        let (k, u, v) = (number(w[0]) as usize, number(w[2]), number(w[3]));
        assert_eq!(dims[k].scaled(u).unwrap().to_bits(), v.to_bits(), "dimension {k} at {u}");
        checked += 1;
    }
    assert_eq!(checked, 5 * 41);
}

#[test]
fn cart_pole_rule_positions_sit_where_the_reference_measures_them() {
    let env = CartPole::new();
    let config = preset("friq-reference", env.spec()).unwrap().check_for(env.spec()).unwrap();
    let dims = config.five().dims();
    let v = |k: usize, x: f64| dims[k].scaled(x).unwrap();
    assert_eq!((v(0, -1.0), v(0, 1.0)), (6.992, 8.991999999999999));
    assert_eq!((v(1, -1.0), v(1, 0.0), v(1, 1.0)), (15.008000000000001, 16.0, 16.991999999999997));
    // A quantised angle k pi/60 falls on the universe index of the grid value 0.0524 k.
    for (k, grid) in [(-4, -0.2094), (-1, -0.0524), (1, 0.0524), (3, 0.1571)] {
        assert_eq!(v(2, f64::from(k) * std::f64::consts::PI / 60.0), v(2, grid), "angle {k}");
    }
}

/// `hfriq train --env NAME` is the reference run with no other flag, and its rule base goes
/// through `show`, `evaluate`, `reduce` and `distill`, and its distilled rules into HFRIQ, like
/// Mountain car's.
#[test]
fn the_commands_work_on_both_examples() {
    let dir = tempfile::tempdir().unwrap();
    for (env, summary, terms) in [
        ("cart-pole", "converged after 58 episodes with 182 rules", "UPRIGHT"),
        ("acrobot", "converged after 110 episodes with 367 rules", "DOWN"),
    ] {
        let base = dir.path().join(format!("{env}.json"));
        let base = base.to_str().unwrap();
        let o = hfriq(&["train", "--env", env, "--save", base]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        assert!(String::from_utf8_lossy(&o.stdout).contains(summary), "{}", String::from_utf8_lossy(&o.stdout));
        let shown = hfriq(&["show", base]);
        assert!(shown.status.success() && String::from_utf8_lossy(&shown.stdout).contains(terms));
        assert!(hfriq(&["evaluate", "--env", env, "--rules", base]).status.success(), "{env}: greedy episode");
        let reduced = dir.path().join(format!("{env}-reduced.json"));
        let reduced = reduced.to_str().unwrap();
        let o = hfriq(&["reduce", base, "--env", env, "--out", reduced]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let rules = dir.path().join(format!("{env}.rules"));
        let o = hfriq(&["distill", base, "--env", env, "--out", rules.to_str().unwrap()]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let o = hfriq(&["train", "--env", env, "-q", "--max-episodes", "3", "--expert", rules.to_str().unwrap()]);
        assert!(o.status.success() || o.status.code() == Some(1), "{}", String::from_utf8_lossy(&o.stderr));
    }
    // A rule base of one environment is refused by another with as many dimensions.
    let cart_pole = dir.path().join("cart-pole.json");
    let o = hfriq(&["evaluate", "--env", "acrobot", "--rules", cart_pole.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("cart-pole.json: dimensions[0]") && err.contains("angle_1"), "{err}");
}

//! Throughput of the hot paths: one conclusion against rule count (sampled and continuous,
//! 2 and 6 dimensions), the best-action query, one learning step, a tuning-and-merging step,
//! whole case-I runs (directly and inside the experiment harness), and the reference
//! framework's cart-pole and acrobot runs (whole, and one episode at the final rule count),
//! and `friq-dense` against the tile-coding baseline on two Gymnasium tasks (whole runs of
//! the comparison, per environment step).

use criterion::{BatchSize, BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hfriq::env::{Acrobot, CartPole, Environment, MountainCar};
use hfriq::experiment::{Table1Presets, plan_compare, plan_table1, run_spec};
use hfriq::fri::{Five, ScalingFunction, VagueDimension, VagueMode};
use hfriq::knowledge::{DistanceMerging, GradientTuning, MergingParams, TuningParams};
use hfriq::learn::{FriqLearner, QFunction, RunBuilder};
use hfriq::registry::preset;
use hfriq::rules::{Dimension, ExpertBase, ExpertRule, RuleBase, RuleKind};
use hfriq::run::Trainer;
use rand::RngExt;
use std::hint::black_box;
use std::time::Duration;

/// A rule base of `m` random rules in `dims` dimensions over [-1, 1], with its interpolator.
fn random_q(m: usize, dims: usize, sampled: bool) -> QFunction {
    let mut rng = hfriq::seeds::stream(1, "bench");
    let unit = ScalingFunction::constant(1.0).unwrap_or_else(|_| unreachable!());
    let mode = if sampled { VagueMode::Sampled { step: 0.01 } } else { VagueMode::Exact };
    let five_dims = (0..dims)
        .map(|k| VagueDimension::new(k, -1.0, 1.0, unit.clone(), mode.clone()).unwrap_or_else(|_| unreachable!()))
        .collect();
    let five = Five::new(five_dims, dims as f64).unwrap_or_else(|_| unreachable!());
    let names: Vec<Dimension> = (0..dims).map(|k| Dimension::new(format!("x{k}"), -1.0, 1.0)).collect();
    let mut base = RuleBase::new(names).unwrap_or_else(|_| unreachable!());
    for _ in 0..m {
        let point: Vec<f64> = (0..dims).map(|_| rng.random_range(-1.0..1.0)).collect();
        base.push(RuleKind::Learned, &point, rng.random_range(-1000.0..1000.0), None)
            .unwrap_or_else(|_| unreachable!());
    }
    QFunction::new(base, five).unwrap_or_else(|_| unreachable!())
}

fn conclusion(c: &mut Criterion) {
    let mut group = c.benchmark_group("conclusion");
    for dims in [3, 7] {
        for sampled in [true, false] {
            for m in [10, 100, 1_000, 10_000] {
                let mut q = random_q(m, dims, sampled);
                let point: Vec<f64> = (0..dims).map(|k| 0.013 * k as f64 - 0.2).collect();
                group.throughput(Throughput::Elements(m as u64));
                let label = format!("{}d-{}", dims - 1, if sampled { "sampled" } else { "exact" });
                group.bench_with_input(BenchmarkId::new(label, m), &m, |b, _| {
                    b.iter(|| black_box(q.value(black_box(&point))))
                });
            }
        }
    }
    group.finish();
}

fn best_action(c: &mut Criterion) {
    let mut group = c.benchmark_group("best_action");
    for m in [100, 1_000] {
        let mut q = random_q(m, 3, false);
        group.throughput(Throughput::Elements(m as u64));
        let mut x = 0.0;
        // A new state each time, so the per-state cache does not answer.
        group.bench_with_input(BenchmarkId::new("2d-exact-3-actions", m), &m, |b, _| {
            b.iter(|| {
                x = if x > 0.9 { -0.9 } else { x + 1e-4 };
                black_box(q.best_action(&[x, 0.1], &[-1.0, 0.0, 1.0]))
            })
        });
    }
    group.finish();
}

/// A fresh trainer for `params` on Mountain car (corner rules, seed 0), and its environment.
fn trainer_for(params: &hfriq::learn::FriqParams) -> (Trainer<FriqLearner>, MountainCar) {
    let env = MountainCar::new();
    (RunBuilder::new(params.clone(), env.spec()).build().unwrap_or_else(|_| unreachable!()), env)
}

/// The learner at the end of a run of `params` (to convergence or `max_episodes`).
fn learned_base(params: &hfriq::learn::FriqParams) -> (FriqLearner, MountainCar) {
    let (mut trainer, mut env) = trainer_for(params);
    trainer.run(&mut env, &mut []).unwrap_or_else(|_| unreachable!());
    (trainer.into_learner(), env)
}

/// A trainer after `episodes` episodes of `params`, and its environment.
fn trained(params: &hfriq::learn::FriqParams, episodes: usize) -> (Trainer<FriqLearner>, MountainCar) {
    let (mut trainer, mut env) = trainer_for(params);
    for _ in 0..episodes {
        trainer.run_episode(&mut env).unwrap_or_else(|_| unreachable!());
    }
    (trainer, env)
}

/// One learning episode of the training loop (`Trainer::run_episode`: act, step, learn, the
/// stop test), from the same trainer each time, per environment step: the reference's grid
/// run at its last episode, and continuous observations with about 100 rules (episode 7 of
/// `paper-normalised`, 2 000 steps from 86 to 129 rules) and with about 190 (episode 11).
fn learning_step(c: &mut Criterion) {
    let mut group = c.benchmark_group("learning_step");
    let spec = MountainCar::new().spec().clone();
    for (name, episode) in [("friq-reference", 29), ("paper-normalised", 7), ("paper-normalised", 11)] {
        let params = preset(name, &spec).unwrap_or_else(|_| unreachable!());
        let (trainer, env) = trained(&params, episode - 1);
        let before = trainer.learner().rule_base().len();
        let fresh = || (trainer.clone(), env.clone());
        let (mut probe, mut probe_env) = fresh();
        let record = probe.run_episode(&mut probe_env).unwrap_or_else(|_| unreachable!());
        group.throughput(Throughput::Elements(record.steps as u64));
        let id = format!("{name}-episode-{episode}-{before}-to-{}-rules", record.rules);
        group.bench_function(id, |b| {
            b.iter_batched(
                fresh,
                |(mut t, mut e)| black_box(t.run_episode(&mut e).map(|r| r.steps).ok()),
                BatchSize::LargeInput,
            )
        });
    }
    group.finish();
}

fn tuning_and_merging(c: &mut Criterion) {
    let spec = MountainCar::new().spec().clone();
    let mut params = preset("paper-normalised", &spec).unwrap_or_else(|_| unreachable!());
    params.episode.max_episodes = 30;
    let (learner, _) = learned_base(&params);
    let q = learner.q_function().clone();
    let rules = q.base().len();
    c.bench_function(&format!("tune_and_merge_step/{rules}-rules"), |b| {
        let mut q = q.clone();
        let mut x = -0.5;
        b.iter(|| {
            x = if x > 0.3 { -1.2 } else { x + 0.001 };
            let point = [x, 0.01, 1.0];
            let moved = GradientTuning::new(TuningParams::default()).step(&mut q, &point, -50.0).unwrap_or_default();
            black_box(DistanceMerging::new(MergingParams::paper(3)).merge(&mut q, &moved, 1, 1).ok())
        })
    });
}

fn whole_run(c: &mut Criterion) {
    let mut group = c.benchmark_group("case_I_run");
    group.sample_size(20);
    let spec = MountainCar::new().spec().clone();
    let params = preset("friq-reference", &spec).unwrap_or_else(|_| unreachable!());
    group.throughput(Throughput::Elements(15_548));
    group.bench_function("direct", |b| b.iter(|| black_box(learned_base(&params).0.rule_base().len())));
    let correct =
        ExpertBase { rules: vec![ExpertRule { state: vec![-0.5, 0.0], action: 1.0, line: 0 }], allow_conflicts: false };
    let plan = plan_table1("mountain-car", &Table1Presets::of(&spec), &correct, 1, 0).unwrap_or_default();
    group.bench_function("in_harness", |b| b.iter(|| black_box(run_spec(&plan[0]).map(|r| r.summary.rules).ok())));
    group.finish();
}

/// The FRIQ-learning framework's cart-pole (58 episodes, 33 002 steps, 182 rules) and
/// acrobot (110 episodes, 21 207 steps, 367 rules) runs: whole, per environment step, and the
/// last episode alone (from the trainer after all the others), per step at the final rule count.
fn reference_examples(c: &mut Criterion) {
    fn bench<E: Environment + Clone>(c: &mut Criterion, name: &str, env: E, episodes: usize, steps: u64) {
        let params = preset("friq-reference", env.spec()).unwrap_or_else(|_| unreachable!());
        let fresh =
            || (RunBuilder::new(params.clone(), env.spec()).build().unwrap_or_else(|_| unreachable!()), env.clone());
        let mut group = c.benchmark_group(format!("{name}_run"));
        group.sample_size(20);
        group.throughput(Throughput::Elements(steps));
        group.bench_function("whole", |b| {
            b.iter(|| {
                let (mut trainer, mut env) = fresh();
                black_box(trainer.run(&mut env, &mut []).map(|s| s.rules).ok())
            })
        });
        let (mut trainer, mut env) = fresh();
        for _ in 1..episodes {
            trainer.run_episode(&mut env).unwrap_or_else(|_| unreachable!());
        }
        let rules = trainer.learner().rule_base().len();
        let last = (trainer, env);
        let (mut probe, mut probe_env) = last.clone();
        let record = probe.run_episode(&mut probe_env).unwrap_or_else(|_| unreachable!());
        group.throughput(Throughput::Elements(record.steps as u64));
        group.bench_function(format!("last-episode-{rules}-rules"), |b| {
            b.iter_batched(
                || last.clone(),
                |(mut t, mut e)| black_box(t.run_episode(&mut e).map(|r| r.steps).ok()),
                BatchSize::LargeInput,
            )
        });
        group.finish();
    }
    bench(c, "cart_pole", CartPole::new(), 58, 33_002);
    bench(c, "acrobot", Acrobot::new(), 110, 21_207);
}

/// The comparison's first run of `friq-dense` and of the tile-coding baseline on Mountain car
/// and Acrobot (`hfriq experiment compare --seeds 1`), whole, per environment step: what
/// each learner costs a step, measured in one run.
fn gym_learners(c: &mut Criterion) {
    let envs = ["gym-mountain-car".to_string(), "gym-acrobot".to_string()];
    let plan = plan_compare(&envs, 1, 0, &[]).unwrap_or_default();
    let mut group = c.benchmark_group("gym_learners");
    group.sample_size(10);
    for spec in plan.iter().filter(|s| s.case.ends_with("/friq-dense") || s.case.ends_with("/tile-sarsa")) {
        let first = run_spec(spec).unwrap_or_else(|_| unreachable!());
        group.throughput(Throughput::Elements(first.summary.total_steps as u64));
        let id = format!("{}-{}-steps", spec.case.replace('/', "-"), first.summary.total_steps);
        group.bench_function(id, |b| b.iter(|| black_box(run_spec(spec).map(|r| r.summary.rules).ok())));
    }
    group.finish();
}

/// One learning step (the greedy action at a new state, then the TD update of the pair
/// before) of `friq-dense` on Gymnasium's Mountain car, with `m` rules spread at random over
/// the state-action space, from 100 to 100 000: the cost of a step as the base grows. The
/// base is held at `m` (`insertion.max_rules`), so every step is a consequent update.
fn step_cost(c: &mut Criterion) {
    use hfriq::env::gym::GymMountainCar;
    use hfriq::run::Learner;
    let env = GymMountainCar::new();
    let spec = env.spec();
    let mut group = c.benchmark_group("step_cost");
    group.sample_size(10);
    for m in [100usize, 1_000, 10_000, 100_000] {
        let mut params = preset("friq-dense", spec).unwrap_or_else(|_| unreachable!());
        params.rules.grid_start = false;
        params.insertion.max_rules = Some(m);
        let config = params.check_for(spec).unwrap_or_else(|_| unreachable!());
        let mut base = config.corner_rule_base();
        let mut rng = hfriq::seeds::stream(1, "bench/step-cost");
        let bounds: Vec<(f64, f64)> = base.dimensions().iter().map(|d| (d.lo, d.hi)).collect();
        while base.len() < m {
            let mut point: Vec<f64> = bounds[..2].iter().map(|&(lo, hi)| rng.random_range(lo..hi)).collect();
            point.push(spec.actions[rng.random_range(0..spec.actions.len())]);
            base.push(RuleKind::Learned, &point, rng.random_range(-100.0..0.0), None)
                .unwrap_or_else(|_| unreachable!());
        }
        let mut learner = FriqLearner::new(config, base).unwrap_or_else(|_| unreachable!());
        learner.start(0);
        learner.begin_episode(1);
        let actions = spec.actions.clone();
        let mut x = -0.6;
        let mut previous: Option<([f64; 2], usize)> = None;
        group.throughput(Throughput::Elements(1));
        group.bench_with_input(BenchmarkId::from_parameter(m), &m, |b, _| {
            b.iter(|| {
                // A new continuous state each step, as Gymnasium's are.
                x = if x > 0.4 { -1.1 } else { x + 1.3e-3 };
                let state = [x, 0.01];
                let (a, q) = learner.act(&state, &actions).unwrap_or_else(|_| unreachable!());
                if let Some((s, pa)) = previous {
                    learner.learn(&s, pa, &actions, -1.0, q).unwrap_or_else(|_| unreachable!());
                }
                previous = Some((state, a));
                black_box(q)
            })
        });
    }
    group.finish();
}

/// Injecting n expert rules (random grid states of a 2-D state space, with their
/// alternatives) into the corner rules: per rule, flat in n when injection is linear.
fn injection(c: &mut Criterion) {
    use hfriq::knowledge::{InjectionParams, inject_with};
    let mut group = c.benchmark_group("inject");
    group.sample_size(10);
    let grid: Vec<f64> = (0..=400).map(|i| -1.0 + f64::from(i) / 200.0).collect();
    let dims = vec![Dimension::new("x", -1.0, 1.0), Dimension::new("y", -1.0, 1.0), Dimension::new("a", -1.0, 1.0)];
    let params = InjectionParams { alternatives_q: Some(-500.0), ..Default::default() };
    for n in [2_000usize, 8_000, 32_000] {
        let mut rng = hfriq::seeds::stream(1, "bench/inject");
        let rules = (0..n)
            .map(|_| ExpertRule {
                state: vec![grid[rng.random_range(0..grid.len())], grid[rng.random_range(0..grid.len())]],
                action: [-1.0, 0.0, 1.0][rng.random_range(0..3)],
                line: 0,
            })
            .collect();
        let experts = ExpertBase { rules, allow_conflicts: true };
        let corners = RuleBase::with_corners(dims.clone()).unwrap_or_else(|_| unreachable!());
        group.throughput(Throughput::Elements(n as u64));
        group.bench_function(BenchmarkId::from_parameter(n), |b| {
            b.iter_batched(
                || corners.clone(),
                |mut base| {
                    inject_with(&mut base, &experts, 1000.0, &params, &[-1.0, 0.0, 1.0], None).map(|ids| ids.len()).ok()
                },
                BatchSize::SmallInput,
            );
        });
    }
    group.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default().warm_up_time(Duration::from_millis(500)).measurement_time(Duration::from_secs(2));
    targets = conclusion, best_action, learning_step, step_cost, tuning_and_merging, whole_run, reference_examples, gym_learners, injection
}
criterion_main!(benches);

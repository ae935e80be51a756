//! FRIQ and HFRIQ learning on the Gymnasium environments with their `friq` presets.

use hfriq::knowledge::inject;
use hfriq::learn::{Checkpoint, FriqLearner, RunBuilder};
use hfriq::registry::{self, preset};
use hfriq::rules::{ExpertSchema, load_expert_rules};
use hfriq::run::Trainer;
use std::path::Path;

fn train(name: &str, expert: Option<&str>, optimize: bool, seed: u64) -> (hfriq::run::RunSummary, Vec<f64>) {
    let mut environment = registry::make(name).unwrap();
    let spec = environment.spec().clone();
    let mut params = preset("friq", &spec).unwrap();
    if optimize {
        params.optimize();
    }
    let mut run = RunBuilder::new(params, &spec).seed(seed);
    if let Some(file) = expert {
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("experts/gym").join(file);
        let dimensions = run.params().rules.dimensions.clone();
        let schema = ExpertSchema { dimensions: &dimensions, actions: &spec.actions };
        run = run.experts(load_expert_rules(&path, schema).unwrap(), registry::expert_q(&spec));
    }
    let mut trainer = run.build().unwrap();
    let mut rewards = Vec::new();
    while !trainer.is_done() {
        rewards.push(trainer.run_episode(environment.as_mut()).unwrap().reward);
    }
    (trainer.summary(), rewards)
}

fn mean_of_first(rewards: &[f64], n: usize) -> f64 {
    rewards[..n].iter().sum::<f64>() / n as f64
}

fn mean_of_last(rewards: &[f64], n: usize) -> f64 {
    rewards[rewards.len() - n..].iter().sum::<f64>() / n as f64
}

#[test]
fn cart_pole_learns_to_balance() {
    // Seed 1: 8 of seeds 0-9 converge within 1 000 episodes (`hfriq train --env gym-cart-pole
    // --seed S`); 0 and 7 do not.
    let (summary, rewards) = train("gym-cart-pole", None, false, 1);
    assert!(summary.converged, "{summary:?}");
    assert!(summary.episodes < 1000);
    assert!(mean_of_last(&rewards, 20) > 475.0, "the stop test is Gymnasium's solved threshold");
    assert!(mean_of_first(&rewards, 20) < 100.0, "it starts out falling: {:?}", &rewards[..20]);
}

#[test]
fn mountain_car_v0_learns_to_reach_the_goal_in_time() {
    let (summary, rewards) = train("gym-mountain-car", None, false, 0);
    assert!(summary.converged, "{summary:?}");
    assert!(mean_of_last(&rewards, 20) > -150.0);
    assert_eq!(rewards[0], -200.0, "the first episode is truncated at 200 steps");
}

#[test]
fn pendulum_learns_to_swing_up() {
    let (summary, rewards) = train("gym-pendulum", None, false, 0);
    assert!(summary.converged, "{summary:?}");
    assert!(mean_of_last(&rewards, 20) > -250.0);
    assert!(mean_of_first(&rewards, 20) < -700.0, "it starts out far worse");
}

#[test]
fn hfriq_runs_with_experts_and_optimisation_on_every_gym_environment() {
    for (name, file) in [
        ("gym-cart-pole", "cart-pole.rules"),
        ("gym-mountain-car", "mountain-car.rules"),
        ("gym-acrobot", "acrobot.rules"),
        ("gym-pendulum", "pendulum.rules"),
    ] {
        let mut environment = registry::make(name).unwrap();
        let spec = environment.spec().clone();
        let mut params = preset("friq", &spec).unwrap();
        params.optimize();
        params.episode.max_episodes = 3;
        let config = params.check_for(&spec).unwrap();
        let mut base = config.corner_rule_base();
        let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("experts/gym").join(file);
        let schema = ExpertSchema { dimensions: &config.params().rules.dimensions, actions: &spec.actions };
        let ids =
            inject(&mut base, &load_expert_rules(&path, schema).unwrap(), hfriq::registry::expert_q(&spec)).unwrap();
        assert!(!ids.is_empty(), "{name}");
        let mut trainer = Trainer::new(FriqLearner::new(config, base).unwrap(), 1);
        for _ in 0..3 {
            let record = trainer.run_episode(environment.as_mut()).unwrap();
            assert!(record.reward.is_finite() && record.steps > 0, "{name}: {record:?}");
        }
        let base = trainer.learner().rule_base();
        assert!(ids.iter().all(|id| base.index_of(*id).is_some() || !base.merges().is_empty()), "{name}");
    }
}

#[test]
fn the_same_seed_gives_the_same_run_and_another_seed_another() {
    let (a, ra) = train("gym-mountain-car", None, false, 7);
    let (b, rb) = train("gym-mountain-car", None, false, 7);
    assert_eq!((a.episodes, a.rules, &ra), (b.episodes, b.rules, &rb));
    let (_, rc) = train("gym-mountain-car", None, false, 8);
    assert_ne!(ra, rc, "the reset states differ");
}

/// A checkpoint keeps the windowed stop test's rewards and the environment's own random
/// stream: a run resumed from one in a new environment (as a new process would) ends as the
/// whole run does.
#[test]
fn a_resumed_gym_run_ends_as_the_whole_run() {
    let spec = registry::make("gym-cart-pole").unwrap().spec().clone();
    let run = RunBuilder::new(preset("friq", &spec).unwrap(), &spec).seed(3);
    let whole = {
        let mut environment = registry::make("gym-cart-pole").unwrap();
        let mut trainer = run.build().unwrap();
        trainer.run(environment.as_mut(), &mut []).unwrap()
    };
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("checkpoint.json");
    {
        let mut environment = registry::make("gym-cart-pole").unwrap();
        let mut first = run.build().unwrap();
        let mut episodes = Vec::new();
        for _ in 0..150 {
            episodes.push(first.run_episode(environment.as_mut()).unwrap());
        }
        Checkpoint::of(&first, environment.as_ref(), &episodes).save(&path).unwrap();
    }
    let checkpoint = Checkpoint::read(&path).unwrap();
    assert_eq!(checkpoint.trainer.recent_rewards.len(), 20);
    let mut environment = registry::make(&checkpoint.env).unwrap();
    environment.set_random_state(checkpoint.env_random.clone().expect("a gym environment keeps its stream"));
    let mut resumed = checkpoint.trainer(&path, spec.observation.len(), &spec.actions).unwrap();
    let rest = resumed.run(environment.as_mut(), &mut []).unwrap();
    assert_eq!((rest.episodes, rest.rules, rest.converged), (whole.episodes, whole.rules, whole.converged));
    assert_eq!(rest.total_steps, whole.total_steps);
}

/// gym-acrobot's expert preset advises too: the shipped controller (192 rules) passes the stop
/// test in a tenth of the learner's steps; reversed, its advice fades, the run converges
/// within 1.5 times the learner's steps and the report flags most of its rules, where it
/// finds hardly any of the shipped ones wrong.
#[test]
fn advising_expert_rules_on_gym_acrobot_pay_and_reversed_ones_fade_and_are_flagged() {
    use hfriq::knowledge::{ExpertPlacement, Fate};
    let [(alone, _), (with, rows), (against, flagged)] = shipped_and_reversed("gym-acrobot", ExpertPlacement::Advised);
    assert!(alone.converged && with.converged && against.converged, "{alone:?} {with:?} {against:?}");
    // Seed 31: 22 978 steps alone, 1 604 with the shipped base, 22 327 reversed.
    assert!(with.total_steps * 4 < alone.total_steps, "{} against {}", with.total_steps, alone.total_steps);
    assert!(against.total_steps * 2 < alone.total_steps * 3, "{} against {}", against.total_steps, alone.total_steps);
    assert_eq!((rows.len(), flagged.len()), (192, 192));
    // After 20 advised episodes the values of the torques the advice never took in an
    // expert's cell lead only by what reached them from elsewhere: no evidence either way.
    let corrected = rows.iter().filter(|r| matches!(r.fate, Fate::Corrected { .. })).count();
    assert!(corrected * 10 < rows.len(), "{corrected} of the shipped rules corrected: {rows:?}");
    // Seed 31: 113 of the 192 reversed rules corrected. The learned policy of 384 rules is
    // not the controller's law everywhere, so a reversed rule can agree with it.
    let kept = flagged.iter().filter(|r| !matches!(r.fate, Fate::Corrected { .. })).count();
    assert!(kept * 2 < flagged.len(), "most are flagged, but {kept} were kept: {flagged:?}");
}

/// An advising run's faded bonus is part of its rule base, so a run resumed from a
/// checkpoint fades as the whole run does and ends as it does.
#[test]
fn a_resumed_advising_run_fades_and_ends_as_the_whole_run() {
    let spec = registry::make("gym-cart-pole").unwrap().spec().clone();
    let params = preset(registry::default_preset(&spec, true), &spec).unwrap();
    let mut run = RunBuilder::new(params, &spec).seed(31);
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("experts/gym/reversed/cart-pole.rules");
    let dimensions = run.params().rules.dimensions.clone();
    let schema = ExpertSchema { dimensions: &dimensions, actions: &spec.actions };
    run = run.experts(load_expert_rules(&path, schema).unwrap(), registry::expert_q(&spec));
    let mut environment = registry::make("gym-cart-pole").unwrap();
    let mut trainer = run.build().unwrap();
    let whole = trainer.run(environment.as_mut(), &mut []).unwrap();
    let faded = trainer.learner().rule_base().advice().unwrap().bonus;
    assert!(whole.converged && faded < 1.0, "the reversed advice faded to {faded}: {whole:?}");
    let dir = tempfile::tempdir().unwrap();
    let checkpoint = dir.path().join("checkpoint.json");
    {
        let mut environment = registry::make("gym-cart-pole").unwrap();
        let mut first = run.build().unwrap();
        let episodes: Vec<_> = (0..5).map(|_| first.run_episode(environment.as_mut()).unwrap()).collect();
        let bonus = first.learner().rule_base().advice().unwrap().bonus;
        assert!(bonus < 50.0 && bonus > faded, "{bonus}");
        Checkpoint::of(&first, environment.as_ref(), &episodes).save(&checkpoint).unwrap();
    }
    let saved = Checkpoint::read(&checkpoint).unwrap();
    let mut environment = registry::make(&saved.env).unwrap();
    environment.set_random_state(saved.env_random.clone().unwrap());
    let mut resumed = saved.trainer(&checkpoint, spec.observation.len(), &spec.actions).unwrap();
    let rest = resumed.run(environment.as_mut(), &mut []).unwrap();
    assert_eq!((rest.episodes, rest.total_steps, rest.converged), (whole.episodes, whole.total_steps, whole.converged));
    assert_eq!(resumed.learner().rule_base().advice().unwrap().bonus, faded);
    let counts = |base: &hfriq::rules::RuleBase| base.taught().iter().map(|t| t.tried.clone()).collect::<Vec<_>>();
    let whole_counts = counts(trainer.learner().rule_base());
    assert!(whole_counts.iter().any(|t| !t.is_empty()), "the experts counted the actions taken in their cells");
    assert_eq!(counts(resumed.learner().rule_base()), whole_counts, "and the checkpoint kept the counts");
}

/// Runs `env`'s expert preset on seed 31 alone, with its shipped expert base and with that
/// base reversed: the summaries, and the validation report of the shipped and reversed runs.
fn shipped_and_reversed(
    env: &str,
    placement: hfriq::knowledge::ExpertPlacement,
) -> [(hfriq::run::RunSummary, Vec<hfriq::knowledge::ExpertFate>); 3] {
    use hfriq::knowledge::validation_report;
    use hfriq::registry::default_preset;
    let run = |experts: Option<&str>| {
        let mut environment = registry::make(env).unwrap();
        let spec = environment.spec().clone();
        let params = preset(default_preset(&spec, experts.is_some()), &spec).unwrap();
        assert_eq!(params.injection.placement, placement);
        let mut run = RunBuilder::new(params, &spec).seed(31);
        if let Some(text) = experts {
            let dimensions = run.params().rules.dimensions.clone();
            let schema = ExpertSchema { dimensions: &dimensions, actions: &spec.actions };
            run = run.experts(
                hfriq::rules::parse_expert_rules(text, Path::new("e.rules"), schema).unwrap(),
                registry::expert_q(&spec),
            );
        }
        let mut trainer = run.build().unwrap();
        let rules_before = trainer.learner().rule_base().len();
        while !trainer.is_done() {
            trainer.run_episode(environment.as_mut()).unwrap();
        }
        let base = trainer.learner().rule_base();
        assert_eq!(base.len(), rules_before, "taught and advising rules add none");
        let rows = validation_report(base, trainer.learner().config().five(), &spec.actions).unwrap();
        (trainer.summary(), rows)
    };
    let file = format!("experts/gym/{}.rules", env.trim_start_matches("gym-"));
    let shipped = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(file)).unwrap();
    let reversed =
        shipped.replace("is LEFT\n", "is X\n").replace("is RIGHT\n", "is LEFT\n").replace("is X\n", "is RIGHT\n");
    assert_ne!(reversed, shipped);
    [run(None), run(Some(&shipped)), run(Some(&reversed))]
}

/// gym-mountain-car's expert preset teaches its expert rules to the grid (`friq-dense`,
/// `injection.placement = "taught"`): the shipped base cuts the steps to the stop test, the
/// same rules reversed still converge, and the validation report flags them.
#[test]
fn taught_expert_rules_pay_on_gym_mountain_car_and_reversed_ones_are_flagged() {
    use hfriq::knowledge::{ExpertPlacement, Fate};
    let [(alone, _), (with, rows), (against, flagged)] =
        shipped_and_reversed("gym-mountain-car", ExpertPlacement::Taught);
    assert!(alone.converged && with.converged && against.converged, "{alone:?} {with:?} {against:?}");
    // Seed 31: 5 970, 2 463 and 7 131 steps.
    assert!(with.total_steps * 2 < alone.total_steps, "{} against {}", with.total_steps, alone.total_steps);
    // Seed 31: 3 of the 4 confirmed; at the fourth (the valley, moving left: push left) the
    // values barely prefer its push over coasting.
    let confirmed = rows.iter().filter(|r| r.fate == Fate::Confirmed).count();
    let corrected = rows.iter().filter(|r| matches!(r.fate, Fate::Corrected { .. })).count();
    assert!(rows.len() == 4 && confirmed >= 3 && corrected == 0, "{rows:?}");
    let kept = flagged.iter().filter(|r| !matches!(r.fate, Fate::Corrected { .. })).count();
    assert!(kept * 3 <= flagged.len(), "at most a third of the reversed rules kept: {flagged:?}");
}

/// gym-cart-pole's expert preset lets its expert rules advise (`injection.placement =
/// "advised"`, docs/design.md §5.8): the shipped controller (222 rules) balances from the
/// first episode and passes the stop test in the least steps a run can take, under half the
/// learner's; reversed, its advice fades after the failed episodes, the run converges within
/// 1.5 times the learner's steps, and the report corrects many times more of its rules.
#[test]
fn advising_expert_rules_pay_on_gym_cart_pole_and_reversed_ones_fade_and_are_flagged() {
    use hfriq::knowledge::{ExpertPlacement, Fate};
    let [(alone, _), (with, rows), (against, flagged)] =
        shipped_and_reversed("gym-cart-pole", ExpertPlacement::Advised);
    assert!(alone.converged && with.converged && against.converged, "{alone:?} {with:?} {against:?}");
    // Seed 31: 22 781 steps alone, 10 000 with the shipped base (20 episodes), 21 694 reversed.
    assert!(with.total_steps * 2 < alone.total_steps, "{} against {}", with.total_steps, alone.total_steps);
    assert_eq!((with.episodes, with.total_steps), (20, 10_000), "{with:?}");
    assert!(against.total_steps * 2 < alone.total_steps * 3, "{} against {}", against.total_steps, alone.total_steps);
    assert_eq!((rows.len(), flagged.len()), (222, 222));
    // Seed 31: 16 of the shipped rules corrected, 84 of the reversed. Most lattice states are
    // ones a balancing pole never visits, where either push will do.
    let corrected = |rows: &[hfriq::knowledge::ExpertFate]| {
        rows.iter().filter(|r| matches!(r.fate, Fate::Corrected { .. })).count()
    };
    let (right, wrong) = (corrected(&rows), corrected(&flagged));
    assert!(right * 10 < rows.len(), "{right} of the shipped rules corrected");
    assert!(wrong > right * 4 && wrong * 4 > flagged.len(), "{wrong} of the reversed rules corrected, {right} shipped");
}

/// gym-pendulum's expert preset lets its expert rules advise with a bonus of about the range
/// of its values: the shipped base (energy pumping and balancing) passes the stop
/// test in under half the steps of the learner alone; reversed, its advice fades, the run
/// converges, and the report keeps at most a third of the rules. Most of the shipped rules
/// are not found wrong: where the values prefer another torque that was never tried, the
/// report says unverified.
#[test]
fn advising_expert_rules_pay_on_gym_pendulum_and_reversed_ones_fade_and_are_flagged() {
    use hfriq::knowledge::{ExpertPlacement, Fate};
    let [(alone, _), (with, rows), (against, flagged)] = shipped_and_reversed("gym-pendulum", ExpertPlacement::Advised);
    assert!(alone.converged && with.converged && against.converged, "{alone:?} {with:?} {against:?}");
    // Seed 31: 24 000 steps alone, 4 000 with the shipped base (20 episodes), 9 000 reversed.
    assert!(with.total_steps * 2 < alone.total_steps, "{} against {}", with.total_steps, alone.total_steps);
    assert!(against.total_steps * 2 < alone.total_steps * 3, "{} against {}", against.total_steps, alone.total_steps);
    let corrected = |rows: &[hfriq::knowledge::ExpertFate]| {
        rows.iter().filter(|r| matches!(r.fate, Fate::Corrected { .. })).count()
    };
    assert!(rows.len() == 84 && corrected(&rows) * 2 <= rows.len(), "{rows:?}");
    assert!(rows.iter().any(|r| matches!(r.fate, Fate::Unverified { untried: Some(_), .. })), "{rows:?}");
    assert!((flagged.len() - corrected(&flagged)) * 3 <= flagged.len(), "at most a third kept: {flagged:?}");
}

/// An environment hfriq does not ship (here CartPole-v1 under another name, with the bounds
/// a Python user gives) learns with the generic `friq-dense` by default. Its rules start at
/// 0 and rise with the first reward of +1 to 1 · min(500, 1 / (1 − 0.995)) = 200
/// (`rules.optimistic_start`); a checkpoint keeps the largest reward, so a resumed run ends
/// as the whole run does.
#[test]
fn an_unknown_environment_starts_optimistic_from_its_rewards_and_resumes_as_a_whole_run() {
    let mut spec = registry::make("gym-cart-pole").unwrap().spec().clone();
    spec.name = "my-cart-pole".into();
    for (o, bound) in spec.observation.iter_mut().zip([4.8, 3.0, 0.42, 3.5]) {
        (o.lo, o.hi) = (-bound, bound);
    }
    assert_eq!(registry::default_preset(&spec, false), "friq-dense");
    let mut params = preset("friq-dense", &spec).unwrap();
    assert!(params.rules.optimistic_start && params.rules.initial_q == 0.0);
    params.episode.max_episodes = 40;
    let run = RunBuilder::new(params, &spec).seed(5);

    let mut environment = registry::make("gym-cart-pole").unwrap();
    let mut trainer = run.build().unwrap();
    trainer.run_episode(environment.as_mut()).unwrap();
    let q = trainer.learner().rule_base().consequents();
    let risen = q.iter().filter(|&&v| v > 150.0).count();
    assert!(risen * 10 >= q.len() * 9, "{risen} of {} rules near 200 after one episode", q.len());
    assert_eq!(trainer.learner().largest_reward(), Some(1.0));
    // An expert rule rises with the rest and keeps its margin: injected at 10 over the
    // start value 0, it is injected at about 210 over about 200.
    let experts = hfriq::rules::ExpertBase {
        rules: vec![hfriq::rules::ExpertRule { state: vec![0.0, 0.0, 0.05, 0.5], action: 1.0, line: 1 }],
        allow_conflicts: false,
    };
    let mut with_expert =
        RunBuilder::new(preset("friq-dense", &spec).unwrap(), &spec).seed(5).experts(experts, 10.0).build().unwrap();
    with_expert.run_episode(registry::make("gym-cart-pole").unwrap().as_mut()).unwrap();
    let base = with_expert.learner().rule_base();
    let expert = (0..base.len()).find(|&i| base.kind(i) == hfriq::rules::RuleKind::Expert).unwrap();
    assert_eq!(base.injected_q(expert), Some(10.0 + 1.0 / (1.0 - 0.995)), "10 over 1 / (1 − γ), about 200");

    let whole = {
        let mut environment = registry::make("gym-cart-pole").unwrap();
        run.build().unwrap().run(environment.as_mut(), &mut []).unwrap()
    };
    // The trainer's state through its JSON, as a checkpoint keeps it.
    let (state, base, env_random) = {
        let mut environment = registry::make("gym-cart-pole").unwrap();
        let mut first = run.build().unwrap();
        for _ in 0..15 {
            first.run_episode(environment.as_mut()).unwrap();
        }
        let json = serde_json::to_string(&first.state()).unwrap();
        (json, first.learner().rule_base().clone(), environment.random_state().unwrap())
    };
    let state: hfriq::learn::TrainerState = serde_json::from_str(&state).unwrap();
    assert_eq!(state.largest_reward, Some(1.0));
    let learner = FriqLearner::new(run.config().unwrap(), base).unwrap();
    let mut resumed = Trainer::resume(learner, state);
    let mut environment = registry::make("gym-cart-pole").unwrap();
    environment.set_random_state(env_random);
    let rest = resumed.run(environment.as_mut(), &mut []).unwrap();
    assert_eq!((rest.episodes, rest.total_steps, rest.rules), (whole.episodes, whole.total_steps, whole.rules));
    assert_eq!(resumed.learner().rule_base().consequents(), {
        let mut environment = registry::make("gym-cart-pole").unwrap();
        let mut again = run.build().unwrap();
        again.run(environment.as_mut(), &mut []).unwrap();
        again.into_learner().rule_base().consequents().to_vec()
    });
}

/// A one-step task that pays 1 and ends: with `rules.optimistic_start`, the first reward
/// raises every rule to 1 · min(10, 1 / (1 − 0.995)) = 10 before the pair learns, and the
/// terminal state is still worth 0, so the update pulls the action taken from 10 towards 1.
#[test]
fn the_optimistic_start_leaves_a_terminal_state_worth_nothing() {
    use hfriq::env::{ActionSpace, EnvSpec, Environment, ObservationDim, StepOutcome, Terminal};
    struct PaysOnce(EnvSpec);
    impl Environment for PaysOnce {
        fn spec(&self) -> &EnvSpec {
            &self.0
        }
        fn reset(&mut self, _seed: Option<u64>, observation: &mut [f64]) {
            observation[0] = 0.5;
        }
        fn step(&mut self, _action: usize, observation: &mut [f64]) -> StepOutcome {
            observation[0] = 0.5;
            StepOutcome { reward: 1.0, terminated: true, truncated: false }
        }
    }
    let spec = EnvSpec {
        name: "pays-once".into(),
        observation: vec![ObservationDim::new("x", 0.0, 1.0)],
        action_name: "a".into(),
        actions: vec![0.0, 1.0],
        action_space: ActionSpace::Discrete,
        terminal: Terminal::Goal,
        time_limit: Some(10),
        reward_scale: 10.0,
    };
    let mut env = PaysOnce(spec.clone());
    let mut trainer = RunBuilder::new(preset("friq-dense", &spec).unwrap(), &spec).seed(1).build().unwrap();
    trainer.run_episode(&mut env).unwrap();
    let q = trainer.action_values(&spec, &[0.5]).unwrap();
    let (low, high) = (q[0].min(q[1]), q[0].max(q[1]));
    assert!((9.99..=10.0).contains(&high), "the action not taken keeps the raised 10: {q:?}");
    assert!(low < 9.0, "the action taken learned 1 + 0 (a terminal state) − 10 < 0: {q:?}");
}

/// A learner of `env`'s expert preset advised by `experts/gym/<file>`, before any episode.
fn advising_learner(env: &str, file: &str) -> (hfriq::env::EnvSpec, FriqLearner) {
    let spec = registry::make(env).unwrap().spec().clone();
    let params = preset(registry::default_preset(&spec, true), &spec).unwrap();
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("experts/gym").join(file);
    let dimensions = params.rules.dimensions.clone();
    let schema = ExpertSchema { dimensions: &dimensions, actions: &spec.actions };
    let experts = load_expert_rules(&path, schema).unwrap();
    let run = RunBuilder::new(params, &spec).experts(experts, registry::expert_q(&spec));
    (spec, run.learner().unwrap())
}

/// On gym-pendulum, which has no goal, advice whose episode falls short of the stop test's
/// reward fades by `decay` (0.5) when the pendulum hangs at the end, and only by
/// `decay_at_goal` (0.98) when it ends balanced: the episode succeeded, only slowly.
#[test]
fn pendulum_advice_fades_slowly_after_an_episode_that_ends_balanced() {
    let (spec, mut learner) = advising_learner("gym-pendulum", "pendulum.rules");
    let bonus = |l: &FriqLearner| l.rule_base().advice().unwrap().bonus;
    assert_eq!(bonus(&learner), 300.0);
    let outcome = |reward: f64, succeeded: bool| hfriq::run::EpisodeOutcome {
        steps: 200,
        reward,
        terminated: false,
        truncated: true,
        reached_goal: false,
        succeeded,
    };
    learner.end_episode(&spec.actions, &outcome(-400.0, true)).unwrap();
    assert!((bonus(&learner) - 300.0 * 0.98).abs() < 1e-9, "{}", bonus(&learner));
    learner.end_episode(&spec.actions, &outcome(-1200.0, false)).unwrap();
    assert!((bonus(&learner) - 300.0 * 0.98 * 0.5).abs() < 1e-9, "{}", bonus(&learner));
    learner.end_episode(&spec.actions, &outcome(-150.0, false)).unwrap();
    assert!((bonus(&learner) - 300.0 * 0.98 * 0.5).abs() < 1e-9, "an episode above the floor keeps the bonus");
}

/// gym-cart-pole's advice does not fade in a run's first four episodes (`grace_episodes`):
/// sparse advice that is right fails a few episodes while the values learn around it.
#[test]
fn cart_pole_advice_fades_only_after_its_grace_episodes() {
    let (spec, mut learner) = advising_learner("gym-cart-pole", "second/cart-pole.rules");
    assert_eq!(learner.config().params().injection.advice.unwrap().grace_episodes, 4);
    let failed = hfriq::run::EpisodeOutcome {
        steps: 40,
        reward: 40.0,
        terminated: true,
        truncated: false,
        reached_goal: false,
        succeeded: false,
    };
    let mut bonuses = Vec::new();
    for episode in 1..=6 {
        learner.begin_episode(episode);
        learner.end_episode(&spec.actions, &failed).unwrap();
        bonuses.push(learner.rule_base().advice().unwrap().bonus);
    }
    assert_eq!(bonuses, [50.0, 50.0, 50.0, 50.0, 25.0, 12.5]);
}

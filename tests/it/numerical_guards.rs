//! A value that turns NaN or infinite stops learning with an error that says where.

use hfriq::env::{Environment, MountainCar};
use hfriq::learn::FriqLearner;
use hfriq::registry::preset;
use hfriq::run::LearnError;

#[test]
fn an_infinite_td_update_names_episode_step_and_values() {
    let env = MountainCar::new();
    let config = preset("paper", env.spec()).unwrap().check_for(env.spec()).unwrap();
    let base = config.corner_rule_base();
    let mut learner = FriqLearner::new(config, base).unwrap();
    learner.begin_episode(3);
    learner.update(&[-0.5, 0.0], 1.0, -10.0, 0.0).unwrap();
    let before = learner.rule_base().consequents().to_vec();
    let err = learner.update(&[-0.5, 0.0], 1.0, f64::MAX, f64::MAX).unwrap_err();
    match &err {
        LearnError::NotFinite { episode: 3, step: 2, what } => assert!(what.contains("dQ = inf"), "{what}"),
        other => panic!("{other:?}"),
    }
    assert!(err.to_string().contains("episode 3, step 2"), "{err}");
    assert_eq!(learner.rule_base().consequents(), &before[..], "nothing was written");
}

#[test]
fn a_bounded_td_error_bounds_the_step_a_fall_takes() {
    let env = hfriq::registry::make("gym-cart-pole").unwrap();
    let spec = env.spec().clone();
    let params = preset("friq-dense", &spec).unwrap();
    assert_eq!((params.update.alpha, params.update.max_td_error), (0.8, Some(50.0)), "the preset's bound");
    let state = [0.1, 0.2, 0.05, -0.3];
    let fall = |bound: Option<f64>| {
        let mut params = params.clone();
        params.update.max_td_error = bound;
        let config = params.check_for(&spec).unwrap();
        let base = config.corner_rule_base();
        let mut learner = FriqLearner::new(config, base).unwrap();
        learner.begin_episode(1);
        let before = learner.q_function_mut().value(&[0.1, 0.2, 0.05, -0.3, 1.0]).unwrap();
        // A terminal step from the start value 150: the TD error is 0 - 150.
        let report = learner.update(&state, 1.0, 0.0, 0.0).unwrap();
        let after = learner.q_function_mut().value(&[0.1, 0.2, 0.05, -0.3, 1.0]).unwrap();
        (before, report.dq, after)
    };
    let (start, unbounded, _) = fall(None);
    assert!((start - 150.0).abs() < 1e-9 && (unbounded + 0.8 * start).abs() < 1e-9, "{start} {unbounded}");
    let (_, bounded, after) = fall(Some(50.0));
    assert_eq!(bounded, -40.0, "alpha times the bound");
    assert!(after < start && after >= start - 40.0, "{after}");
}

/// Gymnasium's Mountain car, whose reward turns `reward` at step `at`.
struct RewardAt<E> {
    env: E,
    at: usize,
    reward: f64,
    steps: usize,
}

impl<E: Environment> Environment for RewardAt<E> {
    fn spec(&self) -> &hfriq::env::EnvSpec {
        self.env.spec()
    }
    fn reset(&mut self, seed: Option<u64>, observation: &mut [f64]) {
        self.steps = 0;
        self.env.reset(seed, observation);
    }
    fn step(&mut self, action: usize, observation: &mut [f64]) -> hfriq::env::StepOutcome {
        self.steps += 1;
        let mut outcome = self.env.step(action, observation);
        if self.steps == self.at {
            outcome.reward = self.reward;
        }
        outcome
    }
}

#[test]
fn a_reward_that_is_not_finite_or_would_overflow_leaves_every_value_finite() {
    use hfriq::env::gym::GymMountainCar;
    // The generic dense preset starts optimistically: the largest reward raises every value.
    let spec = GymMountainCar::new().spec().clone();
    let params = hfriq::registry::generic_dense(&spec).unwrap();
    assert!(params.rules.optimistic_start);
    for reward in [f64::INFINITY, f64::NAN, 1e308] {
        let mut env = RewardAt { env: GymMountainCar::new(), at: 3, reward, steps: 0 };
        let mut trainer = hfriq::learn::RunBuilder::new(params.clone(), &spec).seed(1).build().unwrap();
        // A huge finite reward may be learned from, or stop the run where a value would
        // overflow; one that is not finite stops it, named.
        match trainer.run_episode(&mut env) {
            Err(err) => {
                assert!(matches!(err, LearnError::NotFinite { episode: 1, .. }), "{reward}: {err}");
                assert!(reward.is_finite() || err.to_string().contains("the environment's reward"), "{err}");
            }
            Ok(record) => assert!(reward.is_finite() && record.reward == reward, "{reward}: {record:?}"),
        }
        let base = trainer.learner().rule_base();
        assert!(base.consequents().iter().all(|q| q.is_finite()), "{reward}: {:?}", base.consequents());
    }
}

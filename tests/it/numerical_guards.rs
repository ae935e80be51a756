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

//! Offline reduction on environments whose success is not a goal: cart-pole succeeds by
//! keeping the pole up to the end, and the tolerance follows each environment's reward scale.

use hfriq::learn::{QFunction, RunBuilder, evaluate_greedy};
use hfriq::reduce::{Acceptance, DEFAULT_TOLERANCE_SHARE, ReductionParams, Strategy, reduce};
use hfriq::registry;
use hfriq::registry::preset;

#[test]
fn a_balanced_cart_pole_base_loses_rules_and_keeps_the_pole_up() {
    let mut environment = registry::make("gym-cart-pole").unwrap();
    let spec = environment.spec().clone();
    let run = RunBuilder::new(preset("friq", &spec).unwrap(), &spec).seed(1);
    let config = run.config().unwrap();
    let mut trainer = run.build().unwrap();
    let summary = trainer.run(environment.as_mut(), &mut []).unwrap();
    assert!(summary.converged, "{summary:?}");
    let learned = trainer.into_learner().rule_base().clone();
    let before = evaluate_greedy(
        environment.as_mut(),
        &config,
        &mut QFunction::new(learned.clone(), config.five().clone()).unwrap(),
        0,
    )
    .unwrap();
    assert!(before.succeeded && !before.terminated, "{before:?}");
    let params = ReductionParams {
        strategy: Strategy::SmallestQ,
        tolerance: DEFAULT_TOLERANCE_SHARE * spec.reward_scale,
        acceptance: Acceptance::NoWorseThan,
        remove_corners: false,
    };
    let (reduced, report) = reduce(&learned, &config, environment.as_mut(), params, &mut |_| {}).unwrap();
    assert!(reduced.len() < learned.len(), "{report:?}");
    let after =
        evaluate_greedy(environment.as_mut(), &config, &mut QFunction::new(reduced, config.five().clone()).unwrap(), 0)
            .unwrap();
    assert!(after.succeeded, "the pole fell: {after:?}");
    assert!(after.reward >= before.reward - params.tolerance, "{after:?} vs {before:?}");
}

#[test]
fn the_default_tolerance_follows_the_environment() {
    let tolerance = |name: &str| DEFAULT_TOLERANCE_SHARE * registry::make(name).unwrap().spec().reward_scale;
    assert_eq!(tolerance("mountain-car"), 1500.0, "the reference's tolerance");
    assert_eq!(tolerance("gym-acrobot"), 75.0);
    assert_eq!(tolerance("gym-cart-pole"), 75.0);
}

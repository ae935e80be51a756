//! Gymnasium 1.4.0 trajectories (`scripts/gym_fixtures.sh` wrote them) replayed bit for bit:
//! reset states for the fixture seeds, then every observation, reward and flag of every step.

use hfriq::env::ActionSpace;
use hfriq::registry;
use serde::Deserialize;

#[derive(Deserialize)]
struct Fixture {
    environment: String,
    gymnasium: String,
    episodes: Vec<Episode>,
}

#[derive(Deserialize)]
struct Episode {
    seed: Option<u64>,
    reset_observation: Vec<f64>,
    actions: Vec<f64>,
    steps: Vec<Step>,
}

#[derive(Deserialize)]
struct Step {
    observation: Vec<f64>,
    reward: f64,
    terminated: bool,
    truncated: bool,
}

fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

fn replay(name: &str) -> usize {
    let path = format!("{}/tests/fixtures/gym/{name}.json", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap();
    let fixture: Fixture = serde_json::from_str(&text).unwrap();
    assert_eq!((fixture.environment.as_str(), fixture.gymnasium.as_str()), (name, "1.4.0"));
    let mut environment = registry::make(name).unwrap();
    let n = environment.spec().observation.len();
    let continuous = matches!(environment.spec().action_space, ActionSpace::Continuous { .. });
    let mut obs = vec![0.0; n];
    let mut steps = 0;
    for (e, episode) in fixture.episodes.iter().enumerate() {
        environment.reset(episode.seed, &mut obs);
        assert!(
            same_bits(&obs, &episode.reset_observation),
            "{name} episode {e} (seed {:?}): reset gave {obs:?}, Gymnasium {:?}",
            episode.seed,
            episode.reset_observation
        );
        for (t, (&action, expected)) in episode.actions.iter().zip(&episode.steps).enumerate() {
            let out = if continuous {
                environment.step_continuous(action, &mut obs).unwrap()
            } else {
                environment.step(action as usize, &mut obs)
            };
            let what = format!("{name} episode {e} step {} action {action}", t + 1);
            assert!(same_bits(&obs, &expected.observation), "{what}: {obs:?} vs Gymnasium {:?}", expected.observation);
            assert_eq!(
                out.reward.to_bits(),
                expected.reward.to_bits(),
                "{what}: reward {} vs {}",
                out.reward,
                expected.reward
            );
            assert_eq!((out.terminated, out.truncated), (expected.terminated, expected.truncated), "{what}: flags");
            steps += 1;
        }
    }
    steps
}

#[test]
fn mountain_car_v0_matches_gymnasium() {
    assert_eq!(replay("gym-mountain-car"), 766);
}

#[test]
fn cart_pole_v1_matches_gymnasium() {
    assert_eq!(replay("gym-cart-pole"), 1059);
}

#[test]
fn acrobot_v1_matches_gymnasium() {
    assert_eq!(replay("gym-acrobot"), 770);
}

#[test]
fn pendulum_v1_matches_gymnasium() {
    assert_eq!(replay("gym-pendulum"), 800);
}

//! `hfriq env list` and `hfriq env rollout` against the Gymnasium fixtures, and their errors.

use crate::common::hfriq;

fn fixture(name: &str) -> serde_json::Value {
    let path = format!("{}/tests/fixtures/gym/{name}.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

#[test]
fn list_names_every_environment() {
    let o = hfriq(&["env", "list"]);
    assert!(o.status.success());
    let out = String::from_utf8(o.stdout).unwrap();
    for name in hfriq::registry::ENVIRONMENTS {
        assert!(out.contains(name), "{name} missing from:\n{out}");
    }
    assert!(out.contains("CartPole-v1") && out.contains("time limit 500"), "{out}");
}

/// The rollout of a fixture's seeded episode prints Gymnasium's steps, byte for byte as JSON.
#[test]
fn rollout_prints_gymnasium_trajectories() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["gym-cart-pole", "gym-pendulum", "gym-acrobot", "gym-mountain-car"] {
        let data = fixture(name);
        let episode = &data["episodes"][1];
        let actions: Vec<String> = episode["actions"].as_array().unwrap().iter().map(|a| a.to_string()).collect();
        let file = dir.path().join(format!("{name}.txt"));
        std::fs::write(&file, actions.join("\n")).unwrap();
        let seed = episode["seed"].to_string();
        let o = hfriq(&[
            "env",
            "rollout",
            "--env",
            name,
            "--seed",
            &seed,
            "--actions",
            file.to_str().unwrap(),
            "--print-reset",
        ]);
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let lines: Vec<serde_json::Value> =
            String::from_utf8(o.stdout).unwrap().lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(lines[0]["observation"], episode["reset_observation"], "{name} reset");
        let steps = episode["steps"].as_array().unwrap();
        assert_eq!(lines.len(), steps.len() + 1, "{name}");
        for (k, (line, step)) in lines[1..].iter().zip(steps).enumerate() {
            assert_eq!(line, step, "{name} step {}", k + 1);
        }
    }
}

#[test]
fn rollout_rejects_an_action_outside_the_set_naming_its_line() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("a.txt");
    std::fs::write(&file, "1\n0\n\n# a comment\n3\n").unwrap();
    let o = hfriq(&["env", "rollout", "--env", "gym-cart-pole", "--actions", file.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("a.txt:5") && err.contains("'3'") && err.contains("0..=1"), "{err}");
    assert!(o.stdout.is_empty(), "nothing is played from a bad file");

    std::fs::write(&file, "0.5\nNaN\n").unwrap();
    let o = hfriq(&["env", "rollout", "--env", "gym-pendulum", "--actions", file.to_str().unwrap()]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("a.txt:2") && err.contains("[-2, 2]"), "{err}");
}

#[test]
fn an_unknown_environment_lists_the_available_ones() {
    for args in [&["env", "rollout", "--env", "CartPole", "--actions", "x"][..], &["train", "--env", "CartPole"][..]] {
        let o = hfriq(args);
        let err = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{err}");
        assert!(
            err.contains("unknown environment 'CartPole'")
                && err.contains("gym-cart-pole, gym-mountain-car, gym-pendulum, gym-acrobot"),
            "{err}"
        );
    }
}

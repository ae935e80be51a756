//! An experiment stopped by SIGINT or SIGTERM keeps the runs that finished, and the same
//! command into the same folder runs only the others, to the same results as a run never
//! stopped.

use crate::common::hfriq;
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn spawn(args: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_hfriq")).args(args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap()
}

/// Wait until `runs.jsonl` in `out` holds at least `n` runs while `child` goes on; every line
/// read is a whole run.
fn wait_for_runs(child: &mut Child, out: &Path, n: usize) {
    let deadline = Instant::now() + Duration::from_secs(60);
    loop {
        assert!(child.try_wait().unwrap().is_none(), "the experiment ended before it could be interrupted");
        if let Ok(text) = std::fs::read_to_string(out.join("runs.jsonl")) {
            let whole = text.rfind('\n').map_or("", |end| &text[..=end]);
            for line in whole.lines() {
                serde_json::from_str::<serde_json::Value>(line).expect("whole lines only");
            }
            if whole.lines().count() >= n {
                return;
            }
        }
        assert!(Instant::now() < deadline, "no run finished in time");
        std::thread::sleep(Duration::from_millis(2));
    }
}

fn signal(child: &Child, name: &str) -> Instant {
    assert!(Command::new("kill").args([name, &child.id().to_string()]).status().unwrap().success());
    Instant::now()
}

/// The runs of `dir` without their wall time, the one field that differs between executions.
fn runs_without_time(dir: &Path) -> Vec<serde_json::Value> {
    let text = std::fs::read_to_string(dir.join("runs.jsonl")).unwrap();
    text.lines()
        .map(|l| {
            let mut v: serde_json::Value = serde_json::from_str(l).unwrap();
            v.as_object_mut().unwrap().remove("wall_ms");
            v
        })
        .collect()
}

#[test]
fn an_interrupted_table1_keeps_its_finished_runs_and_the_rerun_runs_the_rest() {
    let dir = tempfile::tempdir().unwrap();
    let (part, whole) = (dir.path().join("part"), dir.path().join("whole"));
    let command = |out: &Path, jobs: &str| -> Vec<String> {
        ["experiment", "table1", "--seeds", "1", "--jobs", jobs, "--out", out.to_str().unwrap()]
            .map(String::from)
            .to_vec()
    };
    let part_args = command(&part, "1");
    let part_args: Vec<&str> = part_args.iter().map(String::as_str).collect();
    let mut child = spawn(&part_args);
    wait_for_runs(&mut child, &part, 1);
    signal(&child, "-INT");
    let stopped = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&stopped.stderr);
    assert_eq!(stopped.status.code(), Some(130), "{err}");
    assert!(err.contains("interrupted") && err.contains(&format!("--out {}", part.display())), "{err}");
    let kept = runs_without_time(&part).len();
    assert!((1..10).contains(&kept), "{kept} of 10 runs kept");
    assert!(err.contains(&format!("{kept} of 10 runs finished")), "{err}");
    assert!(!part.join("table1.md").exists(), "no table of a part of the runs");

    let rerun = hfriq(&part_args);
    let out = String::from_utf8_lossy(&rerun.stdout);
    assert!(rerun.status.success(), "{}", String::from_utf8_lossy(&rerun.stderr));
    assert!(
        out.contains(&format!("{} runs in", 10 - kept)) && out.contains(&format!("({kept} more finished earlier)")),
        "{out}"
    );

    let whole_args = command(&whole, "2");
    let o = hfriq(&whole_args.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for file in ["table1.md", "table1.csv", "learning_curves.svg", "config.json"] {
        assert_eq!(std::fs::read(part.join(file)).unwrap(), std::fs::read(whole.join(file)).unwrap(), "{file}");
    }
    assert_eq!(runs_without_time(&part), runs_without_time(&whole));
}

/// SIGTERM (what Slurm sends) inside a run of a billion steps ends it within a second.
#[test]
fn sigterm_inside_a_long_run_stops_the_experiment_within_a_second() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("long.toml");
    std::fs::write(
        &spec,
        "name = \"long\"\npreset = \"paper\"\nseeds = 1\n[grid]\n\"episode.max_episodes\" = [2]\n\"episode.max_steps\" = [1000, 1000000000]\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    let mut child =
        spawn(&["experiment", "sweep", spec.to_str().unwrap(), "--jobs", "2", "--out", out.to_str().unwrap()]);
    wait_for_runs(&mut child, &out, 1);
    std::thread::sleep(Duration::from_millis(100));
    let sent = signal(&child, "-TERM");
    while child.try_wait().unwrap().is_none() {
        // The second run would take a billion steps: a stop within seconds is the signal's doing.
        assert!(sent.elapsed() < Duration::from_secs(5), "SIGTERM was not honoured within five seconds");
        std::thread::sleep(Duration::from_millis(5));
    }
    let stopped = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&stopped.stderr);
    assert_eq!(stopped.status.code(), Some(130), "{err}");
    assert!(err.contains("1 of 2 runs finished"), "{err}");
    let runs = runs_without_time(&out);
    assert_eq!(runs.len(), 1);
    assert_eq!(runs[0]["case"], "episode.max_episodes=2,episode.max_steps=1000");
}

/// `--out` onto the results of another experiment, or into a folder of other files, is
/// refused (exit 2) unless `--force`; nothing there is touched.
#[test]
fn an_experiment_does_not_overwrite_other_results_without_force() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("out");
    let o = out.to_str().unwrap();
    let table1 = |seed: &str, force: bool| {
        let mut args = vec!["experiment", "table1", "--seeds", "1", "--base-seed", seed, "--out", o];
        args.extend(["--set", "episode.max_episodes=2"]);
        if force {
            args.push("--force");
        }
        hfriq(&args)
    };
    assert!(table1("0", false).status.success());
    let before = std::fs::read(out.join("runs.jsonl")).unwrap();
    let refused = table1("9", false);
    let err = String::from_utf8_lossy(&refused.stderr);
    assert_eq!(refused.status.code(), Some(2), "{err}");
    assert!(err.contains("another experiment") && err.contains("--force"), "{err}");
    assert_eq!(std::fs::read(out.join("runs.jsonl")).unwrap(), before, "the earlier results are kept");
    assert!(table1("9", true).status.success());
    assert_ne!(std::fs::read(out.join("runs.jsonl")).unwrap(), before, "--force replaces them");

    // Anything a run depends on that differs is another experiment: Q_init, the correct base.
    let same_seeds = |extra: &[&str]| {
        let mut args = vec!["experiment", "table1", "--seeds", "1", "--base-seed", "9", "--out", o];
        args.extend(["--set", "episode.max_episodes=2"]);
        args.extend(extra);
        hfriq(&args)
    };
    let fragment = "experts/mountain_car/fragment.rules";
    for extra in [&["--q-init", "5"][..], &["--correct", fragment]] {
        let refused = same_seeds(extra);
        assert_eq!(refused.status.code(), Some(2), "{extra:?}: {}", String::from_utf8_lossy(&refused.stderr));
        assert!(String::from_utf8_lossy(&refused.stderr).contains("another experiment"), "{extra:?}");
    }
    assert!(same_seeds(&[]).status.success(), "the same plan finds its runs done");

    let other = dir.path().join("other");
    std::fs::create_dir(&other).unwrap();
    std::fs::write(other.join("notes.txt"), "mine").unwrap();
    let o = hfriq(&["experiment", "table1", "--seeds", "1", "--out", other.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read_dir(&other).unwrap().count(), 1, "nothing written beside notes.txt");
}

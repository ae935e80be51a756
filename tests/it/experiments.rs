//! The experiment harness: determinism across thread counts, shards that collect to the
//! unsharded result, and sweeps.

use hfriq::env::{Environment, MountainCar};
use hfriq::experiment::{RunResult, RunSpec, Table1Presets, execute, execute_until, plan_table1};
use hfriq::registry::preset;
use hfriq::rules::{ExpertSchema, load_expert_rules};
use std::path::Path;
use std::process::Command;

fn correct() -> hfriq::rules::ExpertBase {
    let p = preset("hfriq", MountainCar::new().spec()).unwrap();
    let path = format!("{}/experts/mountain_car/correct.rules", env!("CARGO_MANIFEST_DIR"));
    load_expert_rules(Path::new(&path), ExpertSchema { dimensions: &p.rules.dimensions, actions: &[-1.0, 0.0, 1.0] })
        .unwrap()
}

fn presets() -> Table1Presets {
    Table1Presets::of(MountainCar::new().spec())
}

/// A short plan: Table 1 with 2 runs per case, each at most `episodes` episodes.
fn short_plan(episodes: usize) -> Vec<RunSpec> {
    let mut specs = plan_table1("mountain-car", &presets(), &correct(), 2, 7).unwrap();
    for s in &mut specs {
        s.friq_params_mut().unwrap().episode.max_episodes = episodes;
    }
    specs
}

fn without_time(mut results: Vec<RunResult>) -> Vec<RunResult> {
    for r in &mut results {
        r.wall_ms = 0.0;
    }
    results
}

/// An interrupt stops the execution: what finished is told as it finishes and comes back in
/// the order of the plan, and the runs after the interrupt do not start.
#[test]
fn an_interrupted_execution_returns_what_finished() {
    use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
    let specs = short_plan(3);
    let interrupt = std::sync::Arc::new(AtomicBool::new(false));
    let told = AtomicUsize::new(0);
    let execution = execute_until(&specs, 1, &interrupt, &|_, finished| {
        told.store(finished, Ordering::SeqCst);
        if finished == 4 {
            interrupt.store(true, Ordering::SeqCst);
        }
        Ok(())
    })
    .unwrap();
    assert!(execution.interrupted);
    assert_eq!((execution.results.len(), told.load(Ordering::SeqCst)), (4, 4));
    let whole = without_time(execute(&specs, 2, &|_| {}).unwrap());
    assert_eq!(without_time(execution.results), whole[..4].to_vec(), "the first four of the plan, one thread");
}

#[test]
fn results_do_not_depend_on_the_thread_count() {
    let specs = short_plan(6);
    let one = without_time(execute(&specs, 1, &|_| {}).unwrap());
    let two = without_time(execute(&specs, 2, &|_| {}).unwrap());
    assert_eq!(one, two);
    assert_eq!(one.len(), 20);
    // Draws differ between indices, and II and III of one index share theirs.
    let run = |case: &str, index: usize| specs.iter().find(|s| s.case == case && s.index == index).unwrap();
    assert_ne!(run("II.b", 0).experts, run("II.b", 1).experts, "II.b #0 and #1 draw different fragments");
    assert_ne!(run("II.0", 0).experts, run("II.0", 1).experts, "and so do the neutral rules of II.0");
    let ii_b = run("II.b", 1);
    let iii_b = specs.iter().find(|s| s.case == "III.b" && s.index == 1).unwrap();
    assert_eq!(ii_b.experts, iii_b.experts);
    assert_ne!(ii_b.seed, iii_b.seed);
}

/// Case I runs the reference's learner; the cases with expert rules Mountain car's expert
/// preset, the control II.0 one neutral rule: q at the corners' value and no alternatives.
#[test]
fn table1_runs_case_one_as_the_reference_and_the_rest_under_the_expert_preset() {
    let spec = MountainCar::new().spec().clone();
    let specs = plan_table1("mountain-car", &presets(), &correct(), 1, 0).unwrap();
    let case = |name: &str| specs.iter().find(|s| s.case == name).unwrap();
    assert_eq!(case("I").friq_params().unwrap(), &preset("friq-reference", &spec).unwrap());
    assert!(case("I").experts.is_none());
    let hfriq = preset("hfriq", &spec).unwrap();
    for name in ["II.a", "II.b", "II.c", "II.d"] {
        assert_eq!(case(name).friq_params().unwrap(), &hfriq, "{name}");
        assert_eq!(case(name).q_init, 1000.0);
    }
    let mut optimised = hfriq.clone();
    optimised.optimize();
    assert_eq!(case("III.b").friq_params().unwrap(), &optimised);
    let neutral = case("II.0");
    assert_eq!((neutral.experts.as_ref().unwrap().len(), neutral.q_init), (1, hfriq.rules.initial_q));
    assert_eq!(neutral.friq_params().unwrap().injection.alternatives_q, None);
    assert_eq!(case("II.a").experts.as_ref().unwrap().len(), 16, "the checked correct base");
}

#[test]
fn case_one_in_the_harness_is_the_reference_run() {
    let specs: Vec<RunSpec> = plan_table1("mountain-car", &presets(), &correct(), 1, 0).unwrap();
    let result = hfriq::experiment::run_spec(&specs[0]).unwrap();
    assert_eq!(
        (result.case.as_str(), result.summary.episodes, result.summary.rules, result.summary.converged),
        ("I", 29, 110, true)
    );
    assert_eq!(result.steps.len(), 29);
}

fn hfriq(args: &[&str]) -> std::process::Output {
    let o = Command::new(env!("CARGO_BIN_EXE_hfriq")).args(args).output().unwrap();
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    o
}

fn runs_without_time(dir: &Path) -> Vec<RunResult> {
    without_time(hfriq::experiment::read_runs(&dir.join("runs.jsonl")).unwrap())
}

#[test]
fn three_shards_collect_to_the_unsharded_result() {
    let dir = tempfile::tempdir().unwrap();
    let d = |name: &str| dir.path().join(name);
    let plan: String = short_plan(5).iter().map(|s| serde_json::to_string(s).unwrap() + "\n").collect();
    std::fs::write(d("plan.jsonl"), plan).unwrap();
    let plan_path = d("plan.jsonl");
    let plan_path = plan_path.to_str().unwrap();
    hfriq(&["experiment", "run", plan_path, "--out", d("whole").to_str().unwrap()]);
    for k in 0..3 {
        hfriq(&[
            "experiment",
            "run",
            plan_path,
            "--shard",
            &format!("{k}/3"),
            "--out",
            d(&format!("shard{k}")).to_str().unwrap(),
            "--jobs",
            "1",
        ]);
    }
    let shards: Vec<String> = (0..3).map(|k| d(&format!("shard{k}")).to_str().unwrap().to_string()).collect();
    let mut args = vec!["experiment", "collect"];
    args.extend(shards.iter().map(String::as_str));
    let collected = d("collected");
    args.extend(["--out", collected.to_str().unwrap()]);
    hfriq(&args);
    assert_eq!(runs_without_time(&collected), runs_without_time(&d("whole")));
    let table = |p: &Path| std::fs::read_to_string(p.join("table1.csv")).unwrap();
    assert_eq!(table(&collected), table(&d("whole")));
    assert!(table(&collected).starts_with("case,runs,not_converged,"));
    assert_eq!(table(&collected).lines().count(), 11, "a header and the ten cases");
    for file in ["table1.md", "learning_curves.svg", "config.json"] {
        assert!(collected.join(file).exists(), "{file}");
    }
    // A shard alone is only its part.
    assert_eq!(runs_without_time(&d("shard1")).len(), 7);
}

#[test]
fn a_sweep_runs_every_grid_point() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("sweep.toml");
    std::fs::write(
        &spec,
        "name = \"eta\"\noptimize = true\nseeds = 1\n[grid]\n\"tuning.eta\" = [0.001, 0.01]\n\"episode.max_episodes\" = [3]\n",
    )
    .unwrap();
    let out = dir.path().join("out");
    hfriq(&["experiment", "sweep", spec.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    let csv = std::fs::read_to_string(out.join("eta.csv")).unwrap();
    assert_eq!(csv.lines().count(), 3, "{csv}");
    // A point's label holds commas: quoted, so that every row keeps the header's columns.
    for file in ["eta.csv", "comparison.csv"] {
        let text = std::fs::read_to_string(out.join(file)).unwrap();
        let mut reader = csv::Reader::from_reader(text.as_bytes());
        let columns = reader.headers().unwrap().len();
        let rows: Vec<csv::StringRecord> = reader.records().map(Result::unwrap).collect();
        assert_eq!(rows.len(), 2, "{file}: {text}");
        assert!(rows.iter().all(|r| r.len() == columns), "{file}: {text}");
        assert!(rows.iter().any(|r| &r[0] == "episode.max_episodes=3,tuning.eta=0.001"), "{file}: {text}");
    }
    // The same grid under another name, into the same folder, is another sweep.
    let renamed = std::fs::read_to_string(&spec).unwrap().replace("name = \"eta\"", "name = \"eta2\"");
    std::fs::write(&spec, renamed).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_hfriq"))
        .args(["experiment", "sweep", spec.to_str().unwrap(), "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("another experiment"));
    std::fs::write(&spec, "name = \"bad\"\n[grid]\n\"no.such.key\" = [1]\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_hfriq"))
        .args(["experiment", "sweep", spec.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("'no.such.key' is not a parameter"));
}

#[test]
fn work_beyond_what_a_plan_can_hold_is_refused_up_front() {
    let o = Command::new(env!("CARGO_BIN_EXE_hfriq"))
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .args(["experiment", "plan", "table1", "--seeds", "100000000"])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("at most 100000 runs"));
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("big.toml");
    std::fs::write(&spec, "name = \"big\"\nseeds = 1000000000000\n[grid]\n\"update.alpha\" = [0.5, 0.4]\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_hfriq"))
        .args(["experiment", "sweep", spec.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    let cores = std::thread::available_parallelism().unwrap().get();
    assert_eq!(hfriq::experiment::useful_jobs(1000, 10), 10.min(4 * cores), "no more threads than runs");
    assert_eq!(hfriq::experiment::useful_jobs(1000, 1_000_000), 4 * cores, "nor than four per core");
    assert_eq!(hfriq::experiment::useful_jobs(0, 1_000_000), cores);
}

#[test]
fn names_that_leave_the_output_folder_and_plans_that_differ_are_refused() {
    let dir = tempfile::tempdir().unwrap();
    for name in ["../../evil", "", ".hidden", "/abs/olute"] {
        let spec = dir.path().join("s.toml");
        std::fs::write(&spec, format!("name = {name:?}\nseeds = 1\n[grid]\n\"episode.max_episodes\" = [2]\n")).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_hfriq"))
            .args(["experiment", "sweep", spec.to_str().unwrap(), "--out", dir.path().join("out").to_str().unwrap()])
            .output()
            .unwrap();
        assert_eq!(o.status.code(), Some(2), "{name:?}: {}", String::from_utf8_lossy(&o.stderr));
    }
    assert!(!dir.path().join("evil.md").exists() && !dir.path().parent().unwrap().join("evil.md").exists());
    let run = |base_seed: &str| {
        let plan = dir.path().join(format!("plan{base_seed}.jsonl"));
        let o = Command::new(env!("CARGO_BIN_EXE_hfriq"))
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .args(["experiment", "plan", "table1", "--seeds", "1", "--base-seed", base_seed])
            .output()
            .unwrap();
        std::fs::write(&plan, &o.stdout).unwrap();
        let out = dir.path().join(format!("results{base_seed}"));
        hfriq(&["experiment", "run", plan.to_str().unwrap(), "--shard", "0/9", "--out", out.to_str().unwrap()]);
        out
    };
    let (zero, nine) = (run("0"), run("9"));
    let o = Command::new(env!("CARGO_BIN_EXE_hfriq"))
        .args(["experiment", "collect", zero.to_str().unwrap(), nine.to_str().unwrap(), "--out"])
        .arg(dir.path().join("all"))
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(String::from_utf8_lossy(&o.stderr).contains("another plan"));
}

#[test]
fn a_comparison_collected_from_runs_without_rewards_is_written_without_its_curves() {
    let dir = tempfile::tempdir().unwrap();
    let (first, merged) = (dir.path().join("first"), dir.path().join("merged"));
    hfriq(&["experiment", "compare", "--seeds", "1", "--env", "gym-pendulum", "--out", first.to_str().unwrap()]);
    assert!(first.join("comparison_curves.svg").is_file());
    let runs = first.join("runs.jsonl");
    let stripped: String = std::fs::read_to_string(&runs)
        .unwrap()
        .lines()
        .map(|line| {
            let mut run: serde_json::Value = serde_json::from_str(line).unwrap();
            run.as_object_mut().unwrap().remove("rewards");
            format!("{run}\n")
        })
        .collect();
    std::fs::write(&runs, stripped).unwrap();
    // A figure of other runs left in the folder does not stay beside these.
    std::fs::create_dir_all(&merged).unwrap();
    std::fs::write(merged.join("comparison_curves.svg"), "<svg/>").unwrap();
    hfriq(&["experiment", "collect", "--out", merged.to_str().unwrap(), first.to_str().unwrap()]);
    assert!(merged.join("comparison.md").is_file() && merged.join("learning_curves.svg").is_file());
    assert!(!merged.join("comparison_curves.svg").exists());
    let o = Command::new(env!("CARGO_BIN_EXE_hfriq"))
        .args(["plot", "comparison", merged.to_str().unwrap(), "--out", dir.path().join("c.svg").to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("runs without the rewards of their episodes"));
}

#[test]
fn what_has_no_runs_or_contradicts_itself_is_refused_and_leaves_no_folder() {
    let dir = tempfile::tempdir().unwrap();
    let d = |name: &str| dir.path().join(name);
    let refused = |args: &[&str], part: &str| {
        let o = Command::new(env!("CARGO_BIN_EXE_hfriq")).args(args).output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr).to_string();
        assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(part) && !err.contains("panicked"), "{args:?}: {err}");
    };
    let specs = short_plan(2);
    let plan: String = specs.iter().map(|s| serde_json::to_string(s).unwrap() + "\n").collect();
    std::fs::write(d("plan.jsonl"), &plan).unwrap();
    let plan_path = d("plan.jsonl").to_str().unwrap().to_string();
    let beyond = d("beyond");
    refused(
        &[
            "experiment",
            "run",
            &plan_path,
            "--shard",
            &format!("{}/{}", specs.len(), specs.len() + 1),
            "--out",
            beyond.to_str().unwrap(),
        ],
        "no runs to run",
    );
    assert!(!beyond.exists(), "no folder of no runs");
    let spec = d("zero.toml");
    std::fs::write(&spec, "name = \"zero\"\nseeds = 0\n[grid]\n\"update.alpha\" = [0.5]\n").unwrap();
    refused(&["experiment", "sweep", spec.to_str().unwrap(), "--out", d("z").to_str().unwrap()], "seeds = 0");
    // An expert outside its dimension, in a plan's second line, is named before any run.
    let mut bad = specs.clone();
    let with_experts = bad.iter_mut().find(|s| s.experts.is_some()).expect("a case with experts");
    with_experts.experts.as_mut().unwrap()[0].state[0] = 9.0;
    let line = specs.iter().position(|s| s.experts.is_some()).unwrap() + 1;
    let bad_plan: String = bad.iter().map(|s| serde_json::to_string(s).unwrap() + "\n").collect();
    std::fs::write(d("bad.jsonl"), bad_plan).unwrap();
    refused(
        &["experiment", "run", d("bad.jsonl").to_str().unwrap(), "--out", d("b").to_str().unwrap()],
        &format!("bad.jsonl:{line}: experts[0].state[0] (position): 9 lies outside [-1.5, 0.5]"),
    );
    assert!(!d("b").exists());
    // A run planned twice would be counted once and collected as missing: refused by its lines.
    let twice = format!("{plan}\n{}", plan.lines().next().unwrap());
    std::fs::write(d("twice.jsonl"), twice).unwrap();
    let again = plan.lines().count() + 2;
    refused(
        &["experiment", "run", d("twice.jsonl").to_str().unwrap(), "--out", d("t").to_str().unwrap()],
        &format!("twice.jsonl:{again}: run {} #0 is planned on line 1 as well", specs[0].case),
    );
    assert!(!d("t").exists());
    let repeated = d("repeated.toml");
    std::fs::write(&repeated, "name = \"r\"\nseeds = 1\n[grid]\n\"update.alpha\" = [0.5, 0.25, 0.5]\n").unwrap();
    refused(
        &["experiment", "sweep", repeated.to_str().unwrap(), "--out", d("r").to_str().unwrap()],
        "grid.\"update.alpha\": values 1 and 3 are both 0.5",
    );
    std::fs::write(&repeated, "name = \"r\"\nseeds = 1\n[grid]\n\"episode.max_episodes\" = [2, 2.0]\n").unwrap();
    refused(&["experiment", "sweep", repeated.to_str().unwrap(), "--out", d("r").to_str().unwrap()], "are both");
    std::fs::write(&repeated, "name = \"r\"\nseeds = 1\n[grid]\nq_init = [0.0, 10.0]\n").unwrap();
    refused(
        &["experiment", "sweep", repeated.to_str().unwrap(), "--out", d("r").to_str().unwrap()],
        "needs expert rules",
    );
    assert!(!d("r").exists());
    let mut doubled = specs.clone();
    doubled.push(specs[0].clone());
    let e = hfriq::experiment::execute(&doubled, 1, &|_| ()).map(|_| ()).unwrap_err().to_string();
    assert!(e.contains("is planned twice"), "{e}");
    // A finished folder whose runs file was edited so that its counts disagree.
    hfriq(&["experiment", "run", &plan_path, "--out", d("whole").to_str().unwrap()]);
    let runs = std::fs::read_to_string(d("whole").join("runs.jsonl")).unwrap();
    let edited = runs.replacen("\"episodes\":", "\"episodes\":1000", 1);
    std::fs::write(d("whole").join("runs.jsonl"), edited).unwrap();
    refused(
        &["experiment", "collect", d("whole").to_str().unwrap(), "--out", d("c").to_str().unwrap()],
        "runs.jsonl:1: episodes:",
    );
    std::fs::write(d("whole").join("runs.jsonl"), "").unwrap();
    refused(
        &["experiment", "collect", d("whole").to_str().unwrap(), "--out", d("c").to_str().unwrap()],
        "no finished runs",
    );
    assert!(!d("c").exists());
}

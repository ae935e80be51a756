//! The `hfriq` command line, run as a user would: outputs, exit codes and error messages.

use crate::common::{hfriq, stderr};
use std::path::Path;
use std::process::Output;

/// A failure with exit code 2, one error line, and no panic.
fn assert_bad_input(o: &Output, must_contain: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    for s in must_contain {
        assert!(err.contains(s), "'{s}' not in: {err}");
    }
}

#[test]
fn train_on_defaults_prints_jsonl_and_converges() {
    let o = hfriq(&["train", "--jsonl", "-"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    let lines: Vec<serde_json::Value> = out.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
    assert_eq!(lines.len(), 30);
    assert_eq!(lines[0]["episode"], 1);
    assert_eq!(lines[0]["steps"], 1000);
    assert_eq!(lines[0]["reward"], -10000.0);
    assert_eq!(lines[0]["rules"], 20);
    let summary = &lines[29]["summary"];
    assert_eq!(summary["episodes"], 29);
    assert_eq!(summary["rules"], 110);
    assert_eq!(summary["converged"], true);
}

#[test]
fn saved_rule_base_loads_and_shows() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("rb.json");
    let p = path.to_str().unwrap();
    let o = hfriq(&["train", "--max-episodes", "3", "--save", p, "-q"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = hfriq(&["show", p]);
    assert!(table.status.success());
    let table = String::from_utf8(table.stdout).unwrap();
    assert!(table.contains("(LEFT8)") && table.contains("(RIGHT3)") && table.contains("(STOPPED)"), "{table}");
    assert!(table.ends_with("29 rules\n"), "{table}");
    let csv = String::from_utf8(hfriq(&["show", p, "--csv"]).stdout).unwrap();
    assert!(csv.starts_with("id,kind,position,velocity,force,q\n"));
    assert_eq!(csv.lines().count(), 30);
}

#[test]
fn unknown_preset_is_bad_input() {
    assert_bad_input(&hfriq(&["train", "--preset", "nope"]), &["unknown preset 'nope'", "friq-reference"]);
}

#[test]
fn unknown_environment_is_bad_input() {
    assert_bad_input(&hfriq(&["train", "--env", "moon-lander"]), &["unknown environment", "mountain-car"]);
}

#[test]
fn negative_or_zero_episode_count_is_bad_input() {
    assert_bad_input(&hfriq(&["train", "--max-episodes", "-3"]), &["--max-episodes"]);
    assert_bad_input(&hfriq(&["train", "--max-episodes", "0"]), &["max_episodes"]);
}

#[test]
fn missing_rule_base_file_is_bad_input() {
    assert_bad_input(&hfriq(&["show", "/no/such/rules.json"]), &["/no/such/rules.json"]);
}

#[test]
fn malformed_rule_base_file_names_file_and_line() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.json");
    std::fs::write(&path, "{\n  \"format\": \"hfriq-rule-base\",\n  \"version\": 1,\n  \"dimensions\": [,\n}").unwrap();
    let p = path.to_str().unwrap();
    assert_bad_input(&hfriq(&["show", p]), &[&format!("{p}:4:")]);
    // A value out of range names the field.
    let ok = dir.path().join("ok.json");
    assert!(hfriq(&["train", "--max-episodes", "1", "--save", ok.to_str().unwrap(), "-q"]).status.success());
    let text = std::fs::read_to_string(&ok).unwrap().replacen("\"q\": 0.0", "\"q\": \"NaN\"", 1);
    std::fs::write(&path, text).unwrap();
    assert_bad_input(&hfriq(&["show", p]), &[p, "q"]);
    let text = std::fs::read_to_string(&ok).unwrap().replace("\"version\": 1", "\"version\": 7");
    std::fs::write(&path, text).unwrap();
    assert_bad_input(&hfriq(&["show", p]), &[p, "version 7"]);
}

#[test]
fn errors_are_one_line() {
    let o = hfriq(&["show", "/no/such/file.json"]);
    assert_eq!(stderr(&o).lines().count(), 1, "{}", stderr(&o));
    assert!(!Path::new("/no/such/file.json").exists());
}

#[test]
fn bad_expert_file_names_file_line_and_column() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("bad.rules");
    std::fs::write(&path, "# ok\nif position is LEFT3 and velocity is LEFT9 then force is RIGHT\n").unwrap();
    let p = path.to_str().unwrap();
    assert_bad_input(&hfriq(&["train", "--expert", p]), &[&format!("{p}:2:38:"), "unknown term 'LEFT9'"]);
    std::fs::write(&path, [0xff, 0xfe, 0x00, 0x01]).unwrap();
    assert_bad_input(&hfriq(&["train", "--expert", p]), &[&format!("{p}:1:1:"), "not UTF-8"]);
    assert_bad_input(&hfriq(&["train", "--expert", "/no/such.rules"]), &["/no/such.rules"]);
}

#[test]
fn reduce_distill_and_draw_expert_bases() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    assert!(hfriq(&["train", "-q", "--save", &path("case1.json")]).status.success());
    let o = hfriq(&[
        "reduce",
        &path("case1.json"),
        "--strategy",
        "largest-q",
        "--reference-test",
        "--out",
        &path("reduced.json"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let summary = String::from_utf8_lossy(&o.stdout).into_owned();
    assert!(summary.starts_with("110 -> "), "{summary}");
    let o = hfriq(&["distill", &path("reduced.json"), "--out", &path("correct.rules")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rules = std::fs::read_to_string(path("correct.rules")).unwrap();
    let count = rules.lines().filter(|l| l.starts_with("if ")).count();
    assert!(count > 0, "{rules}");
    // The default margin leaves out states the greedy action barely leads; 0 keeps them all.
    let o = hfriq(&["distill", &path("reduced.json"), "--min-margin", "0", "--out", &path("all.rules")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let all = std::fs::read_to_string(path("all.rules")).unwrap();
    assert!(all.lines().filter(|l| l.starts_with("if ")).count() >= count, "{all}");
    // A margin no state reaches gives no rules, and a rule file holds at least one.
    let o = hfriq(&["distill", &path("reduced.json"), "--min-margin", "1e9", "--out", &path("none.rules")]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("leads by 1.0000e9 nowhere); nothing written"), "{}", stderr(&o));
    assert!(!Path::new(&path("none.rules")).exists());
    let o = hfriq(&["distill", &path("reduced.json"), "--min-margin", "nan", "--out", &path("bad.rules")]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--min-margin"), "{}", stderr(&o));
    // A lattice finer than the rules' states: at --min-margin 0, refining by 1 gives every
    // state of the rules' own lattice, refining by 2 more, and each is an expert file.
    let count_rules =
        |name: &str| std::fs::read_to_string(path(name)).unwrap().lines().filter(|l| l.starts_with("if ")).count();
    for (k, name) in [("1", "lattice1.rules"), ("2", "lattice2.rules")] {
        let o = hfriq(&["distill", &path("reduced.json"), "--refine", k, "--min-margin", "0", "--out", &path(name)]);
        assert!(o.status.success(), "{}", stderr(&o));
        assert!(std::fs::read_to_string(path(name)).unwrap().contains("times finer than its rules'"));
    }
    assert!(count_rules("lattice1.rules") >= count_rules("all.rules"));
    assert!(count_rules("lattice2.rules") > 2 * count_rules("lattice1.rules"));
    let o = hfriq(&["train", "-q", "--max-episodes", "1", "--expert", &path("lattice2.rules")]);
    assert!(o.status.success(), "{}", stderr(&o));
    for bad in [&["--refine", "0"][..], &["--refine", "2", "--by", "rule-q"], &["--refine", "1000000000"]] {
        let (input, out) = (path("reduced.json"), path("bad.rules"));
        let mut args = vec!["distill", input.as_str(), "--out", out.as_str()];
        args.extend_from_slice(bad);
        let o = hfriq(&args);
        assert_eq!(o.status.code(), Some(2), "{bad:?}");
        assert!(stderr(&o).contains("--refine"), "{}", stderr(&o));
        assert!(!dir.path().join("bad.rules").exists());
    }
    for kind in ["fragment", "partial", "random"] {
        let o = hfriq(&[
            "experts",
            kind,
            "--from",
            &path("correct.rules"),
            "--seed",
            "4",
            "--count",
            "3",
            "--out",
            &path("drawn.rules"),
        ]);
        assert!(o.status.success(), "{kind}: {}", stderr(&o));
        let drawn = std::fs::read_to_string(path("drawn.rules")).unwrap();
        let n = drawn.lines().filter(|l| l.starts_with("if ")).count();
        assert_eq!(n, if kind == "partial" { count } else { 3 }, "{kind}: {drawn}");
        assert!(hfriq(&["train", "-q", "--max-episodes", "2", "--expert", &path("drawn.rules")]).status.success());
    }
}

/// `hfriq distill` of a `friq-dense` base whose experts advise distils on a lattice twice as
/// fine as the rules' states by default (the policy lives between them, and advice can follow
/// it there); of one whose experts are taught, at the rules' own states.
#[test]
fn distill_refines_by_default_where_the_experts_advise_on_continuous_observations() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_string();
    for (env, lattice) in [("gym-pendulum", true), ("gym-mountain-car", false)] {
        let o = hfriq(&["train", "-q", "--env", env, "--max-episodes", "2", "--save", &path("r.json")]);
        assert!(o.status.success(), "{}", stderr(&o));
        let o = hfriq(&["distill", &path("r.json"), "--min-margin", "0", "--out", &path("d.rules")]);
        assert!(o.status.success(), "{}", stderr(&o));
        let text = std::fs::read_to_string(path("d.rules")).unwrap();
        assert_eq!(text.contains("a lattice 2 times finer than its rules'"), lattice, "{env}: {text}");
        let o = hfriq(&["distill", &path("r.json"), "--min-margin", "0", "--refine", "1", "--out", &path("one.rules")]);
        assert!(o.status.success(), "{}", stderr(&o));
        let rules =
            |name: &str| std::fs::read_to_string(path(name)).unwrap().lines().filter(|l| l.starts_with("if ")).count();
        assert_eq!(rules("d.rules") > rules("one.rules"), lattice, "{env}");
    }
}

#[test]
fn the_same_seed_gives_byte_identical_jsonl() {
    let dir = tempfile::tempdir().unwrap();
    let run = |name: &str| {
        let path = dir.path().join(name);
        let p = path.to_str().unwrap().to_string();
        let o = hfriq(&[
            "train",
            "-q",
            "--seed",
            "5",
            "--expert",
            "experts/mountain_car/random.rules",
            "--optimize",
            "--jsonl",
            &p,
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        std::fs::read(path).unwrap()
    };
    let (a, b) = (run("a.jsonl"), run("b.jsonl"));
    assert!(!a.is_empty());
    assert_eq!(a, b);
}

#[test]
fn saved_rule_bases_round_trip_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let first = dir.path().join("first.json");
    assert!(
        hfriq(&[
            "train",
            "-q",
            "--expert",
            "experts/mountain_car/random.rules",
            "--optimize",
            "--save",
            first.to_str().unwrap()
        ])
        .status
        .success()
    );
    let base = hfriq::rules::load_rule_base(&first).unwrap();
    let second = dir.path().join("second.json");
    hfriq::rules::save_rule_base(&base, &second).unwrap();
    let (a, b) = (std::fs::read_to_string(&first).unwrap(), std::fs::read_to_string(&second).unwrap());
    let differing = a.lines().zip(b.lines()).enumerate().find(|(_, (x, y))| x != y);
    assert!(differing.is_none() && a.len() == b.len(), "first difference: {differing:?}");
    assert_eq!(hfriq::rules::load_rule_base(&second).unwrap(), base);
}

#[test]
fn report_of_a_saved_run_accounts_for_every_injected_rule() {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run.json");
    let during = dir.path().join("during.md");
    let o = hfriq(&[
        "train",
        "-q",
        "--expert",
        "experts/mountain_car/random.rules",
        "--optimize",
        "--save",
        run.to_str().unwrap(),
        "--report",
        during.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let after = dir.path().join("after.md");
    let o = hfriq(&["report", run.to_str().unwrap(), "--out", after.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let table = std::fs::read_to_string(&after).unwrap();
    let rows: Vec<&str> = table.lines().filter(|l| l.starts_with("| ") && !l.starts_with("| R#")).collect();
    assert_eq!(rows.len(), 17, "{table}");
    assert!(table.contains("merged into R#1"), "R#9 repeats R#1: {table}");
    // The report written during training and the one from the saved run agree, row for row.
    let during_rows: Vec<String> =
        std::fs::read_to_string(&during).unwrap().lines().filter(|l| l.starts_with("| ")).map(String::from).collect();
    let after_rows: Vec<String> = table.lines().filter(|l| l.starts_with("| ")).map(String::from).collect();
    assert_eq!(during_rows, after_rows);
    assert_eq!(std::fs::read_to_string(dir.path().join("after.csv")).unwrap().lines().count(), 18);
    assert!(std::fs::read_to_string(dir.path().join("after.svg")).unwrap().contains("<svg"));
}

#[test]
fn experts_check_judges_each_rule_and_fix_makes_every_rule_correct() {
    let dir = tempfile::tempdir().unwrap();
    let o = hfriq(&["experts", "check", "experts/mountain_car/distilled.rules"]);
    assert_eq!(o.status.code(), Some(1), "a base with wrong rules fails: {}", stderr(&o));
    let out = String::from_utf8(o.stdout).unwrap();
    assert!(out.contains("16 of 21 rules correct (tolerance 2 steps)"), "{out}");
    assert!(out.lines().any(|l| l.contains("-0.885") && l.contains("135 / 53 / 43") && l.ends_with("wrong")), "{out}");
    let fixed = dir.path().join("fixed.rules");
    let o = hfriq(&["experts", "check", "experts/mountain_car/distilled.rules", "--fix", fixed.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = hfriq(&["experts", "check", fixed.to_str().unwrap()]);
    assert!(o.status.success(), "the fixed base passes: {}", String::from_utf8_lossy(&o.stdout));
    let kept = dir.path().join("kept.rules");
    let o = hfriq(&["experts", "check", "experts/mountain_car/distilled.rules", "--keep", kept.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&kept).unwrap();
    assert_eq!(text.lines().filter(|l| l.starts_with("if ")).count(), 16, "{text}");
    // Only Mountain car's dynamics are known to the oracle.
    let o = hfriq(&["experts", "check", "experts/gym/cart-pole.rules", "--env", "gym-cart-pole"]);
    assert_bad_input(&o, &["knows mountain-car's dynamics only"]);
}

#[test]
fn a_mistyped_environment_preset_or_parameter_is_answered_with_what_was_meant() {
    let o = hfriq(&["train", "--env", "gym-cartpole"]);
    assert_bad_input(&o, &["did you mean 'gym-cart-pole'?", "available: mountain-car"]);
    let o = hfriq(&["train", "--preset", "friq-refrence"]);
    assert_bad_input(&o, &["did you mean 'friq-reference'?"]);
    let o = hfriq(&["train", "--env", "gym-pendulum", "--preset", "hfriq"]);
    assert_bad_input(&o, &["its presets: friq, friq-dense"]);
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("t");
    let table1 =
        |set: &str| hfriq(&["experiment", "table1", "--seeds", "1", "--set", set, "--out", out.to_str().unwrap()]);
    assert_bad_input(&table1("update.alfa=0.3"), &["did you mean 'update.alpha'?"]);
    assert_bad_input(
        &table1("prunning.q_tolerance=20"),
        &["'pruning.q_tolerance' is one of the optimised parameters", "--set-optimised"],
    );
}

#[test]
fn q_init_without_expert_rules_is_refused_as_it_would_change_nothing() {
    // A value that is no finite number is refused as it is read.
    let o = hfriq(&["train", "--q-init", "NaN"]);
    assert_bad_input(&o, &["--q-init", "must be a finite number"]);
    let o = hfriq(&["train", "--q-init", "5", "--max-episodes", "1"]);
    assert_bad_input(&o, &["--expert"]);
}

#[test]
fn quiet_training_keeps_the_summary_line() {
    let o = hfriq(&["train", "-q", "--max-episodes", "2"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = String::from_utf8_lossy(&o.stdout);
    assert_eq!(out.lines().count(), 1, "{out}");
    assert!(out.starts_with("did not converge after 2 episodes with "), "{out}");
}

#[test]
fn completion_scripts_name_the_commands() {
    for shell in ["bash", "zsh", "fish"] {
        let o = hfriq(&["completions", shell]);
        assert!(o.status.success(), "{shell}: {}", stderr(&o));
        let script = String::from_utf8_lossy(&o.stdout);
        assert!(script.contains("train") && script.contains("experiment"), "{shell}: {script}");
    }
    assert_eq!(hfriq(&["completions", "tcsh"]).status.code(), Some(2));
}

#[test]
fn two_outputs_naming_one_file_are_refused_before_the_run() {
    let dir = tempfile::tempdir().unwrap();
    let x = dir.path().join("x.json");
    let x = x.to_str().unwrap();
    let o = hfriq(&["train", "-q", "--save", x, "--jsonl", x]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--save and --jsonl both name"), "{}", stderr(&o));
    let csv = dir.path().join("r.csv");
    let report = dir.path().join("r.md");
    let o = hfriq(&[
        "train",
        "--expert",
        "experts/mountain_car/fragment.rules",
        "--jsonl",
        csv.to_str().unwrap(),
        "--report",
        report.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--report's CSV and --jsonl both name"), "{}", stderr(&o));
    assert!(!csv.exists() && !report.exists(), "nothing written");
}

#[test]
fn a_draw_beyond_the_bound_is_refused_before_it_is_made() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("r.rules");
    let o = hfriq(&[
        "experts",
        "random",
        "--from",
        "experts/mountain_car/correct.rules",
        "--count",
        "100000000",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("--count 100000000: at most 100000 rules a draw"), "{}", stderr(&o));
    assert!(!out.exists());
}

/// `reached_goal` is the goal: on cart-pole, which has none, an episode whose pole fell is
/// `terminated`, never `reached_goal`; an episode cut by the time limit is `truncated`.
#[test]
fn the_jsonl_says_goal_terminated_and_truncated_apart() {
    let records = |args: &[&str]| -> Vec<serde_json::Value> {
        let o = hfriq(&[&["train", "-q", "--jsonl", "-"][..], args].concat());
        assert!(o.status.success(), "{}", stderr(&o));
        let text = String::from_utf8_lossy(&o.stdout).to_string();
        text.lines()
            .map(|l| serde_json::from_str(l).unwrap())
            .filter(|v: &serde_json::Value| v.get("episode").is_some())
            .collect()
    };
    let cart_pole = records(&["--env", "gym-cart-pole", "--max-episodes", "5"]);
    assert!(cart_pole.iter().any(|r| r["terminated"] == true), "a pole fell");
    assert!(cart_pole.iter().all(|r| r["reached_goal"] == false));
    let mountain_car = records(&["--max-episodes", "3"]);
    assert_eq!(mountain_car[0]["truncated"], true, "the first episode runs out of steps: {:?}", mountain_car[0]);
    let goal = records(&["--expert", "experts/mountain_car/correct.rules", "--max-episodes", "2"]);
    assert!(goal.iter().all(|r| r["reached_goal"] == true && r["terminated"] == true && r["truncated"] == false));
}

/// `train --set KEY=JSON` learns with the changed parameter (as `params --set` prints it,
/// and as `--params` with that file learns), and a key that is no parameter is named with
/// the closest that is.
#[test]
fn train_takes_set_as_params_prints_it() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("p.json");
    let o = hfriq(&["params", "--set", "update.alpha=0.25", "--set", "episode.max_episodes=4"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let printed: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(
        (printed["update"]["alpha"].as_f64(), printed["episode"]["max_episodes"].as_u64()),
        (Some(0.25), Some(4))
    );
    std::fs::write(&file, &o.stdout).unwrap();
    let by_set =
        hfriq(&["train", "--set", "update.alpha=0.25", "--set", "episode.max_episodes=4", "-q", "--jsonl", "-"]);
    let by_file = hfriq(&["train", "--params", file.to_str().unwrap(), "-q", "--jsonl", "-"]);
    let plain = hfriq(&["train", "--max-episodes", "4", "-q", "--jsonl", "-"]);
    assert!(by_set.status.success(), "{}", stderr(&by_set));
    assert_eq!(by_set.stdout, by_file.stdout);
    assert_ne!(by_set.stdout, plain.stdout);
    assert_bad_input(
        &hfriq(&["train", "--set", "update.alhpa=0.2"]),
        &["'update.alhpa'", "did you mean 'update.alpha'?"],
    );
    assert_bad_input(&hfriq(&["train", "--set", "update.alpha"]), &["expected KEY=JSON"]);
    assert_bad_input(&hfriq(&["train", "--set", "update.alpha=-1"]), &["alpha"]);
}

/// Learn once, distil, start the next run from it: on gym-acrobot the policy a converged run
/// (seed 22) hands back as advice takes another seed (31) to the stop test in a fraction of the
/// steps it takes alone (1 824 against 22 978).
#[test]
fn a_distilled_acrobot_run_advises_the_next_one_to_the_goal_in_a_fraction_of_the_steps() {
    let dir = tempfile::tempdir().unwrap();
    let path = |name: &str| dir.path().join(name).to_str().unwrap().to_owned();
    let steps = |extra: &[&str]| {
        let mut args = vec!["train", "--env", "gym-acrobot", "--seed", "31", "-q", "--jsonl", "-"];
        args.extend_from_slice(extra);
        let o = hfriq(&args);
        assert!(o.status.success(), "{}", stderr(&o));
        let out = String::from_utf8(o.stdout).unwrap();
        let summary: serde_json::Value = serde_json::from_str(out.lines().last().unwrap()).unwrap();
        assert_eq!(summary["summary"]["converged"], true, "{summary}");
        summary["summary"]["total_steps"].as_u64().unwrap()
    };
    let o = hfriq(&["train", "--env", "gym-acrobot", "--seed", "22", "-q", "--save", &path("a.json")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = hfriq(&["distill", &path("a.json"), "--include-corners", "--out", &path("a.rules")]);
    assert!(o.status.success(), "{}", stderr(&o));
    let (alone, advised) = (steps(&[]), steps(&["--expert", &path("a.rules")]));
    assert!(advised * 5 < alone * 2, "{advised} against {alone}");
}

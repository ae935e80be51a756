//! Inputs that are well-formed but wrong for what they are used with: rule bases of other
//! dimensions, parameters out of range, checkpoints holding a bad rule base, outputs that
//! would overwrite a run; each refused before any work with exit 2 and the file and field
//! named, never a panic.

use crate::common::{hfriq, stderr};
use std::path::Path;
use std::process::{Command, Output};

/// Exit 2 with one line that holds each of `parts`.
fn refused(o: &Output, parts: &[&str]) {
    let err = stderr(o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(!err.contains("panicked"), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    for part in parts {
        assert!(err.contains(part), "expected '{part}' in: {err}");
    }
}

fn base() -> serde_json::Value {
    let path = format!("{}/experts/mountain_car/correct-reduced.json", env!("CARGO_MANIFEST_DIR"));
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

fn write_json(dir: &Path, name: &str, value: &serde_json::Value) -> String {
    let path = dir.join(name);
    std::fs::write(&path, serde_json::to_string_pretty(value).unwrap()).unwrap();
    path.to_str().unwrap().to_string()
}

#[test]
fn a_rule_base_of_other_dimensions_is_refused_with_the_field_named() {
    let dir = tempfile::tempdir().unwrap();
    let variant = |name: &str, change: &dyn Fn(&mut serde_json::Value)| {
        let mut b = base();
        change(&mut b);
        write_json(dir.path(), name, &b)
    };
    let empty_name = variant("empty_name.json", &|b| b["dimensions"][0]["name"] = "".into());
    refused(&hfriq(&["show", &empty_name]), &["empty_name.json: dimensions[0].name: '' must be a word"]);
    let renamed = variant("renamed.json", &|b| b["dimensions"][1]["name"] = "speed".into());
    let wide = variant("wide.json", &|b| {
        b["dimensions"][0]["lo"] = (-5.0).into();
        b["rules"][0]["antecedent"][0] = (-4.5).into(); // outside the universe [-2, 2]
    });
    let no_terms = variant("no_terms.json", &|b| b["dimensions"][1]["terms"] = serde_json::json!([]));
    for (path, field) in
        [(&renamed, "dimensions[1]"), (&wide, "dimensions[0].lo"), (&no_terms, "dimensions[1].terms[0]")]
    {
        for command in [
            vec!["evaluate", "--rules", path],
            vec!["distill", path, "--out", "/dev/null"],
            vec!["reduce", path, "--out", "/dev/null"],
            vec!["report", path, "--out", "/dev/null"],
        ] {
            refused(&hfriq(&command), &[&format!("{path}: {field}"), "mountain-car"]);
        }
    }
}

#[test]
fn a_rule_base_says_its_environment_which_is_taken_when_env_is_not_given() {
    let dir = tempfile::tempdir().unwrap();
    let saved = dir.path().join("pendulum.json");
    let s = saved.to_str().unwrap();
    assert!(hfriq(&["train", "-q", "--env", "gym-pendulum", "--max-episodes", "1", "--save", s]).status.success());
    let o = hfriq(&["evaluate", "--rules", s]);
    // One episode does not swing the pendulum up, and an episode that does not end upright
    // fails (Terminal::Upright).
    assert!(String::from_utf8_lossy(&o.stdout).contains("did not end upright"), "{}", stderr(&o));
    assert!(!o.status.success());
    refused(
        &hfriq(&["evaluate", "--rules", s, "--env", "mountain-car"]),
        &["pendulum.json: dimensions[0]", "made for gym-pendulum, not mountain-car"],
    );
    let moon = dir.path().join("moon.json");
    std::fs::write(&moon, std::fs::read_to_string(&saved).unwrap().replace("\"gym-pendulum\"", "\"moon\"")).unwrap();
    refused(&hfriq(&["evaluate", "--rules", moon.to_str().unwrap()]), &["moon.json: env: ", "moon"]);
}

#[test]
fn parameter_errors_name_their_file_and_sweep_values_are_checked_before_any_run() {
    let dir = tempfile::tempdir().unwrap();
    let mut params: serde_json::Value = serde_json::from_slice(&hfriq(&["params"]).stdout).unwrap();
    params["update"]["alpha"] = 1.5.into();
    let p = write_json(dir.path(), "alpha.json", &params);
    refused(&hfriq(&["train", "--params", &p]), &["alpha.json: update.alpha: 1.5 must lie in [0, 1]"]);
    refused(&hfriq(&["params", "--params", &p]), &["alpha.json: update.alpha"]);

    let out = dir.path().join("out");
    for (value, message) in
        [("1.5", "update.alpha: 1.5 must lie in [0, 1]"), ("inf", "grid.\"update.alpha\": inf is not a finite number")]
    {
        let spec = dir.path().join("sweep.toml");
        std::fs::write(&spec, format!("name = \"a\"\nseeds = 1\n[grid]\n\"update.alpha\" = [0.5, {value}]\n")).unwrap();
        let o = hfriq(&["experiment", "sweep", spec.to_str().unwrap(), "--out", out.to_str().unwrap()]);
        refused(&o, &["sweep.toml", message]);
        assert!(!stderr(&o).contains("null") && !out.exists(), "nothing ran: {}", stderr(&o));
    }
    let o =
        hfriq(&["experiment", "table1", "--seeds", "1", "--set", "update.alpha=1.5", "--out", out.to_str().unwrap()]);
    refused(&o, &["case I: learner.friq.update.alpha"]);
    assert!(!out.exists());
}

#[test]
fn allow_conflicts_with_a_word_after_it_names_that_word() {
    let dir = tempfile::tempdir().unwrap();
    let rules = dir.path().join("x.rules");
    std::fs::write(&rules, "allow conflicts please\nif position is -0.475 and velocity is 0.014 then force is 1\n")
        .unwrap();
    refused(&hfriq(&["train", "--expert", rules.to_str().unwrap()]), &["x.rules:1:17:", "found 'please'"]);
}

/// A run folder of `episodes` episodes in `dir`, and its checkpoint's text: edited as text,
/// since the random streams' 128-bit states do not survive a JSON value.
fn short_run(dir: &Path, episodes: usize) -> (std::path::PathBuf, String) {
    let run = dir.join("run");
    let o = hfriq(&["train", "-q", "--max-episodes", &episodes.to_string(), "--out", run.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(run.join("checkpoint.json")).unwrap();
    (run, text)
}

#[test]
fn a_bad_rule_base_inside_a_checkpoint_is_placed_in_it() {
    let dir = tempfile::tempdir().unwrap();
    let (run, good) = short_run(dir.path(), 1);
    let (r, path) = (run.to_str().unwrap(), run.join("checkpoint.json"));
    for (from, to, message) in [
        (r#"\"next_id\""#, r#"\"next_idx\""#, "checkpoint.json: rule_base: line "),
        (r#"\"hi\": 0.5"#, r#"\"hi\": 0.6"#, "checkpoint.json: rule_base: dimensions[0].hi"),
    ] {
        assert!(good.contains(from), "{from}");
        std::fs::write(&path, good.replacen(from, to, 1)).unwrap();
        let o = hfriq(&["train", "--resume", r]);
        refused(&o, &[message]);
        assert!(!stderr(&o).contains("checkpoint.json:1:"), "{}", stderr(&o));
    }
}

#[test]
fn outputs_are_checked_before_the_work_and_a_full_disk_is_exit_1() {
    let b = format!("{}/experts/mountain_car/correct-reduced.json", env!("CARGO_MANIFEST_DIR"));
    for command in [["reduce", &b], ["distill", &b], ["report", &b]] {
        let o = hfriq(&[command[0], command[1], "--out", "no/such/folder/x"]);
        refused(&o, &["no/such/folder/x: the folder no/such/folder does not exist"]);
    }
    let o = hfriq(&["train", "-q", "--max-episodes", "2", "--save", "/dev/full"]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("/dev/full") && stderr(&o).lines().count() == 1, "{}", stderr(&o));
}

/// A run folder that `train --out` made with two episodes of the default run, in a
/// temporary folder that lasts as long as the first value.
fn trained_run_folder() -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let run = dir.path().join("run");
    let o = hfriq(&["train", "-q", "--max-episodes", "2", "--out", run.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    (dir, run)
}

#[test]
fn train_does_not_overwrite_a_run_folder_without_force() {
    let (_dir, run) = trained_run_folder();
    let r = run.to_str().unwrap();
    let before = std::fs::read(run.join("rules.json")).unwrap();
    refused(
        &hfriq(&["train", "-q", "--max-episodes", "3", "--seed", "4", "--out", r]),
        &["holds a run", "--resume", "--force"],
    );
    assert_eq!(std::fs::read(run.join("rules.json")).unwrap(), before);
    let o = hfriq(&["train", "-q", "--max-episodes", "3", "--seed", "4", "--out", r, "--force"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let log = std::fs::read_to_string(run.join("episodes.jsonl")).unwrap();
    assert_eq!(log.lines().count(), 4, "the new run's three episodes and its summary");
    // Without its checkpoint (a run whose last writes failed) the folder cannot be resumed,
    // and the refusal does not send the user to --resume.
    std::fs::remove_file(run.join("checkpoint.json")).unwrap();
    let o = hfriq(&["train", "-q", "--max-episodes", "3", "--out", r]);
    refused(&o, &["holds a run", "no checkpoint.json to resume from", "--force"]);
    assert!(!stderr(&o).contains("--resume"), "{}", stderr(&o));
}

#[test]
fn an_output_flag_may_not_name_a_file_the_run_folder_writes_itself() {
    let (_dir, run) = trained_run_folder();
    let r = run.to_str().unwrap();
    let checkpoint = std::fs::read(run.join("checkpoint.json")).unwrap();
    let inside = run.join("checkpoint.json");
    refused(
        &hfriq(&["train", "-q", "--resume", r, "--max-episodes", "3", "--save", inside.to_str().unwrap()]),
        &["--save", "checkpoint.json", "writes this file itself"],
    );
    assert_eq!(std::fs::read(run.join("checkpoint.json")).unwrap(), checkpoint);
    // The same folder by another name.
    let other = format!("{r}/../run/rules.json");
    refused(
        &hfriq(&["train", "-q", "--out", r, "--force", "--max-episodes", "2", "--jsonl", &other]),
        &["--jsonl", "writes this file itself"],
    );
    // A file of another name in the folder is the user's.
    let mine = run.join("mine.json");
    let o = hfriq(&["train", "-q", "--resume", r, "--max-episodes", "3", "--save", mine.to_str().unwrap()]);
    assert!(o.status.success() && mine.exists(), "{}", stderr(&o));
}

#[test]
fn no_command_writes_a_rule_file_without_rules() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("x.rules");
    let o = out.to_str().unwrap();
    let correct = format!("{}/experts/mountain_car/correct.rules", env!("CARGO_MANIFEST_DIR"));
    refused(
        &hfriq(&["experts", "fragment", "--from", &correct, "--seed", "1", "--count", "0", "--out", o]),
        &["--count 0"],
    );
    let b = format!("{}/experts/mountain_car/correct-reduced.json", env!("CARGO_MANIFEST_DIR"));
    let e = hfriq(&["distill", &b, "--min-margin", "1e300", "--out", o]);
    assert_eq!(e.status.code(), Some(1), "{}", stderr(&e));
    assert!(stderr(&e).contains("nothing written") && !stderr(&e).contains("panicked"), "{}", stderr(&e));
    assert!(!out.exists());
}

#[test]
fn a_flat_value_surface_is_drawn_with_one_honest_scale() {
    let dir = tempfile::tempdir().unwrap();
    let mut flat = base();
    for rule in flat["rules"].as_array_mut().unwrap() {
        rule["q"] = serde_json::json!(1234.5678);
    }
    let path = write_json(dir.path(), "flat.json", &flat);
    let svg = dir.path().join("v.svg");
    let o = hfriq(&["plot", "value", &path, "--out", svg.to_str().unwrap()]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = std::fs::read_to_string(&svg).unwrap();
    let labels: Vec<&str> = text.lines().map(str::trim).collect();
    assert!(
        labels.contains(&"1234.5") && !text.contains("NaN") && !text.contains("inf"),
        "colour bar of a flat surface"
    );
}

#[test]
fn table1_runs_from_any_folder() {
    let dir = tempfile::tempdir().unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_hfriq"))
        .current_dir(dir.path())
        .args(["experiment", "table1", "--seeds", "1", "--set", "episode.max_episodes=2", "--out", "t"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(std::fs::read_to_string(dir.path().join("t/runs.jsonl")).unwrap().lines().count(), 10);
}

#[test]
fn a_checkpoint_that_contradicts_itself_is_refused_with_the_file_named() {
    let dir = tempfile::tempdir().unwrap();
    let (run, original) = short_run(dir.path(), 3);
    let (r, path) = (run.to_str().unwrap(), run.join("checkpoint.json"));
    let edited = |change: &dyn Fn(&str) -> String| {
        std::fs::write(&path, change(&original)).unwrap();
        hfriq(&["train", "-q", "--resume", r, "--max-episodes", "5"])
    };
    let checkpoint = path.to_str().unwrap();
    let other_snapshot = |c: &str| {
        let at = c.find("\"snapshot\":[").unwrap() + "\"snapshot\":".len();
        let end = at + c[at..].find("]]").unwrap() + 2;
        format!("{}[[999,0.0]]{}", &c[..at], &c[end..])
    };
    refused(&edited(&other_snapshot), &[checkpoint, "trainer.snapshot"]);
    refused(&edited(&|c| c.replacen("\"alpha\":0.5", "\"alpha\":2.0", 1)), &[checkpoint, "params.update.alpha"]);
    refused(
        &edited(&|c| c.replacen("\"env\":\"mountain-car\"", "\"env\":\"moon\"", 1)),
        &[checkpoint, "env: unknown environment 'moon'"],
    );
    let o = edited(&|c| c.to_string());
    assert!(o.status.success(), "the checkpoint as written resumes: {}", stderr(&o));
    let mut empty = base();
    empty["rules"] = serde_json::json!([]);
    let empty = write_json(dir.path(), "empty.json", &empty);
    refused(&hfriq(&["evaluate", "--rules", &empty]), &[&empty, "holds no rules"]);
}

#[test]
fn an_output_is_never_the_input_and_flags_are_checked_as_they_are_read() {
    let dir = tempfile::tempdir().unwrap();
    let b = write_json(dir.path(), "base.json", &base());
    let before = std::fs::read(&b).unwrap();
    for command in
        [vec!["distill", &b, "--out", &b], vec!["plot", "policy", &b, "--out", &b], vec!["reduce", &b, "--out", &b]]
    {
        refused(&hfriq(&command), &["is the input file"]);
    }
    assert_eq!(std::fs::read(&b).unwrap(), before, "the input is as it was");
    let rules = dir.path().join("mine.rules");
    std::fs::copy(format!("{}/experts/mountain_car/partial.rules", env!("CARGO_MANIFEST_DIR")), &rules).unwrap();
    let r = rules.to_str().unwrap();
    let written = std::fs::read(&rules).unwrap();
    for command in [
        vec!["experts", "fragment", "--from", r, "--count", "2", "--out", r],
        vec!["experts", "random", "--from", r, "--out", r],
        vec!["experts", "check", r, "--fix", r],
        vec!["experts", "check", r, "--keep", r],
    ] {
        let flag = command[command.len() - 2];
        refused(&hfriq(&command), &[&format!("{flag} {r}: is the input file")]);
    }
    assert_eq!(std::fs::read(&rules).unwrap(), written, "the expert file is as it was");
    let csv = dir.path().join("r.csv");
    refused(&hfriq(&["report", &b, "--out", csv.to_str().unwrap()]), &["--out and --out's CSV both name"]);
    let correct = format!("{}/experts/mountain_car/correct.rules", env!("CARGO_MANIFEST_DIR"));
    let x = dir.path().join("x.rules");
    refused(
        &hfriq(&[
            "experts",
            "partial",
            "--from",
            &correct,
            "--count",
            "17",
            "--seed",
            "1",
            "--out",
            x.to_str().unwrap(),
        ]),
        &["--count 17", "holds 16 rules"],
    );
    for (args, part) in [
        (vec!["train", "--expert", &correct, "--q-init=NaN"], "NaN must be a finite number"),
        (vec!["experts", "check", &correct, "--tolerance=-1"], "'-1' must be a whole number"),
        (vec!["train", "--resume", "somewhere", "--set", "update.alpha=0.1"], "cannot be used with '--set"),
        (vec!["experiment", "compare", "--env", "gym-cart-pole", "--env", "gym-cart-pole"], "named twice"),
    ] {
        let o = hfriq(&args);
        assert_eq!(o.status.code(), Some(2), "{args:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(part), "{args:?}: {}", stderr(&o));
    }
    refused(&hfriq(&["show", &correct]), &["an expert rules file", "hfriq experts check"]);
    let params = dir.path().join("p.json");
    let text =
        String::from_utf8(hfriq(&["params"]).stdout).unwrap().replacen("\"alpha\": 0.5", "\"alpha\": \"0.5\"", 1);
    std::fs::write(&params, text).unwrap();
    let o = hfriq(&["params", "--params", params.to_str().unwrap()]);
    refused(&o, &["p.json:", "expected a number"]);
    assert!(!stderr(&o).contains("f64"), "{}", stderr(&o));
}

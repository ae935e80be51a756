//! Checkpoint and resume: a run killed mid-way (SIGKILL) or interrupted (SIGINT) and resumed
//! ends with the same rule base and episode log as an uninterrupted run.

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const RUN: [&str; 7] = ["train", "-q", "--preset", "paper-normalised", "--optimize", "--max-episodes", "25"];

fn start(out: &Path) -> Child {
    Command::new(env!("CARGO_BIN_EXE_hfriq"))
        .args(RUN)
        .args(["--checkpoint-every", "1", "--out", out.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap()
}

/// Wait until the checkpoint holds at least `episodes` episodes, while the run goes on.
fn wait_for_checkpoint(child: &mut Child, out: &Path, episodes: usize) {
    let deadline = Instant::now() + Duration::from_secs(120);
    loop {
        assert!(child.try_wait().unwrap().is_none(), "the run ended before it could be interrupted");
        if let Ok(text) = std::fs::read_to_string(out.join("checkpoint.json")) {
            let v: serde_json::Value = serde_json::from_str(&text).expect("checkpoints are never torn");
            if v["episodes"].as_array().unwrap().len() >= episodes {
                return;
            }
        }
        assert!(Instant::now() < deadline, "no checkpoint in time");
        std::thread::sleep(Duration::from_millis(5));
    }
}

fn resume_and_compare(part: &Path, whole: &Path) {
    let o = Command::new(env!("CARGO_BIN_EXE_hfriq"))
        .args(["train", "-q", "--resume", part.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for file in ["episodes.jsonl", "rules.json"] {
        assert_eq!(std::fs::read(part.join(file)).unwrap(), std::fs::read(whole.join(file)).unwrap(), "{file}");
    }
}

fn uninterrupted(dir: &Path) -> std::path::PathBuf {
    let whole = dir.join("whole");
    let o =
        Command::new(env!("CARGO_BIN_EXE_hfriq")).args(RUN).args(["--out", whole.to_str().unwrap()]).output().unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    whole
}

#[test]
fn a_killed_run_resumes_to_the_same_end() {
    let dir = tempfile::tempdir().unwrap();
    let whole = uninterrupted(dir.path());
    let part = dir.path().join("part");
    let mut child = start(&part);
    wait_for_checkpoint(&mut child, &part, 3);
    child.kill().unwrap(); // SIGKILL
    child.wait().unwrap();
    let log = std::fs::read_to_string(whole.join("episodes.jsonl")).unwrap();
    assert_eq!(log.lines().count(), 26);
    resume_and_compare(&part, &whole);
}

#[test]
fn sigint_writes_a_checkpoint_and_exits_130() {
    let dir = tempfile::tempdir().unwrap();
    let whole = uninterrupted(dir.path());
    let part = dir.path().join("part");
    let (log, saved) = (dir.path().join("interrupted.jsonl"), dir.path().join("interrupted.json"));
    let mut child = Command::new(env!("CARGO_BIN_EXE_hfriq"))
        .args(RUN)
        .args(["--checkpoint-every", "1", "--out", part.to_str().unwrap()])
        .args(["--jsonl", log.to_str().unwrap(), "--save", saved.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    wait_for_checkpoint(&mut child, &part, 2);
    let pid = child.id().to_string();
    assert!(Command::new("kill").args(["-INT", &pid]).status().unwrap().success());
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(130), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stderr).contains("--resume"));
    assert!(std::fs::read_to_string(&log).unwrap().lines().count() >= 2, "the log so far is written");
    assert!(std::fs::read_to_string(&saved).unwrap().contains("hfriq-rule-base"), "and the rule base");
    resume_and_compare(&part, &whole);
}

/// A checkpoint that disagrees with itself, or lacks the environment's random stream, is
/// refused with the field named (exit 2), not resumed to a wrong result.
#[test]
fn a_checkpoint_that_disagrees_with_itself_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    pendulum_run(&out, 6);
    let text = std::fs::read_to_string(out.join("checkpoint.json")).unwrap();
    let random_start = text.find("\"env_random\":{").unwrap();
    let random_end = random_start + text[random_start..].find('}').unwrap() + 1;
    let without_random = format!("{}\"env_random\":null{}", &text[..random_start], &text[random_end..]);
    for (tampered, field) in [
        (
            text.replace("\"trainer\":{\"seed\":0,\"episode\":6,", "\"trainer\":{\"seed\":0,\"episode\":1000000000,"),
            "trainer.episode",
        ),
        (
            text.replace("\"trainer\":{\"seed\":0,\"episode\":6,", "\"trainer\":{\"seed\":0,\"episode\":3,"),
            "trainer.episode",
        ),
        (text.replace("\"total_steps\":1200,", "\"total_steps\":1000,"), "trainer.total_steps"),
        (without_random, "env_random"),
        (without_last_episode(&text), "trainer.episode"),
        (text.replace("\"checkpoint_every\":null", "\"checkpoint_every\":0"), "checkpoint_every"),
    ] {
        assert_ne!(tampered, text, "the edit for {field} took");
        std::fs::write(out.join("checkpoint.json"), &tampered).unwrap();
        let o = Command::new(env!("CARGO_BIN_EXE_hfriq"))
            .args(["train", "-q", "--resume", out.to_str().unwrap()])
            .output()
            .unwrap();
        let stderr = String::from_utf8_lossy(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{field}: {stderr}");
        assert!(stderr.contains(field) && stderr.contains("checkpoint.json"), "{field}: {stderr}");
    }
}

/// A short Pendulum run into the run folder `out`, which it must finish (the preset `friq`,
/// which grows its base from the corners, so it needs new rule ids).
fn pendulum_run(out: &Path, episodes: usize) {
    let episodes = episodes.to_string();
    let o = Command::new(env!("CARGO_BIN_EXE_hfriq"))
        .args(["train", "-q", "--env", "gym-pendulum", "--preset", "friq", "--max-episodes", &episodes])
        .args(["--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// The checkpoint's text with its last recorded episode cut off (edited as text: its random
/// streams' 128-bit numbers do not survive a `serde_json::Value`).
fn without_last_episode(text: &str) -> String {
    let list = text.find("\"episodes\":[").unwrap();
    let last = list + text[list..].rfind(",{\"episode\":").unwrap();
    let end = last + text[last..].find('}').unwrap() + 1;
    format!("{}{}", &text[..last], &text[end..])
}

/// A rule base whose ids are used up cannot grow: the resumed run stops with an error naming
/// it, and the run's files stay as they were.
#[test]
fn exhausted_rule_ids_are_an_error_not_a_wrap() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    pendulum_run(&out, 3);
    let path = out.join("checkpoint.json");
    let text = std::fs::read_to_string(&path).unwrap();
    // The rule base is a string inside the checkpoint, its quotes escaped.
    let at = text.find("\\\"next_id\\\": ").unwrap() + "\\\"next_id\\\": ".len();
    let digits = text[at..].find(|c: char| !c.is_ascii_digit()).unwrap();
    std::fs::write(&path, format!("{}{}{}", &text[..at], u64::MAX, &text[at + digits..])).unwrap();
    let rules = std::fs::read(out.join("rules.json")).unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_hfriq"))
        .args(["train", "-q", "--resume", out.to_str().unwrap(), "--max-episodes", "400"])
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{stderr}");
    assert!(stderr.contains("rule ids are exhausted"), "{stderr}");
    assert_eq!(std::fs::read(out.join("rules.json")).unwrap(), rules, "no rule base with repeated ids");
}

/// Resuming honours what it can and refuses what it cannot: the run's own flags are refused,
/// more episodes are allowed, the checkpoint interval is kept, and --jsonl covers the whole run.
#[test]
fn resume_refuses_what_it_cannot_honour() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let train =
        |args: &[&str]| Command::new(env!("CARGO_BIN_EXE_hfriq")).args(["train", "-q"]).args(args).output().unwrap();
    let o = train(&["--max-episodes", "3", "--checkpoint-every", "1", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let refused = [
        &["--seed", "3"][..],
        &["--optimize"],
        &["--env", "gym-pendulum"],
        &["--max-steps", "10"],
        &["--q-init", "5"],
        &["--preset", "paper"],
        &["--params", "params.json"],
    ];
    for flag in refused {
        let o = train(&[&["--resume", out.to_str().unwrap()][..], flag].concat());
        assert_eq!(o.status.code(), Some(2), "{flag:?}");
        assert!(
            String::from_utf8_lossy(&o.stderr).contains(flag[0]),
            "{flag:?}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
    }
    let o = train(&["--resume", out.to_str().unwrap(), "--max-episodes", "2"]);
    assert_eq!(o.status.code(), Some(2), "fewer episodes than were run");
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("--max-episodes 2: the run in") && err.contains("has already run 3 episodes"), "{err}");
    let log = dir.path().join("all.jsonl");
    let o = train(&["--resume", out.to_str().unwrap(), "--max-episodes", "5", "--jsonl", log.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(std::fs::read_to_string(&log).unwrap().lines().count(), 6, "five episodes and the summary");
    let checkpoint = std::fs::read_to_string(out.join("checkpoint.json")).unwrap();
    assert!(checkpoint.contains("\"checkpoint_every\":1"), "the interval is kept");
    assert_eq!(std::fs::read_to_string(out.join("episodes.jsonl")).unwrap().lines().count(), 6);
    // A checkpoint edited to name another environment disagrees with the rule base it holds.
    let edited = checkpoint.replacen("\"env\":\"mountain-car\"", "\"env\":\"gym-mountain-car\"", 1);
    assert_ne!(edited, checkpoint);
    std::fs::write(out.join("checkpoint.json"), edited).unwrap();
    let o = train(&["--resume", out.to_str().unwrap(), "--max-episodes", "6"]);
    assert_eq!(o.status.code(), Some(2));
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(err.contains("env") && err.contains("made for 'mountain-car'"), "{err}");
}

/// A run folder holds one run at a time: while another process holds its lock, a second
/// `train --out` or `--resume` into it is refused before it starts.
#[test]
fn a_folder_in_use_is_refused() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let train =
        |args: &[&str]| Command::new(env!("CARGO_BIN_EXE_hfriq")).args(["train", "-q"]).args(args).output().unwrap();
    let o = train(&["--max-episodes", "1", "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let held = std::fs::OpenOptions::new().write(true).open(out.join(".hfriq.lock")).unwrap();
    held.try_lock().unwrap();
    for args in [vec!["--out", out.to_str().unwrap(), "--force"], vec!["--resume", out.to_str().unwrap()]] {
        let o = train(&[&["--max-episodes", "2"][..], &args].concat());
        assert_eq!(o.status.code(), Some(2), "{args:?}");
        assert!(String::from_utf8_lossy(&o.stderr).contains("another hfriq is running"), "{args:?}");
    }
    drop(held);
    let o = train(&["--max-episodes", "2", "--resume", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// `--report` on a resumed run writes the report of the run's expert rules; a run without
/// them is refused before it resumes.
#[test]
fn a_resumed_run_writes_the_report_asked_for() {
    let dir = tempfile::tempdir().unwrap();
    let (with, without) = (dir.path().join("with"), dir.path().join("without"));
    let train =
        |args: &[&str]| Command::new(env!("CARGO_BIN_EXE_hfriq")).args(["train", "-q"]).args(args).output().unwrap();
    let expert = ["--expert", "experts/mountain_car/fragment.rules"];
    let o = train(&[&expert[..], &["--max-episodes", "2", "--out", with.to_str().unwrap()]].concat());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let report = dir.path().join("r.md");
    let o = train(&["--resume", with.to_str().unwrap(), "--max-episodes", "3", "--report", report.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = std::fs::read_to_string(&report).unwrap();
    assert!(text.contains(&format!("Expert validation report: the run in {}", with.display())), "{text}");
    assert!(text.contains("of 10 expert rules confirmed"), "{text}");
    let o = train(&["--max-episodes", "1", "--out", without.to_str().unwrap()]);
    assert!(o.status.success());
    let o =
        train(&["--resume", without.to_str().unwrap(), "--max-episodes", "2", "--report", report.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no expert rules"), "{}", String::from_utf8_lossy(&o.stderr));
    let o = train(&["--max-episodes", "1", "--report", report.to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2), "a report with no expert rules");
}

/// A signal inside a long episode is honoured at the next step: the run ends with exit 130
/// and a checkpoint of where it stood before the episode.
#[test]
fn sigint_inside_a_long_episode_ends_it() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("long");
    let report = dir.path().join("report.md");
    // One expert rule that does not solve the task: the episode goes on.
    let expert = dir.path().join("one.rules");
    std::fs::write(&expert, "if position is -0.5 and velocity is 0.0 then force is 0\n").unwrap();
    let mut child = Command::new(env!("CARGO_BIN_EXE_hfriq"))
        .args(["train", "-q", "--preset", "paper", "--max-steps", "1000000000", "--max-episodes", "2"])
        .args(["--out", out.to_str().unwrap(), "--report", report.to_str().unwrap()])
        .args(["--expert", expert.to_str().unwrap()])
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    std::thread::sleep(Duration::from_millis(300));
    assert!(child.try_wait().unwrap().is_none(), "a billion steps are still running");
    assert!(Command::new("kill").args(["-INT", &child.id().to_string()]).status().unwrap().success());
    let deadline = Instant::now() + Duration::from_secs(30);
    while child.try_wait().unwrap().is_none() {
        assert!(Instant::now() < deadline, "the signal was not honoured inside the episode");
        std::thread::sleep(Duration::from_millis(10));
    }
    let out_put = child.wait_with_output().unwrap();
    assert_eq!(out_put.status.code(), Some(130), "{}", String::from_utf8_lossy(&out_put.stderr));
    let checkpoint = std::fs::read_to_string(out.join("checkpoint.json")).unwrap();
    assert!(checkpoint.contains("\"trainer\":{\"seed\":0,\"episode\":0,"), "the state before the episode");
    let report = std::fs::read_to_string(&report).unwrap();
    assert!(report.contains("Expert validation report"), "what was asked for is written on an interrupt too");
}

/// A temporary checkpoint that a `kill -9` left in the folder is removed when the run resumes.
#[test]
fn a_resume_removes_what_a_killed_write_left() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("run");
    let o = Command::new(env!("CARGO_BIN_EXE_hfriq"))
        .args(["train", "-q", "--max-episodes", "2", "--out", out.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success());
    // No process has pid 4194305 (above Linux's largest).
    let stale: Vec<_> = ["checkpoint.json", "rules.json", "episodes.jsonl"]
        .iter()
        .map(|f| out.join(format!(".{f}.tmp-4194305")))
        .collect();
    for file in &stale {
        std::fs::write(file, b"{\"format\": \"hfriq-checkpoint\"").unwrap();
    }
    let o = Command::new(env!("CARGO_BIN_EXE_hfriq"))
        .args(["train", "-q", "--resume", out.to_str().unwrap(), "--max-episodes", "3"])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for file in &stale {
        assert!(!file.exists(), "{} is gone", file.display());
    }
}

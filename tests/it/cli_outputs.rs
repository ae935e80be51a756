//! Where the command line's output goes when it is not a plain file: a closed pipe ends a
//! command quietly, a full disk is exit 1 with one line, and a FIFO or a device is written
//! through, never replaced by a regular file.

use std::io::Read;
use std::process::{Command, Stdio};

fn hfriq() -> Command {
    Command::new(env!("CARGO_BIN_EXE_hfriq"))
}

fn base() -> String {
    format!("{}/experts/mountain_car/correct-reduced.json", env!("CARGO_MANIFEST_DIR"))
}

#[test]
fn a_closed_pipe_ends_a_command_quietly() {
    let base = base();
    let cases = [
        vec!["show", base.as_str()],
        vec!["params"],
        vec!["env", "list"],
        vec!["train", "--max-episodes", "3"],
        vec!["train", "-q", "--max-episodes", "3", "--jsonl", "-"],
    ];
    for args in cases {
        let mut child = hfriq().args(&args).stdout(Stdio::piped()).stderr(Stdio::piped()).spawn().unwrap();
        drop(child.stdout.take()); // the reader is gone before the first line
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(!stderr.contains("panicked"), "{args:?}: {stderr}");
        assert_eq!(out.status.code(), Some(0), "{args:?}: {stderr}");
    }
}

#[test]
fn a_full_disk_is_exit_1_with_one_line() {
    let full = || std::fs::OpenOptions::new().write(true).open("/dev/full").unwrap();
    for args in [
        vec!["params"],
        vec!["show", &base()],
        vec!["experiment", "plan", "table1", "--seeds", "1"],
        vec!["--help"],
        vec!["--version"],
    ] {
        let out = hfriq().current_dir(env!("CARGO_MANIFEST_DIR")).args(&args).stdout(full()).output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {stderr}");
        assert!(!stderr.contains("panicked") && stderr.trim().lines().count() == 1, "{args:?}: {stderr}");
        assert!(stderr.contains("No space left on device"), "{stderr}");
    }
    let out = hfriq().args(["train", "-q", "--max-episodes", "2", "--jsonl", "/dev/full"]).output().unwrap();
    assert_eq!(out.status.code(), Some(1), "{}", String::from_utf8_lossy(&out.stderr));
}

#[test]
fn a_fifo_and_a_device_are_written_through_not_replaced() {
    let dir = tempfile::tempdir().unwrap();
    let fifo = dir.path().join("episodes");
    assert!(Command::new("mkfifo").arg(&fifo).status().unwrap().success());
    let (sent, received) = std::sync::mpsc::channel();
    {
        let fifo = fifo.clone();
        std::thread::spawn(move || {
            let mut text = String::new();
            std::fs::File::open(&fifo).unwrap().read_to_string(&mut text).unwrap();
            let _ = sent.send(text);
        });
    }
    let out = hfriq().args(["train", "-q", "--max-episodes", "3", "--jsonl", fifo.to_str().unwrap()]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    // A FIFO replaced by a file leaves its reader waiting for ever: that is a failure here.
    let text = received.recv_timeout(std::time::Duration::from_secs(20)).expect("the FIFO's reader got nothing");
    assert_eq!(text.lines().count(), 4, "three episodes and the summary");
    assert!(!std::fs::metadata(&fifo).unwrap().is_file(), "the FIFO is still a FIFO");
    let out = hfriq().args(["train", "-q", "--max-episodes", "2", "--save", "/dev/null"]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(!std::fs::metadata("/dev/null").unwrap().is_file(), "/dev/null is still a device");
}

#[test]
fn an_output_into_a_missing_folder_fails_before_the_run() {
    for flag in ["--save", "--jsonl", "--report"] {
        let mut args = vec!["train", "--max-episodes", "5", flag, "no/such/folder/out"];
        if flag == "--report" {
            args.extend(["--expert", "experts/mountain_car/distilled.rules"]);
        }
        let out = hfriq().current_dir(env!("CARGO_MANIFEST_DIR")).args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{flag}");
        assert!(
            String::from_utf8_lossy(&out.stderr)
                .contains("no/such/folder/out: the folder no/such/folder does not exist")
        );
        assert!(out.stdout.is_empty(), "{flag}: no episode ran");
    }
}

#[test]
fn a_byte_order_mark_is_not_part_of_an_expert_or_parameter_file_and_a_missing_file_has_no_line() {
    let dir = tempfile::tempdir().unwrap();
    let file = dir.path().join("bom.rules");
    std::fs::write(&file, b"\xEF\xBB\xBFif position is -0.475 and velocity is 0.014 then force is 1\n").unwrap();
    let out = hfriq().args(["evaluate", "--expert", file.to_str().unwrap()]).output().unwrap();
    assert!(String::from_utf8_lossy(&out.stdout).contains("greedy episode with 11 rules"), "{out:?}");
    // The same for a parameter file.
    let params = hfriq().args(["params"]).output().unwrap().stdout;
    let file = dir.path().join("bom.json");
    std::fs::write(&file, [b"\xEF\xBB\xBF".as_slice(), &params].concat()).unwrap();
    let out =
        hfriq().args(["train", "-q", "--max-episodes", "1", "--params", file.to_str().unwrap()]).output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let out = hfriq().args(["train", "--expert", "nope.rules"]).output().unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr.contains("nope.rules: No such file") && !stderr.contains(":0:0"), "{stderr}");
}

//! A corpus of malformed inputs, each rejected with exit 2 and a message naming the file and
//! the line, never a panic.

use std::process::Command;

fn good_rule_base() -> String {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("rb.json");
    let o = Command::new(env!("CARGO_BIN_EXE_hfriq"))
        .args(["train", "-q", "--max-episodes", "2", "--save", path.to_str().unwrap()])
        .output()
        .unwrap();
    assert!(o.status.success());
    std::fs::read_to_string(path).unwrap()
}

/// Write `bytes`, run `args` with the file's path appended (or substituted for `{}`), and check
/// the rejection names `path:<line>`.
fn rejects(name: &str, bytes: &[u8], args: &[&str], line: usize) {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join(name);
    std::fs::write(&path, bytes).unwrap();
    let p = path.to_str().unwrap();
    let args: Vec<&str> = args.iter().map(|a| if *a == "{}" { p } else { a }).collect();
    let o = Command::new(env!("CARGO_BIN_EXE_hfriq")).args(&args).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{name}: {err}");
    assert!(!err.contains("panicked"), "{name}: {err}");
    assert!(err.contains(&format!("{p}:{line}:")), "{name}: expected {p}:{line}: in {err}");
    assert_eq!(err.lines().count(), 1, "{name}: {err}");
}

#[test]
fn malformed_rule_base_files() {
    let good = good_rule_base();
    let show = ["show", "{}"];
    let lines = good.lines().count();
    rejects("truncated.json", &good.as_bytes()[..good.len() / 2], &show, good[..good.len() / 2].lines().count());
    let q_line = good.lines().position(|l| l.contains("\"q\":")).unwrap() + 1;
    rejects("wrong_type.json", good.replacen("\"q\": 0.0", "\"q\": \"zero\"", 1).as_bytes(), &show, q_line);
    rejects("nan_as_text.json", good.replacen("\"q\": 0.0", "\"q\": NaN", 1).as_bytes(), &show, q_line);
    rejects(
        "unknown_field.json",
        good.replacen("\"q\": 0.0", "\"q\": 0.0, \"colour\": 1", 1).as_bytes(),
        &show,
        q_line,
    );
    rejects("empty.json", b"", &show, 1);
    rejects("blank.json", b"\n\n  \n", &show, 3);
    rejects("binary.json", &[0x7b, 0x0a, 0xff, 0xfe, 0x00, 0x9c], &show, 2);
    let huge =
        format!("{{\"format\": \"hfriq-rule-base\", \"version\": 1, \"dimensions\": [{}]}}", "1,".repeat(500_000));
    rejects("huge_line.json", huge.as_bytes(), &show, 1);
    assert!(lines > 10);
}

#[test]
fn malformed_expert_files() {
    let train = ["train", "-q", "--expert", "{}"];
    let ok = "if position is -0.475 and velocity is 0.014 then force is 1\n";
    rejects("truncated.rules", format!("{ok}if position is -0.475 and vel").as_bytes(), &train, 2);
    rejects(
        "wrong_type.rules",
        format!("{ok}if position is fast and velocity is 0 then force is 1\n").as_bytes(),
        &train,
        2,
    );
    rejects("nan.rules", b"if position is NaN and velocity is 0 then force is 1\n", &train, 1);
    rejects("out_of_range.rules", b"# ok\n\nif position is 0.885 and velocity is 0 then force is 1\n", &train, 3);
    rejects("unknown_dimension.rules", b"if height is 1 and velocity is 0 then force is 1\n", &train, 1);
    rejects("empty.rules", b"", &train, 1);
    rejects("comments_only.rules", b"# nothing\n# here\n", &train, 2);
    rejects("binary.rules", &[0x69, 0x66, 0x0a, 0xff, 0xfe, 0x00], &train, 2);
    rejects("huge_line.rules", format!("{ok}if {}", "position ".repeat(100_000)).as_bytes(), &train, 2);
    // A NUL or a terminal escape in the file is quoted escaped, not written to the terminal.
    rejects("control.rules", b"if \x1b[31mRED\0 is 1 and velocity is 0 then force is 1\n", &train, 1);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("control.rules");
    std::fs::write(&path, b"if \x1b[31mRED\0 is 1 and velocity is 0 then force is 1\n").unwrap();
    let o = Command::new(env!("CARGO_BIN_EXE_hfriq")).args(["train", "-q", "--expert"]).arg(&path).output().unwrap();
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(!err.contains('\u{1b}') && !err.contains('\0') && err.contains("\\u{1b}[31mRED\\0"), "{err}");
}

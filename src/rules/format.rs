//! The rule-base file: JSON, self-describing and versioned.
//!
//! ```json
//! {
//!   "format": "hfriq-rule-base",
//!   "version": 1,
//!   "dimensions": [{"name": "position", "lo": -1.5, "hi": 0.5, "terms": [{"name": "LEFT8", "value": -1.5}]}],
//!   "next_id": 111,
//!   "rules": [{"id": 1, "kind": "corner", "antecedent": [-1.5, -0.07, -1.0], "q": 0.0}]
//! }
//! ```
//! Numbers are written with round-trip precision; unknown fields are rejected.

use super::{Dimension, ExpertAdvice, MergeRecord, Rule, RuleBase, RuleError, TaughtExpert};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The value of the `format` field.
pub const FORMAT_NAME: &str = "hfriq-rule-base";
/// The version this build writes and reads.
pub const FORMAT_VERSION: u32 = 1;

#[derive(Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
struct RuleBaseFile {
    format: String,
    version: u32,
    /// The environment the rule base was made for.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    env: Option<String>,
    /// The named parameter preset it was learned with.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    preset: Option<String>,
    dimensions: Vec<Dimension>,
    next_id: u64,
    rules: Vec<Rule>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    merges: Vec<MergeRecord>,
    /// Expert rules taught to the rules rather than added.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    taught: Vec<TaughtExpert>,
    /// How the taught experts speak in the greedy choice, when they are advice.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    advice: Option<ExpertAdvice>,
    /// Merges of learned rules, counted.
    #[serde(default, skip_serializing_if = "is_zero")]
    other_merges: u64,
}

fn is_zero(n: &u64) -> bool {
    *n == 0
}

/// The rule base as pretty JSON text.
pub fn rule_base_to_json(base: &RuleBase) -> String {
    let file = RuleBaseFile {
        format: FORMAT_NAME.into(),
        version: FORMAT_VERSION,
        env: base.env().map(str::to_string),
        preset: base.preset().map(str::to_string),
        dimensions: base.dimensions().to_vec(),
        next_id: base.next_id(),
        rules: base.rules(),
        merges: base.merges().to_vec(),
        taught: base.taught().to_vec(),
        advice: base.advice().cloned(),
        other_merges: base.other_merges(),
    };
    // Serialising plain data with finite numbers cannot fail.
    let mut text = serde_json::to_string_pretty(&file).unwrap_or_default();
    text.push('\n');
    text
}

/// The one entry of a zipped rule base.
pub const ZIP_ENTRY: &str = "rules.json";

/// Whether `path` names a zipped rule base (`.zip`, as stable-baselines3 users save models).
fn is_zip_path(path: &Path) -> bool {
    path.extension().is_some_and(|e| e.eq_ignore_ascii_case("zip"))
}

/// `json` as a zip archive of the one entry [`ZIP_ENTRY`], with a fixed timestamp, so the
/// same rule base gives the same bytes.
fn zipped(json: &[u8]) -> Result<Vec<u8>, zip::result::ZipError> {
    use std::io::Write;
    let mut writer = zip::ZipWriter::new(std::io::Cursor::new(Vec::new()));
    let options = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default());
    writer.start_file(ZIP_ENTRY, options)?;
    writer.write_all(json)?;
    Ok(writer.finish()?.into_inner())
}

/// Save atomically to `path`: JSON, or a zip archive holding it as [`ZIP_ENTRY`] when the
/// name ends in `.zip`.
///
/// # Errors
/// [`RuleError::Io`] when the file cannot be written.
pub fn save_rule_base(base: &RuleBase, path: &Path) -> Result<(), RuleError> {
    let json = rule_base_to_json(base);
    let io = |source| RuleError::Io { path: path.to_path_buf(), source };
    let bytes = if is_zip_path(path) {
        zipped(json.as_bytes()).map_err(|e| io(std::io::Error::other(e.to_string())))?
    } else {
        json.into_bytes()
    };
    crate::atomic::write_atomic(path, &bytes).map_err(io)
}

/// Load a rule base from `path`: JSON, or a zip archive holding it as [`ZIP_ENTRY`] (told by
/// its first bytes, whatever the name).
///
/// # Errors
/// [`RuleError::Io`] when it cannot be read, [`RuleError::Syntax`] with line and column when
/// it is not valid JSON of this format, [`RuleError::Content`] naming the field when a value is
/// wrong (foreign format, unsupported version, a rule outside its ranges, a duplicate id, …),
/// or naming [`ZIP_ENTRY`] for an archive without it.
pub fn load_rule_base(path: &Path) -> Result<RuleBase, RuleError> {
    let bytes = crate::read_bounded(path).map_err(|source| RuleError::Io { path: path.to_path_buf(), source })?;
    if !bytes.starts_with(b"PK\x03\x04") {
        return read_rule_base(&bytes, path);
    }
    let content = |reason: String| RuleError::Content { path: path.to_path_buf(), field: ZIP_ENTRY.into(), reason };
    let mut archive = zip::ZipArchive::new(std::io::Cursor::new(bytes)).map_err(|e| content(e.to_string()))?;
    let entry = archive.by_name(ZIP_ENTRY).map_err(|e| content(format!("the archive has no {ZIP_ENTRY}: {e}")))?;
    // The entry is read within the bound of every input, however far it would inflate.
    let json = crate::input::read_stream_bounded(entry).map_err(|e| content(e.to_string()))?;
    read_rule_base(&json, path)
}

/// [`load_rule_base`] of a base to learn or conclude from, which needs at least one rule:
/// every command that takes a rule base but `show` reads it so.
///
/// # Errors
/// As [`load_rule_base`], and [`RuleError::Content`] naming `rules` for a base without rules.
pub fn load_rule_base_with_rules(path: &Path) -> Result<RuleBase, RuleError> {
    let base = load_rule_base(path)?;
    if base.is_empty() {
        return Err(RuleError::Content {
            path: path.to_path_buf(),
            field: "rules".into(),
            reason: "the rule base holds no rules".into(),
        });
    }
    Ok(base)
}

/// Parse the bytes of a rule-base file; `path` names the source in errors.
///
/// # Errors
/// As [`load_rule_base`], and [`RuleError::Syntax`] at the first byte that is not UTF-8.
pub fn read_rule_base(bytes: &[u8], path: &Path) -> Result<RuleBase, RuleError> {
    let text = super::utf8_text(bytes).map_err(|(line, column)| RuleError::Syntax {
        path: path.to_path_buf(),
        line,
        column,
        message: "the file is not UTF-8 text".into(),
    })?;
    parse_rule_base(text, path)
}

/// Parse rule-base JSON text; `path` names the source in errors.
///
/// # Errors
/// As [`load_rule_base`].
pub fn parse_rule_base(text: &str, path: &Path) -> Result<RuleBase, RuleError> {
    let content =
        |field: &str, reason: String| RuleError::Content { path: path.to_path_buf(), field: field.to_string(), reason };
    if text.trim().is_empty() {
        let line = text.lines().count().max(1);
        return Err(RuleError::Syntax {
            path: path.to_path_buf(),
            line,
            column: 1,
            message: "the file is empty".into(),
        });
    }
    // Look at the header first, so a foreign or newer file is named as such rather than
    // failing on some field deep inside.
    if let Ok(serde_json::Value::Object(map)) = serde_json::from_str::<serde_json::Value>(text) {
        match map.get("format").and_then(|v| v.as_str()) {
            Some(FORMAT_NAME) => {}
            Some(other) => {
                return Err(content("format", format!("'{other}' is not '{FORMAT_NAME}'")));
            }
            None => {
                return Err(content("format", format!("missing; this is not an {FORMAT_NAME} file")));
            }
        }
        match map.get("version").and_then(|v| v.as_u64()) {
            Some(v) if v == u64::from(FORMAT_VERSION) => {}
            Some(v) => {
                return Err(content(
                    "version",
                    format!("version {v} is not supported (this build reads {FORMAT_VERSION})"),
                ));
            }
            None => return Err(content("version", "missing or not a whole number".into())),
        }
    }
    // serde_json counts a column of 0 at the start of a line; files count from 1.
    let file: RuleBaseFile = serde_json::from_str(text).map_err(|e| RuleError::Syntax {
        path: path.to_path_buf(),
        line: e.line().max(1),
        column: e.column().max(1),
        message: e.to_string().split(" at line ").next().unwrap_or_default().to_string(),
    })?;
    let mut base = RuleBase::from_rules(file.dimensions, file.rules, file.next_id).map_err(|e| match e {
        RuleError::Invalid { field, reason } => RuleError::Content { path: path.to_path_buf(), field, reason },
        other => other,
    })?;
    for (i, m) in file.merges.iter().enumerate() {
        let beyond = m.survivor.0 >= file.next_id || m.absorbed.id.0 >= file.next_id;
        let q_finite = m.absorbed.q.is_finite() && m.absorbed.injected_q.is_none_or(f64::is_finite);
        if beyond || !q_finite {
            return Err(content(
                &format!("merges[{i}]"),
                format!("names a rule beyond next_id {} or holds a value that is not finite", file.next_id),
            ));
        }
        // A merge joins two rules, and the one absorbed is gone from the base.
        if m.survivor == m.absorbed.id {
            return Err(content(&format!("merges[{i}]"), format!("merges rule id {} into itself", m.survivor.0)));
        }
        if base.index_of(m.absorbed.id).is_some() {
            return Err(content(
                &format!("merges[{i}].absorbed.id"),
                format!("{} is a rule of the base, not one a merge took away", m.absorbed.id.0),
            ));
        }
        // The report reads the absorbed rule's points as the base's: of its length, in its ranges.
        let points = std::iter::once(("antecedent", &m.absorbed.antecedent))
            .chain(m.absorbed.injected.as_ref().map(|p| ("injected", p)));
        for (name, point) in points {
            base.check_point(&format!("merges[{i}].absorbed.{name}"), point).map_err(|e| match e {
                RuleError::Invalid { field, reason } => RuleError::Content { path: path.to_path_buf(), field, reason },
                other => other,
            })?;
        }
    }
    for (i, t) in file.taught.iter().enumerate() {
        if let Some(j) = t.start.iter().position(|(a, v)| !a.is_finite() || !v.is_finite()) {
            return Err(content(&format!("taught[{i}].start[{j}]"), "an action or value that is not finite".into()));
        }
        if t.id.0 >= file.next_id || !t.q.is_finite() {
            return Err(content(
                &format!("taught[{i}]"),
                format!("names an id beyond next_id {} or holds a value that is not finite", file.next_id),
            ));
        }
        base.check_point(&format!("taught[{i}].antecedent"), &t.antecedent).map_err(|e| match e {
            RuleError::Invalid { field, reason } => RuleError::Content { path: path.to_path_buf(), field, reason },
            other => other,
        })?;
    }
    if let Some(problem) = file.advice.as_ref().and_then(|a| a.problem(base.dimensions().len().saturating_sub(1))) {
        return Err(content("advice", problem));
    }
    base.set_merges(file.merges);
    base.set_taught(file.taught);
    base.set_advice(file.advice);
    base.set_other_merges(file.other_merges);
    base.set_env(file.env);
    base.set_preset(file.preset);
    Ok(base)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rules::RuleKind;

    fn base() -> RuleBase {
        let dims =
            vec![Dimension::new("x", -1.0, 1.0).with_terms(&["L", "R"], &[-1.0, 1.0]), Dimension::new("a", -1.0, 1.0)];
        let mut b = RuleBase::with_corners(dims).unwrap();
        b.push(RuleKind::Expert, &[0.1, 1.0], 1.0 / 3.0, Some(vec![0.2, 1.0])).unwrap();
        b
    }

    #[test]
    fn round_trip_is_identical() {
        let mut b = base();
        for preset in [None, Some("friq-dense".to_string())] {
            b.set_preset(preset.clone());
            let text = rule_base_to_json(&b);
            assert_eq!(text.contains("\"preset\""), preset.is_some());
            let back = parse_rule_base(&text, Path::new("t.json")).unwrap();
            assert_eq!(back, b);
            assert_eq!(back.preset(), preset.as_deref());
            assert_eq!(rule_base_to_json(&back), text);
        }
    }

    #[test]
    fn errors_name_the_place() {
        let p = Path::new("bad.json");
        let e =
            parse_rule_base("{\"format\": \"hfriq-rule-base\", \"version\": 1,\n \"dimensions\": 3", p).unwrap_err();
        assert!(matches!(e, RuleError::Syntax { line: 2, .. }), "{e}");
        let e = parse_rule_base("{\"format\": \"other\"}", p).unwrap_err();
        assert!(e.to_string().contains("format"), "{e}");
        let e = parse_rule_base("{\"format\": \"hfriq-rule-base\", \"version\": 9}", p).unwrap_err();
        assert!(e.to_string().contains("version 9"), "{e}");
        let text = rule_base_to_json(&base()).replace("0.1,", "7.0,");
        let e = parse_rule_base(&text, p).unwrap_err();
        assert!(e.to_string().contains("rules[4].antecedent[0]"), "{e}");
        assert!(parse_rule_base("", p).unwrap_err().to_string().contains("empty"));
    }

    #[test]
    fn a_zip_name_saves_an_archive_that_loads_as_the_json() {
        let dir = tempfile::tempdir().unwrap();
        let (json, zip) = (dir.path().join("m.json"), dir.path().join("m.zip"));
        let b = base();
        save_rule_base(&b, &json).unwrap();
        save_rule_base(&b, &zip).unwrap();
        let bytes = std::fs::read(&zip).unwrap();
        assert!(bytes.starts_with(b"PK\x03\x04"), "a zip archive");
        assert_eq!(load_rule_base(&zip).unwrap(), load_rule_base(&json).unwrap());
        save_rule_base(&b, &zip).unwrap();
        assert_eq!(std::fs::read(&zip).unwrap(), bytes, "the same bytes again");
        // An archive without the entry is named as such.
        let other = dir.path().join("other.zip");
        let mut writer = zip::ZipWriter::new(std::fs::File::create(&other).unwrap());
        writer.start_file("x.txt", zip::write::SimpleFileOptions::default()).unwrap();
        writer.finish().unwrap();
        let e = load_rule_base(&other).unwrap_err().to_string();
        assert!(e.contains("other.zip") && e.contains("rules.json"), "{e}");
    }

    #[test]
    fn advice_round_trips_and_a_bad_one_is_refused_by_name() {
        let mut b = base();
        b.record_taught(&[0.5, -1.0], 10.0, Vec::new()).unwrap();
        b.set_advice(Some(ExpertAdvice { bonus: 12.5, widths: vec![0.25] }));
        let text = rule_base_to_json(&b);
        let back = parse_rule_base(&text, Path::new("t.json")).unwrap();
        assert_eq!(back.advice(), b.advice());
        for (good, bad, says) in [("12.5", "-1.0", "bonus -1"), ("0.25", "0.0", "width 0")] {
            let broken = text.replace(good, bad);
            assert_ne!(broken, text);
            let e = parse_rule_base(&broken, Path::new("t.json")).unwrap_err().to_string();
            assert!(e.contains("t.json") && e.contains("advice") && e.contains(says), "{e}");
        }
    }

    #[test]
    fn taught_experts_round_trip_and_are_checked() {
        let mut b = base();
        let id = b.record_taught(&[0.5, -1.0], 10.0, vec![(-1.0, 10.0), (1.0, 7.25)]).unwrap();
        assert_eq!(id.0 + 1, b.next_id(), "a fresh id");
        assert!(b.record_taught(&[0.5, 1.0], 10.0, vec![(1.0, f64::NAN)]).is_err(), "a start value that is not finite");
        let text = rule_base_to_json(&b);
        let back = parse_rule_base(&text, Path::new("t.json")).unwrap();
        assert_eq!(back.taught(), b.taught());
        let outside = text.replace("0.5,\n        -1.0", "5.0,\n        -1.0");
        assert_ne!(outside, text);
        let e = parse_rule_base(&outside, Path::new("t.json")).unwrap_err().to_string();
        assert!(e.contains("taught[0].antecedent[0]"), "{e}");
        let beyond = text.replace(&format!("\"id\": {}", id.0), "\"id\": 99");
        let e = parse_rule_base(&beyond, Path::new("t.json")).unwrap_err().to_string();
        assert!(e.contains("taught[0]") && e.contains("next_id"), "{e}");
    }

    #[test]
    fn a_merge_record_is_checked_as_a_rule_of_the_base() {
        use crate::rules::{MergeRecord, RuleId};
        let mut b = base();
        let mut absorbed = b.rule(4);
        absorbed.id = RuleId(0);
        let record = |absorbed: crate::rules::Rule| MergeRecord { episode: 1, step: 1, survivor: RuleId(1), absorbed };
        b.set_merges(vec![record(absorbed.clone())]);
        assert!(parse_rule_base(&rule_base_to_json(&b), Path::new("m.json")).is_ok());
        for (field, antecedent, injected) in [
            ("merges[0].absorbed.antecedent", vec![0.1], Some(vec![0.2, 1.0])),
            ("merges[0].absorbed.injected[0]", vec![0.1, 1.0], Some(vec![5.0, 1.0])),
        ] {
            let mut bad = absorbed.clone();
            (bad.antecedent, bad.injected) = (antecedent, injected);
            b.set_merges(vec![record(bad)]);
            let e = parse_rule_base(&rule_base_to_json(&b), Path::new("m.json")).unwrap_err();
            assert!(e.to_string().contains(field), "{e}");
        }
        let mut live = absorbed.clone();
        live.id = b.id(4);
        b.set_merges(vec![record(live)]);
        let e = parse_rule_base(&rule_base_to_json(&b), Path::new("m.json")).unwrap_err().to_string();
        assert!(e.contains("merges[0].absorbed.id") && e.contains("is a rule of the base"), "{e}");
        let mut itself = absorbed;
        itself.id = RuleId(1);
        b.set_merges(vec![record(itself)]);
        let e = parse_rule_base(&rule_base_to_json(&b), Path::new("m.json")).unwrap_err().to_string();
        assert!(e.contains("merges[0]: merges rule id 1 into itself"), "{e}");
    }
}

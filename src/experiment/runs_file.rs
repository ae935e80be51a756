//! `runs.jsonl`, an experiment's finished runs: read, appended as runs finish, and the
//! output folder made ready so that an interrupted experiment goes on where it stopped.

use super::curves::{COMPARISON_CURVES, LEARNING_CURVES, naming};
use super::{ExperimentError, Manifest, RunResult};
use std::path::Path;

/// Read `runs.jsonl`.
///
/// # Errors
/// [`ExperimentError::File`] or [`ExperimentError::Line`] naming the line that is not a run.
pub fn read_runs(path: &Path) -> Result<Vec<RunResult>, ExperimentError> {
    // An edited line whose counts disagree would be tabulated as it stands.
    read_jsonl_checked(path, inconsistency)
}

/// What in a run's line contradicts the rest of it, if anything.
fn inconsistency(run: &RunResult) -> Option<String> {
    let s = &run.summary;
    if s.episodes != run.steps.len() {
        return Some(format!("episodes: {} against {} episodes in steps", s.episodes, run.steps.len()));
    }
    if !run.rewards.is_empty() && run.rewards.len() != run.steps.len() {
        return Some(format!("rewards: {} episodes against {} in steps", run.rewards.len(), run.steps.len()));
    }
    if s.total_steps != run.steps.iter().sum::<usize>() {
        return Some(format!("total_steps: {} is not the sum of steps", s.total_steps));
    }
    if run.stable_from > s.episodes {
        return Some(format!("stable_from: {} is after the last of {} episodes", run.stable_from, s.episodes));
    }
    None
}

/// Read a JSONL file of `T`, one per non-blank line (runs, or a plan's run specs).
///
/// # Errors
/// [`ExperimentError::File`] or [`ExperimentError::Line`] naming the line that is not a `T`.
pub fn read_jsonl<T: serde::de::DeserializeOwned>(path: &Path) -> Result<Vec<T>, ExperimentError> {
    read_jsonl_checked(path, |_: &T| None)
}

/// [`read_jsonl`], each `T` judged by `check` as well (what is wrong with it, if anything).
///
/// # Errors
/// As [`read_jsonl`], and [`ExperimentError::Line`] naming the first line `check` refuses.
pub fn read_jsonl_checked<T: serde::de::DeserializeOwned>(
    path: &Path,
    check: impl Fn(&T) -> Option<String>,
) -> Result<Vec<T>, ExperimentError> {
    Ok(read_jsonl_numbered(path, check)?.into_iter().map(|(_, item)| item).collect())
}

/// [`read_jsonl_checked`], each item with its line number (from 1).
///
/// # Errors
/// As [`read_jsonl_checked`].
pub fn read_jsonl_numbered<T: serde::de::DeserializeOwned>(
    path: &Path,
    check: impl Fn(&T) -> Option<String>,
) -> Result<Vec<(usize, T)>, ExperimentError> {
    let text = crate::read_text_bounded(path)
        .map_err(|e| ExperimentError::File { path: path.into(), message: e.to_string() })?;
    parse_jsonl(&text, path, check)
}

fn parse_jsonl<T: serde::de::DeserializeOwned>(
    text: &str,
    path: &Path,
    check: impl Fn(&T) -> Option<String>,
) -> Result<Vec<(usize, T)>, ExperimentError> {
    let at = |line: usize, message: String| ExperimentError::Line { path: path.into(), line, message };
    text.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim().is_empty())
        .map(|(i, l)| {
            let item = serde_json::from_str(l).map_err(|e| at(i + 1, e.to_string()))?;
            check(&item).map_or(Ok((i + 1, item)), |message| Err(at(i + 1, message)))
        })
        .collect()
}

/// The file of an experiment's finished runs in its output folder.
pub const RUNS_FILE: &str = "runs.jsonl";

/// Get the output folder `dir` ready for the experiment `config` and say which of its runs
/// are already done there: an experiment interrupted into `dir` left its finished runs in
/// `runs.jsonl` (a last line cut short by a kill is dropped), and they are not run again.
/// A new or empty folder is created; `config.json` is written into it first, so the folder
/// names its plan from the start. With `force`, the outputs of whatever experiment `dir`
/// holds are removed (those [`super::write_outputs`] writes for `name`), and it starts afresh.
///
/// # Errors
/// [`ExperimentError::Refused`] for a folder of another experiment (its `config.json` plans
/// other runs or parameters, or comes from another hfriq version) or a folder of other files;
/// [`ExperimentError::Line`] for a run of `runs.jsonl` that does not read or is not in the
/// plan; [`ExperimentError::Write`] when the folder or its files cannot be written.
pub fn prepare_folder(
    dir: &Path,
    name: &str,
    config: &Manifest,
    force: bool,
) -> Result<Vec<RunResult>, ExperimentError> {
    let refused = |message: String| ExperimentError::Refused { path: dir.into(), message };
    let write_error = |path: &Path, source| ExperimentError::Write { path: path.into(), source };
    let config_path = dir.join("config.json");
    let runs_path = dir.join(RUNS_FILE);
    let mut done = Vec::new();
    if dir.exists() && !force {
        if !dir.is_dir() {
            return Err(refused("exists and is not a folder".into()));
        }
        if config_path.exists() {
            let earlier = Manifest::read(&config_path)?;
            if &earlier != config {
                return Err(refused(format!(
                    "holds the results of another experiment (its config.json plans other runs or parameters{}); pass --force to replace them, or choose another --out",
                    if earlier.hfriq_version == config.hfriq_version {
                        String::new()
                    } else {
                        format!(", with hfriq {}", earlier.hfriq_version)
                    }
                )));
            }
            done = read_finished(&runs_path, config)?;
        } else if std::fs::read_dir(dir).map_err(|e| write_error(dir, e))?.next().is_some() {
            return Err(refused(
                "is not empty and holds no experiment (no config.json); pass --force to write into it, or choose another --out".into(),
            ));
        }
    }
    // The files that write_outputs writes from the results (config.json and runs.jsonl are
    // written here).
    let (table, _, _) = naming(config, name);
    let outputs = [
        format!("{table}.md"),
        format!("{table}.csv"),
        LEARNING_CURVES.into(),
        "comparison.md".into(),
        "comparison.csv".into(),
        COMPARISON_CURVES.into(),
    ];
    if force && dir.is_dir() {
        for path in outputs.iter().map(|f| dir.join(f)).filter(|p| p.is_file()) {
            std::fs::remove_file(&path).map_err(|e| write_error(&path, e))?;
        }
    }
    std::fs::create_dir_all(dir).map_err(|e| write_error(dir, e))?;
    // What the atomic writes of a killed command left.
    for file in outputs.iter().map(String::as_str).chain(["config.json", RUNS_FILE]) {
        crate::remove_stale_temporaries(dir, file);
    }
    let config_text = serde_json::to_string_pretty(config).map_err(|e| refused(e.to_string()))?;
    crate::write_atomic(&config_path, format!("{config_text}\n").as_bytes())
        .map_err(|e| write_error(&config_path, e))?;
    crate::write_atomic(&runs_path, runs_jsonl(&done)?.as_bytes()).map_err(|e| write_error(&runs_path, e))?;
    Ok(done)
}

/// The runs of `config`'s plan in `path`, each once; a last line without its newline is a
/// write that a kill cut short, and is left out.
fn read_finished(path: &Path, config: &Manifest) -> Result<Vec<RunResult>, ExperimentError> {
    let text = match crate::read_text_bounded(path) {
        Ok(text) => text,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(Vec::new()),
        Err(e) => return Err(ExperimentError::File { path: path.into(), message: e.to_string() }),
    };
    let whole = text.rfind('\n').map_or("", |end| &text[..=end]);
    let runs: Vec<RunResult> = parse_jsonl(whole, path, |_: &RunResult| None)?.into_iter().map(|(_, r)| r).collect();
    let planned: std::collections::HashSet<(&str, usize, u64)> =
        config.runs.iter().map(|r| (r.case.as_str(), r.index, r.seed)).collect();
    let mut kept: Vec<RunResult> = Vec::new();
    for (line, r) in runs.into_iter().enumerate() {
        if !planned.contains(&(r.case.as_str(), r.index, r.seed)) {
            return Err(ExperimentError::Line {
                path: path.into(),
                line: line + 1,
                message: format!("run {} #{} (seed {}) is not in the plan of config.json", r.case, r.index, r.seed),
            });
        }
        if !kept.iter().any(|k| k.case == r.case && k.index == r.index) {
            kept.push(r);
        }
    }
    Ok(kept)
}

/// Runs as JSONL, a line each.
pub(super) fn runs_jsonl(results: &[RunResult]) -> Result<String, ExperimentError> {
    let mut jsonl = String::new();
    for r in results {
        jsonl.push_str(&serde_json::to_string(r).map_err(|e| ExperimentError::Invalid(e.to_string()))?);
        jsonl.push('\n');
    }
    Ok(jsonl)
}

/// Appends finished runs to an output folder's `runs.jsonl` as they come, each line with one
/// write, so that what an interrupted experiment did is on disk.
#[derive(Debug)]
pub struct RunsAppender {
    path: std::path::PathBuf,
    file: std::sync::Mutex<std::fs::File>,
}

impl RunsAppender {
    /// Append to `dir`'s `runs.jsonl` (as [`prepare_folder`] left it).
    ///
    /// # Errors
    /// [`ExperimentError::Write`] when it cannot be opened.
    pub fn open(dir: &Path) -> Result<Self, ExperimentError> {
        let path = dir.join(RUNS_FILE);
        let file = std::fs::OpenOptions::new()
            .append(true)
            .create(true)
            .open(&path)
            .map_err(|source| ExperimentError::Write { path: path.clone(), source })?;
        Ok(Self { path, file: std::sync::Mutex::new(file) })
    }

    /// Append `result` as a line.
    ///
    /// # Errors
    /// [`ExperimentError::Write`] when it cannot be written.
    pub fn append(&self, result: &RunResult) -> Result<(), ExperimentError> {
        use std::io::Write;
        let line = runs_jsonl(std::slice::from_ref(result))?;
        let mut file = self.file.lock().unwrap_or_else(std::sync::PoisonError::into_inner);
        let whole = file.metadata().map(|m| m.len());
        file.write_all(line.as_bytes()).map_err(|source| {
            // A full disk can take part of the line: cut back to the last whole one, so that
            // the file holds whole lines only, as a rerun into the folder expects.
            if let Ok(len) = whole {
                let _ = file.set_len(len);
            }
            ExperimentError::Write { path: self.path.clone(), source }
        })
    }
}

/// Write the finished runs of an interrupted experiment into `dir`'s `runs.jsonl`, whole and
/// in the order of the plan (`results` is in that order).
///
/// # Errors
/// [`ExperimentError::Write`] when it cannot be written.
pub fn write_finished(dir: &Path, results: &[RunResult]) -> Result<(), ExperimentError> {
    let path = dir.join(RUNS_FILE);
    crate::write_atomic(&path, runs_jsonl(results)?.as_bytes())
        .map_err(|source| ExperimentError::Write { path, source })
}

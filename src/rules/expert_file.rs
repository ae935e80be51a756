//! Expert rule files: state → action rules (eq. 2) a control engineer writes by hand.
//!
//! ```text
//! # comments start with '#'
//! if position is -0.475 and velocity is 0.014 then force is 1
//! if position is LEFT3 and velocity is RIGHT1 then force is RIGHT
//! ```
//! Grammar (keywords and terms are case-insensitive; one rule a line):
//! ```text
//! line      := [ rule | "allow" "conflicts" ] [ "#" comment ]
//! rule      := "if" condition { "and" condition } "then" action-dim "is" value
//! condition := state-dim "is" value
//! value     := number | term
//! ```
//! Every state dimension appears once, in any order. A value is a number inside the
//! dimension's range or one of its linguistic terms; the action must be one of the action set.
//! Two rules with the same state are an error (a contradiction, or a repeat) unless the file
//! says `allow conflicts` (the paper's randomly drawn bases have both).

use super::Dimension;
use std::collections::HashMap;
use std::fmt::Write;
use std::path::{Path, PathBuf};
use thiserror::Error;

/// One expert rule: "if s is S then a = A".
#[derive(Debug, Clone, PartialEq)]
pub struct ExpertRule {
    /// The state, one value per state dimension, in the dimensions' order.
    pub state: Vec<f64>,
    /// The preferred action.
    pub action: f64,
    /// Line of the file it came from (1-based; 0 when built in code).
    pub line: usize,
}

/// An expert rule base: the rules and whether conflicting rules were allowed.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct ExpertBase {
    /// The rules, in file order.
    pub rules: Vec<ExpertRule>,
    /// The file said `allow conflicts`.
    pub allow_conflicts: bool,
}

/// A parse error with its place (`file:line:column: message`, or `file: message` for an error
/// about the whole file, such as a file that cannot be read).
#[derive(Debug, Error, Clone, PartialEq)]
#[error("{}", self.located())]
pub struct ExpertFileError {
    /// The file.
    pub path: PathBuf,
    /// Line, 1-based (0 for an error about the whole file).
    pub line: usize,
    /// Column, 1-based, in characters.
    pub column: usize,
    /// What was expected and what was found.
    pub message: String,
}

impl ExpertFileError {
    fn located(&self) -> String {
        // What the file holds is quoted with its control characters escaped (`\0`, `\u{1b}`),
        // so that a NUL or a terminal escape in it prints as what it is.
        let message: String = self
            .message
            .chars()
            .map(|c| if c.is_control() { c.escape_debug().to_string() } else { c.to_string() })
            .collect();
        if self.line == 0 {
            format!("{}: {message}", self.path.display())
        } else {
            format!("{}:{}:{}: {message}", self.path.display(), self.line, self.column)
        }
    }
}

/// The vocabulary of a file: the state dimensions, the action dimension and the action set.
#[derive(Debug, Clone, Copy)]
pub struct ExpertSchema<'a> {
    /// State dimensions, then the action dimension last.
    pub dimensions: &'a [Dimension],
    /// The discrete action set.
    pub actions: &'a [f64],
}

/// Longest line read; longer ones are refused rather than scanned.
const MAX_LINE: usize = 4096;

/// Read and parse an expert rule file.
///
/// # Errors
/// [`ExpertFileError`] naming the file, line and column: unreadable or non-UTF-8 file, and every
/// parse error of [`parse_expert_rules`].
pub fn load_expert_rules(path: &Path, schema: ExpertSchema<'_>) -> Result<ExpertBase, ExpertFileError> {
    let bytes = crate::read_bounded(path).map_err(|e| ExpertFileError {
        path: path.to_path_buf(),
        line: 0,
        column: 0,
        message: e.to_string(),
    })?;
    read_expert_rules(&bytes, path, schema)
}

/// Parse the bytes of an expert rule file; `path` names the source in errors.
///
/// # Errors
/// As [`parse_expert_rules`], and an error at the first byte that is not UTF-8.
pub fn read_expert_rules(bytes: &[u8], path: &Path, schema: ExpertSchema<'_>) -> Result<ExpertBase, ExpertFileError> {
    let text = super::utf8_text(bytes).map_err(|(line, column)| ExpertFileError {
        path: path.to_path_buf(),
        line,
        column,
        message: "not UTF-8 text".into(),
    })?;
    parse_expert_rules(text, path, schema)
}

/// Parse expert rules from `text`; `path` names the source in errors.
///
/// # Errors
/// [`ExpertFileError`] for: a missing keyword (`expected 'is', found …`), an unknown dimension
/// or term, a value outside the range or not finite, an action outside the action set, a
/// dimension missing or given twice, a rule with the same state as an earlier one (unless
/// `allow conflicts`), a line over 4096 characters, and a file with no rules.
///
/// # Examples
/// ```
/// use hfriq::rules::{parse_expert_rules, Dimension, ExpertSchema};
/// use std::path::Path;
/// let dims = [
///     Dimension::new("position", -1.5, 0.5).with_terms(&["LEFT3"], &[-0.475]),
///     Dimension::new("velocity", -0.07, 0.07),
///     Dimension::new("force", -1.0, 1.0).with_terms(&["LEFT", "STOPPED", "RIGHT"], &[-1.0, 0.0, 1.0]),
/// ];
/// let schema = ExpertSchema { dimensions: &dims, actions: &[-1.0, 0.0, 1.0] };
/// let base = parse_expert_rules("if position is LEFT3 and velocity is 0.014 then force is RIGHT\n", Path::new("x.rules"), schema).unwrap();
/// assert_eq!(base.rules[0].state, vec![-0.475, 0.014]);
/// assert_eq!(base.rules[0].action, 1.0);
/// let err = parse_expert_rules("if position is 3 and velocity is 0 then force is 1", Path::new("x.rules"), schema).unwrap_err();
/// assert_eq!((err.line, err.column), (1, 16));
/// ```
pub fn parse_expert_rules(text: &str, path: &Path, schema: ExpertSchema<'_>) -> Result<ExpertBase, ExpertFileError> {
    let mut base = ExpertBase::default();
    let mut seen: HashMap<Vec<u64>, (usize, f64)> = HashMap::new();
    let mut conflicts = Vec::new();
    for (index, raw) in text.lines().enumerate() {
        let line = index + 1;
        let fail = |column: usize, message: String| ExpertFileError { path: path.to_path_buf(), line, column, message };
        if raw.chars().count() > MAX_LINE {
            return Err(fail(MAX_LINE + 1, format!("line longer than {MAX_LINE} characters")));
        }
        let content = raw.split('#').next().unwrap_or("");
        let words = words(content);
        if words.is_empty() {
            continue;
        }
        if words[0].1.eq_ignore_ascii_case("allow") {
            match words.get(1) {
                Some((_, w)) if w.eq_ignore_ascii_case("conflicts") => {
                    if let Some(&(c, extra)) = words.get(2) {
                        return Err(fail(c, format!("expected end of line after 'allow conflicts', found '{extra}'")));
                    }
                    base.allow_conflicts = true;
                    continue;
                }
                Some(&(c, w)) => {
                    return Err(fail(c, format!("expected 'conflicts' after 'allow', found '{w}'")));
                }
                None => {
                    return Err(fail(words[0].0 + 5, "expected 'conflicts' after 'allow', found end of line".into()));
                }
            }
        }
        let rule = parse_rule(&words, content, line, schema).map_err(|(c, m)| fail(c, m))?;
        let key: Vec<u64> = rule.state.iter().map(|x| x.to_bits()).collect();
        if let Some(&(first, action)) = seen.get(&key) {
            conflicts.push((line, first, action == rule.action));
        } else {
            seen.insert(key, (line, rule.action));
        }
        base.rules.push(rule);
    }
    if let Some(&(line, first, same)) = conflicts.first().filter(|_| !base.allow_conflicts) {
        let message = if same {
            format!("repeats the rule of line {first}")
        } else {
            format!("same state as line {first} with a different action (write 'allow conflicts' to keep both)")
        };
        return Err(ExpertFileError { path: path.to_path_buf(), line, column: 1, message });
    }
    if base.rules.is_empty() {
        return Err(ExpertFileError {
            path: path.to_path_buf(),
            line: text.lines().count().max(1),
            column: 1,
            message: "no rules in the file".into(),
        });
    }
    Ok(base)
}

/// Whitespace-separated words with their 1-based character columns.
fn words(s: &str) -> Vec<(usize, &str)> {
    let mut out = Vec::new();
    let mut start: Option<(usize, usize)> = None; // (column, byte offset)
    for (column, (offset, ch)) in s.char_indices().enumerate() {
        match (ch.is_whitespace(), start) {
            (false, None) => start = Some((column + 1, offset)),
            (true, Some((c, o))) => {
                out.push((c, &s[o..offset]));
                start = None;
            }
            _ => {}
        }
    }
    if let Some((c, o)) = start {
        out.push((c, &s[o..]));
    }
    out
}

fn parse_rule(
    words: &[(usize, &str)],
    content: &str,
    line: usize,
    schema: ExpertSchema<'_>,
) -> Result<ExpertRule, (usize, String)> {
    let n_states = schema.dimensions.len() - 1;
    let end_column = content.chars().count() + 1;
    let mut pos = 0;
    let next = |pos: &mut usize, expected: &str| -> Result<(usize, &str), (usize, String)> {
        let w = words.get(*pos).copied().ok_or((end_column, format!("expected {expected}, found end of line")))?;
        *pos += 1;
        Ok(w)
    };
    let keyword = |pos: &mut usize, kw: &str| -> Result<(), (usize, String)> {
        let (c, w) = next(pos, &format!("'{kw}'"))?;
        if w.eq_ignore_ascii_case(kw) { Ok(()) } else { Err((c, format!("expected '{kw}', found '{w}'"))) }
    };
    keyword(&mut pos, "if")?;
    let mut state: Vec<Option<(usize, f64)>> = vec![None; n_states];
    let state_names: Vec<&str> = schema.dimensions[..n_states].iter().map(|d| d.name.as_str()).collect();
    loop {
        let (c, name) = next(&mut pos, "a state dimension")?;
        let k = state_names.iter().position(|n| n.eq_ignore_ascii_case(name)).ok_or_else(|| {
            let hint = if schema.dimensions[n_states].name.eq_ignore_ascii_case(name) {
                " (the action comes after 'then')".to_string()
            } else {
                String::new()
            };
            (c, format!("unknown dimension '{name}' (expected one of {}){hint}", state_names.join(", ")))
        })?;
        if let Some((first, _)) = state[k] {
            return Err((c, format!("{} is given twice (first at column {first})", state_names[k])));
        }
        keyword(&mut pos, "is")?;
        let (vc, value) = next(&mut pos, &format!("a value of {}", state_names[k]))?;
        state[k] = Some((c, parse_value(&schema.dimensions[k], value).map_err(|m| (vc, m))?));
        let (c, w) = next(&mut pos, "'and' or 'then'")?;
        if w.eq_ignore_ascii_case("and") {
            continue;
        }
        if w.eq_ignore_ascii_case("then") {
            if let Some(missing) = state.iter().position(Option::is_none) {
                return Err((c, format!("missing dimension {} before 'then'", state_names[missing])));
            }
            break;
        }
        return Err((c, format!("expected 'and' or 'then', found '{w}'")));
    }
    let action_dim = &schema.dimensions[n_states];
    let (c, name) = next(&mut pos, &format!("'{}'", action_dim.name))?;
    if !name.eq_ignore_ascii_case(&action_dim.name) {
        return Err((c, format!("expected the action dimension '{}', found '{name}'", action_dim.name)));
    }
    keyword(&mut pos, "is")?;
    let (vc, value) = next(&mut pos, &format!("a value of {}", action_dim.name))?;
    let action = parse_value(action_dim, value).map_err(|m| (vc, m))?;
    if !schema.actions.contains(&action) {
        let set: Vec<String> = schema.actions.iter().map(|a| a.to_string()).collect();
        return Err((vc, format!("action {action} is not in the action set {{{}}}", set.join(", "))));
    }
    if let Some(&(c, w)) = words.get(pos) {
        return Err((c, format!("expected end of rule, found '{w}'")));
    }
    Ok(ExpertRule { state: state.into_iter().map(|s| s.map_or(0.0, |(_, v)| v)).collect(), action, line })
}

fn parse_value(dim: &Dimension, word: &str) -> Result<f64, String> {
    if let Some(term) = dim.term_named(word) {
        return Ok(term.value);
    }
    let starts_numeric = word.starts_with(|c: char| c.is_ascii_digit() || c == '-' || c == '+' || c == '.');
    match word.parse::<f64>() {
        Ok(x) if starts_numeric && x.is_finite() => {
            if x < dim.lo || x > dim.hi {
                Err(format!("value {word} is outside the range of {} [{}, {}]", dim.name, dim.lo, dim.hi))
            } else {
                // −0 is the state 0: adding 0 makes it +0, so the two are one rule's state.
                Ok(x + 0.0)
            }
        }
        Ok(_) => Err(format!("value '{word}' of {} is not a finite number", dim.name)),
        Err(_) if dim.terms.is_empty() => Err(format!("'{word}' is not a number ({} has no terms)", dim.name)),
        Err(_) => {
            let terms: Vec<&str> = dim.terms.iter().map(|t| t.name.as_str()).collect();
            Err(format!("unknown term '{word}' of {} (terms: {})", dim.name, terms.join(", ")))
        }
    }
}

/// The rules as a file that [`parse_expert_rules`] reads back to the same rules: numbers at
/// round-trip precision, with the linguistic terms in a trailing comment.
pub fn render_expert_rules(base: &ExpertBase, dimensions: &[Dimension], header: &str) -> String {
    let mut out = String::new();
    for line in header.lines() {
        let _ = writeln!(out, "# {line}");
    }
    if base.allow_conflicts {
        out.push_str("allow conflicts\n");
    }
    let n_states = dimensions.len() - 1;
    for rule in &base.rules {
        let mut conditions = Vec::new();
        let mut terms = Vec::new();
        for (d, &x) in dimensions.iter().zip(rule.state.iter().chain(std::iter::once(&rule.action))) {
            if let Some((t, exact)) = d.term_of(x) {
                terms.push(format!("{}{}", if exact { "" } else { "~" }, t.name));
            }
            if conditions.len() < n_states {
                conditions.push(format!("{} is {x:?}", d.name));
            }
        }
        let _ = write!(out, "if {} then {} is {:?}", conditions.join(" and "), dimensions[n_states].name, rule.action);
        if terms.len() == dimensions.len() {
            let _ = write!(out, "  # {}", terms.join(" "));
        }
        out.push('\n');
    }
    out
}

//! One way to change a parameter by name: its dotted path as `hfriq params` prints it
//! (`update.alpha`, `interpolation.universes.2.scaling`) and a JSON value, the same for every
//! command that learns (`--set KEY=JSON`), a sweep's grid and the Python `params` mapping.

use super::FriqParams;
use crate::run::LearnError;
use serde_json::Value;

impl FriqParams {
    /// Set the parameter at the dotted path `key` to `value`; a number in the path indexes a
    /// list.
    ///
    /// # Errors
    /// [`LearnError::UnknownSetting`] naming a key that is not a parameter here (a field of a
    /// group that is off, such as `pruning.q_tolerance` without pruning, is not), with the
    /// closest that is; [`LearnError::InvalidParameter`] for a value the parameter does not
    /// take. `self` is unchanged on error.
    ///
    /// # Examples
    /// ```
    /// use hfriq::env::{Environment, MountainCar};
    /// let mut p = hfriq::registry::preset("paper", MountainCar::new().spec()).unwrap();
    /// p.set("update.alpha", serde_json::json!(0.2)).unwrap();
    /// assert_eq!(p.update.alpha, 0.2);
    /// let e = p.set("update.alhpa", serde_json::json!(0.2)).unwrap_err().to_string();
    /// assert!(e.contains("did you mean 'update.alpha'?"), "{e}");
    /// ```
    pub fn set(&mut self, key: &str, value: Value) -> Result<(), LearnError> {
        *self = self.with_settings(&[(key.to_string(), value)])?;
        Ok(())
    }

    /// These parameters with each `(key, value)` of `settings` set, in order (see
    /// [`FriqParams::set`]).
    ///
    /// # Errors
    /// As [`FriqParams::set`], for the first setting that fails.
    pub fn with_settings(&self, settings: &[(String, Value)]) -> Result<FriqParams, LearnError> {
        let original = serde_json::to_value(self).map_err(|e| LearnError::param("parameters", e.to_string()))?;
        let mut json = original.clone();
        for (key, value) in settings {
            *slot_of(&mut json, key).ok_or_else(|| not_a_parameter(self, key))? = value.clone();
        }
        serde_json::from_value(json).map_err(|e| {
            // Named by the first setting after which the parameters no longer read, in the
            // words of JSON rather than of the Rust types behind them.
            let mut json = original;
            for (key, value) in settings {
                if let Some(slot) = slot_of(&mut json, key) {
                    *slot = value.clone();
                }
                if let Err(e) = serde_json::from_value::<FriqParams>(json.clone()) {
                    return LearnError::param(key.clone(), format!("{value}: {}", in_json_terms(&e.to_string())));
                }
            }
            LearnError::param("parameters", in_json_terms(&e.to_string()))
        })
    }
}

/// A serde message with the Rust types it names (`struct UpdateParams`, `f64`, `usize`) said as
/// the JSON they stand for.
///
/// # Examples
/// ```
/// let m = hfriq::learn::in_json_terms("invalid type: string \"0.5\", expected f64");
/// assert_eq!(m, "invalid type: string \"0.5\", expected a number");
/// ```
pub fn in_json_terms(message: &str) -> String {
    let mut out = message.to_string();
    while let Some(at) = out.find("expected struct ") {
        // "struct Name" or "struct Name with 7 elements": a group of parameters.
        let rest = &out[at + "expected struct ".len()..];
        let name_end = rest.find(|c: char| !c.is_alphanumeric() && c != '_').unwrap_or(rest.len());
        let mut end = at + "expected struct ".len() + name_end;
        if let Some(with) = out[end..].strip_prefix(" with ") {
            end += " with ".len() + with.find(" elements").map_or(0, |i| i + " elements".len());
        }
        out.replace_range(at..end, "expected an object of parameters (see `hfriq params`)");
    }
    for (rust, json) in [
        ("expected f64", "expected a number"),
        ("expected f32", "expected a number"),
        ("expected usize", "expected a whole number, 0 or more"),
        ("expected u64", "expected a whole number, 0 or more"),
        ("expected u32", "expected a whole number, 0 or more"),
        ("expected i64", "expected a whole number"),
        ("expected a sequence", "expected a list"),
    ] {
        out = out.replace(rust, json);
    }
    out
}

/// A setting as the command line takes it, `KEY=JSON` (`update.alpha=0.2`).
///
/// # Errors
/// [`LearnError::InvalidParameter`] for an item without `=` or whose value is not JSON.
///
/// # Examples
/// ```
/// let (key, value) = hfriq::learn::parse_setting("update.alpha=0.2").unwrap();
/// assert_eq!((key.as_str(), value), ("update.alpha", serde_json::json!(0.2)));
/// assert!(hfriq::learn::parse_setting("update.alpha").is_err());
/// let nan = hfriq::learn::parse_setting("update.alpha=NaN").unwrap_err().to_string();
/// assert!(nan.contains("NaN is not a finite number"), "{nan}");
/// ```
pub fn parse_setting(item: &str) -> Result<(String, Value), LearnError> {
    let (key, value) =
        item.split_once('=').ok_or_else(|| LearnError::param(format!("--set '{item}'"), "expected KEY=JSON"))?;
    // JSON has no NaN or infinity, and no parameter takes them.
    if value.trim().parse::<f64>().is_ok_and(|x| !x.is_finite()) {
        return Err(LearnError::param(format!("--set '{item}'"), format!("{} is not a finite number", value.trim())));
    }
    let value = serde_json::from_str(value).map_err(|e| LearnError::param(format!("--set '{item}'"), e.to_string()))?;
    Ok((key.trim().to_string(), value))
}

/// The value at the dotted path `key` of parameters as JSON; a number in the path indexes a
/// list. `None` when there is none: the caller names the key with [`not_a_parameter`].
fn slot_of<'a>(params: &'a mut Value, key: &str) -> Option<&'a mut Value> {
    key.split('.').try_fold(params, |v, part| match (v, part.parse::<usize>()) {
        (Value::Array(items), Ok(i)) => items.get_mut(i),
        (v, _) => v.get_mut(part),
    })
}

/// The error for `key`, no parameter of `params`: with the closest parameter it has, or else
/// the closest that `--optimize` turns on (`pruning.q_tolerance` of a run without pruning).
fn not_a_parameter(params: &FriqParams, key: &str) -> LearnError {
    let paths_of = |p: &FriqParams| {
        let mut paths = Vec::new();
        if let Ok(json) = serde_json::to_value(p) {
            dotted_paths(&json, "", &mut paths);
        }
        paths
    };
    let mine = paths_of(params);
    let hint = if let Some(near) = crate::suggest::closest(key, mine.iter().map(String::as_str)) {
        // A group is set field by field: name its fields too.
        match children(near, &mine)[..] {
            [] => format!("; did you mean '{near}'? (see `hfriq params`)"),
            ref fields => {
                format!("; did you mean '{near}'? Its parameters are {} (see `hfriq params`)", quoted(fields))
            }
        }
    } else {
        let mut optimised = params.clone();
        optimised.optimize();
        let theirs = paths_of(&optimised);
        match crate::suggest::closest(key, theirs.iter().map(String::as_str)) {
            Some(near) => format!(
                "; '{near}' is one of the optimised parameters (`--optimize`; in `hfriq experiment table1`, \
                 `--set-optimised`)"
            ),
            None => same_name_or_choices(key, &mine),
        }
    };
    LearnError::UnknownSetting { key: key.into(), hint }
}

/// The hint for `key` far from every path of `paths`: the paths whose last part is its own
/// (`alpha` for `update.alpha`), or else the choices below the longest group of `key` that
/// is a parameter group (the groups themselves when none is).
fn same_name_or_choices(key: &str, paths: &[String]) -> String {
    let last = key.rsplit('.').next().unwrap_or(key);
    let named: Vec<&str> =
        paths.iter().map(String::as_str).filter(|p| p.rsplit('.').next() == Some(last) && *p != key).collect();
    if let [one] = named[..] {
        return format!("; did you mean '{one}'? (see `hfriq params`)");
    }
    if !named.is_empty() {
        return format!("; did you mean one of {}? (see `hfriq params`)", quoted(&named));
    }
    let parts: Vec<&str> = key.split('.').collect();
    let group = (1..parts.len()).rev().map(|n| parts[..n].join(".")).find(|g| paths.iter().any(|p| p == g));
    let choices = children(group.as_deref().unwrap_or(""), paths);
    match &group {
        Some(g) => format!("; the parameters of '{g}' are {} (see `hfriq params`)", quoted(&choices)),
        None => format!("; the parameter groups are {} (see `hfriq params`)", quoted(&choices)),
    }
}

/// The last parts of the paths of `paths` one level below `group` (the top level for "").
fn children<'a>(group: &str, paths: &'a [String]) -> Vec<&'a str> {
    let prefix = if group.is_empty() { String::new() } else { format!("{group}.") };
    paths.iter().filter_map(|p| p.strip_prefix(prefix.as_str())).filter(|rest| !rest.contains('.')).collect()
}

/// `'a', 'b' and 'c'`.
fn quoted(names: &[&str]) -> String {
    let quoted: Vec<String> = names.iter().map(|n| format!("'{n}'")).collect();
    match quoted.split_last() {
        Some((last, rest)) if !rest.is_empty() => format!("{} and {last}", rest.join(", ")),
        _ => quoted.concat(),
    }
}

/// Every dotted path of `value` (groups and their fields, list items by index), below `prefix`.
fn dotted_paths(value: &Value, prefix: &str, out: &mut Vec<String>) {
    let mut visit = |name: String, child: &Value| {
        let path = if prefix.is_empty() { name } else { format!("{prefix}.{name}") };
        dotted_paths(child, &path, out);
        out.push(path);
    };
    match value {
        Value::Object(fields) => fields.iter().for_each(|(k, v)| visit(k.clone(), v)),
        Value::Array(items) => items.iter().enumerate().for_each(|(i, v)| visit(i.to_string(), v)),
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use crate::env::{Environment, gym::GymAcrobot};
    use serde_json::json;

    #[test]
    fn a_key_far_from_every_parameter_is_told_the_parameters_of_its_name_or_the_choices() {
        let spec = GymAcrobot::new().spec().clone();
        let params = crate::registry::preset("friq-dense", &spec).unwrap();
        let error = |key: &str| params.with_settings(&[(key.to_string(), json!(1.0))]).unwrap_err().to_string();
        assert!(error("alpha").contains("did you mean 'update.alpha'?"), "{}", error("alpha"));
        let groups = error("foo");
        assert!(groups.contains("the parameter groups are ") && groups.contains("'update'"), "{groups}");
        assert!(!groups.contains("update.alpha"), "groups only: {groups}");
        let fields = error("update.stepsize");
        assert!(fields.contains("the parameters of 'update' are ") && fields.contains("'alpha'"), "{fields}");
        assert!(fields.contains("'gamma'") && !fields.contains("'episode'"), "{fields}");
        let group = error("updat");
        assert!(group.contains("did you mean 'update'? Its parameters are 'alpha', "), "{group}");
        assert!(error("update.alhpa").ends_with("did you mean 'update.alpha'? (see `hfriq params`)"));
    }

    #[test]
    fn a_number_in_a_path_indexes_a_list() {
        let spec = GymAcrobot::new().spec().clone();
        let params = crate::registry::preset("friq-dense", &spec).unwrap();
        let settings = [("interpolation.universes.6.scaling".to_string(), json!([[-1.0, 0.5]]))];
        let changed = params.with_settings(&settings).unwrap();
        assert_eq!(changed.interpolation.universes[6].scaling, vec![(-1.0, 0.5)]);
        assert_eq!(changed.interpolation.universes[5], params.interpolation.universes[5]);
        for key in ["interpolation.universes.7.scaling", "interpolation.universes.x.scaling", "update.0"] {
            let error = params.with_settings(&[(key.to_string(), json!(1.0))]).unwrap_err();
            assert!(error.to_string().contains(key), "{error}");
        }
    }

    #[test]
    fn a_value_of_the_wrong_shape_is_named_by_its_key_in_json_terms() {
        let spec = GymAcrobot::new().spec().clone();
        let params = crate::registry::preset("friq-dense", &spec).unwrap();
        let error = |settings: &[(&str, serde_json::Value)]| {
            let settings: Vec<(String, serde_json::Value)> =
                settings.iter().map(|(k, v)| ((*k).to_string(), v.clone())).collect();
            params.with_settings(&settings).unwrap_err().to_string()
        };
        let fine = ("update.gamma", json!(0.9));
        assert_eq!(
            error(&[fine.clone(), ("update", json!(1))]),
            "update: 1: invalid type: integer `1`, expected an object of parameters (see `hfriq params`)"
        );
        assert_eq!(
            error(&[("update.alpha", json!("x")), fine]),
            "update.alpha: \"x\": invalid type: string \"x\", expected a number"
        );
        assert!(error(&[("episode.max_episodes", json!(-1))]).ends_with("expected a whole number, 0 or more"));
        assert!(!error(&[("episode", json!([1]))]).contains("struct"));
    }
}

//! hfriq's errors as Python exceptions: `ParseError` (a file that does not read, with `file`,
//! `line` and `column`), `ParameterError` (a `ValueError` naming the dotted `field`),
//! `RunError` (a run that failed); files that cannot be opened are `OSError`s.

use hfriq::experiment::ExperimentError;
use hfriq::rules::{ExpertFileError, RuleError};
use hfriq::run::LearnError;
use pyo3::exceptions::{
    PyFileNotFoundError, PyKeyboardInterrupt, PyOSError, PyOverflowError, PyRuntimeError, PyTypeError, PyValueError,
};
use pyo3::prelude::*;
use pyo3::types::PyBool;

// Named for the package that exports them, `hfriq`: pickle (and so multiprocessing and Ray)
// finds a class by its `__module__`, and tracebacks show `hfriq.ParseError`.
pyo3::create_exception!(
    hfriq,
    ParseError,
    PyValueError,
    "A file that does not read: `file`, `line` and `column` say where (line and column are None for an error about the whole file)."
);
pyo3::create_exception!(
    hfriq,
    ParameterError,
    PyValueError,
    "A parameter out of range or unknown: `field` is its dotted path, as `hfriq params` prints it."
);
pyo3::create_exception!(
    hfriq,
    RunError,
    PyRuntimeError,
    "A learning run that failed (a numerical failure, an observation outside the universes)."
);

/// Register the exception classes in module `m`.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("ParseError", py.get_type::<ParseError>())?;
    m.add("ParameterError", py.get_type::<ParameterError>())?;
    m.add("RunError", py.get_type::<RunError>())?;
    Ok(())
}

/// A `ParseError` at `file`, `line`, `column`.
pub fn parse_error(message: String, file: String, line: Option<usize>, column: Option<usize>) -> PyErr {
    Python::attach(|py| {
        let err = ParseError::new_err(message);
        let value = err.value(py);
        let set = value.setattr("file", file).and(value.setattr("line", line)).and(value.setattr("column", column));
        set.map_or_else(|e| e, |()| err)
    })
}

/// A `ParameterError` naming `field`.
pub fn parameter_error(field: &str, message: String) -> PyErr {
    Python::attach(|py| {
        let err = ParameterError::new_err(message);
        match err.value(py).setattr("field", field) {
            Ok(()) => err,
            Err(e) => e,
        }
    })
}

/// The Python exception of a rule-layer error.
pub fn rule_error(e: RuleError) -> PyErr {
    let message = e.to_string();
    match e {
        RuleError::Syntax { path, line, column, .. } => {
            parse_error(message, path.display().to_string(), Some(line), Some(column))
        }
        RuleError::Content { path, .. } => parse_error(message, path.display().to_string(), None, None),
        RuleError::Io { path, source } => {
            let message = format!("{}: {}", path.display(), io_reason(&source));
            if source.kind() == std::io::ErrorKind::NotFound {
                PyFileNotFoundError::new_err(message)
            } else {
                PyOSError::new_err(message)
            }
        }
        RuleError::Invalid { field, .. } => parameter_error(&field, message),
    }
}

/// Why `e` happened, without the temporary file an atomic write went through: tempfile ends
/// its errors in ` at path "…/.NAME.tmp-…"`, which is no path the caller gave (and keeps the
/// error it wraps private, so the text is all there is to go by).
pub fn io_reason(e: &std::io::Error) -> String {
    let text = e.to_string();
    match text.rfind(" at path \"") {
        Some(at) if text[at..].contains(".tmp-") => text[..at].to_string(),
        _ => text,
    }
}

/// The Python exception of an expert file that does not read.
pub fn expert_error(e: ExpertFileError) -> PyErr {
    let message = e.to_string();
    if e.line == 0 && e.message.contains("No such file") {
        return PyFileNotFoundError::new_err(message);
    }
    let (line, column) = if e.line == 0 { (None, None) } else { (Some(e.line), Some(e.column)) };
    parse_error(message, e.path.display().to_string(), line, column)
}

/// The Python exception of a learning error.
pub fn learn_error(e: LearnError) -> PyErr {
    let message = e.to_string();
    match e {
        LearnError::InvalidParameter { field, .. } => parameter_error(&field, message),
        LearnError::UnknownPreset { .. } | LearnError::PresetNotForEnv { .. } => parameter_error("preset", message),
        LearnError::Rules(r) => rule_error(r),
        LearnError::Interrupted { .. } => PyKeyboardInterrupt::new_err(message),
        _ => RunError::new_err(message),
    }
}

/// The Python exception of an experiment error.
pub fn experiment_error(e: ExperimentError) -> PyErr {
    let message = e.to_string();
    match e {
        ExperimentError::Invalid(_) => parameter_error("experiment", message),
        ExperimentError::Setup { source, .. } => rule_error(source),
        ExperimentError::Run { source: LearnError::Interrupted { .. }, .. } => PyKeyboardInterrupt::new_err(message),
        ExperimentError::File { .. } | ExperimentError::Write { .. } | ExperimentError::Refused { .. } => {
            PyOSError::new_err(message)
        }
        ExperimentError::Interrupted { .. } => PyKeyboardInterrupt::new_err(message),
        ExperimentError::Line { path, line, .. } => parse_error(message, path.display().to_string(), Some(line), None),
        ExperimentError::Run { .. } => RunError::new_err(message),
    }
}

/// A ValueError for bad input that is not a parameter (a bad observation).
pub fn value_error(message: String) -> PyErr {
    PyValueError::new_err(message)
}

/// The unsigned integer argument `name`. PyO3's own conversion names no argument and speaks
/// of Rust types, so a negative or too large int is a `ParameterError` naming `name`, and
/// what is no int a `TypeError` (a bool too: `True` is no count).
pub fn unsigned<T: TryFrom<u64>>(name: &str, value: &Bound<'_, PyAny>) -> PyResult<T> {
    if value.is_instance_of::<PyBool>() {
        return Err(PyTypeError::new_err(format!("{name}: expected an integer, got bool")));
    }
    let too_large = || parameter_error(name, format!("{name}: {value} is too large"));
    match value.extract::<u64>() {
        Ok(n) => T::try_from(n).map_err(|_| too_large()),
        Err(e) if e.is_instance_of::<PyOverflowError>(value.py()) => {
            if value.lt(0)? {
                Err(parameter_error(name, format!("{name}: {value} must be 0 or more")))
            } else {
                Err(too_large())
            }
        }
        Err(_) => Err(PyTypeError::new_err(format!("{name}: expected an integer, got {}", type_name(value)))),
    }
}

/// [`unsigned`] for an argument that may be None.
pub fn unsigned_or_none<T: TryFrom<u64>>(name: &str, value: Option<&Bound<'_, PyAny>>) -> PyResult<Option<T>> {
    value.filter(|v| !v.is_none()).map(|v| unsigned(name, v)).transpose()
}

/// The flag argument `name`: a bool, a numpy bool, or 0 or 1. Python's truth would take
/// `"no"` or `[]` for an answer.
pub fn flag(name: &str, value: &Bound<'_, PyAny>) -> PyResult<bool> {
    // PyO3's `bool` takes numpy's too.
    if let Ok(b) = value.extract::<bool>() {
        return Ok(b);
    }
    match value.extract::<i64>() {
        Ok(n @ (0 | 1)) => Ok(n == 1),
        Ok(n) => Err(PyValueError::new_err(format!("{name}: {n} is no bool (True, False, 1 or 0)"))),
        Err(_) => Err(PyTypeError::new_err(format!("{name}: expected a bool, got {}", type_name(value)))),
    }
}

/// The Python name of `value`'s type, for messages ("None" for None).
pub fn type_name(value: &Bound<'_, PyAny>) -> String {
    if value.is_none() {
        return "None".into();
    }
    value.get_type().name().map_or_else(|_| "an object".into(), |n| n.to_string())
}

//! `hfriq._core`: the Rust core of the `hfriq` Python package. The package's Python modules
//! turn Gymnasium spaces and keyword arguments into these calls and hold no logic of their own.

mod agent;
mod env;
mod errors;
mod experiment;

use pyo3::prelude::*;

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    m.add("DEFAULT_ENVIRONMENT", hfriq::registry::DEFAULT_ENVIRONMENT)?;
    m.add_class::<agent::AgentCore>()?;
    m.add_class::<env::BuiltinEnv>()?;
    m.add_class::<env::PyEnvSpec>()?;
    m.add_class::<agent::LearnerConfig>()?;
    m.add_class::<agent::Summary>()?;
    m.add_function(wrap_pyfunction!(env::environments, m)?)?;
    m.add_function(wrap_pyfunction!(env::gymnasium_twins, m)?)?;
    m.add_function(wrap_pyfunction!(experiment::plan_table1, m)?)?;
    m.add_function(wrap_pyfunction!(experiment::plan_sweep, m)?)?;
    m.add_function(wrap_pyfunction!(experiment::plan_compare, m)?)?;
    m.add_function(wrap_pyfunction!(experiment::run_specs, m)?)?;
    m.add_function(wrap_pyfunction!(experiment::case_table, m)?)?;
    m.add_function(wrap_pyfunction!(experiment::comparison_table, m)?)?;
    errors::register(m)?;
    Ok(())
}

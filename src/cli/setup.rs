//! What several commands share: the environment and preset flags, and loading expert files.

use super::CliError;
use clap::Args;
use hfriq::env::{self, Environment};
use hfriq::learn::FriqParams;
use hfriq::presets::{default_preset, preset};
use hfriq::rules::{ExpertBase, ExpertSchema, RuleBase, load_expert_rules, load_rule_base};
use std::path::Path;

/// `--env` and `--preset`.
#[derive(Debug, Clone, Args)]
pub struct Setup {
    /// Environment.
    #[arg(long, default_value = "mountain-car")]
    pub env: String,
    /// Parameter preset: friq-reference (Mountain car's default), friq-reference-plain, paper,
    /// paper-normalised; friq for the gym-* environments (their default).
    #[arg(long)]
    pub preset: Option<String>,
    /// Parameters from a JSON file (as `hfriq params` prints them) instead of a preset.
    #[arg(long, value_name = "FILE.json", conflicts_with = "preset")]
    pub params: Option<std::path::PathBuf>,
}

impl Setup {
    /// The environment and the preset's parameters for it.
    pub fn load(&self) -> Result<(Box<dyn Environment>, FriqParams), CliError> {
        let environment = env::by_name(&self.env)?;
        let params = match &self.params {
            None => {
                let name = self.preset.as_deref().unwrap_or_else(|| default_preset(environment.spec()));
                preset(name, environment.spec())?
            }
            Some(path) => {
                let text =
                    std::fs::read_to_string(path).map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
                serde_json::from_str(&text).map_err(|e| {
                    let message = e.to_string();
                    let message = message.split(" at line ").next().unwrap_or_default();
                    CliError::Input(format!("{}:{}:{}: {message}", path.display(), e.line().max(1), e.column().max(1)))
                })?
            }
        };
        Ok((environment, params))
    }
}

/// Read an expert file in the vocabulary of `params` and `environment`.
pub fn load_experts(path: &Path, params: &FriqParams, environment: &dyn Environment) -> Result<ExpertBase, CliError> {
    let schema = ExpertSchema { dimensions: &params.rules.dimensions, actions: &environment.spec().actions };
    load_expert_rules(path, schema).map_err(|e| CliError::Input(e.to_string()))
}

/// Read a rule base and check that it is one for `params`: the same dimensions, by name and
/// in order (a rule base of another environment may have as many).
pub fn load_rule_base_for(path: &Path, params: &FriqParams) -> Result<RuleBase, CliError> {
    let base = load_rule_base(path)?;
    let (found, expected) = (base.dimensions(), &params.rules.dimensions);
    let names = |d: &[hfriq::rules::Dimension]| d.iter().map(|d| d.name.as_str()).collect::<Vec<_>>().join(", ");
    if let Some(k) = (0..found.len().max(expected.len()))
        .find(|&k| found.get(k).map(|d| &d.name) != expected.get(k).map(|d| &d.name))
    {
        return Err(CliError::Input(format!(
            "{}: dimensions[{k}]: the rule base has dimensions ({}), the environment and preset need ({}); it was made for another environment",
            path.display(),
            names(found),
            names(expected)
        )));
    }
    Ok(base)
}

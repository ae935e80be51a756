//! What several commands share: the environment and preset flags, and loading expert files.

use super::CliError;
use clap::Args;
use hfriq::env::Environment;
use hfriq::learn::FriqParams;
use hfriq::registry;
use hfriq::registry::{default_preset, preset};
use hfriq::rules::{ExpertBase, ExpertSchema, RuleBase, load_expert_rules, load_rule_base_with_rules};
use std::path::Path;

/// `--env` and `--preset`.
#[derive(Debug, Clone, Args)]
pub struct Setup {
    /// Environment (default: the one a rule base given was made for, else mountain-car).
    #[arg(long)]
    pub env: Option<String>,
    /// Parameter preset: friq-reference (Mountain car's default), friq-reference-plain, paper,
    /// paper-normalised, hfriq (Mountain car's default with --expert); friq-dense (the gym-*
    /// environments' default) and friq for them.
    #[arg(long)]
    pub preset: Option<String>,
    /// Parameters from a JSON file (as `hfriq params` prints them) instead of a preset.
    #[arg(long, value_name = "FILE.json", conflicts_with = "preset")]
    pub params: Option<std::path::PathBuf>,
    /// Set one parameter by its dotted path as `hfriq params` prints it, to a JSON value
    /// (`--set update.alpha=0.2`); repeatable, applied in order after the preset (and after
    /// `--optimize`). A rule base learned so records no preset: read it with the same flags.
    #[arg(long = "set", value_name = "KEY=JSON")]
    pub set: Vec<String>,
}

impl Setup {
    /// The environment and the preset's parameters for it.
    pub fn load(&self) -> Result<(Box<dyn Environment>, FriqParams), CliError> {
        self.load_for(None, None)
    }

    /// As [`Setup::load`], for learning from expert rules when `experts`: then the default
    /// preset is the environment's expert preset.
    pub fn load_learning(&self, experts: bool) -> Result<(Box<dyn Environment>, FriqParams), CliError> {
        self.load_with(None, None, experts)
    }

    /// The name of the preset the parameters come from (none for `--params`): `--preset`,
    /// else `learned_with` (the preset a rule base records), else the environment's default
    /// (its expert preset when learning from `experts`).
    pub fn preset_name<'a>(
        &'a self,
        environment: &dyn Environment,
        learned_with: Option<&'a str>,
        experts: bool,
    ) -> Option<&'a str> {
        (self.params.is_none() && self.set.is_empty()).then(|| self.named_preset(environment, learned_with, experts))
    }

    /// `params` with the `--set` settings applied, checked for `environment`.
    ///
    /// # Errors
    /// [`CliError::Input`] naming the setting that is not a parameter or whose value does not
    /// fit.
    pub fn settled(&self, params: FriqParams, environment: &dyn Environment) -> Result<FriqParams, CliError> {
        if self.set.is_empty() {
            return Ok(params);
        }
        let params = params
            .with_settings(&super::parse_settings(&self.set)?)
            .map_err(|e| CliError::Input(format!("--set: {e}")))?;
        params
            .clone()
            .check_for(environment.spec())
            .map_err(|e| CliError::Input(format!("--set: {e} (for {})", environment.spec().name)))?;
        Ok(params)
    }

    /// `--preset`, else `learned_with`, else the environment's default (or expert) preset.
    fn named_preset<'a>(
        &'a self,
        environment: &dyn Environment,
        learned_with: Option<&'a str>,
        experts: bool,
    ) -> &'a str {
        self.preset.as_deref().or(learned_with).unwrap_or_else(|| default_preset(environment.spec(), experts))
    }

    /// The environment (`--env`, else `made_for`, else Mountain car) and the parameters for
    /// it (`--params`, `--preset`, else the preset `learned_with`, else the environment's
    /// default); parameters from a file are checked here, so that their errors name it.
    pub fn load_for(
        &self,
        made_for: Option<&str>,
        learned_with: Option<&str>,
    ) -> Result<(Box<dyn Environment>, FriqParams), CliError> {
        self.load_with(made_for, learned_with, false)
    }

    fn load_with(
        &self,
        made_for: Option<&str>,
        learned_with: Option<&str>,
        experts: bool,
    ) -> Result<(Box<dyn Environment>, FriqParams), CliError> {
        let environment = registry::make(self.env.as_deref().or(made_for).unwrap_or(registry::DEFAULT_ENVIRONMENT))?;
        let params = match &self.params {
            None => preset(self.named_preset(environment.as_ref(), learned_with, experts), environment.spec())?,
            Some(path) => {
                let text =
                    hfriq::read_text_bounded(path).map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
                // A byte-order mark, as some editors write it, is not part of the text.
                let text = text.strip_prefix('\u{feff}').unwrap_or(&text);
                let params: FriqParams = serde_json::from_str(text).map_err(|e| {
                    let message = e.to_string();
                    let message = hfriq::learn::in_json_terms(message.split(" at line ").next().unwrap_or_default());
                    CliError::Input(format!("{}:{}:{}: {message}", path.display(), e.line().max(1), e.column().max(1)))
                })?;
                params.clone().check_for(environment.spec()).map_err(|e| {
                    CliError::Input(format!("{}: {e} (for {})", path.display(), environment.spec().name))
                })?;
                params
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

/// Read the rule base at `path`, then the environment and parameters of `setup` (the
/// environment the rule base was made for when `--env` is not given, and the preset it was
/// learned with when neither `--preset` nor `--params` is), and check that the rule base is
/// one for them: the same dimensions, ranges and terms.
pub fn load_with_rule_base(
    path: &Path,
    setup: &Setup,
) -> Result<(Box<dyn Environment>, FriqParams, RuleBase), CliError> {
    // Nothing can be concluded from no rules: every command that takes a base needs one.
    let base = load_rule_base_with_rules(path)?;
    if let (None, Some(name)) = (&setup.env, base.env()) {
        registry::make(name).map_err(|e| CliError::Input(format!("{}: env: {e}", path.display())))?;
    }
    // Read on another environment, a rule base takes that environment's default preset.
    let learned_with = if setup.env.is_none() || setup.env.as_deref() == base.env() { base.preset() } else { None };
    let from_file = learned_with.is_some() && setup.preset.is_none() && setup.params.is_none();
    let (environment, params) = setup.load_for(base.env(), learned_with).map_err(|e| match e {
        CliError::Input(e) if from_file => CliError::Input(format!("{}: preset: {e}", path.display())),
        e => e,
    })?;
    let params = setup.settled(params, environment.as_ref())?;
    base.check_dimensions(&params.rules.dimensions).map_err(|e| {
        let name = &environment.spec().name;
        let hint = match base.env() {
            Some(made_for) if made_for != name => {
                format!(
                    "; the rule base was made for {made_for}, not {name} (leave out --env, or pass --env {made_for})"
                )
            }
            Some(_) => format!("; the rule base was made with other parameters for {name} (pass them with --params)"),
            None => format!("; the rule base was made for another environment than {name} or with other parameters"),
        };
        CliError::Input(format!("{}: {e}{hint}", path.display()))
    })?;
    Ok((environment, params, base))
}

use super::CliError;
use super::setup::{Setup, load_experts};
use clap::Args;
use hfriq::env::Terminal;
use hfriq::knowledge::inject;
use hfriq::learn::{QFunction, evaluate_greedy};
use hfriq::rules::load_rule_base;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct EvaluateArgs {
    /// A rule base to evaluate (default: the preset's corner rules).
    #[arg(long, value_name = "PATH")]
    rules: Option<PathBuf>,
    /// Expert rules injected into it first (q = --q-init).
    #[arg(long, value_name = "FILE.rules")]
    expert: Option<PathBuf>,
    /// Initial consequent of expert rules (default: the environment's expert q, e.g. 1000 on Mountain car).
    #[arg(long, value_name = "Q", allow_negative_numbers = true)]
    q_init: Option<f64>,
    /// Seed of the environment's reset.
    #[arg(long, default_value_t = 0)]
    seed: u64,
    #[command(flatten)]
    setup: Setup,
}

/// One greedy episode with learning off; exit 1 when it fails (does not reach the goal, or
/// ends in a failure state).
pub fn run(args: EvaluateArgs) -> Result<(), CliError> {
    let (mut environment, params) = args.setup.load()?;
    let spec = environment.spec().clone();
    let config = params.check(spec.observation.len(), &spec.actions)?;
    let mut base = match &args.rules {
        Some(path) => load_rule_base(path)?,
        None => config.corner_rule_base(),
    };
    if let Some(path) = &args.expert {
        let experts = load_experts(path, config.params(), environment.as_ref())?;
        inject(&mut base, &experts, args.q_init.unwrap_or(spec.expert_q))?;
    }
    let rules = base.len();
    let mut q = QFunction::new(base, config.five().clone()).map_err(|e| CliError::Input(e.to_string()))?;
    let outcome = evaluate_greedy(environment.as_mut(), &config, &mut q, args.seed)?;
    let ending = match (spec.terminal, outcome.terminated) {
        (terminal, true) => terminal.word(),
        (Terminal::Goal, false) => "did not reach the goal",
        (_, false) => "lasted to the end",
    };
    println!("greedy episode with {rules} rules: {} steps, reward {}, {ending}", outcome.steps, outcome.reward);
    if outcome.succeeded { Ok(()) } else { Err(CliError::Run(format!("the greedy episode {ending}"))) }
}

use super::CliError;
use super::setup::{Setup, load_experts, load_with_rule_base};
use clap::Args;
use hfriq::env::Terminal;
use hfriq::learn::{RunBuilder, evaluate_greedy};
use hfriq::registry;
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
    #[arg(long, value_name = "Q", allow_negative_numbers = true, value_parser = super::finite_number)]
    q_init: Option<f64>,
    /// Seed of the environment's reset.
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = super::seed_number)]
    seed: u64,
    #[command(flatten)]
    setup: Setup,
}

/// One greedy episode with learning off; exit 1 when it fails (does not reach the goal, or
/// ends in a failure state).
pub fn run(args: EvaluateArgs) -> Result<(), CliError> {
    let (mut environment, params, base) = match &args.rules {
        Some(path) => {
            let (environment, params, base) = load_with_rule_base(path, &args.setup)?;
            (environment, params, Some(base))
        }
        None => {
            let (environment, params) = args.setup.load()?;
            let params = args.setup.settled(params, environment.as_ref())?;
            (environment, params, None)
        }
    };
    let spec = environment.spec().clone();
    let mut run = RunBuilder::new(params, &spec);
    let config = run.config()?;
    if let Some(base) = base {
        run = run.starting_from(base);
    }
    if let Some(path) = &args.expert {
        run = run.experts(
            load_experts(path, config.params(), environment.as_ref())?,
            args.q_init.unwrap_or_else(|| registry::expert_q(&spec)),
        );
    }
    let mut learner = run.learner()?;
    let rules = learner.rule_base().len();
    let outcome = evaluate_greedy(environment.as_mut(), &config, learner.q_function_mut(), args.seed)?;
    let ending = match (spec.terminal, outcome.terminated) {
        (terminal, true) => terminal.word(),
        (Terminal::Goal, false) => "did not reach the goal",
        (Terminal::Upright, false) if outcome.succeeded => "ended upright",
        (Terminal::Upright, false) => "did not end upright",
        (_, false) => "lasted to the end",
    };
    outln!("greedy episode with {rules} rules: {} steps, reward {}, {ending}", outcome.steps, outcome.reward);
    if outcome.succeeded { Ok(()) } else { Err(CliError::Run(format!("the greedy episode {ending}"))) }
}

use super::CliError;
use super::setup::{Setup, load_with_rule_base};
use clap::Args;
use hfriq::reduce::{Acceptance, DEFAULT_TOLERANCE_SHARE, ReductionParams, Strategy, reduce};
use hfriq::rules::save_rule_base;
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::PathBuf;

/// `--strategy`: the library's [`Strategy`] as a command-line value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum StrategyArg {
    /// One rule at a time, smallest |q| first.
    SmallestQ,
    /// One rule at a time, largest |q| first.
    LargestQ,
    /// A whole group, then its halves, recursively.
    HalfGroup,
    /// The fewest clusters of rules whose representatives pass the test.
    Cluster,
}

impl From<StrategyArg> for Strategy {
    fn from(s: StrategyArg) -> Self {
        match s {
            StrategyArg::SmallestQ => Strategy::SmallestQ,
            StrategyArg::LargestQ => Strategy::LargestQ,
            StrategyArg::HalfGroup => Strategy::HalfGroup,
            StrategyArg::Cluster => Strategy::Cluster,
        }
    }
}

#[derive(Debug, Args)]
pub struct ReduceArgs {
    /// The learned rule base (from `hfriq train --save`).
    input: PathBuf,
    /// Removal order.
    #[arg(long, value_enum, default_value = "smallest-q")]
    strategy: StrategyArg,
    /// Where to write the reduced rule base.
    #[arg(long, value_name = "PATH")]
    out: PathBuf,
    /// Reward tolerance of the acceptance test (default: 0.15 of the environment's reward
    /// scale; Mountain car 1500, cart-pole and Acrobot 75).
    #[arg(long)]
    tolerance: Option<f64>,
    /// Use the reference framework's acceptance test (steps no more than the unreduced base's,
    /// |reward change| within the tolerance) instead of "no worse than the tolerance".
    #[arg(long)]
    reference_test: bool,
    /// Let corner rules be removed too.
    #[arg(long)]
    remove_corners: bool,
    #[command(flatten)]
    setup: Setup,
}

pub fn run(args: ReduceArgs) -> Result<(), CliError> {
    super::check_output(&args.out)?;
    super::check_not_input(&args.out, &args.input)?;
    let (mut environment, params, base) = load_with_rule_base(&args.input, &args.setup)?;
    let spec = environment.spec().clone();
    let tolerance = args.tolerance.unwrap_or(DEFAULT_TOLERANCE_SHARE * spec.reward_scale);
    if !(tolerance.is_finite() && tolerance >= 0.0) {
        return Err(CliError::Input(format!("--tolerance {tolerance} must be a non-negative number")));
    }
    let config = params.check_for(&spec)?;
    let bar = ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{spinner} {pos} evaluations [{elapsed_precise}]")
            .unwrap_or_else(|_| ProgressStyle::default_spinner()),
    );
    let reduction = ReductionParams {
        strategy: args.strategy.into(),
        tolerance,
        acceptance: if args.reference_test { Acceptance::Reference } else { Acceptance::NoWorseThan },
        remove_corners: args.remove_corners,
    };
    let (reduced, report) =
        reduce(&base, &config, environment.as_mut(), reduction, &mut |n| bar.set_position(n as u64))?;
    bar.finish_and_clear();
    save_rule_base(&reduced, &args.out)?;
    outln!(
        "{} -> {} rules; greedy episode {} steps, reward {} -> {} steps, reward {}; same greedy action on {:.1}% of probe states ({} evaluations)",
        report.rules_before,
        report.rules_after,
        report.before.steps,
        report.before.reward,
        report.after.steps,
        report.after.reward,
        100.0 * report.policy_agreement,
        report.evaluations
    );
    Ok(())
}

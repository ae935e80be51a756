use super::CliError;
use super::setup::Setup;
use clap::Args;

#[derive(Debug, Args)]
pub struct ParamsArgs {
    /// Print the parameters with the knowledge-base optimisation turned on.
    #[arg(long)]
    optimize: bool,
    #[command(flatten)]
    setup: Setup,
}

/// Print a preset's parameters as JSON, to edit and pass back with `--params`.
pub fn run(args: ParamsArgs) -> Result<(), CliError> {
    let (environment, mut params) = args.setup.load()?;
    if args.optimize {
        params.optimize_for(environment.spec());
    }
    let params = args.setup.settled(params, environment.as_ref())?;
    let text = serde_json::to_string_pretty(&params).map_err(|e| CliError::Run(e.to_string()))?;
    outln!("{text}");
    Ok(())
}

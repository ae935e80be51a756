use super::CliError;
use clap::Args;
use hfriq::rules::{load_rule_base, render_csv, render_table};
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct ShowArgs {
    /// A rule-base file written by `hfriq train --save`.
    path: PathBuf,
    /// Print `id,kind,<dimensions>,q` with full precision instead of the table.
    #[arg(long)]
    csv: bool,
}

pub fn run(args: ShowArgs) -> Result<(), CliError> {
    if args.path.extension().is_some_and(|e| e == "rules") {
        // An expert file is text, not a rule base: say which command reads it.
        return Err(CliError::Input(format!(
            "{}: an expert rules file; show reads rule bases (.json, .zip), and `hfriq experts check` judges expert rules",
            args.path.display()
        )));
    }
    let base = load_rule_base(&args.path)?;
    crate::cli::print_out(&if args.csv { render_csv(&base) } else { render_table(&base) })?;
    Ok(())
}

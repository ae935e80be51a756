use super::setup::{Setup, load_with_rule_base};
use super::{CliError, write_file};
use clap::Args;
use hfriq::fri::Five;
use hfriq::knowledge::{report_csv, report_markdown, validation_report};
use hfriq::plot::{most_moved_dimensions, validation_svg};
use hfriq::rules::RuleBase;
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct ReportArgs {
    /// A rule base saved by `hfriq train --save` after learning with expert rules.
    run: PathBuf,
    /// The Markdown report; a CSV and an SVG plot are written beside it.
    #[arg(long, value_name = "PATH.md")]
    out: PathBuf,
    #[command(flatten)]
    setup: Setup,
}

pub fn run(args: ReportArgs) -> Result<(), CliError> {
    super::check_output(&args.out)?;
    let (environment, params, base) = load_with_rule_base(&args.run, &args.setup)?;
    let spec = environment.spec();
    let config = params.check_for(spec)?;
    let title = format!("Expert validation report for {}", args.run.display());
    write_report(&base, config.five(), &spec.actions, &spec.name, &args.out, &title)
}

/// Write the validation report of `base` to `out` (Markdown), with `.csv` and `.svg` beside
/// it; the plot is in the plane of the two state dimensions in which the rules moved most.
pub fn write_report(
    base: &RuleBase,
    five: &Five,
    actions: &[f64],
    env: &str,
    out: &Path,
    title: &str,
) -> Result<(), CliError> {
    let rows = validation_report(base, five, actions).map_err(|e| CliError::Input(e.to_string()))?;
    if rows.is_empty() {
        return Err(CliError::Input("the rule base has no injected expert rules to report on".into()));
    }
    let names: Vec<String> = base.dimensions().iter().map(|d| d.name.clone()).collect();
    let axes = most_moved_dimensions(&rows, base.dimensions());
    let svg = validation_svg(&rows, base, actions, axes, env, title).map_err(|e| CliError::Run(e.to_string()))?;
    write_file(out, report_markdown(&rows, base.dimensions(), title).as_bytes())?;
    write_file(&out.with_extension("csv"), report_csv(&rows, &names).as_bytes())?;
    write_file(&out.with_extension("svg"), svg.as_bytes())?;
    Ok(())
}

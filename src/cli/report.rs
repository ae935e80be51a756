use super::CliError;
use super::setup::{Setup, load_with_rule_base};
use clap::Args;
use hfriq::fri::Five;
use hfriq::plot::{PlotError, ValidationReport};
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
    // The Markdown at --out, its CSV and SVG beside it: three files, none the input.
    let [markdown, csv, svg] = ValidationReport::files(&args.out);
    super::check_outputs(&[("--out", Some(&markdown)), ("--out's CSV", Some(&csv)), ("--out's SVG", Some(&svg))])?;
    for out in [&markdown, &csv, &svg] {
        super::check_not_input(out, &args.run)?;
    }
    let (environment, params, base) = load_with_rule_base(&args.run, &args.setup)?;
    let spec = environment.spec();
    let config = params.check_for(spec)?;
    let title = format!("Expert validation report for {}", args.run.display());
    write_report(&base, config.five(), &spec.actions, &spec.name, &args.out, &title).map_err(|e| match e {
        CliError::Input(message) => CliError::Input(format!("{}: {message}", args.run.display())),
        other => other,
    })
}

/// Write the validation report of `base` to `out` (Markdown), with `.csv` and `.svg` beside
/// it ([`ValidationReport`]).
pub fn write_report(
    base: &RuleBase,
    five: &Five,
    actions: &[f64],
    env: &str,
    out: &Path,
    title: &str,
) -> Result<(), CliError> {
    let report = ValidationReport::of(base, five, actions, env, title).map_err(|e| match e {
        PlotError::Draw(_) => CliError::Run(e.to_string()),
        other => CliError::Input(other.to_string()),
    })?;
    report.write(out).map_err(|(path, e)| super::io_error(&e, format!("{}: {e}", path.display())))
}

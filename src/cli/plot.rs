use super::setup::{Setup, load_with_rule_base};
use super::{CliError, write_file};
use clap::{Args, Subcommand};
use hfriq::env::EnvSpec;
use hfriq::experiment::{comparison_curves_of, learning_curves_of};
use hfriq::fri::Five;
use hfriq::knowledge::validation_report;
use hfriq::learn::QFunction;
use hfriq::plot::{
    Plane, PlotError, most_moved_dimensions, policy_map_svg, read_run_log, run_curves_svg, validation_svg,
    value_map_svg,
};
use hfriq::rules::RuleBase;
use hfriq::run::{Convergence, EpisodeRecord, RunSummary};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct PlotArgs {
    #[command(subcommand)]
    figure: Figure,
}

#[derive(Debug, Subcommand)]
enum Figure {
    /// The greedy action over a grid of a state plane, the rules on top.
    Policy(MapArgs),
    /// The largest Q value over the actions on a grid of a state plane, as a heat map.
    Value(MapArgs),
    /// Steps, total reward and rules per episode of a run's log (`train --jsonl`, or a run
    /// folder's episodes.jsonl).
    Run {
        /// The JSONL log, or a run folder (its episodes.jsonl).
        log: PathBuf,
        /// The SVG file to write.
        #[arg(long, value_name = "FILE.svg")]
        out: PathBuf,
    },
    /// An experiment folder's learning curves (its runs.jsonl and config.json): a panel per
    /// case, median and inter-quartile band.
    Experiment {
        /// A folder written by `hfriq experiment table1`, `run`, `collect` or `sweep`.
        dir: PathBuf,
        /// The SVG file to write.
        #[arg(long, value_name = "FILE.svg")]
        out: PathBuf,
    },
    /// A comparison folder's learners' curves (`hfriq experiment compare`): a panel per task,
    /// the learners' medians of the stop test's mean reward against environment steps.
    Comparison {
        /// A folder written by `hfriq experiment compare`.
        dir: PathBuf,
        /// The SVG file to write.
        #[arg(long, value_name = "FILE.svg")]
        out: PathBuf,
    },
    /// The expert validation plot of a saved run: where each injected rule went, and its fate.
    Validation(ValidationArgs),
}

#[derive(Debug, Args)]
struct ValidationArgs {
    /// A rule base saved by `hfriq train --save` after learning with expert rules.
    rules: PathBuf,
    /// The state dimension along the x axis (default: the one in which the rules moved most).
    #[arg(long, value_name = "NAME")]
    x: Option<String>,
    /// The state dimension along the y axis (default: the one in which they moved next most).
    #[arg(long, value_name = "NAME")]
    y: Option<String>,
    /// The SVG file to write.
    #[arg(long, value_name = "FILE.svg")]
    out: PathBuf,
    #[command(flatten)]
    setup: Setup,
}

#[derive(Debug, Args)]
struct MapArgs {
    /// A rule base saved by `hfriq train --save` (or a run folder's rules.json), interpolated
    /// as --env and --preset (or --params) say: give those it was trained with.
    rules: PathBuf,
    /// The state dimension along the x axis (default: the first).
    #[arg(long, value_name = "NAME")]
    x: Option<String>,
    /// The state dimension along the y axis (default: the first other than x).
    #[arg(long, value_name = "NAME")]
    y: Option<String>,
    /// Fix another state dimension at a value (default: the middle of its range); repeatable.
    #[arg(long = "at", value_name = "NAME=VALUE", allow_hyphen_values = true)]
    at: Vec<String>,
    /// Grid cells along the x axis (along y nine tenths of it).
    #[arg(long, default_value_t = 200, value_parser = clap::value_parser!(u16).range(10..=1000))]
    resolution: u16,
    /// The SVG file to write.
    #[arg(long, value_name = "FILE.svg")]
    out: PathBuf,
    #[command(flatten)]
    setup: Setup,
}

pub fn run(args: PlotArgs) -> Result<(), CliError> {
    match args.figure {
        Figure::Policy(map) => draw_map(&map, true),
        Figure::Value(map) => draw_map(&map, false),
        Figure::Run { log, out } => {
            // Titled by what was named; a run folder stands for its log.
            let title = format!("Training run: {}", file_name(&log));
            let log = if log.is_dir() { log.join("episodes.jsonl") } else { log };
            super::check_not_input(&out, &log)?;
            let run = read_run_log(&log).map_err(|e| match hfriq::read_text_bounded(&log) {
                // A rule base is not a log: say so, rather than where its JSON stops being JSONL.
                Ok(text) if text.trim_start().starts_with('{') && text.contains("\"hfriq-rule-base\"") => {
                    CliError::Input(format!(
                        "{}: is a rule base, not a run's log (train --jsonl, or a run folder's episodes.jsonl); draw it with `hfriq plot policy`",
                        log.display()
                    ))
                }
                _ => plot_error(&log, e),
            })?;
            let svg = run_curves_svg(&run, &title).map_err(|e| plot_error(&log, e))?;
            write_file(&out, svg.as_bytes())
        }
        Figure::Experiment { dir, out } => {
            let svg = learning_curves_of(&dir).map_err(|e| CliError::Input(e.to_string()))?;
            write_file(&out, svg.as_bytes())
        }
        Figure::Comparison { dir, out } => {
            let svg = comparison_curves_of(&dir).map_err(|e| CliError::Input(e.to_string()))?;
            write_file(&out, svg.as_bytes())
        }
        Figure::Validation(args) => draw_validation(&args),
    }
}

/// The figures of a run's folder, `curves.svg` and `policy.svg` ([`hfriq::plot::write_run_figures`]).
pub fn write_run_figures(
    dir: &Path,
    episodes: &[EpisodeRecord],
    summary: &RunSummary,
    base: &RuleBase,
    five: &Five,
    spec: &EnvSpec,
    test: &Convergence,
) -> Result<(), CliError> {
    hfriq::plot::write_run_figures(dir, episodes, summary, base, five, spec, test).map_err(|(path, e)| match e {
        PlotError::Write { source, .. } => super::io_error(&source, format!("{}: {source}", path.display())),
        other => plot_error(&path, other),
    })
}

/// The file name of `path` (the whole path if it has none).
fn file_name(path: &Path) -> String {
    path.file_name().map_or_else(|| path.display().to_string(), |f| f.display().to_string())
}

fn draw_validation(args: &ValidationArgs) -> Result<(), CliError> {
    super::check_not_input(&args.out, &args.rules)?;
    let (environment, params, base) = load_with_rule_base(&args.rules, &args.setup)?;
    let spec = environment.spec();
    let config = params.check_for(spec)?;
    let rows = validation_report(&base, config.five(), &spec.actions)
        .map_err(|e| CliError::Input(format!("{}: {e}", args.rules.display())))?;
    if rows.is_empty() {
        return Err(CliError::Input(format!("{}: the rule base has no injected expert rules", args.rules.display())));
    }
    let axes = if args.x.is_none() && args.y.is_none() {
        most_moved_dimensions(&rows, base.dimensions())
    } else {
        let plane = Plane::new(base.dimensions(), args.x.as_deref(), args.y.as_deref(), &[])
            .map_err(|e| plot_error(&args.rules, e))?;
        (plane.x(), plane.y())
    };
    let title = format!("Expert validation of {} ({} rules, {})", file_name(&args.rules), base.len(), spec.name);
    let svg = validation_svg(&rows, &base, &spec.actions, axes, &spec.name, &title)
        .map_err(|e| plot_error(&args.rules, e))?;
    write_file(&args.out, svg.as_bytes())
}

/// A figure's error as the command's: bad input, but for a drawing failure.
fn plot_error(context: &Path, e: PlotError) -> CliError {
    match e {
        PlotError::Draw(_) => CliError::Run(format!("{}: {e}", context.display())),
        PlotError::File { .. } | PlotError::Line { .. } => CliError::Input(e.to_string()),
        other => CliError::Input(format!("{}: {other}", context.display())),
    }
}

fn draw_map(args: &MapArgs, policy: bool) -> Result<(), CliError> {
    super::check_not_input(&args.out, &args.rules)?;
    let (environment, params, base) = load_with_rule_base(&args.rules, &args.setup)?;
    let spec = environment.spec();
    let config = params.check_for(spec)?;
    let at = args.at.iter().map(|s| Plane::parse_setting(s)).collect::<Result<Vec<_>, _>>();
    let at = at.map_err(|e| CliError::Input(format!("--at {e}")))?;
    let n = usize::from(args.resolution);
    let plane = Plane::new(base.dimensions(), args.x.as_deref(), args.y.as_deref(), &at)
        .map_err(|e| plot_error(&args.rules, e))?
        .with_cells(n, n * 9 / 10);
    let name = file_name(&args.rules);
    let rules = base.len();
    let mut q = QFunction::new(base, config.five().clone()).map_err(|e| plot_error(&args.rules, e.into()))?;
    let svg = if policy {
        let title = format!("Greedy policy of {name} ({rules} rules, {})", spec.name);
        policy_map_svg(&mut q, &spec.actions, &plane, &spec.name, &title)
    } else {
        let title = format!("Value of {name} ({rules} rules, {})", spec.name);
        value_map_svg(&mut q, &spec.actions, &plane, &spec.name, &title)
    }
    .map_err(|e| plot_error(&args.rules, e))?;
    write_file(&args.out, svg.as_bytes())
}

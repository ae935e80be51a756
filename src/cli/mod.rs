//! The `hfriq` command line: each command is a thin call into the library.

/// `println!` that returns from the command instead of panicking when standard output fails:
/// quietly when its reader went away, with an error (exit 1) on a full disk.
macro_rules! outln {
    ($($arg:tt)*) => {
        $crate::cli::print_out(&format!("{}\n", format_args!($($arg)*)))?
    };
}

mod env;
mod error;
mod evaluate;
mod experiment;
mod experts;
mod params;
mod plot;
mod progress;
mod reduce;
mod report;
mod setup;
mod show;
mod train;

pub use error::CliError;

use clap::{Parser, Subcommand};
use std::process::ExitCode;

/// Fuzzy-rule-interpolation-based Q-learning with expert knowledge.
#[derive(Debug, Parser)]
#[command(name = "hfriq", version, about, long_about = None)]
pub struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Train an agent (defaults: the friq-reference preset on Mountain car, hfriq with --expert).
    Train(train::TrainArgs),
    /// Print a preset's parameters as JSON (edit them and train with --params FILE).
    Params(params::ParamsArgs),
    /// Print a saved rule base as a readable table (or CSV).
    Show(show::ShowArgs),
    /// Run one greedy episode with learning off (a rule base, perhaps with expert rules).
    Evaluate(evaluate::EvaluateArgs),
    /// Remove rules offline while a greedy episode stays good enough.
    Reduce(reduce::ReduceArgs),
    /// Write the expert validation report of a saved run (Markdown, CSV, SVG).
    Report(report::ReportArgs),
    /// Turn a rule base into state -> action expert rules.
    Distill(experts::DistillArgs),
    /// Figures (SVG): policy and value maps of a rule base, a run's or an experiment's
    /// learning curves, the expert validation plot.
    Plot(plot::PlotArgs),
    /// Experiments: Table 1 over seeds, plans, shards, collection, sweeps.
    Experiment(experiment::ExperimentArgs),
    /// Draw expert bases from a correct one: fragment, partial, random.
    Experts(experts::ExpertsArgs),
    /// The environments: list them, or play a file of actions and print each step.
    Env(env::EnvArgs),
    /// Print a completion script for a shell, e.g. `hfriq completions bash >
    /// ~/.local/share/bash-completion/completions/hfriq`.
    Completions {
        /// The shell.
        #[arg(value_enum)]
        shell: clap_complete::Shell,
    },
}

/// Write `text` to standard output: a closed pipe is [`CliError::ClosedPipe`], another
/// failure (a full disk) a failed run.
fn print_out(text: &str) -> Result<(), CliError> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    out.write_all(text.as_bytes()).and_then(|()| out.flush()).map_err(stdout_error)
}

/// What a failed write to standard output means for the command.
fn stdout_error(e: std::io::Error) -> CliError {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        CliError::ClosedPipe
    } else {
        CliError::Run(format!("standard output: {e}"))
    }
}

/// Write `bytes` to `path` atomically, an error naming the path.
fn write_file(path: &std::path::Path, bytes: &[u8]) -> Result<(), CliError> {
    hfriq::write_atomic(path, bytes).map_err(|e| io_error(&e, format!("{}: {e}", path.display())))
}

/// Check that a file can be written at `path` before the work that makes it: its folder exists
/// and takes new files (a temporary file is made there and removed), and it is not a folder
/// itself.
fn check_output(path: &std::path::Path) -> Result<(), CliError> {
    if let Some(folder) = path.parent().filter(|f| !f.as_os_str().is_empty() && !f.is_dir()) {
        return Err(CliError::Input(format!("{}: the folder {} does not exist", path.display(), folder.display())));
    }
    if path.is_dir() {
        return Err(CliError::Input(format!("{}: is a folder, not a file", path.display())));
    }
    if !is_device(path) {
        let folder = path.parent().filter(|f| !f.as_os_str().is_empty()).unwrap_or(std::path::Path::new("."));
        tempfile::Builder::new()
            .prefix(".hfriq-probe")
            .tempfile_in(folder)
            .map_err(hfriq::without_temporary_path)
            .map_err(|e| io_error(&e, format!("{}: cannot write in {}: {e}", path.display(), folder.display())))?;
    }
    Ok(())
}

/// A flag's number that must be finite (it becomes a rule's value or a table's entry).
fn finite_number(text: &str) -> Result<f64, String> {
    match text.trim().parse::<f64>() {
        Ok(x) if x.is_finite() => Ok(x),
        Ok(_) => Err(format!("{text} must be a finite number")),
        Err(_) => Err(format!("'{text}' is not a number")),
    }
}

/// A flag's seed: a whole number from 0 to 2⁶⁴ − 1.
fn seed_number(text: &str) -> Result<u64, String> {
    text.trim().parse::<u64>().map_err(|_| format!("'{text}' must be a whole number from 0 to {}", u64::MAX))
}

/// A flag's count: a whole number, 0 or more.
fn whole_number(text: &str) -> Result<usize, String> {
    text.trim().parse::<usize>().map_err(|_| format!("'{text}' must be a whole number, 0 or more"))
}

/// Check that `out` is not the file `input` the command reads: a figure, a report or rules
/// in another format written there would replace what they were made from.
fn check_not_input(out: &std::path::Path, input: &std::path::Path) -> Result<(), CliError> {
    check_flag_not_input("--out", out, input)
}

/// [`check_not_input`] for the output flag `flag`.
fn check_flag_not_input(flag: &str, out: &std::path::Path, input: &std::path::Path) -> Result<(), CliError> {
    if same_file(out, input) && !is_device(out) {
        return Err(CliError::Input(format!(
            "{flag} {}: is the input file; name another, or it would be overwritten",
            out.display()
        )));
    }
    Ok(())
}

/// Whether `a` and `b` name one file: the same path, or two that resolve to one.
fn same_file(a: &std::path::Path, b: &std::path::Path) -> bool {
    a == b || std::fs::canonicalize(a).ok().zip(std::fs::canonicalize(b).ok()).is_some_and(|(a, b)| a == b)
}

/// Whether `path` is a device file (/dev/null, /dev/full): written in place, not beside, and
/// shared by any number of outputs.
fn is_device(path: &std::path::Path) -> bool {
    path.starts_with("/dev")
}

/// Check the outputs of a command, each named by its flag: each can be written, and no two
/// name one file (they would overwrite each other).
fn check_outputs(outputs: &[(&str, Option<&std::path::Path>)]) -> Result<(), CliError> {
    let given: Vec<(&str, &std::path::Path)> = outputs.iter().filter_map(|&(flag, p)| Some((flag, p?))).collect();
    for (i, &(flag, path)) in given.iter().enumerate() {
        check_output(path)?;
        if let Some((other_flag, _)) = given[..i].iter().find(|(_, other)| same_file(other, path))
            && !is_device(path)
        {
            return Err(CliError::Input(format!(
                "{other_flag} and {flag} both name {}: one would overwrite the other",
                path.display()
            )));
        }
    }
    Ok(())
}

/// What a failed write means for the command: a path that cannot be written (missing,
/// forbidden, not a file) is bad input; anything else (a full disk, an I/O error) a failed run.
/// `--set` items, `KEY=JSON` each, as the library takes them.
fn parse_settings(items: &[String]) -> Result<Vec<(String, serde_json::Value)>, CliError> {
    items.iter().map(|item| hfriq::learn::parse_setting(item).map_err(|e| CliError::Input(e.to_string()))).collect()
}

fn io_error(e: &std::io::Error, message: String) -> CliError {
    use std::io::ErrorKind::{
        AlreadyExists, FileTooLarge, InvalidData, InvalidFilename, InvalidInput, IsADirectory, NotADirectory, NotFound,
        PermissionDenied, ReadOnlyFilesystem,
    };
    match e.kind() {
        // An input beyond the bound hfriq reads, or not text, is bad input.
        NotFound | PermissionDenied | NotADirectory | IsADirectory | ReadOnlyFilesystem | InvalidInput
        | InvalidFilename | AlreadyExists | FileTooLarge | InvalidData => CliError::Input(message),
        _ => CliError::Run(message),
    }
}

/// Set when SIGINT or SIGTERM arrives (what Ctrl-C and Slurm send); runs poll it at every step.
fn interrupt_flag() -> std::sync::Arc<std::sync::atomic::AtomicBool> {
    use std::sync::atomic::{AtomicBool, Ordering};
    let flag = std::sync::Arc::new(AtomicBool::new(false));
    let handler_flag = std::sync::Arc::clone(&flag);
    // A second handler cannot be installed in one process; then signals keep their default.
    let _ = ctrlc::set_handler(move || handler_flag.store(true, Ordering::SeqCst));
    flag
}

/// The completion script of `shell` on standard output.
fn completions(shell: clap_complete::Shell) -> Result<(), CliError> {
    use clap::CommandFactory;
    let mut script = Vec::new();
    clap_complete::generate(shell, &mut Cli::command(), "hfriq", &mut script);
    print_out(&String::from_utf8_lossy(&script))
}

/// Parse the arguments, run the command, and turn the outcome into an exit code:
/// 0 success, 1 a run that failed, 2 bad usage or bad input.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // Help and version go to stdout: a full disk there is a failure, a closed pipe not.
            return match e.print() {
                Err(io) if !e.use_stderr() && io.kind() != std::io::ErrorKind::BrokenPipe => {
                    eprintln!("hfriq: error: standard output: {io}");
                    ExitCode::from(1)
                }
                _ => ExitCode::from(if e.use_stderr() { 2 } else { 0 }),
            };
        }
    };
    let result = match cli.command {
        Command::Train(args) => train::run(args),
        Command::Completions { shell } => completions(shell),
        Command::Show(args) => show::run(args),
        Command::Params(args) => params::run(args),
        Command::Evaluate(args) => evaluate::run(args),
        Command::Reduce(args) => reduce::run(args),
        Command::Report(args) => report::run(args),
        Command::Distill(args) => experts::distill_run(args),
        Command::Experts(args) => experts::experts_run(args),
        Command::Plot(args) => plot::run(args),
        Command::Experiment(args) => experiment::run(args),
        Command::Env(args) => env::run(args),
    };
    match result {
        Ok(()) | Err(CliError::ClosedPipe) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("hfriq: error: {e}");
            ExitCode::from(e.exit_code())
        }
    }
}

//! `hfriq env list` and `hfriq env rollout`: the environments as a user can check them against
//! Gymnasium.

use super::CliError;
use clap::{Args, Subcommand};
use hfriq::env::{ActionSpace, Environment, StepOutcome};
use hfriq::registry;
use serde::Serialize;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct EnvArgs {
    #[command(subcommand)]
    command: EnvCommand,
}

#[derive(Debug, Subcommand)]
enum EnvCommand {
    /// List the environments with their observations, actions and time limits.
    List,
    /// Play a file of actions (one a line, Gymnasium's encoding) from `reset(seed)` and print
    /// one JSON line per step.
    Rollout(RolloutArgs),
}

#[derive(Debug, Args)]
struct RolloutArgs {
    /// Environment name (`hfriq env list`).
    #[arg(long)]
    env: String,
    /// The seed of the reset (Gymnasium's `env.reset(seed=S)`).
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = super::seed_number)]
    seed: u64,
    /// One action a line: a discrete index, or a value of a continuous action space; blank lines
    /// and lines starting with `#` are skipped.
    #[arg(long, value_name = "FILE")]
    actions: PathBuf,
    /// Print the reset observation first, as `{"observation":[...],"reset":true}`.
    #[arg(long)]
    print_reset: bool,
}

pub fn run(args: EnvArgs) -> Result<(), CliError> {
    match args.command {
        EnvCommand::List => list(),
        EnvCommand::Rollout(args) => rollout(&args),
    }
}

fn list() -> Result<(), CliError> {
    for entry in registry::entries() {
        let (name, environment) = (entry.id, (entry.make)());
        let spec = environment.spec();
        let observation: Vec<&str> = spec.observation.iter().map(|d| d.name.as_str()).collect();
        let actions = match spec.action_space {
            ActionSpace::Discrete => format!("{} in 0..{}", spec.action_name, spec.actions.len()),
            ActionSpace::Continuous { lo, hi } => {
                format!("{} in [{lo}, {hi}] (FRIQ uses {:?})", spec.action_name, spec.actions)
            }
        };
        let limit = spec.time_limit.map_or("none".to_string(), |l| l.to_string());
        outln!("{name:<18} {}", entry.about);
        outln!("{:<18} observation ({}), action {actions}, time limit {limit}", "", observation.join(", "));
    }
    Ok(())
}

/// An action as Gymnasium takes it.
#[derive(Debug, Clone, Copy)]
enum Action {
    Index(usize),
    Value(f64),
}

fn parse_action(text: &str, environment: &dyn Environment, at: &str) -> Result<Action, CliError> {
    let spec = environment.spec();
    match spec.action_space {
        ActionSpace::Discrete => {
            let n = spec.actions.len();
            match text.parse::<usize>() {
                Ok(i) if i < n => Ok(Action::Index(i)),
                _ => Err(CliError::Input(format!(
                    "{at}: action '{text}' is not in the action set of {}: an integer 0..={}",
                    spec.name,
                    n - 1
                ))),
            }
        }
        ActionSpace::Continuous { lo, hi } => match text.parse::<f64>() {
            Ok(x) if (lo..=hi).contains(&x) => Ok(Action::Value(x)),
            _ => Err(CliError::Input(format!(
                "{at}: action '{text}' is not in the action space of {}: a number in [{lo}, {hi}]",
                spec.name
            ))),
        },
    }
}

fn read_actions(path: &Path, environment: &dyn Environment) -> Result<Vec<Action>, CliError> {
    // Bounded, so that an endless file (`/dev/zero`, one line without end) is refused.
    let text = hfriq::read_text_bounded(path).map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
    let mut actions = Vec::new();
    for (index, line) in text.lines().enumerate() {
        let at = format!("{}:{}", path.display(), index + 1);
        let text = line.trim();
        if text.is_empty() || text.starts_with('#') {
            continue;
        }
        actions.push(parse_action(text, environment, &at)?);
    }
    Ok(actions)
}

#[derive(Serialize)]
struct StepLine<'a> {
    observation: &'a [f64],
    reward: f64,
    terminated: bool,
    truncated: bool,
}

#[derive(Serialize)]
struct ResetLine<'a> {
    observation: &'a [f64],
    reset: bool,
}

fn rollout(args: &RolloutArgs) -> Result<(), CliError> {
    let mut environment = registry::make(&args.env)?;
    let actions = read_actions(&args.actions, environment.as_ref())?;
    let mut observation = vec![0.0; environment.spec().observation.len()];
    environment.reset(Some(args.seed), &mut observation);
    let stdout = std::io::stdout();
    let mut out = std::io::BufWriter::new(stdout.lock());
    if args.print_reset {
        json_line(&mut out, &ResetLine { observation: &observation, reset: true })?;
    }
    for (k, &action) in actions.iter().enumerate() {
        let outcome: StepOutcome = match action {
            Action::Index(i) => environment.step(i, &mut observation),
            Action::Value(x) => environment
                .step_continuous(x, &mut observation)
                .ok_or_else(|| CliError::Input(format!("{} takes discrete actions", args.env)))?,
        };
        json_line(
            &mut out,
            &StepLine {
                observation: &observation,
                reward: outcome.reward,
                terminated: outcome.terminated,
                truncated: outcome.truncated,
            },
        )?;
        if outcome.terminated || outcome.truncated {
            let left = actions.len() - k - 1;
            if left > 0 {
                let why = if outcome.terminated { "terminated" } else { "truncated" };
                eprintln!("hfriq: the episode {why} at step {}; {left} actions were not played", k + 1);
            }
            break;
        }
    }
    out.flush().map_err(super::stdout_error)
}

fn json_line(out: &mut impl Write, value: &impl Serialize) -> Result<(), CliError> {
    let mut line = serde_json::to_string(value).map_err(|e| CliError::Run(format!("writing the rollout: {e}")))?;
    line.push('\n');
    out.write_all(line.as_bytes()).map_err(super::stdout_error)
}

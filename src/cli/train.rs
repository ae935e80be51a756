use super::CliError;
use super::progress::ProgressObserver;
use super::setup::{Setup, load_experts};
use crate::knowledge::inject;
use crate::learn::{FriqLearner, JsonlObserver, Observer, Trainer};
use crate::rules::save_rule_base;
use clap::Args;
use std::path::PathBuf;

#[derive(Debug, Args)]
pub struct TrainArgs {
    #[command(flatten)]
    setup: Setup,
    /// Expert rule file to start from (HFRIQ; run case II).
    #[arg(long, value_name = "FILE.rules")]
    expert: Option<PathBuf>,
    /// Knowledge-base optimisation (run case III): gradient tuning of the rules near the
    /// observation and merging of close rules, with the paper's parameters.
    #[arg(long)]
    optimize: bool,
    /// Initial consequent of expert rules (default: the environment's largest reward).
    #[arg(long, value_name = "Q", allow_negative_numbers = true)]
    q_init: Option<f64>,
    /// Seed of every random stream of the run.
    #[arg(long, default_value_t = 0, allow_negative_numbers = true)]
    seed: u64,
    /// Episodes at most (overrides the preset).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    max_episodes: Option<usize>,
    /// Steps per episode (overrides the preset).
    #[arg(long, value_name = "N", allow_negative_numbers = true)]
    max_steps: Option<usize>,
    /// Write one JSON object per episode and a summary line to PATH (`-` for stdout).
    #[arg(long, value_name = "PATH")]
    jsonl: Option<PathBuf>,
    /// Write the expert validation report (Markdown; CSV and SVG beside it).
    #[arg(long, value_name = "PATH.md", requires = "expert")]
    report: Option<PathBuf>,
    /// Save the final rule base (JSON, see `hfriq show`).
    #[arg(long, value_name = "PATH")]
    save: Option<PathBuf>,
    /// No per-episode lines (the progress bar and errors still show).
    #[arg(long, short)]
    quiet: bool,
}

pub fn run(args: TrainArgs) -> Result<(), CliError> {
    let (mut environment, mut params) = args.setup.load()?;
    let spec = environment.spec().clone();
    if let Some(n) = args.max_episodes {
        params.max_episodes = n;
    }
    if let Some(n) = args.max_steps {
        params.max_steps = n;
    }
    if args.optimize {
        params.optimize();
    }
    let max_episodes = params.max_episodes;
    let config = params.check(spec.observation.len(), &spec.actions)?;
    let mut initial = config.corner_rule_base();
    if let Some(path) = &args.expert {
        let experts = load_experts(path, config.params(), environment.as_ref())?;
        let q_init = args.q_init.unwrap_or(spec.max_reward);
        if !q_init.is_finite() {
            return Err(CliError::Input(format!("--q-init {q_init} must be a finite number")));
        }
        inject(&mut initial, &experts, q_init)?;
    }
    let mut trainer = Trainer::new(FriqLearner::new(config, initial)?, args.seed);

    let jsonl_to_stdout = args.jsonl.as_deref().is_some_and(|p| p.as_os_str() == "-");
    let mut progress = ProgressObserver::new(max_episodes, jsonl_to_stdout, args.quiet);
    // To stdout the lines stream as they come; to a file they are written whole at the end,
    // atomically, so a reader never sees a torn log.
    let mut jsonl = args.jsonl.as_ref().map(|_| {
        JsonlObserver::new(if jsonl_to_stdout { Sink::Stdout(std::io::stdout()) } else { Sink::Buffer(Vec::new()) })
    });
    let summary = {
        let mut observers: Vec<&mut dyn Observer> = vec![&mut progress];
        if let Some(j) = jsonl.as_mut() {
            observers.push(j);
        }
        trainer.run(environment.as_mut(), &mut observers)?
    };
    if let (Some(path), Some(j)) = (&args.jsonl, jsonl) {
        let out = j.finish().map_err(|e| CliError::Run(format!("{}: {e}", path.display())))?;
        if let Sink::Buffer(bytes) = out {
            crate::write_atomic(path, &bytes).map_err(|e| CliError::Input(format!("{}: {e}", path.display())))?;
        }
    }
    if let Some(path) = &args.save {
        save_rule_base(trainer.learner().rule_base(), path)?;
    }
    if let (Some(path), Some(expert)) = (&args.report, &args.expert) {
        let title = format!(
            "Expert validation report: {} ({} episodes, {} rules)",
            expert.display(),
            summary.episodes,
            summary.rules
        );
        let learner = trainer.learner();
        super::report::write_report(learner.rule_base(), learner.config().five(), &spec.actions, path, &title)?;
    }
    let _ = summary;
    Ok(())
}

/// Where JSONL goes: straight to stdout, or into a buffer written atomically at the end.
enum Sink {
    Stdout(std::io::Stdout),
    Buffer(Vec<u8>),
}

impl std::io::Write for Sink {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            Sink::Stdout(s) => s.write(buf),
            Sink::Buffer(b) => b.write(buf),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Sink::Stdout(s) => s.flush(),
            Sink::Buffer(_) => Ok(()),
        }
    }
}

use super::progress::ProgressObserver;
use super::setup::{Setup, load_experts};
use super::{CliError, write_file};
use clap::Args;
use hfriq::baseline::TileSarsa;
use hfriq::learn::{CHECKPOINT_FILE, FriqLearner, RUN_FILES, ResumedRun, RunBuilder, RunFolder};
use hfriq::registry;
use hfriq::rules::save_rule_base;
use hfriq::run::{EndReason, Flow, JsonlObserver, Observer, Trainer};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::Ordering;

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
    /// Initial consequent of expert rules (default: the environment's expert q, e.g. 1000 on Mountain car).
    #[arg(long, value_name = "Q", allow_negative_numbers = true, value_parser = super::finite_number, requires = "expert")]
    q_init: Option<f64>,
    /// Seed of every random stream of the run.
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = super::seed_number)]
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
    /// Write the expert validation report (Markdown; CSV and SVG beside it); with --expert, or
    /// with --resume of a run that has expert rules.
    #[arg(long, value_name = "PATH.md")]
    report: Option<PathBuf>,
    /// Folder of the run: `checkpoint.json` (with --checkpoint-every, and at the end),
    /// `episodes.jsonl`, `rules.json`, and the figures `curves.svg` (steps, reward and rules
    /// per episode) and `policy.svg` (the greedy policy over the two state dimensions with the most terms).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Write a checkpoint every K episodes (needs --out).
    #[arg(long, value_name = "K", requires = "out", value_parser = clap::value_parser!(u64).range(1..))]
    checkpoint_every: Option<u64>,
    /// Continue the run saved in DIR (its parameters, state and checkpoint interval) to the
    /// same end as if it had never stopped. Of the run's flags only --max-episodes may change
    /// (to go on further); the outputs (--jsonl, --save, --report) are the resumed run's.
    #[arg(
        long,
        value_name = "DIR",
        conflicts_with_all = ["out", "expert", "optimize", "q_init", "seed", "max_steps", "env", "preset", "params", "set"]
    )]
    resume: Option<PathBuf>,
    /// Replace the run that --out already holds (without it, a folder with a run in it is
    /// refused: continue that run with --resume).
    #[arg(long, requires = "out")]
    force: bool,
    /// Save the final rule base (JSON, see `hfriq show`).
    #[arg(long, value_name = "PATH")]
    save: Option<PathBuf>,
    /// No per-episode lines (the summary line, the progress bar and errors still show).
    #[arg(long, short)]
    quiet: bool,
    /// The learner: FRIQ (with its presets, experts and optimisation), or the tile-coding
    /// Sarsa(λ) baseline (8 tilings, λ = 0.9) with the budget, γ and stop test of the
    /// environment's FRIQ preset.
    #[arg(long, value_enum, default_value_t = Learner::Friq)]
    learner: Learner,
}

/// The learners `train` runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum)]
enum Learner {
    /// FRIQ-learning.
    Friq,
    /// Linear Sarsa(λ) over tile coding.
    TileSarsa,
}

pub fn run(args: TrainArgs) -> Result<(), CliError> {
    if args.learner == Learner::TileSarsa {
        return run_baseline(&args);
    }
    if args.report.is_some() && args.expert.is_none() && args.resume.is_none() {
        return Err(CliError::Input(
            "--report: a report of expert rules needs --expert (or --resume of a run with expert rules)".into(),
        ));
    }
    // An output that cannot be written fails now, not after the run.
    let report = args.report.as_deref().map(hfriq::plot::ValidationReport::files);
    let report_file = |k: usize| report.as_ref().map(|files| files[k].as_path());
    let outputs = [
        ("--save", args.save.as_deref()),
        ("--report", report_file(0)),
        ("--report's CSV", report_file(1)),
        ("--report's SVG", report_file(2)),
        ("--jsonl", args.jsonl.as_deref().filter(|p| p.as_os_str() != "-")),
    ];
    super::check_outputs(&outputs)?;
    if let Some(dir) = args.out.as_deref().or(args.resume.as_deref()) {
        check_outside_run_folder(dir, &outputs)?;
    }
    // A folder holds one run at a time: its lock is held until this command ends.
    let OpenRun { mut environment, mut trainer, episodes, out, every, lock: _lock } = open_run(&args)?;
    let spec = environment.spec().clone();
    let max_episodes = trainer.learner().config().params().episode.max_episodes;
    // The JSONL log covers the whole run, the episodes before a resume too.
    let earlier = episodes.clone();
    let mut folder = out.as_deref().map(|dir| RunFolder::create(dir, every, episodes)).transpose()?;
    if let Some(folder) = folder.as_mut() {
        folder.remember(&trainer, environment.as_ref());
    }
    let interrupted = super::interrupt_flag();
    // A signal inside a long episode ends it at the next step.
    trainer.set_interrupt(Arc::clone(&interrupted));

    let mut progress =
        ProgressObserver::new(max_episodes, jsonl_to_stdout(&args), args.quiet, environment.spec().terminal);
    let mut jsonl = open_jsonl(&args);
    if let Some(j) = jsonl.as_mut() {
        for record in &earlier {
            j.on_episode(record);
        }
    }
    let outcome = {
        let mut observers: Vec<&mut dyn Observer> = vec![&mut progress];
        if let Some(j) = jsonl.as_mut() {
            observers.push(j);
        }
        trainer.run_until(environment.as_mut(), &mut observers, |trainer, environment, record| {
            let stop = !trainer.is_done() && interrupted.load(Ordering::SeqCst);
            if let Some(folder) = folder.as_mut() {
                folder.after_episode(trainer, environment, record, stop)?;
            }
            Ok::<_, CliError>(if stop { Flow::Stop } else { Flow::Continue })
        })
    };
    // Interrupted between two episodes (the hook stopped the run; its checkpoint is written)
    // or inside one (the run resumes from where it stood before it).
    let interruption = match outcome {
        Err(CliError::Interrupted(message)) => {
            if let Some(folder) = &folder {
                folder.save_last_checkpoint()?;
            }
            Err(message)
        }
        Ok(outcome) if outcome.reason == EndReason::Stopped => {
            Err(format!("interrupted after episode {}", trainer.episodes()))
        }
        other => Ok(other?),
    };
    let summary = match interruption {
        Ok(outcome) => outcome.summary,
        Err(message) => {
            // What the run did is kept: the log so far and the rule base as it stands.
            if let (Some(path), Some(j)) = (&args.jsonl, jsonl)
                && let Ok(Sink::Buffer(bytes)) = j.finish()
            {
                write_file(path, &bytes)?;
            }
            if let Some(path) = &args.save {
                save_rule_base(trainer.learner().rule_base(), path)?;
            }
            write_report(&args, &trainer, &spec, trainer.summary().episodes, trainer.learner().rule_base().len())?;
            let resume = out.as_ref().map_or(String::new(), |d| format!("; resume with --resume {}", d.display()));
            return Err(CliError::Interrupted(format!("{message}{resume}")));
        }
    };
    if let (Some(path), Some(j)) = (&args.jsonl, jsonl) {
        finish_jsonl(path, j)?;
    }
    if let (Some(folder), Some(dir)) = (folder.as_mut(), out.as_deref()) {
        folder.finish(&trainer, environment.as_ref(), &summary)?;
        let learner = trainer.learner();
        let five = learner.config().five();
        super::plot::write_run_figures(
            dir,
            folder.episodes(),
            &summary,
            learner.rule_base(),
            five,
            &spec,
            &learner.config().params().convergence,
        )?;
    }
    if let Some(path) = &args.save {
        save_rule_base(trainer.learner().rule_base(), path)?;
    }
    write_report(&args, &trainer, &spec, summary.episodes, summary.rules)?;
    // The run's files are written first: what it did is kept whoever stopped reading.
    progress.take_failure().map_or(Ok(()), |e| Err(super::stdout_error(e)))
}

/// The expert validation report of `--report`, if asked for, of the rule base as it stands.
fn write_report(
    args: &TrainArgs,
    trainer: &Trainer<FriqLearner>,
    spec: &hfriq::env::EnvSpec,
    episodes: usize,
    rules: usize,
) -> Result<(), CliError> {
    let Some(path) = &args.report else { return Ok(()) };
    let experts = match (&args.expert, &args.resume) {
        (Some(expert), _) => expert.display().to_string(),
        (None, Some(dir)) => format!("the run in {}", dir.display()),
        (None, None) => return Ok(()),
    };
    let title = format!("Expert validation report: {experts} ({episodes} episodes, {rules} rules)");
    let learner = trainer.learner();
    super::report::write_report(learner.rule_base(), learner.config().five(), &spec.actions, &spec.name, path, &title)
}

/// `train --learner tile-sarsa`: the baseline in the same protocol, with FRIQ's flags that
/// do not apply to it refused by name.
fn run_baseline(args: &TrainArgs) -> Result<(), CliError> {
    let friq_only = [
        ("--expert", args.expert.is_some()),
        ("--optimize", args.optimize),
        ("--q-init", args.q_init.is_some()),
        ("--report", args.report.is_some()),
        ("--out", args.out.is_some()),
        ("--resume", args.resume.is_some()),
        ("--save", args.save.is_some()),
        ("--preset", args.setup.preset.is_some()),
        ("--params", args.setup.params.is_some()),
        ("--set", !args.setup.set.is_empty()),
    ];
    if let Some((flag, _)) = friq_only.iter().find(|(_, given)| *given) {
        return Err(CliError::Input(format!(
            "{flag}: a FRIQ flag; --learner tile-sarsa takes --env, --seed, --max-episodes, --max-steps, --jsonl and -q"
        )));
    }
    if let Some(path) = args.jsonl.as_deref().filter(|p| p.as_os_str() != "-") {
        super::check_output(path)?;
    }
    let mut environment = registry::make(args.setup.env.as_deref().unwrap_or(registry::DEFAULT_ENVIRONMENT))?;
    let spec = environment.spec().clone();
    let mut params = registry::baseline(&spec)?;
    if let Some(n) = args.max_episodes {
        params.max_episodes = n;
    }
    if let Some(n) = args.max_steps {
        params.max_steps = n;
    }
    let mut trainer = TileSarsa::trainer(params, &spec, args.seed)?;
    trainer.set_interrupt(super::interrupt_flag());
    let max_episodes = trainer.learner().config().params().max_episodes;
    let mut progress = ProgressObserver::new(max_episodes, jsonl_to_stdout(args), args.quiet, spec.terminal);
    let mut jsonl = open_jsonl(args);
    let result = {
        let mut observers: Vec<&mut dyn Observer> = vec![&mut progress];
        if let Some(j) = jsonl.as_mut() {
            observers.push(j);
        }
        trainer.run(environment.as_mut(), &mut observers)
    };
    // What the run did is kept on an interrupt too.
    if let (Some(path), Some(j)) = (&args.jsonl, jsonl) {
        finish_jsonl(path, j)?;
    }
    result?;
    progress.take_failure().map_or(Ok(()), |e| Err(super::stdout_error(e)))
}

/// Whether `--jsonl -` sends the log to stdout.
fn jsonl_to_stdout(args: &TrainArgs) -> bool {
    args.jsonl.as_deref().is_some_and(|p| p.as_os_str() == "-")
}

/// The `--jsonl` log, if asked for. To stdout the lines stream as they come; to a file they
/// are written whole at the end ([`finish_jsonl`]), atomically, so a reader never sees a torn log.
fn open_jsonl(args: &TrainArgs) -> Option<JsonlObserver<Sink>> {
    args.jsonl.as_ref().map(|_| {
        JsonlObserver::new(if jsonl_to_stdout(args) {
            Sink::Stdout(std::io::stdout())
        } else {
            Sink::Buffer(Vec::new())
        })
    })
}

/// End the `--jsonl` log at `path`: a file's lines written atomically, the first write
/// error reported.
fn finish_jsonl(path: &std::path::Path, jsonl: JsonlObserver<Sink>) -> Result<(), CliError> {
    if let Sink::Buffer(bytes) = jsonl.finish().map_err(|e| jsonl_error(path, e))? {
        write_file(path, &bytes)?;
    }
    Ok(())
}

/// A failed write of the JSONL log: to stdout as any stdout failure (a closed pipe ends the
/// command quietly), to a file naming it.
fn jsonl_error(path: &std::path::Path, e: std::io::Error) -> CliError {
    if path.as_os_str() == "-" { super::stdout_error(e) } else { CliError::Run(format!("{}: {e}", path.display())) }
}

/// The lock file of a run folder.
const LOCK_FILE: &str = ".hfriq.lock";

/// No output flag may name a file the run folder `dir` holds for itself: the run would
/// overwrite it, or it the run's (a rule base written over the checkpoint cannot be resumed).
fn check_outside_run_folder(dir: &Path, outputs: &[(&str, Option<&Path>)]) -> Result<(), CliError> {
    let folder = std::fs::canonicalize(dir).ok();
    for &(flag, path) in outputs {
        let Some((path, name)) = path.and_then(|p| Some((p, p.file_name()?))) else { continue };
        let parent = path.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
        let in_folder = parent == dir || folder.is_some() && std::fs::canonicalize(parent).ok() == folder;
        if in_folder && (RUN_FILES.iter().any(|f| name == *f) || name == LOCK_FILE) {
            return Err(CliError::Input(format!(
                "{flag} {}: the run folder {} writes this file itself; name another file",
                path.display(),
                dir.display()
            )));
        }
    }
    Ok(())
}

/// Take the run folder `dir` of `flag` for this command (made first when `create`): an
/// advisory lock on its lock file, which the system releases when the process ends, however
/// it ends. Another hfriq holding it is refused.
fn lock_run_folder(dir: &std::path::Path, flag: &str, create: bool) -> Result<std::fs::File, CliError> {
    if dir.exists() && !dir.is_dir() {
        return Err(CliError::Input(format!("{flag} {}: exists and is not a folder", dir.display())));
    }
    let path = dir.join(LOCK_FILE);
    let io = |e: std::io::Error| super::io_error(&e, format!("{flag} {}: {e}", dir.display()));
    if create && !dir.exists() {
        std::fs::create_dir_all(dir).map_err(io)?;
    }
    let file = std::fs::OpenOptions::new().create(true).truncate(false).write(true).open(&path).map_err(io)?;
    match file.try_lock() {
        Ok(()) => Ok(file),
        Err(std::fs::TryLockError::WouldBlock) => Err(CliError::Input(format!(
            "{flag} {}: another hfriq is running in this folder; wait for it, or choose another folder",
            dir.display()
        ))),
        Err(std::fs::TryLockError::Error(e)) => Err(io(e)),
    }
}

/// Check that `dir` holds no run, before this one starts in it; with `force`, remove the
/// files of the run it holds, so that none of them outlives this run.
fn claim_run_folder(dir: &std::path::Path, force: bool) -> Result<(), CliError> {
    if dir.exists() && !dir.is_dir() {
        return Err(CliError::Input(format!("--out {}: exists and is not a folder", dir.display())));
    }
    let held: Vec<&str> = RUN_FILES.into_iter().filter(|f| dir.join(f).exists()).collect();
    if held.is_empty() {
        return Ok(());
    }
    if !force {
        // Only a checkpoint can be resumed: a run stopped before its first one (a failed
        // write, say) leaves files that --resume cannot continue.
        let resume = if held.contains(&CHECKPOINT_FILE) {
            format!("continue it with --resume {}, ", dir.display())
        } else {
            format!("it has no {CHECKPOINT_FILE} to resume from; ")
        };
        return Err(CliError::Input(format!(
            "--out {}: holds a run ({}); {resume}pass --force to replace it, or choose another --out",
            dir.display(),
            held.join(", "),
        )));
    }
    for file in held {
        let path = dir.join(file);
        std::fs::remove_file(&path).map_err(|e| super::io_error(&e, format!("{}: {e}", path.display())))?;
    }
    Ok(())
}

/// A run to learn: resumed from `--resume`'s folder, or new from the flags (its `--out`
/// folder claimed), with the folder's lock.
struct OpenRun {
    environment: Box<dyn hfriq::env::Environment>,
    trainer: Trainer<FriqLearner>,
    episodes: Vec<hfriq::run::EpisodeRecord>,
    out: Option<PathBuf>,
    every: Option<u64>,
    lock: Option<std::fs::File>,
}

fn open_run(args: &TrainArgs) -> Result<OpenRun, CliError> {
    let mut lock = None;
    let (environment, trainer, episodes, out, every) = match &args.resume {
        Some(dir) => {
            lock = Some(lock_run_folder(dir, "--resume", false)?);
            let checkpoint = dir.join(hfriq::learn::CHECKPOINT_FILE);
            let resumed = RunFolder::resume(dir, args.max_episodes, |name| {
                registry::make(name).map_err(|e| CliError::Input(format!("{}: env: {e}", checkpoint.display())))
            })?;
            let ResumedRun { environment, trainer, episodes, checkpoint_every } = resumed;
            let base = trainer.learner().rule_base();
            let injected = (0..base.len()).any(|i| base.injected(i).is_some())
                || !base.merges().is_empty()
                || !base.taught().is_empty();
            if args.report.is_some() && !injected {
                return Err(CliError::Input(format!(
                    "--report: the run in {} has no expert rules to report on",
                    dir.display()
                )));
            }
            let every = args.checkpoint_every.or(checkpoint_every);
            (environment, trainer, episodes, Some(dir.clone()), every)
        }
        None => {
            let (environment, trainer) = fresh(args)?;
            // Checked once the flags and inputs are known good, before the run.
            if let Some(dir) = &args.out {
                lock = Some(lock_run_folder(dir, "--out", true)?);
                claim_run_folder(dir, args.force)?;
            }
            (environment, trainer, Vec::new(), args.out.clone(), args.checkpoint_every)
        }
    };
    Ok(OpenRun { environment, trainer, episodes, out, every, lock })
}

/// A new trainer from the flags: preset (or parameters), overrides, expert rules.
fn fresh(args: &TrainArgs) -> Result<(Box<dyn hfriq::env::Environment>, Trainer<FriqLearner>), CliError> {
    let (environment, mut params) = args.setup.load_learning(args.expert.is_some())?;
    let spec = environment.spec().clone();
    if let Some(n) = args.max_episodes {
        params.episode.max_episodes = n;
    }
    if let Some(n) = args.max_steps {
        params.episode.max_steps = n;
    }
    if args.optimize {
        params.optimize_for(&spec);
    }
    let params = args.setup.settled(params, environment.as_ref())?;
    let mut run = RunBuilder::new(params, &spec).seed(args.seed);
    if let Some(name) = args.setup.preset_name(environment.as_ref(), None, args.expert.is_some()) {
        run = run.preset(name);
    }
    // Checked first, so that a bad parameter is named before the expert file is read.
    let config = run.config()?;
    if let Some(path) = &args.expert {
        let experts = load_experts(path, config.params(), environment.as_ref())?;
        run = run.experts(experts, args.q_init.unwrap_or_else(|| registry::expert_q(&spec)));
    }
    Ok((environment, run.build()?))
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

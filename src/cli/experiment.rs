use super::CliError;
use super::setup::load_experts;
use clap::{Args, Subcommand};
use hfriq::experiment::{
    CaseRow, ComparisonRow, CorrectBase, ExperimentError, Manifest, RunSpec, RunsAppender, Shard, SweepSpec,
    Table1Request, Table1Settings, collect_results, comparison_rows, execute_until, plan_compare, plan_sweep,
    prepare_folder, read_jsonl_numbered, read_runs, repeated_run, utc_timestamp, write_finished, write_outputs,
};
use hfriq::registry;
use hfriq::registry::preset;

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct ExperimentArgs {
    #[command(subcommand)]
    command: ExperimentCommand,
}

#[derive(Debug, Subcommand)]
enum ExperimentCommand {
    /// The nine run cases of the paper's Table 1 and the neutral control II.0 over many seeds, in
    /// parallel: case I with friq-reference, the others with hfriq.
    Table1 {
        #[command(flatten)]
        plan: Table1Plan,
        #[command(flatten)]
        run: RunOptions,
    },
    /// Write the run specs of an experiment as JSONL (one self-contained run per line).
    Plan {
        #[command(subcommand)]
        what: PlanWhat,
    },
    /// Run the specs of a plan file, or the K-th of N shards of it.
    Run {
        /// A plan written by `hfriq experiment plan`.
        plan: PathBuf,
        /// Run only shard K of N (0 <= K < N; runs K, K+N, K+2N, … of the plan).
        #[arg(long, value_name = "K/N")]
        shard: Option<String>,
        #[command(flatten)]
        run: RunOptions,
    },
    /// Merge the results of several output folders into one table.
    Collect {
        /// Folders written by `hfriq experiment run` (or `table1`).
        #[arg(required = true)]
        dirs: Vec<PathBuf>,
        /// Where to write the merged results.
        #[arg(long)]
        out: PathBuf,
    },
    /// FRIQ (presets friq and friq-dense), HFRIQ (with the expert rules of experts/gym/,
    /// built in) and the tile-coding Sarsa(λ) baseline on the Gymnasium tasks, each over the
    /// same seeds and stop test:
    /// comparison.md with converged runs, episodes, environment steps, rules and wall time.
    Compare {
        /// Runs per task and learner.
        #[arg(long, default_value_t = 10)]
        seeds: usize,
        /// Base seed; run i of a task has the same seed for every learner.
        #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = super::seed_number)]
        base_seed: u64,
        /// A task (repeatable; default: gym-cart-pole, gym-mountain-car, gym-pendulum, gym-acrobot).
        #[arg(long = "env", value_name = "ENV")]
        envs: Vec<String>,
        /// Set a parameter of every FRIQ learner (friq, friq-dense, HFRIQ; the baseline keeps
        /// its own), a dotted path as `hfriq params` prints it and a JSON value; repeatable.
        #[arg(long = "set", value_name = "KEY=JSON")]
        set: Vec<String>,
        #[command(flatten)]
        run: RunOptions,
    },
    /// A grid of parameter values over seeds, from a TOML spec.
    Sweep {
        /// The sweep spec (docs/cli.md, *Experiments*).
        spec: PathBuf,
        #[command(flatten)]
        run: RunOptions,
    },
}

#[derive(Debug, Subcommand)]
enum PlanWhat {
    /// The plan of Table 1.
    Table1 {
        #[command(flatten)]
        plan: Table1Plan,
    },
}

#[derive(Debug, Clone, Args)]
struct Table1Plan {
    /// Runs per case.
    #[arg(long, default_value_t = 30)]
    seeds: usize,
    /// Base seed; each run's seed derives from it, the case and the run's index.
    #[arg(long, default_value_t = 0, allow_negative_numbers = true, value_parser = super::seed_number)]
    base_seed: u64,
    /// The correct expert base (a); fragment, partial and random bases are drawn per run
    /// (default: experts/mountain_car/correct.rules, built into hfriq; the base of earlier
    /// tables is experts/mountain_car/distilled.rules).
    #[arg(long, value_name = "FILE.rules")]
    correct: Option<PathBuf>,
    /// The preset of the cases with expert rules, II.0 to III.d (default: hfriq).
    #[arg(long)]
    preset: Option<String>,
    /// Case I's preset (default: friq-reference, the reference's run).
    #[arg(long, value_name = "PRESET")]
    reference_preset: Option<String>,
    /// The expert rules' initial consequent, II.a to III.d (default: the environment's expert
    /// q, 1000).
    #[arg(long, value_name = "Q", allow_negative_numbers = true, value_parser = super::finite_number)]
    q_init: Option<f64>,
    /// Set a parameter of every case (a dotted path as `hfriq params` prints it, and a JSON
    /// value), e.g. `--set injection.alternatives_q=-1000`; repeatable.
    #[arg(long = "set", value_name = "KEY=JSON")]
    set: Vec<String>,
    /// Set a parameter of the optimised cases III.x only, e.g.
    /// `--set-optimised pruning.q_tolerance=20`; repeatable.
    #[arg(long = "set-optimised", value_name = "KEY=JSON")]
    set_optimised: Vec<String>,
}

#[derive(Debug, Clone, Args)]
struct RunOptions {
    /// Threads (0: all cores). Results do not depend on it.
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// Output folder (default: runs/<name>-<UTC timestamp>). The runs that an interrupted
    /// command finished there are kept, and the same command into it runs only the others.
    #[arg(long)]
    out: Option<PathBuf>,
    /// Replace what --out holds (the results of another experiment, or other files).
    #[arg(long)]
    force: bool,
}

pub fn run(args: ExperimentArgs) -> Result<(), CliError> {
    match args.command {
        ExperimentCommand::Table1 { plan, run } => {
            let (specs, settings) = table1_specs(&plan)?;
            let manifest = Manifest::of("table1", &specs, Some(settings));
            run_and_write(&specs, &run, "table1", &manifest)
        }
        ExperimentCommand::Plan { what: PlanWhat::Table1 { plan } } => {
            let (specs, _) = table1_specs(&plan)?;
            let mut out = String::new();
            for s in &specs {
                out.push_str(&serde_json::to_string(s).map_err(|e| CliError::Run(e.to_string()))?);
                out.push('\n');
            }
            crate::cli::print_out(&out)?;
            Ok(())
        }
        ExperimentCommand::Run { plan, shard, run } => {
            // Every run is checked before any starts: a bad value is bad input, named by its line.
            let numbered: Vec<(usize, RunSpec)> =
                read_jsonl_numbered(&plan, |spec: &RunSpec| spec.check().err().map(|e| e.to_string()))
                    .map_err(experiment_error)?;
            let all: Vec<RunSpec> = numbered.iter().map(|(_, spec)| spec.clone()).collect();
            if let Some((first, again)) = repeated_run(&all) {
                let (line, spec) = &numbered[again];
                return Err(CliError::Input(format!(
                    "{}:{line}: run {} #{} is planned on line {} as well: each case and index names one run",
                    plan.display(),
                    spec.case,
                    spec.index,
                    numbered[first].0
                )));
            }
            let specs = match shard.as_deref() {
                None => all.clone(),
                Some(text) => Shard::parse(text).map_err(experiment_error)?.of(&all),
            };
            let manifest = Manifest::of("run", &all, None);
            run_and_write(&specs, &run, "results", &manifest)
        }
        ExperimentCommand::Collect { dirs, out } => collect(&dirs, &out),
        ExperimentCommand::Compare { seeds, base_seed, envs, set, run } => {
            let envs = if envs.is_empty() {
                registry::gymnasium_tasks().iter().map(|e| (*e).to_string()).collect()
            } else {
                envs
            };
            // A task named twice would plan its runs twice, under the same seeds.
            if let Some((_, e)) = envs.iter().enumerate().find(|(i, e)| envs[..*i].contains(e)) {
                return Err(CliError::Input(format!("--env {e}: named twice; each task runs once")));
            }
            let specs =
                plan_compare(&envs, seeds, base_seed, &super::parse_settings(&set)?).map_err(experiment_error)?;
            let manifest = Manifest::of("compare", &specs, None);
            run_and_write(&specs, &run, "compare", &manifest)
        }
        ExperimentCommand::Sweep { spec, run } => {
            let text =
                hfriq::read_text_bounded(&spec).map_err(|e| CliError::Input(format!("{}: {e}", spec.display())))?;
            let sweep: SweepSpec =
                toml::from_str(&text).map_err(|e| CliError::Input(format!("{}: {e}", spec.display())))?;
            let in_spec = |field: &str, e: CliError| CliError::Input(format!("{}: {field}: {e}", spec.display()));
            let experts = match &sweep.expert {
                None => None,
                Some(path) => {
                    let environment = registry::make(&sweep.env).map_err(|e| in_spec("env", e.into()))?;
                    let params = preset(sweep.preset_name(environment.spec()), environment.spec())
                        .map_err(|e| in_spec("preset", e.into()))?;
                    let missing = Path::new(path).is_relative() && !Path::new(path).exists();
                    let relative = if missing { " (read from the current folder)" } else { "" };
                    Some(
                        load_experts(Path::new(path), &params, environment.as_ref())
                            .map_err(|e| in_spec("expert", CliError::Input(format!("{e}{relative}"))))?,
                    )
                }
            };
            let specs = plan_sweep(&sweep, experts.as_ref())
                .map_err(|e| CliError::Input(format!("{}: {e}", spec.display())))?;
            let manifest = Manifest::of_sweep(&sweep.name, &specs);
            run_and_write(&specs, &run, &sweep.name, &manifest)
        }
    }
}

impl Table1Plan {
    /// The request the flags make.
    fn request(&self) -> Result<Table1Request, CliError> {
        Ok(Table1Request {
            seeds: self.seeds,
            base_seed: self.base_seed,
            correct: self.correct.clone().map_or(CorrectBase::BuiltIn, CorrectBase::File),
            preset: self.preset.clone(),
            reference_preset: self.reference_preset.clone(),
            q_init: self.q_init,
            set: super::parse_settings(&self.set)?,
            set_optimised: super::parse_settings(&self.set_optimised)?,
        })
    }
}

/// The run specs of `plan`, and the settings its manifest records.
fn table1_specs(plan: &Table1Plan) -> Result<(Vec<RunSpec>, Table1Settings), CliError> {
    let request = plan.request()?;
    let (specs, presets) = request.plan().map_err(|e| CliError::Input(e.to_string()))?;
    Ok((specs, request.settings(&presets)))
}

fn run_and_write(specs: &[RunSpec], options: &RunOptions, name: &str, manifest: &Manifest) -> Result<(), CliError> {
    if specs.is_empty() {
        // Refused before the folder is made: a folder of no runs has no table to write.
        return Err(CliError::Input("no runs to run (an empty plan, a --shard beyond its runs, or seeds = 0)".into()));
    }
    let out = options.out.clone().unwrap_or_else(|| PathBuf::from(format!("runs/{name}-{}", utc_timestamp())));
    // The folder is checked and its plan written before any run; runs finished there by an
    // earlier, interrupted command are not run again.
    let done = prepare_folder(&out, name, manifest, options.force).map_err(experiment_error)?;
    let finished: HashSet<(&str, usize, u64)> = done.iter().map(|r| (r.case.as_str(), r.index, r.seed)).collect();
    let todo: Vec<RunSpec> =
        specs.iter().filter(|s| !finished.contains(&(s.case.as_str(), s.index, s.seed))).cloned().collect();
    drop(finished);
    if done.len() > specs.len() - todo.len() {
        return Err(CliError::Input(format!(
            "{}: holds runs of this plan that are not among this command's runs (another --shard?); pass --force to replace them, or choose another --out",
            out.display()
        )));
    }
    let interrupted = super::interrupt_flag();
    let appender = RunsAppender::open(&out).map_err(experiment_error)?;
    let bar = ProgressBar::with_draw_target(Some(specs.len() as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs [{elapsed_precise}, eta {eta}]")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    bar.set_position(done.len() as u64);
    let started = std::time::Instant::now();
    let execution = execute_until(&todo, options.jobs, &interrupted, &|result, finished| {
        appender.append(result)?;
        bar.set_position((done.len() + finished) as u64);
        Ok(())
    })
    .map_err(experiment_error)?;
    bar.finish_and_clear();
    let ran = execution.results.len();
    let mut results = done;
    results.extend(execution.results);
    let order: HashMap<(&str, usize), usize> =
        specs.iter().enumerate().map(|(i, s)| ((s.case.as_str(), s.index), i)).collect();
    results.sort_by_key(|r| order.get(&(r.case.as_str(), r.index)).copied());
    if execution.interrupted {
        write_finished(&out, &results).map_err(experiment_error)?;
        return Err(experiment_error(ExperimentError::Interrupted {
            path: out,
            finished: results.len(),
            planned: specs.len(),
        }));
    }
    let rows = write_outputs(&out, name, &results, manifest).map_err(experiment_error)?;
    if manifest.kind == "compare" {
        print_comparison(&comparison_rows(&results, &manifest.cases))?;
    } else {
        print_rows(&rows)?;
    }
    let earlier = results.len() - ran;
    let kept = if earlier > 0 { format!(" ({earlier} more finished earlier)") } else { String::new() };
    outln!("{ran} runs in {:.1} s{kept}; results in {}", started.elapsed().as_secs_f64(), out.display());
    Ok(())
}

fn print_rows(rows: &[CaseRow]) -> Result<(), CliError> {
    outln!(
        "{:<8} {:>5} {:>6} {:>16} {:>16} {:>7} {:>14}",
        "case",
        "runs",
        "unconv",
        "episodes",
        "rules",
        "stable",
        "paper"
    );
    for r in rows {
        let paper = r.paper.map_or(String::new(), |(e, q)| format!("{e} / {q}"));
        outln!(
            "{:<8} {:>5} {:>6} {:>7.1} ± {:<6.1} {:>7.1} ± {:<6.1} {:>7.1} {:>14}",
            r.case,
            r.runs,
            r.not_converged,
            r.episodes.mean,
            r.episodes.ci95,
            r.rules.mean,
            r.rules.ci95,
            r.stable_from.mean,
            paper
        );
    }
    Ok(())
}

fn print_comparison(rows: &[ComparisonRow]) -> Result<(), CliError> {
    outln!(
        "{:<28} {:>9} {:>16} {:>20} {:>8} {:>16} {:>9}",
        "task/learner",
        "converged",
        "episodes",
        "environment steps",
        "median",
        "rules/features",
        "wall ms"
    );
    for r in rows {
        // Over the converged runs only: none converged, nothing to tell.
        let (episodes, steps, median) = if r.converged == 0 {
            ("—".to_string(), "—".to_string(), "—".to_string())
        } else {
            (
                format!("{:>7.0} ± {:<6.0}", r.episodes.mean, r.episodes.sd),
                format!("{:>9.0} ± {:<8.0}", r.steps.mean, r.steps.sd),
                format!("{:.0}", r.steps_median),
            )
        };
        outln!(
            "{:<28} {:>4} of {:<2} {:>16} {:>20} {:>8} {:>7.0} ± {:<6.0} {:>9.0}",
            r.case,
            r.converged,
            r.runs,
            episodes,
            steps,
            median,
            r.size.mean,
            r.size.sd,
            r.wall_ms.mean
        );
    }
    outln!("(mean ± sd and median; episodes and steps to the stop test over the converged runs)");
    Ok(())
}

fn experiment_error(e: ExperimentError) -> CliError {
    match e {
        ExperimentError::Run { .. } => CliError::Run(e.to_string()),
        ExperimentError::Interrupted { .. } => CliError::Interrupted(e.to_string()),
        ExperimentError::Write { ref source, .. } => super::io_error(source, e.to_string()),
        other => CliError::Input(other.to_string()),
    }
}

fn collect(dirs: &[PathBuf], out: &Path) -> Result<(), CliError> {
    let parts = dirs.iter().map(|dir| read_runs(&dir.join("runs.jsonl"))).collect::<Result<Vec<_>, _>>();
    let manifest = Manifest::read(&dirs[0].join("config.json")).map_err(experiment_error)?;
    for dir in &dirs[1..] {
        let other = Manifest::read(&dir.join("config.json")).map_err(experiment_error)?;
        if other.runs != manifest.runs || other.learners != manifest.learners {
            return Err(CliError::Input(format!(
                "{}: another plan than {}'s (its config.json lists other runs or parameters)",
                dir.display(),
                dirs[0].display()
            )));
        }
    }
    let results = collect_results(parts.map_err(experiment_error)?, &manifest).map_err(experiment_error)?;
    if results.is_empty() {
        return Err(CliError::Input(format!("{}: no finished runs to collect", dirs[0].join("runs.jsonl").display())));
    }
    let rows = write_outputs(out, "results", &results, &manifest).map_err(experiment_error)?;
    print_rows(&rows)?;
    outln!("{} of {} planned runs collected into {}", results.len(), manifest.runs.len(), out.display());
    Ok(())
}

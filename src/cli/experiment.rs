use super::CliError;
use super::setup::load_experts;
use crate::env;
use crate::experiment::{
    ExperimentError, PAPER_TABLE1, RunResult, RunSpec, SweepSpec, TABLE1_CASES, execute, plan_sweep, plan_table1,
    read_jsonl, read_runs, write_outputs,
};
use crate::presets::preset;
use clap::{Args, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::path::{Path, PathBuf};

#[derive(Debug, Args)]
pub struct ExperimentArgs {
    #[command(subcommand)]
    command: ExperimentCommand,
}

#[derive(Debug, Subcommand)]
enum ExperimentCommand {
    /// The nine run cases of the paper's Table 1 over many seeds, in parallel.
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
    /// A grid of parameter values over seeds, from a TOML spec.
    Sweep {
        /// The sweep spec (see the README).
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
    #[arg(long, default_value_t = 0)]
    base_seed: u64,
    /// The correct expert base (a); fragment, partial and random bases are drawn per run.
    #[arg(long, default_value = "experts/mountain_car/correct.rules")]
    correct: PathBuf,
    /// Parameter preset.
    #[arg(long, default_value = "friq-reference")]
    preset: String,
}

#[derive(Debug, Clone, Args)]
struct RunOptions {
    /// Threads (0: all cores). Results do not depend on it.
    #[arg(long, default_value_t = 0)]
    jobs: usize,
    /// Output folder (default: runs/<name>-<UTC timestamp>).
    #[arg(long)]
    out: Option<PathBuf>,
}

pub fn run(args: ExperimentArgs) -> Result<(), CliError> {
    match args.command {
        ExperimentCommand::Table1 { plan, run } => {
            let specs = table1_specs(&plan)?;
            let config = config_json("table1", &specs, Some(&plan));
            run_and_write(&specs, &run, "table1", &config)
        }
        ExperimentCommand::Plan { what: PlanWhat::Table1 { plan } } => {
            let specs = table1_specs(&plan)?;
            let mut out = String::new();
            for s in &specs {
                out.push_str(&serde_json::to_string(s).map_err(|e| CliError::Run(e.to_string()))?);
                out.push('\n');
            }
            print!("{out}");
            Ok(())
        }
        ExperimentCommand::Run { plan, shard, run } => {
            let all = read_plan(&plan)?;
            let specs = match shard.as_deref() {
                None => all.clone(),
                Some(text) => {
                    let (k, n) = parse_shard(text)?;
                    all.iter().enumerate().filter(|(i, _)| i % n == k).map(|(_, s)| s.clone()).collect()
                }
            };
            let config = config_json("run", &all, None);
            run_and_write(&specs, &run, "results", &config)
        }
        ExperimentCommand::Collect { dirs, out } => collect(&dirs, &out),
        ExperimentCommand::Sweep { spec, run } => {
            let text =
                std::fs::read_to_string(&spec).map_err(|e| CliError::Input(format!("{}: {e}", spec.display())))?;
            let sweep: SweepSpec =
                toml::from_str(&text).map_err(|e| CliError::Input(format!("{}: {e}", spec.display())))?;
            let experts = match &sweep.expert {
                None => None,
                Some(path) => {
                    let environment = env::by_name(&sweep.env)?;
                    let params = preset(sweep.preset_name(environment.spec()), environment.spec())?;
                    Some(load_experts(Path::new(path), &params, environment.as_ref())?)
                }
            };
            let specs = plan_sweep(&sweep, experts.as_ref())
                .map_err(|e| CliError::Input(format!("{}: {e}", spec.display())))?;
            let config = config_json("sweep", &specs, None);
            run_and_write(&specs, &run, &sweep.name, &config)
        }
    }
}

fn table1_specs(plan: &Table1Plan) -> Result<Vec<RunSpec>, CliError> {
    if plan.seeds == 0 {
        return Err(CliError::Input("--seeds must be at least 1".into()));
    }
    let environment = env::by_name("mountain-car")?;
    let params = preset(&plan.preset, environment.spec())?;
    let correct = load_experts(&plan.correct, &params, environment.as_ref())?;
    plan_table1("mountain-car", &plan.preset, &correct, plan.seeds, plan.base_seed)
        .map_err(|e| CliError::Input(e.to_string()))
}

fn parse_shard(text: &str) -> Result<(usize, usize), CliError> {
    let bad = || CliError::Input(format!("--shard '{text}': expected K/N with 0 <= K < N"));
    let (k, n) = text.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (k.trim().parse().map_err(|_| bad())?, n.trim().parse().map_err(|_| bad())?);
    if n == 0 || k >= n {
        return Err(bad());
    }
    Ok((k, n))
}

fn read_plan(path: &Path) -> Result<Vec<RunSpec>, CliError> {
    read_jsonl(path).map_err(experiment_error)
}

/// The case order of a plan: order of first appearance.
fn case_order(specs: &[RunSpec]) -> Vec<String> {
    let mut order: Vec<String> = Vec::new();
    for s in specs {
        if !order.contains(&s.case) {
            order.push(s.case.clone());
        }
    }
    order
}

fn config_json(kind: &str, specs: &[RunSpec], table1: Option<&Table1Plan>) -> serde_json::Value {
    let cases = case_order(specs);
    let params: serde_json::Map<String, serde_json::Value> = cases
        .iter()
        .filter_map(|c| {
            specs
                .iter()
                .find(|s| &s.case == c)
                .map(|s| (c.clone(), serde_json::to_value(&s.params).unwrap_or_default()))
        })
        .collect();
    serde_json::json!({
        "hfriq_version": env!("CARGO_PKG_VERSION"),
        "kind": kind,
        "cases": cases,
        "table1": table1.map(|p| serde_json::json!({
            "seeds": p.seeds, "base_seed": p.base_seed, "correct": p.correct, "preset": p.preset,
            "seed_derivation": "derive_seed(base_seed, \"table1/<case>/<index>\"); expert draws from stream(base_seed, \"table1/draw/<kind>/<index>\")",
        })),
        "runs": specs.iter().map(|s| serde_json::json!({"case": s.case, "index": s.index, "seed": s.seed})).collect::<Vec<_>>(),
        "params": params,
    })
}

fn timestamp() -> String {
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let (days, rest) = (secs / 86_400, secs % 86_400);
    // Civil date from days since 1970-01-01 (Howard Hinnant's algorithm).
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!("{year:04}{month:02}{day:02}-{:02}{:02}{:02}", rest / 3600, rest % 3600 / 60, rest % 60)
}

fn run_and_write(
    specs: &[RunSpec],
    options: &RunOptions,
    name: &str,
    config: &serde_json::Value,
) -> Result<(), CliError> {
    let out = options.out.clone().unwrap_or_else(|| PathBuf::from(format!("runs/{name}-{}", timestamp())));
    let bar = ProgressBar::with_draw_target(Some(specs.len() as u64), ProgressDrawTarget::stderr());
    bar.set_style(
        ProgressStyle::with_template("{bar:40} {pos}/{len} runs [{elapsed_precise}, eta {eta}]")
            .unwrap_or_else(|_| ProgressStyle::default_bar()),
    );
    let started = std::time::Instant::now();
    let results = execute(specs, options.jobs, &|done| bar.set_position(done as u64)).map_err(experiment_error)?;
    bar.finish_and_clear();
    let order: Vec<String> = config["cases"]
        .as_array()
        .map_or_else(|| case_order(specs), |a| a.iter().filter_map(|v| v.as_str().map(String::from)).collect());
    let rows = write(&out, name, &results, &order, config)?;
    print_rows(&rows);
    println!("{} runs in {:.1} s; results in {}", results.len(), started.elapsed().as_secs_f64(), out.display());
    Ok(())
}

fn write(
    out: &Path,
    name: &str,
    results: &[RunResult],
    order: &[String],
    config: &serde_json::Value,
) -> Result<Vec<crate::experiment::CaseRow>, CliError> {
    let is_table1 = order.iter().all(|c| TABLE1_CASES.contains(&c.as_str()));
    let (name, title) =
        if is_table1 { ("table1", "Table 1: FRIQ, HFRIQ and optimised HFRIQ on Mountain car") } else { (name, name) };
    write_outputs(out, name, title, results, order, if is_table1 { &PAPER_TABLE1 } else { &[] }, config)
        .map_err(experiment_error)
}

fn print_rows(rows: &[crate::experiment::CaseRow]) {
    println!(
        "{:<8} {:>5} {:>6} {:>16} {:>16} {:>7} {:>14}",
        "case", "runs", "unconv", "episodes", "rules", "stable", "paper"
    );
    for r in rows {
        let paper = r.paper.map_or(String::new(), |(e, q)| format!("{e} / {q}"));
        println!(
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
}

fn experiment_error(e: ExperimentError) -> CliError {
    match e {
        ExperimentError::Run { .. } => CliError::Run(e.to_string()),
        other => CliError::Input(other.to_string()),
    }
}

fn collect(dirs: &[PathBuf], out: &Path) -> Result<(), CliError> {
    let mut results: Vec<RunResult> = Vec::new();
    for dir in dirs {
        for r in read_runs(&dir.join("runs.jsonl")).map_err(experiment_error)? {
            if !results.iter().any(|x| x.case == r.case && x.index == r.index) {
                results.push(r);
            }
        }
    }
    let config_path = dirs[0].join("config.json");
    let text = std::fs::read_to_string(&config_path)
        .map_err(|e| CliError::Input(format!("{}: {e}", config_path.display())))?;
    let config: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| CliError::Input(format!("{}: {e}", config_path.display())))?;
    let order: Vec<String> = config["cases"]
        .as_array()
        .map_or_else(Vec::new, |a| a.iter().filter_map(|v| v.as_str().map(String::from)).collect());
    let rank = |case: &str| order.iter().position(|c| c == case).unwrap_or(usize::MAX);
    results.sort_by_key(|r| (rank(&r.case), r.index));
    let planned = config["runs"].as_array().map_or(0, Vec::len);
    let rows = write(out, "results", &results, &order, &config)?;
    print_rows(&rows);
    println!("{} of {planned} planned runs collected into {}", results.len(), out.display());
    Ok(())
}

use super::{ExperimentError, RunResult, RunSpec, run_spec_until};
use rayon::prelude::*;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// The most runs one experiment may plan: a plan holds every run's parameters in memory
/// (about 6 KB a run of Table 1, some 600 MB at the cap), so a larger one is refused before
/// it is built.
pub const MAX_RUNS: usize = 100_000;

/// The threads worth starting for `runs` runs when `jobs` are asked for (0: all cores): no
/// more than the runs, nor than four times the cores (runs are CPU-bound).
pub fn useful_jobs(jobs: usize, runs: usize) -> usize {
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    let asked = if jobs == 0 { cores } else { jobs };
    asked.min(4 * cores).min(runs.max(1))
}

/// Run `specs` on `jobs` threads (0: all cores; capped by [`useful_jobs`]), telling
/// `progress` how many are done. Results come back in the order of `specs`, whatever the
/// thread count.
///
/// # Errors
/// The first failed run (in spec order), or a thread pool that cannot be built.
pub fn execute(
    specs: &[RunSpec],
    jobs: usize,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<RunResult>, ExperimentError> {
    let never = Arc::new(AtomicBool::new(false));
    let execution = execute_until(specs, jobs, &never, &|_, done| {
        progress(done);
        Ok(())
    })?;
    Ok(execution.results)
}

/// What [`execute_until`] did.
#[derive(Debug, Clone, PartialEq)]
pub struct Execution {
    /// The runs that finished, in the order of the specs.
    pub results: Vec<RunResult>,
    /// Whether the interrupt stopped it before every run had finished.
    pub interrupted: bool,
}

/// Run `specs` as [`execute`] does until `interrupt` is set: then the runs under way end at
/// their next step and the others do not start. `finished` hears of each run that finishes,
/// as it finishes, with the count of runs finished so far (to keep it at once: what it is told
/// is all an interrupted execution leaves); an error of it stops the execution.
///
/// # Errors
/// The first failed run or failed `finished` (in spec order), or a thread pool that cannot
/// be built.
pub fn execute_until(
    specs: &[RunSpec],
    jobs: usize,
    interrupt: &Arc<AtomicBool>,
    finished: &(dyn Fn(&RunResult, usize) -> Result<(), ExperimentError> + Sync),
) -> Result<Execution, ExperimentError> {
    if let Some((first, again)) = repeated_run(specs) {
        let s = &specs[again];
        return Err(ExperimentError::Invalid(format!(
            "run {} #{} is planned twice (runs {} and {} of the plan): each case and index names one run",
            s.case,
            s.index,
            first + 1,
            again + 1
        )));
    }
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(useful_jobs(jobs, specs.len()))
        .build()
        .map_err(|e| ExperimentError::Invalid(format!("thread pool: {e}")))?;
    let done = AtomicUsize::new(0);
    // Set by the interrupt or by a failure of `finished`: the runs not yet started are skipped.
    let stop = Arc::new(AtomicBool::new(false));
    let results: Vec<Result<Option<RunResult>, ExperimentError>> = pool.install(|| {
        specs
            .par_iter()
            .map(|spec| {
                if interrupt.load(Ordering::SeqCst) || stop.load(Ordering::SeqCst) {
                    return Ok(None);
                }
                let Some(result) = run_spec_until(spec, Some(interrupt))? else { return Ok(None) };
                if let Err(e) = finished(&result, done.fetch_add(1, Ordering::SeqCst) + 1) {
                    stop.store(true, Ordering::SeqCst);
                    return Err(e);
                }
                Ok(Some(result))
            })
            .collect()
    });
    let results: Vec<RunResult> = results.into_iter().collect::<Result<Vec<_>, _>>()?.into_iter().flatten().collect();
    let interrupted = results.len() < specs.len();
    Ok(Execution { results, interrupted })
}

/// The positions of the first two specs of `specs` with the same case and index, if any: the
/// results file keeps one result a run, so a repeated run would be counted once and then lost.
pub fn repeated_run(specs: &[RunSpec]) -> Option<(usize, usize)> {
    let mut seen = std::collections::HashMap::with_capacity(specs.len());
    specs.iter().enumerate().find_map(|(i, s)| seen.insert((s.case.as_str(), s.index), i).map(|first| (first, i)))
}

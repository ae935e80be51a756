use super::{ExperimentError, RunResult, RunSpec, run_spec};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The most runs one experiment may plan: a plan holds every run's parameters in memory
/// (about 2 KB a run), so a larger one is refused before it is built.
pub const MAX_RUNS: usize = 1_000_000;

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
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(useful_jobs(jobs, specs.len()))
        .build()
        .map_err(|e| ExperimentError::Invalid(format!("thread pool: {e}")))?;
    let done = AtomicUsize::new(0);
    let results: Vec<Result<RunResult, ExperimentError>> = pool.install(|| {
        specs
            .par_iter()
            .map(|spec| {
                let result = run_spec(spec);
                progress(done.fetch_add(1, Ordering::Relaxed) + 1);
                result
            })
            .collect()
    });
    results.into_iter().collect()
}

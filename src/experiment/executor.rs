use super::{ExperimentError, RunResult, RunSpec, run_spec};
use rayon::prelude::*;
use std::sync::atomic::{AtomicUsize, Ordering};

/// Run `specs` on `jobs` threads (0: all cores), telling `progress` how many are done.
/// Results come back in the order of `specs`, whatever the thread count.
///
/// # Errors
/// The first failed run (in spec order), or a thread pool that cannot be built.
pub fn execute(
    specs: &[RunSpec],
    jobs: usize,
    progress: &(dyn Fn(usize) + Sync),
) -> Result<Vec<RunResult>, ExperimentError> {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(jobs)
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

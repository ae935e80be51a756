//! What the integration tests share: seeded property-test configs and the CLI harness.

use proptest::test_runner::{Config, RngSeed};

/// `cases` cases from a fixed seed, so `cargo test` checks the same cases on every machine and
/// a red CI run is one anybody can repeat. `PROPTEST_RNG_SEED=N cargo test` explores others.
pub fn seeded(cases: u32) -> Config {
    let config = Config::with_cases(cases);
    match config.rng_seed {
        RngSeed::Random => Config { rng_seed: RngSeed::Fixed(0x4846_5249_5121), ..config },
        RngSeed::Fixed(_) => config,
    }
}

/// Runs the `hfriq` binary that cargo built for these tests with `args`.
pub fn hfriq(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_hfriq")).args(args).output().expect("the binary runs")
}

/// A process's standard error as text.
pub fn stderr(o: &std::process::Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

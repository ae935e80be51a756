//! What the property tests share.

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

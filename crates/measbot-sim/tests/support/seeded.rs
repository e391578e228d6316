//! The property suites' configuration, shared by measbot-sim's tests/robustness.rs and the app's
//! tests/input_robustness.rs (`#[path]`-included by both).

use proptest::prelude::ProptestConfig;

/// `cases` cases with a fixed seed, so that CI runs the same cases every time (a new corner found
/// at random would fail somebody else's submission); `PROPTEST_RNG_SEED=<n>` explores others.
pub fn config(cases: u32) -> ProptestConfig {
    let mut c = ProptestConfig::with_cases(cases);
    c.max_shrink_time = 30_000;
    if std::env::var_os("PROPTEST_RNG_SEED").is_none() {
        c.rng_seed = proptest::test_runner::RngSeed::Fixed(0x006d_6561_7362_6f74);
    }
    c
}

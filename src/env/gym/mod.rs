//! Gymnasium 1.4.0's classic control environments, bit for bit: the same physics in the same
//! order of floating-point operations, the same reset distributions drawn through the same
//! seeding ([`NumpyGenerator`]), the same time limits as truncation, and observations as
//! Gymnasium returns them (`float32`, widened exactly to `f64`).
//!
//! Seeding follows Gymnasium: `reset(Some(s))` reseeds like `env.reset(seed=s)`, `reset(None)`
//! continues the same stream. An environment that was never seeded starts as if seeded with 0
//! (Gymnasium would take OS entropy; hfriq never does).
//!
//! Python's `x ** 2` calls C `pow`, which is not always the correctly rounded `x * x`; the
//! environments call the platform's `pow` where Gymnasium writes `**` ([`py_pow2`]).

/// The [`Environment`](crate::env::Environment) methods every environment here shares: its
/// spec and its random stream (the fields `spec` and `random`).
macro_rules! spec_and_stream {
    () => {
        fn spec(&self) -> &EnvSpec {
            &self.spec
        }

        fn random_state(&self) -> Option<rand_pcg::Pcg64> {
            Some(self.random.state())
        }

        fn set_random_state(&mut self, state: rand_pcg::Pcg64) {
            self.random.set_state(state);
        }
    };
}

mod acrobot;
mod cart_pole;
mod mountain_car;
mod pendulum;
mod seeding;

pub use acrobot::GymAcrobot;
pub use cart_pole::GymCartPole;
pub use mountain_car::GymMountainCar;
pub use pendulum::GymPendulum;
pub use seeding::{NumpyGenerator, SeedSequence};

use std::hint::black_box;

/// Python's `x ** 2` on a float: C `pow(x, 2.0)`. The opaque exponent keeps the compiler from
/// rewriting it as `x * x`, which differs from the platform's `pow` in the last bit for some `x`.
pub fn py_pow2(x: f64) -> f64 {
    x.powf(black_box(2.0))
}

/// numpy's `x ** 2` on a `float32`: C `powf(x, 2.0f)`.
pub fn py_pow2_f32(x: f32) -> f32 {
    x.powf(black_box(2.0))
}

/// What Gymnasium returns for a `float64` it casts to `float32`.
pub(crate) fn as_f32(x: f64) -> f64 {
    f64::from(x as f32)
}

/// Gymnasium's `TimeLimit` wrapper: truncation after `limit` steps since the last reset.
#[derive(Debug, Clone)]
pub(crate) struct TimeLimit {
    limit: usize,
    elapsed: usize,
}

impl TimeLimit {
    pub(crate) fn new(limit: usize) -> Self {
        Self { limit, elapsed: 0 }
    }

    pub(crate) fn reset(&mut self) {
        self.elapsed = 0;
    }

    /// Count a step; whether the episode is now truncated.
    pub(crate) fn tick(&mut self) -> bool {
        self.elapsed += 1;
        self.elapsed >= self.limit
    }
}

/// The environment's random stream, reseeded like Gymnasium's `np_random`.
#[derive(Debug, Clone)]
pub(crate) struct GymRandom(NumpyGenerator);

impl GymRandom {
    pub(crate) fn new() -> Self {
        Self(NumpyGenerator::seeded(0))
    }

    pub(crate) fn state(&self) -> rand_pcg::Pcg64 {
        self.0.pcg().clone()
    }

    pub(crate) fn set_state(&mut self, state: rand_pcg::Pcg64) {
        self.0 = NumpyGenerator::from_pcg(state);
    }

    /// The generator for a reset with `seed`.
    pub(crate) fn reseed(&mut self, seed: Option<u64>) -> &mut NumpyGenerator {
        if let Some(seed) = seed {
            self.0 = NumpyGenerator::seeded(seed);
        }
        &mut self.0
    }
}

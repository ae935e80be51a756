//! Gymnasium's seeding, bit for bit: `env.reset(seed=s)` builds `numpy.random.SeedSequence(s)`,
//! draws four 64-bit words from it, seeds a `PCG64` (XSL-RR 128/64, the generator
//! [`rand_pcg::Pcg64`] implements) with them, and draws doubles as `(next_u64 >> 11) * 2^-53`.

use rand::Rng;
use rand_pcg::Pcg64;

const INIT_A: u32 = 0x43b0_d7e5;
const MULT_A: u32 = 0x931e_8875;
const INIT_B: u32 = 0x8b51_f9dd;
const MULT_B: u32 = 0x58f3_8ded;
const MIX_MULT_L: u32 = 0xca01_f9dd;
const MIX_MULT_R: u32 = 0x4973_f715;
const XSHIFT: u32 = 16;
const POOL_SIZE: usize = 4;

/// numpy's `SeedSequence(entropy)` for an integer entropy and no spawn key: its pool of four
/// 32-bit words.
///
/// # Examples
/// ```
/// use hfriq::env::gym::SeedSequence;
/// // numpy: SeedSequence(0).generate_state(4, np.uint64)[0] == 0xdb2cd7e7b0f478be
/// assert_eq!(SeedSequence::new(0).generate_u64(4)[0], 0xdb2c_d7e7_b0f4_78be);
/// ```
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SeedSequence {
    pool: [u32; POOL_SIZE],
}

/// numpy's `hashmix`: the hash constant advances with every call.
fn hashmix(value: u32, hash_const: &mut u32) -> u32 {
    let mut value = value ^ *hash_const;
    *hash_const = hash_const.wrapping_mul(MULT_A);
    value = value.wrapping_mul(*hash_const);
    value ^ (value >> XSHIFT)
}

fn mix(x: u32, y: u32) -> u32 {
    let result = MIX_MULT_L.wrapping_mul(x).wrapping_sub(MIX_MULT_R.wrapping_mul(y));
    result ^ (result >> XSHIFT)
}

impl SeedSequence {
    /// The sequence of entropy `seed`, split into 32-bit words least significant first.
    pub fn new(seed: u128) -> Self {
        let mut entropy = Vec::with_capacity(4);
        let mut n = seed;
        loop {
            entropy.push(n as u32);
            n >>= 32;
            if n == 0 {
                break;
            }
        }
        let mut pool = [0u32; POOL_SIZE];
        let mut hash_const = INIT_A;
        for (i, word) in pool.iter_mut().enumerate() {
            *word = hashmix(entropy.get(i).copied().unwrap_or(0), &mut hash_const);
        }
        for src in 0..POOL_SIZE {
            for dst in 0..POOL_SIZE {
                if src != dst {
                    let hashed = hashmix(pool[src], &mut hash_const);
                    pool[dst] = mix(pool[dst], hashed);
                }
            }
        }
        for &word in entropy.iter().skip(POOL_SIZE) {
            for slot in &mut pool {
                *slot = mix(*slot, hashmix(word, &mut hash_const));
            }
        }
        Self { pool }
    }

    /// `generate_state(n_words, np.uint32)`.
    pub fn generate_u32(&self, n_words: usize) -> Vec<u32> {
        let mut hash_const = INIT_B;
        (0..n_words)
            .map(|i| {
                let mut value = self.pool[i % POOL_SIZE] ^ hash_const;
                hash_const = hash_const.wrapping_mul(MULT_B);
                value = value.wrapping_mul(hash_const);
                value ^ (value >> XSHIFT)
            })
            .collect()
    }

    /// `generate_state(n_words, np.uint64)`: pairs of 32-bit words, little-endian.
    pub fn generate_u64(&self, n_words: usize) -> Vec<u64> {
        self.generate_u32(2 * n_words).chunks_exact(2).map(|w| u64::from(w[0]) | (u64::from(w[1]) << 32)).collect()
    }
}

/// `numpy.random.Generator(PCG64(SeedSequence(seed)))`, with the draws Gymnasium's classic
/// control environments make.
///
/// # Examples
/// ```
/// use hfriq::env::gym::NumpyGenerator;
/// let mut rng = NumpyGenerator::seeded(0);
/// // numpy: np.random.default_rng(0).random() == 0.6369616873214543
/// assert_eq!(rng.random(), 0.6369616873214543);
/// ```
#[derive(Debug, Clone)]
pub struct NumpyGenerator {
    pcg: Pcg64,
}

impl NumpyGenerator {
    /// What `gymnasium.utils.seeding.np_random(seed)` builds.
    pub fn seeded(seed: u64) -> Self {
        let words = SeedSequence::new(u128::from(seed)).generate_u64(4);
        // numpy: state = words[0] << 64 | words[1]; inc = (words[2] << 64 | words[3]) << 1 | 1,
        // then the same two warm-up steps as `Pcg64::new`.
        let state = (u128::from(words[0]) << 64) | u128::from(words[1]);
        let stream = (u128::from(words[2]) << 64) | u128::from(words[3]);
        Self { pcg: Pcg64::new(state, stream) }
    }

    /// The bit generator where it stands.
    pub fn pcg(&self) -> &Pcg64 {
        &self.pcg
    }

    /// Continue from `pcg`.
    pub fn from_pcg(pcg: Pcg64) -> Self {
        Self { pcg }
    }

    /// `Generator.random()`: a double in [0, 1) from the top 53 bits.
    pub fn random(&mut self) -> f64 {
        (self.pcg.next_u64() >> 11) as f64 * (1.0 / 9_007_199_254_740_992.0)
    }

    /// `Generator.uniform(low, high)`: `low + (high - low) * random()`.
    pub fn uniform(&mut self, low: f64, high: f64) -> f64 {
        let range = high - low;
        low + range * self.random()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    // Reference values printed by numpy 2.4.6.
    #[test]
    fn seed_sequence_matches_numpy() {
        let cases: [(u128, [u64; 4]); 3] = [
            (1, [0x672d_8ee5_6d67_91ff, 0x8ae1_9ca1_4eb1_072c, 0x4915_796d_1322_fc4a, 0xd0cc_2bdc_aba0_49bd]),
            (
                0x1_0000_0005,
                [0xf9c1_5bd6_e249_d9ac, 0xb202_1b40_3632_0ed7, 0x9388_b47f_e6dc_f739, 0x5eeb_a8d9_ad64_39e1],
            ),
            (
                (1u128 << 64) + 3,
                [0x86bb_a298_d552_32de, 0xa38c_2f46_6a49_aef2, 0xdb3e_92bd_8a29_1c55, 0x2887_141d_330d_5416],
            ),
        ];
        for (seed, words) in cases {
            assert_eq!(SeedSequence::new(seed).generate_u64(4), words, "seed {seed}");
        }
    }

    #[test]
    fn generator_matches_numpy() {
        for (seed, random, uniform) in [
            (0, 0.6369616873214543, -0.5460426572472259),
            (1, 0.5118216247002567, -0.409907260734813),
            (42, 0.7739560485559633, -0.5122243120495895),
        ] {
            let mut rng = NumpyGenerator::seeded(seed);
            assert_eq!(rng.random(), random, "seed {seed}");
            assert_eq!(rng.uniform(-0.6, -0.4), uniform, "seed {seed}");
        }
    }
}

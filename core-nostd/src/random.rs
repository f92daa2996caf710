//! A seeded, deterministic random-number generator for turbulence, noise and Monte Carlo runs:
//! xoshiro256** (Blackman & Vigna) seeded through SplitMix64, with standard-normal samples by
//! Marsaglia's polar method. The caller owns the generator; the same seed gives the same bits
//! on every platform.

use crate::Scalar;

/// xoshiro256** with a cached second normal sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Rng {
    s: [u64; 4],
    spare: Option<f64>,
}

/// One SplitMix64 step: advances `x` and returns a well-mixed 64-bit value.
fn splitmix64(x: &mut u64) -> u64 {
    *x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *x;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl Rng {
    /// A generator from a 64-bit seed.
    pub fn new(seed: u64) -> Self {
        let mut x = seed;
        Self {
            s: [
                splitmix64(&mut x),
                splitmix64(&mut x),
                splitmix64(&mut x),
                splitmix64(&mut x),
            ],
            spare: None,
        }
    }

    /// An independent stream for sub-task `index` of a run seeded with `seed` (e.g. Monte Carlo
    /// run k): the two are mixed by SplitMix64, so neighbouring indices give unrelated streams.
    pub fn stream(seed: u64, index: u64) -> Self {
        let mut x = seed ^ 0xD1B5_4A32_D192_ED03;
        let a = splitmix64(&mut x);
        let mut y = a ^ index.wrapping_mul(0xA24B_AED4_963E_E407);
        Self::new(splitmix64(&mut y))
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let result = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        result
    }

    /// Uniform in [0, 1), 53 random bits.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi).
    pub fn uniform_in(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// A standard-normal sample (mean 0, variance 1), by Marsaglia's polar form of the
    /// Box–Muller transform (two samples per accepted point, no trigonometry).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        loop {
            let x = 2.0 * self.uniform() - 1.0;
            let y = 2.0 * self.uniform() - 1.0;
            let s = x * x + y * y;
            if s > 0.0 && s < 1.0 {
                let k = libm::sqrt(-2.0 * libm::log(s) / s);
                self.spare = Some(y * k);
                return x * k;
            }
        }
    }

    /// A standard-normal sample in the scalar type `S`.
    pub fn normal_s<S: Scalar>(&mut self) -> S {
        S::c(self.normal())
    }
}

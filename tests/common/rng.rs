//! One seeded pseudo-random stream for test inputs, bench data and the
//! examples' random sets: reproducible across runs and machines, no crate.
//!
//! Two classic steps are offered because existing expectations are tied
//! to the exact numbers each draws (a recovery accuracy bound met on a set
//! of random colours, a table of timings): Marsaglia's xorshift64 and
//! Knuth's MMIX linear congruential step. Neither is for anything but
//! test data.

/// A seeded stream of `u64`s and the uniform numbers made from them.
#[derive(Clone, Debug)]
pub struct Rng {
    state: u64,
    step: Step,
}

#[derive(Clone, Copy, Debug)]
enum Step {
    Xorshift64,
    Lcg64,
}

impl Rng {
    /// Marsaglia's xorshift64 with shifts (13, 7, 17) — G. Marsaglia,
    /// "Xorshift RNGs", J. Stat. Softw. 8(14), 2003,
    /// doi:10.18637/jss.v008.i14. `seed` must be non-zero (zero stays zero).
    pub fn xorshift64(seed: u64) -> Self {
        Self {
            state: seed,
            step: Step::Xorshift64,
        }
    }

    /// The 64-bit LCG s ← 6364136223846793005 · s + 1442695040888963407
    /// (mod 2⁶⁴), Knuth's MMIX constants; any `seed`.
    pub fn lcg64(seed: u64) -> Self {
        Self {
            state: seed,
            step: Step::Lcg64,
        }
    }

    /// The next state, which is also the output.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.state;
        match self.step {
            Step::Xorshift64 => {
                *s ^= *s << 13;
                *s ^= *s >> 7;
                *s ^= *s << 17;
            }
            Step::Lcg64 => {
                *s = s
                    .wrapping_mul(6364136223846793005)
                    .wrapping_add(1442695040888963407);
            }
        }
        *s
    }

    /// Uniform in [0, 1) on the 2⁻⁵³ grid: the top 53 bits of the next state.
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Uniform in [0, 1) on the 2⁻²⁴ grid: the top 24 bits of the next state.
    pub fn uniform_f32(&mut self) -> f32 {
        (self.next_u64() >> 40) as f32 / (1u64 << 24) as f32
    }

    /// Uniform in [a, b): a + (b − a) · [`uniform`](Self::uniform).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }

    /// A point of the unit cube: three [`uniform`](Self::uniform)s in order.
    pub fn uniform3(&mut self) -> [f64; 3] {
        [self.uniform(), self.uniform(), self.uniform()]
    }

    /// A point of the unit cube: three [`uniform_f32`](Self::uniform_f32)s
    /// in order.
    pub fn uniform3_f32(&mut self) -> [f32; 3] {
        [self.uniform_f32(), self.uniform_f32(), self.uniform_f32()]
    }

    /// `n` [`uniform3`](Self::uniform3) points.
    pub fn triples(&mut self, n: usize) -> Vec<[f64; 3]> {
        (0..n).map(|_| self.uniform3()).collect()
    }

    /// `n` [`uniform3_f32`](Self::uniform3_f32) points.
    pub fn triples_f32(&mut self, n: usize) -> Vec<[f32; 3]> {
        (0..n).map(|_| self.uniform3_f32()).collect()
    }
}

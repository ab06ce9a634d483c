//! Runtime CPU dispatch levels for the hand-written kernels.
//!
//! Detected once; the environment variable `PRISM_SIMD` (`scalar`, `sse2`,
//! `avx2`, `avx512`) can only lower the level, so tests and benches can run
//! every level the machine has against the scalar reference.

use std::sync::OnceLock;

/// A kernel level, lowest first.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Level {
    /// The plain reference code.
    Scalar,
    /// x86-64's baseline (SSE2) vector code, or portable code elsewhere.
    Sse2,
    /// AVX2 with FMA.
    Avx2,
    /// AVX-512 (F + VL) with FMA.
    Avx512,
}

impl Level {
    fn from_name(s: &str) -> Option<Level> {
        match s.trim().to_ascii_lowercase().as_str() {
            "scalar" => Some(Level::Scalar),
            "sse2" => Some(Level::Sse2),
            "avx2" => Some(Level::Avx2),
            "avx512" => Some(Level::Avx512),
            _ => None,
        }
    }

    /// Every level up to and including this one.
    pub fn up_to(self) -> Vec<Level> {
        [Level::Scalar, Level::Sse2, Level::Avx2, Level::Avx512]
            .into_iter()
            .filter(|l| *l <= self)
            .collect()
    }
}

/// The best level this CPU supports.
pub fn detected() -> Level {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::is_x86_feature_detected as has;
        if has!("avx512f") && has!("avx512vl") && has!("avx2") && has!("fma") {
            return Level::Avx512;
        }
        if has!("avx2") && has!("fma") {
            return Level::Avx2;
        }
        Level::Sse2
    }
    #[cfg(not(target_arch = "x86_64"))]
    Level::Sse2
}

/// The level kernels use: [`detected`], lowered by `PRISM_SIMD` if set
/// (an unknown value is ignored; a higher one than the CPU has too).
pub fn level() -> Level {
    static LEVEL: OnceLock<Level> = OnceLock::new();
    *LEVEL.get_or_init(|| {
        let best = detected();
        std::env::var("PRISM_SIMD")
            .ok()
            .and_then(|s| Level::from_name(&s))
            .map_or(best, |asked| asked.min(best))
    })
}

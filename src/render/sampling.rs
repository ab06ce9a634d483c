//! Sampling for the ray tracer: a per-pixel random stream and the hero
//! wavelengths (Wilkie et al. 2014, "Hero Wavelength Spectral Sampling")
//! that stand for a beam's bins where a dispersive interface splits it
//! (see [`super::whitted`]).

/// SplitMix64 (Steele et al. 2014): a per-pixel stream, so a render is
/// the same on any number of threads.
#[derive(Debug, Clone)]
pub struct Rng(u64);

impl Rng {
    pub fn new(pixel: u64, stream: u64) -> Rng {
        Rng(pixel
            .wrapping_mul(0x9E37_79B9_7F4A_7C15)
            .wrapping_add(stream.wrapping_mul(0xD1B5_4A32_D192_ED03)))
    }

    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        (z >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
}

/// `entries` (m of them) sampled with `samples` × 4 hero wavelengths: one
/// random offset, then every m / (4 S)-th entry, each pick weighted
/// m / (4 S); all of them when 4 S ≥ m.
pub fn hero_sample(entries: &[(usize, f64)], samples: usize, rng: &mut Rng) -> Vec<(usize, f64)> {
    let m = entries.len();
    let n = 4 * samples;
    if n >= m {
        return entries.to_vec();
    }
    let width = m as f64 / n as f64;
    let offset = rng.uniform();
    (0..n)
        .map(|s| {
            let i = (((s as f64 + offset) * width) as usize).min(m - 1);
            (entries[i].0, entries[i].1 * width)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Hero sampling is unbiased: the mean over many draws of Σ picked
    /// weights × g equals Σ g (to the Monte Carlo error), and with
    /// S = m / 4 it is every entry once, exactly.
    #[test]
    fn hero_sampling_is_unbiased_and_exact_at_m_over_4() {
        let entries: Vec<(usize, f64)> = (0..400).map(|k| (k, 1.0)).collect();
        let g = |k: usize| (k as f64 * 0.05).sin() + 1.5;
        let total: f64 = (0..400).map(g).sum();
        let exact = hero_sample(&entries, 100, &mut Rng::new(1, 1));
        assert_eq!(exact, entries);
        let mut rng = Rng::new(7, 3);
        let draws = 20_000;
        let mean: f64 = (0..draws)
            .map(|_| {
                hero_sample(&entries, 2, &mut rng)
                    .iter()
                    .map(|&(k, w)| w * g(k))
                    .sum::<f64>()
            })
            .sum::<f64>()
            / draws as f64;
        // Per-draw std is ≲ 5 % of the total; 20 000 draws: ≲ 0.04 %.
        assert!((mean / total - 1.0).abs() < 2e-3, "{mean} vs {total}");
    }
}

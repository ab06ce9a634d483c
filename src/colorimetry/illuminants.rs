//! Illuminants computed from formulae: CIE standard illuminant A and the CIE
//! D-series (CIE 15:2018 §4.1).
//!
//! D-series, daylight from its chromaticity:
//!
//! ```text
//! M  = 0.0241 + 0.2562 x − 0.7341 y
//! M1 = (−1.3515 − 1.7703 x + 5.9114 y) / M
//! M2 = (0.0300 − 31.4424 x + 30.0717 y) / M
//! S(λ) = S0(λ) + M1 S1(λ) + M2 S2(λ)
//! ```
//!
//! with M1 and M2 rounded to three decimals, as CIE 15 specifies, on the
//! 300–830 nm, 5 nm basis.  The result interpolates linearly.
//!
//! The D-series illuminant of a correlated colour temperature goes through
//! the daylight locus, so it lives with it:
//! [`temperature::cie_d::sd_from_cct`](crate::temperature::cie_d::sd_from_cct).

use crate::data;
use crate::error::{Error, Result};
use crate::spectra::{Interpolation, SampledSpectrum, SpectralShape};

/// The D-series illuminant with chromaticity `xy` (CIE 1931).
pub fn sd_cie_illuminant_d_series(xy: [f64; 2]) -> Result<SampledSpectrum> {
    let [x, y] = xy;
    if !(x.is_finite() && y.is_finite()) {
        return Err(Error::OutOfDomain {
            what: "D-series chromaticity",
            expected: "finite x and y",
            value: if x.is_finite() { y } else { x },
        });
    }
    let m = 0.0241 + 0.2562 * x - 0.7341 * y;
    if m == 0.0 {
        return Err(Error::OutOfDomain {
            what: "D-series M = 0.0241 + 0.2562 x − 0.7341 y",
            expected: "non-zero (xy near the daylight locus)",
            value: m,
        });
    }
    let round3 = |v: f64| (v * 1000.0).round_ties_even() / 1000.0;
    let m1 = round3((-1.3515 - 1.7703 * x + 5.9114 * y) / m);
    let m2 = round3((0.03 - 31.4424 * x + 30.0717 * y) / m);
    let basis = data::d_series_basis();
    let (s0, s1, s2) = (&basis[0].spectrum, &basis[1].spectrum, &basis[2].spectrum);
    let values = s0
        .values()
        .iter()
        .zip(s1.values())
        .zip(s2.values())
        .map(|((a, b), c)| a + m1 * b + m2 * c)
        .collect();
    Ok(SampledSpectrum::new(s0.wavelengths().to_vec(), values)?
        .with_interpolation(Interpolation::Linear))
}

/// CIE standard illuminant A (CIE 15:2018 eq. 4.1), relative to 100 at 560 nm:
///
/// ```text
/// S_A(λ) = 100 (560 / λ)⁵ · (exp(1.435e7 / (2848 · 560)) − 1) / (exp(1.435e7 / (2848 λ)) − 1)
/// ```
///
/// (λ in nm; c₂ = 1.435e7 nm·K and T = 2848 K as in its 1931 definition.)
pub fn sd_cie_standard_illuminant_a(shape: SpectralShape) -> Result<SampledSpectrum> {
    SampledSpectrum::from_fn(shape, |w| {
        100.0
            * (560.0 / w).powf(5.0)
            * ((1.435e7_f64 / (2848.0 * 560.0)).exp_m1() / (1.435e7 / (2848.0 * w)).exp_m1())
    })
}

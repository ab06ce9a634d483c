//! Mallett & Yuksel (2019), "Spectral Primary Decomposition for Rendering
//! with sRGB Reflectance" (EGSR 2019, doi:10.2312/SR.20191216):
//! colour-science's `colour.recovery.RGB_to_sd_Mallett2019`.
//!
//! A linear sRGB colour `(r, g, b)` becomes the reflectance
//!
//! ```text
//! ρ(λ) = r · B_r(λ) + g · B_g(λ) + b · B_b(λ)
//! ```
//!
//! with three fixed basis spectra, solved once by the paper's constrained
//! optimisation: each `B_j` reflected under D65 has the sRGB colour of
//! primary `j`; `0 ≤ B_j ≤ 1`; `B_r + B_g + B_b ≤ 1` (= 1 makes white flat).
//! So every RGB in [0, 1]³ gives a reflectance in [0, 1], and the round trip
//! RGB → ρ → XYZ → RGB is linear: `rgb_out = M · rgb` for one 3 × 3 matrix `M`
//! per colorimetric pipeline ([`Basis::round_trip_matrix`]).
//!
//! **The basis.** [`Basis::srgb`] is the published sRGB basis, 380–780 nm at
//! 5 nm, exported from colour-science 0.4.7
//! (`MSDS_BASIS_FUNCTIONS_sRGB_MALLETT2019`) into
//! `data/recovery/mallett2019_srgb_basis.csv` by
//! `data/recovery/export_mallett2019.py` and embedded (`include_str!`, parsed
//! once). [`rgb_to_sd`] is colour's `RGB_to_sd_Mallett2019(RGB)` — `RGB @
//! basis.T`, linear sRGB in, no decoding, clipping or scaling — and the
//! spectrum prefers Sprague interpolation (colour's default for uniform
//! data), so [`rgb_to_sd_aligned`] is colour's `sd.align(shape)`.
//!
//! **How exact is the round trip?** It depends on the pipeline, measured
//! over the 17³ grid of [0, 1]³ (`tests/recovery_reference.rs`):
//!
//! | pipeline | max \|rgb_out − rgb\| | ΔE2000 max |
//! |---|---|---|
//! | the paper's ([`RoundTrip::mallett2019_paper`]): CIE 1931 2° and tabulated D65 sampled at the basis' 5 nm, rectangular sum over 380–780 nm, sRGB primaries with the white *of that D65 spectrum* (xy ≈ 0.312721, 0.329031) and derived matrices | 3.5e-8 | 2.1e-6 (near black) |
//! | colour-science's, Integration: `sd_to_XYZ` (Sprague to the 1 nm CMFs, D65), then the IEC 61966-2-1 sRGB matrices and white (0.3127, 0.3290) | 3.1e-4 | 0.0193 (mean 0.0063) |
//! | colour-science's, ASTM E308 (5 nm sum over 360–780 nm, 360–375 extrapolated), same matrices | 1.7e-4 | 0.0225 (mean 0.0047) |
//!
//! In the second pipeline *no* basis bounded by [0, 1] can be exact: the
//! flat reflectance 1 comes out as RGB (1.000006, 1.000075, 0.999833)
//! (Integration) and no reflectance ≤ 1 reaches (1, 1, 1) exactly (a linear
//! program, run by `tests/reference/generate_colour_recovery.py`, is
//! infeasible). prism reproduces colour's numbers for that pipeline
//! (to 1e-6) and the paper's exactness for its own.
//!
//! **Where it fails.** Outside the sRGB gamut (a component < 0, e.g. BT.2020
//! or spectral colours expressed in sRGB) the spectrum goes negative; above
//! 1 it exceeds 1. Both are reported, never silent: [`upsample`] returns an
//! [`Upsampled`] with the spectrum's value range, [`Upsampled::is_reflectance`]
//! and [`Upsampled::reflectance`] (an [`Error::OutOfDomain`] when the caller
//! asks for a bounded reflectance). A slightly negative RGB component can
//! still give a non-negative spectrum: it is then a physical reflectance that
//! round-trips to that (out-of-gamut) RGB, and is reported as such.
//!
//! **Emission.** Because the basis is defined by its colour *under D65*, the
//! light whose sRGB colour is `rgb` has the spectral power distribution
//! `ρ(λ) · S_D65(λ)` ([`Basis::emission`]; the convention Mitsuba uses for
//! RGB emitters, `srgb_d65`). The method is linear, so the "scale by the
//! largest component" step bounded methods need for HDR colours is a no-op
//! here: `emission(k · rgb) = k · emission(rgb)`, and only negative values
//! (outside the gamut) are non-physical ([`Upsampled::is_non_negative`]).
//!
//! The shared result types [`Upsampled`], [`RoundTrip`] and
//! [`RoundTripError`] live in [`super::round_trip`]; they are re-exported
//! here (and from [`crate::recovery`]) so existing paths keep working.

use std::sync::OnceLock;

use super::round_trip::check_rgb;
pub use super::round_trip::{RoundTrip, RoundTripError, Upsampled};
use crate::colorimetry::Observer;
use crate::data;
use crate::error::{Error, Result};
use crate::models::rgb::{self, RgbColourspace, TransferFunction};
use crate::spectra::{Interpolation, SampledSpectrum, SpectralShape, read_csv_str};

/// `data/recovery/mallett2019_srgb_basis.csv`: `wavelength,R,G,B`.
const SRGB_BASIS_CSV: &str = include_str!("../../data/recovery/mallett2019_srgb_basis.csv");

/// sRGB / ITU-R BT.709 primaries (xy of R, G, B).
const SRGB_PRIMARIES: [[f64; 2]; 3] = [[0.64, 0.33], [0.3, 0.6], [0.15, 0.06]];

/// Three basis spectra on one wavelength grid.
#[derive(Debug, Clone, PartialEq)]
pub struct Basis {
    wavelengths: Vec<f64>,
    components: [Vec<f64>; 3],
    /// CIE D65 at `wavelengths`, / 100 (for [`Basis::emission`]).
    d65: Vec<f64>,
}

impl Basis {
    /// The published sRGB basis (Mallett & Yuksel 2019), 380–780 nm at 5 nm,
    /// as colour-science 0.4.7 ships it (`MSDS_BASIS_FUNCTIONS_sRGB_MALLETT2019`).
    pub fn srgb() -> &'static Basis {
        static CELL: OnceLock<Basis> = OnceLock::new();
        CELL.get_or_init(|| {
            let columns = read_csv_str(SRGB_BASIS_CSV).expect("embedded basis CSV is valid");
            let names: Vec<&str> = columns.iter().map(|c| c.name.as_str()).collect();
            assert_eq!(names, ["R", "G", "B"], "embedded basis CSV columns");
            let wavelengths = columns[0].spectrum.wavelengths().to_vec();
            let [r, g, b] = [0, 1, 2].map(|i| columns[i].spectrum.values().to_vec());
            Basis::new(wavelengths, r, g, b).expect("embedded basis is valid")
        })
    }

    /// A basis from its wavelengths (nm, strictly increasing) and the
    /// spectra of the red, green and blue primaries.
    ///
    /// Errors: as [`SampledSpectrum::new`] for each component.
    pub fn new(wavelengths: Vec<f64>, r: Vec<f64>, g: Vec<f64>, b: Vec<f64>) -> Result<Basis> {
        for c in [&r, &g, &b] {
            SampledSpectrum::new(wavelengths.clone(), c.clone())?;
        }
        let d65 = data::illuminant("D65")?
            .sample(&wavelengths)?
            .iter()
            .map(|v| v / 100.0)
            .collect();
        Ok(Basis {
            wavelengths,
            components: [r, g, b],
            d65,
        })
    }

    /// Wavelengths, nm.
    pub fn wavelengths(&self) -> &[f64] {
        &self.wavelengths
    }

    /// B_r (0), B_g (1) or B_b (2); `None` for any other index.
    pub fn component(&self, i: usize) -> Option<&[f64]> {
        self.components.get(i).map(Vec::as_slice)
    }

    /// `r · B_r + g · B_g + b · B_b` into `out` (one value per wavelength),
    /// without allocating: the per-texel path.
    ///
    /// Errors: a non-finite RGB component ([`Error::OutOfDomain`]), `out` of
    /// the wrong length ([`Error::LengthMismatch`]), a product overflowing
    /// ([`Error::Overflow`]).
    pub fn values_into(&self, rgb: [f64; 3], out: &mut [f64]) -> Result<()> {
        check_rgb(rgb)?;
        if out.len() != self.wavelengths.len() {
            return Err(Error::LengthMismatch {
                wavelengths: self.wavelengths.len(),
                values: out.len(),
            });
        }
        let [br, bg, bb] = &self.components;
        for (i, o) in out.iter_mut().enumerate() {
            *o = rgb[0] * br[i] + rgb[1] * bg[i] + rgb[2] * bb[i];
        }
        if out.iter().any(|v| !v.is_finite()) {
            return Err(Error::Overflow {
                operation: "the Mallett 2019 basis combination",
            });
        }
        Ok(())
    }

    /// The reflectance of linear `rgb` on the basis' own grid (colour's
    /// `RGB_to_sd_Mallett2019(rgb, basis)`), with its value range.
    pub fn upsample(&self, rgb: [f64; 3]) -> Result<Upsampled> {
        let mut values = vec![0.0; self.wavelengths.len()];
        self.values_into(rgb, &mut values)?;
        Ok(Upsampled::new(SampledSpectrum::new(
            self.wavelengths.clone(),
            values,
        )?))
    }

    /// [`upsample`](Self::upsample) aligned to `shape` (colour's
    /// `sd.align(shape)`: Sprague inside the basis' range, constant outside).
    /// The value range is that of the aligned values; Sprague can overshoot
    /// the samples slightly.
    pub fn upsample_aligned(&self, rgb: [f64; 3], shape: SpectralShape) -> Result<Upsampled> {
        Ok(Upsampled::new(self.upsample(rgb)?.spectrum.align(shape)?))
    }

    /// The emitter whose colour is `rgb`: `ρ(λ) · S_D65(λ) / 100` on the basis'
    /// grid (CIE D65, tabulated, 1 at 560 nm), preferring linear
    /// interpolation as the built-in illuminants do. `rgb = (1, 1, 1)` gives
    /// D65 itself; any `rgb ≥ 0` in gamut is non-negative, however large.
    /// See the module documentation.
    pub fn emission(&self, rgb: [f64; 3]) -> Result<Upsampled> {
        let mut values = vec![0.0; self.wavelengths.len()];
        self.values_into(rgb, &mut values)?;
        for (v, s) in values.iter_mut().zip(&self.d65) {
            *v *= s;
        }
        let spectrum = SampledSpectrum::new(self.wavelengths.clone(), values)?
            .with_interpolation(Interpolation::Linear);
        Ok(Upsampled::new(spectrum))
    }

    /// `M` with `rgb_out = M · rgb` through `round_trip`'s pipeline: the
    /// RGB of each basis spectrum, as columns (`M = I` for an exact basis).
    ///
    /// Errors: `round_trip` is on other wavelengths ([`Error::WavelengthsDiffer`]).
    pub fn round_trip_matrix(&self, round_trip: &RoundTrip) -> Result<[[f64; 3]; 3]> {
        round_trip.check_wavelengths(&self.wavelengths)?;
        let mut m = [[0.0; 3]; 3];
        for (j, component) in self.components.iter().enumerate() {
            let c = round_trip.rgb(component)?;
            for i in 0..3 {
                m[i][j] = c[i];
            }
        }
        Ok(m)
    }
}

/// The sRGB colourspace colour-science's `RGB_to_sd_Mallett2019` assumes
/// (linear values): IEC 61966-2-1, D65 (0.3127, 0.3290), the standard's
/// rounded matrices (prism's built-in `"sRGB"`).
pub fn colourspace() -> &'static RgbColourspace {
    rgb::colourspace("sRGB").expect("sRGB is built in")
}

/// The sRGB colourspace of the paper's own derivation: sRGB primaries, the
/// white of the tabulated D65 spectrum integrated against the CIE 1931 2°
/// CMFs at 380–780 nm @ 5 nm (xy ≈ 0.312721, 0.329031), matrices derived
/// from them. In it the published basis is exact to 3.5e-8
/// ([`RoundTrip::mallett2019_paper`]).
pub fn paper_colourspace() -> &'static RgbColourspace {
    RoundTrip::mallett2019_paper().colourspace()
}

/// The reflectance of linear sRGB `rgb` by the published basis, on
/// 380–780 nm @ 5 nm: colour-science's `RGB_to_sd_Mallett2019(rgb)`.
///
/// Errors: a non-finite component, or values overflowing.
pub fn rgb_to_sd(rgb: [f64; 3]) -> Result<SampledSpectrum> {
    Ok(Basis::srgb().upsample(rgb)?.spectrum)
}

/// [`rgb_to_sd`] aligned to `shape` (Sprague inside 380–780 nm, constant
/// outside): colour's `RGB_to_sd_Mallett2019(rgb).align(shape)`.
pub fn rgb_to_sd_aligned(rgb: [f64; 3], shape: SpectralShape) -> Result<SampledSpectrum> {
    Ok(Basis::srgb().upsample_aligned(rgb, shape)?.spectrum)
}

/// [`rgb_to_sd`] with the spectrum's value range: check
/// [`Upsampled::is_reflectance`] (false outside the sRGB gamut).
pub fn upsample(rgb: [f64; 3]) -> Result<Upsampled> {
    Basis::srgb().upsample(rgb)
}

/// [`rgb_to_sd_aligned`] with the aligned spectrum's value range.
pub fn upsample_aligned(rgb: [f64; 3], shape: SpectralShape) -> Result<Upsampled> {
    Basis::srgb().upsample_aligned(rgb, shape)
}

/// [`Basis::emission`] of the published basis.
pub fn emission(rgb: [f64; 3]) -> Result<Upsampled> {
    Basis::srgb().emission(rgb)
}

impl RoundTrip {
    /// The paper's pipeline for the published sRGB basis: CIE 1931 2° CMFs
    /// (prism's 1 nm table) and tabulated CIE D65 at 380, 385, …, 780 nm, a
    /// plain sum `X = Σ ρ S x̄ / Σ S ȳ`, and [`paper_colourspace`] (sRGB
    /// primaries, this D65's own white, derived matrices) — the set-up of the
    /// authors' `calc_basis.m`. The published basis is exact in it to 3.5e-8.
    pub fn mallett2019_paper() -> &'static RoundTrip {
        static CELL: OnceLock<RoundTrip> = OnceLock::new();
        CELL.get_or_init(|| paper_round_trip().expect("built-in data are valid"))
    }
}

fn paper_round_trip() -> Result<RoundTrip> {
    let wavelengths = Basis::srgb().wavelengths().to_vec();
    let cmfs = Observer::Cie1931.cmfs();
    let start = cmfs.shape().start();
    let d65 = data::illuminant("D65")?.sample(&wavelengths)?;
    let mut weights = cmfs.components().map(|bar| {
        wavelengths
            .iter()
            .zip(&d65)
            .map(|(w, s)| bar[(w - start).round() as usize] * s)
            .collect::<Vec<f64>>()
    });
    let white = weights.each_ref().map(|w| w.iter().sum::<f64>());
    for w in &mut weights {
        for v in w.iter_mut() {
            *v /= white[1];
        }
    }
    let sum = white[0] + white[1] + white[2];
    let colourspace = RgbColourspace::new(
        "sRGB (Mallett & Yuksel 2019)",
        SRGB_PRIMARIES,
        [white[0] / sum, white[1] / sum],
        "D65 (tabulated SPD, CIE 1931 2°, 380-780 nm @ 5 nm)",
        TransferFunction::Srgb,
    )?;
    RoundTrip::from_weights(wavelengths, weights, &colourspace)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn published_basis_shape_and_sums() {
        let b = Basis::srgb();
        assert_eq!(b.wavelengths().len(), 81);
        assert_eq!(b.wavelengths()[0], 380.0);
        assert_eq!(b.wavelengths()[80], 780.0);
        for i in 0..81 {
            let s: f64 = (0..3).map(|j| b.component(j).unwrap()[i]).sum();
            assert!((s - 1.0).abs() < 1e-5, "row {i} sums to {s}");
        }
    }

    #[test]
    fn accessors_by_index_are_none_out_of_range() {
        let b = Basis::srgb();
        assert_eq!(b.component(2).map(<[f64]>::len), Some(81));
        assert_eq!(b.component(3), None);
        let rt = RoundTrip::mallett2019_paper();
        assert_eq!(rt.weights(1).map(<[f64]>::len), Some(81));
        assert_eq!(rt.weights(3), None);
        assert_eq!(RoundTrip::smits1999().weights(usize::MAX), None);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(matches!(
            rgb_to_sd([f64::NAN, 0.0, 0.0]),
            Err(Error::OutOfDomain { .. })
        ));
        assert!(matches!(
            rgb_to_sd([f64::MAX; 3]),
            Err(Error::Overflow { .. })
        ));
        let mut short = [0.0; 3];
        assert!(matches!(
            Basis::srgb().values_into([0.1; 3], &mut short),
            Err(Error::LengthMismatch { .. })
        ));
    }

    #[test]
    fn flags() {
        assert!(upsample([0.2, 0.5, 0.9]).unwrap().is_reflectance());
        let red_2020 = upsample([1.66, -0.12, -0.02]).unwrap();
        assert!(!red_2020.is_reflectance() && !red_2020.is_non_negative());
        assert!(red_2020.reflectance().is_err());
        let bright = upsample([2.0, 2.0, 2.0]).unwrap();
        assert!(!bright.is_reflectance() && bright.is_non_negative());
        assert!(emission([5.0, 1.0, 0.5]).unwrap().non_negative().is_ok());
    }
}

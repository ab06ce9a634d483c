//! The failure-visibility types every recovery method shares: the
//! spectrum with its value range ([`Upsampled`]) and the round trip
//! spectrum → XYZ → RGB with its error ([`RoundTrip`], [`RoundTripError`]).
//!
//! Re-exported from [`crate::recovery`] and, for existing callers, from
//! [`super::mallett2019`] and [`super::smits1999`].  The pipelines of those
//! papers ([`RoundTrip::mallett2019_paper`], [`RoundTrip::smits1999`]) are
//! built in their modules, which depend on this one and not the reverse.

use crate::colorimetry::Tristimulus;
use crate::difference::{ParametricFactors, delta_e_cie2000};
use crate::error::{Error, Result};
use crate::models::cie_lab::xyz_to_lab;
use crate::models::cie_xyy::xy_to_xyz;
use crate::models::rgb::RgbColourspace;
use crate::spectra::SampledSpectrum;

/// An upsampled spectrum and its value range, so that a spectrum outside
/// [0, 1] is never silent.
#[derive(Debug, Clone, PartialEq)]
pub struct Upsampled {
    /// The spectrum, unclipped.
    pub spectrum: SampledSpectrum,
    /// Its smallest value.
    pub min: f64,
    /// Its largest value.
    pub max: f64,
}

impl Upsampled {
    /// Slack on the bounds: values within 1e-6 of [0, 1] count as inside
    /// (the published Mallett basis sums to at most 1 + 6.3e-9).
    pub const TOLERANCE: f64 = 1e-6;

    /// `spectrum` with its range.
    pub fn new(spectrum: SampledSpectrum) -> Upsampled {
        let (min, max) = spectrum
            .values()
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        Upsampled { spectrum, min, max }
    }

    /// Whether every value is in [0, 1] (± [`TOLERANCE`](Self::TOLERANCE)):
    /// a physically possible reflectance.
    pub fn is_reflectance(&self) -> bool {
        self.min >= -Self::TOLERANCE && self.max <= 1.0 + Self::TOLERANCE
    }

    /// Whether every value is ≥ 0 (− [`TOLERANCE`](Self::TOLERANCE)): a
    /// physically possible emission spectrum.
    pub fn is_non_negative(&self) -> bool {
        self.min >= -Self::TOLERANCE
    }

    /// The spectrum if it is a reflectance, else [`Error::OutOfDomain`]
    /// naming the offending extreme.
    pub fn reflectance(self) -> Result<SampledSpectrum> {
        check_reflectance_range(self.min, self.max)?;
        Ok(self.spectrum)
    }

    /// The spectrum if it is non-negative (an emission), else
    /// [`Error::OutOfDomain`].
    pub fn non_negative(self) -> Result<SampledSpectrum> {
        if self.min < -Self::TOLERANCE {
            return Err(Error::OutOfDomain {
                what: "upsampled spectrum minimum",
                expected: "≥ 0: the RGB is outside the colours this method can produce",
                value: self.min,
            });
        }
        Ok(self.spectrum)
    }
}

/// The round trip spectrum → XYZ → RGB of one colorimetric pipeline, as
/// weights on one wavelength grid: `XYZ = W · values` (perfect reflector
/// Y = 1), then the colourspace's XYZ → RGB matrix, no adaptation.
#[derive(Debug, Clone, PartialEq)]
pub struct RoundTrip {
    wavelengths: Vec<f64>,
    weights: [Vec<f64>; 3],
    colourspace: RgbColourspace,
    white: [f64; 3],
}

/// How far one conversion is from its input.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RoundTripError {
    /// The RGB the spectrum comes back as.
    pub rgb: [f64; 3],
    /// `max |rgb − input|` over the three components.
    pub max_abs_rgb: f64,
    /// CIEDE2000 between the input and `rgb`, both through the colourspace's
    /// RGB → XYZ matrix and CIELAB relative to its whitepoint.
    pub delta_e_2000: f64,
}

impl RoundTrip {
    /// The pipeline of `tristimulus` (observer, illuminant — the
    /// colourspace's white as a spectrum —, method) for spectra on
    /// `template`'s wavelengths with its preferred interpolation and
    /// extrapolation (its values are ignored), then `colourspace`. XYZ is
    /// colour-science's `sd_to_XYZ(...) / 100`.
    pub fn new(
        tristimulus: &Tristimulus,
        template: &SampledSpectrum,
        colourspace: &RgbColourspace,
    ) -> Result<RoundTrip> {
        let w = tristimulus.weights_like(template)?;
        let weights = w
            .components()
            .map(|c| c.iter().map(|v| v / 100.0).collect());
        RoundTrip::from_weights(template.wavelengths().to_vec(), weights, colourspace)
    }

    /// A pipeline from explicit weights (`XYZ = W · values`, perfect
    /// reflector Y = 1) on `wavelengths`.
    pub fn from_weights(
        wavelengths: Vec<f64>,
        weights: [Vec<f64>; 3],
        colourspace: &RgbColourspace,
    ) -> Result<RoundTrip> {
        for w in &weights {
            SampledSpectrum::new(wavelengths.clone(), w.clone())?;
        }
        Ok(RoundTrip {
            wavelengths,
            weights,
            colourspace: colourspace.clone(),
            white: xy_to_xyz(colourspace.whitepoint()),
        })
    }

    /// Wavelengths the weights apply to, nm.
    pub fn wavelengths(&self) -> &[f64] {
        &self.wavelengths
    }

    /// W_x (0), W_y (1) or W_z (2); `None` for any other index.
    pub fn weights(&self, i: usize) -> Option<&[f64]> {
        self.weights.get(i).map(Vec::as_slice)
    }

    /// The colourspace RGB comes back in.
    pub fn colourspace(&self) -> &RgbColourspace {
        &self.colourspace
    }

    /// XYZ (perfect reflector Y = 1) of values on [`wavelengths`](Self::wavelengths).
    pub fn xyz(&self, values: &[f64]) -> Result<[f64; 3]> {
        if values.len() != self.wavelengths.len() {
            return Err(Error::LengthMismatch {
                wavelengths: self.wavelengths.len(),
                values: values.len(),
            });
        }
        let xyz = self
            .weights
            .each_ref()
            .map(|w| w.iter().zip(values).map(|(w, v)| w * v).sum::<f64>());
        if xyz.iter().any(|v| !v.is_finite()) {
            return Err(Error::Overflow {
                operation: "the round-trip tristimulus sum",
            });
        }
        Ok(xyz)
    }

    /// Linear RGB of values on [`wavelengths`](Self::wavelengths).
    pub fn rgb(&self, values: &[f64]) -> Result<[f64; 3]> {
        Ok(self.colourspace.xyz_to_rgb(self.xyz(values)?))
    }

    /// CIEDE2000 between two linear RGB colours of the colourspace (each
    /// through its RGB → XYZ matrix, CIELAB relative to its whitepoint).
    pub fn delta_e_2000(&self, rgb_1: [f64; 3], rgb_2: [f64; 3]) -> f64 {
        let lab = |c| xyz_to_lab(self.colourspace.rgb_to_xyz(c), self.white);
        delta_e_cie2000(lab(rgb_1), lab(rgb_2), ParametricFactors::default())
    }

    /// The round-trip error of `spectrum`, upsampled from `rgb`.
    ///
    /// Errors: `spectrum` is on other wavelengths ([`Error::WavelengthsDiffer`]).
    pub fn check(&self, rgb: [f64; 3], spectrum: &SampledSpectrum) -> Result<RoundTripError> {
        self.check_wavelengths(spectrum.wavelengths())?;
        let out = self.rgb(spectrum.values())?;
        Ok(RoundTripError {
            rgb: out,
            max_abs_rgb: (0..3).map(|i| (out[i] - rgb[i]).abs()).fold(0.0, f64::max),
            delta_e_2000: self.delta_e_2000(rgb, out),
        })
    }

    pub(crate) fn check_wavelengths(&self, wavelengths: &[f64]) -> Result<()> {
        let same = wavelengths.len() == self.wavelengths.len()
            && wavelengths
                .iter()
                .zip(&self.wavelengths)
                .all(|(a, b)| (a - b).abs() <= 1e-9);
        if same {
            return Ok(());
        }
        let (ls, le) = ends(&self.wavelengths);
        let (rs, re) = ends(wavelengths);
        Err(Error::WavelengthsDiffer {
            operation: "a round trip",
            left_len: self.wavelengths.len(),
            left_start: ls,
            left_end: le,
            right_len: wavelengths.len(),
            right_start: rs,
            right_end: re,
        })
    }
}

fn ends(w: &[f64]) -> (f64, f64) {
    (
        w.first().copied().unwrap_or(f64::NAN),
        w.last().copied().unwrap_or(f64::NAN),
    )
}

/// `Ok` when a spectrum with extremes `min`, `max` is a reflectance (in
/// [0, 1] within [`Upsampled::TOLERANCE`]); else the error naming the extreme.
pub(crate) fn check_reflectance_range(min: f64, max: f64) -> Result<()> {
    if min < -Upsampled::TOLERANCE {
        return Err(Error::OutOfDomain {
            what: "upsampled reflectance minimum",
            expected: "≥ 0: the RGB is outside the colours this method can reflect",
            value: min,
        });
    }
    if max > 1.0 + Upsampled::TOLERANCE {
        return Err(Error::OutOfDomain {
            what: "upsampled reflectance maximum",
            expected: "≤ 1: the RGB is brighter than a reflectance can be",
            value: max,
        });
    }
    Ok(())
}

/// `Ok` when every RGB component is finite.
pub(crate) fn check_rgb(rgb: [f64; 3]) -> Result<()> {
    match rgb.iter().find(|c| !c.is_finite()) {
        Some(&value) => Err(Error::OutOfDomain {
            what: "RGB component",
            expected: "a finite number",
            value,
        }),
        None => Ok(()),
    }
}

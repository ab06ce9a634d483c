//! Spectral upsampling (recovery): RGB → spectrum (`colour.recovery`).
//!
//! One module per paper: Smits 1999, Mallett & Yuksel 2019, Jakob & Hanika
//! 2019. The failure-visibility types they share — [`Upsampled`] (a spectrum
//! with its value range), [`RoundTrip`] and [`RoundTripError`] — live in
//! [`round_trip`] and are re-exported here.
//!
//! # The front door
//!
//! [`upsample`] takes linear RGB, a [`Method`] and a [`SpectralShape`] and
//! returns a [`Recovered`]: the spectrum on that shape, its value range and
//! the round-trip ΔE2000 (RGB → spectrum → XYZ → RGB) in *the method's own*
//! pipeline — its white and colourspace, the ones it was designed in:
//!
//! | method | RGB it takes (linear) | round trip |
//! |---|---|---|
//! | [`Method::Smits1999`] | sRGB primaries, white **E** ([`smits1999::colourspace`]) | colour-science's: the native 10-bin spectrum, CIE 1931 2°, illuminant E, Integration, then that colourspace ([`RoundTrip::smits1999`]); approximate by design (ΔE2000 ≤ 3.32 in the cube) |
//! | [`Method::Mallett2019`] | sRGB primaries, white of the tabulated D65 spectrum (xy ≈ 0.312721, 0.329031; [`mallett2019::paper_colourspace`]) — the IEC sRGB white to 1e-5 | the paper's: the native 81-bin spectrum, CIE 1931 2° × D65 at 380–780 nm @ 5 nm, plain sum, that colourspace ([`RoundTrip::mallett2019_paper`]); exact (≤ 3e-6) in the cube |
//! | [`Method::Jakob2019`] | IEC 61966-2-1 sRGB (D65, the standard's matrices) | [`jakob2019::Jakob2019::srgb`]'s: the sigmoid on the 1 nm grid 360–830 nm, CIE 1931 2°, D65, Integration, Lab of the spectrum relative to the perfect reflector and of the target relative to RGB (1, 1, 1) (see [`jakob2019`]); table lookup, ≤ 0.01 in the cube (tested; figures in docs/accuracy.md) |
//!
//! The three whites are D65, or E for Smits. The ΔE is that of the method's
//! *native* spectrum (Smits's 10 bins, Mallett's 81, Jakob's analytic
//! sigmoid); the returned spectrum is that one on `shape` (Smits: linear
//! interpolation, Mallett: Sprague, constant extrapolation; Jakob:
//! evaluated). On a shape covering 380–780 nm at ≤ 5 nm the difference is
//! negligible; a narrower shape drops what lies outside it, which the ΔE does
//! not see. `min` / `max` are of the returned values.
//!
//! [`upsample_bounded`] errs instead of returning a colour that misses: when
//! the round trip exceeds the caller's ΔE2000 bound or the spectrum leaves
//! [0, 1] by more than [`Upsampled::TOLERANCE`] (not a reflectance). For
//! Jakob-Hanika it refines a missing table lookup by a direct fit first
//! ([`jakob2019::Jakob2019::recover_bounded`]).

pub mod jakob2019;
pub mod mallett2019;
pub mod round_trip;
pub mod smits1999;

use std::fmt;
use std::str::FromStr;

use round_trip::check_rgb;
pub use round_trip::{RoundTrip, RoundTripError, Upsampled};

use crate::error::{Error, Result};
use crate::spectra::{SampledSpectrum, SpectralShape};

/// An RGB → spectrum method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Method {
    /// Smits (1999): piecewise-constant basis ([`smits1999`]).
    Smits1999,
    /// Mallett & Yuksel (2019): three-spectrum basis ([`mallett2019`]).
    Mallett2019,
    /// Jakob & Hanika (2019): sigmoid of a quadratic, table ([`jakob2019`]).
    Jakob2019,
}

impl Method {
    /// All methods, in publication order.
    pub const ALL: [Method; 3] = [Method::Smits1999, Method::Mallett2019, Method::Jakob2019];

    /// `"Smits1999"`, `"Mallett2019"` or `"Jakob2019"`.
    pub fn name(self) -> &'static str {
        match self {
            Method::Smits1999 => "Smits1999",
            Method::Mallett2019 => "Mallett2019",
            Method::Jakob2019 => "Jakob2019",
        }
    }

    /// The method named `name`, ignoring case and punctuation
    /// (`"smits1999"`, `"Mallett-2019"`, `"JAKOB_2019"`; also
    /// `"mallett-yuksel 2019"`, `"jakob-hanika 2019"`).
    ///
    /// Errors: [`Error::UnknownName`] listing the names.
    pub fn from_name(name: &str) -> Result<Method> {
        match crate::math::name_key(name).as_str() {
            "smits1999" => Ok(Method::Smits1999),
            "mallett2019" | "mallettyuksel2019" => Ok(Method::Mallett2019),
            "jakob2019" | "jakobhanika2019" => Ok(Method::Jakob2019),
            _ => Err(Error::UnknownName {
                kind: "recovery method",
                name: name.to_string(),
                known: "Smits1999, Mallett2019, Jakob2019".to_string(),
            }),
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = Error;
    fn from_str(s: &str) -> Result<Method> {
        Method::from_name(s)
    }
}

/// A spectrum recovered from RGB, with what makes a failure visible.
#[derive(Debug, Clone, PartialEq)]
pub struct Recovered {
    /// The method that made it.
    pub method: Method,
    /// The spectrum on the requested shape, unclipped.
    pub spectrum: SampledSpectrum,
    /// Its smallest value.
    pub min: f64,
    /// Its largest value.
    pub max: f64,
    /// Round-trip CIEDE2000 in the method's own pipeline (see the module
    /// documentation); ∞ if it is not finite.
    pub delta_e_2000: f64,
}

impl Recovered {
    /// Whether every value is in [0, 1] (± [`Upsampled::TOLERANCE`]).
    pub fn is_reflectance(&self) -> bool {
        self.min >= -Upsampled::TOLERANCE && self.max <= 1.0 + Upsampled::TOLERANCE
    }

    /// Whether every value is ≥ 0 (− [`Upsampled::TOLERANCE`]).
    pub fn is_non_negative(&self) -> bool {
        self.min >= -Upsampled::TOLERANCE
    }
}

fn finite_or_infinity(v: f64) -> f64 {
    if v.is_finite() { v } else { f64::INFINITY }
}

fn recovered(method: Method, spectrum: SampledSpectrum, delta_e_2000: f64) -> Recovered {
    let u = Upsampled::new(spectrum);
    Recovered {
        method,
        spectrum: u.spectrum,
        min: u.min,
        max: u.max,
        delta_e_2000: finite_or_infinity(delta_e_2000),
    }
}

/// Linear `rgb` → spectrum on `shape` by `method`, with its value range and
/// round-trip ΔE2000 (module documentation: which RGB each method takes and
/// which pipeline its round trip uses). Jakob-Hanika is the table lookup,
/// unrefined. Never clips or hides a miss: check
/// [`Recovered::delta_e_2000`] and [`Recovered::is_reflectance`], or use
/// [`upsample_bounded`].
///
/// Errors: a non-finite component ([`Error::OutOfDomain`]); values
/// overflowing (Smits, Mallett: [`Error::NonFiniteValue`] /
/// [`Error::Overflow`]).
pub fn upsample(rgb: [f64; 3], method: Method, shape: SpectralShape) -> Result<Recovered> {
    check_rgb(rgb)?;
    match method {
        Method::Smits1999 => {
            let native = smits1999::rgb_to_sd(rgb)?;
            let e = RoundTrip::smits1999().check(rgb, &native)?;
            Ok(recovered(method, native.align(shape)?, e.delta_e_2000))
        }
        Method::Mallett2019 => {
            let native = mallett2019::rgb_to_sd(rgb)?;
            let e = RoundTrip::mallett2019_paper().check(rgb, &native)?;
            Ok(recovered(method, native.align(shape)?, e.delta_e_2000))
        }
        Method::Jakob2019 => {
            let (spectrum, delta_e) = jakob2019::Jakob2019::srgb().spectrum(rgb, shape)?;
            Ok(recovered(method, spectrum, delta_e))
        }
    }
}

/// [`upsample`], or [`Error::OutOfDomain`] when the result misses: its
/// round-trip ΔE2000 exceeds `max_delta_e`, or the spectrum is not a
/// reflectance (leaves [0, 1] by more than [`Upsampled::TOLERANCE`]; Smits's
/// red and cyan bases reach 1.0149, so saturated reds fail here even inside
/// the cube). Jakob-Hanika refines a table lookup that misses the bound by a
/// direct fit (≈ 0.1–1 ms) before giving up.
///
/// Errors: as [`upsample`]; `max_delta_e` not a number ≥ 0.
pub fn upsample_bounded(
    rgb: [f64; 3],
    method: Method,
    shape: SpectralShape,
    max_delta_e: f64,
) -> Result<Recovered> {
    let valid_bound = max_delta_e >= 0.0; // false for NaN
    if !valid_bound {
        return Err(Error::OutOfDomain {
            what: "the ΔE2000 bound",
            expected: "a number ≥ 0",
            value: max_delta_e,
        });
    }
    let r = match method {
        Method::Jakob2019 => {
            check_rgb(rgb)?;
            let (spectrum, delta_e) =
                jakob2019::Jakob2019::srgb().spectrum_bounded(rgb, shape, max_delta_e)?;
            recovered(method, spectrum, delta_e)
        }
        _ => upsample(rgb, method, shape)?,
    };
    if r.delta_e_2000 > max_delta_e {
        return Err(Error::OutOfDomain {
            what: "round-trip ΔE2000 of the recovered spectrum",
            expected: "within the caller's bound (the method cannot reach this RGB)",
            value: r.delta_e_2000,
        });
    }
    round_trip::check_reflectance_range(r.min, r.max)?;
    Ok(r)
}

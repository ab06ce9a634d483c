//! Jakob & Hanika (2019): RGB → reflectance as the sigmoid of a quadratic.
//!
//! W. Jakob and J. Hanika, *A Low-Dimensional Function Space for Efficient
//! Spectral Upsampling*, Computer Graphics Forum 38(2), 147–155 (2019).
//!
//! ```text
//! R(λ) = S(c₀ λ² + c₁ λ + c₂),   S(x) = ½ + x / (2 √(1 + x²))
//! ```
//!
//! R is in (0, 1) for every finite x, so every result is a valid reflectance.
//! The three coefficients of a colour are found by Gauss-Newton in CIELAB
//! ([`Fitter::fit`]); for speed they are precomputed on a 3-D table over RGB
//! ([`Table`], built by [`build_table`]), which a lookup interpolates
//! tricubically ([`Table::lookup`]: cubic Hermite with the fit's exact
//! tangents, on q √z, q the quadratic's values at three wavelengths, from
//! the cell's 8 corners; see there).  As in the paper (and pbrt-v4's
//! `rgb2spec_opt`), the table is split by the largest channel: for each of
//! R, G, B a cube indexed by (the largest value z, the next channel / z, the
//! one after / z), the nodes crowding towards black and the brightest
//! colours ([`z_scale`]) and towards the cube's faces ([`xy_scale`]), where
//! the coefficients change fastest.

//! # Conventions
//!
//! * **Linear RGB.** Table and fit take *linear* RGB of the colourspace (no
//!   transfer function); decode first with the colourspace's
//!   [`TransferFunction`](crate::models::rgb::TransferFunction).
//! * **Wavelength normalisation.** The optimiser works on t = (λ − 360) / 470
//!   ∈ [0, 1] (the CIE 1931 CMF range, as pbrt); the table stores those
//!   normalised coefficients as f32, and [`Coefficients`] carries the
//!   dimensional ones (λ in nm, f64), the form pbrt and colour-science use.
//! * **Integration.** The spectrum's XYZ is the rectangular sum on the 1 nm
//!   grid 360–830 nm under the colourspace's illuminant aligned to it, with
//!   k so that the perfect reflector has Y = 1: exactly
//!   [`Tristimulus`](crate::colorimetry::Tristimulus) with
//!   [`TristimulusMethod::Integration`](crate::colorimetry::TristimulusMethod)
//!   (divided by 100).
//! * **Round-trip error.** The target's CIELAB is taken relative to the
//!   colourspace's white (RGB = 1, 1, 1 through its matrix), the spectrum's
//!   relative to the illuminant's white (the perfect reflector) — i.e. the
//!   XYZ-scaling adaptation from one white to the other.  The two whites
//!   differ slightly (sRGB's published matrix gives Z = 1.0890, the D65
//!   spectrum under the 1931 observer Z = 1.08883); without this, RGB
//!   (1, 1, 1) would be unreachable by ΔE00 ≈ 0.013, an artefact of the
//!   rounded matrix rather than of the method.  The error reported
//!   everywhere is ΔE2000 ([`delta_e_cie2000`](crate::difference::delta_e_cie2000)) between the two.
//!
//! # Failure, made visible
//!
//! A reflectance can't reach colours outside the object-colour solid of the
//! illuminant (e.g. BT.2020's green expressed in sRGB, negative components,
//! components > 1).  colour-science silently returns its best fit there.
//! prism returns every result together with its round-trip ΔE2000
//! ([`Recovery`], [`Fit`]); the `_bounded` variants return
//! [`Error::OutOfDomain`](crate::Error::OutOfDomain) when it exceeds the caller's bound.  No input
//! panics or produces NaN: non-finite RGB gives ΔE = ∞ (and an error from
//! the bounded variants).
//!
//! # Where things are
//!
//! `sigmoid` (S, [`Coefficients`], the f32 and AVX2 evaluation), `fitter`
//! (the Gauss-Newton fit, [`Fitter`]), `table` (the [`Table`]'s layout and
//! nodes), `table_io` (its byte format and the embedded sRGB table), `cell`
//! (the corner sum, scalar and AVX2), `lookup` (RGB → coefficients through
//! the table), `build` ([`build_table`]); here, [`Jakob2019`]: a table with
//! its fitter.  Every public item is re-exported here.

mod build;
mod cell;
mod fitter;
mod lookup;
mod sigmoid;
mod table;
mod table_io;

use std::sync::OnceLock;

pub use build::{build_table, build_table_with};
pub use fitter::{Fit, Fitter, MAX_COEFFICIENT, colourspace_illuminant, fit};
pub use sigmoid::{
    Coefficients, LAMBDA_MAX, LAMBDA_MIN, eval, eval_normalised_f32, eval_normalised_f32_scalar,
    normalised_wavelengths, sigmoid,
};
pub use table::{RESOLUTION, SAMPLE_WAVELENGTHS, Table, xy_scale, z_scale};
pub use table_io::{HEADER_LEN, MAGIC, TANGENT_HEADER_LEN, TANGENT_MAGIC};

use crate::error::Result;
use crate::recovery::round_trip::check_rgb;
use crate::spectra::{SampledSpectrum, SpectralShape};
use fitter::{bounded, check_bound};

/// A table with the [`Fitter`] of its colourspace: lookups that come with
/// their round-trip error, bounded variants, direct fits for colours the
/// table doesn't reach.
#[derive(Debug, Clone)]
pub struct Jakob2019<'a> {
    table: &'a Table,
    fitter: Fitter,
}

/// Coefficients for an RGB with their round-trip error.
pub type Recovery = Fit;

/// The unbounded (illuminant / emission) variant of pbrt-v4's
/// `RGBUnboundedSpectrum`: `scale · S(…)`, where RGB / scale (scale = 2 ·
/// max channel) is looked up as a reflectance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scaled {
    pub coefficients: Coefficients,
    pub scale: f64,
    /// Round-trip ΔE2000 of scale · R(λ); ∞ for non-finite RGB.
    pub delta_e: f64,
}

impl Scaled {
    /// scale · R(λ).
    #[inline]
    pub fn eval(&self, wavelength_nm: f64) -> f64 {
        self.scale * self.coefficients.eval(wavelength_nm)
    }
}

impl Jakob2019<'static> {
    /// The embedded sRGB table with the sRGB fitter (D65).
    pub fn srgb() -> &'static Jakob2019<'static> {
        static CELL: OnceLock<Jakob2019<'static>> = OnceLock::new();
        CELL.get_or_init(|| {
            let cs = crate::models::rgb::colourspace("srgb").expect("sRGB is built in");
            Jakob2019::new(Table::srgb(), Fitter::new(cs).expect("D65 is built in"))
        })
    }
}

impl<'a> Jakob2019<'a> {
    /// `table` (built for `fitter`'s colourspace and illuminant) with `fitter`.
    pub fn new(table: &'a Table, fitter: Fitter) -> Self {
        Jakob2019 { table, fitter }
    }

    /// The table.
    pub fn table(&self) -> &Table {
        self.table
    }

    /// The fitter.
    pub fn fitter(&self) -> &Fitter {
        &self.fitter
    }

    /// Fast path: [`Table::lookup`], no error computed.
    #[inline]
    pub fn lookup(&self, rgb: [f64; 3]) -> Coefficients {
        self.table.lookup(rgb)
    }

    /// Table lookup with its round-trip ΔE2000 against the *unclamped*
    /// `rgb` (≈ 1 µs for the error: one 471-band integration).
    pub fn recover(&self, rgb: [f64; 3]) -> Recovery {
        let coefficients = self.table.lookup(rgb);
        let delta_e = if rgb.iter().all(|v| v.is_finite()) {
            self.fitter.delta_e(&coefficients, rgb)
        } else {
            f64::INFINITY
        };
        Fit {
            coefficients,
            delta_e,
        }
    }

    /// Table lookup, refined by a direct fit from it when its error exceeds
    /// `max_delta_e`; [`Error::OutOfDomain`](crate::Error::OutOfDomain) if even the fit exceeds it
    /// (the colour is outside what a reflectance reaches, to that bound) or
    /// `rgb` is not finite.
    pub fn recover_bounded(&self, rgb: [f64; 3], max_delta_e: f64) -> Result<Recovery> {
        check_bound(max_delta_e)?;
        check_rgb(rgb)?;
        let table = self.recover(rgb);
        if table.delta_e <= max_delta_e {
            return Ok(table);
        }
        let fit = self.fitter.fit(rgb, Some(table.coefficients));
        bounded(
            if fit.delta_e < table.delta_e {
                fit
            } else {
                table
            },
            max_delta_e,
        )
    }

    /// The best the method can do for `rgb`: the table lookup, refined by a
    /// direct fit when its error exceeds `tolerance`; the better of the two.
    pub fn recover_best(&self, rgb: [f64; 3], tolerance: f64) -> Recovery {
        let table = self.recover(rgb);
        if table.delta_e <= tolerance || tolerance.is_nan() || !rgb.iter().all(|v| v.is_finite()) {
            return table;
        }
        let fit = self.fitter.fit(rgb, Some(table.coefficients));
        if fit.delta_e < table.delta_e {
            fit
        } else {
            table
        }
    }

    /// The reflectance of `rgb` on `shape`, with its round-trip ΔE2000.
    pub fn spectrum(&self, rgb: [f64; 3], shape: SpectralShape) -> Result<(SampledSpectrum, f64)> {
        let r = self.recover(rgb);
        Ok((r.coefficients.spectrum(shape)?, r.delta_e))
    }

    /// [`spectrum`](Self::spectrum), or an error beyond `max_delta_e`.
    pub fn spectrum_bounded(
        &self,
        rgb: [f64; 3],
        shape: SpectralShape,
        max_delta_e: f64,
    ) -> Result<(SampledSpectrum, f64)> {
        let r = self.recover_bounded(rgb, max_delta_e)?;
        Ok((r.coefficients.spectrum(shape)?, r.delta_e))
    }

    /// Unbounded variant (lights, emission): RGB ≥ 0 of any magnitude as
    /// scale · R(λ), scale = 2 · max(r, g, b) (pbrt-v4's
    /// `RGBUnboundedSpectrum`), with its round-trip ΔE2000.  Negative
    /// components are clamped for the lookup and show in the error.
    pub fn recover_unbounded(&self, rgb: [f64; 3]) -> Scaled {
        if !rgb.iter().all(|v| v.is_finite()) {
            return Scaled {
                coefficients: self.table.lookup([0.0; 3]),
                scale: 0.0,
                delta_e: f64::INFINITY,
            };
        }
        let m = rgb.iter().fold(0.0f64, |m, &v| m.max(v));
        let (coefficients, scale) = if m > 0.0 {
            let s = 2.0 * m;
            (self.table.lookup(rgb.map(|v| v / s)), s)
        } else {
            (Coefficients::constant(0.0), 0.0)
        };
        Scaled {
            coefficients,
            scale,
            delta_e: self.fitter.delta_e_scaled(&coefficients, scale, rgb),
        }
    }
}

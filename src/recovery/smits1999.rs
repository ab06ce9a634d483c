//! Smits (1999), "An RGB-to-Spectrum Conversion for Reflectances" (Journal
//! of Graphics Tools 4(4), 11–22, doi:10.1080/10867651.1999.10487511):
//! colour-science's `colour.recovery.RGB_to_sd_Smits1999`.
//!
//! Seven piecewise-constant basis spectra — white, cyan, magenta, yellow,
//! red, green, blue — tabulated at ten wavelengths 380, 417.7778, …, 720 nm
//! ([`WAVELENGTHS`]; colour rounds them to 4 decimals, so the grid is uniform
//! only to 1e-4 nm and counts as non-uniform). With `min ≤ mid ≤ max` the
//! sorted components, the spectrum is
//!
//! ```text
//! white · min + <secondary of the two largest> · (mid − min) + <primary of the largest> · (max − mid)
//! ```
//!
//! evaluated in colour's order and with its tie-breaking (`R ≤ G and R ≤ B`
//! first, then `G ≤ R and G ≤ B`, then B smallest; `≤` between the other
//! two). The result prefers **linear** interpolation (colour sets
//! `LinearInterpolator` on the basis "to preserve the shape"), constant
//! extrapolation, so [`rgb_to_sd_aligned`] is colour's `sd.align(shape)`.
//!
//! **The RGB it takes** is linear RGB in colour's `RGB_COLOURSPACE_SMITS1999`
//! ([`colourspace`]): the sRGB primaries with whitepoint **E** (1/3, 1/3) and
//! matrices derived from them — white RGB (1, 1, 1) is the flat (E) white,
//! which is what Smits's flat white spectrum reflects. [`xyz_to_rgb`] is
//! colour's `XYZ_to_RGB_Smits1999`.
//!
//! **Approximate by design.** The round trip RGB → spectrum → XYZ (CIE 1931
//! 2°, illuminant E, Integration) → RGB is not exact: over the 17³ grid of
//! [0, 1]³ ΔE2000 reaches 3.32 (mean 1.45; greys ≤ 0.086), and
//! |rgb_out − rgb| 0.092 — colour-science's own numbers, reproduced to 1e-6
//! (`tests/recovery_reference.rs`). The spectrum is not bounded by 1 even
//! inside the cube: the red basis is 1.0149 above 606 nm and cyan 1.0007, so
//! saturated reds and cyans exceed 1 (max 1.0149); outside the cube (any
//! component < 0) it goes negative. [`upsample`] returns the spectrum with
//! its value range ([`Upsampled`]) so that neither is silent.
//!
//! **Unbounded RGB / illuminants.** The construction is positively
//! homogeneous — `S(k · rgb) = k · S(rgb)` for `k > 0` — so scaling an HDR
//! colour down by its largest component and back up changes nothing.
//! Smits's paper and colour-science define the reflectance basis only; no
//! illuminant basis is provided (the "RGBIllum2Spec" tables found in some
//! renderers are a separate derivation, not Smits's).

use std::sync::OnceLock;

pub use super::round_trip::{RoundTrip, RoundTripError, Upsampled};
use crate::colorimetry::{Observer, Tristimulus, TristimulusMethod};
use crate::data;
use crate::error::{Error, Result};
use crate::models::rgb::{RgbColourspace, TransferFunction};
use crate::spectra::{Interpolation, SampledSpectrum, SpectralShape};

/// The basis' wavelengths, nm: colour's `SDS_SMITS1999` keys (10 bins over
/// 380–720 nm, rounded to 4 decimals).
pub const WAVELENGTHS: [f64; 10] = [
    380.0, 417.7778, 455.5556, 493.3333, 531.1111, 568.8889, 606.6667, 644.4444, 682.2222, 720.0,
];

/// White basis spectrum.
pub const WHITE: [f64; 10] = [1.0, 1.0, 0.9999, 0.9993, 0.9992, 0.9998, 1.0, 1.0, 1.0, 1.0];
/// Cyan basis spectrum.
pub const CYAN: [f64; 10] = [
    0.9710, 0.9426, 1.0007, 1.0007, 1.0007, 1.0007, 0.1564, 0.0, 0.0, 0.0,
];
/// Magenta basis spectrum.
pub const MAGENTA: [f64; 10] = [
    1.0, 1.0, 0.9685, 0.2229, 0.0, 0.0458, 0.8369, 1.0, 1.0, 0.9959,
];
/// Yellow basis spectrum.
pub const YELLOW: [f64; 10] = [
    0.0001, 0.0, 0.1088, 0.6651, 1.0, 1.0, 0.9996, 0.9586, 0.9685, 0.9840,
];
/// Red basis spectrum.
pub const RED: [f64; 10] = [
    0.1012, 0.0515, 0.0, 0.0, 0.0, 0.0, 0.8325, 1.0149, 1.0149, 1.0149,
];
/// Green basis spectrum.
pub const GREEN: [f64; 10] = [
    0.0, 0.0, 0.0273, 0.7937, 1.0, 0.9418, 0.1719, 0.0, 0.0, 0.0025,
];
/// Blue basis spectrum.
pub const BLUE: [f64; 10] = [
    1.0, 1.0, 0.8916, 0.3323, 0.0, 0.0, 0.0003, 0.0369, 0.0483, 0.0496,
];

/// The colourspace's primaries (xy of R, G, B): sRGB's (colour's
/// `PRIMARIES_SMITS1999 = RGB_COLOURSPACE_sRGB.primaries`).
pub const PRIMARIES: [[f64; 2]; 3] = [[0.64, 0.33], [0.3, 0.6], [0.15, 0.06]];

/// The colourspace's whitepoint: CIE illuminant E, xy (1/3, 1/3)
/// (colour's `CCS_WHITEPOINT_SMITS1999`).
pub const WHITEPOINT: [f64; 2] = [1.0 / 3.0, 1.0 / 3.0];

/// The whitepoint's name (colour's `WHITEPOINT_NAME_SMITS1999`).
pub const WHITEPOINT_NAME: &str = "E";

/// colour's `RGB_COLOURSPACE_SMITS1999`: [`PRIMARIES`], [`WHITEPOINT`],
/// matrices derived from them (normalised primary matrix), linear values.
pub fn colourspace() -> &'static RgbColourspace {
    static CELL: OnceLock<RgbColourspace> = OnceLock::new();
    CELL.get_or_init(|| {
        RgbColourspace::new(
            "Smits 1999",
            PRIMARIES,
            WHITEPOINT,
            WHITEPOINT_NAME,
            TransferFunction::Linear,
        )
        .expect("sRGB primaries and E are a valid colourspace")
    })
}

impl RoundTrip {
    /// colour-science's round trip for Smits 1999 (`RGB_to_sd_Smits1999` →
    /// `sd_to_XYZ` → `XYZ_to_RGB_Smits1999`): CIE 1931 2°, illuminant E,
    /// Integration (the basis aligned linearly to the 1 nm CMFs), then
    /// [`colourspace`] (sRGB primaries, white E). For spectra on
    /// [`WAVELENGTHS`].
    pub fn smits1999() -> &'static RoundTrip {
        static CELL: OnceLock<RoundTrip> = OnceLock::new();
        CELL.get_or_init(|| {
            let build = || -> Result<RoundTrip> {
                let t = Tristimulus::new(
                    Observer::Cie1931,
                    Some(data::illuminant("E")?),
                    TristimulusMethod::Integration,
                )?;
                let template = rgb_to_sd([0.5; 3])?;
                RoundTrip::new(&t, &template, colourspace())
            };
            build().expect("built-in data are valid")
        })
    }
}

/// XYZ (white Y = 1, illuminant E) → linear RGB of [`colourspace`]:
/// colour's `XYZ_to_RGB_Smits1999`.
pub fn xyz_to_rgb(xyz: [f64; 3]) -> [f64; 3] {
    colourspace().xyz_to_rgb(xyz)
}

/// The spectrum's values at [`WAVELENGTHS`], without allocating or
/// checking: non-finite input gives non-finite values (the per-texel path;
/// [`rgb_to_sd`] checks).
pub fn values(rgb: [f64; 3]) -> [f64; 10] {
    let [r, g, b] = rgb;
    // (amount of white, secondary, its amount, primary, its amount), as colour.
    let (w, s, ds, p, dp) = if r <= g && r <= b {
        if g <= b {
            (r, &CYAN, g - r, &BLUE, b - g)
        } else {
            (r, &CYAN, b - r, &GREEN, g - b)
        }
    } else if g <= r && g <= b {
        if r <= b {
            (g, &MAGENTA, r - g, &BLUE, b - r)
        } else {
            (g, &MAGENTA, b - g, &RED, r - b)
        }
    } else if r <= g {
        (b, &YELLOW, r - b, &GREEN, g - r)
    } else {
        (b, &YELLOW, g - b, &RED, r - g)
    };
    let mut out = [0.0; 10];
    for i in 0..10 {
        // colour: sd = 0 · white; sd += white · w; sd += s · ds; sd += p · dp.
        let mut v = 0.0 + WHITE[i] * w;
        v += s[i] * ds;
        v += p[i] * dp;
        out[i] = v;
    }
    out
}

/// The reflectance of linear `rgb` (in [`colourspace`]) on [`WAVELENGTHS`],
/// preferring linear interpolation: colour's `RGB_to_sd_Smits1999(rgb)`.
///
/// Errors: a non-finite component ([`Error::OutOfDomain`]), values
/// overflowing ([`Error::NonFiniteValue`]).
pub fn rgb_to_sd(rgb: [f64; 3]) -> Result<SampledSpectrum> {
    if let Some(&value) = rgb.iter().find(|c| !c.is_finite()) {
        return Err(Error::OutOfDomain {
            what: "RGB component",
            expected: "a finite number",
            value,
        });
    }
    Ok(
        SampledSpectrum::new(WAVELENGTHS.to_vec(), values(rgb).to_vec())?
            .with_interpolation(Interpolation::Linear),
    )
}

/// [`rgb_to_sd`] aligned to `shape` (linear inside 380–720 nm, constant
/// outside): colour's `RGB_to_sd_Smits1999(rgb).align(shape)`.
pub fn rgb_to_sd_aligned(rgb: [f64; 3], shape: SpectralShape) -> Result<SampledSpectrum> {
    rgb_to_sd(rgb)?.align(shape)
}

/// [`rgb_to_sd`] with the spectrum's value range: see
/// [`Upsampled::is_reflectance`].
pub fn upsample(rgb: [f64; 3]) -> Result<Upsampled> {
    Ok(Upsampled::new(rgb_to_sd(rgb)?))
}

/// [`rgb_to_sd_aligned`] with the aligned spectrum's value range (linear
/// interpolation cannot overshoot: the same range as [`upsample`]'s, or
/// narrower if `shape` leaves bins out).
pub fn upsample_aligned(rgb: [f64; 3], shape: SpectralShape) -> Result<Upsampled> {
    Ok(Upsampled::new(rgb_to_sd_aligned(rgb, shape)?))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn greys_are_the_white_spectrum() {
        let v = values([0.5; 3]);
        for i in 0..10 {
            assert_eq!(v[i], 0.5 * WHITE[i]);
        }
    }

    #[test]
    fn homogeneous() {
        let a = values([0.2, 0.7, 0.4]);
        let b = values([0.4, 1.4, 0.8]);
        for i in 0..10 {
            assert!((2.0 * a[i] - b[i]).abs() < 1e-15);
        }
    }

    #[test]
    fn bad_input_is_an_error() {
        assert!(matches!(
            rgb_to_sd([0.0, f64::INFINITY, 0.0]),
            Err(Error::OutOfDomain { .. })
        ));
        assert!(matches!(
            rgb_to_sd([-f64::MAX, f64::MAX, f64::MAX]),
            Err(Error::NonFiniteValue { .. })
        ));
    }

    #[test]
    fn red_exceeds_one() {
        let u = upsample([1.0, 0.0, 0.0]).unwrap();
        assert_eq!(u.max, 1.0149);
        assert!(!u.is_reflectance());
    }
}

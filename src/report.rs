//! Everything prism reports for a colour: from a spectrum (or its CIE XYZ)
//! to XYZ, xyY, CIELAB, CIELUV, LCh, encoded RGB and whether it is in gamut,
//! HSV, HSL, CMY, CMYK, the correlated colour temperature (Ohno 2013) and
//! the dominant wavelength with its excitation purity — the values of
//! `prism color`, one [`Colour`] per spectrum.
//!
//! A [`Setup`] fixes the observer, the tristimulus method, emission or
//! reflectance (under an illuminant), the output colourspace and the
//! chromatic adaptation to its white; a [`White`] holds what follows from
//! the reference white alone, so a batch shares one; [`Needs`] says which
//! of the costlier values to compute.

use glam::DMat3;

use crate::adaptation::{ChromaticAdaptationTransform, matrix_von_kries};
use crate::colorimetry::dominant::dominant_wavelength;
use crate::colorimetry::{
    Observer, Tristimulus, TristimulusMethod, Xyz, emissive_xyz_absolute, emissive_xyz_relative,
};
use crate::error::Result;
use crate::math;
use crate::models::rgb::cmyk::{rgb_to_cmy, rgb_to_cmyk};
use crate::models::rgb::cylindrical::{rgb_to_hsl, rgb_to_hsv};
use crate::models::rgb::{RgbColourspace, clip, in_gamut};
use crate::models::{cie_lab, cie_luv, cie_xyy};
use crate::spectra::SampledSpectrum;
use crate::temperature::{CctDuv, ohno2013};

/// Tolerance of `in_gamut` on the encoded values: half an 8-bit code value,
/// so that e.g. the D65 spectrum (xy 0.31271, 0.32902) counts as sRGB's white.
const GAMUT_TOLERANCE: f64 = 0.5 / 255.0;

/// Everything `prism color` reports for one spectrum.  Values that
/// [`Needs`] left out are zero.
#[derive(Clone, Debug, PartialEq)]
pub struct Colour {
    pub name: String,
    /// CIE XYZ as reported: Y = 100 for the white (reflectance) or the
    /// light itself (emission), or absolute (cd/m², `Setup::absolute`).
    pub xyz: [f64; 3],
    /// CIE xyY of `xyz`.
    pub xyy: [f64; 3],
    /// CIELAB against the reference white.
    pub lab: [f64; 3],
    /// CIELUV against the reference white.
    pub luv: [f64; 3],
    /// LCh(ab) of `lab`, h in degrees.
    pub lch: [f64; 3],
    /// The colourspace's encoded RGB, unclamped.
    pub rgb: [f64; 3],
    /// `rgb` within [0, 1] (to half an 8-bit code value).
    pub in_gamut: bool,
    /// HSV, HSL, CMY and CMYK of `rgb` clipped to [0, 1].
    pub hsv: [f64; 3],
    pub hsl: [f64; 3],
    pub cmy: [f64; 3],
    pub cmyk: [f64; 4],
    /// Ohno 2013 CCT and Duv; `None` for black or where undefined.
    pub cct: Option<CctDuv>,
    /// `None` for black or where undefined.
    pub dominant: Option<Dominant>,
}

/// The dominant wavelength against the reference white.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dominant {
    /// nm; negative: the complementary wavelength (a purple).
    pub wavelength: f64,
    /// CIE 1931 xy of the spectrum locus point.
    pub xy: [f64; 2],
    /// Excitation purity `p_e = |xy − xy_n| / |xy_d − xy_n|`.
    pub purity: f64,
    /// xy of the reference white.
    pub white: [f64; 2],
}

/// How spectra become colours.
#[derive(Debug)]
pub struct Setup {
    pub observer: Observer,
    pub method: TristimulusMethod,
    /// Reflectance: the Tristimulus under the illuminant; `None`: emission.
    pub reflectance: Option<Tristimulus>,
    /// Emission in absolute units (k = 683 lm/W) for XYZ and xyY; the other
    /// values use Y = 100.
    pub absolute: bool,
    /// Reflectance: from the illuminant's white to the colourspace's.
    pub adaptation: Option<ChromaticAdaptationTransform>,
    /// The output RGB colourspace (and, for emission, the reference white).
    pub colourspace: &'static RgbColourspace,
}

/// Which derived values to compute (the others stay zero: never output).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Needs {
    /// CIELAB and LCh.
    pub lab: bool,
    /// CIELUV.
    pub luv: bool,
    /// HSV, HSL, CMY and CMYK.
    pub rgb_models: bool,
    /// CCT and Duv.
    pub cct: bool,
    /// Dominant wavelength and excitation purity.
    pub dominant: bool,
}

impl Needs {
    /// Every value.
    pub const ALL: Needs = Needs {
        lab: true,
        luv: true,
        rgb_models: true,
        cct: true,
        dominant: true,
    };
}

fn unit(xyz: Xyz) -> [f64; 3] {
    xyz.to_unit_scale()
}

/// The colour of the spectrum `sd`, named `name`: emission, or reflectance
/// under `s.reflectance`'s illuminant (whose perfect reflector, on `sd`'s
/// wavelengths, is the reference white).
pub fn compute(s: &Setup, name: &str, sd: &SampledSpectrum, needs: Needs) -> Result<Colour> {
    let cs = s.colourspace;
    // `report`: XYZ as output; `rel`: the Y = 100 scale the models use;
    // `white`: the reference white on that scale.
    let (report, rel, white) = match &s.reflectance {
        Some(t) => {
            let xyz = t.xyz(sd)?;
            let white = t.xyz(&perfect_reflector(sd)?)?;
            (xyz, xyz, unit(white))
        }
        None => {
            let rel = emissive_xyz_relative(sd, s.observer, s.method)?;
            let report = if s.absolute {
                emissive_xyz_absolute(sd, s.observer, s.method)?
            } else {
                rel
            };
            (report, rel, cs.white_xyz())
        }
    };
    Ok(derive(
        s,
        name.to_owned(),
        report.to_array(),
        rel.to_array(),
        &White::new(s, white),
        needs,
    ))
}

/// The perfect reflector (1 everywhere) on `sd`'s wavelengths, interpolated
/// and extrapolated as `sd` is.
pub fn perfect_reflector(sd: &SampledSpectrum) -> Result<SampledSpectrum> {
    Ok(
        SampledSpectrum::new(sd.wavelengths().to_vec(), vec![1.0; sd.len()])?
            .with_interpolation(sd.interpolation())
            .with_extrapolation(sd.extrapolation()),
    )
}

/// The reference white and what follows from it alone, built once per white
/// rather than once per colour (a batch on one grid shares one).
#[derive(Clone, Debug)]
pub struct White {
    /// XYZ, Y = 1.
    xyz: [f64; 3],
    xy: [f64; 2],
    /// The chromatic adaptation from `xy` to the colourspace's whitepoint,
    /// when reflectance is adapted.  Applied in two steps (adapt, then the
    /// colourspace's XYZ→RGB) exactly as `xyz_to_rgb_adapted` does, so the
    /// output is the same to the bit; the single product matrix would differ
    /// by rounding.
    cat: Option<DMat3>,
}

impl White {
    /// The white `xyz` (Y = 1) under `s`: the adaptation from it to the
    /// colourspace's whitepoint applies to reflectance only.
    pub fn new(s: &Setup, xyz: [f64; 3]) -> Self {
        let xy = cie_xyy::xyz_to_xy(xyz);
        let cat = match (&s.reflectance, s.adaptation) {
            (Some(_), Some(cat)) => Some(matrix_von_kries(
                cie_xyy::xy_to_xyz(xy),
                cie_xyy::xy_to_xyz(s.colourspace.whitepoint()),
                cat,
            )),
            _ => None,
        };
        White { xyz, xy, cat }
    }
}

/// Every colour value from XYZ: `report` as output, `rel` on the Y = 100
/// scale the models use, `white` the reference white (Y = 1).
pub fn derive(
    s: &Setup,
    name: String,
    report: [f64; 3],
    rel: [f64; 3],
    white: &White,
    needs: Needs,
) -> Colour {
    let cs = s.colourspace;
    let (white_xy, cat, white) = (white.xy, white.cat, white.xyz);
    let xyz1 = rel.map(|v| v / 100.0);
    let lab = if needs.lab {
        cie_lab::xyz_to_lab(xyz1, white)
    } else {
        [0.0; 3]
    };
    let luv = if needs.luv {
        cie_luv::xyz_to_luv(xyz1, white)
    } else {
        [0.0; 3]
    };
    let linear = match &cat {
        Some(m) => cs.xyz_to_rgb(math::mul(m, xyz1)),
        None => cs.xyz_to_rgb(xyz1),
    };
    let rgb = cs.transfer().encode3(linear);
    // hex, HSV, HSL, CMY and CMYK describe the displayable colour: clipped.
    let clipped = clip(rgb);
    let black = rel.iter().all(|&c| c == 0.0);
    let xy = cie_xyy::xyz_to_xy(xyz1);
    let cct = if black || !needs.cct {
        None
    } else {
        ohno2013::xy_to_cct_duv(xy).ok()
    };
    let dominant = if black || !needs.dominant {
        None
    } else {
        dominant_wavelength(xy, white_xy, s.observer)
            .ok()
            .filter(|d| d.wavelength.is_finite())
            .map(|d| Dominant {
                wavelength: d.wavelength,
                xy: d.xy_wl,
                // p_e = |xy − xy_n| / |xy_d − xy_n|, from the one locus search.
                purity: {
                    let far = (d.xy_wl[0] - white_xy[0]).hypot(d.xy_wl[1] - white_xy[1]);
                    let near = (xy[0] - white_xy[0]).hypot(xy[1] - white_xy[1]);
                    if far == 0.0 { 0.0 } else { near / far }
                },
                white: white_xy,
            })
    };
    Colour {
        name,
        xyz: report,
        xyy: cie_xyy::xyz_to_xyy(report),
        lab,
        luv,
        lch: if needs.lab {
            cie_lab::lab_to_lch(lab)
        } else {
            [0.0; 3]
        },
        rgb,
        in_gamut: in_gamut(rgb, GAMUT_TOLERANCE),
        hsv: if needs.rgb_models {
            rgb_to_hsv(clipped)
        } else {
            [0.0; 3]
        },
        hsl: if needs.rgb_models {
            rgb_to_hsl(clipped)
        } else {
            [0.0; 3]
        },
        cmy: if needs.rgb_models {
            rgb_to_cmy(clipped)
        } else {
            [0.0; 3]
        },
        cmyk: if needs.rgb_models {
            rgb_to_cmyk(clipped)
        } else {
            [0.0; 4]
        },
        cct,
        dominant,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::data;
    use crate::models::rgb;

    fn setup(reflectance: bool) -> Setup {
        let method = TristimulusMethod::AstmE308;
        Setup {
            observer: Observer::Cie1931,
            method,
            reflectance: reflectance.then(|| {
                Tristimulus::new(
                    Observer::Cie1931,
                    Some(data::illuminant("D65").unwrap()),
                    method,
                )
                .unwrap()
            }),
            absolute: false,
            adaptation: Some(ChromaticAdaptationTransform::Cat02),
            colourspace: rgb::colourspace("srgb").unwrap(),
        }
    }

    #[test]
    fn d65_light_is_srgb_white() {
        let c = compute(
            &setup(false),
            "D65",
            data::illuminant("D65").unwrap(),
            Needs::ALL,
        )
        .unwrap();
        assert_eq!(c.name, "D65");
        assert!((c.xyz[1] - 100.0).abs() < 1e-9, "{:?}", c.xyz);
        assert!(
            (c.lab[0] - 100.0).abs() < 1e-6 && c.lab[1].abs() < 0.01,
            "{:?}",
            c.lab
        );
        assert!(c.in_gamut);
        assert_eq!(rgb::hex::rgb_to_hex(c.rgb), "#ffffff");
        let cct = c.cct.unwrap().cct;
        assert!((cct - 6504.0).abs() < 5.0, "{cct}");
    }

    #[test]
    fn perfect_reflector_is_the_white() {
        let s = setup(true);
        let sd = data::colorchecker()[0].spectrum.clone();
        let white = perfect_reflector(&sd).unwrap();
        assert!(white.values().iter().all(|&v| v == 1.0));
        let c = compute(&s, "white", &white, Needs::ALL).unwrap();
        assert!((c.xyz[1] - 100.0).abs() < 1e-9, "{:?}", c.xyz);
        assert!(
            (c.lab[0] - 100.0).abs() < 1e-9 && c.lab[1].abs() < 1e-9,
            "{:?}",
            c.lab
        );
        assert!(c.dominant.is_none() || c.dominant.unwrap().purity < 1e-6);
    }

    #[test]
    fn unneeded_values_stay_zero_and_black_has_no_cct() {
        let s = setup(false);
        let white = White::new(&s, s.colourspace.white_xyz());
        let c = derive(
            &s,
            "grey".into(),
            [20.0; 3],
            [20.0; 3],
            &white,
            Needs::default(),
        );
        assert_eq!(
            (c.lab, c.luv, c.hsv, c.cmyk),
            ([0.0; 3], [0.0; 3], [0.0; 3], [0.0; 4])
        );
        assert!(c.cct.is_none() && c.dominant.is_none());
        let black = derive(&s, "black".into(), [0.0; 3], [0.0; 3], &white, Needs::ALL);
        assert!(black.cct.is_none() && black.dominant.is_none());
        assert_eq!(black.rgb, [0.0; 3]);
    }
}

//! RGB colourspaces: primaries, whitepoint, transfer function, and the
//! RGB ↔ XYZ matrices.
//!
//! The normalised primary matrix (SMPTE RP 177-1993) is derived from the
//! primaries' chromaticities P (as XYZ with Y = 1 columns) and the white W:
//!
//! ```text
//! NPM = P · diag(P⁻¹ · W)
//! ```
//!
//! Four standards publish rounded matrices that their users (and
//! colour-science) apply instead: IEC 61966-2-1 (sRGB), Adobe RGB (1998),
//! ROMM RGB (ProPhoto) and SMPTE ST 2065-1 (ACES2065-1).  prism's built-ins
//! carry those, as colour-science does; [`RgbColourspace::derived`] gives the
//! same space with the matrices derived from its primaries.

use std::sync::OnceLock;

use glam::DMat3;

use super::transfer_functions::TransferFunction;
use crate::adaptation::{ChromaticAdaptationTransform, matrix_von_kries};
use crate::error::{Error, Result};
use crate::math::{mat3, mul};
use crate::models::cie_xyy::xy_to_xyz;

/// An RGB colourspace.
#[derive(Debug, Clone, PartialEq)]
pub struct RgbColourspace {
    name: String,
    primaries: [[f64; 2]; 3],
    whitepoint: [f64; 2],
    whitepoint_name: String,
    transfer: TransferFunction,
    rgb_to_xyz: DMat3,
    xyz_to_rgb: DMat3,
}

/// The normalised primary matrix of `primaries` (xy of R, G, B) and `whitepoint` (xy).
///
/// Errors: a non-finite chromaticity, a whitepoint with y ≤ 0 (its XYZ is
/// undefined), or collinear primaries ([`Error::OutOfDomain`]).
pub fn normalised_primary_matrix(primaries: [[f64; 2]; 3], whitepoint: [f64; 2]) -> Result<DMat3> {
    if let Some(v) = primaries
        .iter()
        .flatten()
        .chain(&whitepoint)
        .find(|v| !v.is_finite())
    {
        return Err(Error::OutOfDomain {
            what: "primary / whitepoint chromaticity",
            expected: "finite",
            value: *v,
        });
    }
    if whitepoint[1] <= 0.0 {
        return Err(Error::OutOfDomain {
            what: "whitepoint y",
            expected: "> 0",
            value: whitepoint[1],
        });
    }
    let cols = primaries.map(|[x, y]| [x, y, 1.0 - x - y]);
    let p = DMat3::from_cols_array_2d(&cols);
    let det = p.determinant();
    if det.is_nan() || det.abs() <= 1e-12 {
        return Err(Error::OutOfDomain {
            what: "primaries' determinant",
            expected: "non-zero: three distinct, non-collinear chromaticities",
            value: det,
        });
    }
    let coefficients = p.inverse() * glam::DVec3::from_array(xy_to_xyz(whitepoint));
    Ok(p * DMat3::from_diagonal(coefficients))
}

impl RgbColourspace {
    /// A colourspace from its primaries and whitepoint (CIE 1931 xy), with
    /// matrices derived from them.
    pub fn new(
        name: &str,
        primaries: [[f64; 2]; 3],
        whitepoint: [f64; 2],
        whitepoint_name: &str,
        transfer: TransferFunction,
    ) -> Result<Self> {
        let rgb_to_xyz = normalised_primary_matrix(primaries, whitepoint)?;
        Ok(RgbColourspace {
            name: name.to_owned(),
            primaries,
            whitepoint,
            whitepoint_name: whitepoint_name.to_owned(),
            transfer,
            rgb_to_xyz,
            xyz_to_rgb: rgb_to_xyz.inverse(),
        })
    }

    /// The same colourspace using a standard's published (rounded) matrices.
    pub fn with_published_matrices(
        mut self,
        rgb_to_xyz: [[f64; 3]; 3],
        xyz_to_rgb: [[f64; 3]; 3],
    ) -> Self {
        self.rgb_to_xyz = mat3(rgb_to_xyz);
        self.xyz_to_rgb = mat3(xyz_to_rgb);
        self
    }

    /// The same colourspace with matrices derived from its primaries.
    pub fn derived(&self) -> Self {
        let m = normalised_primary_matrix(self.primaries, self.whitepoint)
            .expect("a built colourspace has valid primaries");
        RgbColourspace {
            rgb_to_xyz: m,
            xyz_to_rgb: m.inverse(),
            ..self.clone()
        }
    }

    /// Name, e.g. `"sRGB"`.
    pub fn name(&self) -> &str {
        &self.name
    }
    /// Primaries' xy, R, G, B.
    pub fn primaries(&self) -> [[f64; 2]; 3] {
        self.primaries
    }
    /// Whitepoint xy.
    pub fn whitepoint(&self) -> [f64; 2] {
        self.whitepoint
    }
    /// Whitepoint's name (`"D65"`, `"D50"`, `"ACES"`).
    pub fn whitepoint_name(&self) -> &str {
        &self.whitepoint_name
    }
    /// Transfer function.
    pub fn transfer(&self) -> TransferFunction {
        self.transfer
    }
    /// The XYZ (Y = 1) of this space's white, RGB = (1, 1, 1), through its own
    /// matrix: the reference white to use for CIELAB/CIELUV of its colours
    /// (with rounded published matrices it differs slightly from the
    /// whitepoint's xy).
    pub fn white_xyz(&self) -> [f64; 3] {
        self.rgb_to_xyz([1.0, 1.0, 1.0])
    }

    /// Linear RGB → XYZ matrix.
    pub fn matrix_rgb_to_xyz(&self) -> DMat3 {
        self.rgb_to_xyz
    }
    /// XYZ → linear RGB matrix.
    pub fn matrix_xyz_to_rgb(&self) -> DMat3 {
        self.xyz_to_rgb
    }

    /// XYZ on the Y = 1 scale (divide [`crate::colorimetry::Tristimulus`]'s
    /// Y = 100 results by 100, e.g. with `Xyz::to_unit_scale`), relative to
    /// this space's whitepoint → linear RGB, unclamped: out-of-gamut colours
    /// give components outside [0, 1].
    #[inline]
    pub fn xyz_to_rgb(&self, xyz: [f64; 3]) -> [f64; 3] {
        mul(&self.xyz_to_rgb, xyz)
    }

    /// Linear RGB → XYZ.
    #[inline]
    pub fn rgb_to_xyz(&self, rgb: [f64; 3]) -> [f64; 3] {
        mul(&self.rgb_to_xyz, rgb)
    }

    /// XYZ → encoded (non-linear) RGB, unclamped.
    #[inline]
    pub fn xyz_to_encoded(&self, xyz: [f64; 3]) -> [f64; 3] {
        self.transfer.encode3(self.xyz_to_rgb(xyz))
    }

    /// Encoded RGB → XYZ.
    #[inline]
    pub fn encoded_to_xyz(&self, rgb: [f64; 3]) -> [f64; 3] {
        self.rgb_to_xyz(self.transfer.decode3(rgb))
    }

    /// XYZ seen under white `white_xy` → linear RGB, first adapting to this
    /// space's whitepoint with `transform` (colour-science's `XYZ_to_RGB` with
    /// a chromatic adaptation transform).  For many colours, build the matrix
    /// once with [`matrix_xyz_to_rgb_adapted`](Self::matrix_xyz_to_rgb_adapted).
    pub fn xyz_to_rgb_adapted(
        &self,
        xyz: [f64; 3],
        white_xy: [f64; 2],
        transform: ChromaticAdaptationTransform,
    ) -> [f64; 3] {
        let m = matrix_von_kries(xy_to_xyz(white_xy), xy_to_xyz(self.whitepoint), transform);
        self.xyz_to_rgb(mul(&m, xyz))
    }

    /// The single matrix of [`xyz_to_rgb_adapted`](Self::xyz_to_rgb_adapted),
    /// `M_XYZ→RGB · M_CAT`, to apply per pixel with one multiplication (its
    /// results differ from the two-step path by rounding only).
    pub fn matrix_xyz_to_rgb_adapted(
        &self,
        white_xy: [f64; 2],
        transform: ChromaticAdaptationTransform,
    ) -> DMat3 {
        self.xyz_to_rgb
            * matrix_von_kries(xy_to_xyz(white_xy), xy_to_xyz(self.whitepoint), transform)
    }

    /// Linear RGB → XYZ under white `white_xy`, adapting from this space's whitepoint.
    pub fn rgb_to_xyz_adapted(
        &self,
        rgb: [f64; 3],
        white_xy: [f64; 2],
        transform: ChromaticAdaptationTransform,
    ) -> [f64; 3] {
        let m = matrix_von_kries(xy_to_xyz(self.whitepoint), xy_to_xyz(white_xy), transform);
        mul(&m, self.rgb_to_xyz(rgb))
    }
}

/// Whether every component of `rgb` lies in [−tolerance, 1 + tolerance].
pub fn in_gamut(rgb: [f64; 3], tolerance: f64) -> bool {
    rgb.iter().all(|&c| c >= -tolerance && c <= 1.0 + tolerance)
}

/// `rgb` with each component clipped to [0, 1] (NaN becomes 0).  An explicit
/// step: no conversion in prism clamps silently.
pub fn clip(rgb: [f64; 3]) -> [f64; 3] {
    rgb.map(|c| if c.is_nan() { 0.0 } else { c.clamp(0.0, 1.0) })
}

const D65: [f64; 2] = crate::models::cie_xyy::D65_XY;
const D50: [f64; 2] = [0.3457, 0.3585];
const ACES_WHITE: [f64; 2] = [0.32168, 0.33767];

/// The built-in colourspaces: sRGB, Display P3, Adobe RGB (1998), ITU-R BT.709,
/// ITU-R BT.2020, ProPhoto RGB, ACEScg, ACES2065-1.
pub fn colourspaces() -> &'static [RgbColourspace] {
    static CELL: OnceLock<Vec<RgbColourspace>> = OnceLock::new();
    CELL.get_or_init(|| {
        let space = |name, p, w, wn, t| RgbColourspace::new(name, p, w, wn, t).expect("valid");
        let srgb_primaries = [[0.64, 0.33], [0.3, 0.6], [0.15, 0.06]];
        vec![
            // IEC 61966-2-1:1999, with its rounded matrices (§5.2, §5.3).
            space("sRGB", srgb_primaries, D65, "D65", TransferFunction::Srgb)
                .with_published_matrices(
                    [
                        [0.4124, 0.3576, 0.1805],
                        [0.2126, 0.7152, 0.0722],
                        [0.0193, 0.1192, 0.9505],
                    ],
                    [
                        [3.2406, -1.5372, -0.4986],
                        [-0.9689, 1.8758, 0.0415],
                        [0.0557, -0.204, 1.057],
                    ],
                ),
            // SMPTE EG 432-1 / Apple Display P3: DCI-P3 primaries, D65, sRGB curve.
            space(
                "Display P3",
                [[0.68, 0.32], [0.265, 0.69], [0.15, 0.06]],
                D65,
                "D65",
                TransferFunction::Srgb,
            ),
            // Adobe RGB (1998) Color Image Encoding v2005-05, with its matrices.
            space(
                "Adobe RGB (1998)",
                [[0.64, 0.33], [0.21, 0.71], [0.15, 0.06]],
                D65,
                "D65",
                TransferFunction::Gamma(563.0 / 256.0),
            )
            .with_published_matrices(
                [
                    [0.57667, 0.18556, 0.18823],
                    [0.29734, 0.62736, 0.07529],
                    [0.02703, 0.07069, 0.99134],
                ],
                [
                    [2.04159, -0.56501, -0.34473],
                    [-0.96924, 1.87597, 0.04156],
                    [0.01344, -0.11836, 1.01517],
                ],
            ),
            // ITU-R BT.709-6.
            space(
                "ITU-R BT.709",
                srgb_primaries,
                D65,
                "D65",
                TransferFunction::Bt709,
            ),
            // ITU-R BT.2020-2.
            space(
                "ITU-R BT.2020",
                [[0.708, 0.292], [0.17, 0.797], [0.131, 0.046]],
                D65,
                "D65",
                TransferFunction::Bt2020,
            ),
            // ROMM RGB, ANSI/I3A IT10.7666:2003, with its matrices.
            space(
                "ProPhoto RGB",
                [[0.7347, 0.2653], [0.1596, 0.8404], [0.0366, 0.0001]],
                D50,
                "D50",
                TransferFunction::ProPhoto,
            )
            .with_published_matrices(
                [
                    [0.7977, 0.1352, 0.0313],
                    [0.288, 0.7119, 0.0001],
                    [0.0, 0.0, 0.8249],
                ],
                [
                    [1.346, -0.2556, -0.0511],
                    [-0.5446, 1.5082, 0.0205],
                    [0.0, 0.0, 1.2123],
                ],
            ),
            // Academy S-2014-004 (ACEScg, AP1 primaries).
            space(
                "ACEScg",
                [[0.713, 0.293], [0.165, 0.83], [0.128, 0.044]],
                ACES_WHITE,
                "ACES",
                TransferFunction::Linear,
            ),
            // SMPTE ST 2065-1:2012 (AP0 primaries), with its matrices.
            space(
                "ACES2065-1",
                [[0.7347, 0.2653], [0.0, 1.0], [0.0001, -0.077]],
                ACES_WHITE,
                "ACES",
                TransferFunction::Linear,
            )
            .with_published_matrices(
                [
                    [0.9525523959, 0.0, 9.36786e-05],
                    [0.3439664498, 0.7281660966, -0.0721325464],
                    [0.0, 0.0, 1.0088251844],
                ],
                [
                    [1.0498110175, 0.0, -9.74845e-05],
                    [-0.4959030231, 1.3733130458, 0.0982400361],
                    [0.0, 0.0, 0.9912520182],
                ],
            ),
        ]
    })
}

/// A built-in colourspace by name or slug, case-insensitively: `"sRGB"`,
/// `"display-p3"`, `"adobe-rgb"`, `"bt709"`, `"bt2020"`, `"prophoto"`,
/// `"acescg"`, `"aces2065-1"`.
pub fn colourspace(name: &str) -> Result<&'static RgbColourspace> {
    let key = crate::math::name_key;
    let k = key(name);
    let alias = match k.as_str() {
        "p3" | "displayp3" => "displayp3",
        "adobergb" | "adobergb1998" => "adobergb1998",
        "bt709" | "rec709" | "iturbt709" => "iturbt709",
        "bt2020" | "rec2020" | "iturbt2020" => "iturbt2020",
        "prophoto" | "prophotorgb" | "rommrgb" => "prophotorgb",
        "aces" | "ap0" | "aces20651" => "aces20651",
        "ap1" | "acescg" => "acescg",
        other => other,
    };
    colourspaces()
        .iter()
        .find(|c| key(c.name()) == alias)
        .ok_or_else(|| Error::UnknownName {
            kind: "colourspace",
            name: name.to_owned(),
            known: "srgb, display-p3, adobe-rgb, bt709, bt2020, prophoto, acescg, aces2065-1"
                .into(),
        })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Regression: a non-finite or y = 0 whitepoint gave Ok(NaN matrix).
    #[test]
    fn npm_refuses_a_non_finite_or_zero_y_whitepoint() {
        let p = [[0.64, 0.33], [0.3, 0.6], [0.15, 0.06]];
        for white in [[0.3127, f64::NAN], [f64::INFINITY, 0.329], [0.3127, 0.0]] {
            let e = normalised_primary_matrix(p, white).unwrap_err();
            assert!(e.to_string().contains("whitepoint"), "{e}");
        }
        assert!(normalised_primary_matrix(p, [0.3127, 0.329]).is_ok());
    }
}

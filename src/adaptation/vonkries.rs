//! Chromatic adaptation in the von Kries framework (Fairchild 2013, §9):
//!
//! ```text
//! M_CAT = M⁻¹ · diag(M·XYZ_wr / M·XYZ_w) · M
//! XYZ_a = M_CAT · XYZ
//! ```
//!
//! where M maps XYZ to a cone-like (sharpened) RGB, XYZ_w is the white of the
//! source and XYZ_wr that of the destination viewing condition.  Complete
//! adaptation (D = 1) is assumed, as in colour-science's
//! `chromatic_adaptation_VonKries`.

use glam::DMat3;

use crate::error::{Error, Result};
use crate::math::{mat3, mul};

/// The cone-response matrix M of a von Kries-type transform.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ChromaticAdaptationTransform {
    /// Identity: scaling X, Y, Z directly ("wrong von Kries").
    XyzScaling,
    /// von Kries (Hunt–Pointer–Estévez cone fundamentals, normalised to D65).
    VonKries,
    /// Bradford (Lam 1985; Luo & Rhodes).
    Bradford,
    /// Sharp (Süsstrunk, Holm & Finlayson 2000).
    Sharp,
    /// CMCCAT2000 (Li, Luo, Rigg & Hunt 2002) matrix, used with complete adaptation.
    Cmccat2000,
    /// CAT02 (CIE 159:2004, CIECAM02).
    Cat02,
    /// CAT16 (Li et al. 2017, CAM16).
    Cat16,
}

impl ChromaticAdaptationTransform {
    /// Every transform.
    pub const ALL: [ChromaticAdaptationTransform; 7] = [
        ChromaticAdaptationTransform::XyzScaling,
        ChromaticAdaptationTransform::VonKries,
        ChromaticAdaptationTransform::Bradford,
        ChromaticAdaptationTransform::Sharp,
        ChromaticAdaptationTransform::Cmccat2000,
        ChromaticAdaptationTransform::Cat02,
        ChromaticAdaptationTransform::Cat16,
    ];

    /// Its name as colour-science spells it (`"Bradford"`, `"CAT02"`, …).
    pub fn name(self) -> &'static str {
        match self {
            ChromaticAdaptationTransform::XyzScaling => "XYZ Scaling",
            ChromaticAdaptationTransform::VonKries => "Von Kries",
            ChromaticAdaptationTransform::Bradford => "Bradford",
            ChromaticAdaptationTransform::Sharp => "Sharp",
            ChromaticAdaptationTransform::Cmccat2000 => "CMCCAT2000",
            ChromaticAdaptationTransform::Cat02 => "CAT02",
            ChromaticAdaptationTransform::Cat16 => "CAT16",
        }
    }

    /// Parse a name, case- and punctuation-insensitively (`"cat02"`, `"von-kries"`).
    pub fn from_name(name: &str) -> Result<Self> {
        let key = crate::math::name_key;
        let k = key(name);
        Self::ALL
            .into_iter()
            .find(|t| key(t.name()) == k)
            .ok_or_else(|| Error::UnknownName {
                kind: "chromatic adaptation transform",
                name: name.to_owned(),
                known: Self::ALL.map(|t| t.name()).join(", "),
            })
    }

    /// The matrix M (rows as published; values as in colour-science's datasets).
    pub fn matrix(self) -> DMat3 {
        mat3(match self {
            ChromaticAdaptationTransform::XyzScaling => {
                [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]
            }
            ChromaticAdaptationTransform::VonKries => [
                [0.40024, 0.7076, -0.08081],
                [-0.2263, 1.16532, 0.0457],
                [0.0, 0.0, 0.91822],
            ],
            ChromaticAdaptationTransform::Bradford => [
                [0.8951, 0.2664, -0.1614],
                [-0.7502, 1.7135, 0.0367],
                [0.0389, -0.0685, 1.0296],
            ],
            ChromaticAdaptationTransform::Sharp => [
                [1.2694, -0.0988, -0.1706],
                [-0.8364, 1.8006, 0.0357],
                [0.0297, -0.0315, 1.0018],
            ],
            ChromaticAdaptationTransform::Cmccat2000 => [
                [0.7982, 0.3389, -0.1371],
                [-0.5918, 1.5512, 0.0406],
                [0.0008, 0.0239, 0.9753],
            ],
            ChromaticAdaptationTransform::Cat02 => [
                [0.7328, 0.4296, -0.1624],
                [-0.7036, 1.6975, 0.0061],
                [0.003, 0.0136, 0.9834],
            ],
            ChromaticAdaptationTransform::Cat16 => [
                [0.401288, 0.650173, -0.051461],
                [-0.250268, 1.204414, 0.045854],
                [-0.002079, 0.048952, 0.953127],
            ],
        })
    }
}

/// The adaptation matrix from white `xyz_w` to white `xyz_wr` (XYZ, any
/// common scale).  A zero cone response of the source white gives a zero
/// gain (colour-science's `sdiv`), never NaN.
pub fn matrix_von_kries(
    xyz_w: [f64; 3],
    xyz_wr: [f64; 3],
    transform: ChromaticAdaptationTransform,
) -> DMat3 {
    let m = transform.matrix();
    let rgb_w = mul(&m, xyz_w);
    let rgb_wr = mul(&m, xyz_wr);
    let d = [0, 1, 2].map(|i| crate::math::sdiv(rgb_wr[i], rgb_w[i]));
    let diag = DMat3::from_diagonal(glam::DVec3::from_array(d));
    m.inverse() * diag * m
}

/// XYZ seen under white `xyz_w` → corresponding XYZ under white `xyz_wr`.
pub fn adapt(
    xyz: [f64; 3],
    xyz_w: [f64; 3],
    xyz_wr: [f64; 3],
    transform: ChromaticAdaptationTransform,
) -> [f64; 3] {
    mul(&matrix_von_kries(xyz_w, xyz_wr, transform), xyz)
}

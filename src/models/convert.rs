//! The conversion graph: every closed-form colour space prism knows, each
//! reached from any other through CIE XYZ (`colour.convert`'s idea, for the
//! closed-form models).
//!
//! A [`Converter`] fixes what the graph needs besides the values: the RGB
//! colourspace whose white is the reference white of Lab/Luv/LCh and whose
//! encoded values HSV, HSL, CMY, CMYK and hex describe, the chromatic
//! adaptation between RGB spaces of different whitepoints, and the scale of
//! XYZ and xyY's Y (1 or 100 for the white).

use super::rgb::cmyk::{cmy_to_rgb, cmyk_to_rgb, rgb_to_cmy, rgb_to_cmyk};
use super::rgb::cylindrical::{hsl_to_rgb, hsv_to_rgb, rgb_to_hsl, rgb_to_hsv};
use super::rgb::hex::{hex_to_rgb, rgb_to_hex};
use super::rgb::{self, RgbColourspace};
use super::{cie_lab, cie_luv, cie_xyy};
use crate::adaptation::ChromaticAdaptationTransform;
use crate::error::{Error, Result};

/// A node of the graph.
#[derive(Clone, Copy, Debug)]
pub enum Space {
    Xyz,
    Xyy,
    Lab,
    Luv,
    /// LCh(ab).
    Lch,
    Hsv,
    Hsl,
    Cmy,
    Cmyk,
    /// `#rrggbb` of the converter's colourspace, encoded.
    Hex,
    /// An RGB space; `encoded` or linear.
    Rgb {
        space: &'static RgbColourspace,
        encoded: bool,
        /// `rgb` / `linear-rgb`: the converter's colourspace, keyed "RGB".
        generic: bool,
    },
}

/// The names [`Space::parse`] knows, for its error message.
const SPACES: &str = "xyz, xyy, lab, luv, lch, hsv, hsl, cmy, cmyk, hex, rgb, linear-rgb, \
     an RGB space (srgb, display-p3, adobe-rgb, bt709, bt2020, prophoto, acescg, aces2065-1) \
     or linear-<RGB space>";

impl Space {
    /// A space by name (case-insensitive): `xyz`, `xyy`, `lab`, `luv`, `lch`
    /// (or `lchab`), `hsv`, `hsl`, `cmy`, `cmyk`, `hex`, `rgb` and
    /// `linear-rgb` (the colourspace `cs`), an RGB space's name (encoded) or
    /// `linear-<name>`.  Else [`Error::UnknownName`].
    pub fn parse(name: &str, cs: &'static RgbColourspace) -> Result<Space> {
        let n = name.trim().to_ascii_lowercase();
        Ok(match n.as_str() {
            "xyz" => Space::Xyz,
            "xyy" => Space::Xyy,
            "lab" => Space::Lab,
            "luv" => Space::Luv,
            "lch" | "lchab" => Space::Lch,
            "hsv" => Space::Hsv,
            "hsl" => Space::Hsl,
            "cmy" => Space::Cmy,
            "cmyk" => Space::Cmyk,
            "hex" => Space::Hex,
            "rgb" => Space::Rgb {
                space: cs,
                encoded: true,
                generic: true,
            },
            "linear-rgb" | "linearrgb" => Space::Rgb {
                space: cs,
                encoded: false,
                generic: true,
            },
            _ => {
                let (rest, encoded) = match n.strip_prefix("linear-").or(n.strip_prefix("linear")) {
                    Some(r) => (r, false),
                    None => (n.as_str(), true),
                };
                let space = rgb::colourspace(rest).map_err(|_| Error::UnknownName {
                    kind: "space",
                    name: name.to_owned(),
                    known: SPACES.to_owned(),
                })?;
                Space::Rgb {
                    space,
                    encoded,
                    generic: false,
                }
            }
        })
    }

    /// The space's key in output: `XYZ`, `xyY`, `Lab`, …, `RGB`,
    /// `linear RGB`, an RGB space's name or `linear <name>`.
    pub fn key(self) -> String {
        match self {
            Space::Xyz => "XYZ".into(),
            Space::Xyy => "xyY".into(),
            Space::Lab => "Lab".into(),
            Space::Luv => "Luv".into(),
            Space::Lch => "LCh".into(),
            Space::Hsv => "HSV".into(),
            Space::Hsl => "HSL".into(),
            Space::Cmy => "CMY".into(),
            Space::Cmyk => "CMYK".into(),
            Space::Hex => "hex".into(),
            Space::Rgb {
                generic: true,
                encoded: true,
                ..
            } => "RGB".into(),
            Space::Rgb {
                generic: true,
                encoded: false,
                ..
            } => "linear RGB".into(),
            Space::Rgb {
                space,
                encoded: true,
                ..
            } => space.name().into(),
            Space::Rgb {
                space,
                encoded: false,
                ..
            } => format!("linear {}", space.name()),
        }
    }

    /// The names of the space's components (`["hex"]` for hex).
    pub fn components(self) -> &'static [&'static str] {
        match self {
            Space::Xyz => &["X", "Y", "Z"],
            Space::Xyy => &["x", "y", "Y"],
            Space::Lab => &["L", "a", "b"],
            Space::Luv => &["L", "u", "v"],
            Space::Lch => &["L", "C", "h"],
            Space::Hsv => &["H", "S", "V"],
            Space::Hsl => &["H", "S", "L"],
            Space::Cmy => &["C", "M", "Y"],
            Space::Cmyk => &["C", "M", "Y", "K"],
            Space::Hex => &["hex"],
            Space::Rgb { .. } => &["R", "G", "B"],
        }
    }
}

/// A converted value: numbers, or a hex string.
#[derive(Clone, Debug, PartialEq)]
pub enum Value {
    Numbers(Vec<f64>),
    Hex(String),
}

/// What the graph needs besides the values: the reference colourspace, the
/// adaptation between whitepoints, the XYZ scale.
#[derive(Clone, Copy, Debug)]
pub struct Converter {
    /// The reference white (Lab/Luv/LCh) and the RGB of hex, HSV, HSL, CMY(K).
    pub colourspace: &'static RgbColourspace,
    /// From an RGB space's whitepoint to the colourspace's; `None`: none.
    pub adaptation: Option<ChromaticAdaptationTransform>,
    /// XYZ and xyY's Y of the white: 1 or 100.
    pub scale: f64,
}

impl Converter {
    fn rgb_to_xyz(&self, s: &RgbColourspace, linear: [f64; 3]) -> [f64; 3] {
        match self.adaptation {
            Some(cat) if s.whitepoint() != self.colourspace.whitepoint() => {
                s.rgb_to_xyz_adapted(linear, self.colourspace.whitepoint(), cat)
            }
            _ => s.rgb_to_xyz(linear),
        }
    }

    fn xyz_to_rgb(&self, s: &RgbColourspace, xyz: [f64; 3]) -> [f64; 3] {
        match self.adaptation {
            Some(cat) if s.whitepoint() != self.colourspace.whitepoint() => {
                s.xyz_to_rgb_adapted(xyz, self.colourspace.whitepoint(), cat)
            }
            _ => s.xyz_to_rgb(xyz),
        }
    }

    /// A value of `space` → XYZ (Y = 1 for the white).  `v` holds the
    /// space's components (four for CMYK; three, the encoded RGB, for hex);
    /// fewer are [`Error::ComponentCount`].
    pub fn to_xyz(&self, space: Space, v: &[f64]) -> Result<[f64; 3]> {
        let needed = if matches!(space, Space::Cmyk) { 4 } else { 3 };
        if v.len() < needed {
            let text: Vec<String> = v.iter().map(f64::to_string).collect();
            return Err(Error::ComponentCount {
                text: text.join(","),
                got: v.len(),
                expected: needed,
                components: space.components().join(","),
            });
        }
        let t = [v[0], v[1], v[2]];
        let cs = self.colourspace;
        let white = cs.white_xyz();
        let encoded_to_xyz = |rgb: [f64; 3]| cs.encoded_to_xyz(rgb);
        Ok(match space {
            Space::Xyz => t.map(|c| c / self.scale),
            Space::Xyy => {
                let xyz = cie_xyy::xyy_to_xyz(t);
                xyz.map(|c| c / self.scale)
            }
            Space::Lab => cie_lab::lab_to_xyz(t, white),
            Space::Luv => cie_luv::luv_to_xyz(t, white),
            Space::Lch => cie_lab::lab_to_xyz(cie_lab::lch_to_lab(t), white),
            Space::Hsv => encoded_to_xyz(hsv_to_rgb(t)),
            Space::Hsl => encoded_to_xyz(hsl_to_rgb(t)),
            Space::Cmy => encoded_to_xyz(cmy_to_rgb(t)),
            Space::Cmyk => encoded_to_xyz(cmyk_to_rgb([v[0], v[1], v[2], v[3]])),
            Space::Hex => encoded_to_xyz(t),
            Space::Rgb { space, encoded, .. } => {
                let linear = if encoded {
                    space.transfer().decode3(t)
                } else {
                    t
                };
                self.rgb_to_xyz(space, linear)
            }
        })
    }

    /// XYZ (Y = 1 for the white) → a value of `space`.
    pub fn from_xyz(&self, space: Space, xyz: [f64; 3]) -> Value {
        let cs = self.colourspace;
        let white = cs.white_xyz();
        let encoded = || cs.xyz_to_encoded(xyz);
        let v: Vec<f64> = match space {
            Space::Xyz => xyz.map(|c| c * self.scale).to_vec(),
            Space::Xyy => {
                let [x, y, yy] = cie_xyy::xyz_to_xyy(xyz);
                vec![x, y, yy * self.scale]
            }
            Space::Lab => cie_lab::xyz_to_lab(xyz, white).to_vec(),
            Space::Luv => cie_luv::xyz_to_luv(xyz, white).to_vec(),
            Space::Lch => cie_lab::lab_to_lch(cie_lab::xyz_to_lab(xyz, white)).to_vec(),
            Space::Hsv => rgb_to_hsv(encoded()).to_vec(),
            Space::Hsl => rgb_to_hsl(encoded()).to_vec(),
            Space::Cmy => rgb_to_cmy(encoded()).to_vec(),
            Space::Cmyk => rgb_to_cmyk(encoded()).to_vec(),
            Space::Hex => return Value::Hex(rgb_to_hex(encoded())),
            Space::Rgb { space, encoded, .. } => {
                let linear = self.xyz_to_rgb(space, xyz);
                if encoded {
                    space.transfer().encode3(linear).to_vec()
                } else {
                    linear.to_vec()
                }
            }
        };
        Value::Numbers(v)
    }

    /// One value of `space` from text: comma-separated finite numbers, one
    /// per component, or `#rrggbb` / `#rgb` for hex and the encoded RGB
    /// spaces.  Returns the space the numbers are in (hex text is the
    /// colourspace's encoded RGB) and the numbers.
    ///
    /// Errors: [`Error::NotHex`], [`Error::HexNeedsRgb`] (a `#` value for a
    /// space that is not RGB), [`Error::ComponentCount`] and
    /// [`Error::ComponentNotANumber`].
    pub fn parse_value(&self, space: Space, text: &str) -> Result<(Space, Vec<f64>)> {
        let t = text.trim();
        let is_hex_input = matches!(space, Space::Hex)
            || (t.starts_with('#') && matches!(space, Space::Rgb { encoded: true, .. }));
        if is_hex_input {
            let rgb = hex_to_rgb(t)?;
            // '#…' for an RGB space means its encoded values; for hex, the colourspace's.
            let space = match space {
                Space::Rgb { .. } => space,
                _ => Space::Rgb {
                    space: self.colourspace,
                    encoded: true,
                    generic: true,
                },
            };
            return Ok((space, rgb.to_vec()));
        }
        let n = space.components().len();
        if t.starts_with('#') {
            return Err(Error::HexNeedsRgb {
                text: t.to_owned(),
                space: space.key(),
                expected: n,
            });
        }
        let components = || space.components().join(",");
        let parts: Vec<&str> = t.split(',').map(str::trim).collect();
        if parts.len() != n {
            return Err(Error::ComponentCount {
                text: t.to_owned(),
                got: parts.len(),
                expected: n,
                components: components(),
            });
        }
        let mut v = Vec::with_capacity(n);
        for (i, p) in parts.iter().enumerate() {
            match p.parse::<f64>() {
                Ok(x) if x.is_finite() => v.push(x),
                _ => {
                    return Err(Error::ComponentNotANumber {
                        text: t.to_owned(),
                        index: i + 1,
                        component: (*p).to_owned(),
                        expected: n,
                        components: components(),
                    });
                }
            }
        }
        Ok((space, v))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn converter() -> Converter {
        Converter {
            colourspace: rgb::colourspace("srgb").unwrap(),
            adaptation: Some(ChromaticAdaptationTransform::Cat02),
            scale: 1.0,
        }
    }

    fn close(a: &[f64], b: &[f64], tol: f64) -> bool {
        a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() <= tol)
    }

    #[test]
    fn parses_space_names() {
        let cs = converter().colourspace;
        assert_eq!(Space::parse("LChab", cs).unwrap().key(), "LCh");
        assert_eq!(Space::parse("linear-rgb", cs).unwrap().key(), "linear RGB");
        assert_eq!(Space::parse("display-p3", cs).unwrap().key(), "Display P3");
        let e = Space::parse("lab2", cs).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("unknown space 'lab2'; known: xyz"),
            "{e}"
        );
    }

    #[test]
    fn every_space_round_trips_through_xyz() {
        let c = converter();
        let cs = c.colourspace;
        let xyz = [0.3, 0.25, 0.2];
        for name in [
            "xyz",
            "xyy",
            "lab",
            "luv",
            "lch",
            "hsv",
            "hsl",
            "cmy",
            "cmyk",
            "rgb",
            "linear-rgb",
            "display-p3",
            "linear-prophoto",
        ] {
            let space = Space::parse(name, cs).unwrap();
            let Value::Numbers(v) = c.from_xyz(space, xyz) else {
                panic!("{name}: numbers expected");
            };
            assert_eq!(v.len(), space.components().len(), "{name}");
            let back = c.to_xyz(space, &v).unwrap();
            // The published 4-digit sRGB matrices are not exact inverses.
            assert!(close(&back, &xyz, 1e-4), "{name}: {back:?}");
        }
    }

    #[test]
    fn white_is_hex_white() {
        let c = converter();
        let white = c.colourspace.white_xyz();
        assert_eq!(c.from_xyz(Space::Hex, white), Value::Hex("#ffffff".into()));
        let (space, v) = c.parse_value(Space::Hex, "#fff").unwrap();
        assert_eq!(space.key(), "RGB");
        assert!(close(&c.to_xyz(space, &v).unwrap(), &white, 1e-12));
    }

    #[test]
    fn bad_values_say_what_is_expected() {
        let c = converter();
        let lab = Space::Lab;
        let e = c.parse_value(lab, "50,1").unwrap_err();
        assert!(
            matches!(
                e,
                Error::ComponentCount {
                    got: 2,
                    expected: 3,
                    ..
                }
            ),
            "{e}"
        );
        assert!(
            e.to_string()
                .ends_with("expected 3 comma-separated numbers (L,a,b)"),
            "{e}"
        );
        let e = c.parse_value(lab, "50,x,1").unwrap_err();
        assert!(
            matches!(e, Error::ComponentNotANumber { index: 2, .. }),
            "{e}"
        );
        let e = c.parse_value(lab, "#ffffff").unwrap_err();
        assert!(matches!(e, Error::HexNeedsRgb { expected: 3, .. }), "{e}");
        assert!(matches!(
            c.parse_value(Space::Hex, "#ff"),
            Err(Error::NotHex { .. })
        ));
        assert!(matches!(
            c.to_xyz(Space::Cmyk, &[0.0; 3]),
            Err(Error::ComponentCount { .. })
        ));
    }
}

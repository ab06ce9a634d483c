//! Transfer functions (CCTFs) of the RGB colourspaces: encode linear light to
//! a non-linear signal and decode it back.  Negative values (out-of-gamut
//! colours) stay finite: the piecewise curves (sRGB, BT.709, BT.2020,
//! ProPhoto) continue their linear segment below zero, the pure power law is
//! mirrored (sign-preserving), BT.1886 clips below black as it defines.

use crate::error::{Error, Result};
use crate::math::spow;

/// A colourspace's component transfer function.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum TransferFunction {
    /// Linear light (ACEScg, ACES2065-1).
    Linear,
    /// IEC 61966-2-1 sRGB (also Display P3):
    /// `V = 12.92 L` for L ≤ 0.0031308, else `1.055 L^(1/2.4) − 0.055`.
    Srgb,
    /// Pure power law: decode `L = V^γ`, encode `V = L^(1/γ)` (Adobe RGB (1998):
    /// γ = 563/256 = 2.19921875).  Negative values are mirrored; colour-science's
    /// default ("Indeterminate") gives NaN there.
    Gamma(f64),
    /// ITU-R BT.1886 reference EOTF with black and white luminance `l_b`, `l_w`:
    /// `L = a · max(V + b, 0)^2.4`, `a = (L_W^(1/2.4) − L_B^(1/2.4))^2.4`,
    /// `b = L_B^(1/2.4) / (L_W^(1/2.4) − L_B^(1/2.4))`.
    Bt1886 { l_b: f64, l_w: f64 },
    /// ITU-R BT.709 (= BT.601) OETF: `V = 4.5 L` for L < 0.018, else
    /// `1.099 L^0.45 − 0.099`.
    Bt709,
    /// ITU-R BT.2020 OETF, 10-bit constants α = 1.099, β = 0.018.
    Bt2020,
    /// ROMM RGB (ProPhoto) encoding, ANSI/I3A IT10.7666: `V = 16 L` for
    /// L < 1/512, else `L^(1/1.8)` (8-bit normalisation as colour-science).
    ProPhoto,
}

impl TransferFunction {
    /// A validated pure power law, γ finite and > 0.
    pub fn gamma(gamma: f64) -> Result<Self> {
        if gamma.is_finite() && gamma > 0.0 {
            Ok(TransferFunction::Gamma(gamma))
        } else {
            Err(Error::OutOfDomain {
                what: "gamma exponent",
                expected: "a finite number > 0",
                value: gamma,
            })
        }
    }

    /// A validated BT.1886 EOTF: finite `0 ≤ l_b < l_w` (black and white
    /// luminance, any unit; the recommendation's default is 0 and 1).  The
    /// variants can be built directly too; out of this domain they give NaN.
    pub fn bt1886(l_b: f64, l_w: f64) -> Result<Self> {
        if l_b.is_finite() && l_w.is_finite() && l_b >= 0.0 && l_b < l_w {
            Ok(TransferFunction::Bt1886 { l_b, l_w })
        } else {
            Err(Error::OutOfDomain {
                what: "BT.1886 black luminance L_B",
                expected: "finite, with 0 <= L_B < L_W",
                value: l_b,
            })
        }
    }
}

/// ROMM RGB break point E_t = 16^(1.8 / (1 − 1.8)) = 1/512.
const ROMM_E_T: f64 = 0.001953125;
/// colour-science evaluates ROMM RGB at 8 bits (I_max = 255) and normalises.
const ROMM_I_MAX: f64 = 255.0;
const BT2020_ALPHA: f64 = 1.099;
/// The encoded value at the BT.709 break point, 1.099 · 0.018^0.45 − 0.099, and
/// the BT.2020 one, α · β^0.45 − (α − 1): equal but for rounding, kept apart
/// so each decode branches exactly where colour-science's does (test
/// `break_points_are_the_curves_values` recomputes them).
const BT709_DECODE_BREAK: f64 = 0.08124794403514046;
const BT2020_DECODE_BREAK: f64 = 0.08124794403514049;
/// The encoded value at the sRGB break point, 0.0031308 × 12.92 (0.040449936).
const SRGB_DECODE_BREAK: f64 = 0.0031308 * 12.92;
const BT2020_BETA: f64 = 0.018;

impl TransferFunction {
    /// Linear light → encoded signal.
    #[inline]
    pub fn encode(self, l: f64) -> f64 {
        match self {
            TransferFunction::Linear => l,
            TransferFunction::Srgb => {
                if l <= 0.0031308 {
                    l * 12.92
                } else {
                    1.055 * pow_positive(l, 1.0 / 2.4) - 0.055
                }
            }
            TransferFunction::Gamma(g) => spow(l, 1.0 / g),
            TransferFunction::Bt1886 { l_b, l_w } => {
                let (a, b) = bt1886_constants(l_b, l_w);
                spow(l / a, 1.0 / 2.4) - b
            }
            TransferFunction::Bt709 => bt601_oetf(l),
            TransferFunction::Bt2020 => {
                if BT2020_BETA > l {
                    l * 4.5
                } else {
                    BT2020_ALPHA * spow(l, 0.45) - (BT2020_ALPHA - 1.0)
                }
            }
            TransferFunction::ProPhoto => {
                let x = if ROMM_E_T > l {
                    l * 16.0 * ROMM_I_MAX
                } else {
                    spow(l, 1.0 / 1.8) * ROMM_I_MAX
                };
                x / ROMM_I_MAX
            }
        }
    }

    /// Encoded signal → linear light.
    #[inline]
    pub fn decode(self, v: f64) -> f64 {
        match self {
            TransferFunction::Linear => v,
            TransferFunction::Srgb => {
                if SRGB_DECODE_BREAK >= v {
                    v / 12.92
                } else {
                    pow_positive((v + 0.055) / 1.055, 2.4)
                }
            }
            TransferFunction::Gamma(g) => spow(v, g),
            TransferFunction::Bt1886 { l_b, l_w } => {
                let (a, b) = bt1886_constants(l_b, l_w);
                a * spow((v + b).max(0.0), 2.4)
            }
            TransferFunction::Bt709 => {
                if BT709_DECODE_BREAK > v {
                    v / 4.5
                } else {
                    spow((v + 0.099) / 1.099, 1.0 / 0.45)
                }
            }
            TransferFunction::Bt2020 => {
                if v < BT2020_DECODE_BREAK {
                    v / 4.5
                } else {
                    spow((v + (BT2020_ALPHA - 1.0)) / BT2020_ALPHA, 1.0 / 0.45)
                }
            }
            TransferFunction::ProPhoto => {
                let x = v * ROMM_I_MAX;
                if x < 16.0 * ROMM_E_T * ROMM_I_MAX {
                    x / (16.0 * ROMM_I_MAX)
                } else {
                    spow(x / ROMM_I_MAX, 1.8)
                }
            }
        }
    }

    /// [`encode`](Self::encode) per component.  The common curves are matched
    /// once, outside the per-component loop, so it stays branch-light.
    #[inline]
    pub fn encode3(self, rgb: [f64; 3]) -> [f64; 3] {
        match self {
            TransferFunction::Linear => rgb,
            TransferFunction::Srgb => rgb.map(|c| TransferFunction::Srgb.encode(c)),
            other => rgb.map(|c| other.encode(c)),
        }
    }

    /// [`decode`](Self::decode) per component.
    #[inline]
    pub fn decode3(self, rgb: [f64; 3]) -> [f64; 3] {
        match self {
            TransferFunction::Linear => rgb,
            TransferFunction::Srgb => rgb.map(|c| TransferFunction::Srgb.decode(c)),
            other => rgb.map(|c| other.decode(c)),
        }
    }
}

/// `x^p` for x > 0 as exp(p ln x): about twice as fast as `powf` and within
/// ~(1 + |p ln x|)·2⁻⁵² relative of it (≈ 1e-15 for the sRGB curve on
/// [0, 1]), far inside the 1e-9 prism is held to.
#[inline]
fn pow_positive(x: f64, p: f64) -> f64 {
    (p * x.ln()).exp()
}

fn bt601_oetf(l: f64) -> f64 {
    if l < 0.018 {
        l * 4.5
    } else {
        1.099 * spow(l, 0.45) - 0.099
    }
}

fn bt1886_constants(l_b: f64, l_w: f64) -> (f64, f64) {
    let gd = 1.0 / 2.4;
    let n = l_w.powf(gd) - l_b.powf(gd);
    (n.powf(2.4), l_b.powf(gd) / n)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn break_points_are_the_curves_values() {
        assert_eq!(BT709_DECODE_BREAK, bt601_oetf(0.018));
        assert_eq!(
            BT2020_DECODE_BREAK,
            TransferFunction::Bt2020.encode(BT2020_BETA)
        );
        assert_eq!(SRGB_DECODE_BREAK, TransferFunction::Srgb.encode(0.0031308));
    }

    #[test]
    fn validated_constructors() {
        assert!(TransferFunction::gamma(2.2).is_ok());
        assert!(TransferFunction::gamma(0.0).is_err());
        assert!(TransferFunction::bt1886(0.01, 100.0).is_ok());
        assert!(TransferFunction::bt1886(1.0, 1.0).is_err());
        assert!(TransferFunction::bt1886(-0.1, 1.0).is_err());
    }

    #[test]
    fn every_function_round_trips() {
        let all = [
            TransferFunction::Linear,
            TransferFunction::Srgb,
            TransferFunction::Gamma(563.0 / 256.0),
            TransferFunction::Bt1886 { l_b: 0.0, l_w: 1.0 },
            TransferFunction::Bt1886 {
                l_b: 0.01,
                l_w: 100.0,
            },
            TransferFunction::Bt709,
            TransferFunction::Bt2020,
            TransferFunction::ProPhoto,
        ];
        for f in all {
            for i in 0..=120 {
                let l = -0.1 + i as f64 * 0.01;
                if matches!(f, TransferFunction::Bt1886 { .. }) && l < 0.0 {
                    continue; // BT.1886 clips below black by definition.
                }
                let back = f.decode(f.encode(l));
                assert!((back - l).abs() < 1e-12, "{f:?} at {l}: {back}");
            }
        }
    }
}

//! CIE 1976 L*a*b* (CIELAB) and LCh(ab) (CIE 15:2018 §8.2.1).
//!
//! ```text
//! L* = 116 f(Y/Yn) − 16,  a* = 500 [f(X/Xn) − f(Y/Yn)],  b* = 200 [f(Y/Yn) − f(Z/Zn)]
//! f(t) = t^(1/3)                 if t > (24/116)³
//!      = (841/108) t + 16/116    otherwise
//! ```
//!
//! XYZ and the reference white share one scale (e.g. Y = 1 or Y = 100 for the
//! white); L* is 0–100.  Use [`crate::models::cie_xyy::xy_to_xyz`] for a white given as xy.

use super::common::{jab_to_jch, jch_to_jab};
use crate::math::sdiv;

const EPSILON: f64 = (24.0 / 116.0) * (24.0 / 116.0) * (24.0 / 116.0);

/// CIE 1976 f(t) (`intermediate_lightness_function_CIE1976`).
#[inline]
pub(crate) fn f(t: f64) -> f64 {
    if t > EPSILON {
        cube_root(t)
    } else {
        841.0 / 108.0 * t + 16.0 / 116.0
    }
}

/// ∛t for t > 0: a bit-level first guess (≈5 %) refined by three Halley
/// steps, y ← y (y³ + 2t) / (2y³ + t).  Within 2 ulp of `f64::cbrt` and twice
/// as fast; huge or non-finite t take `cbrt` itself.
#[inline]
fn cube_root(t: f64) -> f64 {
    if t.is_nan() || t >= 1e100 {
        return t.cbrt();
    }
    let mut y = f64::from_bits(t.to_bits() / 3 + 0x2A9F_7893_782D_A1CE);
    for _ in 0..3 {
        let y3 = y * y * y;
        y *= (y3 + 2.0 * t) / (2.0 * y3 + t);
    }
    y
}

/// Inverse of [`f`] times `n` (`intermediate_luminance_function_CIE1976`).
#[inline]
pub(crate) fn f_inverse(ft: f64, n: f64) -> f64 {
    if ft > 24.0 / 116.0 {
        n * ft * ft * ft
    } else {
        n * (ft - 16.0 / 116.0) * (108.0 / 841.0)
    }
}

/// XYZ → CIELAB relative to the reference white `white` (XYZ, same scale).
pub fn xyz_to_lab(xyz: [f64; 3], white: [f64; 3]) -> [f64; 3] {
    let fx = f(sdiv(xyz[0], white[0]));
    let fy = f(sdiv(xyz[1], white[1]));
    let fz = f(sdiv(xyz[2], white[2]));
    [116.0 * fy - 16.0, 500.0 * (fx - fy), 200.0 * (fy - fz)]
}

/// CIELAB → XYZ relative to the reference white `white`.
pub fn lab_to_xyz(lab: [f64; 3], white: [f64; 3]) -> [f64; 3] {
    let [l, a, b] = lab;
    let fy = (l + 16.0) / 116.0;
    let fx = a / 500.0 + fy;
    let fz = fy - b / 200.0;
    [
        f_inverse(fx, white[0]),
        f_inverse(fy, white[1]),
        f_inverse(fz, white[2]),
    ]
}

/// CIELAB → LCh(ab): chroma C*ab and hue angle h_ab in degrees [0, 360).
pub fn lab_to_lch(lab: [f64; 3]) -> [f64; 3] {
    jab_to_jch(lab)
}

/// LCh(ab) → CIELAB (hue in degrees).
pub fn lch_to_lab(lch: [f64; 3]) -> [f64; 3] {
    jch_to_jab(lch)
}

#[cfg(test)]
mod tests {
    use super::cube_root;

    #[test]
    fn cube_root_is_within_two_ulp_of_cbrt() {
        let mut t = 0.0089;
        while t < 1e120 {
            let (a, b) = (cube_root(t), t.cbrt());
            assert!(((a - b) / b).abs() <= 4.5e-16, "{t}: {a} vs {b}");
            t *= 1.0137;
        }
        assert_eq!(cube_root(f64::INFINITY), f64::INFINITY);
    }
}

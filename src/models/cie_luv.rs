//! CIE 1976 L*u*v* (CIELUV) and LCh(uv) (CIE 15:2018 §8.2.2).
//!
//! ```text
//! L* = 116 f(Y/Yn) − 16            (as CIELAB)
//! u* = 13 L* (u′ − u′n),  v* = 13 L* (v′ − v′n)
//! u′ = 4X / (X + 15Y + 3Z),  v′ = 9Y / (X + 15Y + 3Z)
//! ```
//!
//! Zero denominators give 0 (colour-science's `sdiv`), so black maps to (0, 0, 0).

use super::cie_lab::{f, f_inverse};
use super::common::{jab_to_jch, jch_to_jab};
use crate::math::sdiv;

/// XYZ → CIELUV relative to the reference white `white` (XYZ, same scale).
pub fn xyz_to_luv(xyz: [f64; 3], white: [f64; 3]) -> [f64; 3] {
    let [x, y, z] = xyz;
    let [xr, yr, zr] = white;
    let l = 116.0 * f(sdiv(y, yr)) - 16.0;
    let d = x + 15.0 * y + 3.0 * z;
    let dr = xr + 15.0 * yr + 3.0 * zr;
    let u = 13.0 * l * (4.0 * sdiv(x, d) - 4.0 * sdiv(xr, dr));
    let v = 13.0 * l * (9.0 * sdiv(y, d) - 9.0 * sdiv(yr, dr));
    [l, u, v]
}

/// CIELUV → XYZ relative to the reference white `white`.
pub fn luv_to_xyz(luv: [f64; 3], white: [f64; 3]) -> [f64; 3] {
    let [l, u, v] = luv;
    let [xr, yr, zr] = white;
    let y = f_inverse((l + 16.0) / 116.0, yr);
    let dr = xr + 15.0 * yr + 3.0 * zr;
    let a_1 = u + 13.0 * l * (4.0 * sdiv(xr, dr));
    let d_1 = v + 13.0 * l * (9.0 * sdiv(yr, dr));
    let a = 1.0 / 3.0 * (52.0 * sdiv(l, a_1) - 1.0);
    let b = -5.0 * y;
    let c = -1.0 / 3.0;
    let d = if y == 0.0 {
        0.0
    } else {
        y * (39.0 * sdiv(l, d_1) - 5.0)
    };
    let x = sdiv(d - b, a - c);
    // x = 0 (black, or a ∞ slope a from a vanishing u*) contributes nothing:
    // never form 0 · ∞.
    let z = if x == 0.0 { b } else { x * a + b };
    [x, y, z]
}

/// CIELUV → LCh(uv): chroma C*uv and hue angle h_uv in degrees [0, 360).
pub fn luv_to_lch(luv: [f64; 3]) -> [f64; 3] {
    jab_to_jch(luv)
}

/// LCh(uv) → CIELUV (hue in degrees).
pub fn lch_to_luv(lch: [f64; 3]) -> [f64; 3] {
    jch_to_jab(lch)
}

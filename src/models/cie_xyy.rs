//! CIE xyY: chromaticity (x, y) and luminance Y (CIE 15:2018 §7.3).
//!
//! ```text
//! x = X / (X + Y + Z),  y = Y / (X + Y + Z)
//! X = x Y / y,  Z = (1 − x − y) Y / y
//! ```

use crate::math::sdiv;

/// The CIE 1931 chromaticity of CIE illuminant D65 (CIE 15:2018 Table 9.1), the
/// default chromaticity reported for black.
pub const D65_XY: [f64; 2] = [0.3127, 0.3290];

/// XYZ → xyY.  Black (X + Y + Z = 0), whose chromaticity is undefined, gets
/// `black_xy` (usually the adopted white's; colour-science 0.4.7 returns 0, 0).
pub fn xyz_to_xyy_with(xyz: [f64; 3], black_xy: [f64; 2]) -> [f64; 3] {
    let [x, y, z] = xyz;
    let sum = x + y + z;
    if sum == 0.0 {
        return [black_xy[0], black_xy[1], y];
    }
    [x / sum, y / sum, y]
}

/// XYZ → xyY, black given the chromaticity of D65.
pub fn xyz_to_xyy(xyz: [f64; 3]) -> [f64; 3] {
    xyz_to_xyy_with(xyz, D65_XY)
}

/// XYZ → xy (black: D65's chromaticity).
pub fn xyz_to_xy(xyz: [f64; 3]) -> [f64; 2] {
    let [x, y, _] = xyz_to_xyy(xyz);
    [x, y]
}

/// xyY → XYZ.  y = 0 gives X = Z = 0 (colour-science's convention).
///
/// Multiplied before dividing, so that x = 0 with a huge Y / y gives 0, not 0 · ∞.
pub fn xyy_to_xyz(xyy: [f64; 3]) -> [f64; 3] {
    let [x, y, big_y] = xyy;
    [sdiv(x * big_y, y), big_y, sdiv((1.0 - (x + y)) * big_y, y)]
}

/// xy → XYZ with Y = 1.
pub fn xy_to_xyz(xy: [f64; 2]) -> [f64; 3] {
    xyy_to_xyz([xy[0], xy[1], 1.0])
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn black_has_the_given_chromaticity() {
        assert_eq!(xyz_to_xyy([0.0; 3]), [0.3127, 0.3290, 0.0]);
        assert_eq!(xyz_to_xyy_with([0.0; 3], [0.2, 0.3]), [0.2, 0.3, 0.0]);
        assert_eq!(xyy_to_xyz([0.3, 0.0, 0.5]), [0.0, 0.5, 0.0]);
    }
}

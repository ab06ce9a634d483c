//! Generic numeric helpers every layer may use: row-major 3×3 matrices on
//! glam, the sign-preserving power, the safe division of the colour models,
//! and the name key by which built-in tables are looked up.

use glam::{DMat3, DVec3};

/// A 3×3 matrix from rows (as the standards print them).
pub fn mat3(rows: [[f64; 3]; 3]) -> DMat3 {
    DMat3::from_cols_array_2d(&rows).transpose()
}

/// The rows of a 3×3 matrix.
pub fn rows(m: DMat3) -> [[f64; 3]; 3] {
    m.transpose().to_cols_array_2d()
}

/// `m · v`.
#[inline]
pub fn mul(m: &DMat3, v: [f64; 3]) -> [f64; 3] {
    (*m * DVec3::from_array(v)).to_array()
}

/// Sign-preserving power `sign(a) |a|^p` (colour-science's `spow`), so that
/// transfer functions stay defined, and odd, for negative values.
#[inline]
pub fn spow(a: f64, p: f64) -> f64 {
    if a < 0.0 { -(-a).powf(p) } else { a.powf(p) }
}

/// `a / b`, or 0 where `b` is 0 (colour-science's `sdiv`, "Ignore Zero Conversion").
#[inline]
pub(crate) fn sdiv(a: f64, b: f64) -> f64 {
    if b == 0.0 { 0.0 } else { a / b }
}

/// A name reduced to lower-case letters and digits, so that `"CAT02"`,
/// `"cat-02"` and `"Display P3"` / `"display-p3"` compare equal.
pub(crate) fn name_key(s: &str) -> String {
    s.chars()
        .filter(|c| c.is_ascii_alphanumeric())
        .collect::<String>()
        .to_ascii_lowercase()
}

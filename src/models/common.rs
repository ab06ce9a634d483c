//! Shared pieces of the colour models: the Cartesian ↔ cylindrical step of
//! LCh.  (The generic matrix and power helpers are in [`crate::math`].)

/// (J, a, b) → (J, C, h): chroma `C = √(a² + b²)`, hue `h = atan2(b, a)` in
/// degrees, in [0, 360).
#[inline]
pub fn jab_to_jch(jab: [f64; 3]) -> [f64; 3] {
    let [j, a, b] = jab;
    let h = b.atan2(a).to_degrees().rem_euclid(360.0);
    [j, a.hypot(b), if h >= 360.0 { 0.0 } else { h }]
}

/// (J, C, h) → (J, a, b), hue in degrees (any value; it is periodic).
#[inline]
pub fn jch_to_jab(jch: [f64; 3]) -> [f64; 3] {
    let [j, c, h] = jch;
    let (s, co) = h.to_radians().sin_cos();
    [j, c * co, c * s]
}

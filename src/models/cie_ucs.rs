//! CIE 1960 UCS (u, v) and CIE 1976 UCS (u′, v′) chromaticity coordinates
//! (CIE 15:2018 §8.1).
//!
//! ```text
//! u = 4x / (−2x + 12y + 3),  v  = 6y / (−2x + 12y + 3)      (CIE 1960)
//! u′ = u,                    v′ = 9y / (−2x + 12y + 3) = 1.5 v   (CIE 1976)
//! ```
//!
//! A zero denominator (off any physical chromaticity) gives 0, as colour-science's `sdiv`.

use crate::math::sdiv;

/// xy → CIE 1960 uv.
pub fn xy_to_uv(xy: [f64; 2]) -> [f64; 2] {
    let [x, y] = xy;
    let d = 12.0 * y - 2.0 * x + 3.0;
    [sdiv(4.0 * x, d), sdiv(6.0 * y, d)]
}

/// CIE 1960 uv → xy:  x = 3u / (2u − 8v + 4),  y = 2v / (2u − 8v + 4).
pub fn uv_to_xy(uv: [f64; 2]) -> [f64; 2] {
    let [u, v] = uv;
    let d = 2.0 * u - 8.0 * v + 4.0;
    [sdiv(3.0 * u, d), sdiv(2.0 * v, d)]
}

/// xy → CIE 1976 u′v′.
pub fn xy_to_uv_prime(xy: [f64; 2]) -> [f64; 2] {
    let [x, y] = xy;
    let d = -2.0 * x + 12.0 * y + 3.0;
    [sdiv(4.0 * x, d), sdiv(9.0 * y, d)]
}

/// CIE 1976 u′v′ → xy:  x = 9u′ / (6u′ − 16v′ + 12),  y = 4v′ / (6u′ − 16v′ + 12).
pub fn uv_prime_to_xy(uv: [f64; 2]) -> [f64; 2] {
    let [u, v] = uv;
    let d = 6.0 * u - 16.0 * v + 12.0;
    [sdiv(9.0 * u, d), sdiv(4.0 * v, d)]
}

/// CIE 1960 uv → CIE 1976 u′v′: u′ = u, v′ = 1.5 v.
pub fn uv_to_uv_prime(uv: [f64; 2]) -> [f64; 2] {
    [uv[0], 1.5 * uv[1]]
}

/// CIE 1976 u′v′ → CIE 1960 uv: u = u′, v = v′ / 1.5.
pub fn uv_prime_to_uv(uv: [f64; 2]) -> [f64; 2] {
    [uv[0], uv[1] / 1.5]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn round_trips() {
        let xy = [0.3127, 0.329];
        let back = uv_to_xy(xy_to_uv(xy));
        let back2 = uv_prime_to_xy(xy_to_uv_prime(xy));
        for i in 0..2 {
            assert!((back[i] - xy[i]).abs() < 1e-15);
            assert!((back2[i] - xy[i]).abs() < 1e-15);
        }
        let uv = xy_to_uv(xy);
        let uvp = xy_to_uv_prime(xy);
        let chained = uv_to_uv_prime(uv);
        assert!((uvp[1] - chained[1]).abs() < 1e-15 && uvp[0] == chained[0]);
        let back = uv_prime_to_uv(uvp);
        assert!((back[1] - uv[1]).abs() < 1e-15);
    }
}

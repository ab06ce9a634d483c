//! The CIE daylight locus: chromaticity of D-series illuminants from their CCT
//! (CIE 15:2018 eq. 4.7–4.9).
//!
//! ```text
//! x_D = −4.6070e9/T³ + 2.9678e6/T² + 0.09911e3/T + 0.244063   (4000 K ≤ T ≤ 7000 K)
//! x_D = −2.0064e9/T³ + 1.9018e6/T² + 0.24748e3/T + 0.237040   (7000 K < T ≤ 25000 K)
//! y_D = −3.000 x_D² + 2.870 x_D − 0.275
//! ```
//!
//! And the inverse, [`xy_to_cct`]: the CCT of the D-series illuminant whose
//! chromaticity is nearest in xy (colour-science's `xy_to_CCT_CIE_D`, which
//! minimises that distance numerically; prism solves it exactly).
//!
//! And the D-series illuminant of a CCT, [`sd_from_cct`]: the spectrum of
//! its chromaticity on the locus.

use super::check_finite2;
use crate::colorimetry::illuminants::sd_cie_illuminant_d_series;
use crate::error::{Error, Result};
use crate::models::cie_ucs::xy_to_uv;
use crate::spectra::SampledSpectrum;

/// Lowest CCT of the daylight locus, K (CIE 15:2018).
pub const CCT_MIN: f64 = 4000.0;
/// Highest CCT of the daylight locus, K (CIE 15:2018).
pub const CCT_MAX: f64 = 25000.0;
/// Largest distance, in CIE 1960 uv, from the chromaticity to its nearest
/// daylight-locus point for [`xy_to_cct`] to answer. The locus itself lies
/// Duv ≈ +0.003 above the Planckian locus; 0.01 admits the scatter of
/// measured daylight and the Planckian locus from 4000 to 25 000 K, and
/// rejects chromaticities for which "the nearest D illuminant" is no answer.
pub const DISTANCE_MAX: f64 = 0.01;

/// xy on the daylight locus for `cct` in 4000..=25000 K; an error outside,
/// where the polynomials are not defined.
pub fn cct_to_xy(cct: f64) -> Result<[f64; 2]> {
    if !(cct.is_finite() && (4000.0..=25000.0).contains(&cct)) {
        return Err(Error::OutOfDomain {
            what: "daylight-locus CCT",
            expected: "in 4000..=25000 K",
            value: cct,
        });
    }
    Ok(cct_to_xy_unchecked(cct))
}

/// The polynomials without the domain check (callers check their own domain).
fn cct_to_xy_unchecked(cct: f64) -> [f64; 2] {
    let t3 = cct.powi(3);
    let t2 = cct.powi(2);
    let x = if cct <= 7000.0 {
        -4.607e9 / t3 + 2.9678e6 / t2 + 0.09911e3 / cct + 0.244063
    } else {
        -2.0064e9 / t3 + 1.9018e6 / t2 + 0.24748e3 / cct + 0.23704
    };
    [x, daylight_locus_y(x)]
}

/// The D-series illuminant (relative spectral power distribution) of nominal
/// correlated colour temperature `cct` (K), 4000–25000 K: its chromaticity on
/// the daylight locus, then
/// [`sd_cie_illuminant_d_series`] (CIE 15:2018 §4.1).
///
/// The CCT is first multiplied by 1.4388 / 1.4380 (CIE 15:2018 §4.1.2: the
/// D-series was defined when c₂ was 1.4380e-2 m·K), so `6500` gives D65's
/// chromaticity within 1e-4.
pub fn sd_from_cct(cct: f64) -> Result<SampledSpectrum> {
    if !(cct.is_finite() && (4000.0..=25000.0).contains(&cct)) {
        return Err(Error::OutOfDomain {
            what: "D-series CCT",
            expected: "in 4000..=25000 K (the CIE daylight locus)",
            value: cct,
        });
    }
    sd_cie_illuminant_d_series(cct_to_xy_unchecked(cct * 1.4388 / 1.4380))
}

/// y of the daylight locus at `x`: y = −3 x² + 2.87 x − 0.275.
pub fn daylight_locus_y(x: f64) -> f64 {
    -3.0 * x * x + 2.87 * x - 0.275
}

/// g(x) = ½ dF/dx for F(x) = (x − x₀)² + (y_D(x) − y₀)²: zero at the feet of
/// the normals from (x₀, y₀) to the parabola y = y_D(x).
fn normal_foot_equation(x: f64, xy: [f64; 2]) -> f64 {
    (x - xy[0]) + (daylight_locus_y(x) - xy[1]) * (-6.0 * x + 2.87)
}

/// Root of a function that changes sign on `[lo, hi]`, by bisection to the
/// last bit.
fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    let f_lo = f(lo);
    if f_lo == 0.0 {
        return lo;
    }
    let lo_negative = f_lo < 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if mid <= lo || mid >= hi {
            break;
        }
        let fm = f(mid);
        if fm == 0.0 {
            return mid;
        }
        if (fm < 0.0) == lo_negative {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// x of the point of the parabola y = −3x² + 2.87x − 0.275 nearest to `xy`.
///
/// g is a cubic, 18x³ − 25.83x² + (9.2369 + 6c)x − (2.87c + x₀), c = 0.275 + y₀;
/// its real roots are bracketed between the critical points of g and the
/// Cauchy bound, and the one with the smallest distance wins.
fn nearest_parabola_x(xy: [f64; 2]) -> f64 {
    let c = 0.275 + xy[1];
    let (a3, a2, a1, a0): (f64, f64, f64, f64) =
        (18.0, -25.83, 9.2369 + 6.0 * c, -(2.87 * c + xy[0]));
    let bound = 1.0 + (a2 / a3).abs().max((a1 / a3).abs()).max((a0 / a3).abs());
    // g'(x) = 54x² − 51.66x + a1.
    let disc = 51.66 * 51.66 - 4.0 * 54.0 * a1;
    let mut cuts = vec![-bound];
    if disc > 0.0 {
        let r = disc.sqrt();
        cuts.push((51.66 - r) / 108.0);
        cuts.push((51.66 + r) / 108.0);
    }
    cuts.push(bound);
    let g = |x: f64| normal_foot_equation(x, xy);
    let dist2 = |x: f64| (x - xy[0]).powi(2) + (daylight_locus_y(x) - xy[1]).powi(2);
    let mut best = f64::NAN;
    for w in cuts.windows(2) {
        let (lo, hi) = (w[0], w[1]);
        if (g(lo) <= 0.0) != (g(hi) <= 0.0) || g(lo) == 0.0 {
            let x = bisect(lo, hi, g);
            if best.is_nan() || dist2(x) < dist2(best) {
                best = x;
            }
        }
    }
    best
}

/// Largest x the extrapolated T ≤ 7000 K polynomial reaches, and its T (K):
/// below ~2244 K the locus polynomial turns back.
fn turning_point() -> (f64, f64) {
    // dx/ds = −13.821 s² + 5.9356 s + 0.09911 = 0 with s = 1000 / T.
    let s = (5.9356 + (5.9356f64 * 5.9356 + 4.0 * 13.821 * 0.09911).sqrt()) / (2.0 * 13.821);
    let t = 1000.0 / s;
    (cct_to_xy_unchecked(t)[0], t)
}

/// CCT (K) of the D-series illuminant whose chromaticity on the daylight
/// locus is nearest in CIE 1931 xy to `xy` — colour-science's
/// `xy_to_CCT_CIE_D`.
///
/// The locus is the parabola y = −3x² + 2.87x − 0.275 traced by x_D(T)
/// (module docs), so the nearest point is the foot of a normal: the real
/// root x* of the cubic ½ dF/dx = (x − x₀) + (y_D(x) − y₀)(2.87 − 6x) with the
/// smallest distance; then T solves x_D(T) = x* (x_D decreases monotonically
/// over 4000–25 000 K; in the 4.6e−7 gap between the two polynomials at
/// 7000 K the answer is 7000 K). Exact to ~1e−15 relative; colour-science's
/// Nelder–Mead search (x tolerance 1e−4 K) agrees to 3e−8 on the locus and to
/// 2e−7 off it, where the distance is flat to its rounding near the minimum.
///
/// Domain — anything else is `Err(OutOfDomain)`, NaN and ±∞ included:
/// - the nearest locus point must lie in 4000..=25000 K ([`CCT_MIN`],
///   [`CCT_MAX`]). Illuminant A's nearest point is at 2813 K on the
///   extrapolated polynomial (colour-science finds 1904 K), so A is rejected;
/// - the chromaticity must be within [`DISTANCE_MAX`] (0.01) in CIE 1960 uv
///   of that point.
pub fn xy_to_cct(xy: [f64; 2]) -> Result<f64> {
    check_finite2("xy chromaticity coordinate", xy)?;
    let x_star = nearest_parabola_x(xy);
    let x_hot = cct_to_xy_unchecked(CCT_MAX)[0];
    let x_cold = cct_to_xy_unchecked(CCT_MIN)[0];
    let x_of = |t: f64| cct_to_xy_unchecked(t)[0];
    // A chromaticity exactly on the locus at 4000 or 25000 K may land an ulp
    // outside; accept that (T is then clamped).
    let slack = 4.0 * f64::EPSILON;
    if !(x_star >= x_hot * (1.0 - slack) && x_star <= x_cold * (1.0 + slack)) {
        // Where the nearest point lies on the extrapolated locus, for the message.
        let value = if x_star > x_cold {
            let (x_max, t_turn) = turning_point();
            if x_star <= x_max {
                bisect(t_turn, CCT_MIN, |t| x_of(t) - x_star)
            } else {
                t_turn
            }
        } else if x_star > 0.23704 {
            bisect(CCT_MAX, 1e15, |t| x_of(t) - x_star)
        } else {
            f64::INFINITY
        };
        return Err(Error::OutOfDomain {
            what: "CCT of the nearest daylight-locus point",
            expected: "in 4000..=25000 K (CIE D series)",
            value,
        });
    }
    let cct = bisect(CCT_MIN, CCT_MAX, |t| x_of(t) - x_star).clamp(CCT_MIN, CCT_MAX);
    let [uf, vf] = xy_to_uv(cct_to_xy_unchecked(cct));
    let [u, v] = xy_to_uv(xy);
    let distance = ((u - uf).powi(2) + (v - vf).powi(2)).sqrt();
    if distance > DISTANCE_MAX {
        return Err(Error::OutOfDomain {
            what: "distance in CIE 1960 uv from the daylight locus",
            expected: "<= 0.01",
            value: distance,
        });
    }
    Ok(cct)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inverse_round_trips_on_the_locus() {
        for t in [4000.0, 5003.0, 6504.0, 7000.0, 7000.5, 12000.0, 25000.0] {
            let back = xy_to_cct(cct_to_xy(t).unwrap()).unwrap();
            assert!((back - t).abs() <= 1e-9 * t, "{t} -> {back}");
        }
    }

    #[test]
    fn illuminant_a_is_rejected() {
        let e = xy_to_cct([0.44758, 0.40745]).unwrap_err();
        match e {
            Error::OutOfDomain { value, .. } => {
                assert!((2700.0..2900.0).contains(&value), "{value}")
            }
            other => panic!("{other:?}"),
        }
    }
}

//! HSV and HSL (Smith 1978; Joblove & Greenberg 1978): cylindrical
//! re-arrangements of an RGB cube.  Hue is in **degrees, [0, 360)**;
//! saturation, value and lightness on the RGB scale.
//!
//! Defined everywhere, never NaN for finite input of magnitude ≤ 1e30 (see
//! [`crate::models`]):
//! - greys (R = G = B, hue undefined) get hue 0 and saturation 0;
//! - RGB outside [0, 1] goes through the same formulas (colour-science's), the
//!   hue wrapped into [0, 360); S may then leave [0, 1];
//! - on the way back any hue is taken modulo 360, and S, V, L are bounded to
//!   ±1e30 so that no product overflows into ∞ − ∞ (a NaN) — far beyond any
//!   meaningful colour.

use crate::math::sdiv;

/// The hue (in turns, [0, 1]) shared by HSV and HSL, colour-science's formula.
fn hue_turns(rgb: [f64; 3], maximum: f64, delta: f64) -> f64 {
    let [r, g, b] = rgb;
    let d = |c: f64| sdiv((maximum - c) / 6.0 + delta / 2.0, delta);
    let (dr, dg, db) = (d(r), d(g), d(b));
    let mut h = db - dg;
    if maximum == g {
        h = 1.0 / 3.0 + dr - db;
    }
    if maximum == b {
        h = 2.0 / 3.0 + dg - dr;
    }
    if h < 0.0 {
        h += 1.0;
    }
    if h > 1.0 {
        h -= 1.0;
    }
    if delta == 0.0 { 0.0 } else { h }
}

fn to_degrees(turns: f64) -> f64 {
    let h = (turns * 360.0).rem_euclid(360.0);
    if h >= 360.0 { 0.0 } else { h }
}

fn to_turns(degrees: f64) -> f64 {
    let t = degrees.rem_euclid(360.0) / 360.0;
    if t >= 1.0 { 0.0 } else { t }
}

fn max_min(rgb: [f64; 3]) -> (f64, f64) {
    (
        rgb[0].max(rgb[1]).max(rgb[2]),
        rgb[0].min(rgb[1]).min(rgb[2]),
    )
}

/// RGB → HSV: `V = max`, `S = (max − min) / max`, hue in degrees.
pub fn rgb_to_hsv(rgb: [f64; 3]) -> [f64; 3] {
    let (maximum, minimum) = max_min(rgb);
    let delta = maximum - minimum;
    [
        to_degrees(hue_turns(rgb, maximum, delta)),
        sdiv(delta, maximum),
        maximum,
    ]
}

/// Bound for S, V and L on the way back to RGB.
const BOUND: f64 = 1e100;

/// HSV → RGB (hue in degrees, any value).
pub fn hsv_to_rgb(hsv: [f64; 3]) -> [f64; 3] {
    let [h, s, v] = hsv;
    let (s, v) = (s.clamp(-BOUND, BOUND), v.clamp(-BOUND, BOUND));
    let h = to_turns(h) * 6.0;
    let i = h.floor();
    let f = h - i;
    let j = v * (1.0 - s);
    let k = v * (1.0 - s * f);
    let l = v * (1.0 - s * (1.0 - f));
    match i as u8 {
        0 => [v, l, j],
        1 => [k, v, j],
        2 => [j, v, l],
        3 => [j, k, v],
        4 => [l, j, v],
        _ => [v, j, k],
    }
}

/// RGB → HSL: `L = (max + min) / 2`, `S = Δ / (max + min)` for L < ½ else
/// `Δ / (2 − max − min)`, hue in degrees.
pub fn rgb_to_hsl(rgb: [f64; 3]) -> [f64; 3] {
    let (maximum, minimum) = max_min(rgb);
    let delta = maximum - minimum;
    let l = (maximum + minimum) / 2.0;
    let s = if l < 0.5 {
        sdiv(delta, maximum + minimum)
    } else {
        sdiv(delta, 2.0 - maximum - minimum)
    };
    [to_degrees(hue_turns(rgb, maximum, delta)), s, l]
}

/// HSL → RGB (hue in degrees, any value).
pub fn hsl_to_rgb(hsl: [f64; 3]) -> [f64; 3] {
    let [h, s, l] = hsl;
    let (s, l) = (s.clamp(-BOUND, BOUND), l.clamp(-BOUND, BOUND));
    if s == 0.0 {
        return [l, l, l];
    }
    let h = to_turns(h);
    let j = if l < 0.5 {
        l * (1.0 + s)
    } else {
        l + s - s * l
    };
    let i = 2.0 * l - j;
    let channel = |mut vh: f64| {
        if vh < 0.0 {
            vh += 1.0;
        }
        if vh > 1.0 {
            vh -= 1.0;
        }
        if 6.0 * vh < 1.0 {
            i + (j - i) * 6.0 * vh
        } else if 2.0 * vh < 1.0 {
            j
        } else if 3.0 * vh < 2.0 {
            i + (j - i) * (2.0 / 3.0 - vh) * 6.0
        } else {
            i
        }
    };
    [channel(h + 1.0 / 3.0), channel(h), channel(h - 1.0 / 3.0)]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn greys_have_hue_and_saturation_zero() {
        for g in [0.0, 0.5, 1.0, -0.2, 3.0] {
            let hsv = rgb_to_hsv([g; 3]);
            let hsl = rgb_to_hsl([g; 3]);
            assert_eq!((hsv[0], hsv[1]), (0.0, 0.0));
            assert_eq!((hsl[0], hsl[1]), (0.0, 0.0));
        }
    }

    #[test]
    fn primaries() {
        assert_eq!(rgb_to_hsv([1.0, 0.0, 0.0]), [0.0, 1.0, 1.0]);
        assert_eq!(hsv_to_rgb([120.0, 1.0, 1.0]), [0.0, 1.0, 0.0]);
        assert_eq!(hsv_to_rgb([480.0, 1.0, 1.0]), [0.0, 1.0, 0.0]);
        let [h, s, l] = rgb_to_hsl([0.0, 0.0, 1.0]);
        assert!((h - 240.0).abs() < 1e-12 && s == 1.0 && l == 0.5);
    }
}

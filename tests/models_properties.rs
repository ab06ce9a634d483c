//! Property tests of the colour models: round trips, no NaN from finite input,
//! no panic on any input.  Tolerances are stated beside each property.

use prism::adaptation::{ChromaticAdaptationTransform, adapt};
use prism::models::cie_lab::{lab_to_lch, lab_to_xyz, lch_to_lab, xyz_to_lab};
use prism::models::cie_luv::{lch_to_luv, luv_to_lch, luv_to_xyz, xyz_to_luv};
use prism::models::cie_ucs::{uv_prime_to_xy, uv_to_xy, xy_to_uv, xy_to_uv_prime};
use prism::models::cie_xyy::{xy_to_xyz, xyy_to_xyz, xyz_to_xyy};
use prism::models::rgb::cmyk::{cmy_to_cmyk, cmyk_to_cmy, cmyk_to_rgb, rgb_to_cmy, rgb_to_cmyk};
use prism::models::rgb::cylindrical::{hsl_to_rgb, hsv_to_rgb, rgb_to_hsl, rgb_to_hsv};
use prism::models::rgb::{TransferFunction, clip, colourspaces, in_gamut};
use proptest::prelude::*;

mod common;
use common::all_within;

fn unit() -> impl Strategy<Value = [f64; 3]> {
    [0.0..=1.0f64, 0.0..=1.0f64, 0.0..=1.0f64]
}

/// Finite values within the documented no-NaN bound (0 or 1e-30 ≤ |v| ≤ 1e30).
fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        -1e6..1e6f64,
        -2.0..3.0f64,
        -1e30..1e30f64,
        Just(0.0),
        Just(1.0),
        Just(-0.0),
        Just(1e-30),
        Just(1e30),
        Just(-1e30),
    ]
}

/// Reference whites within the documented bound: 0 or 1e-30..1e30 per component.
fn any_white() -> impl Strategy<Value = [f64; 3]> {
    let c = prop_oneof![
        Just(0.0),
        1e-30..1e30f64,
        0.5..1.5f64,
        Just(1e-30),
        Just(1e30)
    ];
    [c.clone(), c.clone(), c]
}

fn finite3() -> impl Strategy<Value = [f64; 3]> {
    [finite(), finite(), finite()]
}

fn any3() -> impl Strategy<Value = [f64; 3]> {
    [any::<f64>(), any::<f64>(), any::<f64>()]
}

/// A plausible white: chromaticity inside the visible gamut, Y = 1.
fn white() -> impl Strategy<Value = [f64; 3]> {
    (0.25..0.45f64, 0.25..0.42f64).prop_map(|(x, y)| xy_to_xyz([x, y]))
}

fn finite_all(v: &[f64]) -> bool {
    v.iter().all(|c| c.is_finite())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 2000, ..ProptestConfig::default() })]

    /// RGB in [0, 1] → HSV / HSL → RGB returns the input within 1e-12.
    #[test]
    fn hsv_hsl_round_trip(rgb in unit()) {
        prop_assert!(all_within(&hsv_to_rgb(rgb_to_hsv(rgb)), &rgb, 1e-12));
        prop_assert!(all_within(&hsl_to_rgb(rgb_to_hsl(rgb)), &rgb, 1e-12));
        let h = rgb_to_hsv(rgb)[0];
        prop_assert!((0.0..360.0).contains(&h));
    }

    /// RGB in [0, 1] → CMY / CMYK → RGB within 1e-12; CMY outside [0, 1] round-trips
    /// through CMYK within 1e-9 unless min(C, M, Y) ≥ 1, where K = 1 and the
    /// definition sets C′ = M′ = Y′ = 0 (the excess over 1 is not representable).
    #[test]
    fn cmy_cmyk_round_trip(rgb in unit(), wide in [-2.0..3.0f64, -2.0..3.0f64, -2.0..3.0f64]) {
        prop_assert!(all_within(&cmyk_to_rgb(rgb_to_cmyk(rgb)), &rgb, 1e-12));
        let cmy = rgb_to_cmy(wide);
        if cmy.iter().fold(f64::INFINITY, |m, &c| m.min(c)) < 1.0 {
            prop_assert!(all_within(&cmyk_to_cmy(cmy_to_cmyk(cmy)), &cmy, 1e-9));
        } else {
            prop_assert_eq!(cmy_to_cmyk(cmy), [0.0, 0.0, 0.0, 1.0]);
        }
    }

    /// XYZ → Lab / Luv → XYZ within 1e-9 (XYZ on the white's Y = 1 scale,
    /// including negative and > 1 values), and Lab/Luv → LCh → Lab/Luv.
    #[test]
    fn lab_luv_round_trip(xyz in [0.0..1.5f64, 0.0..1.5f64, 0.0..1.5f64],
                          neg in [-0.5..0.5f64, -0.5..0.5f64, -0.5..0.5f64],
                          w in white()) {
        for x in [xyz, neg] {
            prop_assert!(all_within(&lab_to_xyz(xyz_to_lab(x, w), w), &x, 1e-9));
            let lab = xyz_to_lab(x, w);
            prop_assert!(all_within(&lch_to_lab(lab_to_lch(lab)), &lab, 1e-9));
        }
        // Luv needs a positive denominator X + 15Y + 3Z to be invertible.
        let luv = xyz_to_luv(xyz, w);
        if xyz[1] > 1e-6 {
            prop_assert!(all_within(&luv_to_xyz(luv, w), &xyz, 1e-9), "{:?} -> {:?}", xyz, luv);
        }
        prop_assert!(all_within(&lch_to_luv(luv_to_lch(luv)), &luv, 1e-9));
    }

    /// Adaptation white A → white B → white A returns the input within 1e-9,
    /// for every transform.
    #[test]
    fn adaptation_round_trip(xyz in [0.0..1.5f64, 0.0..1.5f64, 0.0..1.5f64], a in white(), b in white()) {
        for t in ChromaticAdaptationTransform::ALL {
            let back = adapt(adapt(xyz, a, b, t), b, a, t);
            prop_assert!(all_within(&back, &xyz, 1e-9), "{t:?}");
        }
    }

    /// The prepared adapted matrix gives the two-step result within 1e-12.
    #[test]
    fn prepared_adapted_matrix_matches(xyz in [0.0..1.5f64, 0.0..1.5f64, 0.0..1.5f64], x in 0.3..0.45f64, y in 0.3..0.42f64) {
        for space in colourspaces() {
            for t in ChromaticAdaptationTransform::ALL {
                let m = space.matrix_xyz_to_rgb_adapted([x, y], t);
                let one = prism::math::mul(&m, xyz);
                prop_assert!(all_within(&one, &space.xyz_to_rgb_adapted(xyz, [x, y], t), 1e-12));
            }
        }
    }

    /// Chromaticity round trips: xyY ↔ XYZ, xy ↔ uv ↔ u′v′ (1e-12).
    #[test]
    fn chromaticity_round_trips(x in 0.01..0.8f64, y in 0.01..0.85f64, big_y in 0.0..2.0f64) {
        let xyy = [x, y, big_y];
        if big_y > 0.0 {
            prop_assert!(all_within(&xyz_to_xyy(xyy_to_xyz(xyy)), &xyy, 1e-12));
        }
        prop_assert!(all_within(&uv_to_xy(xy_to_uv([x, y])), &[x, y], 1e-12));
        prop_assert!(all_within(&uv_prime_to_xy(xy_to_uv_prime([x, y])), &[x, y], 1e-12));
    }

    /// Transfer functions round-trip on [−1, 2] (BT.1886 on [0, 2], it clips below black)
    /// within 1e-12; XYZ → encoded RGB → XYZ round-trips within 1e-9 with derived
    /// matrices, and within 2e-4 with the published rounded pairs (sRGB, Adobe
    /// RGB, ProPhoto, ACES2065-1), which are not exact inverses of each other.
    #[test]
    fn transfer_round_trips(v in -1.0..2.0f64, xyz in [0.0..1.0f64, 0.0..1.0f64, 0.0..1.0f64]) {
        for space in colourspaces() {
            let f = space.transfer();
            prop_assert!((f.decode(f.encode(v)) - v).abs() <= 1e-12 * v.abs().max(1.0), "{}", space.name());
            let derived = space.derived();
            let back = derived.encoded_to_xyz(derived.xyz_to_encoded(xyz));
            prop_assert!(all_within(&back, &xyz, 1e-9), "{}", space.name());
            let back = space.encoded_to_xyz(space.xyz_to_encoded(xyz));
            prop_assert!(all_within(&back, &xyz, 2e-4), "{}", space.name());
        }
        let bt1886 = TransferFunction::Bt1886 { l_b: 0.0, l_w: 1.0 };
        let u = v.abs();
        prop_assert!((bt1886.decode(bt1886.encode(u)) - u).abs() <= 1e-12);
    }

    /// No NaN from finite input within the documented bound (components
    /// |v| ≤ 1e30, whites 0 or 1e-30..1e30; see `prism::models`), in every
    /// closed-form model; finite output for moderate input (|v| ≤ 10 and not
    /// within 1e-100 of 0, where e.g. HSV's S = Δ / max legitimately overflows).
    #[test]
    fn no_nan_from_finite_input(v in finite3(), w in white(), wz in any_white()) {
        let no_nan = |x: &[f64]| x.iter().all(|c| !c.is_nan());
        prop_assert!(no_nan(&rgb_to_hsv(v)) && no_nan(&rgb_to_hsl(v)));
        prop_assert!(no_nan(&hsv_to_rgb(v)) && no_nan(&hsl_to_rgb(v)));
        prop_assert!(no_nan(&xyz_to_xyy(v)) && no_nan(&xyy_to_xyz(v)));
        prop_assert!(no_nan(&lab_to_lch(v)) && no_nan(&luv_to_lch(v)));
        prop_assert!(no_nan(&xyz_to_lab(v, wz)) && no_nan(&lab_to_xyz(v, wz)), "{:?} {:?}", v, wz);
        prop_assert!(no_nan(&xyz_to_luv(v, wz)) && no_nan(&luv_to_xyz(v, wz)), "{:?} {:?}", v, wz);
        for t in ChromaticAdaptationTransform::ALL {
            prop_assert!(no_nan(&adapt(v, wz, w, t)), "{t:?} {:?} {:?}", v, wz);
        }
        for space in colourspaces() {
            prop_assert!(no_nan(&space.xyz_to_encoded(v)) && no_nan(&space.encoded_to_xyz(v)));
        }
        let v = v.map(|c| if c.abs() < 1e-100 { 0.0 } else { c.clamp(-10.0, 10.0) });
        prop_assert!(finite_all(&rgb_to_hsv(v)) && finite_all(&rgb_to_hsl(v)));
        prop_assert!(finite_all(&hsv_to_rgb(v)) && finite_all(&hsl_to_rgb(v)));
        prop_assert!(finite_all(&rgb_to_cmy(v)) && finite_all(&cmy_to_rgb_v(v)));
        prop_assert!(finite_all(&xyz_to_xyy(v)) && finite_all(&xyy_to_xyz(v)));
        prop_assert!(finite_all(&xy_to_uv([v[0], v[1]])) && finite_all(&uv_to_xy([v[0], v[1]])));
        prop_assert!(finite_all(&lab_to_lch(v)) && finite_all(&luv_to_lch(v)));
        for t in ChromaticAdaptationTransform::ALL {
            let a = adapt(v, w, xy_to_xyz([0.3127, 0.329]), t);
            prop_assert!(a.iter().all(|x| !x.is_nan()));
        }
        let moderate = v.map(|c| c.clamp(-10.0, 10.0));
        prop_assert!(finite_all(&xyz_to_lab(moderate, w)) && finite_all(&xyz_to_luv(moderate, w)));
        prop_assert!(finite_all(&lab_to_xyz(moderate, w)) && finite_all(&luv_to_xyz(moderate, w)));
        prop_assert!(finite_all(&clip(v)) && in_gamut(clip(v), 0.0));
        for space in colourspaces() {
            prop_assert!(finite_all(&space.xyz_to_encoded(moderate)), "{}", space.name());
            prop_assert!(finite_all(&space.encoded_to_xyz(moderate)), "{}", space.name());
        }
    }

    /// No panic on any input, NaN and ±inf included.
    #[test]
    fn no_panic_on_any_input(v in any3(), k in any::<f64>()) {
        let _ = (rgb_to_hsv(v), rgb_to_hsl(v), hsv_to_rgb(v), hsl_to_rgb(v));
        let _ = (rgb_to_cmyk(v), cmyk_to_rgb([v[0], v[1], v[2], k]));
        let _ = (xyz_to_xyy(v), xyy_to_xyz(v), xyz_to_lab(v, v), lab_to_xyz(v, v));
        let _ = (xyz_to_luv(v, v), luv_to_xyz(v, v), lab_to_lch(v), lch_to_lab(v));
        for t in ChromaticAdaptationTransform::ALL {
            let _ = adapt(v, v, v, t);
        }
        for space in colourspaces() {
            let _ = (space.xyz_to_encoded(v), space.encoded_to_xyz(v), clip(v));
        }
    }
}

fn cmy_to_rgb_v(v: [f64; 3]) -> [f64; 3] {
    prism::models::rgb::cmyk::cmy_to_rgb(v)
}

/// HSV/HSL of greys: hue 0 and saturation 0, never NaN (issue requirement).
#[test]
fn greys_are_hue_zero_saturation_zero() {
    for g in [0.0, 1e-300, 0.25, 1.0, -3.0, 7.5] {
        for hs in [rgb_to_hsv([g; 3]), rgb_to_hsl([g; 3])] {
            assert_eq!([hs[0], hs[1]], [0.0, 0.0], "grey {g}");
        }
    }
}

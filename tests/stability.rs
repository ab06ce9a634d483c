//! Numerical stability and edge cases (issue 8): one test per case, each
//! documenting the behaviour it pins down.
//!
//! Expected numbers come from colour-science 0.4.7 (`tests/reference/`, the
//! generator named beside each use), from a published source (CIE tables,
//! Sharma et al. 2005, the OpenGL 2.1 specification's equation evaluated by
//! hand here) or from an analytic identity; never from prism itself.
//! Measured figures are printed with `eprintln!` (`--nocapture` shows them).

use std::sync::LazyLock;

use glam::{DVec3, DVec4};
use prism::Error;
use prism::colorimetry::{Observer, Tristimulus, TristimulusMethod, emissive_xyz_relative};
use prism::data;
use prism::difference::{DeltaE, delta_e};
use prism::models::cie_lab::xyz_to_lab;
use prism::models::cie_xyy::{D65_XY, xy_to_xyz, xyz_to_xy, xyz_to_xyy};
use prism::models::rgb::cylindrical::{rgb_to_hsl, rgb_to_hsv};
use prism::models::rgb::{self, TransferFunction};
use prism::recovery::{self, Method};
use prism::render::lighting::{
    Face, Light, LightModel, Lighting, MAX_ATTENUATION, Material, light_factors,
};
use prism::spectra::{Interpolation, SampledSpectrum, SpectralShape, read_csv_str};
use prism::temperature::{cie_d, hernandez1999, mccamy1992, ohno2013, robertson1968};
use serde_json::Value;

mod common;
use common::{floats, json};

// ---------------------------------------------------------------------------
// Helpers
// ---------------------------------------------------------------------------

fn shape(start: f64, end: f64, interval: f64) -> SpectralShape {
    SpectralShape::new(start, end, interval).expect("test shape is valid")
}

static XYZ_REF: LazyLock<Value> = LazyLock::new(|| json(include_str!("reference/colour_xyz.json")));
static TEMPERATURE_REF: LazyLock<Value> =
    LazyLock::new(|| json(include_str!("reference/colour_temperature.json")));
static STABILITY_REF: LazyLock<Value> =
    LazyLock::new(|| json(include_str!("reference/colour_stability.json")));

/// An inline SPEC of `colour_xyz.json` (`{"wavelengths", "values",
/// "interpolation": "default"}`) as a spectrum with colour's interpolator.
fn inline_sd(spec: &Value) -> SampledSpectrum {
    let sd = SampledSpectrum::new(floats(&spec["wavelengths"]), floats(&spec["values"]))
        .expect("reference spectrum is valid");
    match spec["interpolation"].as_str() {
        Some("linear") => sd.with_interpolation(Interpolation::Linear),
        _ => sd,
    }
}

fn xyz_case(name: &str) -> &'static Value {
    XYZ_REF["xyz_cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == name)
        .unwrap_or_else(|| panic!("reference case {name}"))
}

fn fl11() -> &'static SampledSpectrum {
    data::illuminant("FL11").expect("FL11 is built in")
}

fn min_of(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

fn ciede2000(a: [f64; 3], b: [f64; 3]) -> f64 {
    delta_e(a, b, DeltaE::default())
}

// ---------------------------------------------------------------------------
// ASTM E308 at intervals it does not define
// ---------------------------------------------------------------------------

/// ASTM E308 is defined for 1, 5, 10 and 20 nm data only. colour-science
/// raises ValueError for 2, 3 and 4 nm and for non-uniform data
/// (`colour_xyz.json` `astm_errors`); prism returns
/// `Error::AstmE308Interval`, whose message lists the defined intervals and
/// names the alternative (the Integration method). The same data integrate
/// fine by Integration.
#[test]
fn astm_e308_at_2_3_and_4_nm_is_an_error_naming_integration() {
    let cases = XYZ_REF["astm_errors"].as_array().unwrap();
    assert_eq!(cases.len(), 4, "2, 3, 4 nm and one non-uniform grid");
    let astm = Tristimulus::new(Observer::Cie1931, None, TristimulusMethod::AstmE308).unwrap();
    let integration =
        Tristimulus::new(Observer::Cie1931, None, TristimulusMethod::Integration).unwrap();
    for case in cases {
        let sd = inline_sd(&case["sd"]);
        let err = astm.xyz(&sd).unwrap_err();
        assert!(
            matches!(err, Error::AstmE308Interval { .. }),
            "{}: {err:?}",
            case["name"]
        );
        let msg = err.to_string();
        assert!(msg.contains("1, 5, 10 or 20 nm"), "{msg}");
        assert!(msg.contains("Integration"), "names the alternative: {msg}");
        let xyz = integration
            .xyz(&sd)
            .expect("Integration takes any sampling");
        assert!(xyz.to_array().iter().all(|v| v.is_finite()));
    }
    // 2 and 3 nm data built here over the practice range, too.
    for interval in [2.0, 3.0] {
        let sd = SampledSpectrum::constant(shape(360.0, 780.0, interval), 0.5).unwrap();
        let msg = astm.xyz(&sd).unwrap_err().to_string();
        assert!(msg.contains("Integration"), "{interval} nm: {msg}");
    }
}

/// 20 nm data with missing ends (400–700 nm: no 360–380 or 720–780 nm
/// bands) go through ASTM E308's 20 → 10 nm interpolation with cubic end
/// padding and the out-of-range weights folded into the end bands; prism
/// matches colour-science's `sd_to_XYZ` on the reference's 400–700 @ 20 nm
/// cases to 1e-6 relative (the reference suite's tolerance). 20 nm data that
/// do not start on a multiple of 10 nm (colour's `astm_offgrid`, which colour
/// realigns to 1 nm and integrates — not E308) are an
/// `Error::AstmE308Grid` naming Integration; two 20 nm samples are too few.
#[test]
fn astm_e308_20_nm_with_missing_ends() {
    for (name, illuminant) in [
        ("sampling/two_gauss/400-700@20/E/2deg/astm", None),
        (
            "sampling/two_gauss/400-700@20/D65/2deg/astm",
            Some(data::illuminant("D65").unwrap()),
        ),
        (
            "sampling/wavy/400-700@20/D65/2deg/astm",
            Some(data::illuminant("D65").unwrap()),
        ),
    ] {
        let case = xyz_case(name);
        let sd = inline_sd(&case["sd"]);
        assert_eq!(sd.range(), (400.0, 700.0), "{name}: ends are missing");
        let t =
            Tristimulus::new(Observer::Cie1931, illuminant, TristimulusMethod::AstmE308).unwrap();
        let got = t.xyz(&sd).unwrap().to_array();
        let want = floats(&case["xyz"]);
        for (g, w) in got.iter().zip(&want) {
            // 1e-6 relative: the tolerance of tests/colour_reference.rs.
            assert!(
                (g - w).abs() <= 1e-6 * w.abs(),
                "{name}: {got:?} vs {want:?}"
            );
        }
    }
    let astm = Tristimulus::new(Observer::Cie1931, None, TristimulusMethod::AstmE308).unwrap();
    let offgrid = XYZ_REF["xyz_cases"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|c| c["group"] == "astm_offgrid" && c["method"] == "ASTM E308")
        .filter(|c| c["name"].as_str().unwrap().contains("@20"))
        .collect::<Vec<_>>();
    assert!(!offgrid.is_empty(), "the reference has off-grid 20 nm data");
    for case in offgrid {
        let err = astm.xyz(&inline_sd(&case["sd"])).unwrap_err();
        assert!(matches!(err, Error::AstmE308Grid { .. }), "{err:?}");
        assert!(err.to_string().contains("Integration"), "{err}");
    }
    let two = SampledSpectrum::new(vec![400.0, 420.0], vec![0.5, 0.5]).unwrap();
    let err = astm.xyz(&two).unwrap_err();
    assert!(err.to_string().contains("ASTM E308"), "{err}");
}

// ---------------------------------------------------------------------------
// Interpolation overshoot on line spectra
// ---------------------------------------------------------------------------

/// Sprague (and the cubic spline) ring on line spectra: FL11 (5 nm, lines
/// at 435, 545, 610 nm) interpolated by Sprague to 1 nm goes negative —
/// colour-science gives min −0.347 at 398 nm with 2 negative samples
/// (`colour_stability.json`, `generate_colour_stability.py`) and prism the
/// same (1e-9 of the peak, the alignment tests' tolerance). Linear
/// interpolation — what the built-in illuminants use — is a convex
/// combination of neighbours, so it stays ≥ 0 (≥ the smallest sample);
/// colour gives 0.09 at 780 nm.
#[test]
fn sprague_goes_negative_on_fl11_and_linear_does_not() {
    let sd = fl11();
    let peak = sd.values().iter().copied().fold(0.0, f64::max);
    let cmfs = shape(360.0, 830.0, 1.0);
    let reference = &STABILITY_REF["fl11_align"];
    let mut report = Vec::new();
    for (name, method) in [
        ("sprague", Interpolation::Sprague),
        ("linear", Interpolation::Linear),
    ] {
        let aligned = sd.align_with(cmfs, method, Default::default()).unwrap();
        let v = aligned.values();
        let min = min_of(v);
        let at = aligned.wavelengths()[v.iter().position(|&x| x == min).unwrap()];
        let negatives = v.iter().filter(|&&x| x < 0.0).count();
        let want = &reference[name];
        // 1e-9 of the peak: the alignment reference tests' tolerance.
        assert!(
            (min - want["min"].as_f64().unwrap()).abs() <= 1e-9 * peak,
            "{name}: min {min} vs colour {}",
            want["min"]
        );
        assert_eq!(at, want["argmin_nm"].as_f64().unwrap(), "{name}");
        assert_eq!(negatives as u64, want["negative_samples"].as_u64().unwrap());
        report.push(format!(
            "{name}: min {min:.6} at {at} nm, {negatives} negative"
        ));
    }
    let sprague = sd
        .align_with(cmfs, Interpolation::Sprague, Default::default())
        .unwrap();
    assert!(min_of(sprague.values()) < 0.0, "Sprague overshoots below 0");
    let linear = sd.align(cmfs).unwrap();
    assert_eq!(
        sd.interpolation(),
        Interpolation::Linear,
        "built-ins are linear"
    );
    assert!(
        min_of(linear.values()) >= min_of(sd.values()),
        "convex combination"
    );
    eprintln!("FL11 5 nm -> 1 nm: {}", report.join("; "));
}

/// A narrow spike (one non-zero 5 nm sample, an LED line narrower than the
/// sampling): Sprague and the not-a-knot spline both undershoot beside it
/// (a polynomial through 0, 0, 1, 0, 0 must turn negative between the
/// zeros, as its derivative at the zero next to the peak is non-zero),
/// linear does not. colour-science's Sprague on its 5 nm FWHM-5 peaks
/// (`colour_xyz.json` `align/spiky/rgb_fwhm5/5nm->1nm/sprague/constant`)
/// has min −0.0673, and prism matches it (1e-9 of the peak).
#[test]
fn sprague_and_spline_undershoot_a_narrow_spike() {
    let grid = shape(500.0, 600.0, 5.0);
    let spike = SampledSpectrum::from_fn(grid, |w| if w == 550.0 { 1.0 } else { 0.0 }).unwrap();
    let fine = shape(500.0, 600.0, 1.0);
    for (method, name) in [
        (Interpolation::Sprague, "Sprague"),
        (Interpolation::CubicSpline, "cubic spline"),
        (Interpolation::Linear, "linear"),
    ] {
        let v = spike.align_with(fine, method, Default::default()).unwrap();
        let min = min_of(v.values());
        eprintln!("single 5 nm spike -> 1 nm, {name}: min {min:.6}");
        if method == Interpolation::Linear {
            assert_eq!(min, 0.0, "linear stays within the samples");
        } else {
            assert!(min < 0.0, "{name} undershoots: {min}");
        }
    }
    let case = XYZ_REF["align_cases"]
        .as_array()
        .unwrap()
        .iter()
        .find(|c| c["name"] == "align/spiky/rgb_fwhm5/5nm->1nm/sprague/constant")
        .expect("reference align case");
    let sd = inline_sd(&case["sd"]);
    let got = sd
        .align_with(
            shape(360.0, 830.0, 1.0),
            Interpolation::Sprague,
            Default::default(),
        )
        .unwrap();
    let want = floats(&case["values"]);
    let peak = want.iter().copied().fold(0.0, f64::max);
    let (gmin, wmin) = (min_of(got.values()), min_of(&want));
    assert!(wmin < 0.0, "colour's Sprague goes negative too: {wmin}");
    // 1e-9 of the peak: the alignment reference tests' tolerance.
    assert!((gmin - wmin).abs() <= 1e-9 * peak, "{gmin} vs {wmin}");
}

// ---------------------------------------------------------------------------
// Coarse sampling of a line spectrum
// ---------------------------------------------------------------------------

/// FL11 linearly aligned to 1 nm is the reference; the same spectrum kept
/// only every 1, 5, 10, 20 nm (then Sprague, colour's default for a new
/// uniform spectrum) loses its lines: ΔE2000 of its colour (Y = 100,
/// CIELAB against D65) to the reference grows with the interval — 0 at
/// 1 nm (the reference itself), then ≈ 0.1, 4.4, 27 — by both ASTM E308 and
/// Integration. prism matches colour-science's ΔE (`colour_stability.json`)
/// to 1e-6 absolute plus 1e-6 relative (XYZ agree to ~1e-14 relative in the
/// reference suite; ΔE amplifies that by at most a few hundred).
#[test]
fn coarse_sampling_of_fl11_error_grows_with_interval() {
    let reference_1nm = fl11().align(shape(360.0, 830.0, 1.0)).unwrap();
    let white = xy_to_xyz(D65_XY);
    let lab = |sd: &SampledSpectrum, method| {
        let xyz = emissive_xyz_relative(sd, Observer::Cie1931, method).unwrap();
        xyz_to_lab(xyz.to_unit_scale(), white)
    };
    let cases = STABILITY_REF["fl11_coarse"]["cases"].as_array().unwrap();
    for (method, name) in [
        (TristimulusMethod::AstmE308, "ASTM E308"),
        (TristimulusMethod::Integration, "Integration"),
    ] {
        let lab_ref = lab(&reference_1nm, method);
        let mut growth = Vec::new();
        for interval in [1usize, 5, 10, 20] {
            let end = if interval == 20 { 820.0 } else { 830.0 };
            let (w, v): (Vec<f64>, Vec<f64>) = reference_1nm
                .wavelengths()
                .iter()
                .zip(reference_1nm.values())
                .filter(|(w, _)| **w <= end && (**w as usize - 360).is_multiple_of(interval))
                .map(|(w, v)| (*w, *v))
                .unzip();
            let coarse = SampledSpectrum::new(w, v).unwrap();
            let de = ciede2000(lab_ref, lab(&coarse, method));
            let want = cases
                .iter()
                .find(|c| c["interval"] == interval && c["method"] == name)
                .unwrap()["delta_e_2000"]
                .as_f64()
                .unwrap();
            assert!(
                (de - want).abs() <= 1e-6 + 1e-6 * want,
                "{name} {interval} nm: ΔE {de} vs colour {want}"
            );
            growth.push(de);
        }
        eprintln!("FL11 {name}: ΔE2000 at 1/5/10/20 nm = {growth:.4?}");
        assert_eq!(growth[0], 0.0, "1 nm is the reference itself");
        for pair in growth.windows(2) {
            assert!(
                pair[1] > pair[0],
                "{name}: error grows with interval: {growth:?}"
            );
        }
    }
}

// ---------------------------------------------------------------------------
// CCT far from the locus and outside each method's range
// ---------------------------------------------------------------------------

fn all_cct(xy: [f64; 2]) -> [(&'static str, Result<f64, Error>); 5] {
    [
        ("Ohno 2013", ohno2013::xy_to_cct_duv(xy).map(|r| r.cct)),
        (
            "Robertson 1968",
            robertson1968::xy_to_cct_duv(xy).map(|r| r.cct),
        ),
        ("McCamy 1992", mccamy1992::xy_to_cct(xy)),
        ("Hernandez 1999", hernandez1999::xy_to_cct(xy)),
        ("CIE D", cie_d::xy_to_cct(xy)),
    ]
}

/// A chromaticity far from the Planckian locus has no correlated colour
/// temperature (CIE 15: |Duv| ≤ 0.05): every method returns
/// `Error::OutOfDomain` with a message naming the method's limit, never a
/// number. Points: a saturated green (0.2, 0.7), a purple (0.35, 0.15), the
/// 1000 K blackbody's chromaticity moved 0.06 off the locus, and the white
/// E moved to Duv −0.08.
#[test]
fn cct_far_from_the_locus_is_an_error_for_every_method() {
    let off = |cct: f64, duv: f64| {
        ohno2013::cct_to_xy(cct, duv).unwrap_or_else(|_| {
            // Beyond Ohno's |Duv| ≤ 0.05: place it along the normal by hand.
            let on = ohno2013::cct_to_uv(cct, 0.0).unwrap();
            let near = ohno2013::cct_to_uv(cct * 1.001, 0.0).unwrap();
            let (du, dv) = (near[0] - on[0], near[1] - on[1]);
            let len = (du * du + dv * dv).sqrt();
            let uv = [on[0] - dv / len * duv, on[1] + du / len * duv];
            prism::models::cie_ucs::uv_to_xy(uv)
        })
    };
    for xy in [
        [0.2, 0.7],
        [0.35, 0.15],
        off(1000.0, 0.06),
        off(5455.0, -0.08),
    ] {
        for (method, r) in all_cct(xy) {
            match r {
                Err(Error::OutOfDomain { .. }) => {}
                other => panic!("{method} at {xy:?}: {other:?}, expected OutOfDomain"),
            }
        }
    }
}

/// Each method's CCT range (documented per module): a blackbody on the
/// locus at 1500 K is below Robertson's 600-mired line (1666.7 K), McCamy's
/// 2000 K, Hernández-Andrés's 3000 K and the daylight locus's 4000 K —
/// errors — and inside Ohno's table (1000 K): 1500 K within 0.1 K; at
/// 200 000 K, beyond Ohno's and Robertson's 100 000 K and McCamy's
/// 12 500 K, only Hernández-Andrés (to 800 000 K) answers. NaN and ±∞ are
/// errors for all.
#[test]
fn cct_outside_each_methods_range_is_an_error() {
    let cold = prism::temperature::planck1900::cct_to_xy(1500.0).unwrap();
    for (method, r) in all_cct(cold) {
        if method == "Ohno 2013" {
            // Ohno 2013 reproduces Planckian positions to ~1e-6 relative
            // (tests/temperature_reference.rs); 0.1 K is loose.
            assert!((r.unwrap() - 1500.0).abs() < 0.1, "{method}");
        } else {
            let e = r.unwrap_err();
            assert!(matches!(e, Error::OutOfDomain { .. }), "{method}: {e:?}");
            assert!(!e.to_string().is_empty());
        }
    }
    let hot = prism::temperature::planck1900::cct_to_xy(200_000.0).unwrap();
    for (method, r) in all_cct(hot) {
        assert_eq!(
            r.is_ok(),
            method == "Hernandez 1999",
            "{method} at 200 000 K: {r:?}"
        );
    }
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        for xy in [[bad, 0.33], [0.33, bad]] {
            for (method, r) in all_cct(xy) {
                assert!(r.is_err(), "{method} at {xy:?}");
            }
        }
    }
}

/// McCamy 1992 vs Ohno 2013 on illuminant A (CIE 1931 xy 0.44758,
/// 0.40745): colour-science gives 2857.131 K (McCamy's cubic) and
/// 2855.490 K, Duv 2.8e-6 (Ohno) (`colour_temperature.json` `named`); prism
/// matches each (1e-9 relative for the closed form, 1e-6 for Ohno's search,
/// the reference suite's tolerances). McCamy is 1.64 K above the Planckian
/// CCT here — inside its documented 0.6 % for 2856–6504 K. The
/// daylight-locus inverse refuses A (colour-science returns 1904 K), and so
/// does Hernández-Andrés (A's Planckian CCT is below its 3000 K;
/// colour-science returns 2790 K).
#[test]
fn mccamy_vs_ohno_on_illuminant_a() {
    let a = TEMPERATURE_REF["named"]
        .as_array()
        .unwrap()
        .iter()
        .find(|n| n["name"] == "A")
        .expect("illuminant A in the reference");
    let xy = floats(&a["xy"]);
    let xy = [xy[0], xy[1]];
    let mccamy = mccamy1992::xy_to_cct(xy).unwrap();
    let want_mccamy = a["mccamy1992"].as_f64().unwrap();
    assert!(
        (mccamy - want_mccamy).abs() <= 1e-9 * want_mccamy,
        "{mccamy}"
    );
    let ohno = ohno2013::xy_to_cct_duv(xy).unwrap();
    let want_ohno = floats(&a["ohno2013"]);
    assert!(
        (ohno.cct - want_ohno[0]).abs() <= 1e-6 * want_ohno[0],
        "{ohno:?}"
    );
    assert!((ohno.duv - want_ohno[1]).abs() <= 1e-8, "{ohno:?}");
    let gap = mccamy - ohno.cct;
    eprintln!(
        "illuminant A: McCamy {mccamy:.3} K, Ohno {:.3} K, gap {gap:.3} K",
        ohno.cct
    );
    assert!(
        gap > 0.0 && gap / ohno.cct < 0.006,
        "within McCamy's documented 0.6 %"
    );
    assert!(
        a["cie_d"].as_f64().unwrap() < 2000.0,
        "colour's daylight inverse: 1904 K"
    );
    assert!(matches!(
        cie_d::xy_to_cct(xy),
        Err(Error::OutOfDomain { .. })
    ));
    assert!(hernandez1999::xy_to_cct(xy).is_err());
}

// ---------------------------------------------------------------------------
// Colour models at their singular points
// ---------------------------------------------------------------------------

/// The hexcone hue (Smith 1978), H = 60° × ((G − B)/Δ mod 6) for max = R,
/// 60° × ((B − R)/Δ + 2) for G, 60° × ((R − G)/Δ + 4) for B: the analytic
/// reference for HSV and HSL hue.
fn hexcone_hue(rgb: [f64; 3]) -> f64 {
    let [r, g, b] = rgb;
    let max = r.max(g).max(b);
    let d = max - r.min(g).min(b);
    let h = if max == r {
        ((g - b) / d).rem_euclid(6.0)
    } else if max == g {
        (b - r) / d + 2.0
    } else {
        (r - g) / d + 4.0
    };
    60.0 * h
}

/// Greys (R = G = B, hue undefined) get hue 0 and saturation 0 in HSV and
/// HSL, also outside [0, 1] (−0.5, 0, 2, 1e30) and at black; value and
/// lightness are the grey level. Out-of-range RGB is not clipped: the hue
/// is the hexcone formula's (Smith 1978) wrapped into [0, 360), S may leave
/// [0, 1] (HSV S = Δ / max, HSL S = Δ / (max + min) or Δ / (2 − max − min)),
/// all finite. Tolerances 1e-12 (a few ulps of these magnitudes).
#[test]
fn hsv_hsl_of_greys_and_out_of_range_rgb() {
    for g in [0.0, 0.5, 1.0, -0.5, 2.0, 1e30, -0.0] {
        assert_eq!(rgb_to_hsv([g; 3]), [0.0, 0.0, g], "HSV of grey {g}");
        let hsl = rgb_to_hsl([g; 3]);
        assert_eq!([hsl[0], hsl[1]], [0.0, 0.0], "HSL of grey {g}");
        assert_eq!(hsl[2], g, "HSL L of grey {g}");
    }
    for rgb in [
        [1.5f64, -0.5, 0.2],
        [-0.2, 0.5, 0.5],
        [2.0, 3.0, -1.0],
        [0.1, -0.3, 1.7],
        [-1.0, -2.0, -3.0],
        [1e20, -1e20, 0.0],
    ] {
        let (max, min) = (
            rgb[0].max(rgb[1]).max(rgb[2]),
            rgb[0].min(rgb[1]).min(rgb[2]),
        );
        let d = max - min;
        let want_h = hexcone_hue(rgb);
        let hsv = rgb_to_hsv(rgb);
        let hsl = rgb_to_hsl(rgb);
        for got in [hsv, hsl] {
            assert!(got.iter().all(|v| v.is_finite()), "{rgb:?}: {got:?}");
            assert!((0.0..360.0).contains(&got[0]), "hue in [0, 360): {got:?}");
            assert!(
                (got[0] - want_h).abs() <= 1e-12 * 360.0,
                "{rgb:?}: {got:?} vs {want_h}"
            );
        }
        let tol = |x: f64| 1e-12 * x.abs().max(1.0);
        assert!(
            (hsv[1] - d / max).abs() <= tol(d / max),
            "HSV S {rgb:?}: {hsv:?}"
        );
        assert_eq!(hsv[2], max);
        let l = (max + min) / 2.0;
        let s = if l < 0.5 {
            d / (max + min)
        } else {
            d / (2.0 - max - min)
        };
        assert!(
            (hsl[1] - s).abs() <= tol(s),
            "HSL S {rgb:?}: {hsl:?} vs {s}"
        );
        assert!((hsl[2] - l).abs() <= tol(l));
    }
}

/// Black's chromaticity is undefined (X + Y + Z = 0): prism gives D65's xy
/// (0.3127, 0.3290; CIE 15:2018 Table 9.1) with Y = 0 — colour-science
/// 0.4.7 returns (0, 0). CIELAB of XYZ = 0 is L = a = b = 0 for any white
/// (f(0) = 16/116, so L = 116 · 16/116 − 16 = 0); a zero white divides by
/// zero, which gives 0 (colour-science's `sdiv`), again black. Exact up to
/// one rounding (1e-12).
#[test]
fn xy_of_black_and_lab_of_zero() {
    assert_eq!(xyz_to_xy([0.0; 3]), [0.3127, 0.3290]);
    assert_eq!(xyz_to_xyy([0.0; 3]), [0.3127, 0.3290, 0.0]);
    assert_eq!(
        xyz_to_xy([-0.0, 0.0, -0.0]),
        [0.3127, 0.3290],
        "signed zeros"
    );
    for white in [xy_to_xyz(D65_XY), [0.964212, 1.0, 0.825188], [0.0; 3]] {
        let lab = xyz_to_lab([0.0; 3], white);
        assert!(lab.iter().all(|v| v.abs() <= 1e-12), "{white:?}: {lab:?}");
    }
    // X + Y + Z = 0 with non-zero components (imaginary colours): finite.
    let xy = xyz_to_xy([1.0, -2.0, 1.0]);
    assert!(xy.iter().all(|v| v.is_finite()), "{xy:?}");
}

fn sharma() -> Vec<(usize, [f64; 3], [f64; 3], f64)> {
    include_str!("reference/sharma2005_ciede2000.csv")
        .lines()
        .filter(|l| !l.starts_with('#') && !l.starts_with("pair"))
        .map(|l| {
            let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
            (f[0] as usize, [f[1], f[2], f[3]], [f[4], f[5], f[6]], f[7])
        })
        .collect()
}

/// CIEDE2000 at the hue discontinuity: Sharma, Wu & Dalal (2005) pairs 9–16
/// straddle it (mean hue across 0°/360° or |Δh| = 180°); prism matches the
/// published ΔE00 to 1e-4 (their 4 decimals) in both orders — the formula
/// is symmetric — and the published jump between pairs 10 and 11
/// (7.1792 → 7.2195, a b* change of 1e-4) is reproduced, not smoothed.
/// Across 0°/360° the mean hue wraps: two colours 0.02° apart astride 0°
/// (mean hue 0°) differ by the mean of the ΔE00 of the pairs 0.02° apart
/// just above and just below 0° (mean hues ±0.02°), to second order in
/// the 3.5e-4 rad offset (≈ 1e-7 relative; 1e-6 asserted) — a mean hue
/// taken as 180° instead would change S_H by ~8 %.
#[test]
fn ciede2000_at_the_hue_discontinuity() {
    let pairs = sharma();
    assert_eq!(pairs.len(), 34);
    for (n, a, b, want) in pairs.into_iter().filter(|p| (9..=16).contains(&p.0)) {
        for got in [ciede2000(a, b), ciede2000(b, a)] {
            // 1e-4: Sharma's table gives 4 decimals.
            assert!((got - want).abs() <= 1e-4, "pair {n}: {got} vs {want}");
        }
    }
    let p = |h: f64| {
        let h = h.to_radians();
        [50.0, 20.0 * h.cos(), 20.0 * h.sin()]
    };
    let across = ciede2000(p(-0.01), p(0.01));
    let around = (ciede2000(p(0.01), p(0.03)) + ciede2000(p(359.97), p(359.99))) / 2.0;
    assert!(
        (across - around).abs() <= 1e-6 * around,
        "{across} vs {around}"
    );
    let at180 = ciede2000(p(179.99), p(180.01));
    assert!(at180.is_finite() && at180 > 0.0 && at180 < 0.1, "{at180}");
}

// ---------------------------------------------------------------------------
// Upsampling out of gamut
// ---------------------------------------------------------------------------

/// RGB outside what a reflectance can be is flagged, never silently
/// returned: for every method the result carries its value range and a
/// finite round-trip ΔE2000, and `upsample_bounded` at ΔE 0.01 refuses it
/// with a message. Cases: > 1 (linear sRGB (1.5, 1.2, 1.1) has Y > 1, and
/// a reflectance ≤ 1 has Y ≤ the white's 1 — so either the spectrum exceeds
/// 1 or the round trip misses), a chromaticity outside the spectral locus
/// (xy (0.02, 0.9): y above the locus's maximum y in the CIE 1931 table, so
/// no non-negative spectrum has it — either the spectrum goes negative or
/// the round trip misses by more than 1) — for these two `upsample_bounded`
/// must fail — and negative RGB (−0.2, 0.5, 0.5), a cyan outside sRGB but
/// inside the object colours: the table lookup of Jakob-Hanika misses it
/// (ΔE ≈ 7.8, flagged), Mallett-Yuksel and Smits go negative (flagged),
/// and `upsample_bounded` either fails or returns a reflectance that
/// reproduces it — checked independently by integrating the spectrum
/// (CIE 1931, D65, Integration, sRGB matrix): within ΔE2000 0.1 (the
/// bound 0.01 plus the difference between the method's own pipeline and
/// this one).
#[test]
fn upsampling_out_of_gamut_is_flagged_with_its_round_trip_error() {
    let srgb = rgb::colourspace("srgb").unwrap();
    let cmfs = Observer::Cie1931.cmfs();
    let locus_y_max = (0..cmfs.x_bar().len())
        .map(|i| {
            let (x, y, z) = (cmfs.x_bar()[i], cmfs.y_bar()[i], cmfs.z_bar()[i]);
            y / (x + y + z)
        })
        .fold(0.0, f64::max);
    assert!(
        0.9 > locus_y_max,
        "(0.02, 0.9) is outside the locus ({locus_y_max})"
    );
    let xyz = xy_to_xyz([0.02, 0.9]).map(|v| v * 0.3);
    let outside_locus = srgb.xyz_to_rgb(xyz);
    let s = shape(380.0, 780.0, 5.0);
    for method in Method::ALL {
        for (what, rgb) in [
            ("> 1", [1.5, 1.2, 1.1]),
            ("outside the locus", outside_locus),
            ("negative", [-0.2, 0.5, 0.5]),
        ] {
            let r = recovery::upsample(rgb, method, s).unwrap();
            assert!(
                r.delta_e_2000.is_finite() && r.delta_e_2000 >= 0.0,
                "{method} {what}"
            );
            assert!(r.min.is_finite() && r.max.is_finite());
            eprintln!(
                "{method} {what} {rgb:.3?}: range [{:.3}, {:.3}], round-trip ΔE2000 {:.4}",
                r.min, r.max, r.delta_e_2000
            );
            let flagged = !r.is_reflectance() || r.delta_e_2000 > 0.01;
            assert!(
                flagged,
                "{method} {what}: an impossible or out-of-sRGB colour is flagged"
            );
            match what {
                "> 1" => assert!(!r.is_reflectance() || r.delta_e_2000 > 0.01, "{method}"),
                "outside the locus" => {
                    assert!(!r.is_non_negative() || r.delta_e_2000 > 1.0, "{method}")
                }
                _ => {}
            }
            match recovery::upsample_bounded(rgb, method, s, 0.01) {
                Err(e) => assert!(!e.to_string().is_empty(), "{method} {what}"),
                Ok(b) => {
                    assert_eq!(what, "negative", "{method}: {what} cannot be reproduced");
                    assert!(
                        b.is_reflectance() && b.delta_e_2000 <= 0.01,
                        "{method}: {b:?}"
                    );
                    let de = independent_delta_e(rgb, &b.spectrum);
                    eprintln!("{method} {what}: bounded refit, independent ΔE2000 {de:.4}");
                    assert!(de <= 0.1, "{method}: independent round trip {de}");
                }
            }
        }
    }
}

/// ΔE2000 between linear sRGB `rgb` and the reflectance `sd` under D65
/// (CIE 1931, Integration), both in CIELAB against the sRGB white.
fn independent_delta_e(rgb: [f64; 3], sd: &SampledSpectrum) -> f64 {
    let srgb = rgb::colourspace("srgb").unwrap();
    let d65 = data::illuminant("D65").unwrap();
    let t = Tristimulus::new(Observer::Cie1931, Some(d65), TristimulusMethod::Integration).unwrap();
    let xyz = t.xyz(sd).unwrap().to_unit_scale();
    let white = srgb.white_xyz();
    ciede2000(
        xyz_to_lab(srgb.rgb_to_xyz(rgb), white),
        xyz_to_lab(xyz, white),
    )
}

// ---------------------------------------------------------------------------
// Lighting edge cases (GL 2.1 §2.14.1 evaluated by hand)
// ---------------------------------------------------------------------------

fn grey(v: f64) -> [f64; 3] {
    [v; 3]
}

fn one_light(light: Light<[f64; 3]>, material: Material<[f64; 3]>) -> Lighting<[f64; 3]> {
    let model = LightModel {
        ambient: grey(0.0),
        local_viewer: false,
        two_sided: false,
    };
    Lighting::new(
        &[light],
        model,
        material.clone(),
        material,
        &glam::DMat4::IDENTITY,
    )
    .expect("valid lighting")
}

fn white_light(position: DVec4) -> Light<[f64; 3]> {
    let mut l = Light::with_colours(grey(0.25), grey(1.0), grey(1.0));
    l.position = position;
    l
}

fn material(shininess: f64) -> Material<[f64; 3]> {
    Material::uniform(1.0, 0.5, 0.5, 0.0, shininess, grey(0.0))
}

/// The GL 2.1 sum for one light with scalar (grey) colours: ambient 0.25 ×
/// a_m 1, diffuse 1 × d_m 0.5, specular 1 × s_m 0.5, no emission and no
/// scene ambient: c = att·spot·(0.25 + 0.5·N⊙L + 0.5·f·(N⊙H)^s).
fn gl(att_spot: f64, n_dot_l: f64, n_dot_h: f64, s: f64) -> f64 {
    let f = if n_dot_l > 0.0 { 1.0 } else { 0.0 };
    let spec = if f == 0.0 {
        0.0
    } else {
        n_dot_h.max(0.0).powf(s)
    };
    att_spot * (0.25 + 0.5 * n_dot_l.max(0.0) + 0.5 * spec)
}

fn assert_grey(c: [f64; 3], want: f64, what: &str) {
    for v in c {
        // 1e-12: a handful of roundings of numbers ≤ 1.
        assert!(
            v.is_finite() && (v - want).abs() <= 1e-12,
            "{what}: {c:?} vs {want}"
        );
    }
}

/// Shininess 0 and 128 at N·H = 0 and at a known angle. GL: f·(N⊙H)^s with
/// 0⁰ = 1, so shininess 0 gives the full specular even where N·H = 0
/// (N = (1, 0, −1)/√2, L = +x, V = +z: H ⊥ N while N·L = 1/√2 > 0), and
/// shininess 128 gives 0 there; at N = z, L at 60° from N (H at 30°),
/// (cos 30°)^128 = (3/4)^64 (analytic). Directional light, att = spot = 1.
#[test]
fn lighting_shininess_0_and_128() {
    let n = DVec3::new(1.0, 0.0, -1.0).normalize();
    let light = white_light(DVec4::new(1.0, 0.0, 0.0, 0.0));
    let n_dot_l = std::f64::consts::FRAC_1_SQRT_2;
    for s in [0.0, 128.0] {
        let c = one_light(light.clone(), material(s)).shade(DVec3::ZERO, n, Face::Front);
        let want = gl(1.0, n_dot_l, 0.0, s);
        assert_grey(c, want, &format!("N·H = 0, shininess {s}"));
    }
    assert_grey(
        one_light(light.clone(), material(0.0)).shade(DVec3::ZERO, n, Face::Front),
        0.25 + 0.5 * n_dot_l + 0.5,
        "0⁰ = 1",
    );
    let l60 = DVec4::new(3f64.sqrt() / 2.0, 0.0, 0.5, 0.0);
    let c = one_light(white_light(l60), material(128.0)).shade(DVec3::ZERO, DVec3::Z, Face::Front);
    let want = 0.25 + 0.5 * 0.5 + 0.5 * 0.75f64.powi(64);
    assert!((c[0] - want).abs() <= 1e-12, "{c:?} vs {want}");
}

/// N·L = 0 exactly (light along +x, normal +z): no diffuse and f = 0, so no
/// specular even at shininess 0 (where (N⊙H)^0 would be 1); the ambient
/// term alone: c = 0.25. Also for a grazing-from-behind light (N·L < 0).
#[test]
fn lighting_n_dot_l_zero() {
    for (x, z) in [(1.0, 0.0), (1.0, -0.5)] {
        let light = white_light(DVec4::new(x, 0.0, z, 0.0));
        for s in [0.0, 1.0, 128.0] {
            let c = one_light(light.clone(), material(s)).shade(DVec3::ZERO, DVec3::Z, Face::Front);
            assert_grey(c, 0.25, &format!("N·L ≤ 0, s = {s}"));
        }
    }
}

/// A positional light at the surface point itself (d = 0): the direction
/// L is undefined; prism takes L = 0, so N⊙L = 0, f = 0 — ambient only,
/// attenuated by 1 / k_c (k_c = 2 → 0.125). With k_c = 0 the GL
/// attenuation 1 / (0 + k_l·0 + k_q·0) is 1/0: prism's documented choice is
/// no light (0), finite; a tiny k_c = 1e-30 is capped at
/// `MAX_ATTENUATION` (1e12) rather than overflowing the sum.
#[test]
fn lighting_light_at_the_surface_point() {
    let p = DVec3::new(1.0, 2.0, -3.0);
    let mut light = white_light(DVec4::new(1.0, 2.0, -3.0, 1.0));
    light.attenuation = [2.0, 1.0, 1.0];
    let c = one_light(light.clone(), material(0.0)).shade(p, DVec3::Z, Face::Front);
    assert_grey(c, gl(0.5, 0.0, 0.0, 0.0), "d = 0, k_c = 2");
    light.attenuation = [0.0, 1.0, 1.0];
    let c = one_light(light.clone(), material(0.0)).shade(p, DVec3::Z, Face::Front);
    assert_grey(c, 0.0, "d = 0, k_c = 0");
    light.attenuation = [1e-30, 0.0, 0.0];
    let f = light_factors(&light, p, DVec3::Z, 0.0, false);
    assert_eq!(f.ambient, MAX_ATTENUATION, "capped, finite");
    assert_eq!((f.diffuse, f.specular), (0.0, 0.0));
}

/// A zero-length normal (degenerate triangle, zero scale): N⊙L = N⊙H = 0,
/// so only the attenuated ambient term, for directional, positional and
/// local-viewer set-ups; finite.
#[test]
fn lighting_zero_length_normal() {
    for position in [
        DVec4::new(0.0, 0.0, 1.0, 0.0),
        DVec4::new(0.0, 3.0, 4.0, 1.0),
    ] {
        let mut light = white_light(position);
        light.attenuation = [0.5, 0.0, 0.0];
        for local_viewer in [false, true] {
            let f = light_factors(&light, DVec3::ZERO, DVec3::ZERO, 0.0, local_viewer);
            // GL: att = 1 for w = 0, 1 / k_c = 2 for a positional light.
            let att = if position.w == 0.0 { 1.0 } else { 2.0 };
            assert_eq!(f.ambient, att, "{position:?}");
            assert_eq!((f.diffuse, f.specular), (0.0, 0.0), "{position:?}");
        }
    }
}

/// Spot cutoff edges. GL: spot = (−L·D)^e when −L·D ≥ cos(cutoff), else 0
/// (Mesa compares strictly; the difference is one point of measure zero).
/// Cutoff 30°, exponent 8: a point 29.99° off the axis gets cos(29.99°)^8,
/// one at 30.01° gets 0 (no light at all, ambient included). Cutoff 0
/// lights only the axis (cos = 1 → spot 1). Cutoff 90 lights the half
/// space: 89.99° gets cos(89.99°)^e (tiny, > 0 for e = 1, finite for
/// e = 128), and exactly 90° (−L·D = 0) gets nothing. Hand-evaluated with
/// `gl`, tolerance 1e-12.
#[test]
fn lighting_spot_cutoff_edges() {
    let spot = |cutoff: f64, exponent: f64| {
        let mut l = white_light(DVec4::new(0.0, 0.0, 0.0, 1.0));
        l.spot_direction = DVec3::new(0.0, 0.0, -1.0);
        l.spot_cutoff = cutoff;
        l.spot_exponent = exponent;
        l
    };
    // A point at angle θ from the spot axis, distance 1, normal facing the
    // light: N·L = 1, H = normalize(L + z).
    let shade_at = |light: &Light<[f64; 3]>, theta_deg: f64| {
        let t = theta_deg.to_radians();
        let p = DVec3::new(t.sin(), 0.0, -t.cos());
        let n = -p;
        (
            one_light(light.clone(), material(1.0)).shade(p, n, Face::Front),
            p,
            n,
        )
    };
    let expect = |p: DVec3, n: DVec3, spot: f64| {
        let l = -p;
        let h = (l + DVec3::Z).normalize();
        gl(spot, n.dot(l), n.dot(h), 1.0)
    };
    let l = spot(30.0, 8.0);
    let (c, p, n) = shade_at(&l, 29.99);
    assert_grey(
        c,
        expect(p, n, 29.99f64.to_radians().cos().powi(8)),
        "inside 30°",
    );
    let (c, _, _) = shade_at(&l, 30.01);
    assert_grey(c, 0.0, "outside 30°: no light, ambient included");
    let (c, p, n) = shade_at(&spot(0.0, 5.0), 0.0);
    assert_grey(c, expect(p, n, 1.0), "cutoff 0 on the axis");
    let (c, _, _) = shade_at(&spot(0.0, 5.0), 0.01);
    assert_grey(c, 0.0, "cutoff 0 off the axis");
    for e in [1.0, 128.0] {
        let (c, p, n) = shade_at(&spot(90.0, e), 89.99);
        assert_grey(
            c,
            expect(p, n, 89.99f64.to_radians().cos().powf(e)),
            "inside 90°",
        );
        if e == 1.0 {
            assert!(c[0] > 0.0);
        }
    }
    // Exactly 90°: −L·D = 0 < cos(90°) = 6.1e-17 in f64.
    let light = spot(90.0, 1.0);
    let f = light_factors(
        &light,
        DVec3::new(1.0, 0.0, 0.0),
        DVec3::X * -1.0,
        1.0,
        false,
    );
    assert_eq!(f.ambient, 0.0, "on the 90° cone");
}

/// Attenuation to 0: at distance 1e200 with k_q = 1 the denominator
/// overflows to ∞, so att = 1/∞ = 0 (no NaN from ∞·0); with every k = 0
/// the denominator is 0 and the light is off (documented); a light at
/// 1e300 with w = 1e-300 has its position overflow to ∞ — finite (0) too.
/// Unattenuated at d = 1e200 the direction is still exact (+z): full light.
#[test]
fn lighting_attenuation_to_zero_is_finite() {
    let far = DVec4::new(0.0, 0.0, 1e200, 1.0);
    for (atten, want) in [
        ([0.0, 0.0, 1.0], 0.0),
        ([1.0, 1.0, 1.0], 0.0),
        ([0.0, 0.0, 0.0], 0.0),
        ([1.0, 0.0, 0.0], gl(1.0, 1.0, 1.0, 1.0)),
    ] {
        let mut light = white_light(far);
        light.attenuation = atten;
        let c = one_light(light, material(1.0)).shade(DVec3::ZERO, DVec3::Z, Face::Front);
        assert_grey(c, want, &format!("d = 1e200, k = {atten:?}"));
    }
    let mut light = white_light(DVec4::new(0.0, 0.0, 1e300, 1e-300));
    light.attenuation = [0.0, 1.0, 0.0];
    let c = one_light(light, material(1.0)).shade(DVec3::ZERO, DVec3::Z, Face::Front);
    assert!(c.iter().all(|v| v.is_finite()), "{c:?}");
}

// ---------------------------------------------------------------------------
// NaN and ±∞ in inputs
// ---------------------------------------------------------------------------

const NON_FINITE: [f64; 3] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];

/// Spectra: a NaN or ±∞ wavelength or value anywhere is an error naming
/// its index (and "finite"); shapes with a non-finite start, end or
/// interval are errors; constructors built on them (blackbody, D-series,
/// Tristimulus with a non-finite k) refuse too.
#[test]
fn non_finite_spectra_are_errors() {
    for bad in NON_FINITE {
        for i in 0..3 {
            let mut w = vec![400.0, 500.0, 600.0];
            w[i] = bad;
            let e = SampledSpectrum::new(w, vec![1.0; 3]).unwrap_err();
            assert!(
                matches!(e, Error::NonFiniteWavelength { index, .. } if index == i),
                "{e:?}"
            );
            let mut v = vec![1.0; 3];
            v[i] = bad;
            let e = SampledSpectrum::new(vec![400.0, 500.0, 600.0], v).unwrap_err();
            assert!(
                matches!(e, Error::NonFiniteValue { index, .. } if index == i),
                "{e:?}"
            );
            assert!(e.to_string().contains("finite"), "{e}");
        }
        assert!(SpectralShape::new(bad, 700.0, 5.0).is_err());
        assert!(SpectralShape::new(400.0, bad, 5.0).is_err());
        assert!(SpectralShape::new(400.0, 700.0, bad).is_err());
        assert!(
            prism::colorimetry::blackbody::sd_blackbody(bad, shape(400.0, 700.0, 5.0)).is_err()
        );
        assert!(prism::temperature::cie_d::sd_from_cct(bad).is_err());
        assert!(prism::colorimetry::illuminants::sd_cie_illuminant_d_series([bad, 0.33]).is_err());
        let t = Tristimulus::new(Observer::Cie1931, None, TristimulusMethod::Integration).unwrap();
        let sd = SampledSpectrum::constant(shape(400.0, 700.0, 5.0), 1.0).unwrap();
        assert!(t.xyz_with_k(&sd, bad).is_err());
        assert!(
            t.weights_with_k(sd.wavelengths(), Interpolation::Auto, bad)
                .is_err()
        );
    }
}

/// The CSV reader: `nan`, `NaN`, `inf`, `-inf`, `infinity` (which Rust's
/// float parser accepts) in a wavelength or a value column are
/// `Error::Csv` with the 1-based line of the offending row; a number that
/// overflows f64 (1e999 parses as ∞) likewise.
#[test]
fn non_finite_csv_fields_are_errors_with_their_line() {
    for bad in [
        "nan",
        "NaN",
        "inf",
        "-inf",
        "infinity",
        "-Infinity",
        "1e999",
        "-1e999",
    ] {
        for text in [
            format!("wavelength,a\n400,1\n{bad},2\n600,3\n"),
            format!("wavelength,a\n400,1\n500,{bad}\n600,3\n"),
        ] {
            let e = read_csv_str(&text).unwrap_err();
            assert!(matches!(e, Error::Csv { line: 3, .. }), "{bad}: {e:?}");
            assert!(e.to_string().contains("finite"), "{e}");
        }
    }
}

/// Models that return `Result` refuse non-finite parameters: every CCT
/// method (tested above), the CCT → chromaticity directions, the transfer
/// function constructors, colourspaces from non-finite primaries or
/// whitepoint (and the normalised primary matrix itself), dominant
/// wavelength and purity, and recovery from a non-finite RGB.
#[test]
fn non_finite_model_parameters_are_errors() {
    let srgb = rgb::colourspace("srgb").unwrap();
    for bad in NON_FINITE {
        assert!(cie_d::cct_to_xy(bad).is_err());
        assert!(ohno2013::cct_to_xy(bad, 0.0).is_err());
        assert!(ohno2013::cct_to_xy(5000.0, bad).is_err());
        assert!(robertson1968::cct_to_xy(bad, 0.0).is_err());
        assert!(prism::temperature::planck1900::cct_to_xy(bad).is_err());
        assert!(TransferFunction::gamma(bad).is_err());
        assert!(TransferFunction::bt1886(bad, 1.0).is_err());
        assert!(TransferFunction::bt1886(0.0, bad).is_err());
        let p = srgb.primaries();
        let mut primaries = p;
        primaries[1][0] = bad;
        let tf = srgb.transfer();
        assert!(rgb::RgbColourspace::new("x", primaries, D65_XY, "D65", tf).is_err());
        assert!(rgb::RgbColourspace::new("x", p, [bad, 0.33], "?", tf).is_err());
        assert!(rgb::normalised_primary_matrix(primaries, D65_XY).is_err());
        assert!(rgb::normalised_primary_matrix(p, [0.3127, bad]).is_err());
        for xy in [[bad, 0.3], [0.3, bad]] {
            use prism::colorimetry::dominant::*;
            assert!(dominant_wavelength(xy, D65_XY, Observer::Cie1931).is_err());
            assert!(dominant_wavelength(D65_XY, xy, Observer::Cie1931).is_err());
            assert!(complementary_wavelength(xy, D65_XY, Observer::Cie1931).is_err());
            assert!(excitation_purity(xy, D65_XY, Observer::Cie1931).is_err());
            assert!(colorimetric_purity(xy, D65_XY, Observer::Cie1931).is_err());
        }
        for method in Method::ALL {
            let e = recovery::upsample([0.5, bad, 0.5], method, shape(380.0, 780.0, 5.0));
            assert!(e.unwrap_err().to_string().contains("finite"));
        }
    }
}

type LightEdit = Box<dyn Fn(&mut Light<[f64; 3]>)>;

/// Lighting parameters: a NaN or ±∞ in a light's position, spot direction,
/// exponent, cutoff or attenuation, a material's shininess or any colour is
/// an error from `Lighting::new`, not a NaN pixel.
#[test]
fn non_finite_lighting_parameters_are_errors() {
    let build = |light: Light<[f64; 3]>, m: Material<[f64; 3]>| {
        Lighting::new(
            &[light],
            LightModel::default(),
            m.clone(),
            m,
            &glam::DMat4::IDENTITY,
        )
    };
    for bad in NON_FINITE {
        let edits: Vec<LightEdit> = vec![
            Box::new(move |l| l.position.x = bad),
            Box::new(move |l| l.position.w = bad),
            Box::new(move |l| l.spot_direction.y = bad),
            Box::new(move |l| l.spot_exponent = bad),
            Box::new(move |l| l.spot_cutoff = bad),
            Box::new(move |l| l.attenuation[0] = bad),
            Box::new(move |l| l.attenuation[2] = bad),
            Box::new(move |l| l.diffuse[1] = bad),
            Box::new(move |l| l.ambient[0] = bad),
        ];
        for edit in &edits {
            let mut l = Light::gl_default(0);
            edit(&mut l);
            let e = build(l, Material::default()).unwrap_err();
            assert!(!e.to_string().is_empty());
        }
        let m = Material {
            shininess: bad,
            ..Material::default()
        };
        assert!(build(Light::gl_default(0), m).is_err());
        let mut m = Material::default();
        m.emission[2] = bad;
        assert!(build(Light::gl_default(0), m).is_err());
    }
}

/// The scene reader: JSON has no NaN or ∞ literal (`NaN`, `Infinity` are
/// syntax errors) and a number beyond f64 (1e999) is out of range — both
/// rejected with a path and a message; a finite-but-huge colour in a
/// spectrum slot (1e308 × scale 10) is rejected where it would overflow.
#[test]
fn non_finite_scene_numbers_are_errors() {
    let scene = |light_x: &str| {
        format!(
            r#"{{"image": {{"width": 4, "height": 4}},
                "camera": {{"eye": [0, 0, 5], "center": [0, 0, 0],
                           "perspective": {{"fovy": 50, "near": 0.1, "far": 50}}}},
                "lights": [{{"position": [{light_x}, 0, 1, 0]}}]}}"#
        )
    };
    let dir = std::path::Path::new(".");
    assert!(prism::render::scene::Scene::from_json(&scene("0"), dir).is_ok());
    for bad in [
        "NaN",
        "nan",
        "Infinity",
        "-Infinity",
        "inf",
        "1e999",
        "-1e999",
    ] {
        let e = prism::render::scene::Scene::from_json(&scene(bad), dir).unwrap_err();
        assert!(!e.path.is_empty() && !e.message.is_empty(), "{bad}: {e}");
    }
}

// ---------------------------------------------------------------------------
// f32 vs f64 accumulation
// ---------------------------------------------------------------------------

/// A smooth positive reflectance-like test function on 360–830 nm.
fn test_spectrum(k: usize) -> impl Fn(f64) -> f64 {
    move |w: f64| {
        let c = 400.0 + 37.0 * k as f64;
        0.05 + 0.9 * (-((w - c) / 60.0).powi(2)).exp() + 0.02 * (w / 17.0 + k as f64).sin()
    }
}

/// The tristimulus batch with f32 storage (`apply_batch::<f32>`, sums in
/// f64) against f64 storage, 471 samples (360–830 nm at 1 nm), CIE 1931,
/// D65, Integration. Storing each value in f32 rounds it by ≤ 2⁻²⁴
/// relative; the weights and sums stay f64, so the XYZ error is bounded by
/// 2⁻²⁴ · Σ|w r| / |Σ w r| (+ the f64 sum's own ~1e-15): asserted per
/// component, measured worst printed.
#[test]
fn tristimulus_batch_f32_storage_error_at_1nm() {
    let d65 = data::illuminant("D65").unwrap();
    let t = Tristimulus::new(Observer::Cie1931, Some(d65), TristimulusMethod::Integration).unwrap();
    let grid = shape(360.0, 830.0, 1.0);
    assert_eq!(grid.len(), 471);
    let w = t.weights(&grid.wavelengths(), Interpolation::Auto).unwrap();
    let spectra: Vec<Vec<f64>> = (0..12)
        .map(|k| {
            grid.wavelengths()
                .into_iter()
                .map(test_spectrum(k))
                .collect()
        })
        .collect();
    let f64s: Vec<f64> = spectra.concat();
    let f32s: Vec<f32> = f64s.iter().map(|&v| v as f32).collect();
    let (a, b) = (w.apply_batch(&f64s).unwrap(), w.apply_batch(&f32s).unwrap());
    let mut worst = 0.0f64;
    for (k, r) in spectra.iter().enumerate() {
        for c in 0..3 {
            let (x64, x32) = (a[k].to_array()[c], b[k].to_array()[c]);
            let abs: f64 = w.components()[c]
                .iter()
                .zip(r)
                .map(|(w, r)| (w * r).abs())
                .sum();
            let bound = 2f64.powi(-24) * abs / x64.abs() + 1e-14;
            let rel = (x32 - x64).abs() / x64.abs();
            worst = worst.max(rel);
            assert!(
                rel <= bound,
                "spectrum {k} component {c}: {rel:e} > {bound:e}"
            );
        }
    }
    eprintln!("tristimulus batch, f32 storage vs f64, 471 samples: worst relative {worst:.3e}");
}

/// The render kernel (`render::kernel::shade_tile`: f32 storage, f32
/// arithmetic, four accumulator sets of ~118 wavelengths each, at the
/// run-time SIMD level) against the same sum formed entirely in f64 (f64
/// wavelengths, sigmoid, lights and CMF weights; only the table's f32
/// coefficients shared), 471 wavelengths 360–830 nm at 1 nm, D65 and
/// illuminant A as two lights, CIE 1931 weights, eight Jakob-Hanika
/// reflectances. All terms are ≥ 0, so the error is bounded by the number
/// of roundings on the longest chain, ≈ (118 additions + ~10 in products,
/// t and the sigmoid) × 2⁻²⁴ ≈ 7.6e-6 relative: asserted ≤ 1e-5, the
/// measured worst printed. Also against `shade_tile_scalar`, the f64-sum
/// reference on f32 inputs the kernel tests use.
#[test]
fn render_kernel_f32_vs_f64_accumulation_at_1nm() {
    use prism::recovery::jakob2019::{Jakob2019, LAMBDA_MAX, LAMBDA_MIN, normalised_wavelengths};
    use prism::render::kernel::{LANES, SpectralLights, Tile, shade_tile, shade_tile_scalar};
    let grid = shape(360.0, 830.0, 1.0);
    let nm = grid.wavelengths();
    let n = nm.len();
    assert_eq!(n, 471);
    let lights64: Vec<Vec<f64>> = ["D65", "A"]
        .iter()
        .map(|name| {
            let sd = data::illuminant(name).unwrap().align(grid).unwrap();
            let peak = sd.values().iter().copied().fold(0.0, f64::max);
            sd.values().iter().map(|v| v / peak).collect()
        })
        .collect();
    let cmfs = Observer::Cie1931.cmfs();
    let norm: f64 = cmfs.y_bar().iter().sum();
    let weights64: Vec<[f64; 3]> = (0..n)
        .map(|i| {
            [
                cmfs.x_bar()[i] / norm,
                cmfs.y_bar()[i] / norm,
                cmfs.z_bar()[i] / norm,
            ]
        })
        .collect();
    let table = Jakob2019::srgb().table();
    let rgbs: [[f32; 3]; LANES] = [
        [0.8, 0.1, 0.1],
        [0.1, 0.8, 0.1],
        [0.1, 0.1, 0.8],
        [0.5, 0.5, 0.5],
        [0.9, 0.9, 0.2],
        [0.02, 0.03, 0.05],
        [0.99, 0.98, 0.97],
        [0.3, 0.6, 0.9],
    ];
    let coeffs: Vec<[f32; 3]> = rgbs.iter().map(|&c| table.lookup_f32(c)).collect();
    let factors = vec![[0.7f32; LANES], [0.4f32; LANES]];
    let tile = Tile {
        a: std::array::from_fn(|p| coeffs[p][0]),
        b: std::array::from_fn(|p| coeffs[p][1]),
        c: std::array::from_fn(|p| coeffs[p][2]),
        factors: factors.clone(),
    };
    let nm32: Vec<f32> = nm.iter().map(|&v| v as f32).collect();
    let lights32: Vec<Vec<f32>> = lights64
        .iter()
        .map(|l| l.iter().map(|&v| v as f32).collect())
        .collect();
    let weights32: Vec<[f32; 3]> = weights64.iter().map(|w| w.map(|v| v as f32)).collect();
    let lights = SpectralLights::new(normalised_wavelengths(&nm32), &lights32, weights32).unwrap();
    let got = shade_tile(&lights, &tile).unwrap();
    let scalar = shade_tile_scalar(&lights, &tile).unwrap();
    let sigmoid = |x: f64| 0.5 + x / (2.0 * (1.0 + x * x).sqrt());
    let (mut worst, mut worst_scalar) = (0.0f64, 0.0f64);
    for p in 0..LANES {
        let [a, b, c] = [tile.a[p], tile.b[p], tile.c[p]].map(f64::from);
        let mut want = [0.0f64; 3];
        for k in 0..n {
            let t = (nm[k] - LAMBDA_MIN) / (LAMBDA_MAX - LAMBDA_MIN);
            let r = sigmoid((a * t + b) * t + c);
            let e: f64 = (0..2)
                .map(|i| f64::from(factors[i][p]) * lights64[i][k])
                .sum();
            for ch in 0..3 {
                want[ch] += weights64[k][ch] * r * e;
            }
        }
        for ch in 0..3 {
            let rel = (f64::from(got[p][ch]) - want[ch]).abs() / want[ch];
            worst = worst.max(rel);
            let rel_s = (f64::from(scalar[p][ch]) - want[ch]).abs() / want[ch];
            worst_scalar = worst_scalar.max(rel_s);
            // ≈ 128 roundings of 2⁻²⁴ on non-negative terms: 7.6e-6.
            assert!(
                rel <= 1e-5,
                "pixel {p} ({:?}) channel {ch}: {rel:e}",
                rgbs[p]
            );
        }
    }
    eprintln!(
        "render kernel at {:?}, 471 wavelengths: f32 vs f64 worst relative {worst:.3e} \
         (f64-sum scalar reference on f32 inputs: {worst_scalar:.3e})",
        prism::simd::level()
    );
}

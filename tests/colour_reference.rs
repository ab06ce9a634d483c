//! Cross-check against colour-science 0.4.7.
//!
//! Every expected number here was computed by colour-science and committed in
//! `tests/reference/colour_xyz.json` by `tests/reference/generate_colour.py`
//! (see `tests/reference/README.md`); none comes from prism.

use prism::Error;
use prism::colorimetry::astm_e308::{adjust_weighting_factors, tristimulus_weighting_factors};
use prism::colorimetry::blackbody::sd_blackbody;
use prism::colorimetry::illuminants::{sd_cie_illuminant_d_series, sd_cie_standard_illuminant_a};
use prism::colorimetry::{Observer, Tristimulus, TristimulusMethod};
use prism::data;
use prism::spectra::{Extrapolation, Interpolation, SampledSpectrum, SpectralShape};
use prism::temperature::cie_d::{self, sd_from_cct};
use serde_json::Value;
use std::sync::OnceLock;

mod common;
use common::{floats, json};

fn reference() -> &'static Value {
    static CELL: OnceLock<Value> = OnceLock::new();
    CELL.get_or_init(|| json(include_str!("reference/colour_xyz.json")))
}

fn shape(v: &Value) -> SpectralShape {
    let s = floats(v);
    SpectralShape::new(s[0], s[1], s[2]).unwrap()
}

fn interpolation(name: &str) -> Interpolation {
    match name {
        "default" => Interpolation::Auto,
        "linear" => Interpolation::Linear,
        "sprague" => Interpolation::Sprague,
        "cubic_spline" => Interpolation::CubicSpline,
        other => panic!("unknown interpolation {other}"),
    }
}

/// Build the spectrum a JSON spec names, the way colour-science built it.
fn spectrum(spec: &Value) -> SampledSpectrum {
    if let Some(name) = spec.get("builtin") {
        return data::illuminant(name.as_str().unwrap()).unwrap().clone();
    }
    if let Some(name) = spec.get("colorchecker") {
        return data::colorchecker_patch(name.as_str().unwrap())
            .unwrap()
            .clone();
    }
    if let Some(p) = spec.get("planck") {
        let t = p["temperature"].as_f64().unwrap();
        return sd_blackbody(t, shape(&p["shape"])).unwrap();
    }
    if let Some(d) = spec.get("d_series") {
        return sd_from_cct(d["cct"].as_f64().unwrap()).unwrap();
    }
    let s = SampledSpectrum::new(floats(&spec["wavelengths"]), floats(&spec["values"])).unwrap();
    s.with_interpolation(interpolation(spec["interpolation"].as_str().unwrap()))
}

fn observer(name: &str) -> Observer {
    match name {
        "CIE 1931 2" => Observer::Cie1931,
        "CIE 1964 10" => Observer::Cie1964,
        other => panic!("unknown observer {other}"),
    }
}

fn method(name: &str) -> TristimulusMethod {
    match name {
        "Integration" => TristimulusMethod::Integration,
        "ASTM E308" => TristimulusMethod::AstmE308,
        other => panic!("unknown method {other}"),
    }
}

/// Relative error of a triple: the largest component difference over the
/// largest reference component (components near zero are judged against the
/// colour's magnitude, not against themselves).
fn relative_error(got: [f64; 3], want: [f64; 3]) -> f64 {
    let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let diff = got
        .iter()
        .zip(&want)
        .fold(0.0f64, |m, (g, w)| m.max((g - w).abs()));
    if scale == 0.0 { diff } else { diff / scale }
}

/// Tolerance: XYZ by either method agrees with colour-science to 1e-6
/// relative (the bound), on every case.
const XYZ_RELATIVE_TOLERANCE: f64 = 1e-6;

fn run_xyz_cases(filter: impl Fn(&Value) -> bool) -> (usize, f64) {
    let cases = reference()["xyz_cases"].as_array().unwrap();
    let mut worst = (0.0f64, String::new());
    let mut count = 0;
    let mut failures = Vec::new();
    for case in cases.iter().filter(|c| filter(c)) {
        let name = case["name"].as_str().unwrap();
        let sd = spectrum(&case["sd"]);
        let illuminant = case["illuminant"]
            .as_object()
            .map(|_| spectrum(&case["illuminant"]));
        let t = Tristimulus::new(
            observer(case["observer"].as_str().unwrap()),
            illuminant.as_ref(),
            method(case["method"].as_str().unwrap()),
        )
        .unwrap();
        let got = match case["k"].as_f64() {
            Some(k) => t.xyz_with_k(&sd, k),
            None => t.xyz(&sd),
        };
        let want: [f64; 3] = floats(&case["xyz"]).try_into().unwrap();
        match got {
            Ok(xyz) => {
                let e = relative_error(xyz.to_array(), want);
                if e > worst.0 {
                    worst = (e, name.to_owned());
                }
                if e > XYZ_RELATIVE_TOLERANCE {
                    failures.push(format!(
                        "{name}: got {:?}, want {want:?}, rel {e:.3e}",
                        xyz.to_array()
                    ));
                }
            }
            Err(e) => failures.push(format!("{name}: error {e}")),
        }
        count += 1;
    }
    assert!(
        failures.is_empty(),
        "{} of {count} cases off:\n{}",
        failures.len(),
        failures.join("\n")
    );
    eprintln!(
        "{count} cases, worst relative error {:.3e} ({})",
        worst.0, worst.1
    );
    (count, worst.0)
}

fn group_is(group: &'static str) -> impl Fn(&Value) -> bool {
    move |c: &Value| c["group"] == group
}

#[test]
fn xyz_every_builtin_illuminant_as_emitter() {
    let (n, _) = run_xyz_cases(group_is("illuminant_emissive"));
    assert_eq!(n, 48 * 2 * 2);
}

#[test]
fn xyz_colorchecker_under_d65_a_fl2_at_5_10_20_nm() {
    let (n, _) = run_xyz_cases(group_is("colorchecker"));
    assert!(n >= 24 * 3 * 3, "{n}");
}

#[test]
fn xyz_sampling_intervals_1_5_10_20_nm() {
    run_xyz_cases(group_is("sampling"));
}

#[test]
fn xyz_non_uniform_spectra() {
    run_xyz_cases(group_is("non_uniform"));
}

#[test]
fn xyz_blackbodies_1000_to_25000_k() {
    run_xyz_cases(group_is("blackbody"));
}

#[test]
fn xyz_d_series_4000_to_25000_k() {
    run_xyz_cases(group_is("d_series"));
}

#[test]
fn xyz_spiky_led_like_spectra() {
    run_xyz_cases(group_is("spiky"));
}

#[test]
fn xyz_absolute_683_lm_per_w() {
    run_xyz_cases(group_is("absolute"));
}

#[test]
fn xyz_case_count_is_at_least_300() {
    let n = reference()["xyz_cases"].as_array().unwrap().len();
    assert!(n >= 300, "{n}");
}

/// 10 and 20 nm data off the 10 nm grid: colour-science realigns them to 1 nm
/// and integrates, which is not the ASTM E308 practice; prism refuses with an
/// error naming the fix.  The Integration cases of the same data must match.
#[test]
fn xyz_off_grid_astm_data_is_an_error_and_integration_matches() {
    let (n, _) = run_xyz_cases(|c| c["group"] == "astm_offgrid" && c["method"] == "Integration");
    assert!(n > 0);
    let cases = reference()["xyz_cases"].as_array().unwrap();
    let mut refused = 0;
    for case in cases
        .iter()
        .filter(|c| c["group"] == "astm_offgrid" && c["method"] == "ASTM E308")
    {
        let sd = spectrum(&case["sd"]);
        let t = Tristimulus::new(
            observer(case["observer"].as_str().unwrap()),
            None,
            TristimulusMethod::AstmE308,
        )
        .unwrap();
        let e = t.xyz(&sd).unwrap_err();
        assert!(matches!(e, Error::AstmE308Grid { .. }), "{e}");
        assert!(e.to_string().contains("Integration"), "{e}");
        refused += 1;
    }
    assert!(refused > 0);
}

/// Intervals ASTM E308 does not define (2, 3, 4 nm, non-uniform): colour-science
/// raises, and so does prism, naming the allowed intervals.
#[test]
fn astm_e308_undefined_intervals_are_errors() {
    let cases = reference()["astm_errors"].as_array().unwrap();
    assert!(cases.len() >= 3);
    for case in cases {
        let sd = spectrum(&case["sd"]);
        let t = Tristimulus::new(Observer::Cie1931, None, TristimulusMethod::AstmE308).unwrap();
        let e = t.xyz(&sd).unwrap_err();
        assert!(
            matches!(e, Error::AstmE308Interval { .. }),
            "{}: {e}",
            case["name"]
        );
        assert!(e.to_string().contains("1, 5, 10 or 20 nm"), "{e}");
    }
}

/// Tolerance: aligned values agree with colour-science's `align` to 1e-9 of
/// the spectrum's peak (the interpolants are the same formulas; scipy solves
/// the spline as a B-spline, prism by slopes, so they differ in rounding only).
#[test]
fn align_matches_colour() {
    let cases = reference()["align_cases"].as_array().unwrap();
    assert!(cases.len() >= 20);
    let mut worst = 0.0f64;
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let sd = spectrum(&case["sd"]);
        let interp = match case["interpolation"].as_str().unwrap() {
            "default" => sd.interpolation(),
            other => interpolation(other),
        };
        let extrap = match case["extrapolation"].as_str().unwrap() {
            "constant" => Extrapolation::Constant,
            "linear" => Extrapolation::Linear,
            other => panic!("{other}"),
        };
        let got = sd
            .align_with(shape(&case["shape"]), interp, extrap)
            .unwrap();
        let want_w = floats(&case["wavelengths"]);
        let want = floats(&case["values"]);
        assert_eq!(got.wavelengths(), &want_w[..], "{name}");
        let peak = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
        for (g, w) in got.values().iter().zip(&want) {
            let e = (g - w).abs() / peak;
            worst = worst.max(e);
            assert!(e <= 1e-9, "{name}: got {g}, want {w}");
        }
    }
    eprintln!("align: worst error {worst:.3e} of peak");
}

/// Tolerance: Planck's law agrees with colour-science's `sd_blackbody` to 1e-12 relative.
#[test]
fn planck_law_matches_colour() {
    for case in reference()["planck_spectra"].as_array().unwrap() {
        let t = case["temperature"].as_f64().unwrap();
        let got = sd_blackbody(t, shape(&case["shape"])).unwrap();
        for (g, w) in got.values().iter().zip(floats(&case["values"])) {
            assert!((g - w).abs() <= 1e-12 * w.abs(), "{t} K: {g} vs {w}");
        }
    }
}

/// Tolerance: the D-series from a CCT agrees with colour-science to 1e-9
/// (absolute, on values ~100) and its xy to 1e-12.
#[test]
fn d_series_matches_colour() {
    for case in reference()["d_series_spectra"].as_array().unwrap() {
        let cct = case["cct"].as_f64().unwrap();
        let xy = floats(&case["xy"]);
        // 25000 K nominal is 25013.9 K corrected, past the daylight
        // polynomial's stated domain: `cct_to_xy` refuses it, while
        // `sd_from_cct` takes the nominal value; its spectrum is checked below.
        match cie_d::cct_to_xy(cct * 1.4388 / 1.4380) {
            Ok(got_xy) => {
                assert!((got_xy[0] - xy[0]).abs() < 1e-12 && (got_xy[1] - xy[1]).abs() < 1e-12)
            }
            Err(_) => assert!(cct * 1.4388 / 1.4380 > 25000.0, "{cct}"),
        }
        let got = sd_from_cct(cct).unwrap();
        assert_eq!(got.wavelengths(), &floats(&case["wavelengths"])[..]);
        for (g, w) in got.values().iter().zip(floats(&case["values"])) {
            assert!((g - w).abs() <= 1e-9, "{cct} K: {g} vs {w}");
        }
        let direct = sd_cie_illuminant_d_series([xy[0], xy[1]]).unwrap();
        assert_eq!(direct.values(), got.values());
    }
}

/// colour-science's own check of the D-series against the tabulated CIE
/// D50/D55/D65/D75 (atol 1e-3 as colour's test; from nominal 5000, 5500,
/// 6500, 7500 K).
#[test]
fn d_series_reproduces_tabulated_daylight() {
    for case in reference()["d_series_vs_tabulated"].as_array().unwrap() {
        let name = case["name"].as_str().unwrap();
        let atol = case["atol"].as_f64().unwrap();
        let got = sd_from_cct(case["cct"].as_f64().unwrap()).unwrap();
        let wl = floats(&case["wavelengths"]);
        let values = got.sample(&wl).unwrap();
        let tabulated = data::illuminant(name).unwrap();
        assert_eq!(tabulated.wavelengths(), &wl[..]);
        for ((g, t), w) in values.iter().zip(tabulated.values()).zip(&wl) {
            assert!(
                (g - t).abs() <= atol,
                "{name} at {w} nm: {g} vs tabulated {t}"
            );
        }
        for (g, c) in values.iter().zip(floats(&case["computed"])) {
            assert!((g - c).abs() <= 1e-9, "{name}: {g} vs colour {c}");
        }
    }
}

/// The ASTM E308-15 published weighting-factor tables that colour-science
/// tests against, and colour's own unrounded weights.  Tolerances: prism's
/// weights rounded to 3 decimals equal the published table within the
/// tolerance colour's test uses; unrounded they equal colour's to 1e-9.
#[test]
fn astm_e2022_weighting_factors() {
    let cases = reference()["astm_e2022_weights"].as_array().unwrap();
    let mut published_tables = 0;
    for case in cases {
        let name = case["name"].as_str().unwrap();
        let obs = observer(case["observer"].as_str().unwrap());
        let sw = floats(&case["shape"]);
        let (range, interval) = ((sw[0], sw[1]), sw[2] as usize);
        let illuminant = match (
            case["illuminant"].as_str().unwrap(),
            name.starts_with("TWF"),
        ) {
            // colour's tests build A from its formula on the full 1 nm CMF grid.
            ("A", true) => sd_cie_standard_illuminant_a(SpectralShape::CMFS).unwrap(),
            (n, _) => data::illuminant(n).unwrap().clone(),
        };
        let k = case["k"].as_f64();
        let w = tristimulus_weighting_factors(obs, &illuminant, range, interval, k).unwrap();
        let colour: Vec<Vec<f64>> = case["colour"]
            .as_array()
            .unwrap()
            .iter()
            .map(floats)
            .collect();
        let compare = |got: &[[f64; 3]], want: &[Vec<f64>], tol: f64, round: bool| {
            assert_eq!(got.len(), want.len(), "{name}");
            for (g, w) in got.iter().zip(want) {
                for c in 0..3 {
                    let g = if round {
                        (g[c] * 1000.0).round() / 1000.0
                    } else {
                        g[c]
                    };
                    assert!((g - w[c]).abs() <= tol, "{name}: {g} vs {}", w[c]);
                }
            }
        };
        if let Some(target) = case["adjusted_to"].as_array() {
            let target = (target[0].as_f64().unwrap(), target[1].as_f64().unwrap());
            // colour's test adjusts the rounded published table itself.
            let published: Vec<[f64; 3]> = case["published"]
                .as_array()
                .unwrap()
                .iter()
                .map(|r| floats(r).try_into().unwrap())
                .collect();
            let base = cases
                .iter()
                .find(|c| c["name"] == "TWF_D65_CIE_1931_2_20")
                .unwrap();
            let base_published: Vec<[f64; 3]> = base["published"]
                .as_array()
                .unwrap()
                .iter()
                .map(|r| floats(r).try_into().unwrap())
                .collect();
            let adjusted =
                adjust_weighting_factors(&base_published, range.0, range.1, sw[2], target).unwrap();
            let want: Vec<Vec<f64>> = published.iter().map(|r| r.to_vec()).collect();
            compare(&adjusted, &want, 1e-7, false);
            let from_computed: Vec<Vec<f64>> = case["colour_from_computed"]
                .as_array()
                .unwrap()
                .iter()
                .map(floats)
                .collect();
            let ours = adjust_weighting_factors(&w, range.0, range.1, sw[2], target).unwrap();
            compare(&ours, &from_computed, 1e-9, false);
            continue;
        }
        compare(&w, &colour, 1e-9, false);
        if let Some(published) = case["published"].as_array() {
            let want: Vec<Vec<f64>> = published.iter().map(floats).collect();
            let tol = case["tolerance_used_by_colour"].as_f64().unwrap();
            let rounded = !case["comparison"].as_str().unwrap().contains("(unrounded)");
            compare(&w, &want, tol, rounded);
            published_tables += 1;
        }
    }
    assert!(published_tables >= 3, "{published_tables}");
}

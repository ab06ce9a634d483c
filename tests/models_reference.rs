//! Colour models cross-checked against colour-science 0.4.7.
//!
//! Expected values come from `tests/reference/colour_models.json`, written by
//! `tests/reference/generate_colour_models.py`; none comes from prism.
//! Tolerance: 1e-9, absolute for values up to 1 and relative above (hue
//! angles compared on the circle), on every closed-form conversion.

use prism::adaptation::{ChromaticAdaptationTransform, adapt, matrix_von_kries};
use prism::colorimetry::Observer;
use prism::colorimetry::dominant;
use prism::math::rows;
use prism::models::cie_lab::{lab_to_lch, lab_to_xyz, lch_to_lab, xyz_to_lab};
use prism::models::cie_luv::{lch_to_luv, luv_to_lch, luv_to_xyz, xyz_to_luv};
use prism::models::cie_ucs::{uv_prime_to_xy, uv_to_xy, xy_to_uv, xy_to_uv_prime};
use prism::models::cie_xyy::{xy_to_xyz, xyy_to_xyz, xyz_to_xyy_with};
use prism::models::rgb::cmyk::{cmy_to_cmyk, cmy_to_rgb, cmyk_to_cmy, rgb_to_cmy};
use prism::models::rgb::cylindrical::{hsl_to_rgb, hsv_to_rgb, rgb_to_hsl, rgb_to_hsv};
use prism::models::rgb::{TransferFunction, colourspace, normalised_primary_matrix};
use serde_json::Value;
use std::sync::OnceLock;

mod common;
use common::json;

const TOLERANCE: f64 = 1e-9;

/// The three reference files (split to stay under 5 MiB each), their
/// "families" merged.
fn reference() -> &'static Value {
    static CELL: OnceLock<Value> = OnceLock::new();
    CELL.get_or_init(|| {
        let mut doc = json(include_str!("reference/colour_models.json"));
        for part in [
            include_str!("reference/colour_models_rgb.json"),
            include_str!("reference/colour_models_adaptation.json"),
        ] {
            let part = json(part);
            let families = doc["families"].as_object_mut().unwrap();
            for (k, v) in part["families"].as_object().unwrap() {
                families.insert(k.clone(), v.clone());
            }
        }
        doc
    })
}

fn nums(v: &Value) -> Vec<Option<f64>> {
    v.as_array()
        .expect("array")
        .iter()
        .map(Value::as_f64)
        .collect()
}

fn f(v: &Value) -> Vec<f64> {
    nums(v).into_iter().map(|x| x.expect("number")).collect()
}

fn a2(v: &[f64]) -> [f64; 2] {
    [v[0], v[1]]
}

fn a3(v: &[f64]) -> [f64; 3] {
    [v[0], v[1], v[2]]
}

fn param(case: &Value, key: &str) -> Vec<f64> {
    f(&case["params"][key])
}

fn transform(name: &str) -> ChromaticAdaptationTransform {
    ChromaticAdaptationTransform::from_name(name).unwrap()
}

/// What prism computes for one case of `family`; `None` when prism defines
/// the case differently (each such rule is stated where it is returned).
fn prism_output(family: &str, case: &Value) -> Option<Vec<f64>> {
    let x = f(&case["input"]);
    let (head, rest) = family.split_once('/').unwrap_or((family, ""));
    let white = || xy_to_xyz(a2(&param(case, "illuminant")));
    Some(match head {
        // colour-science 0.4.7 gives black the chromaticity (0, 0).
        "XYZ_to_xyY" => xyz_to_xyy_with(a3(&x), [0.0, 0.0]).to_vec(),
        "xyY_to_XYZ" => xyy_to_xyz(a3(&x)).to_vec(),
        "xy_to_UCS_uv" => xy_to_uv(a2(&x)).to_vec(),
        "UCS_uv_to_xy" => uv_to_xy(a2(&x)).to_vec(),
        "xy_to_Luv_uv" => xy_to_uv_prime(a2(&x)).to_vec(),
        "Luv_uv_to_xy" => uv_prime_to_xy(a2(&x)).to_vec(),
        "XYZ_to_Lab" => xyz_to_lab(a3(&x), white()).to_vec(),
        "Lab_to_XYZ" => lab_to_xyz(a3(&x), white()).to_vec(),
        "Lab_to_LCHab" => lab_to_lch(a3(&x)).to_vec(),
        "LCHab_to_Lab" => lch_to_lab(a3(&x)).to_vec(),
        "XYZ_to_Luv" => xyz_to_luv(a3(&x), white()).to_vec(),
        "Luv_to_XYZ" => luv_to_xyz(a3(&x), white()).to_vec(),
        "Luv_to_LCHuv" => luv_to_lch(a3(&x)).to_vec(),
        "LCHuv_to_Luv" => lch_to_luv(a3(&x)).to_vec(),
        "XYZ_to_RGB" => colourspace(rest).unwrap().xyz_to_rgb(a3(&x)).to_vec(),
        "RGB_to_XYZ" => colourspace(rest).unwrap().rgb_to_xyz(a3(&x)).to_vec(),
        "XYZ_to_RGB_encoded" => colourspace(rest).unwrap().xyz_to_encoded(a3(&x)).to_vec(),
        "RGB_to_XYZ_encoded" => colourspace(rest).unwrap().encoded_to_xyz(a3(&x)).to_vec(),
        "XYZ_to_RGB_adapted" => {
            let (space, cat) = rest.split_once('/').unwrap();
            colourspace(space)
                .unwrap()
                .xyz_to_rgb_adapted(a3(&x), a2(&param(case, "illuminant")), transform(cat))
                .to_vec()
        }
        // colour's XYZ_to_sRGB: CAT02 from D65 to D65 (a near-identity), then encode.
        "XYZ_to_sRGB" => {
            let s = colourspace("sRGB").unwrap();
            let rgb = s.xyz_to_rgb_adapted(a3(&x), s.whitepoint(), transform("CAT02"));
            s.transfer().encode3(rgb).to_vec()
        }
        "sRGB_to_XYZ" => {
            let s = colourspace("sRGB").unwrap();
            let rgb = s.transfer().decode3(a3(&x));
            s.rgb_to_xyz_adapted(rgb, s.whitepoint(), transform("CAT02"))
                .to_vec()
        }
        "eotf_inverse_sRGB" => vec![TransferFunction::Srgb.encode(x[0])],
        "eotf_sRGB" => vec![TransferFunction::Srgb.decode(x[0])],
        "gamma_function" => {
            // prism's power law mirrors negative values (colour's "Mirror");
            // the other modes agree with it for a ≥ 0.
            let mode = case["params"]["negative_number_handling"].as_str().unwrap();
            if x[0] < 0.0 && mode != "Mirror" {
                return None;
            }
            let e = case["params"]["exponent"].as_f64().unwrap();
            vec![TransferFunction::Gamma(e).decode(x[0])]
        }
        "eotf_BT1886" | "eotf_inverse_BT1886" => {
            let p = &case["params"];
            let tf = TransferFunction::Bt1886 {
                l_b: p.get("L_B").and_then(Value::as_f64).unwrap_or(0.0),
                l_w: p.get("L_W").and_then(Value::as_f64).unwrap_or(1.0),
            };
            vec![if head == "eotf_BT1886" {
                tf.decode(x[0])
            } else {
                tf.encode(x[0])
            }]
        }
        "cctf_encoding_ProPhotoRGB" => vec![TransferFunction::ProPhoto.encode(x[0])],
        "cctf_decoding_ProPhotoRGB" => vec![TransferFunction::ProPhoto.decode(x[0])],
        "oetf_BT709" => vec![TransferFunction::Bt709.encode(x[0])],
        "oetf_inverse_BT709" => vec![TransferFunction::Bt709.decode(x[0])],
        "oetf_BT2020" => vec![TransferFunction::Bt2020.encode(x[0])],
        "oetf_inverse_BT2020" => vec![TransferFunction::Bt2020.decode(x[0])],
        "chromatic_adaptation_VonKries" => adapt(
            a3(&x),
            a3(&param(case, "XYZ_w")),
            a3(&param(case, "XYZ_wr")),
            transform(rest),
        )
        .to_vec(),
        "matrix_chromatic_adaptation_VonKries" => {
            rows(matrix_von_kries(a3(&x[..3]), a3(&x[3..]), transform(rest))).concat()
        }
        // colour's hue is in turns; prism's in degrees.
        "RGB_to_HSV" => degrees_to_turns(rgb_to_hsv(a3(&x))),
        "RGB_to_HSL" => degrees_to_turns(rgb_to_hsl(a3(&x))),
        // prism takes any hue modulo 360; colour clamps hues outside [0, 1]
        // into its last sector, so only [0, 1] is comparable.
        "HSV_to_RGB" | "HSL_to_RGB" => {
            if !(0.0..=1.0).contains(&x[0]) {
                return None;
            }
            let h = [x[0] * 360.0, x[1], x[2]];
            if head == "HSV_to_RGB" {
                hsv_to_rgb(h).to_vec()
            } else {
                hsl_to_rgb(h).to_vec()
            }
        }
        "RGB_to_CMY" => rgb_to_cmy(a3(&x)).to_vec(),
        "CMY_to_RGB" => cmy_to_rgb(a3(&x)).to_vec(),
        "CMY_to_CMYK" => cmy_to_cmyk(a3(&x)).to_vec(),
        "CMYK_to_CMY" => cmyk_to_cmy([x[0], x[1], x[2], x[3]]).to_vec(),
        // A sample on the locus itself meets it at a vertex, where colour's
        // segment test can lose the hit to rounding (it then returns 360 nm,
        // no point and purity 0); prism is checked on those separately.
        "dominant_wavelength"
        | "complementary_wavelength"
        | "excitation_purity"
        | "colorimetric_purity"
            if on_locus(a2(&x)) =>
        {
            return None;
        }
        "dominant_wavelength" | "complementary_wavelength" => {
            let xy_n = a2(&param(case, "xy_n"));
            let d = if head == "dominant_wavelength" {
                dominant::dominant_wavelength(a2(&x), xy_n, Observer::Cie1931)
            } else {
                dominant::complementary_wavelength(a2(&x), xy_n, Observer::Cie1931)
            };
            // A sample at the white has no dominant wavelength: prism errs.
            let d = d.ok()?;
            vec![
                d.wavelength,
                d.xy_wl[0],
                d.xy_wl[1],
                d.xy_cwl[0],
                d.xy_cwl[1],
            ]
        }
        "excitation_purity" => {
            vec![
                dominant::excitation_purity(a2(&x), a2(&param(case, "xy_n")), Observer::Cie1931)
                    .ok()?,
            ]
        }
        "colorimetric_purity" => {
            vec![
                dominant::colorimetric_purity(a2(&x), a2(&param(case, "xy_n")), Observer::Cie1931)
                    .ok()?,
            ]
        }
        other => panic!("family {other} has no prism counterpart in this test"),
    })
}

/// The CIE 1931 spectral locus in xy.
fn locus() -> Vec<[f64; 2]> {
    let c = Observer::Cie1931.cmfs();
    (0..c.shape().len())
        .map(|i| {
            let s = c.x_bar()[i] + c.y_bar()[i] + c.z_bar()[i];
            [c.x_bar()[i] / s, c.y_bar()[i] / s]
        })
        .collect()
}

/// Whether `xy` lies on the spectral locus polyline (within 1e-9).
fn on_locus(xy: [f64; 2]) -> bool {
    let l = locus();
    l.windows(2).any(|w| {
        let (a, b) = (w[0], w[1]);
        let (dx, dy) = (b[0] - a[0], b[1] - a[1]);
        let len2 = dx * dx + dy * dy;
        let t = if len2 == 0.0 {
            0.0
        } else {
            (((xy[0] - a[0]) * dx + (xy[1] - a[1]) * dy) / len2).clamp(0.0, 1.0)
        };
        (xy[0] - a[0] - t * dx).hypot(xy[1] - a[1] - t * dy) < 1e-9
    })
}

/// Samples on the spectral locus (where colour-science's result depends on
/// rounding, see above): prism finds the locus point and gives excitation
/// and colorimetric purity 1 (within 1e-5).
#[test]
fn samples_on_the_locus_have_purity_one() {
    let families = reference()["families"].as_object().unwrap();
    let mut checked = 0;
    for case in families["excitation_purity"]["cases"].as_array().unwrap() {
        let x = f(&case["input"]);
        if !on_locus(a2(&x)) {
            continue;
        }
        let xy_n = a2(&param(case, "xy_n"));
        let pe = dominant::excitation_purity(a2(&x), xy_n, Observer::Cie1931).unwrap();
        let pc = dominant::colorimetric_purity(a2(&x), xy_n, Observer::Cie1931).unwrap();
        assert!(
            (pe - 1.0).abs() < 1e-5 && (pc - 1.0).abs() < 1e-5,
            "{x:?}: {pe} {pc}"
        );
        checked += 1;
    }
    assert!(checked > 0);
}

fn degrees_to_turns(v: [f64; 3]) -> Vec<f64> {
    vec![v[0] / 360.0, v[1], v[2]]
}

/// Components compared on the circle (hues), with their period.
fn period(family: &str, i: usize) -> Option<f64> {
    match (family, i) {
        ("Lab_to_LCHab" | "Luv_to_LCHuv", 2) => Some(360.0),
        ("RGB_to_HSV" | "RGB_to_HSL", 0) => Some(1.0),
        _ => None,
    }
}

#[test]
fn every_family_matches_colour() {
    let families = reference()["families"].as_object().unwrap();
    let mut report = Vec::new();
    let mut failures = Vec::new();
    for (family, spec) in families {
        let cases = spec["cases"].as_array().unwrap();
        let (mut compared, mut skipped, mut worst) = (0usize, 0usize, 0.0f64);
        for case in cases {
            let want = nums(&case["output"]);
            let Some(got) = prism_output(family, case) else {
                skipped += 1;
                continue;
            };
            assert_eq!(got.len(), want.len(), "{family}");
            for (i, (g, w)) in got.iter().zip(&want).enumerate() {
                let Some(w) = w else {
                    // colour gave NaN (e.g. a negative base under its
                    // "Indeterminate" gamma); prism must stay finite.
                    assert!(g.is_finite(), "{family}: prism gave {g}");
                    continue;
                };
                let mut e = (g - w).abs();
                if let Some(p) = period(family, i) {
                    e = e.min(p - e).abs();
                }
                let scale = w.abs().max(1.0);
                let e = e / scale;
                worst = worst.max(e);
                if e > TOLERANCE {
                    failures.push(format!(
                        "{family}: input {:?} got {got:?} want {want:?}",
                        case["input"]
                    ));
                }
            }
            compared += 1;
        }
        report.push(format!(
            "{family}: {compared} compared, {skipped} defined differently, worst {worst:.2e}"
        ));
        // Cases prism defines differently (each rule stated in prism_output)
        // must stay the exception: at least half of every family is compared.
        assert!(
            compared * 2 >= cases.len(),
            "{family}: only {compared} of {} compared",
            cases.len()
        );
    }
    eprintln!("{}", report.join("\n"));
    assert!(
        failures.is_empty(),
        "{} failures:\n{}",
        failures.len(),
        failures[..failures.len().min(30)].join("\n")
    );
}

/// Each built-in colourspace has colour-science's primaries, whitepoint and
/// matrices (1e-12), and `derived()` gives its normalised primary matrix (1e-12).
#[test]
fn colourspaces_match_colour() {
    let spaces = reference()["colourspaces"].as_object().unwrap();
    assert!(spaces.len() >= 8);
    for (name, spec) in spaces {
        let ours = colourspace(spec["colour_name"].as_str().unwrap_or(name)).unwrap();
        let close = |a: &[f64], b: &[f64]| a.iter().zip(b).all(|(x, y)| (x - y).abs() <= 1e-12);
        let p: Vec<f64> = spec["primaries"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(f)
            .collect();
        assert!(close(&ours.primaries().concat(), &p), "{name} primaries");
        assert!(
            close(&ours.whitepoint(), &f(&spec["whitepoint"])),
            "{name} whitepoint"
        );
        let m =
            |key: &str| -> Vec<f64> { spec[key].as_array().unwrap().iter().flat_map(f).collect() };
        assert!(
            close(
                &rows(ours.matrix_rgb_to_xyz()).concat(),
                &m("matrix_RGB_to_XYZ")
            ),
            "{name} RGB→XYZ"
        );
        assert!(
            close(
                &rows(ours.matrix_xyz_to_rgb()).concat(),
                &m("matrix_XYZ_to_RGB")
            ),
            "{name} XYZ→RGB"
        );
        let npm = normalised_primary_matrix(ours.primaries(), ours.whitepoint()).unwrap();
        assert!(close(&rows(npm).concat(), &m("npm")), "{name} NPM");
        assert!(
            close(
                &rows(ours.derived().matrix_rgb_to_xyz()).concat(),
                &m("npm")
            ),
            "{name} derived"
        );
    }
}

/// The chromatic adaptation matrices are colour-science's (exactly: they are
/// the published constants).
#[test]
fn cat_matrices_match_colour() {
    let cats = reference()["cat_matrices"].as_object().unwrap();
    assert!(cats.len() >= 7);
    for (name, m) in cats {
        let want: Vec<f64> = m.as_array().unwrap().iter().flat_map(f).collect();
        assert_eq!(rows(transform(name).matrix()).concat(), want, "{name}");
    }
}

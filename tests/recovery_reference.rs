//! `prism::recovery::{smits1999, mallett2019}` against colour-science 0.4.7.
//!
//! Every expected number comes from colour-science, committed in
//! `tests/reference/colour_recovery.json` by
//! `tests/reference/generate_colour_recovery.py` (409 RGB inputs per method:
//! grid points, random points, greys and corners inside [0, 1]³; components
//! below 0 or above 1, BT.2020, Display P3 and spectral colours outside; plus
//! colour's round trip over the full 17³ grid).
//!
//! Tolerances:
//! * spectra (native grid and aligned to 3 shapes): 1e-6 absolute
//!   ([`SPECTRUM_TOL`]);
//! * round trip vs colour's own (XYZ, RGB, ΔE2000 per case and per 17³ grid
//!   point): 1e-6 absolute ([`ROUND_TRIP_TOL`]);
//! * Mallett-Yuksel in the paper's pipeline: |rgb_out − rgb| ≤ 1e-6 over the
//!   17³ grid ([`EXACT_TOL`]);
//! * Smits is approximate by design: the measured ranges (ΔE2000 max 3.32,
//!   mean 1.45 over the grid; greys ≤ 0.086) are asserted with 1e-6 slack
//!   over colour's own values.
//!
//! Runs in well under a second in release.

use std::collections::BTreeMap;
use std::sync::OnceLock;
use std::time::Instant;

use prism::colorimetry::{Observer, Tristimulus, TristimulusMethod};
use prism::data;
use prism::recovery::mallett2019::{self, Basis, RoundTrip, Upsampled};
use prism::recovery::smits1999;
use prism::spectra::{SampledSpectrum, SpectralShape};
use serde_json::Value;

mod common;
use common::{floats, json, max_abs_diff};

/// prism vs colour spectra, absolute.
const SPECTRUM_TOL: f64 = 1e-6;
/// prism's round trip vs colour's (XYZ, RGB, ΔE2000), absolute.
const ROUND_TRIP_TOL: f64 = 1e-6;
/// Mallett-Yuksel round trip in the paper's pipeline, |rgb_out − rgb|.
const EXACT_TOL: f64 = 1e-6;

// ---------------------------------------------------------------------------
// Reference data
// ---------------------------------------------------------------------------

fn document() -> &'static Value {
    static DOC: OnceLock<Value> = OnceLock::new();
    DOC.get_or_init(|| json(include_str!("reference/colour_recovery.json")))
}

fn triple(v: &Value) -> [f64; 3] {
    floats(v).try_into().expect("three numbers")
}

struct RoundTripRef {
    xyz: [f64; 3],
    rgb: [f64; 3],
    delta_e: f64,
}

struct Case {
    id: usize,
    group: String,
    rgb: [f64; 3],
    values: Vec<f64>,
    round_trip: BTreeMap<String, RoundTripRef>,
}

impl Case {
    /// Whether the input lies in [0, 1]³.
    fn inside(&self) -> bool {
        matches!(self.group.as_str(), "grid17" | "random" | "grey" | "corner")
    }
}

fn cases(method: &str) -> Vec<Case> {
    document()[method]["cases"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| Case {
            id: c["id"].as_u64().unwrap() as usize,
            group: c["group"].as_str().unwrap().to_string(),
            rgb: triple(&c["rgb"]),
            values: floats(&c["values"]),
            round_trip: c["round_trip"]
                .as_object()
                .unwrap()
                .iter()
                .map(|(k, r)| {
                    (
                        k.clone(),
                        RoundTripRef {
                            xyz: triple(&r["xyz"]),
                            rgb: triple(&r["rgb"]),
                            delta_e: r["delta_e_2000"].as_f64().unwrap(),
                        },
                    )
                })
                .collect(),
        })
        .collect()
}

/// The 17³ grid, point `289 i + 17 j + k` = `(i, j, k) / 16`, as the generator.
fn grid17() -> Vec<[f64; 3]> {
    let mut g = Vec::with_capacity(4913);
    for i in 0..17 {
        for j in 0..17 {
            for k in 0..17 {
                g.push([i as f64 / 16.0, j as f64 / 16.0, k as f64 / 16.0]);
            }
        }
    }
    g
}

fn method_of(name: &str) -> TristimulusMethod {
    match name {
        "Integration" => TristimulusMethod::Integration,
        "ASTM E308" => TristimulusMethod::AstmE308,
        other => panic!("unknown tristimulus method {other}"),
    }
}

/// colour's round-trip pipeline for a method: its colourspace, the white as
/// an illuminant spectrum, CIE 1931 2°, spectra like `template`.
fn colour_round_trip(
    template: &SampledSpectrum,
    illuminant: &str,
    method: TristimulusMethod,
    colourspace: &prism::models::rgb::RgbColourspace,
) -> RoundTrip {
    let t = Tristimulus::new(
        Observer::Cie1931,
        Some(data::illuminant(illuminant).unwrap()),
        method,
    )
    .unwrap();
    RoundTrip::new(&t, template, colourspace).unwrap()
}

fn smits_round_trip() -> RoundTrip {
    colour_round_trip(
        &smits1999::rgb_to_sd([0.5; 3]).unwrap(),
        "E",
        TristimulusMethod::Integration,
        smits1999::colourspace(),
    )
}

fn mallett_round_trip(method: TristimulusMethod) -> RoundTrip {
    colour_round_trip(
        &mallett2019::rgb_to_sd([0.5; 3]).unwrap(),
        "D65",
        method,
        mallett2019::colourspace(),
    )
}

type Upsample = fn([f64; 3]) -> prism::Result<SampledSpectrum>;
type UpsampleAligned = fn([f64; 3], SpectralShape) -> prism::Result<SampledSpectrum>;

/// prism's spectra vs colour's on every case; returns the worst difference.
fn check_spectra(method: &str, upsample: Upsample) -> f64 {
    let wavelengths = floats(&document()[method]["wavelengths"]);
    let mut worst = 0.0_f64;
    for case in cases(method) {
        let sd = upsample(case.rgb).unwrap();
        assert_eq!(sd.wavelengths(), wavelengths.as_slice());
        let d = max_abs_diff(sd.values(), &case.values);
        assert!(
            d <= SPECTRUM_TOL,
            "{method} #{} [{}] {:?}: |Δ| {d:e}",
            case.id,
            case.group,
            case.rgb
        );
        worst = worst.max(d);
    }
    eprintln!("{method}: spectra worst |prism − colour| = {worst:.3e}");
    worst
}

fn check_aligned(method: &str, aligned: UpsampleAligned) -> usize {
    let all = cases(method);
    let list = document()[method]["aligned"].as_array().unwrap();
    let mut worst = 0.0_f64;
    for a in list {
        let case = &all[a["id"].as_u64().unwrap() as usize];
        let s = floats(&a["shape"]);
        let shape = SpectralShape::new(s[0], s[1], s[2]).unwrap();
        let sd = aligned(case.rgb, shape).unwrap();
        assert_eq!(sd.wavelengths(), shape.wavelengths().as_slice());
        let d = max_abs_diff(sd.values(), &floats(&a["values"]));
        assert!(
            d <= SPECTRUM_TOL,
            "{method} #{} on {shape}: |Δ| {d:e}",
            case.id
        );
        worst = worst.max(d);
    }
    eprintln!(
        "{method}: {} aligned spectra, worst |prism − colour| = {worst:.3e}",
        list.len()
    );
    list.len()
}

/// prism's round trip vs colour's on every case for one tristimulus method.
fn check_round_trip_cases(method: &str, tri: &str, rt: &RoundTrip, upsample: Upsample) -> [f64; 3] {
    let mut worst = [0.0_f64; 3];
    for case in cases(method) {
        let want = &case.round_trip[tri];
        let sd = upsample(case.rgb).unwrap();
        let xyz = rt.xyz(sd.values()).unwrap();
        let err = rt.check(case.rgb, &sd).unwrap();
        let d = [
            max_abs_diff(&xyz, &want.xyz),
            max_abs_diff(&err.rgb, &want.rgb),
            (err.delta_e_2000 - want.delta_e).abs(),
        ];
        for i in 0..3 {
            assert!(
                d[i] <= ROUND_TRIP_TOL,
                "{method}/{tri} #{} [{}] {:?}: |Δ| xyz {:e} rgb {:e} ΔE {:e}",
                case.id,
                case.group,
                case.rgb,
                d[0],
                d[1],
                d[2]
            );
            worst[i] = worst[i].max(d[i]);
        }
    }
    eprintln!(
        "{method}/{tri}: round trip worst |prism − colour|: XYZ {:.2e}, RGB {:.2e}, ΔE2000 {:.2e}",
        worst[0], worst[1], worst[2]
    );
    worst
}

/// Round-trip statistics over a set of inputs.
#[derive(Debug, Default)]
struct Stats {
    max_de: f64,
    mean_de: f64,
    max_rgb: f64,
    min_value: f64,
    max_value: f64,
}

fn stats(rt: &RoundTrip, inputs: &[[f64; 3]], upsample: Upsample) -> (Stats, Vec<f64>) {
    let mut s = Stats {
        min_value: f64::INFINITY,
        max_value: f64::NEG_INFINITY,
        ..Default::default()
    };
    let mut des = Vec::with_capacity(inputs.len());
    for &rgb in inputs {
        let u = Upsampled::new(upsample(rgb).unwrap());
        let e = rt.check(rgb, &u.spectrum).unwrap();
        s.max_de = s.max_de.max(e.delta_e_2000);
        s.mean_de += e.delta_e_2000 / inputs.len() as f64;
        s.max_rgb = s.max_rgb.max(e.max_abs_rgb);
        s.min_value = s.min_value.min(u.min);
        s.max_value = s.max_value.max(u.max);
        des.push(e.delta_e_2000);
    }
    (s, des)
}

/// prism's ΔE2000 over the 17³ grid vs colour's, point by point.
fn check_grid17(method: &str, tri: &str, rt: &RoundTrip, upsample: Upsample) -> Stats {
    let grid = grid17();
    let (s, des) = stats(rt, &grid, upsample);
    let colour = &document()[method]["grid17"][tri];
    let want = floats(&colour["delta_e_2000"]);
    let d = max_abs_diff(&des, &want);
    assert!(d <= ROUND_TRIP_TOL, "{method}/{tri} grid17 ΔE: |Δ| {d:e}");
    let (cmax, cmean) = (
        colour["max"].as_f64().unwrap(),
        colour["mean"].as_f64().unwrap(),
    );
    assert!(s.max_de <= cmax + ROUND_TRIP_TOL && (s.mean_de - cmean).abs() <= ROUND_TRIP_TOL);
    let crgb = colour["max_abs_rgb"].as_f64().unwrap();
    assert!((s.max_rgb - crgb).abs() <= ROUND_TRIP_TOL);
    eprintln!(
        "{method}/{tri}: 17³ grid ΔE2000 max {:.4} mean {:.4} (colour {cmax:.4} / {cmean:.4}), \
         max |Δrgb| {:.3e}, values {:.4}..{:.6}; worst per-point |prism − colour| {d:.1e}",
        s.max_de, s.mean_de, s.max_rgb, s.min_value, s.max_value
    );
    s
}

/// Whether colour's values are a reflectance, by prism's documented rule.
fn colour_is_reflectance(values: &[f64]) -> bool {
    values
        .iter()
        .all(|v| (-Upsampled::TOLERANCE..=1.0 + Upsampled::TOLERANCE).contains(v))
}

// ---------------------------------------------------------------------------
// Both
// ---------------------------------------------------------------------------

#[test]
fn reference_has_the_documented_cases() {
    let meta = &document()["meta"];
    assert_eq!(meta["colour"], "0.4.7");
    for method in ["smits1999", "mallett2019"] {
        let all = cases(method);
        assert!(all.len() >= 300, "{method}: {} cases", all.len());
        for (i, c) in all.iter().enumerate() {
            assert_eq!(c.id, i);
        }
        for group in [
            "grid17",
            "random",
            "grey",
            "corner",
            "negative",
            "above_one",
            "bt2020",
            "p3",
            "spectral",
        ] {
            assert!(all.iter().any(|c| c.group == group), "{method}: no {group}");
        }
        assert_eq!(
            document()[method]["grid17"][if method == "smits1999" {
                "Integration"
            } else {
                "ASTM E308"
            }]["delta_e_2000"]
                .as_array()
                .unwrap()
                .len(),
            4913
        );
    }
}

// ---------------------------------------------------------------------------
// Smits 1999
// ---------------------------------------------------------------------------

/// The colourspace (sRGB primaries, white E, derived matrices) and the seven
/// basis spectra are colour's: matrices to 1e-12, basis exactly.
#[test]
fn smits_colourspace_and_basis_are_colours() {
    let meta = &document()["meta"];
    let cs = &meta["smits1999_colourspace"];
    assert_eq!(triple_2(&cs["whitepoint"]), smits1999::WHITEPOINT);
    assert_eq!(cs["whitepoint_name"], smits1999::WHITEPOINT_NAME);
    for (i, p) in cs["primaries"].as_array().unwrap().iter().enumerate() {
        assert_eq!(triple_2(p), smits1999::PRIMARIES[i]);
    }
    let ours = smits1999::colourspace();
    for (name, m) in [
        ("matrix_RGB_to_XYZ", ours.matrix_rgb_to_xyz()),
        ("matrix_XYZ_to_RGB", ours.matrix_xyz_to_rgb()),
    ] {
        let rows = cs[name].as_array().unwrap();
        for (r, row) in rows.iter().enumerate() {
            for (c, want) in floats(row).into_iter().enumerate() {
                let got = m.row(r)[c];
                assert!(
                    (got - want).abs() <= 1e-12,
                    "{name}[{r}][{c}]: {got} vs {want}"
                );
            }
        }
    }
    let basis = &meta["smits1999_basis"];
    for (name, ours) in [
        ("white", smits1999::WHITE),
        ("cyan", smits1999::CYAN),
        ("magenta", smits1999::MAGENTA),
        ("yellow", smits1999::YELLOW),
        ("red", smits1999::RED),
        ("green", smits1999::GREEN),
        ("blue", smits1999::BLUE),
    ] {
        assert_eq!(floats(&basis[name]), ours.to_vec(), "{name}");
    }
    assert_eq!(
        floats(&document()["smits1999"]["wavelengths"]),
        smits1999::WAVELENGTHS.to_vec()
    );
}

fn triple_2(v: &Value) -> [f64; 2] {
    floats(v).try_into().unwrap()
}

/// `rgb_to_sd` = colour's `RGB_to_sd_Smits1999` on all 409 inputs, 1e-6.
#[test]
fn smits_spectra_match_colour() {
    check_spectra("smits1999", smits1999::rgb_to_sd);
    // The allocation-free path is the same numbers.
    for case in cases("smits1999") {
        let v = smits1999::values(case.rgb);
        assert_eq!(
            v.to_vec(),
            smits1999::rgb_to_sd(case.rgb).unwrap().values().to_vec()
        );
    }
}

/// `rgb_to_sd_aligned` = colour's `sd.align(shape)` (linear, constant
/// extrapolation) on 360–830 @ 1, 400–700 @ 10, 300–900 @ 5 nm, 1e-6.
#[test]
fn smits_aligned_spectra_match_colour() {
    assert!(check_aligned("smits1999", smits1999::rgb_to_sd_aligned) >= 90);
}

/// Round trip (CIE 1931 2°, illuminant E, Integration, Smits colourspace)
/// = colour's per case: XYZ, RGB, ΔE2000 to 1e-6.
#[test]
fn smits_round_trip_matches_colour() {
    check_round_trip_cases(
        "smits1999",
        "Integration",
        &smits_round_trip(),
        smits1999::rgb_to_sd,
    );
}

/// Smits is approximate: over the 17³ grid ΔE2000 is colour's point by
/// point (1e-6), max 3.32 and mean 1.45; greys stay below 0.086; the
/// spectrum stays in [0, 1.0149] (red and cyan exceed 1).
#[test]
fn smits_round_trip_over_the_grid() {
    let rt = smits_round_trip();
    let s = check_grid17("smits1999", "Integration", &rt, smits1999::rgb_to_sd);
    assert!((3.32..3.321).contains(&s.max_de), "max ΔE2000 {}", s.max_de);
    assert!(
        (1.452..1.453).contains(&s.mean_de),
        "mean ΔE2000 {}",
        s.mean_de
    );
    assert!(
        (0.0920..0.0921).contains(&s.max_rgb),
        "max |Δrgb| {}",
        s.max_rgb
    );
    assert_eq!((s.min_value, s.max_value), (0.0, 1.0149));
    let greys: Vec<[f64; 3]> = (0..17).map(|i| [i as f64 / 16.0; 3]).collect();
    let (g, _) = stats(&rt, &greys, smits1999::rgb_to_sd);
    assert!(g.max_de < 0.086, "grey ΔE2000 {}", g.max_de);
    eprintln!(
        "smits1999: greys ΔE2000 max {:.4} mean {:.4}",
        g.max_de, g.mean_de
    );
    let out: Vec<[f64; 3]> = cases("smits1999")
        .iter()
        .filter(|c| !c.inside())
        .map(|c| c.rgb)
        .collect();
    let (o, _) = stats(&rt, &out, smits1999::rgb_to_sd);
    eprintln!(
        "smits1999: {} out-of-cube inputs: ΔE2000 max {:.3} mean {:.3}, values {:.4}..{:.4}",
        out.len(),
        o.max_de,
        o.mean_de,
        o.min_value,
        o.max_value
    );
}

/// Flags: `Upsampled`'s range and `is_reflectance` agree with colour's
/// spectra on every case; inside the cube the spectrum is never negative
/// (but exceeds 1 for strong reds / cyans); every BT.2020 / P3 / spectral
/// colour is flagged and `reflectance()` is then an error. (A slightly
/// negative component need not make the spectrum negative.)
#[test]
fn smits_failure_is_flagged() {
    let (mut above_one_inside, mut flagged_outside, mut negative_outside) = (0, 0, 0);
    for case in cases("smits1999") {
        let u = smits1999::upsample(case.rgb).unwrap();
        let colour_min = case.values.iter().copied().fold(f64::INFINITY, f64::min);
        let colour_max = case
            .values
            .iter()
            .copied()
            .fold(f64::NEG_INFINITY, f64::max);
        assert!(
            (u.min - colour_min).abs() <= SPECTRUM_TOL
                && (u.max - colour_max).abs() <= SPECTRUM_TOL
        );
        assert_eq!(
            u.is_reflectance(),
            colour_is_reflectance(&case.values),
            "#{}",
            case.id
        );
        if case.inside() {
            assert!(u.is_non_negative() && u.max <= 1.0149);
            above_one_inside += usize::from(!u.is_reflectance());
        } else {
            if matches!(case.group.as_str(), "bt2020" | "p3" | "spectral") {
                assert!(
                    !u.is_reflectance(),
                    "#{} [{}] {}..{}",
                    case.id,
                    case.group,
                    u.min,
                    u.max
                );
            }
            flagged_outside += usize::from(!u.is_reflectance());
            negative_outside += usize::from(!u.is_non_negative());
        }
        assert_eq!(u.is_reflectance(), u.clone().reflectance().is_ok());
        assert_eq!(u.is_non_negative(), u.clone().non_negative().is_ok());
    }
    let outside = cases("smits1999").iter().filter(|c| !c.inside()).count();
    eprintln!(
        "smits1999: {above_one_inside} in-cube inputs exceed 1; {flagged_outside}/{outside} \
         out-of-cube inputs flagged, {negative_outside} of them negative"
    );
    assert!(above_one_inside > 0 && flagged_outside > 0);
}

// ---------------------------------------------------------------------------
// Mallett & Yuksel 2019
// ---------------------------------------------------------------------------

/// `rgb_to_sd` = colour's `RGB_to_sd_Mallett2019` on all 409 inputs, 1e-6;
/// the primaries are the basis itself.
#[test]
fn mallett_spectra_match_colour() {
    check_spectra("mallett2019", mallett2019::rgb_to_sd);
    let basis = Basis::srgb();
    for j in 0..3 {
        let mut rgb = [0.0; 3];
        rgb[j] = 1.0;
        let sd = mallett2019::rgb_to_sd(rgb).unwrap();
        assert_eq!(Some(sd.values()), basis.component(j));
    }
    let mut out = vec![0.0; 81];
    basis.values_into([0.3, 0.6, 0.1], &mut out).unwrap();
    assert_eq!(
        out,
        mallett2019::rgb_to_sd([0.3, 0.6, 0.1]).unwrap().values()
    );
}

/// `rgb_to_sd_aligned` = colour's `sd.align(shape)` (Sprague, constant
/// extrapolation) on 360–830 @ 1, 400–700 @ 10, 300–900 @ 5 nm, 1e-6.
#[test]
fn mallett_aligned_spectra_match_colour() {
    assert!(check_aligned("mallett2019", mallett2019::rgb_to_sd_aligned) >= 90);
}

/// Round trip in colour's pipeline (CIE 1931 2°, D65, Integration and ASTM
/// E308, IEC sRGB matrices) = colour's per case: XYZ, RGB, ΔE2000 to 1e-6.
#[test]
fn mallett_round_trip_matches_colour() {
    for tri in ["Integration", "ASTM E308"] {
        check_round_trip_cases(
            "mallett2019",
            tri,
            &mallett_round_trip(method_of(tri)),
            mallett2019::rgb_to_sd,
        );
    }
}

/// In colour's pipeline the published basis is NOT exact: over the 17³ grid
/// ΔE2000 is colour's point by point (1e-6), max 0.0193 (Integration) /
/// 0.0225 (ASTM E308), |Δrgb| up to 3.1e-4; the round-trip matrix is
/// colour's (1e-9), 1e-4 from the identity.
#[test]
fn mallett_round_trip_in_colours_pipeline() {
    let meta = &document()["meta"]["mallett2019_basis"];
    for (tri, de_max) in [("Integration", 0.0194), ("ASTM E308", 0.0226)] {
        let rt = mallett_round_trip(method_of(tri));
        let s = check_grid17("mallett2019", tri, &rt, mallett2019::rgb_to_sd);
        assert!(s.max_de < de_max && s.max_de > 0.019);
        assert!(s.max_rgb < 3.2e-4 && s.max_rgb > 1e-4);
        let m = Basis::srgb().round_trip_matrix(&rt).unwrap();
        let want = &meta[tri]["basis_round_trip_matrix"];
        let mut off_identity = 0.0_f64;
        for i in 0..3 {
            let row = floats(&want[i]);
            for j in 0..3 {
                assert!((m[i][j] - row[j]).abs() <= 1e-9, "{tri} M[{i}][{j}]");
                off_identity = off_identity.max((m[i][j] - f64::from(u8::from(i == j))).abs());
            }
        }
        let flat = rt.rgb(&[1.0; 81]).unwrap();
        assert!(max_abs_diff(&flat, &triple(&meta[tri]["flat_one_rgb"])) <= 1e-9);
        // colour's linear program: no reflectance ≤ 1 comes back as (1, 1, 1).
        assert_eq!(meta[tri]["exact_white_feasible"], false);
        eprintln!(
            "mallett2019/{tri}: round-trip matrix max |M − I| = {off_identity:.2e}; flat 1 → {flat:?}"
        );
    }
}

/// In the paper's own pipeline (tabulated D65 and CIE 1931 at the basis'
/// 5 nm, plain sum over 380–780 nm, sRGB primaries with that D65's white,
/// derived matrices) the published basis IS exact: |rgb_out − rgb| ≤ 1e-6
/// over the 17³ grid (3.5e-8 seen; ΔE2000 ≤ 2.1e-6, near black), white
/// comes back as white, and the spectrum stays in [0, 1] (max 1 + 6.3e-9).
#[test]
fn mallett_is_exact_in_the_papers_pipeline() {
    let rt = RoundTrip::mallett2019_paper();
    let wp = rt.colourspace().whitepoint();
    assert!((wp[0] - 0.312_720_5).abs() < 1e-6 && (wp[1] - 0.329_030_7).abs() < 1e-6);
    assert_eq!(mallett2019::paper_colourspace(), rt.colourspace());
    let grid = grid17();
    let (s, _) = stats(rt, &grid, mallett2019::rgb_to_sd);
    assert!(s.max_rgb <= EXACT_TOL, "max |Δrgb| {:e}", s.max_rgb);
    assert!(s.min_value >= 0.0 && s.max_value <= 1.0 + 1e-8);
    let m = Basis::srgb().round_trip_matrix(rt).unwrap();
    let off = (0..3)
        .flat_map(|i| (0..3).map(move |j| (i, j)))
        .map(|(i, j)| (m[i][j] - f64::from(u8::from(i == j))).abs())
        .fold(0.0, f64::max);
    assert!(off < 4e-8, "max |M − I| {off:e}");
    let white = rt.rgb(&[1.0; 81]).unwrap();
    assert!(max_abs_diff(&white, &[1.0; 3]) < 1e-14, "{white:?}");
    let inside: Vec<[f64; 3]> = cases("mallett2019")
        .iter()
        .filter(|c| c.inside())
        .map(|c| c.rgb)
        .collect();
    let (i, _) = stats(rt, &inside, mallett2019::rgb_to_sd);
    assert!(i.max_rgb <= EXACT_TOL);
    assert!(s.max_de < 3e-6, "ΔE2000 {}", s.max_de);
    eprintln!(
        "mallett2019/paper: 17³ grid max |Δrgb| {:.2e}, ΔE2000 max {:.2e} mean {:.2e}; \
         max |M − I| {off:.2e}; values {}..{}",
        s.max_rgb, s.max_de, s.mean_de, s.min_value, s.max_value
    );
}

/// Inside the gamut every spectrum is a reflectance, on the native grid and
/// aligned by Sprague to 1 nm (no overshoot: 0 ..= 1 + 6.3e-9); outside,
/// `Upsampled` agrees with colour's spectra on every case, every BT.2020 /
/// P3 / spectral colour is flagged (`reflectance()` is then an error), and
/// inputs with no negative component are non-negative (emission-valid).
#[test]
fn mallett_failure_is_flagged() {
    let shape = SpectralShape::new(360.0, 830.0, 1.0).unwrap();
    let (mut aligned_min, mut aligned_max) = (f64::INFINITY, f64::NEG_INFINITY);
    for rgb in grid17() {
        let u = mallett2019::upsample(rgb).unwrap();
        assert!(u.is_reflectance(), "{rgb:?}: {}..{}", u.min, u.max);
        let a = mallett2019::upsample_aligned(rgb, shape).unwrap();
        aligned_min = aligned_min.min(a.min);
        aligned_max = aligned_max.max(a.max);
    }
    eprintln!(
        "mallett2019: 17³ grid aligned to 1 nm (Sprague): values {aligned_min:.3e}..{aligned_max:.9}"
    );
    assert!(aligned_min >= 0.0 && aligned_max <= 1.0 + 1e-8);
    let mut counts: BTreeMap<String, (usize, usize)> = BTreeMap::new();
    for case in cases("mallett2019") {
        let u = mallett2019::upsample(case.rgb).unwrap();
        assert_eq!(
            u.is_reflectance(),
            colour_is_reflectance(&case.values),
            "#{}",
            case.id
        );
        assert_eq!(u.is_reflectance(), u.clone().reflectance().is_ok());
        if case.inside() {
            assert!(u.is_reflectance());
        }
        if matches!(case.group.as_str(), "bt2020" | "p3" | "spectral") {
            assert!(
                !u.is_reflectance(),
                "#{} [{}] {}..{}",
                case.id,
                case.group,
                u.min,
                u.max
            );
        }
        if case.rgb.iter().all(|&c| c >= 0.0) {
            assert!(u.is_non_negative());
        }
        let e = counts.entry(case.group.clone()).or_default();
        e.0 += 1;
        e.1 += usize::from(!u.is_reflectance());
    }
    for (g, (n, flagged)) in &counts {
        eprintln!("mallett2019: {g}: {flagged}/{n} flagged");
    }
    // A component just below 0 can still give a physical reflectance (it
    // round-trips to that out-of-gamut RGB): reported as such, not failed.
    let tiny = mallett2019::upsample([-1e-3, 0.5, 0.5]).unwrap();
    assert!(tiny.is_reflectance());
}

/// Emission = reflectance × D65: in the paper's pipeline an emitter's
/// colour (its XYZ relative to D65's, through the paper colourspace) is the
/// input RGB to 1e-6, for HDR values too; linear in RGB; `(1, 1, 1)` is D65.
#[test]
fn mallett_emission() {
    let rt = RoundTrip::mallett2019_paper();
    let d65 = data::illuminant("D65").unwrap();
    let white = mallett2019::emission([1.0; 3]).unwrap();
    let d65_values = d65.sample(white.spectrum.wavelengths()).unwrap();
    // The basis sums to 1 within 1e-5, so white is D65 to 1e-5 relative.
    for (w, s) in white.spectrum.values().iter().zip(&d65_values) {
        assert!((w - s / 100.0).abs() <= 1.1e-5 * s / 100.0, "{w} vs {s}");
    }
    // XYZ of an emitter: Σ E x̄ / Σ D65 ȳ (D65 as the reference white).
    let cmfs = Observer::Cie1931.cmfs();
    let bar = |c: usize, w: f64| cmfs.components()[c][(w - 360.0).round() as usize];
    let wl = white.spectrum.wavelengths();
    let norm: f64 = wl
        .iter()
        .zip(&d65_values)
        .map(|(&w, s)| bar(1, w) * s / 100.0)
        .sum();
    for rgb in [[0.2, 0.5, 0.9], [4.0, 2.0, 1.0], [100.0, 0.0, 30.0]] {
        let e = mallett2019::emission(rgb).unwrap();
        assert!(e.is_non_negative());
        let xyz = [0, 1, 2].map(|c| {
            wl.iter()
                .zip(e.spectrum.values())
                .map(|(&w, v)| bar(c, w) * v)
                .sum::<f64>()
                / norm
        });
        let back = rt.colourspace().xyz_to_rgb(xyz);
        let scale = rgb.iter().copied().fold(1.0, f64::max);
        assert!(
            max_abs_diff(&back, &rgb) <= EXACT_TOL * scale,
            "{rgb:?} → {back:?}"
        );
        let unit = mallett2019::emission(rgb.map(|c| c / scale)).unwrap();
        let scaled: Vec<f64> = unit.spectrum.values().iter().map(|v| v * scale).collect();
        assert!(max_abs_diff(&scaled, e.spectrum.values()) <= 1e-12 * scale);
    }
    assert!(
        !mallett2019::emission([-0.1, 0.5, 0.5])
            .unwrap()
            .is_non_negative()
    );
}

// ---------------------------------------------------------------------------
// Errors, speed
// ---------------------------------------------------------------------------

/// Non-finite input and overflow are errors, never a panic or a NaN spectrum.
#[test]
fn bad_input_is_an_error() {
    for rgb in [
        [f64::NAN, 0.0, 0.0],
        [0.0, f64::INFINITY, 0.0],
        [0.0, 0.0, f64::NEG_INFINITY],
    ] {
        assert!(smits1999::rgb_to_sd(rgb).is_err());
        assert!(mallett2019::rgb_to_sd(rgb).is_err());
        assert!(mallett2019::emission(rgb).is_err());
    }
    assert!(smits1999::rgb_to_sd([-f64::MAX, f64::MAX, f64::MAX]).is_err());
    assert!(mallett2019::rgb_to_sd([f64::MAX; 3]).is_err());
    let wrong = SampledSpectrum::new(vec![400.0, 500.0], vec![0.5, 0.5]).unwrap();
    assert!(
        RoundTrip::mallett2019_paper()
            .check([0.5; 3], &wrong)
            .is_err()
    );
}

/// Rough time per conversion (printed, not asserted: the machine is shared).
#[test]
fn time_per_conversion() {
    fn time(label: &str, n: usize, mut f: impl FnMut(usize)) {
        let t = Instant::now();
        for i in 0..n {
            f(i);
        }
        let ns = t.elapsed().as_secs_f64() * 1e9 / n as f64;
        eprintln!("time: {label}: {ns:.0} ns per conversion");
    }
    let rgb = |i: usize| {
        let x = (i % 97) as f64 / 97.0;
        [x, 1.0 - x, 0.5 * x]
    };
    let n = 100_000;
    time("smits1999::values (10 bins, no alloc)", n, |i| {
        std::hint::black_box(smits1999::values(std::hint::black_box(rgb(i))));
    });
    time("smits1999::upsample (SampledSpectrum)", n, |i| {
        std::hint::black_box(smits1999::upsample(rgb(i)).unwrap());
    });
    let basis = Basis::srgb();
    let mut out = vec![0.0; 81];
    time(
        "mallett2019 Basis::values_into (81 bins, no alloc)",
        n,
        |i| {
            basis.values_into(rgb(i), &mut out).unwrap();
            std::hint::black_box(&out);
        },
    );
    time("mallett2019::upsample (SampledSpectrum)", n, |i| {
        std::hint::black_box(mallett2019::upsample(rgb(i)).unwrap());
    });
    let shape = SpectralShape::new(360.0, 830.0, 1.0).unwrap();
    time(
        "smits1999::upsample_aligned to 360-830 @ 1 nm",
        n / 10,
        |i| {
            std::hint::black_box(smits1999::upsample_aligned(rgb(i), shape).unwrap());
        },
    );
    time(
        "mallett2019::upsample_aligned to 360-830 @ 1 nm (Sprague)",
        n / 10,
        |i| {
            std::hint::black_box(mallett2019::upsample_aligned(rgb(i), shape).unwrap());
        },
    );
}

// ---------------------------------------------------------------------------
// The front door: `prism::recovery::{Method, upsample, upsample_bounded}`
// ---------------------------------------------------------------------------

mod front_door {
    use super::*;
    use prism::Error;
    use prism::models::rgb;
    use prism::recovery::jakob2019::Jakob2019;
    use prism::recovery::{self, Method, Recovered};

    fn shapes() -> [SpectralShape; 3] {
        [
            SpectralShape::new(380.0, 780.0, 5.0).unwrap(),
            SpectralShape::new(360.0, 830.0, 1.0).unwrap(),
            SpectralShape::new(400.0, 700.0, 10.0).unwrap(),
        ]
    }

    /// BT.2020's primaries and secondaries as linear sRGB (both D65).
    fn bt2020_in_srgb() -> Vec<[f64; 3]> {
        let bt2020 = rgb::colourspace("BT.2020").unwrap();
        let srgb = rgb::colourspace("sRGB").unwrap();
        [
            [1.0, 0.0, 0.0],
            [0.0, 1.0, 0.0],
            [0.0, 0.0, 1.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 1.0],
            [1.0, 0.0, 1.0],
        ]
        .map(|c| srgb.xyz_to_rgb(bt2020.rgb_to_xyz(c)))
        .to_vec()
    }

    #[test]
    fn method_names() {
        for m in Method::ALL {
            assert_eq!(Method::from_name(m.name()).unwrap(), m);
            assert_eq!(m.to_string().parse::<Method>().unwrap(), m);
        }
        for (name, m) in [
            ("smits1999", Method::Smits1999),
            ("SMITS-1999", Method::Smits1999),
            ("Mallett_2019", Method::Mallett2019),
            ("mallett-yuksel 2019", Method::Mallett2019),
            (" jakob 2019 ", Method::Jakob2019),
            ("Jakob-Hanika (2019)", Method::Jakob2019),
        ] {
            assert_eq!(Method::from_name(name).unwrap(), m, "{name}");
        }
        for bad in ["", "smits", "jakob2020", "mallett 2019 basis"] {
            assert!(matches!(
                Method::from_name(bad),
                Err(Error::UnknownName { .. })
            ));
        }
    }

    /// The shared types have one home; the old paths still name them.
    #[test]
    fn shared_types_are_one() {
        let a: recovery::Upsampled = mallett2019::upsample([0.2; 3]).unwrap();
        let b: smits1999::Upsampled = a.clone();
        let c: mallett2019::Upsampled = b;
        assert_eq!(a, c);
        let rt: &recovery::RoundTrip = mallett2019::RoundTrip::mallett2019_paper();
        let _: recovery::RoundTripError = rt.check([0.2; 3], &a.spectrum).unwrap();
        // RoundTrip::smits1999 is colour's pipeline, as this file builds it.
        let ours = recovery::RoundTrip::smits1999();
        let here = smits_round_trip();
        assert_eq!(ours.wavelengths(), here.wavelengths());
        for i in 0..3 {
            assert_eq!(ours.weights(i), here.weights(i));
        }
        assert_eq!(ours.colourspace(), smits1999::colourspace());
    }

    fn inputs() -> Vec<[f64; 3]> {
        let mut v: Vec<[f64; 3]> = cases("smits1999").iter().map(|c| c.rgb).collect();
        v.extend(bt2020_in_srgb());
        v
    }

    /// Same spectra as the per-method functions, same ΔE as their round
    /// trips, on three shapes and all 409 reference inputs (+ BT.2020).
    #[test]
    fn agrees_with_the_per_method_functions() {
        let jakob = Jakob2019::srgb();
        for shape in shapes() {
            for rgb in inputs() {
                let s = recovery::upsample(rgb, Method::Smits1999, shape).unwrap();
                assert_eq!(s.method, Method::Smits1999);
                assert_eq!(
                    s.spectrum,
                    smits1999::rgb_to_sd_aligned(rgb, shape).unwrap()
                );
                let native = smits1999::rgb_to_sd(rgb).unwrap();
                let want = smits_round_trip().check(rgb, &native).unwrap();
                assert!((s.delta_e_2000 - want.delta_e_2000).abs() <= 1e-12);
                let u = Upsampled::new(s.spectrum.clone());
                assert_eq!((s.min, s.max), (u.min, u.max));

                let m = recovery::upsample(rgb, Method::Mallett2019, shape).unwrap();
                assert_eq!(
                    m.spectrum,
                    mallett2019::rgb_to_sd_aligned(rgb, shape).unwrap()
                );
                let native = mallett2019::rgb_to_sd(rgb).unwrap();
                let want = RoundTrip::mallett2019_paper().check(rgb, &native).unwrap();
                assert_eq!(m.delta_e_2000, want.delta_e_2000);

                let j = recovery::upsample(rgb, Method::Jakob2019, shape).unwrap();
                let (sd, de) = jakob.spectrum(rgb, shape).unwrap();
                assert_eq!(j.spectrum, sd);
                assert_eq!(j.delta_e_2000, de);
                assert_eq!(j.delta_e_2000, jakob.recover(rgb).delta_e);
                assert!(j.is_reflectance());
            }
        }
    }

    fn grid_stats(method: Method) -> (f64, f64) {
        let shape = SpectralShape::new(380.0, 780.0, 5.0).unwrap();
        let grid = grid17();
        let des: Vec<f64> = grid
            .iter()
            .map(|&rgb| recovery::upsample(rgb, method, shape).unwrap().delta_e_2000)
            .collect();
        let max = des.iter().copied().fold(0.0, f64::max);
        (max, des.iter().sum::<f64>() / des.len() as f64)
    }

    /// Over the 17³ grid, each method's documented round trip: Smits
    /// colour's 3.32 / 1.45, Mallett exact (≤ 3e-6), Jakob's table ≤ 0.05.
    #[test]
    fn round_trip_over_the_grid() {
        let (smax, smean) = grid_stats(Method::Smits1999);
        assert!((3.32..3.321).contains(&smax) && (1.452..1.453).contains(&smean));
        let (mmax, _) = grid_stats(Method::Mallett2019);
        assert!(mmax < 3e-6, "Mallett {mmax:e}");
        let (jmax, jmean) = grid_stats(Method::Jakob2019);
        assert!(jmax < 0.05 && jmean < 0.01, "Jakob {jmax} / {jmean}");
        eprintln!(
            "front door, 17³ grid ΔE2000 max/mean: Smits {smax:.4}/{smean:.4}, \
             Mallett {mmax:.2e}, Jakob {jmax:.4}/{jmean:.4}"
        );
    }

    /// BT.2020 green (and the other BT.2020 primaries, as sRGB) is refused by
    /// every method's bounded variant: Smits and Mallett because the
    /// spectrum goes negative, Jakob because no sigmoid reaches it.
    #[test]
    fn bounded_refuses_bt2020() {
        let shape = SpectralShape::new(380.0, 780.0, 5.0).unwrap();
        let green = bt2020_in_srgb()[1];
        assert!(green[0] < -0.5 && green[1] > 1.0, "{green:?}");
        for m in Method::ALL {
            for bound in [0.01, 1.0] {
                let r = recovery::upsample_bounded(green, m, shape, bound);
                assert!(matches!(r, Err(Error::OutOfDomain { .. })), "{m}: {r:?}");
            }
            // Unbounded: returned, with the miss visible.
            let r = recovery::upsample(green, m, shape).unwrap();
            assert!(!r.is_reflectance() || r.delta_e_2000 > 1.0, "{m}: {r:?}");
            for c in bt2020_in_srgb().into_iter().take(3) {
                assert!(
                    recovery::upsample_bounded(c, m, shape, 1.0).is_err(),
                    "{m} {c:?}"
                );
            }
        }
        let r = recovery::upsample(green, Method::Jakob2019, shape).unwrap();
        assert!(r.delta_e_2000 > 10.0 && r.is_reflectance());
        let r = recovery::upsample(green, Method::Mallett2019, shape).unwrap();
        assert!(r.delta_e_2000 < 1e-5 && r.min < -0.1);
    }

    /// Inside the gamut the bounded variant returns what `upsample` does
    /// (Jakob possibly refined below the bound); Smits's red exceeds 1 and
    /// is refused; a bad bound is an error.
    #[test]
    fn bounded_accepts_what_each_method_reaches() {
        let shape = SpectralShape::new(380.0, 780.0, 5.0).unwrap();
        let rgb = [0.2, 0.5, 0.3];
        let m = recovery::upsample_bounded(rgb, Method::Mallett2019, shape, 1e-5).unwrap();
        assert_eq!(
            m,
            recovery::upsample(rgb, Method::Mallett2019, shape).unwrap()
        );
        let s = recovery::upsample_bounded([0.5; 3], Method::Smits1999, shape, 0.1).unwrap();
        assert!(s.delta_e_2000 < 0.1);
        assert!(recovery::upsample_bounded(rgb, Method::Smits1999, shape, 1e-3).is_err());
        assert!(
            recovery::upsample_bounded([1.0, 0.0, 0.0], Method::Smits1999, shape, 10.0).is_err()
        );
        // Jakob: every 17³ grid point reaches 0.01 (table, refined by a fit).
        for rgb in grid17().into_iter().step_by(7) {
            let j = recovery::upsample_bounded(rgb, Method::Jakob2019, shape, 0.01)
                .unwrap_or_else(|e| panic!("{rgb:?}: {e}"));
            assert!(j.delta_e_2000 <= 0.01 && j.is_reflectance());
        }
        for m in Method::ALL {
            for bad in [f64::NAN, -1.0, f64::NEG_INFINITY] {
                assert!(recovery::upsample_bounded(rgb, m, shape, bad).is_err());
            }
            assert!(
                recovery::upsample_bounded(rgb, m, shape, f64::INFINITY).is_ok()
                    || m == Method::Smits1999
            );
        }
    }

    /// NaN / ±∞ are errors, huge values errors or results — never a panic,
    /// never a NaN in a returned spectrum.
    #[test]
    fn no_panic_on_bad_input() {
        let shape = SpectralShape::new(380.0, 780.0, 5.0).unwrap();
        let bad = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        for m in Method::ALL {
            for &v in &bad {
                for i in 0..3 {
                    let mut rgb = [0.5; 3];
                    rgb[i] = v;
                    assert!(matches!(
                        recovery::upsample(rgb, m, shape),
                        Err(Error::OutOfDomain { .. })
                    ));
                    assert!(recovery::upsample_bounded(rgb, m, shape, 1.0).is_err());
                }
            }
            for rgb in [
                [f64::MAX; 3],
                [-f64::MAX, f64::MAX, 0.0],
                [1e300, -1e300, 1e-300],
                [f64::MIN_POSITIVE, 0.0, -0.0],
                [-5.0, -5.0, -5.0],
                [1e6, 0.0, 0.0],
            ] {
                if let Ok(Recovered {
                    spectrum,
                    delta_e_2000,
                    min,
                    max,
                    ..
                }) = recovery::upsample(rgb, m, shape)
                {
                    assert!(
                        spectrum.values().iter().all(|v| v.is_finite()),
                        "{m} {rgb:?}"
                    );
                    assert!(!delta_e_2000.is_nan() && min <= max, "{m} {rgb:?}");
                }
                let _ = recovery::upsample_bounded(rgb, m, shape, 0.5);
            }
        }
    }
}

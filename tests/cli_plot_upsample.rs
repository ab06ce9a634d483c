//! `prism upsample` and `prism plot`, run as a user would (assert_cmd).
//!
//! Expected numbers come from prism's library, computed here — never from
//! the CLI's own output.

use std::path::{Path, PathBuf};

use prism::adaptation::ChromaticAdaptationTransform;
use prism::colorimetry::{Observer, Tristimulus, TristimulusMethod};
use prism::models::{cie_xyy, rgb};
use prism::recovery::{Method, RoundTrip, upsample};
use prism::spectra::{SampledSpectrum, SpectralShape, read_csv_str};

mod common;
use common::{floats, json, temp_dir, write_file};

/// `prism args…` in `dir`, stdin empty: (exit code, stdout, stderr).
fn run(args: &[&str], dir: &Path) -> (i32, String, String) {
    common::run(args, Some(dir), None)
}

/// `prism args…` in `dir` must fail with `code`, one stderr line holding
/// every needle.
fn fails(args: &[&str], dir: &Path, code: i32, needles: &[&str]) -> String {
    common::fails(args, Some(dir), code, needles)
}

fn files_in(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    v.sort();
    v
}

fn srgb() -> &'static rgb::RgbColourspace {
    rgb::colourspace("srgb").unwrap()
}

/// What `prism color FILE --reflectance --illuminant D65` computes, by the
/// library: ASTM E308 under D65, the perfect reflector's white, CAT02 to
/// sRGB's white, encoded.
fn library_reflectance_srgb(sd: &SampledSpectrum) -> [f64; 3] {
    let d65 = prism::data::illuminant("D65").unwrap();
    let t = Tristimulus::new(Observer::Cie1931, Some(d65), TristimulusMethod::AstmE308).unwrap();
    let xyz = t.xyz(sd).unwrap().to_unit_scale();
    let perfect = SampledSpectrum::new(sd.wavelengths().to_vec(), vec![1.0; sd.len()])
        .unwrap()
        .with_interpolation(sd.interpolation())
        .with_extrapolation(sd.extrapolation());
    let white = t.xyz(&perfect).unwrap().to_unit_scale();
    let cs = srgb();
    let linear = cs.xyz_to_rgb_adapted(
        xyz,
        cie_xyy::xyz_to_xy(white),
        ChromaticAdaptationTransform::Cat02,
    );
    cs.transfer().encode3(linear)
}

const RGBS: [(&str, [f64; 3]); 4] = [
    ("0.2,0.4,0.6", [0.2, 0.4, 0.6]),
    ("0.9,0.1,0.3", [0.9, 0.1, 0.3]),
    ("0.5,0.5,0.5", [0.5, 0.5, 0.5]),
    ("#336699", [0.2, 0.4, 0.6]),
];

fn shape() -> SpectralShape {
    SpectralShape::new(380.0, 780.0, 5.0).unwrap()
}

/// Upsample RGBS with `method` into `dir/name`; the spectra as read back.
fn upsample_csv(dir: &Path, method: &str, name: &str) -> (Vec<SampledSpectrum>, String) {
    let mut args = vec!["upsample", "--method", method, "-o", name];
    args.extend(RGBS.iter().map(|(a, _)| *a));
    let (c, out, err) = run(&args, dir);
    assert_eq!(c, 0, "{err}");
    assert!(out.is_empty(), "with -o, nothing on stdout: {out}");
    let text = std::fs::read_to_string(dir.join(name)).unwrap();
    let spectra = read_csv_str(&text).expect("the library reads the CSV");
    assert_eq!(spectra.len(), RGBS.len());
    assert_eq!(spectra[0].name, "0.2 0.4 0.6");
    assert_eq!(spectra[3].name, "#336699");
    (spectra.into_iter().map(|n| n.spectrum).collect(), err)
}

#[test]
fn upsample_csv_is_the_library_spectrum_and_reads_back_through_color() {
    let d = temp_dir();
    for method in ["jakob2019", "mallett2019", "smits1999"] {
        let name = format!("{method}.csv");
        let (spectra, err) = upsample_csv(d.path(), method, &name);
        let m = Method::from_name(method).unwrap();
        // One ΔE line per RGB on stderr, naming the RGB and the method.
        assert_eq!(err.lines().count(), RGBS.len(), "{err}");
        for ((arg, given), sd) in RGBS.iter().zip(&spectra) {
            let linear = srgb().transfer().decode3(*given);
            let lib = upsample(linear, m, shape()).unwrap();
            assert_eq!(sd.wavelengths(), lib.spectrum.wavelengths());
            for (a, b) in sd.values().iter().zip(lib.spectrum.values()) {
                assert!(
                    (a - b).abs() <= 1e-15 * b.abs().max(1.0),
                    "{method} {arg}: {a} vs {b}"
                );
            }
            let line = err
                .lines()
                .find(|l| l.contains(&format!("'{arg}'")))
                .unwrap_or_else(|| panic!("{method}: no ΔE line for {arg}: {err}"));
            assert!(line.contains("ΔE2000") && line.contains(m.name()), "{line}");
            let shown: f64 = line
                .rsplit("= ")
                .next()
                .unwrap()
                .split(';')
                .next()
                .unwrap()
                .parse()
                .unwrap();
            assert!(
                (shown - lib.delta_e_2000).abs() <= 1e-6 * lib.delta_e_2000.max(1e-12),
                "{line} vs {}",
                lib.delta_e_2000
            );
        }
        // Fed back to `prism color`: what the library computes from that file.
        let (c, out, err) = run(
            &[
                "color",
                &name,
                "--reflectance",
                "--illuminant",
                "D65",
                "--format",
                "json",
            ],
            d.path(),
        );
        assert_eq!(c, 0, "{err}");
        let v = json(&out);
        let objects = v.as_array().unwrap();
        assert_eq!(objects.len(), RGBS.len());
        for ((o, sd), (arg, given)) in objects.iter().zip(&spectra).zip(RGBS) {
            let got = floats(&o["RGB"]);
            let want = library_reflectance_srgb(sd);
            for k in 0..3 {
                assert!(
                    (got[k] - want[k]).abs() < 1e-9,
                    "{method} {arg}: {got:?} vs {want:?}"
                );
                // Every method gives the colour back (Smits approximately).
                let tol = if method == "smits1999" { 0.03 } else { 2e-3 };
                assert!(
                    (got[k] - given[k]).abs() < tol,
                    "{method} {arg}: {got:?} vs {given:?}"
                );
            }
        }
    }
}

#[test]
fn mallett_round_trip_is_exact() {
    let d = temp_dir();
    let (spectra, _) = upsample_csv(d.path(), "mallett2019", "m.csv");
    // In the library's own (the paper's) pipeline: exact.
    for (sd, (arg, given)) in spectra.iter().zip(RGBS) {
        let linear = srgb().transfer().decode3(given);
        let back = RoundTrip::mallett2019_paper().rgb(sd.values()).unwrap();
        for k in 0..3 {
            assert!(
                (back[k] - linear[k]).abs() < 1e-5,
                "{arg}: {back:?} vs {linear:?}"
            );
        }
    }
    // Through `prism color` (ASTM E308 weights, CAT02): to 1e-4 in linear RGB.
    let (c, out, err) = run(
        &[
            "color",
            "m.csv",
            "--reflectance",
            "--illuminant",
            "D65",
            "--format",
            "json",
            "--to",
            "rgb",
        ],
        d.path(),
    );
    assert_eq!(c, 0, "{err}");
    let v = json(&out);
    for (o, (arg, given)) in v.as_array().unwrap().iter().zip(RGBS) {
        let got = srgb()
            .transfer()
            .decode3(floats(&o["RGB"]).try_into().unwrap());
        let want = srgb().transfer().decode3(given);
        for k in 0..3 {
            assert!(
                (got[k] - want[k]).abs() < 1e-4,
                "{arg}: {got:?} vs {want:?}"
            );
        }
    }
}

#[test]
fn upsample_json_holds_spectrum_and_delta_e() {
    let d = temp_dir();
    let (c, out, err) = run(
        &[
            "upsample",
            "0.2,0.4,0.6",
            "#ff0000",
            "--format",
            "json",
            "--shape",
            "400,700,10",
        ],
        d.path(),
    );
    assert_eq!(c, 0, "{err}");
    assert!(err.is_empty(), "JSON: ΔE inside, nothing on stderr: {err}");
    let v = json(&out);
    let objects = v.as_array().unwrap();
    assert_eq!(objects.len(), 2);
    let grid = SpectralShape::new(400.0, 700.0, 10.0).unwrap();
    for (o, given) in objects.iter().zip([[0.2, 0.4, 0.6], [1.0, 0.0, 0.0]]) {
        assert_eq!(o["method"], "Jakob2019");
        assert_eq!(o["colourspace"], "sRGB");
        assert_eq!(floats(&o["RGB"]), given.to_vec());
        let lib = upsample(srgb().transfer().decode3(given), Method::Jakob2019, grid).unwrap();
        assert_eq!(floats(&o["wavelengths"]), grid.wavelengths());
        assert_eq!(floats(&o["values"]), lib.spectrum.values());
        assert_eq!(o["delta_e_2000"].as_f64().unwrap(), lib.delta_e_2000);
        assert_eq!(o["is_reflectance"].as_bool().unwrap(), lib.is_reflectance());
    }
    // --linear takes the components as they are.
    let (c, out, _) = run(
        &["upsample", "0.2,0.4,0.6", "--linear", "--format", "json"],
        d.path(),
    );
    assert_eq!(c, 0);
    let v = json(&out);
    let lib = upsample([0.2, 0.4, 0.6], Method::Jakob2019, shape()).unwrap();
    assert_eq!(floats(&v[0]["values"]), lib.spectrum.values());
}

#[test]
fn max_delta_e_miss_is_an_error_naming_the_rgb() {
    let d = temp_dir();
    // Smits misses 0.2,0.4,0.6 by ΔE ≈ 1.25.
    let lib = upsample(
        srgb().transfer().decode3([0.2, 0.4, 0.6]),
        Method::Smits1999,
        shape(),
    )
    .unwrap();
    let shown = format!("{:.6}", lib.delta_e_2000);
    fails(
        &[
            "upsample",
            "0.5,0.5,0.5",
            "0.2,0.4,0.6",
            "--method",
            "smits1999",
            "--max-delta-e",
            "0.5",
            "-o",
            "out.csv",
        ],
        d.path(),
        1,
        &["0.2,0.4,0.6", "ΔE2000", &shown, "0.5"],
    );
    assert!(
        files_in(d.path()).is_empty(),
        "a failing run leaves nothing"
    );
    // Within the bound: fine.
    let (c, out, err) = run(
        &[
            "upsample",
            "0.2,0.4,0.6",
            "--method",
            "mallett2019",
            "--max-delta-e",
            "0.001",
        ],
        d.path(),
    );
    assert_eq!(c, 0, "{err}");
    assert!(out.starts_with("wavelength,0.2 0.4 0.6\n380,"), "{out}");
    assert_eq!(out.lines().count(), 82);
}

#[test]
fn upsample_usage_errors() {
    let d = temp_dir();
    fails(
        &["upsample", "0.2,0.4,0.6", "--colourspace", "display-p3"],
        d.path(),
        2,
        &["display-p3", "sRGB"],
    );
    fails(
        &["upsample", "0.2,0.4,0.6", "--colourspace", "nope"],
        d.path(),
        2,
        &["nope", "sRGB"],
    );
    fails(
        &["upsample", "0.2,0.4"],
        d.path(),
        2,
        &["'0.2,0.4'", "#rrggbb"],
    );
    fails(&["upsample", "0.2,x,0.4"], d.path(), 2, &["'0.2,x,0.4'"]);
    fails(&["upsample", "#12345"], d.path(), 2, &["#12345"]);
    fails(
        &["upsample", "0.2,0.4,0.6", "--shape", "380,780"],
        d.path(),
        2,
        &["380,780", "start,end,interval"],
    );
    fails(
        &["upsample", "0.2,0.4,0.6", "--method", "magic"],
        d.path(),
        2,
        &["magic", "jakob2019"],
    );
    fails(
        &["upsample", "0.2,0.4,0.6", "--max-delta-e", "-1"],
        d.path(),
        2,
        &["-1"],
    );
}

const PNG_SIGNATURE: [u8; 8] = [0x89, b'P', b'N', b'G', 0x0d, 0x0a, 0x1a, 0x0a];

#[test]
fn plot_writes_a_png() {
    let d = temp_dir();
    let (c, out, err) = run(&["plot", "D65", "A", "FL11", "-o", "p.png"], d.path());
    assert_eq!(c, 0, "{err}");
    assert!(out.is_empty() && err.is_empty(), "{out}{err}");
    let bytes = std::fs::read(d.path().join("p.png")).unwrap();
    assert!(bytes.len() > 10_000, "{} bytes", bytes.len());
    assert_eq!(bytes[..8], PNG_SIGNATURE);
    assert_eq!(&bytes[12..16], b"IHDR");
    let width = u32::from_be_bytes(bytes[16..20].try_into().unwrap());
    let height = u32::from_be_bytes(bytes[20..24].try_into().unwrap());
    assert_eq!((width, height), (1500, 680));
    assert_eq!(&bytes[bytes.len() - 8..bytes.len() - 4], b"IEND");
    // Only the image: the temporary file was renamed.
    assert_eq!(files_in(d.path()), vec![d.path().join("p.png")]);
}

#[test]
fn plot_writes_an_svg_of_files_and_names() {
    let d = temp_dir();
    write_file(
        d.path(),
        "two.csv",
        "wavelength,flat,ramp\n400,0.5,0.1\n500,0.5,0.4\n600,0.5,0.7\n700,0.5,0.9\n",
    );
    let (c, _, err) = run(
        &[
            "plot",
            "two.csv",
            "planck:2700",
            "--normalise",
            "-o",
            "p.svg",
        ],
        d.path(),
    );
    assert_eq!(c, 0, "{err}");
    let svg = std::fs::read_to_string(d.path().join("p.svg")).unwrap();
    assert!(svg.contains("<svg"), "{}", &svg[..200.min(svg.len())]);
    for label in ["flat", "ramp", "planck:2700", "CIE 1931", "sRGB"] {
        assert!(svg.contains(label), "SVG lacks {label}");
    }
    // An upsampled spectrum plots too.
    let (c, _, err) = run(&["upsample", "0.9,0.1,0.3", "-o", "u.csv"], d.path());
    assert_eq!(c, 0, "{err}");
    let (c, _, err) = run(&["plot", "u.csv", "-o", "u.png"], d.path());
    assert_eq!(c, 0, "{err}");
}

#[test]
fn plot_bad_inputs_name_the_file_and_leave_nothing() {
    let d = temp_dir();
    write_file(d.path(), "bad.csv", "wavelength,x\n400,0.5\n500,abc\n");
    write_file(d.path(), "keep.png", "old");
    fails(
        &["plot", "bad.csv", "-o", "keep.png"],
        d.path(),
        1,
        &["bad.csv", "abc"],
    );
    fails(
        &["plot", "missing.csv", "-o", "keep.png"],
        d.path(),
        1,
        &["missing.csv"],
    );
    fails(
        &["plot", "D65", "nope:1", "-o", "keep.png"],
        d.path(),
        2,
        &["nope:1"],
    );
    assert_eq!(
        std::fs::read(d.path().join("keep.png")).unwrap(),
        b"old",
        "not clobbered"
    );
    assert_eq!(
        files_in(d.path()),
        vec![d.path().join("bad.csv"), d.path().join("keep.png")]
    );
}

/// Regression: values near f64::MAX made the padded axis range ∞ and the
/// chart's tick search never returned; now an error naming the value.
#[test]
fn plot_values_too_large_to_plot_are_an_error() {
    let d = temp_dir();
    let text = "wavelength,x\n400,1.7e308\n500,1.7e308\n600,1.7e308\n";
    write_file(d.path(), "huge.csv", text);
    fails(
        &["plot", "huge.csv", "-o", "out.png"],
        d.path(),
        1,
        &["huge.csv", "too large to plot"],
    );
    assert_eq!(files_in(d.path()), vec![d.path().join("huge.csv")]);
}

#[test]
fn plot_unwritable_output_fails_and_leaves_nothing() {
    let d = temp_dir();
    for out in ["no/such/dir/p.png", "no/such/dir/p.svg"] {
        fails(&["plot", "D65", "-o", out], d.path(), 1, &[out]);
    }
    std::fs::create_dir(d.path().join("adir.png")).unwrap();
    fails(
        &["plot", "D65", "-o", "adir.png"],
        d.path(),
        1,
        &["adir.png", "directory"],
    );
    assert_eq!(files_in(d.path()), vec![d.path().join("adir.png")]);
    assert!(files_in(&d.path().join("adir.png")).is_empty());
    // Not an image format: a usage error.
    fails(
        &["plot", "D65", "-o", "p.jpg"],
        d.path(),
        2,
        &["p.jpg", ".png", ".svg"],
    );
    assert_eq!(files_in(d.path()), vec![d.path().join("adir.png")]);
}

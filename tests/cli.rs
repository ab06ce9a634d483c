//! The `prism` binary, run as a user would (assert_cmd).
//!
//! Expected numbers come from prism's library, computed here — never from
//! the CLI's own output.

use prism::colorimetry::{Observer, Tristimulus, TristimulusMethod, emissive_xyz_relative};
use prism::difference::{DeltaE, delta_e};
use prism::models::{cie_lab, rgb};

mod common;
use common::{all_close, assert_all_close, fails, floats, json, run, temp_dir, write_file};

// ---------------------------------------------------------------- basics

#[test]
fn version_and_help() {
    let (c, out, _) = run(&["--version"], None, None);
    assert_eq!(c, 0);
    assert_eq!(out.trim(), format!("prism {}", env!("CARGO_PKG_VERSION")));
    let (c, out, _) = run(&["--help"], None, None);
    assert_eq!(c, 0);
    for sub in ["color", "convert", "delta-e", "list"] {
        assert!(out.contains(sub), "{sub} in --help: {out}");
        let (c, out, _) = run(&[sub, "--help"], None, None);
        assert_eq!(c, 0, "{sub} --help");
        assert!(out.contains("Usage: prism"), "{sub} --help: {out}");
    }
    // clap's own usage errors exit 2.
    let (c, _, err) = run(&["color", "--no-such-option", "D65"], None, None);
    assert_eq!(c, 2, "{err}");
    let (c, _, _) = run(&["color"], None, None);
    assert_eq!(c, 2);
}

#[test]
fn d65_emission_json_has_every_key_and_y_100() {
    let (c, out, err) = run(&["color", "D65", "--format", "json"], None, None);
    assert_eq!(c, 0, "{err}");
    let v = json(&out);
    let o = &v.as_array().unwrap()[0];
    for key in [
        "name",
        "XYZ",
        "xyY",
        "Lab",
        "Luv",
        "LCh",
        "RGB",
        "colourspace",
        "hex",
        "in_gamut",
        "HSV",
        "HSL",
        "CMY",
        "CMYK",
        "CCT",
        "dominant_wavelength",
    ] {
        assert!(o.get(key).is_some(), "key {key} in {o}");
    }
    assert_eq!(o["name"], "D65");
    assert_eq!(o["colourspace"], "sRGB");
    assert_eq!(o["hex"], "#ffffff");
    assert_eq!(o["in_gamut"], true);
    assert_eq!(o["CCT"]["method"], "Ohno 2013");
    let xyz = floats(&o["XYZ"]);
    assert_eq!(xyz[1], 100.0);
    let d65 = prism::data::illuminant("D65").unwrap();
    let expected = emissive_xyz_relative(d65, Observer::Cie1931, TristimulusMethod::AstmE308)
        .unwrap()
        .to_array();
    assert_all_close(&xyz, &expected, 1e-12, "XYZ");
    // Lab relative to sRGB's white: near-neutral.
    let lab = floats(&o["Lab"]);
    assert!((lab[0] - 100.0).abs() < 1e-9 && lab[1].abs() < 0.05 && lab[2].abs() < 0.05);
    let cct = o["CCT"]["K"].as_f64().unwrap();
    assert!((cct - 6504.0).abs() < 2.0, "{cct}");
}

#[test]
fn several_named_inputs_and_fields() {
    let (c, out, err) = run(
        &[
            "color",
            "D65",
            "fl11",
            "planck:2700",
            "daylight:5000",
            "--to",
            "xyz,cct",
            "--format",
            "json",
        ],
        None,
        None,
    );
    assert_eq!(c, 0, "{err}");
    let v = json(&out);
    let a = v.as_array().unwrap();
    assert_eq!(a.len(), 4);
    assert_eq!(a[1]["name"], "FL11");
    let keys: Vec<&String> = a[0].as_object().unwrap().keys().collect();
    assert_eq!(keys.len(), 3, "name, XYZ, CCT only: {keys:?}");
    let k = a[2]["CCT"]["K"].as_f64().unwrap();
    assert!((k - 2700.0).abs() < 1.0, "planck:2700 → {k}");
    let k = a[3]["CCT"]["K"].as_f64().unwrap();
    assert!((k - 5000.0).abs() < 10.0, "daylight:5000 → {k}");
}

#[test]
fn absolute_emission_scales_by_683() {
    let dir = temp_dir();
    // 1 W/nm flat over 360–830 nm at 5 nm.
    let mut csv = String::from("wavelength,flat\n");
    for w in (360..=830).step_by(5) {
        csv.push_str(&format!("{w},1\n"));
    }
    write_file(dir.path(), "flat.csv", &csv);
    let (c, out, err) = run(
        &[
            "color",
            "flat.csv",
            "--absolute",
            "--format",
            "json",
            "--method",
            "integration",
        ],
        Some(dir.path()),
        None,
    );
    assert_eq!(c, 0, "{err}");
    let y = floats(&json(&out)[0]["XYZ"])[1];
    let sd = prism::spectra::read_csv_str(&csv)
        .unwrap()
        .remove(0)
        .spectrum;
    let expected = prism::colorimetry::emissive_xyz_absolute(
        &sd,
        Observer::Cie1931,
        TristimulusMethod::Integration,
    )
    .unwrap()
    .y;
    assert_all_close(&[y], &[expected], 1e-12, "absolute Y");
    assert!(y > 683.0 * 100.0, "absolute, not Y = 100: {y}");
}

/// The ColorChecker as a user's CSV file → the library's Tristimulus XYZ.
#[test]
fn reflectance_csv_matches_library_tristimulus() {
    let dir = temp_dir();
    let patches = prism::data::colorchecker();
    let mut csv = String::from("wavelength");
    for p in patches {
        csv.push_str(&format!(",{}", p.name));
    }
    csv.push('\n');
    let wl = patches[0].spectrum.wavelengths();
    for (i, w) in wl.iter().enumerate() {
        csv.push_str(&w.to_string());
        for p in patches {
            csv.push_str(&format!(",{}", p.spectrum.values()[i]));
        }
        csv.push('\n');
    }
    write_file(dir.path(), "checker.csv", &csv);
    for (illuminant, observer, method, obs_name, method_name) in [
        (
            "D65",
            Observer::Cie1931,
            TristimulusMethod::AstmE308,
            "1931",
            "astm-e308",
        ),
        (
            "FL11",
            Observer::Cie1964,
            TristimulusMethod::Integration,
            "1964",
            "integration",
        ),
    ] {
        let (c, out, err) = run(
            &[
                "color",
                "checker.csv",
                "--reflectance",
                "--illuminant",
                illuminant,
                "--observer",
                obs_name,
                "--method",
                method_name,
                "--format",
                "json",
            ],
            Some(dir.path()),
            None,
        );
        assert_eq!(c, 0, "{err}");
        let v = json(&out);
        let rows = v.as_array().unwrap();
        assert_eq!(rows.len(), 24);
        let t = Tristimulus::new(
            observer,
            Some(prism::data::illuminant(illuminant).unwrap()),
            method,
        )
        .unwrap();
        for (row, p) in rows.iter().zip(patches) {
            assert_eq!(row["name"], p.name.as_str());
            let expected = t.xyz(&p.spectrum).unwrap().to_array();
            let got = floats(&row["XYZ"]);
            assert_all_close(&got, &expected, 1e-9, &p.name);
        }
    }
    // Built-in patches give the same numbers as the file.
    let (c, out, err) = run(
        &[
            "color",
            "--reflectance",
            "colorchecker:dark skin",
            "--format",
            "json",
        ],
        None,
        None,
    );
    assert_eq!(c, 0, "{err}");
    let got = floats(&json(&out)[0]["XYZ"]);
    assert_all_close(&got, &[10.97086, 9.70279, 6.05563], 1e-5, "XYZ");
}

#[test]
fn reflectance_perfect_white_is_y_100_and_lab_100() {
    let dir = temp_dir();
    let mut csv = String::from("wavelength,white\n");
    for w in (380..=780).step_by(10) {
        csv.push_str(&format!("{w},1.0\n"));
    }
    write_file(dir.path(), "white.csv", &csv);
    let (c, out, err) = run(
        &[
            "color",
            "white.csv",
            "--reflectance",
            "--illuminant",
            "A",
            "--format",
            "json",
        ],
        Some(dir.path()),
        None,
    );
    assert_eq!(c, 0, "{err}");
    let o = &json(&out)[0];
    let xyz = floats(&o["XYZ"]);
    assert!((xyz[1] - 100.0).abs() < 1e-9, "{xyz:?}");
    let lab = floats(&o["Lab"]);
    assert!(
        all_close(&lab, &[100.0, 0.0, 0.0], 1e-9),
        "Lab against the illuminant's white: {lab:?}"
    );
    // Adapted (CAT02) to sRGB's D65 white: white RGB.
    let rgb = floats(&o["RGB"]);
    assert_all_close(&rgb, &[1.0, 1.0, 1.0], 1e-3, "RGB");
    assert_eq!(o["hex"], "#ffffff");
    // Without adaptation, the perfect reflector under A is orange in sRGB.
    let (_, out, _) = run(
        &[
            "color",
            "white.csv",
            "--reflectance",
            "--illuminant",
            "A",
            "--adaptation",
            "none",
            "--format",
            "json",
        ],
        Some(dir.path()),
        None,
    );
    let rgb = floats(&json(&out)[0]["RGB"]);
    assert!(rgb[0] > 1.1 && rgb[2] < 0.6, "{rgb:?}");
}

#[test]
fn json_input_and_stdin_and_csv_output() {
    let dir = temp_dir();
    let d65 = prism::data::illuminant("D65").unwrap();
    let spectrum = serde_json::json!({
        "name": "my d65",
        "wavelengths": d65.wavelengths(),
        "values": d65.values(),
    });
    write_file(dir.path(), "d65.json", &spectrum.to_string());
    let (c, out, err) = run(
        &["color", "d65.json", "--format", "json"],
        Some(dir.path()),
        None,
    );
    assert_eq!(c, 0, "{err}");
    let a = json(&out);
    assert_eq!(a[0]["name"], "my d65");
    assert_eq!(floats(&a[0]["XYZ"])[1], 100.0);
    // A shape-given array, from stdin.
    let arr =
        serde_json::json!([{"name": "flat", "shape": [380, 780, 5], "values": vec![1.0; 81]}]);
    let (c, out, err) = run(
        &["color", "-", "--format", "csv", "--to", "xyz"],
        None,
        Some(&arr.to_string()),
    );
    assert_eq!(c, 0, "{err}");
    let mut lines = out.lines();
    assert_eq!(lines.next(), Some("name,XYZ_X,XYZ_Y,XYZ_Z"));
    assert!(lines.next().unwrap().starts_with("flat,"));
    // CSV on stdin, semicolon-delimited, with a comment line.
    let text = "# comment\nwavelength;a\n380;1\n480;1\n580;1\n680;1\n780;1\n830;1\n";
    let (c, out, err) = run(
        &["color", "-", "--method", "integration", "--format", "json"],
        None,
        Some(text),
    );
    assert_eq!(c, 0, "{err}");
    assert_eq!(json(&out)[0]["name"], "a");
}

#[test]
fn table_output_is_readable() {
    let (c, out, err) = run(&["color", "D65", "FL2", "--format", "table"], None, None);
    assert_eq!(c, 0, "{err}");
    assert!(
        out.contains("D65") && out.contains("FL2") && out.contains("XYZ"),
        "{out}"
    );
    assert!(
        !out.contains('\x1b'),
        "no ANSI codes when stdout is not a terminal"
    );
}

#[test]
fn output_file_is_written_atomically() {
    let dir = temp_dir();
    let (c, out, err) = run(&["color", "D65", "-o", "out.json"], Some(dir.path()), None);
    assert_eq!(c, 0, "{err}");
    assert!(out.is_empty());
    let text = std::fs::read_to_string(dir.path().join("out.json")).unwrap();
    assert_eq!(json(&text)[0]["name"], "D65");
}

// ---------------------------------------------------------------- convert, delta-e, list

#[test]
fn convert_srgb_red_to_lab_matches_library() {
    let srgb = rgb::colourspace("srgb").unwrap();
    let xyz = srgb.encoded_to_xyz([1.0, 0.0, 0.0]);
    let lab = cie_lab::xyz_to_lab(xyz, srgb.white_xyz());
    for input in ["#ff0000", "1,0,0"] {
        let (c, out, err) = run(
            &[
                "convert",
                "--from",
                "srgb",
                "--to",
                "lab,xyz,hex",
                input,
                "--format",
                "json",
            ],
            None,
            None,
        );
        assert_eq!(c, 0, "{err}");
        let o = &json(&out)[0];
        assert!(all_close(&floats(&o["Lab"]), &lab, 1e-12), "{o}");
        assert!(all_close(&floats(&o["XYZ"]), &xyz, 1e-12), "{o}");
        assert_eq!(o["hex"], "#ff0000");
    }
    // And back, with a negative component, several values, CSV.
    let (c, out, err) = run(
        &[
            "convert",
            "--from",
            "lab",
            "--to",
            "linear-srgb",
            "50,-20,10",
            "60,30,-5",
            "--format",
            "csv",
        ],
        None,
        None,
    );
    assert_eq!(c, 0, "{err}");
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines[0], "linear sRGB_R,linear sRGB_G,linear sRGB_B");
    assert_eq!(lines.len(), 3);
    let got: Vec<f64> = lines[1].split(',').map(|x| x.parse().unwrap()).collect();
    let expected = srgb.xyz_to_rgb(cie_lab::lab_to_xyz([50.0, -20.0, 10.0], srgb.white_xyz()));
    assert_all_close(&got, &expected, 1e-12, "RGB");
}

#[test]
fn convert_reads_stdin_lines() {
    let (c, out, err) = run(
        &[
            "convert", "--from", "hex", "--to", "srgb", "--format", "json",
        ],
        None,
        Some("#ffffff\n\n#000000\n"),
    );
    assert_eq!(c, 0, "{err}");
    let v = json(&out);
    assert_eq!(v.as_array().unwrap().len(), 2);
    assert_all_close(&floats(&v[1]["sRGB"]), &[0.0, 0.0, 0.0], 1e-12, "sRGB");
    let (c, out, err) = run(
        &["convert", "--from", "srgb", "--to", "hex"],
        None,
        Some("0.5,0.5,0.5\n1,x,2\n"),
    );
    assert_eq!(c, 1, "bad data on stdin: {err}");
    assert!(out.is_empty());
    assert!(err.contains("<stdin>:2") && err.contains("'x'"), "{err}");
}

#[test]
fn convert_usage_errors() {
    fails(
        &["convert", "--from", "foo", "--to", "lab", "1,2,3"],
        None,
        2,
        &["'foo'", "xyz"],
    );
    fails(
        &["convert", "--from", "lab", "--to", "srgb", "1,2"],
        None,
        2,
        &["'1,2'", "3"],
    );
    fails(
        &["convert", "--from", "lab", "--to", "srgb", "1,nan,2"],
        None,
        2,
        &["'nan'", "finite"],
    );
    fails(
        &["convert", "--from", "lab", "--to", "srgb", "#ff0000"],
        None,
        2,
        &["#ff0000", "--from hex"],
    );
}

#[test]
fn delta_e_matches_library() {
    let (a, b) = ([50.0, 2.6772, -79.7751], [50.0, 0.0, -82.7485]);
    for (name, method) in [
        ("2000", DeltaE::default()),
        ("1976", DeltaE::from_name("cie1976").unwrap()),
        ("1994", DeltaE::from_name("cie1994").unwrap()),
        ("cmc", DeltaE::from_name("cmc").unwrap()),
    ] {
        let (c, out, err) = run(
            &[
                "delta-e",
                "50,2.6772,-79.7751",
                "50,0,-82.7485",
                "--method",
                name,
            ],
            None,
            None,
        );
        assert_eq!(c, 0, "{err}");
        let got: f64 = out.trim().parse().unwrap();
        assert!(
            all_close(&[got], &[delta_e(a, b, method)], 1e-14),
            "{name}: {got}"
        );
    }
    // Sharma et al. pair 1: ΔE00 = 2.0425.
    let (_, out, _) = run(
        &[
            "delta-e",
            "50,2.6772,-79.7751",
            "50,0,-82.7485",
            "--format",
            "json",
        ],
        None,
        None,
    );
    let v = json(&out);
    assert!((v["delta_E"].as_f64().unwrap() - 2.0425).abs() < 1e-4);
    fails(
        &["delta-e", "50,2", "50,0,0"],
        None,
        2,
        &["'50,2'", "L,a,b"],
    );
    fails(
        &["delta-e", "50,0,0", "50,0,0", "--method", "cam16"],
        None,
        2,
        &["cam16"],
    );
}

#[test]
fn lists() {
    let (c, out, _) = run(&["list", "illuminants"], None, None);
    assert_eq!(c, 0);
    assert!(out.lines().any(|l| l == "D65") && out.lines().any(|l| l == "FL11"));
    let (_, out, _) = run(&["list", "colourspaces"], None, None);
    assert!(out.contains("sRGB") && out.contains("Display P3"));
    let (_, out, _) = run(&["list", "observers"], None, None);
    assert!(out.contains("1931") && out.contains("1964"));
    let (_, out, _) = run(&["list", "methods"], None, None);
    assert!(out.contains("astm-e308") && out.contains("Bradford") && out.contains("Ohno 2013"));
    fails(&["list", "nothing"], None, 2, &[]);
}

// ---------------------------------------------------------------- input errors

/// (file name, contents, needles on stderr besides the file name)
const BAD_FILES: &[(&str, &str, &[&str])] = &[
    (
        "nonnumeric.csv",
        "wavelength,a\n400,1\n410,x\n",
        &[":3:", "'x'", "not a number"],
    ),
    (
        "nan.csv",
        "wavelength,a\n400,1\n410,NaN\n",
        &[":3:", "NaN", "finite"],
    ),
    (
        "inf.csv",
        "wavelength,a\n400,1\n410,inf\n",
        &[":3:", "inf", "finite"],
    ),
    (
        "negative.csv",
        "wavelength,a\n400,1\n-410,2\n",
        &[":3:", "-410", "positive"],
    ),
    (
        "decreasing.csv",
        "wavelength,a\n400,1\n410,1\n405,2\n",
        &[":4:", "405", "increasing"],
    ),
    (
        "duplicated.csv",
        "wavelength,a\n400,1\n400,2\n",
        &[":3:", "400 nm", "increasing"],
    ),
    (
        "ragged.csv",
        "wavelength,a,b\n400,1,2\n410,3\n",
        &[":3:", "2 fields", "header has 3"],
    ),
    ("empty.csv", "", &["empty"]),
    ("blank.csv", "  \n\n", &["empty"]),
    ("header_only.csv", "wavelength,a\n", &["no data rows"]),
    (
        "no_spectra.csv",
        "wavelength\n400\n410\n",
        &[":1:", "1 column", "one name per spectrum"],
    ),
    (
        "malformed.csv",
        "wavelength,a\n400,\"1\n410,2\n",
        &[":2:", "not a number"],
    ),
    (
        "malformed.json",
        "{\"name\": \"x\",\n \"wavelengths\": [400, 410],\n \"values\": [1, 2}\n",
        &[":3:", "expected"],
    ),
    (
        "nonnumeric.json",
        "{\"wavelengths\": [400, 410],\n \"values\": [1, \"a\"]}",
        &[":2:", "\"a\"", "expected f64"],
    ),
    (
        "nan.json",
        "{\"wavelengths\": [400, 410], \"values\": [1, NaN]}",
        &[":1:", "expected"],
    ),
    (
        "unknown_key.json",
        "{\"wavelength\": [400, 410], \"values\": [1, 2]}",
        &[":1:", "wavelength"],
    ),
    (
        "decreasing.json",
        "{\"name\": \"s\", \"wavelengths\": [400, 390], \"values\": [1, 2]}",
        &["'s'", "390", "\"wavelengths\"[1]"],
    ),
    (
        "negative.json",
        "[{\"wavelengths\": [-5, 390], \"values\": [1, 2]}]",
        &["-5", "positive"],
    ),
    (
        "lengths.json",
        "{\"wavelengths\": [400, 410, 420], \"values\": [1, 2]}",
        &["3 wavelengths", "2 values"],
    ),
    (
        "shape.json",
        "{\"shape\": [380, 780, 5], \"values\": [1, 2]}",
        &["81 samples", "2"],
    ),
    ("empty_array.json", "[]", &["no spectra"]),
];

#[test]
fn every_bad_file_fails_with_file_line_and_value() {
    let dir = temp_dir();
    for (name, text, needles) in BAD_FILES {
        write_file(dir.path(), name, text);
        let mut all = vec![*name];
        all.extend_from_slice(needles);
        fails(
            &["color", name, "--format", "json"],
            Some(dir.path()),
            1,
            &all,
        );
        // Also as the illuminant of a reflectance run.
        fails(
            &[
                "color",
                "--reflectance",
                "--illuminant",
                name,
                "colorchecker",
                "--format",
                "json",
            ],
            Some(dir.path()),
            1,
            &all,
        );
    }
}

#[test]
fn bad_data_on_stdin_names_stdin() {
    let (c, out, err) = run(
        &["color", "-"],
        None,
        Some("wavelength,a\n400,1\n410,oops\n"),
    );
    assert_eq!(c, 1);
    assert!(out.is_empty());
    assert!(err.contains("<stdin>:3") && err.contains("oops"), "{err}");
}

#[test]
fn astm_e308_on_2nm_data_names_integration() {
    let dir = temp_dir();
    let mut csv = String::from("wavelength,two\n");
    for w in (380..=780).step_by(2) {
        csv.push_str(&format!("{w},0.5\n"));
    }
    write_file(dir.path(), "two.csv", &csv);
    fails(
        &["color", "two.csv", "--reflectance"],
        Some(dir.path()),
        1,
        &["two.csv", "'two'", "2 nm", "--method integration"],
    );
    let (c, out, err) = run(
        &[
            "color",
            "two.csv",
            "--reflectance",
            "--method",
            "integration",
            "--format",
            "json",
        ],
        Some(dir.path()),
        None,
    );
    assert_eq!(c, 0, "{err}");
    let sd = prism::spectra::read_csv_str(&csv)
        .unwrap()
        .remove(0)
        .spectrum;
    let t = Tristimulus::new(
        Observer::Cie1931,
        Some(prism::data::illuminant("D65").unwrap()),
        TristimulusMethod::Integration,
    )
    .unwrap();
    let expected = t.xyz(&sd).unwrap().to_array();
    assert_all_close(&floats(&json(&out)[0]["XYZ"]), &expected, 1e-9, "XYZ");
}

#[test]
fn unknown_names_are_usage_errors() {
    fails(&["color", "D66"], None, 2, &["'D66'", "D65"]);
    fails(
        &["color", "D65", "--colourspace", "foo"],
        None,
        2,
        &["'foo'", "srgb"],
    );
    fails(
        &[
            "color",
            "colorchecker",
            "--reflectance",
            "--illuminant",
            "XYZ1",
        ],
        None,
        2,
        &["'XYZ1'", "D65"],
    );
    fails(
        &["color", "colorchecker:nope", "--reflectance"],
        None,
        2,
        &["'nope'", "dark skin"],
    );
    fails(&["color", "planck:hot"], None, 2, &["planck:hot", "kelvin"]);
    fails(
        &["color", "daylight:2000"],
        None,
        2,
        &["daylight:2000", "4000"],
    );
    fails(
        &["color", "D65", "--observer", "1950"],
        None,
        2,
        &["1950", "1931"],
    );
    fails(
        &["color", "D65", "--adaptation", "magic"],
        None,
        2,
        &["magic", "Bradford"],
    );
    fails(
        &["color", "D65", "--illuminant", "A"],
        None,
        2,
        &["--reflectance"],
    );
    fails(&["color", "D65", "--to", "xyz,nope"], None, 2, &["nope"]);
}

#[test]
fn missing_file_and_directory() {
    let dir = temp_dir();
    std::fs::create_dir(dir.path().join("spectra")).unwrap();
    fails(
        &["color", "missing.csv"],
        Some(dir.path()),
        1,
        &["missing.csv", "no such file"],
    );
    fails(
        &["color", "spectra"],
        Some(dir.path()),
        1,
        &["spectra", "directory"],
    );
    fails(
        &["color", "D65", "spectra/x.json"],
        Some(dir.path()),
        1,
        &["spectra/x.json"],
    );
}

#[test]
fn unwritable_output_fails_and_never_clobbers() {
    let dir = temp_dir();
    std::fs::create_dir(dir.path().join("sub")).unwrap();
    fails(
        &["color", "D65", "-o", "no/such/dir/out.json"],
        Some(dir.path()),
        1,
        &["no/such/dir/out.json", "cannot write"],
    );
    fails(
        &["color", "D65", "-o", "sub"],
        Some(dir.path()),
        1,
        &["'sub'", "directory"],
    );
    // A failing run leaves an existing output file as it was, and no temporary file.
    write_file(dir.path(), "bad.csv", "wavelength,a\n400,1\n410,x\n");
    write_file(dir.path(), "out.json", "precious\n");
    fails(
        &["color", "D65", "bad.csv", "-o", "out.json"],
        Some(dir.path()),
        1,
        &["bad.csv:3"],
    );
    assert_eq!(
        std::fs::read_to_string(dir.path().join("out.json")).unwrap(),
        "precious\n"
    );
    let mut names: Vec<String> = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    names.sort();
    assert_eq!(names, ["bad.csv", "out.json", "sub"]);
}

//! `prism color --rows`: the transposed, streamed layout, run as a user would.
//!
//! Expected numbers come from `prism color` on the column layout and from the
//! library's `Tristimulus` — never from `--rows` itself.

use std::path::Path;

use prism::colorimetry::{Observer, Tristimulus, TristimulusMethod, emissive_xyz_relative};
use prism::spectra::SampledSpectrum;
use serde_json::Value;

/// More than one chunk (4096 rows) and above the progress-bar threshold.
const MANY: usize = 10_050;

mod common;
use common::{close, temp_dir, write_file};

/// Numbers that went through text and back agree to this (relative, see
/// `common::close`).
const ROUNDING: f64 = 1e-9;

/// `prism args…` with `stdin` (else empty): (exit code, stdout, stderr).
fn run(args: &[&str], stdin: Option<&str>) -> (i32, String, String) {
    common::run(args, None, stdin)
}

fn s(p: &Path) -> &str {
    p.to_str().unwrap()
}

fn wavelengths() -> Vec<f64> {
    (0..81).map(|i| 380.0 + 5.0 * f64::from(i)).collect()
}

/// Smooth spectrum number `k`, printed with 6 decimals (and read back so
/// the library sees exactly what the file holds).
fn spectrum(k: usize) -> Vec<f64> {
    let p = k as f64 * 0.37;
    wavelengths()
        .iter()
        .map(|w| {
            let x = (w - 380.0) / 400.0;
            let v = 0.5 + 0.3 * (6.0 * x + p).sin() + 0.15 * (13.0 * x + 2.0 * p).cos();
            format!("{v:.6}").parse().unwrap()
        })
        .collect()
}

fn cells(v: &[f64]) -> Vec<String> {
    v.iter().map(|x| format!("{x:.6}")).collect()
}

/// The rows layout: optional name column, `delim`-separated.
fn rows_csv(n: usize, named: bool, delim: &str) -> String {
    let mut out = String::from("# a --rows file\n");
    let mut header: Vec<String> = wavelengths().iter().map(|w| w.to_string()).collect();
    if named {
        header.insert(0, "name".into());
    }
    out.push_str(&header.join(delim));
    out.push('\n');
    for k in 0..n {
        let mut row = cells(&spectrum(k));
        if named {
            row.insert(0, format!("s{k}"));
        }
        out.push_str(&row.join(delim));
        out.push('\n');
        if k == 2 {
            out.push_str("\n# a comment between rows\n");
        }
    }
    out
}

/// The same spectra in the column layout.
fn columns_csv(n: usize) -> String {
    let mut out = String::from("wavelength");
    for k in 0..n {
        out.push_str(&format!(",s{k}"));
    }
    out.push('\n');
    let data: Vec<Vec<String>> = (0..n).map(|k| cells(&spectrum(k))).collect();
    for (i, w) in wavelengths().iter().enumerate() {
        out.push_str(&w.to_string());
        for d in &data {
            out.push(',');
            out.push_str(&d[i]);
        }
        out.push('\n');
    }
    out
}

/// Stdout as the JSON array it must be.
fn json(stdout: &str) -> Vec<Value> {
    common::json(stdout).as_array().expect("an array").clone()
}

/// Two JSON values equal but for rounding in numbers.
fn same(a: &Value, b: &Value) -> bool {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            close(x.as_f64().unwrap(), y.as_f64().unwrap(), ROUNDING)
        }
        (Value::Array(x), Value::Array(y)) => {
            x.len() == y.len() && x.iter().zip(y).all(|(p, q)| same(p, q))
        }
        (Value::Object(x), Value::Object(y)) => {
            x.len() == y.len() && x.iter().all(|(k, v)| y.get(k).is_some_and(|w| same(v, w)))
        }
        _ => a == b,
    }
}

fn xyz_of(v: &Value) -> [f64; 3] {
    let a = v["XYZ"].as_array().expect("XYZ");
    [0, 1, 2].map(|i| a[i].as_f64().unwrap())
}

#[test]
fn rows_equal_the_column_layout_for_every_field() {
    let dir = temp_dir();
    let rows = write_file(dir.path(), "rows.csv", &rows_csv(6, true, ","));
    let cols = write_file(dir.path(), "cols.csv", &columns_csv(6));
    for extra in [
        &["--reflectance"][..],
        &["--reflectance", "--illuminant", "A", "--observer", "1964"],
        &[
            "--reflectance",
            "--method",
            "integration",
            "--adaptation",
            "bradford",
        ],
        &[],
        &["--absolute", "--colourspace", "display-p3"],
    ] {
        let mut a = vec!["color", "--rows", s(&rows), "--format", "json"];
        a.extend(extra);
        let (code, out, err) = run(&a, None);
        assert_eq!(code, 0, "{extra:?}: {err}");
        assert!(err.is_empty(), "{err}");
        let mut b = vec!["color", s(&cols), "--format", "json"];
        b.extend(extra);
        let (code, want, err) = run(&b, None);
        assert_eq!(code, 0, "{err}");
        let (got, want) = (json(&out), json(&want));
        assert_eq!(got.len(), 6);
        for (g, w) in got.iter().zip(&want) {
            assert!(same(g, w), "{extra:?}:\n{g}\n{w}");
        }
    }
}

#[test]
fn rows_equal_the_library() {
    let dir = temp_dir();
    let rows = write_file(dir.path(), "r.csv", &rows_csv(4, true, ","));
    let d65 = prism::data::illuminant("D65").unwrap();
    let t = Tristimulus::new(Observer::Cie1931, Some(d65), TristimulusMethod::AstmE308).unwrap();
    let (code, out, err) = run(&["color", "--rows", s(&rows), "--reflectance"], None);
    assert_eq!(code, 0, "{err}");
    let got = json(&out);
    for (k, g) in got.iter().enumerate() {
        let sd = SampledSpectrum::new(wavelengths(), spectrum(k)).unwrap();
        let want = t.xyz(&sd).unwrap().to_array();
        assert_eq!(g["name"], format!("s{k}"));
        assert!(
            xyz_of(g)
                .iter()
                .zip(&want)
                .all(|(a, b)| close(*a, *b, ROUNDING)),
            "{g} vs {want:?}"
        );
    }
    // Emission: Y = 100, chromaticity as the library's.
    let (code, out, err) = run(&["color", "--rows", s(&rows), "--to", "xyz"], None);
    assert_eq!(code, 0, "{err}");
    for (k, g) in json(&out).iter().enumerate() {
        let sd = SampledSpectrum::new(wavelengths(), spectrum(k)).unwrap();
        let want = emissive_xyz_relative(&sd, Observer::Cie1931, TristimulusMethod::AstmE308)
            .unwrap()
            .to_array();
        assert!(
            xyz_of(g)
                .iter()
                .zip(&want)
                .all(|(a, b)| close(*a, *b, ROUNDING))
        );
    }
}

#[test]
fn order_is_preserved_over_many_chunks_and_stderr_stays_quiet() {
    let dir = temp_dir();
    let rows = write_file(dir.path(), "big.csv", &rows_csv(MANY, false, ","));
    let out_path = dir.path().join("out.csv");
    let (code, out, err) = run(
        &[
            "color",
            "--rows",
            s(&rows),
            "--reflectance",
            "--to",
            "xyz,rgb",
            "--format",
            "csv",
            "-o",
            s(&out_path),
        ],
        None,
    );
    assert_eq!(code, 0, "{err}");
    // Not a terminal: no progress bar, nothing at all on stderr or stdout.
    assert!(err.is_empty() && out.is_empty(), "{err}{out}");
    let text = std::fs::read_to_string(&out_path).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "name,XYZ_X,XYZ_Y,XYZ_Z,RGB_R,RGB_G,RGB_B,colourspace,in_gamut"
    );
    let d65 = prism::data::illuminant("D65").unwrap();
    let t = Tristimulus::new(Observer::Cie1931, Some(d65), TristimulusMethod::AstmE308).unwrap();
    let body: Vec<&str> = lines.collect();
    assert_eq!(body.len(), MANY);
    for (k, line) in body.iter().enumerate() {
        let c: Vec<&str> = line.split(',').collect();
        assert_eq!(c[0], format!("big[{k}]"));
        assert_eq!(c[7], "sRGB");
        // Every 97th row against the library (all of them is slow in debug).
        if k % 97 == 0 || k == MANY - 1 {
            let sd = SampledSpectrum::new(wavelengths(), spectrum(k)).unwrap();
            let want = t.xyz(&sd).unwrap().to_array();
            for i in 0..3 {
                assert!(
                    close(c[1 + i].parse().unwrap(), want[i], ROUNDING),
                    "row {k}: {line}"
                );
            }
        }
    }
}

#[test]
fn json_streams_as_one_array_over_chunks() {
    let dir = temp_dir();
    let rows = write_file(dir.path(), "j.csv", &rows_csv(5000, true, ","));
    let (code, out, err) = run(&["color", "--rows", s(&rows), "--to", "hex"], None);
    assert_eq!(code, 0, "{err}");
    let v = json(&out);
    assert_eq!(v.len(), 5000);
    assert_eq!(v[4999]["name"], "s4999");
    assert!(v[4096]["hex"].as_str().unwrap().starts_with('#'));
}

#[test]
fn name_column_and_delimiters_are_optional() {
    let dir = temp_dir();
    let named = write_file(dir.path(), "n.csv", &rows_csv(3, true, ","));
    let bare = write_file(dir.path(), "b.csv", &rows_csv(3, false, ";"));
    let tabs = write_file(dir.path(), "t.tsv", &rows_csv(3, true, "\t"));
    let get = |p: &Path| {
        let (code, out, err) = run(&["color", "--rows", s(p), "--reflectance"], None);
        assert_eq!(code, 0, "{err}");
        json(&out)
    };
    let (a, b, c) = (get(&named), get(&bare), get(&tabs));
    assert_eq!(b[1]["name"], "b[1]");
    assert_eq!(c[1]["name"], "s1");
    for k in 0..3 {
        assert_eq!(xyz_of(&a[k]), xyz_of(&b[k]));
        assert_eq!(xyz_of(&a[k]), xyz_of(&c[k]));
    }
}

#[test]
fn stdin_works() {
    let text = rows_csv(3, true, ",");
    let (code, out, err) = run(
        &["color", "--rows", "-", "--reflectance", "--format", "csv"],
        Some(&text),
    );
    assert_eq!(code, 0, "{err}");
    assert_eq!(out.lines().count(), 4);
    assert!(out.lines().nth(3).unwrap().starts_with("s2,"));
    let (code, _, err) = run(&["color", "--rows", "-"], Some("name,400,410\n"));
    assert_eq!(code, 1);
    assert!(
        err.contains("<stdin>") && err.contains("no spectra"),
        "{err}"
    );
}

fn header() -> String {
    let w: Vec<String> = wavelengths().iter().map(|w| w.to_string()).collect();
    format!("name,{}\n", w.join(","))
}

fn good_row(k: usize) -> String {
    format!("s{k},{}\n", cells(&spectrum(k)).join(","))
}

/// Run on `text` with `-o`: exit 1, each `needle` in the one-line message,
/// and no output file.
fn fails(text: &str, needles: &[&str]) {
    let dir = temp_dir();
    let p = write_file(dir.path(), "bad.csv", text);
    let out = dir.path().join("out.json");
    let (code, stdout, err) = run(
        &["color", "--rows", s(&p), "--reflectance", "-o", s(&out)],
        None,
    );
    assert_eq!(code, 1, "{err}");
    assert!(stdout.is_empty());
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.starts_with("prism: error: "), "{err}");
    for n in needles {
        let n = n.replace("FILE", s(&p));
        assert!(err.contains(&n), "missing {n:?} in {err}");
    }
    assert!(!out.exists(), "partial output left behind");
}

#[test]
fn ragged_rows_fail_with_file_and_line() {
    let short = format!("{}{}s1,0.5,0.5\n", header(), good_row(0));
    fails(&short, &["FILE:3:", "3 cell(s)", "has 82"]);
    let long = format!(
        "{}{}{},0.5\n",
        header(),
        good_row(0),
        good_row(1).trim_end()
    );
    fails(&long, &["FILE:3:", "83 cell(s)"]);
}

#[test]
fn non_numeric_and_nan_cells_fail_with_line_column_and_value() {
    let mut row = cells(&spectrum(1));
    row[4] = "abc".into();
    let text = format!("{}{}s1,{}\n", header(), good_row(0), row.join(","));
    fails(&text, &["FILE:3:6:", "'abc' is not a number", "400 nm"]);
    row[4] = "NaN".into();
    let text = format!("{}s1,{}\n", header(), row.join(","));
    fails(&text, &["FILE:2:6:", "'NaN' is not finite"]);
    row[4] = "inf".into();
    let text = format!("{}s1,{}\n", header(), row.join(","));
    fails(&text, &["FILE:2:6:", "'inf' is not finite"]);
}

#[test]
fn an_error_in_a_later_chunk_leaves_no_output_file() {
    let mut text = header();
    for k in 0..5000 {
        text.push_str(&good_row(k));
    }
    text.push_str("s5000,oops\n");
    fails(&text, &["FILE:5002:2:", "'oops' is not a number"]);
}

#[test]
fn bad_headers_fail() {
    fails(
        "name,380,abc,390\ns,1,2,3\n",
        &["FILE:1:3:", "'abc' is not a wavelength"],
    );
    fails(
        "name,400,390,410\ns,1,2,3\n",
        &["FILE:1:", "header", "increasing"],
    );
    fails(
        "name,400,-10\ns,1,2\n",
        &["FILE:1:3:", "not a positive finite wavelength"],
    );
    fails("name\ns\n", &["FILE:1:", "no wavelengths"]);
    // ASTM E308 undefined for 2 nm data: says what would work.
    fails(
        "400,402,404,406\n1,1,1,1\n",
        &["FILE:1:", "--method integration"],
    );
}

#[test]
fn empty_inputs_fail() {
    fails("", &["FILE: the file is empty"]);
    fails("# only a comment\n\n", &["FILE: the file is empty"]);
    fails(&header(), &["FILE: no spectra after the header (line 1)"]);
}

#[test]
fn missing_file_directory_and_usage() {
    let dir = temp_dir();
    let missing = dir.path().join("nope.csv");
    let (code, _, err) = run(&["color", "--rows", s(&missing)], None);
    assert_eq!(code, 1);
    assert!(err.contains("no such file"), "{err}");
    let (code, _, err) = run(&["color", "--rows", s(dir.path())], None);
    assert_eq!(code, 1);
    assert!(err.contains("is a directory"), "{err}");
    // --rows replaces the positional inputs: both is bad usage.
    let (code, _, _) = run(&["color", "--rows", s(&missing), "D65"], None);
    assert_eq!(code, 2);
    let (code, _, _) = run(&["color"], None);
    assert_eq!(code, 2);
}

#[test]
fn emission_rows_without_light_fail() {
    let w: Vec<String> = wavelengths().iter().map(|w| w.to_string()).collect();
    let zeros = vec!["0"; 81].join(",");
    let text = format!("{}\n{zeros}\n", w.join(","));
    let dir = temp_dir();
    let p = write_file(dir.path(), "dark.csv", &text);
    let (code, _, err) = run(&["color", "--rows", s(&p)], None);
    assert_eq!(code, 1);
    assert!(err.contains(&format!("{}:2:", s(&p))), "{err}");
}

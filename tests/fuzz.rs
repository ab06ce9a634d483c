//! Fuzz targets (proptest): the CSV spectrum reader, the JSON spectrum
//! reader of `prism color`, the scene reader, and every `prism` subcommand's
//! argument parser.
//!
//! Each target has a short version that runs in CI (case counts chosen so
//! the whole file takes well under 60 s in release on two cores) and an
//! `#[ignore]`d long one with ≥ 1e5 generated inputs:
//!
//! ```sh
//! cargo test --release --test fuzz -- --ignored --nocapture
//! ```
//!
//! The properties: no input panics (a panic fails the case); every
//! rejection carries a non-empty message (and, where the reader has one, a
//! location); every acceptance is valid data (finite, strictly increasing
//! wavelengths, finite values; finite pixels).
//!
//! The JSON reader is the library's (`prism::io::spectrum`), fuzzed
//! in-process. The argument parsers are private to the binary, so they are
//! fuzzed through the binary itself (`CARGO_BIN_EXE_prism`), one process
//! per case.
//!
//! The scene reader's properties on arbitrary text and on arbitrary numbers
//! in a fixed scene are in `tests/render_properties.rs`; here scenes are
//! structure-aware mutations (keys dropped, values replaced by any JSON
//! value, unknown keys added) of the example scenes.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

use prism::Error;
use prism::io::spectrum;
use prism::render::pipeline::render;
use prism::render::scene::Scene;
use prism::spectra::{NamedSpectrum, SampledSpectrum, read_csv, read_csv_str};
use proptest::prelude::*;
use proptest::test_runner::{TestCaseError, TestRunner};
use serde_json::{Value, json};

mod common;

// ---------------------------------------------------------------------------
// Running a target
// ---------------------------------------------------------------------------

/// Cases for the long (`#[ignore]`d) versions.
const LONG: u32 = 100_000;

/// Run `check` on `cases` inputs from `strategy`; report count and time.
fn fuzz<S: Strategy>(
    name: &str,
    cases: u32,
    strategy: S,
    check: impl Fn(S::Value) -> Result<(), TestCaseError>,
) {
    let config = ProptestConfig {
        cases,
        failure_persistence: None,
        max_shrink_iters: 2000,
        ..ProptestConfig::default()
    };
    let mut runner = TestRunner::new(config);
    let start = Instant::now();
    let counted = std::cell::Cell::new(0u64);
    let result = runner.run(&strategy, |v| {
        counted.set(counted.get() + 1);
        check(v)
    });
    eprintln!(
        "fuzz {name}: {} inputs (incl. shrinking) in {:.1} s",
        counted.get(),
        start.elapsed().as_secs_f64()
    );
    if let Err(e) = result {
        panic!("{name}: {e}");
    }
}

/// A spectrum the readers accepted is valid data.
fn valid_spectrum(sd: &SampledSpectrum) -> Result<(), TestCaseError> {
    let w = sd.wavelengths();
    prop_assert!(!w.is_empty() && w.len() == sd.values().len());
    prop_assert!(w.iter().all(|x| x.is_finite() && *x > 0.0), "{w:?}");
    prop_assert!(w.windows(2).all(|p| p[0] < p[1]), "{w:?}");
    prop_assert!(sd.values().iter().all(|v| v.is_finite()));
    Ok(())
}

// ---------------------------------------------------------------------------
// Shared token pools
// ---------------------------------------------------------------------------

/// Numbers as text: ordinary, awkward and invalid.
fn number_text() -> BoxedStrategy<String> {
    prop_oneof![
        4 => (300.0f64..900.0).prop_map(|v| format!("{v}")),
        2 => (-1e3f64..1e3).prop_map(|v| format!("{v:.3}")),
        2 => (0u32..1000).prop_map(|v| v.to_string()),
        3 => prop::sample::select(vec![
            "nan", "NaN", "inf", "-inf", "infinity", "+Infinity", "1e999", "-1e999", "1e308",
            "-1e308", "5e-324", "0", "-0", "0x10", "1_000", "1,5", "", " ", "--1", "1e", ".",
            "+", "-", "1.2.3", "٣", "１", "\"400\"", "'5'", "true", "null", "#", "4e2",
        ])
        .prop_map(str::to_owned),
    ]
    .boxed()
}

/// Any JSON value, biased to numbers, arrays and small objects.
fn any_json() -> BoxedStrategy<Value> {
    let leaf = prop_oneof![
        Just(Value::Null),
        any::<bool>().prop_map(Value::Bool),
        (-1e6f64..1e6).prop_map(|v| json!(v)),
        prop::sample::select(vec![
            0.0, -0.0, 1.0, -1.0, 0.5, 1e308, -1e308, 5e-324, 180.0, 90.0, 128.0, 471.0, 3.0,
        ])
        .prop_map(|v| json!(v)),
        (0i64..20).prop_map(|v| json!(v)),
        prop::sample::select(vec![
            "",
            "x",
            "D65",
            "FL11",
            "rgb",
            "spectral",
            "phong",
            "flat",
            "gouraud",
            "wireframe",
            "sphere",
            "quad",
            "box",
            "mesh",
            "eye",
            "world",
            "auto",
            "jakob2019",
            "smits1999",
            "m",
            "nope.obj",
            "nope.csv",
            "NaN",
        ])
        .prop_map(|s| json!(s)),
    ];
    leaf.prop_recursive(3, 24, 6, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 0..6).prop_map(Value::Array),
            prop::collection::btree_map(
                prop::sample::select(vec![
                    "name",
                    "values",
                    "wavelengths",
                    "shape",
                    "scale",
                    "illuminant",
                    "blackbody",
                    "csv",
                    "column",
                    "x",
                ])
                .prop_map(str::to_owned),
                inner,
                0..4
            )
            .prop_map(|m| Value::Object(m.into_iter().collect())),
        ]
    })
    .boxed()
}

// ---------------------------------------------------------------------------
// CSV spectrum reader (prism::spectra::read_csv)
// ---------------------------------------------------------------------------

/// CSV-shaped text: a header (sometimes missing or short), rows of number
/// tokens with ragged lengths, comments, blank lines, quotes, CRLF.
fn csv_text() -> BoxedStrategy<String> {
    let header = prop_oneof![
        Just("wavelength,a".to_owned()),
        Just("wavelength,a,b".to_owned()),
        Just("wavelength".to_owned()),
        Just("".to_owned()),
        Just("wavelength,a,a".to_owned()),
        Just("\"wave,length\",\"a\"\"b\"".to_owned()),
        "[a-z,;\t ]{0,12}",
    ];
    let row = prop::collection::vec(number_text(), 0..5).prop_map(|f| f.join(","));
    let line = prop_oneof![
        8 => row,
        1 => Just("# comment".to_owned()),
        1 => Just(String::new()),
        1 => Just("\"unterminated".to_owned()),
        1 => "\\PC{0,20}",
    ];
    let sorted_rows = (1usize..40, prop::bool::ANY).prop_map(|(n, two)| {
        (0..n)
            .map(|i| {
                let w = 380 + 5 * i;
                if two {
                    format!("{w},0.{i},1")
                } else {
                    format!("{w},0.{i}")
                }
            })
            .collect::<Vec<_>>()
            .join("\n")
    });
    prop_oneof![
        3 => (header.clone(), prop::collection::vec(line, 0..12), prop::bool::ANY).prop_map(
            |(h, lines, crlf)| {
                let nl = if crlf { "\r\n" } else { "\n" };
                std::iter::once(h).chain(lines).collect::<Vec<_>>().join(nl)
            }
        ),
        1 => (header, sorted_rows).prop_map(|(h, rows)| format!("{h}\n{rows}\n")),
        1 => "\\PC{0,120}",
    ]
    .boxed()
}

fn check_csv_result(r: prism::Result<Vec<NamedSpectrum>>) -> Result<(), TestCaseError> {
    match r {
        Ok(spectra) => {
            prop_assert!(!spectra.is_empty());
            for s in &spectra {
                valid_spectrum(&s.spectrum)?;
            }
        }
        Err(e) => {
            prop_assert!(
                matches!(e, prism::Error::Csv { line, .. } if line >= 1),
                "{e:?}"
            );
            prop_assert!(!e.to_string().is_empty());
        }
    }
    Ok(())
}

fn csv_target(cases: u32) {
    fuzz("csv text", cases, csv_text(), |text| {
        check_csv_result(read_csv_str(&text))
    });
    fuzz(
        "csv bytes",
        cases / 4,
        prop::collection::vec(any::<u8>(), 0..200),
        |bytes| check_csv_result(read_csv(bytes.as_slice())),
    );
}

/// CSV reader, short: 1e4 structured texts and 2500 byte strings.
#[test]
fn fuzz_csv_reader() {
    csv_target(10_000);
}

/// CSV reader, long: 1e5 structured texts and 2.5e4 byte strings.
#[test]
#[ignore = "long fuzz run: cargo test --release --test fuzz -- --ignored"]
fn fuzz_csv_reader_long() {
    csv_target(LONG);
}

// ---------------------------------------------------------------------------
// JSON spectrum reader (prism color FILE.json, src/cli/input.rs)
// ---------------------------------------------------------------------------

/// JSON spectra in the forms `prism color` documents — {name, wavelengths,
/// values}, {shape, values}, arrays of them — with wrong lengths, wrong
/// types, non-finite tokens, unknown keys; any JSON value; and texts cut
/// short or with a character flipped.
fn json_text() -> BoxedStrategy<String> {
    let numbers = prop::collection::vec(number_text(), 0..12).prop_map(|v| {
        let v: Vec<String> = v
            .into_iter()
            .map(|t| if t.is_empty() { "0".into() } else { t })
            .collect();
        format!("[{}]", v.join(","))
    });
    let increasing = (1usize..30).prop_map(|n| {
        let w: Vec<String> = (0..n).map(|i| (400 + 10 * i).to_string()).collect();
        (
            format!("[{}]", w.join(",")),
            format!("[{}]", vec!["0.5"; n].join(",")),
        )
    });
    let spectrum = prop_oneof![
        (numbers.clone(), numbers.clone())
            .prop_map(|(w, v)| format!(r#"{{"name": "s", "wavelengths": {w}, "values": {v}}}"#)),
        increasing.prop_map(|(w, v)| format!(r#"{{"wavelengths": {w}, "values": {v}}}"#)),
        (number_text(), number_text(), number_text(), numbers.clone()).prop_map(|(a, b, c, v)| {
            let f = |t: String| if t.is_empty() { "0".into() } else { t };
            format!(
                r#"{{"shape": [{}, {}, {}], "values": {v}}}"#,
                f(a),
                f(b),
                f(c)
            )
        }),
        (numbers.clone(), numbers).prop_map(|(w, v)| format!(
            r#"{{"wavelengths": {w}, "shape": [1,2,1], "values": {v}, "extra": 1}}"#
        )),
        any_json().prop_map(|v| v.to_string()),
    ];
    let document = prop_oneof![
        3 => spectrum.clone(),
        1 => prop::collection::vec(spectrum, 0..4).prop_map(|v| format!("[{}]", v.join(","))),
    ];
    prop_oneof![
        6 => document.clone(),
        1 => (document.clone(), any::<prop::sample::Index>())
            .prop_map(|(d, i)| {
                let cut = i.index(d.len() + 1);
                d.char_indices().map(|(k, _)| k).take_while(|&k| k <= cut).last()
                    .map_or(String::new(), |k| d[..k].to_owned())
            }),
        1 => (document, any::<prop::sample::Index>(), any::<char>()).prop_map(|(d, i, c)| {
            let mut chars: Vec<char> = d.chars().collect();
            if !chars.is_empty() {
                let k = i.index(chars.len());
                chars[k] = c;
            }
            chars.into_iter().collect()
        }),
    ]
    .boxed()
}

fn check_json_bytes(bytes: &[u8], ext: Option<&str>) -> Result<(), TestCaseError> {
    match spectrum::parse_bytes("fuzz.json", bytes, ext) {
        Ok(inputs) => {
            prop_assert!(!inputs.is_empty());
            for i in &inputs {
                prop_assert!(!i.name.is_empty());
                valid_spectrum(&i.spectrum)?;
            }
        }
        Err(e) => {
            // Error::Input is bad data: `prism` exits 1 on it.
            prop_assert!(
                matches!(e, Error::Input { .. }),
                "bad data is exit 1: {e:?}"
            );
            let message = e.to_string();
            prop_assert!(message.starts_with("fuzz.json"), "names the file: {e:?}");
            prop_assert!(message.len() > "fuzz.json: ".len(), "{e:?}");
        }
    }
    Ok(())
}

fn json_target(cases: u32) {
    fuzz("json text", cases, json_text(), |text| {
        check_json_bytes(text.as_bytes(), Some("json"))?;
        // Without an extension the first character decides (CSV or JSON).
        check_json_bytes(text.as_bytes(), None)
    });
    fuzz(
        "json bytes",
        cases / 4,
        prop::collection::vec(any::<u8>(), 0..200),
        |bytes| check_json_bytes(&bytes, Some("json")),
    );
}

/// JSON reader, short: 1e4 texts (each with and without the extension)
/// and 2500 byte strings.
#[test]
fn fuzz_json_reader() {
    json_target(10_000);
}

/// JSON reader, long: 1e5 texts and 2.5e4 byte strings.
#[test]
#[ignore = "long fuzz run: cargo test --release --test fuzz -- --ignored"]
fn fuzz_json_reader_long() {
    json_target(LONG);
}

// ---------------------------------------------------------------------------
// Scene reader: structure-aware mutations
// ---------------------------------------------------------------------------

/// Small versions of the example scenes (8 × 6 pixels, few wavelengths).
fn base_scenes() -> Vec<Value> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/scenes");
    let mut scenes: Vec<Value> = ["readme.json", "plastic_metal.json", "illuminant_FL11.json"]
        .iter()
        .filter_map(|f| std::fs::read_to_string(dir.join(f)).ok())
        .map(|t| serde_json::from_str(&t).expect("example scene is JSON"))
        .collect();
    scenes.push(json!({
        "image": {"width": 8, "height": 6},
        "camera": {"eye": [0, 0, 5], "center": [0, 0, 0], "up": [0, 1, 0],
                   "ortho": [-2, 2, -1.5, 1.5, 0.1, 20]},
        "light_model": {"ambient": [0.1, 0.1, 0.1], "two_sided": true},
        "lights": [{"position": [1, 2, 3, 1], "spot_cutoff": 45, "spot_exponent": 2,
                    "diffuse": {"illuminant": "D65", "scale": 1}}],
        "materials": {"m": {"diffuse": {"wavelengths": [400, 500, 600, 700],
                                         "values": [0.1, 0.5, 0.7, 0.2]},
                            "back": {"diffuse": [0.2, 0.2, 0.9]}}},
        "objects": [{"shape": "sphere", "material": "m", "slices": 6, "stacks": 4},
                    {"shape": "quad", "material": "m",
                     "transform": {"rotate": [-90, 1, 0, 0], "scale": [3, 3, 1]}}],
        "render": {"mode": "spectral", "shading": "gouraud", "wavelengths": 8}
    }));
    for s in &mut scenes {
        s["image"] = json!({"width": 8, "height": 6});
        if let Some(r) = s.get_mut("render").and_then(Value::as_object_mut) {
            r.insert("wavelengths".into(), json!(8));
        }
    }
    scenes
}

/// One edit at the node reached by following `path` (indices taken modulo
/// each container's size).
#[derive(Debug, Clone)]
enum Edit {
    Replace(Value),
    Remove,
    Insert(String, Value),
}

fn apply(v: &mut Value, path: &[usize], edit: &Edit) {
    let (first, rest) = match path.split_first() {
        Some(p) => p,
        None => {
            match edit {
                Edit::Replace(x) => *v = x.clone(),
                Edit::Insert(k, x) => {
                    if let Some(o) = v.as_object_mut() {
                        o.insert(k.clone(), x.clone());
                    }
                }
                Edit::Remove => {}
            }
            return;
        }
    };
    match v {
        Value::Object(o) if !o.is_empty() => {
            let key = o.keys().nth(first % o.len()).unwrap().clone();
            if rest.is_empty() && matches!(edit, Edit::Remove) {
                o.remove(&key);
            } else {
                apply(o.get_mut(&key).unwrap(), rest, edit);
            }
        }
        Value::Array(a) if !a.is_empty() => {
            let i = first % a.len();
            if rest.is_empty() && matches!(edit, Edit::Remove) {
                a.remove(i);
            } else {
                apply(&mut a[i], rest, edit);
            }
        }
        _ => apply(v, &[], edit),
    }
}

/// A base scene's index and the edits to apply to it, each at a path.
type Mutation = (usize, Vec<(Vec<usize>, Edit)>);

fn scene_mutation() -> BoxedStrategy<Mutation> {
    let key = prop::sample::select(vec![
        "image",
        "camera",
        "lights",
        "materials",
        "objects",
        "render",
        "background",
        "bogus",
        "position",
        "diffuse",
        "shininess",
        "spot_cutoff",
        "slices",
        "mode",
        "shading",
        "back",
    ])
    .prop_map(str::to_owned);
    let edit = prop_oneof![
        4 => any_json().prop_map(Edit::Replace),
        2 => Just(Edit::Remove),
        1 => (key, any_json()).prop_map(|(k, v)| Edit::Insert(k, v)),
    ];
    (
        0usize..4,
        prop::collection::vec((prop::collection::vec(0usize..16, 0..5), edit), 1..4),
    )
        .boxed()
}

fn scene_target(cases: u32) {
    let bases = base_scenes();
    assert_eq!(bases.len(), 4, "the example scenes are readable");
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("examples/scenes");
    let rendered = std::cell::Cell::new(0u64);
    fuzz(
        "scene mutations",
        cases,
        scene_mutation(),
        |(base, edits)| {
            let mut v = bases[base].clone();
            for (path, edit) in &edits {
                apply(&mut v, path, edit);
            }
            match Scene::from_json(&v.to_string(), &dir) {
                Err(e) => {
                    prop_assert!(!e.path.is_empty() && !e.message.is_empty(), "{e:?}");
                }
                Ok(scene) => {
                    // Render what is small enough to render per case.
                    let pixels = u64::from(scene.image.width) * u64::from(scene.image.height);
                    if pixels <= 64 {
                        rendered.set(rendered.get() + 1);
                        match render(&scene, &|_| {}) {
                            Ok(r) => {
                                for p in r.frame.pixels {
                                    prop_assert!(p.iter().all(|c| c.is_finite()), "{p:?}");
                                }
                            }
                            Err(e) => prop_assert!(!e.is_empty()),
                        }
                    }
                }
            }
            Ok(())
        },
    );
    eprintln!(
        "fuzz scene mutations: {} accepted scenes rendered",
        rendered.get()
    );
}

/// Scene reader, short: 2000 mutated scenes (parsed; rendered when accepted).
#[test]
fn fuzz_scene_reader() {
    scene_target(2000);
}

/// Scene reader, long: 1e5 mutated scenes.
#[test]
#[ignore = "long fuzz run: cargo test --release --test fuzz -- --ignored"]
fn fuzz_scene_reader_long() {
    scene_target(LONG);
}

// ---------------------------------------------------------------------------
// Argument parsers of every subcommand, through the binary
// ---------------------------------------------------------------------------

/// A small valid scene, CSV and JSON spectrum for the argument vectors to
/// name (written into each case's directory).
const SCENE: &str = r#"{"image": {"width": 4, "height": 3},
  "camera": {"eye": [0, 0, 5], "center": [0, 0, 0],
             "perspective": {"fovy": 40, "near": 0.1, "far": 20}},
  "lights": [{"position": [1, 1, 1, 0]}],
  "materials": {"m": {"diffuse": [0.5, 0.4, 0.3]}},
  "objects": [{"shape": "sphere", "material": "m"}]}"#;
const CSV: &str = "wavelength,a,b\n400,0.1,0.5\n500,0.4,0.5\n600,0.8,0.5\n700,0.3,0.5\n";
const JSON: &str = r#"{"name": "j", "shape": [400, 700, 100], "values": [1, 2, 3, 4]}"#;

/// Values any option or positional might get.
fn arg_value() -> BoxedStrategy<String> {
    prop_oneof![
        3 => prop::sample::select(vec![
            "D65", "A", "FL11", "E", "planck:3200", "planck:-1", "planck:nan", "planck:",
            "daylight:5000", "daylight:1e9", "colorchecker", "colorchecker:dark skin",
            "colorchecker:nope", "spectrum.csv", "spectrum.json", "scene.json", "missing.csv",
            "-", ".", "..", "", " ", "0.2,0.4,0.6", "-0.1,0.2,0.3", "0.2,0.4", "1,2,3,4",
            "#ff8800", "#ff00zz", "#fff", "50,2.5,0", "nan,1,1", "1e999,0,0", "inf,0,0",
            "380,780,5", "380,780,0", "780,380,5", "380,781,5", "nan", "inf", "-1", "0", "1",
            "8", "100", "99999", "1e9", "abc", "json", "csv", "table", "xyz,lab", "xyz,,lab",
            "hex", "srgb", "linear-srgb", "display-p3", "bogus", "1931", "1964", "1900",
            "astm-e308", "integration", "cat02", "none", "bradford", "2000", "1994", "1976",
            "cmc", "CMC 1:1", "jakob2019", "mallett2019", "smits1999", "rgb", "spectral",
            "phong", "flat", "gouraud", "wireframe", "illuminants", "observers",
            "colourspaces", "methods", "colorchecker", "out.png", "out.svg", "out.exr",
            "out.csv", "out.txt", "dir/out.png", "é", "\u{7}", "\u{202e}x",
        ])
        .prop_map(str::to_owned),
        1 => "[ -~]{0,12}",
        1 => (-1e3f64..1e3).prop_map(|v| format!("{v}")),
    ]
    .boxed()
}

/// Options of every subcommand (valid for some, unknown for others).
fn arg_option() -> BoxedStrategy<String> {
    prop::sample::select(vec![
        "--reflectance",
        "--illuminant",
        "--observer",
        "--method",
        "--adaptation",
        "--colourspace",
        "--absolute",
        "--format",
        "--to",
        "-o",
        "--output",
        "--rows",
        "--image",
        "--from",
        "--scale",
        "--shape",
        "--max-delta-e",
        "--linear",
        "--normalise",
        "--title",
        "--mode",
        "--shading",
        "--width",
        "--height",
        "--wavelengths",
        "--strict",
        "--spectral-exr",
        "--explain",
        "--bogus",
        "--",
        "-x",
        "--to=xyz",
        "--format=csv",
        "--width=0",
        "--method=nope",
    ])
    .prop_map(str::to_owned)
    .boxed()
}

fn pick(values: &[&'static str]) -> BoxedStrategy<String> {
    prop::sample::select(values.to_vec())
        .prop_map(str::to_owned)
        .boxed()
}

/// One option of a subcommand: `(name, its values; empty for a flag)`.
type Opt = (&'static str, &'static [&'static str]);

const INPUTS: &[&str] = &[
    "D65",
    "A",
    "FL11",
    "LED-B1",
    "planck:3200",
    "planck:-1",
    "planck:nan",
    "daylight:5000",
    "daylight:1e9",
    "colorchecker",
    "colorchecker:dark skin",
    "colorchecker:nope",
    "spectrum.csv",
    "spectrum.json",
    "scene.json",
    "missing.csv",
    "-",
    "bogus",
    ".",
];
const FORMATS: &[&str] = &["json", "csv", "table", "yaml"];
const SPACES: &[&str] = &["srgb", "display-p3", "prophoto", "bogus"];
const RGBS: &[&str] = &[
    "0.2,0.4,0.6",
    "-0.1,0.2,0.3",
    "1.5,1,1",
    "0,0,0",
    "#ff8800",
    "#ff00zz",
    "nan,1,1",
    "1e999,0,0",
    "0.2,0.4",
    "1,2,3,4",
    "",
    "a,b,c",
];

/// Each subcommand's grammar: positional values and options.
fn subcommand(name: &'static str) -> (BoxedStrategy<String>, Vec<Opt>) {
    match name {
        "color" => (
            pick(INPUTS),
            vec![
                ("--reflectance", &[]),
                (
                    "--illuminant",
                    &["D65", "A", "spectrum.csv", "planck:2856", "bogus"],
                ),
                ("--observer", &["1931", "1964", "1900"]),
                ("--method", &["astm-e308", "integration", "nope"]),
                ("--adaptation", &["cat02", "none", "bradford", "x"]),
                ("--colourspace", SPACES),
                ("--absolute", &[]),
                ("--format", FORMATS),
                (
                    "--to",
                    &["xyz,lab", "hex", "cct,dominant", "bogus", "", "xyz,,lab"],
                ),
                (
                    "-o",
                    &["out.json", "out.csv", "dir/out.json", "spectrum.csv"],
                ),
                ("--rows", &["spectrum.csv", "rows.csv", "-", "missing.csv"]),
                ("--image", &["missing.exr", "spectrum.csv"]),
            ],
        ),
        "convert" => (
            pick(RGBS),
            vec![
                (
                    "--from",
                    &[
                        "xyz",
                        "lab",
                        "srgb",
                        "hex",
                        "cmyk",
                        "hsv",
                        "linear-srgb",
                        "bogus",
                    ],
                ),
                (
                    "--to",
                    &["xyz", "lab,hex", "cmyk", "xyy,luv,lch", "bogus", ""],
                ),
                ("--colourspace", SPACES),
                ("--adaptation", &["cat02", "none", "x"]),
                ("--scale", &["1", "100", "50"]),
                ("--format", FORMATS),
            ],
        ),
        "delta-e" => (
            pick(&[
                "50,2.5,0",
                "50,-2.5,0",
                "0,0,0",
                "nan,0,0",
                "1e308,1e308,0",
                "50,2",
                "x",
            ]),
            vec![
                (
                    "--method",
                    &["2000", "1994", "1976", "cmc", "CMC 1:1", "bogus"],
                ),
                ("--format", FORMATS),
            ],
        ),
        "list" => (
            pick(&[
                "illuminants",
                "observers",
                "colourspaces",
                "methods",
                "colorchecker",
                "x",
            ]),
            vec![],
        ),
        "upsample" => (
            pick(RGBS),
            vec![
                ("--method", &["jakob2019", "mallett2019", "smits1999", "x"]),
                ("--colourspace", SPACES),
                ("--linear", &[]),
                (
                    "--shape",
                    &[
                        "380,780,5",
                        "380,780,0",
                        "780,380,5",
                        "380,781,5",
                        "400,700,10",
                    ],
                ),
                ("--max-delta-e", &["0.01", "0", "-1", "nan", "inf", "1e-9"]),
                ("--format", FORMATS),
                ("-o", &["out.csv", "dir/out.csv", "spectrum.csv"]),
            ],
        ),
        "plot" => (
            pick(INPUTS),
            vec![("--normalise", &[]), ("--title", &["x", "é", "", "\u{7}"])],
        ),
        _ => (
            pick(&[
                "scene.json",
                "spectrum.csv",
                "missing.json",
                "spectrum.json",
            ]),
            vec![
                ("--mode", &["rgb", "spectral", "x"]),
                ("--shading", &["phong", "flat", "gouraud", "wireframe", "x"]),
                ("--width", &["0", "1", "4", "8", "99999", "-1", "abc"]),
                ("--height", &["0", "1", "3", "8", "99999", "-1"]),
                ("--wavelengths", &["0", "1", "8", "471", "472"]),
                ("--strict", &[]),
                ("--spectral-exr", &[]),
                ("--explain", &[]),
            ],
        ),
    }
}

/// Required options of a subcommand (`(option, values)`) and how many
/// positionals it wants.
fn required(name: &str) -> (Vec<Opt>, std::ops::Range<usize>) {
    match name {
        "convert" => (
            vec![
                ("--from", &["xyz", "lab", "srgb", "hex", "hsv"]),
                ("--to", &["xyz", "lab,hex", "cmyk"]),
            ],
            0..3,
        ),
        "delta-e" => (vec![], 2..3),
        "list" => (vec![], 1..2),
        "plot" => (
            vec![(
                "-o",
                &[
                    "out.png",
                    "out.svg",
                    "out.txt",
                    "dir/out.png",
                    "spectrum.csv",
                ],
            )],
            1..3,
        ),
        "render" => (
            vec![(
                "-o",
                &["out.png", "out.exr", "out.txt", "dir/out.png", "scene.json"],
            )],
            1..2,
        ),
        _ => (vec![], 1..3),
    }
}

fn option_tokens((o, values): Opt) -> BoxedStrategy<Vec<String>> {
    if values.is_empty() {
        Just(vec![o.to_owned()]).boxed()
    } else {
        prop_oneof![
            12 => pick(values).prop_map(move |v| vec![o.to_owned(), v]),
            1 => Just(vec![o.to_owned()]),
        ]
        .boxed()
    }
}

/// Argument vectors: mostly by each subcommand's grammar (its required
/// options and positionals, a few of its other options — each once, with
/// its own values, now and then missing its value — and sometimes a stray
/// token), sometimes any tokens.
fn argv() -> BoxedStrategy<Vec<String>> {
    let grammar = prop::sample::select(vec![
        "color", "convert", "delta-e", "list", "upsample", "plot", "render",
    ])
    .prop_flat_map(|name| {
        let (positional, options) = subcommand(name);
        let (needed, count) = required(name);
        let needed: Vec<_> = needed
            .into_iter()
            .map(|o| prop::option::weighted(0.95, option_tokens(o)))
            .collect();
        let n = options.len();
        let chosen = prop::sample::subsequence(options, 0..=n.min(3))
            .prop_flat_map(|opts| opts.into_iter().map(option_tokens).collect::<Vec<_>>());
        let stray = prop::option::weighted(0.1, prop_oneof![arg_option(), arg_value()]);
        (
            prop::collection::vec(positional, count),
            needed,
            chosen,
            stray,
        )
            .prop_map(move |(pos, needed, chosen, stray)| {
                let name = if name == "color" { "colour" } else { name };
                let mut v = vec![name.to_owned()];
                v.extend(pos);
                v.extend(needed.into_iter().flatten().flatten());
                v.extend(chosen.into_iter().flatten());
                v.extend(stray);
                v
            })
    });
    let command = pick(&[
        "color", "colour", "convert", "delta-e", "list", "upsample", "plot", "render", "colr", "",
    ]);
    let chaos = (
        command,
        prop::collection::vec(prop_oneof![arg_option(), arg_value()], 0..7),
    )
        .prop_map(|(c, rest)| std::iter::once(c).chain(rest).collect());
    prop_oneof![6 => grammar, 1 => chaos].boxed()
}

/// Output paths an argument vector names (after -o / --output).
fn outputs(args: &[String]) -> Vec<String> {
    let mut out = Vec::new();
    for (i, a) in args.iter().enumerate() {
        if (a == "-o" || a == "--output") && i + 1 < args.len() {
            out.push(args[i + 1].clone());
        }
        if let Some(v) = a.strip_prefix("--output=") {
            out.push(v.to_owned());
        }
    }
    out
}

fn case_dir() -> tempfile::TempDir {
    let dir = tempfile::tempdir().expect("temp dir");
    for (name, text) in [
        ("scene.json", SCENE),
        ("spectrum.csv", CSV),
        ("spectrum.json", JSON),
    ] {
        std::fs::File::create(dir.path().join(name))
            .and_then(|mut f| f.write_all(text.as_bytes()))
            .expect("write input");
    }
    dir
}

fn cli_target(cases: u32) {
    let hung = std::cell::Cell::new(Vec::<Vec<String>>::new());
    let codes = std::cell::RefCell::new([0u64; 3]);
    fuzz("cli arguments", cases, argv(), |args| {
        let dir = case_dir();
        let before: Vec<(PathBuf, Option<Vec<u8>>)> = outputs(&args)
            .iter()
            .map(|o| {
                let p = dir.path().join(o);
                let old = std::fs::read(&p).ok();
                (p, old)
            })
            .collect();
        let (code, _out, err) = common::run_limited(&args, dir.path(), Duration::from_secs(60));
        let Some(code) = code else {
            // A valid but slow request (none is expected at these sizes).
            let mut h = hung.take();
            h.push(args.clone());
            hung.set(h);
            return Ok(());
        };
        prop_assert!(
            (0..=2).contains(&code),
            "{args:?}: exit {code} (a panic is 101): {err}"
        );
        codes.borrow_mut()[code as usize] += 1;
        if std::env::var_os("PRISM_FUZZ_VERBOSE").is_some() {
            eprintln!("{code} {args:?} {}", err.trim_end());
        }
        if code != 0 {
            // One error line, last; before it only what was asked for or
            // warned about (`--explain`, energy-conservation warnings).
            let lines: Vec<&str> = err.trim_end().lines().collect();
            let errors = lines
                .iter()
                .filter(|l| l.starts_with("prism: error: "))
                .count();
            prop_assert!(errors == 1, "{args:?}: one error line, got {err:?}");
            let last = lines.last().copied().unwrap_or("");
            prop_assert!(last.starts_with("prism: error: "), "{args:?}: {err:?}");
            prop_assert!(last.len() > "prism: error: ".len(), "{args:?}: {err:?}");
            prop_assert!(
                lines.iter().all(|l| l.starts_with("prism: ")),
                "{args:?}: {err:?}"
            );
            for (p, old) in &before {
                let now = std::fs::read(p).ok();
                prop_assert!(
                    now == *old || p.is_dir(),
                    "{args:?}: failed run changed {}",
                    p.display()
                );
            }
        }
        Ok(())
    });
    let [ok, data, usage] = *codes.borrow();
    eprintln!("fuzz cli arguments: exit 0: {ok}, exit 1: {data}, exit 2: {usage}");
    let hung = hung.take();
    assert!(hung.is_empty(), "runs over 60 s: {hung:?}");
}

/// Argument parsers, short: 600 argument vectors through the binary.
#[test]
fn fuzz_cli_arguments() {
    cli_target(600);
}

/// Argument parsers, long: 1e5 argument vectors through the binary.
#[test]
#[ignore = "long fuzz run: cargo test --release --test fuzz -- --ignored"]
fn fuzz_cli_arguments_long() {
    cli_target(LONG);
}

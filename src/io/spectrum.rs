//! Spectrum inputs as `prism color` and `prism plot` take them: files (CSV
//! or JSON), stdin (`-`), built-in illuminants, `planck:K`, `daylight:K` and
//! `colorchecker[:NAME]`, each resolved to named spectra with their source.
//!
//! Files: CSV as [`read_csv_str`] reads it (',' delimited, or ';' or tab
//! when the header has no comma), or JSON — one object
//! `{"name", "wavelengths", "values"}` or `{"name", "shape": [start, end,
//! interval], "values"}` ("name" optional: the file's stem), or an array of
//! them.  The extension decides (`.json`; `.csv`, `.tsv`, `.txt`), else the
//! first character (`{` or `[`: JSON).
//!
//! Errors name where the problem is (`file`, `file:line`,
//! `file:line:column` or `file: spectrum 'name'`) and what is expected:
//! [`Error::Input`] for unreadable or malformed data;
//! [`Error::UnknownInput`], [`Error::NotATemperature`],
//! [`Error::BuiltInParameter`] and [`Error::UnknownName`] (a ColorChecker
//! patch) for an argument that names nothing valid.

use std::io::Read;
use std::path::Path;

use serde::Deserialize;

use crate::colorimetry::blackbody::sd_blackbody;
use crate::data;
use crate::error::{Error, Result};
use crate::spectra::{SampledSpectrum, SpectralShape, read_csv_str};
use crate::temperature::cie_d::sd_from_cct;

/// One spectrum and where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct SpectrumInput {
    /// The file (or `<stdin>`, or the built-in name) it came from.
    pub source: String,
    /// Its name: the CSV column, the JSON "name", or the built-in's name.
    pub name: String,
    pub spectrum: SampledSpectrum,
}

const ACCEPTED: &str = "a spectrum file (CSV or JSON), '-' for stdin, a built-in illuminant \
     (see `prism list illuminants`), planck:K, daylight:K or colorchecker[:NAME]";

/// [`Error::Input`] at `at`.
fn bad(at: impl Into<String>, message: impl Into<String>) -> Error {
    Error::Input {
        at: at.into(),
        message: message.into(),
    }
}

fn strip_prefix_ci<'a>(s: &'a str, prefix: &str) -> Option<&'a str> {
    let head = s.get(..prefix.len())?;
    head.eq_ignore_ascii_case(prefix)
        .then(|| &s[prefix.len()..])
}

fn kelvin(arg: &str, text: &str) -> Result<f64> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|t| t.is_finite())
        .ok_or_else(|| Error::NotATemperature {
            arg: arg.to_owned(),
            text: text.to_owned(),
        })
}

/// [`Error::BuiltInParameter`]: `arg`'s parameter is out of range.
fn built_in_parameter(arg: &str, error: Error) -> Error {
    Error::BuiltInParameter {
        arg: arg.to_owned(),
        error: Box::new(error),
    }
}

fn built_in(name: String, spectrum: &SampledSpectrum) -> SpectrumInput {
    SpectrumInput {
        source: name.clone(),
        name,
        spectrum: spectrum.clone(),
    }
}

/// Resolve one input to its spectra: `-` (stdin), `planck:K` (a blackbody,
/// 360–830 nm at 1 nm), `daylight:K` (the CIE D series), `colorchecker`
/// (the 24 patches), `colorchecker:NAME`, an existing file, or a built-in
/// illuminant's name — in that order.
pub fn load(arg: &str) -> Result<Vec<SpectrumInput>> {
    if arg == "-" {
        let mut bytes = Vec::new();
        std::io::stdin()
            .read_to_end(&mut bytes)
            .map_err(|e| bad("<stdin>", format!("cannot read: {e}")))?;
        return parse_bytes("<stdin>", &bytes, None);
    }
    if let Some(t) = strip_prefix_ci(arg, "planck:") {
        let t = kelvin(arg, t)?;
        let shape = SpectralShape::new(360.0, 830.0, 1.0)?;
        let sd = sd_blackbody(t, shape).map_err(|e| built_in_parameter(arg, e))?;
        return Ok(vec![built_in(format!("planck:{t}"), &sd)]);
    }
    if let Some(t) = strip_prefix_ci(arg, "daylight:") {
        let t = kelvin(arg, t)?;
        let sd = sd_from_cct(t).map_err(|e| built_in_parameter(arg, e))?;
        return Ok(vec![built_in(format!("daylight:{t}"), &sd)]);
    }
    if arg.eq_ignore_ascii_case("colorchecker") || arg.eq_ignore_ascii_case("colorchecker:all") {
        return Ok(data::colorchecker()
            .iter()
            .map(|n| built_in(n.name.clone(), &n.spectrum))
            .collect());
    }
    if let Some(patch) = strip_prefix_ci(arg, "colorchecker:") {
        let sd = data::colorchecker_patch(patch)?;
        let name = data::colorchecker()
            .iter()
            .find(|n| std::ptr::eq(&n.spectrum, sd))
            .map_or_else(|| patch.to_owned(), |n| n.name.clone());
        return Ok(vec![built_in(name, sd)]);
    }
    let path = Path::new(arg);
    if path.exists() {
        return read_file(arg, path);
    }
    if let Ok(n) = data::illuminant_entry(arg) {
        return Ok(vec![built_in(n.name.clone(), &n.spectrum)]);
    }
    let looks_like_file = arg.contains(['/', '\\', '.']) && !arg.contains(':');
    if looks_like_file {
        Err(bad(arg, format!("no such file; expected {ACCEPTED}")))
    } else {
        let known: Vec<&str> = data::illuminants()
            .iter()
            .map(|n| n.name.as_str())
            .collect();
        Err(Error::UnknownInput {
            arg: arg.to_owned(),
            known: known.join(", "),
        })
    }
}

fn read_file(arg: &str, path: &Path) -> Result<Vec<SpectrumInput>> {
    if path.is_dir() {
        return Err(bad(arg, format!("is a directory; expected {ACCEPTED}")));
    }
    let bytes = std::fs::read(path).map_err(|e| bad(arg, format!("cannot read: {e}")))?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    parse_bytes(arg, &bytes, ext.as_deref())
}

/// Parse the contents of `source` (a file's name, or `<stdin>`) as CSV or
/// JSON: by the extension `ext` (lower case, without the dot), else by the
/// first character.  Every error is [`Error::Input`].
pub fn parse_bytes(source: &str, bytes: &[u8], ext: Option<&str>) -> Result<Vec<SpectrumInput>> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let before = &bytes[..e.valid_up_to()];
        let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
        let column = 1 + before.iter().rev().take_while(|&&b| b != b'\n').count();
        bad(
            format!("{source}:{line}:{column}"),
            format!(
                "byte 0x{:02x} is not UTF-8 text; expected a CSV or JSON text file",
                bytes[e.valid_up_to()]
            ),
        )
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.trim().is_empty() {
        return Err(bad(
            source,
            "the file is empty; expected a CSV header 'wavelength,<name>…' and data rows, \
             or a JSON spectrum",
        ));
    }
    let json = match ext {
        Some("json") => true,
        Some("csv") | Some("tsv") | Some("txt") => false,
        _ => text.trim_start().starts_with(['{', '[']),
    };
    if json {
        parse_json(source, text)
    } else {
        parse_csv(source, text)
    }
}

/// The delimiter of the header line: ',' unless it has none and has a tab or ';'.
fn normalise_delimiters(text: &str) -> std::borrow::Cow<'_, str> {
    let header = text
        .lines()
        .map(str::trim)
        .find(|l| !l.is_empty() && !l.starts_with('#'))
        .unwrap_or("");
    if header.contains(',') {
        return text.into();
    }
    for d in ['\t', ';'] {
        if header.contains(d) {
            return text.replace(d, ",").into();
        }
    }
    text.into()
}

fn parse_csv(source: &str, text: &str) -> Result<Vec<SpectrumInput>> {
    let text = normalise_delimiters(text);
    let spectra = read_csv_str(&text).map_err(|e| match e {
        Error::Csv { line, message } => bad(format!("{source}:{line}"), message),
        e => bad(source, e.to_string()),
    })?;
    Ok(spectra
        .into_iter()
        .map(|n| SpectrumInput {
            source: source.to_owned(),
            name: n.name,
            spectrum: n.spectrum,
        })
        .collect())
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct JsonSpectrum {
    name: Option<String>,
    wavelengths: Option<Vec<f64>>,
    shape: Option<[f64; 3]>,
    values: Vec<f64>,
}

const JSON_EXPECTED: &str = "expected {\"name\": …, \"wavelengths\": [nm…], \"values\": […]}, \
     {\"shape\": [start, end, interval], \"values\": […]} or an array of them";

fn parse_json(source: &str, text: &str) -> Result<Vec<SpectrumInput>> {
    let de_err = |e: serde_json::Error| {
        let full = e.to_string();
        let message = full
            .rsplit_once(" at line ")
            .map_or(full.as_str(), |(m, _)| m);
        bad(
            format!("{source}:{}:{}", e.line(), e.column()),
            format!("{message}; {JSON_EXPECTED}"),
        )
    };
    let list: Vec<JsonSpectrum> = if text.trim_start().starts_with('[') {
        serde_json::from_str(text).map_err(de_err)?
    } else {
        vec![serde_json::from_str(text).map_err(de_err)?]
    };
    if list.is_empty() {
        return Err(bad(
            source,
            format!("the array holds no spectra; {JSON_EXPECTED}"),
        ));
    }
    let stem = Path::new(source)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or(source)
        .to_owned();
    let many = list.len() > 1;
    list.into_iter()
        .enumerate()
        .map(|(i, j)| {
            let name = j.name.clone().unwrap_or_else(|| {
                if many {
                    format!("{stem}[{i}]")
                } else {
                    stem.clone()
                }
            });
            let at = if many {
                format!("{source}: spectrum #{} ('{name}')", i + 1)
            } else {
                format!("{source}: spectrum '{name}'")
            };
            let located = |e: Error| {
                let field = match &e {
                    Error::NonFiniteWavelength { index, .. }
                    | Error::NonPositiveWavelength { index, .. }
                    | Error::NotIncreasing { index, .. } => format!(" (at \"wavelengths\"[{index}])"),
                    Error::NonFiniteValue { index, .. } => format!(" (at \"values\"[{index}])"),
                    _ => String::new(),
                };
                bad(at.as_str(), format!("{e}{field}"))
            };
            let spectrum = match (j.wavelengths, j.shape) {
                (Some(w), None) => SampledSpectrum::new(w, j.values).map_err(located)?,
                (None, Some([start, end, interval])) => {
                    let shape = SpectralShape::new(start, end, interval).map_err(located)?;
                    if shape.len() != j.values.len() {
                        return Err(bad(
                            at,
                            format!(
                                "\"shape\" {shape} has {} samples but \"values\" has {}; they must pair up",
                                shape.len(),
                                j.values.len()
                            ),
                        ));
                    }
                    SampledSpectrum::from_shape(shape, j.values).map_err(located)?
                }
                (Some(_), Some(_)) => {
                    return Err(bad(at, "give either \"wavelengths\" or \"shape\", not both"));
                }
                (None, None) => {
                    return Err(bad(
                        at,
                        format!("needs \"wavelengths\" or \"shape\"; {JSON_EXPECTED}"),
                    ));
                }
            };
            Ok(SpectrumInput {
                source: source.to_owned(),
                name,
                spectrum,
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(source: &str, text: &str, ext: Option<&str>) -> Result<Vec<SpectrumInput>> {
        parse_bytes(source, text.as_bytes(), ext)
    }

    #[test]
    fn json_objects_shapes_and_arrays() {
        let one = parse(
            "dir/lamp.json",
            r#"{"wavelengths": [500, 510], "values": [1, 2]}"#,
            None,
        )
        .unwrap();
        assert_eq!(
            (one[0].source.as_str(), one[0].name.as_str()),
            ("dir/lamp.json", "lamp")
        );
        assert_eq!(one[0].spectrum.wavelengths(), [500.0, 510.0]);
        let many = parse(
            "s.json",
            r#"[{"shape": [400, 420, 10], "values": [1, 2, 3]}, {"name": "b", "wavelengths": [1], "values": [0]}]"#,
            Some("json"),
        )
        .unwrap();
        assert_eq!(many[0].name, "s[0]");
        assert_eq!(many[0].spectrum.wavelengths(), [400.0, 410.0, 420.0]);
        assert_eq!(many[1].name, "b");
    }

    #[test]
    fn csv_with_semicolons_or_tabs() {
        for d in [",", ";", "\t"] {
            let text = format!("wavelength{d}a{d}b\n500{d}1{d}2\n510{d}3{d}4\n");
            let got = parse("x.csv", &text, Some("csv")).unwrap();
            assert_eq!(got.len(), 2, "{d:?}");
            assert_eq!(
                (got[1].name.as_str(), got[1].spectrum.values()),
                ("b", &[2.0, 4.0][..])
            );
        }
    }

    #[test]
    fn errors_say_where_and_what_is_expected() {
        let cases = [
            (
                r#"{"wavelengths": [500, 400], "values": [1, 2]}"#,
                "s.json: spectrum 's': ",
            ),
            (
                r#"{"values": [1]}"#,
                "s.json: spectrum 's': needs \"wavelengths\" or \"shape\"",
            ),
            ("[]", "s.json: the array holds no spectra"),
            ("{\"values\": [1,", "s.json:1:"),
            ("  ", "s.json: the file is empty"),
        ];
        for (text, start) in cases {
            let e = parse("s.json", text, None).unwrap_err();
            assert!(matches!(e, Error::Input { .. }), "{e:?}");
            assert!(e.to_string().starts_with(start), "{e}");
        }
        let e = parse_bytes("b.csv", b"wavelength,a\n\xff", None).unwrap_err();
        assert_eq!(e.to_string().split(": ").next(), Some("b.csv:2:1"), "{e}");
        let e = parse("r.csv", "wavelength,a\n500,x\n", None).unwrap_err();
        assert!(e.to_string().starts_with("r.csv:2: "), "{e}");
    }

    #[test]
    fn built_in_names() {
        let planck = load("Planck:3200").unwrap();
        assert_eq!(planck[0].name, "planck:3200");
        assert_eq!(planck[0].spectrum.len(), 471);
        assert_eq!(load("daylight:6500").unwrap()[0].name, "daylight:6500");
        assert_eq!(load("colorchecker").unwrap().len(), 24);
        assert_eq!(load("colorchecker:dark skin").unwrap()[0].name, "dark skin");
        assert_eq!(load("D65").unwrap()[0].source, "D65");
    }

    #[test]
    fn bad_names_say_what_is_known() {
        assert!(matches!(
            load("planck:hot"),
            Err(Error::NotATemperature { .. })
        ));
        assert!(matches!(
            load("daylight:1000"),
            Err(Error::BuiltInParameter { .. })
        ));
        assert!(matches!(
            load("colorchecker:nope"),
            Err(Error::UnknownName { .. })
        ));
        let e = load("no-such-light").unwrap_err();
        assert!(matches!(e, Error::UnknownInput { .. }), "{e:?}");
        assert!(e.to_string().contains("known: "), "{e}");
        let e = load("missing/file.csv").unwrap_err();
        assert_eq!(
            e.to_string().split(": ").nth(1),
            Some(
                "no such file; expected a spectrum file (CSV or JSON), '-' for stdin, a built-in illuminant (see `prism list illuminants`), planck:K, daylight:K or colorchecker[:NAME]"
            )
        );
    }
}

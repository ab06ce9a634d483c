//! Spectrum inputs: files (CSV or JSON), stdin, built-in illuminants,
//! `planck:K`, `daylight:K` and `colorchecker[:NAME]`.

use std::io::Read;
use std::path::Path;

use prism::Error;
use prism::colorimetry::blackbody::sd_blackbody;
use prism::data;
use prism::spectra::{SampledSpectrum, SpectralShape, read_csv_str};
use prism::temperature::cie_d::sd_from_cct;
use serde::Deserialize;

use super::{CliError, CliResult};

/// One spectrum and where it came from.
pub struct Input {
    /// The file (or `<stdin>`, or the built-in name) it came from.
    pub source: String,
    /// Its name: the CSV column, the JSON "name", or the built-in's name.
    pub name: String,
    pub spectrum: SampledSpectrum,
}

const ACCEPTED: &str = "a spectrum file (CSV or JSON), '-' for stdin, a built-in illuminant \
     (see `prism list illuminants`), planck:K, daylight:K or colorchecker[:NAME]";

fn strip_prefix_ci<'a>(s: &'a str, prefix: &str) -> Option<&'a str> {
    let head = s.get(..prefix.len())?;
    head.eq_ignore_ascii_case(prefix)
        .then(|| &s[prefix.len()..])
}

fn kelvin(arg: &str, text: &str) -> CliResult<f64> {
    text.trim()
        .parse::<f64>()
        .ok()
        .filter(|t| t.is_finite())
        .ok_or_else(|| {
            CliError::usage(format!(
                "'{arg}': '{text}' is not a temperature; expected a number of kelvin, e.g. planck:3200"
            ))
        })
}

fn built_in(name: String, spectrum: &SampledSpectrum) -> Input {
    Input {
        source: name.clone(),
        name,
        spectrum: spectrum.clone(),
    }
}

/// Resolve one command-line input to its spectra.
pub fn load(arg: &str) -> CliResult<Vec<Input>> {
    if arg == "-" {
        let mut bytes = Vec::new();
        std::io::stdin()
            .read_to_end(&mut bytes)
            .map_err(|e| CliError::data(format!("<stdin>: cannot read: {e}")))?;
        return parse_bytes("<stdin>", &bytes, None);
    }
    if let Some(t) = strip_prefix_ci(arg, "planck:") {
        let t = kelvin(arg, t)?;
        let shape =
            SpectralShape::new(360.0, 830.0, 1.0).map_err(|e| CliError::data(e.to_string()))?;
        let sd = sd_blackbody(t, shape).map_err(|e| CliError::usage(format!("'{arg}': {e}")))?;
        return Ok(vec![built_in(format!("planck:{t}"), &sd)]);
    }
    if let Some(t) = strip_prefix_ci(arg, "daylight:") {
        let t = kelvin(arg, t)?;
        let sd = sd_from_cct(t).map_err(|e| CliError::usage(format!("'{arg}': {e}")))?;
        return Ok(vec![built_in(format!("daylight:{t}"), &sd)]);
    }
    if arg.eq_ignore_ascii_case("colorchecker") || arg.eq_ignore_ascii_case("colorchecker:all") {
        return Ok(data::colorchecker()
            .iter()
            .map(|n| built_in(n.name.clone(), &n.spectrum))
            .collect());
    }
    if let Some(patch) = strip_prefix_ci(arg, "colorchecker:") {
        let sd = data::colorchecker_patch(patch).map_err(|e| CliError::usage(e.to_string()))?;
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
        Err(CliError::data(format!(
            "{arg}: no such file; expected {ACCEPTED}"
        )))
    } else {
        let known: Vec<&str> = data::illuminants()
            .iter()
            .map(|n| n.name.as_str())
            .collect();
        Err(CliError::usage(format!(
            "'{arg}' is neither an existing file nor a known input: unknown illuminant '{arg}'; \
             known: {}; or planck:K, daylight:K, colorchecker[:NAME], '-'",
            known.join(", ")
        )))
    }
}

fn read_file(arg: &str, path: &Path) -> CliResult<Vec<Input>> {
    if path.is_dir() {
        return Err(CliError::data(format!(
            "{arg}: is a directory; expected {ACCEPTED}"
        )));
    }
    let bytes =
        std::fs::read(path).map_err(|e| CliError::data(format!("{arg}: cannot read: {e}")))?;
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    parse_bytes(arg, &bytes, ext.as_deref())
}

/// Parse file contents as CSV or JSON (by extension, else by first character).
pub fn parse_bytes(source: &str, bytes: &[u8], ext: Option<&str>) -> CliResult<Vec<Input>> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let before = &bytes[..e.valid_up_to()];
        let line = 1 + before.iter().filter(|&&b| b == b'\n').count();
        let column = 1 + before.iter().rev().take_while(|&&b| b != b'\n').count();
        CliError::data(format!(
            "{source}:{line}:{column}: byte 0x{:02x} is not UTF-8 text; expected a CSV or JSON text file",
            bytes[e.valid_up_to()]
        ))
    })?;
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    if text.trim().is_empty() {
        return Err(CliError::data(format!(
            "{source}: the file is empty; expected a CSV header 'wavelength,<name>…' and data rows, \
             or a JSON spectrum"
        )));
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

fn parse_csv(source: &str, text: &str) -> CliResult<Vec<Input>> {
    let text = normalise_delimiters(text);
    let spectra = read_csv_str(&text).map_err(|e| match e {
        Error::Csv { line, message } => CliError::data(format!("{source}:{line}: {message}")),
        e => CliError::data(format!("{source}: {e}")),
    })?;
    Ok(spectra
        .into_iter()
        .map(|n| Input {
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

fn parse_json(source: &str, text: &str) -> CliResult<Vec<Input>> {
    let de_err = |e: serde_json::Error| {
        let full = e.to_string();
        let message = full
            .rsplit_once(" at line ")
            .map_or(full.as_str(), |(m, _)| m);
        CliError::data(format!(
            "{source}:{}:{}: {message}; {JSON_EXPECTED}",
            e.line(),
            e.column()
        ))
    };
    let list: Vec<JsonSpectrum> = if text.trim_start().starts_with('[') {
        serde_json::from_str(text).map_err(de_err)?
    } else {
        vec![serde_json::from_str(text).map_err(de_err)?]
    };
    if list.is_empty() {
        return Err(CliError::data(format!(
            "{source}: the array holds no spectra; {JSON_EXPECTED}"
        )));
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
                CliError::data(format!("{at}: {e}{field}"))
            };
            let spectrum = match (j.wavelengths, j.shape) {
                (Some(w), None) => SampledSpectrum::new(w, j.values).map_err(located)?,
                (None, Some([start, end, interval])) => {
                    let shape = SpectralShape::new(start, end, interval).map_err(located)?;
                    if shape.len() != j.values.len() {
                        return Err(CliError::data(format!(
                            "{at}: \"shape\" {shape} has {} samples but \"values\" has {}; they must pair up",
                            shape.len(),
                            j.values.len()
                        )));
                    }
                    SampledSpectrum::from_shape(shape, j.values).map_err(located)?
                }
                (Some(_), Some(_)) => {
                    return Err(CliError::data(format!(
                        "{at}: give either \"wavelengths\" or \"shape\", not both"
                    )));
                }
                (None, None) => {
                    return Err(CliError::data(format!(
                        "{at}: needs \"wavelengths\" or \"shape\"; {JSON_EXPECTED}"
                    )));
                }
            };
            Ok(Input {
                source: source.to_owned(),
                name,
                spectrum,
            })
        })
        .collect()
}

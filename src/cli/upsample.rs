//! `prism upsample`: RGB → spectrum (`prism::recovery`), written in the CSV
//! layout `prism color` reads, with each round-trip ΔE2000.

use std::path::PathBuf;

use clap::Args;
use prism::Error;
use prism::models::rgb;
use prism::recovery::{self, Method, Recovered};
use prism::spectra::SpectralShape;

use super::output;
use super::{CliError, CliResult};

/// Output formats of `prism upsample`.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum UpsampleFormat {
    /// `wavelength,<name>…`, one column per RGB (what `prism color` reads); ΔE on stderr.
    Csv,
    /// One object per RGB with the spectrum and its round-trip ΔE2000.
    Json,
}

#[derive(Args, Debug)]
#[command(after_help = "RGB:\n  \
    comma-separated components (0.2,0.4,0.6) or #rrggbb, encoded with the colourspace's\n  \
    transfer function as `prism color` prints them (--linear: linear components).\n  \
    Put `--` before values that start with '-'.\n\n\
METHODS:\n  \
    jakob2019    Jakob & Hanika 2019: smooth sigmoid spectra, any RGB (default)\n  \
    mallett2019  Mallett & Yuksel 2019: exact inside the RGB cube, a reflectance there\n  \
    smits1999    Smits 1999: piecewise constant, approximate (round trip with white E)\n\n\
ROUND TRIP:\n  \
    Each spectrum's ΔE2000 (RGB → spectrum → XYZ → RGB) in the method's own pipeline\n  \
    (CIE 1931 2°, D65, or E for Smits), printed on stderr for CSV and inside the JSON.\n  \
    The CSV reads back with `prism color FILE --reflectance --illuminant D65`.")]
pub struct UpsampleArgs {
    /// Colours to upsample (see RGB below).
    #[arg(required = true, value_name = "RGB")]
    rgb: Vec<String>,
    /// Recovery method: jakob2019, mallett2019 or smits1999.
    #[arg(long, default_value = "jakob2019", value_parser = parse_method)]
    method: Method,
    /// RGB colourspace of the values; the methods are defined for sRGB only.
    #[arg(long, default_value = "srgb")]
    colourspace: String,
    /// The RGB values are linear (default: encoded, e.g. sRGB's transfer function).
    #[arg(long)]
    linear: bool,
    /// Wavelength grid of the output: start,end,interval (nm).
    #[arg(long, default_value = "380,780,5", value_parser = parse_shape)]
    shape: SpectralShape,
    /// Fail (exit 1) when a colour's round-trip ΔE2000 exceeds this, or its
    /// spectrum is not a reflectance (leaves [0, 1]).
    #[arg(long, value_name = "X", value_parser = parse_bound)]
    max_delta_e: Option<f64>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = UpsampleFormat::Csv)]
    format: UpsampleFormat,
    /// Write to FILE (atomically: a failing run leaves no partial or clobbered file).
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
}

fn parse_method(s: &str) -> Result<Method, String> {
    Method::from_name(s).map_err(|_| {
        format!("unknown upsampling method '{s}'; expected jakob2019, mallett2019 or smits1999")
    })
}

fn parse_shape(s: &str) -> Result<SpectralShape, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    let numbers: Option<Vec<f64>> = parts
        .iter()
        .map(|p| p.parse::<f64>().ok().filter(|v| v.is_finite()))
        .collect();
    match numbers.as_deref() {
        Some(&[start, end, interval]) => SpectralShape::new(start, end, interval)
            .map_err(|e| format!("'{s}': {e}; expected start,end,interval in nm, e.g. 380,780,5")),
        _ => Err(format!(
            "'{s}' is not a shape; expected three numbers start,end,interval in nm, e.g. 380,780,5"
        )),
    }
}

fn parse_bound(s: &str) -> Result<f64, String> {
    s.trim()
        .parse::<f64>()
        .ok()
        .filter(|v| *v >= 0.0)
        .ok_or_else(|| format!("'{s}' is not a ΔE2000 bound; expected a number ≥ 0"))
}

/// One RGB argument: (column name, components as given).
fn parse_rgb(arg: &str) -> CliResult<(String, [f64; 3])> {
    let bad = || {
        CliError::usage(format!(
            "'{arg}' is not an RGB colour; expected three comma-separated numbers \
             (0.2,0.4,0.6) or #rrggbb"
        ))
    };
    let text = arg.trim();
    if let Some(hex) = text.strip_prefix('#') {
        if hex.len() != 6 || !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
            return Err(bad());
        }
        let rgb = prism::models::rgb::hex::hex_to_rgb(hex).map_err(|_| bad())?;
        return Ok((format!("#{}", hex.to_ascii_lowercase()), rgb));
    }
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != 3 {
        return Err(bad());
    }
    let mut rgb = [0.0; 3];
    for (v, p) in rgb.iter_mut().zip(&parts) {
        *v = p
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite())
            .ok_or_else(bad)?;
    }
    // The CSV column name: the components, space-separated (no delimiter).
    Ok((parts.join(" "), rgb))
}

struct Row {
    arg: String,
    name: String,
    rgb: [f64; 3],
    recovered: Recovered,
}

pub fn run(a: UpsampleArgs) -> CliResult<()> {
    let cs = rgb::colourspace(&a.colourspace).map_err(|e| {
        CliError::usage(format!(
            "--colourspace: {e}; upsampling supports only sRGB (srgb)"
        ))
    })?;
    if cs.name() != "sRGB" {
        return Err(CliError::usage(format!(
            "--colourspace {}: upsampling supports only sRGB (srgb): the recovery methods are \
             defined on the sRGB primaries",
            a.colourspace
        )));
    }
    let parsed: Vec<(String, String, [f64; 3])> = a
        .rgb
        .iter()
        .map(|arg| parse_rgb(arg).map(|(name, rgb)| (arg.clone(), name, rgb)))
        .collect::<CliResult<_>>()?;
    let mut rows = Vec::with_capacity(parsed.len());
    for (arg, name, given) in parsed {
        let linear = if a.linear {
            given
        } else {
            cs.transfer().decode3(given)
        };
        let recovered = match a.max_delta_e {
            None => recovery::upsample(linear, a.method, a.shape),
            Some(bound) => recovery::upsample_bounded(linear, a.method, a.shape, bound),
        }
        .map_err(|e| miss(&arg, a.method, a.max_delta_e, e))?;
        rows.push(Row {
            arg,
            name,
            rgb: given,
            recovered,
        });
    }
    let text = match a.format {
        UpsampleFormat::Csv => {
            for r in &rows {
                eprintln!("{}", summary(r));
            }
            csv(&rows, a.shape)?
        }
        UpsampleFormat::Json => json(&rows, a.linear),
    };
    output::emit(&text, a.output.as_deref())
}

fn miss(arg: &str, method: Method, bound: Option<f64>, e: Error) -> CliError {
    match (&e, bound) {
        (Error::OutOfDomain { what, value, .. }, Some(bound)) if what.starts_with("round-trip") => {
            CliError::data(format!(
                "RGB '{arg}': {method} round-trip ΔE2000 is {value:.6}, above --max-delta-e \
                 {bound} (try another --method, e.g. jakob2019)"
            ))
        }
        _ => CliError::data(format!("RGB '{arg}': {method}: {e}")),
    }
}

fn summary(r: &Row) -> String {
    let rec = &r.recovered;
    let range = if rec.is_reflectance() {
        String::new()
    } else {
        format!(
            "; not a reflectance: values in [{:.6}, {:.6}]",
            rec.min, rec.max
        )
    };
    format!(
        "prism: upsample '{}' ({}): round-trip ΔE2000 = {:.6e}{range}",
        r.arg, rec.method, rec.delta_e_2000
    )
}

fn csv(rows: &[Row], shape: SpectralShape) -> CliResult<String> {
    let mut header = vec!["wavelength".to_string()];
    header.extend(rows.iter().map(|r| r.name.clone()));
    let body: Vec<Vec<String>> = shape
        .wavelengths()
        .iter()
        .enumerate()
        .map(|(i, w)| {
            let mut line = vec![w.to_string()];
            line.extend(
                rows.iter()
                    .map(|r| r.recovered.spectrum.values()[i].to_string()),
            );
            line
        })
        .collect();
    output::csv(&header, &body)
}

fn json(rows: &[Row], linear: bool) -> String {
    let objects: Vec<String> = rows
        .iter()
        .map(|r| {
            let rec = &r.recovered;
            output::object(&[
                ("name".into(), output::string(&r.name)),
                ("RGB".into(), output::nums(&r.rgb)),
                (
                    "encoding".into(),
                    output::string(if linear { "linear" } else { "encoded" }),
                ),
                ("colourspace".into(), output::string("sRGB")),
                ("method".into(), output::string(rec.method.name())),
                ("delta_e_2000".into(), output::num(rec.delta_e_2000)),
                ("min".into(), output::num(rec.min)),
                ("max".into(), output::num(rec.max)),
                ("is_reflectance".into(), rec.is_reflectance().to_string()),
                (
                    "wavelengths".into(),
                    output::nums(rec.spectrum.wavelengths()),
                ),
                ("values".into(), output::nums(rec.spectrum.values())),
            ])
        })
        .collect();
    output::array(&objects)
}

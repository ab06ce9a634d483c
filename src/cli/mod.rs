//! Argument parsing (clap derive), dispatch and error reporting.
//!
//! Exit codes: 0 success; 1 bad data (unreadable, malformed or invalid input,
//! a method undefined for the data, an unwritable output); 2 bad usage
//! (unknown option value, unknown built-in name, malformed command-line value;
//! clap's own usage errors exit 2 as well).  Every failure is one line on
//! stderr, `prism: error: …`, and nothing on stdout or in the output file.

mod color;
mod convert;
mod fields;
mod image;
mod input;
mod output;
mod plot;
mod render;
mod rows;
mod upsample;

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand, ValueEnum};
use prism::adaptation::ChromaticAdaptationTransform;
use prism::colorimetry::Observer;
use prism::models::rgb::{self, RgbColourspace};

/// A failure to report: its message (one line) and exit code.
#[derive(Debug)]
pub struct CliError {
    pub code: i32,
    pub message: String,
}

impl CliError {
    /// Bad data: exit 1.
    pub fn data(message: impl Into<String>) -> Self {
        CliError {
            code: 1,
            message: message.into(),
        }
    }

    /// Bad usage: exit 2.
    pub fn usage(message: impl Into<String>) -> Self {
        CliError {
            code: 2,
            message: message.into(),
        }
    }
}

pub type CliResult<T> = std::result::Result<T, CliError>;

#[derive(Parser, Debug)]
#[command(
    name = "prism",
    version,
    about = "Spectral colour science: spectra in, colours out",
    long_about = "Spectral colour science: spectra in, colours out.\n\n\
        Exit codes: 0 success, 1 bad data (unreadable or invalid input, unwritable output), \
        2 bad usage.",
    propagate_version = true
)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Spectra → XYZ, xyY, Lab, Luv, LCh, RGB, hex, HSV, HSL, CMY(K), CCT, dominant wavelength.
    #[command(visible_alias = "colour")]
    Color(ColorArgs),
    /// Closed-form conversions between colour spaces.
    Convert(ConvertArgs),
    /// Colour difference ΔE between two CIELAB colours.
    #[command(name = "delta-e")]
    DeltaE(DeltaEArgs),
    /// List the built-in illuminants, observers, colourspaces and methods.
    List(ListArgs),
    /// RGB → spectrum (Jakob 2019, Mallett 2019, Smits 1999), as CSV `prism color` reads.
    Upsample(upsample::UpsampleArgs),
    /// Plot spectra in their own colours and their CIE 1931 chromaticities (PNG or SVG).
    Plot(plot::PlotArgs),
    /// Render a scene (OpenGL fixed-function lighting, RGB or spectral) to PNG or EXR.
    Render(render::RenderArgs),
}

/// Output formats.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    Table,
    Json,
    Csv,
}

/// Tristimulus integration methods.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    /// ASTM E308-15 (1, 5, 10 or 20 nm data), colour-science's default.
    #[value(name = "astm-e308")]
    AstmE308,
    /// Align to the 1 nm CMFs and sum (any sampling).
    Integration,
}

/// The fields `prism color --to` selects.
#[derive(ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum Field {
    Xyz,
    Xyy,
    Lab,
    Luv,
    Lch,
    /// RGB (encoded, unclamped), the colourspace's name and in_gamut.
    Rgb,
    Hex,
    Hsv,
    Hsl,
    Cmy,
    Cmyk,
    Cct,
    Dominant,
}

impl Field {
    pub const ALL: [Field; 13] = [
        Field::Xyz,
        Field::Xyy,
        Field::Lab,
        Field::Luv,
        Field::Lch,
        Field::Rgb,
        Field::Hex,
        Field::Hsv,
        Field::Hsl,
        Field::Cmy,
        Field::Cmyk,
        Field::Cct,
        Field::Dominant,
    ];
}

/// `--adaptation`: a transform, or none.
#[derive(Clone, Copy, Debug)]
pub struct Adaptation(pub Option<ChromaticAdaptationTransform>);

fn parse_adaptation(s: &str) -> Result<Adaptation, String> {
    if s.eq_ignore_ascii_case("none") {
        return Ok(Adaptation(None));
    }
    ChromaticAdaptationTransform::from_name(s)
        .map(|t| Adaptation(Some(t)))
        .map_err(|e| format!("{e}, or none"))
}

fn parse_observer(s: &str) -> Result<Observer, String> {
    Observer::from_name(s).map_err(|e| e.to_string())
}

fn parse_colourspace(s: &str) -> Result<&'static RgbColourspace, String> {
    rgb::colourspace(s).map_err(|e| e.to_string())
}

#[derive(Args, Debug)]
#[command(after_help = "INPUTS:\n  \
    FILE             a CSV (header 'wavelength,<name>…', one column per spectrum; ',', ';' or tab)\n                   \
    or JSON ({\"name\",\"wavelengths\",\"values\"}, {\"shape\":[start,end,interval],\"values\"} or an array)\n  \
    -                stdin (CSV or JSON, detected from the first character)\n  \
    D65, FL11, A, …  a built-in illuminant (see `prism list illuminants`)\n  \
    planck:3200      a blackbody at 3200 K (360–830 nm, 1 nm)\n  \
    daylight:5000    the CIE D-series illuminant at 5000 K\n  \
    colorchecker[:NAME]  the 24 ColorChecker patches, or one (use with --reflectance)\n\n\
WHITES AND ADAPTATION:\n  \
    Reflectance: k = 100 / Σ S ȳ Δλ; Lab/Luv, CCT and dominant wavelength are relative to the\n  \
    illuminant's white (the perfect reflector, computed the same way); RGB is adapted from that\n  \
    white to the colourspace's whitepoint with --adaptation (none: no adaptation).\n  \
    Emission: Y = 100 (--absolute: k = 683 lm/W for XYZ and xyY; the other fields use Y = 100);\n  \
    the light is seen by an observer adapted to the colourspace's white: Lab/Luv and dominant\n  \
    wavelength are relative to it and no adaptation is applied.")]
struct ColorArgs {
    /// Spectrum files, '-' for stdin, or built-in names (see INPUTS below).
    #[arg(required_unless_present_any = ["rows", "image"], value_name = "FILE|NAME")]
    inputs: Vec<String>,
    /// Read FILE ('-': stdin) in the transposed layout for large batches: a header row of
    /// wavelengths (optionally after a name column), one spectrum per row; streamed.
    #[arg(long, value_name = "FILE", conflicts_with = "inputs")]
    rows: Option<String>,
    /// A spectral OpenEXR (Fichet et al. 2021: emissive channels S0.<λ>nm)
    /// → an image of its colours: `-o out.png` (sRGB) or `-o out.exr` (linear
    /// sRGB), XYZ in the renderer's units (radiance relative to D65, Y = 1).
    #[arg(long, value_name = "FILE.exr", conflicts_with_all = ["inputs", "rows"], requires = "output")]
    image: Option<PathBuf>,
    /// Treat the spectra as reflectance/transmittance factors (default: emission).
    #[arg(long)]
    reflectance: bool,
    /// Illuminant for --reflectance: a built-in name, planck:K, daylight:K or a file.
    #[arg(long, value_name = "NAME|FILE")]
    illuminant: Option<String>,
    /// Standard observer: 1931 (2°) or 1964 (10°).
    #[arg(long, default_value = "1931", value_parser = parse_observer)]
    observer: Observer,
    /// Tristimulus method.
    #[arg(long, value_enum, default_value_t = Method::AstmE308)]
    method: Method,
    /// Chromatic adaptation to the colourspace's white (reflectance only):
    /// bradford, cat02, cat16, von-kries, xyz-scaling, sharp, cmccat2000 or none.
    #[arg(long, default_value = "cat02", value_parser = parse_adaptation)]
    adaptation: Adaptation,
    /// Output RGB colourspace (see `prism list colourspaces`).
    #[arg(long, default_value = "srgb", value_parser = parse_colourspace)]
    colourspace: &'static RgbColourspace,
    /// Emission in absolute units: k = 683 lm/W (W/(sr·m²·nm) → cd/m²).
    #[arg(long)]
    absolute: bool,
    /// Output format [default: table on a terminal, json otherwise].
    #[arg(long, value_enum)]
    format: Option<Format>,
    /// Fields to output, comma-separated [default: all].
    #[arg(long, value_enum, value_delimiter = ',')]
    to: Vec<Field>,
    /// Write to FILE (atomically: a failing run leaves no partial or clobbered file).
    #[arg(short, long, value_name = "FILE")]
    output: Option<PathBuf>,
}

#[derive(Args, Debug)]
#[command(after_help = "SPACES:\n  \
    xyz, xyy (Y on the --scale), lab, luv, lch (LCh ab), hsv, hsl, cmy, cmyk and hex (of the\n  \
    --colourspace's encoded RGB), rgb (the --colourspace, encoded), linear-rgb,\n  \
    any RGB space by name (srgb, display-p3, …: encoded) or linear-NAME (linear-srgb, …).\n  \
    Lab/Luv/LCh are relative to the --colourspace's white; RGB spaces with another whitepoint\n  \
    are adapted to it with --adaptation.\n\n\
VALUES:\n  \
    comma-separated components (0.2,0.4,0.6; four for cmyk) or #rrggbb (hex and RGB spaces);\n  \
    none or '-': read stdin, one value per line ('#' comments and blank lines skipped).\n  \
    Put `--` before values that start with '-'.")]
struct ConvertArgs {
    /// The space of the input values.
    #[arg(long, value_name = "SPACE")]
    from: String,
    /// Target space(s), comma-separated.
    #[arg(
        long,
        value_name = "SPACE[,SPACE...]",
        value_delimiter = ',',
        required = true
    )]
    to: Vec<String>,
    /// Values to convert (none or '-': stdin).
    #[arg(value_name = "VALUES")]
    values: Vec<String>,
    /// RGB colourspace for rgb, hsv, hsl, cmy, cmyk, hex, and the white of Lab/Luv.
    #[arg(long, default_value = "srgb", value_parser = parse_colourspace)]
    colourspace: &'static RgbColourspace,
    /// Chromatic adaptation between RGB spaces of different whitepoints (or none).
    #[arg(long, default_value = "cat02", value_parser = parse_adaptation)]
    adaptation: Adaptation,
    /// Scale of XYZ and xyY's Y: 1 (the white has Y = 1) or 100.
    #[arg(long, default_value = "1", value_parser = ["1", "100"])]
    scale: String,
    /// Output format [default: table on a terminal, json otherwise].
    #[arg(long, value_enum)]
    format: Option<Format>,
}

#[derive(Args, Debug)]
struct DeltaEArgs {
    /// Reference colour, L,a,b.
    #[arg(value_name = "LAB1", allow_hyphen_values = true)]
    lab1: String,
    /// Sample colour, L,a,b.
    #[arg(value_name = "LAB2", allow_hyphen_values = true)]
    lab2: String,
    /// Formula: 2000, 1994, 1976, cmc (or colour-science's names: "CMC 1:1", "CIE 1994 textiles", …).
    #[arg(long, default_value = "2000")]
    method: String,
    /// Output format [default: table, i.e. the bare number].
    #[arg(long, value_enum)]
    format: Option<Format>,
}

#[derive(ValueEnum, Clone, Copy, Debug)]
enum ListWhat {
    Illuminants,
    Observers,
    Colourspaces,
    Methods,
    Colorchecker,
}

#[derive(Args, Debug)]
struct ListArgs {
    /// What to list.
    #[arg(value_enum)]
    what: ListWhat,
}

/// Parse the command line, run it, report; returns the exit code.
pub fn run() -> i32 {
    let cli = match Cli::try_parse_from(negative_values_as_positionals(
        std::env::args_os().collect(),
    )) {
        Ok(cli) => cli,
        Err(e) if !e.use_stderr() => {
            // --help, --version.
            let _ = e.print();
            return e.exit_code();
        }
        Err(e) => {
            // clap's usage errors, folded to the one-line form of every error.
            let text = e.to_string();
            let parts: Vec<&str> = text
                .lines()
                .map(str::trim)
                .filter(|l| {
                    !l.is_empty()
                        && !l.starts_with("For more information")
                        && !l.starts_with("Usage:")
                })
                .collect();
            let message = parts.join(" ");
            let message = message.strip_prefix("error: ").unwrap_or(&message);
            eprintln!("prism: error: {message} (see `prism --help`)");
            return e.exit_code();
        }
    };
    let result = match cli.command {
        Command::Color(a) => color::run(a),
        Command::Convert(a) => convert::run(a),
        Command::DeltaE(a) => convert::run_delta_e(a),
        Command::List(a) => list(a),
        Command::Upsample(a) => upsample::run(a),
        Command::Plot(a) => plot::run(a),
        Command::Render(a) => render::run(a),
    };
    match result {
        Ok(()) => 0,
        Err(e) => {
            // One line, whatever the offending value holds.
            let line: String = e
                .message
                .chars()
                .flat_map(|c| {
                    if c.is_control() {
                        c.escape_default().collect::<Vec<_>>()
                    } else {
                        vec![c]
                    }
                })
                .collect();
            eprintln!("prism: error: {line}");
            e.code
        }
    }
}

/// `prism convert` values may start with '-' (`-0.1,0.2,0.3`): clap would read
/// them as options.  Unless `--` is already there, move the positional tokens
/// of `convert` (in order) after a `--`, leaving the options in front.
fn negative_values_as_positionals(args: Vec<std::ffi::OsString>) -> Vec<std::ffi::OsString> {
    const TAKES_VALUE: [&str; 6] = [
        "--from",
        "--to",
        "--colourspace",
        "--adaptation",
        "--scale",
        "--format",
    ];
    let is_convert = args.get(1).is_some_and(|a| a == "convert");
    if !is_convert || args.iter().any(|a| a == "--") {
        return args;
    }
    let negative_value = |t: &str| {
        t.len() > 1
            && t.starts_with('-')
            && t[1..].starts_with(|c: char| c.is_ascii_digit() || c == '.')
    };
    if !args.iter().filter_map(|a| a.to_str()).any(negative_value) {
        return args;
    }
    let mut options = args[..2].to_vec();
    let mut positionals = Vec::new();
    let mut i = 2;
    while i < args.len() {
        let t = args[i].to_string_lossy();
        if TAKES_VALUE.contains(&t.as_ref()) {
            options.extend(args[i..(i + 2).min(args.len())].iter().cloned());
            i += 2;
            continue;
        }
        if t.starts_with('-') && t.len() > 1 && !negative_value(&t) {
            options.push(args[i].clone());
        } else {
            positionals.push(args[i].clone());
        }
        i += 1;
    }
    options.push("--".into());
    options.extend(positionals);
    options
}

/// The default format: table on a terminal, json otherwise.
pub fn default_format(to_file: bool) -> Format {
    use std::io::IsTerminal;
    if !to_file && std::io::stdout().is_terminal() {
        Format::Table
    } else {
        Format::Json
    }
}

fn list(a: ListArgs) -> CliResult<()> {
    let mut out = String::new();
    match a.what {
        ListWhat::Illuminants => {
            for n in prism::data::illuminants() {
                out.push_str(&n.name);
                out.push('\n');
            }
            out.push_str("planck:<K>\ndaylight:<K>  (4000–25000 K)\n");
        }
        ListWhat::Observers => {
            out.push_str("1931  CIE 1931 2° standard observer (default)\n");
            out.push_str("1964  CIE 1964 10° supplementary standard observer\n");
        }
        ListWhat::Colourspaces => {
            for c in rgb::colourspaces() {
                out.push_str(&format!(
                    "{:<14} whitepoint {} ({:.4}, {:.4})\n",
                    c.name(),
                    c.whitepoint_name(),
                    c.whitepoint()[0],
                    c.whitepoint()[1]
                ));
            }
        }
        ListWhat::Methods => {
            out.push_str(
                "tristimulus (--method of color):\n  astm-e308 (default)\n  integration\n",
            );
            out.push_str("chromatic adaptation (--adaptation):\n");
            for t in ChromaticAdaptationTransform::ALL {
                let default = if t == ChromaticAdaptationTransform::Cat02 {
                    " (default)"
                } else {
                    ""
                };
                out.push_str(&format!("  {}{default}\n", t.name()));
            }
            out.push_str("  none\n");
            out.push_str(
                "colour difference (--method of delta-e):\n  2000 (default)\n  1994\n  1976\n  cmc\n",
            );
            out.push_str("correlated colour temperature:\n  Ohno 2013\n");
        }
        ListWhat::Colorchecker => {
            for n in prism::data::colorchecker() {
                out.push_str(&n.name);
                out.push('\n');
            }
        }
    }
    output::emit(&out, None)
}

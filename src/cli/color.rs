//! `prism color`: spectra → every colour value.

use prism::Error;
use prism::colorimetry::dominant::dominant_wavelength;
use prism::colorimetry::{
    Observer, Tristimulus, TristimulusMethod, Xyz, emissive_xyz_absolute, emissive_xyz_relative,
};
use prism::models::rgb::cmyk::{rgb_to_cmy, rgb_to_cmyk};
use prism::models::rgb::cylindrical::{rgb_to_hsl, rgb_to_hsv};
use prism::models::rgb::hex::rgb_to_hex;
use prism::models::rgb::{RgbColourspace, clip, in_gamut};
use prism::models::{cie_lab, cie_luv, cie_xyy};
use prism::spectra::SampledSpectrum;
use prism::temperature::{CctDuv, ohno2013};

use super::input::{self, Input};
use super::output;
use super::{CliError, CliResult, ColorArgs, Field, Format, Method, default_format};

use glam::DMat3;
use prism::adaptation::{ChromaticAdaptationTransform, matrix_von_kries};
use prism::models::common;

/// Tolerance of `in_gamut` on the encoded values: half an 8-bit code value,
/// so that e.g. the D65 spectrum (xy 0.31271, 0.32902) counts as sRGB's white.
const GAMUT_TOLERANCE: f64 = 0.5 / 255.0;

/// Everything `prism color` reports for one spectrum.
pub(super) struct Colour {
    name: String,
    xyz: [f64; 3],
    xyy: [f64; 3],
    lab: [f64; 3],
    luv: [f64; 3],
    lch: [f64; 3],
    rgb: [f64; 3],
    in_gamut: bool,
    hsv: [f64; 3],
    hsl: [f64; 3],
    cmy: [f64; 3],
    cmyk: [f64; 4],
    cct: Option<CctDuv>,
    dominant: Option<Dominant>,
}

pub(super) struct Dominant {
    wavelength: f64,
    xy: [f64; 2],
    purity: f64,
    white: [f64; 2],
}

/// A hint for errors that a different method would avoid.
pub(super) fn hint(e: &Error) -> &'static str {
    match e {
        Error::AstmE308Interval { .. }
        | Error::AstmE308Grid { .. }
        | Error::AstmE308TooShort { .. } => {
            " (use `--method integration`, or resample the data to 1, 5, 10 or 20 nm)"
        }
        _ => "",
    }
}

fn spectrum_error(input: &Input, e: Error) -> CliError {
    let at = if input.source == input.name {
        format!("'{}'", input.source)
    } else {
        format!("{}: spectrum '{}'", input.source, input.name)
    };
    CliError::data(format!("{at}: {e}{}", hint(&e)))
}

pub(super) struct Setup {
    pub observer: Observer,
    pub method: TristimulusMethod,
    /// Reflectance: the Tristimulus under the illuminant.
    pub reflectance: Option<Tristimulus>,
    pub absolute: bool,
    pub adaptation: Option<ChromaticAdaptationTransform>,
    pub colourspace: &'static RgbColourspace,
}

/// Which derived values to compute (the others stay zero: never output).
#[derive(Clone, Copy)]
pub(super) struct Needs {
    pub lab: bool,
    pub luv: bool,
    pub rgb_models: bool,
    pub cct: bool,
    pub dominant: bool,
}

impl Needs {
    pub fn of(fields: &[Field]) -> Self {
        let any = |f: &[Field]| f.iter().any(|x| fields.contains(x));
        Needs {
            lab: any(&[Field::Lab, Field::Lch]),
            luv: any(&[Field::Luv]),
            rgb_models: any(&[Field::Hsv, Field::Hsl, Field::Cmy, Field::Cmyk]),
            cct: any(&[Field::Cct]),
            dominant: any(&[Field::Dominant]),
        }
    }
}

pub fn run(a: ColorArgs) -> CliResult<()> {
    if let Some(image) = &a.image {
        let out = a.output.as_deref().expect("clap requires -o with --image");
        return super::image::run(image, out);
    }
    if a.illuminant.is_some() && !a.reflectance {
        return Err(CliError::usage(
            "--illuminant applies to --reflectance only (emission spectra are their own light)",
        ));
    }
    if a.absolute && a.reflectance {
        return Err(CliError::usage(
            "--absolute applies to emission only; reflectance is relative (Y = 100 for the perfect reflector)",
        ));
    }
    let method = match a.method {
        Method::AstmE308 => TristimulusMethod::AstmE308,
        Method::Integration => TristimulusMethod::Integration,
    };
    let reflectance = if a.reflectance {
        let name = a.illuminant.as_deref().unwrap_or("D65");
        let mut found = input::load(name)?;
        if found.len() != 1 {
            return Err(CliError::data(format!(
                "--illuminant {name}: holds {} spectra; expected exactly one",
                found.len()
            )));
        }
        let ill = found.remove(0);
        let t = Tristimulus::new(a.observer, Some(&ill.spectrum), method)
            .map_err(|e| spectrum_error(&ill, e))?;
        Some(t)
    } else {
        None
    };
    let setup = Setup {
        observer: a.observer,
        method,
        reflectance,
        absolute: a.absolute,
        adaptation: a.adaptation.0,
        colourspace: a.colourspace,
    };
    let fields: Vec<Field> = if a.to.is_empty() {
        Field::ALL.to_vec()
    } else {
        a.to.clone()
    };
    let format = a
        .format
        .unwrap_or_else(|| default_format(a.output.is_some()));
    let swatch = {
        use std::io::IsTerminal;
        format == Format::Table && a.output.is_none() && std::io::stdout().is_terminal()
    };
    if let Some(rows) = &a.rows {
        return super::rows::run(rows, &setup, &fields, format, swatch, a.output.as_deref());
    }
    let needs = Needs::of(&fields);
    let mut colours = Vec::new();
    for arg in &a.inputs {
        for input in input::load(arg)? {
            colours.push(compute(&setup, &input, needs).map_err(|e| spectrum_error(&input, e))?);
        }
    }
    let cs = setup.colourspace;
    let text = match format {
        Format::Json => {
            let objects: Vec<String> = colours
                .iter()
                .map(|c| json_object(c, &fields, cs))
                .collect();
            output::array(&objects)
        }
        Format::Csv => {
            let mut out = output::csv_line(&csv_header(&fields));
            for c in &colours {
                csv_record_into(&mut out, &c.name, c, &fields, cs);
            }
            out
        }
        Format::Table => {
            let mut out = String::new();
            for (i, c) in colours.iter().enumerate() {
                if i > 0 {
                    out.push('\n');
                }
                table_entry(&mut out, c, &fields, cs, swatch);
            }
            out
        }
    };
    output::emit(&text, a.output.as_deref())
}

fn unit(xyz: Xyz) -> [f64; 3] {
    xyz.to_unit_scale()
}

fn compute(s: &Setup, input: &Input, needs: Needs) -> prism::Result<Colour> {
    let sd = &input.spectrum;
    let cs = s.colourspace;
    // `report`: XYZ as output; `rel`: the Y = 100 scale the models use;
    // `white`: the reference white on that scale.
    let (report, rel, white) = match &s.reflectance {
        Some(t) => {
            let xyz = t.xyz(sd)?;
            let white = t.xyz(&perfect_reflector(sd)?)?;
            (xyz, xyz, unit(white))
        }
        None => {
            let rel = emissive_xyz_relative(sd, s.observer, s.method)?;
            let report = if s.absolute {
                emissive_xyz_absolute(sd, s.observer, s.method)?
            } else {
                rel
            };
            (report, rel, cs.white_xyz())
        }
    };
    Ok(derive(
        s,
        input.name.clone(),
        report.to_array(),
        rel.to_array(),
        &White::new(s, white),
        needs,
    ))
}

/// The perfect reflector (1 everywhere) on `sd`'s wavelengths, interpolated
/// and extrapolated as `sd` is.
pub(super) fn perfect_reflector(sd: &SampledSpectrum) -> prism::Result<SampledSpectrum> {
    Ok(
        SampledSpectrum::new(sd.wavelengths().to_vec(), vec![1.0; sd.len()])?
            .with_interpolation(sd.interpolation())
            .with_extrapolation(sd.extrapolation()),
    )
}

/// The reference white and what follows from it alone, built once per white
/// rather than once per colour (`--rows` shares one over every row).
pub(super) struct White {
    /// XYZ, Y = 1.
    xyz: [f64; 3],
    xy: [f64; 2],
    /// The chromatic adaptation from `xy` to the colourspace's whitepoint,
    /// when reflectance is adapted.  Applied in two steps (adapt, then the
    /// colourspace's XYZ→RGB) exactly as `xyz_to_rgb_adapted` does, so the
    /// output is the same to the bit; the single product matrix would differ
    /// by rounding.
    cat: Option<DMat3>,
}

impl White {
    pub fn new(s: &Setup, xyz: [f64; 3]) -> Self {
        let xy = cie_xyy::xyz_to_xy(xyz);
        let cat = match (&s.reflectance, s.adaptation) {
            (Some(_), Some(cat)) => Some(matrix_von_kries(
                cie_xyy::xy_to_xyz(xy),
                cie_xyy::xy_to_xyz(s.colourspace.whitepoint()),
                cat,
            )),
            _ => None,
        };
        White { xyz, xy, cat }
    }
}

/// Every colour value from XYZ: `report` as output, `rel` on the Y = 100
/// scale the models use, `white` the reference white (Y = 1).
pub(super) fn derive(
    s: &Setup,
    name: String,
    report: [f64; 3],
    rel: [f64; 3],
    white: &White,
    needs: Needs,
) -> Colour {
    let cs = s.colourspace;
    let (white_xy, cat, white) = (white.xy, white.cat, white.xyz);
    let xyz1 = rel.map(|v| v / 100.0);
    let lab = if needs.lab {
        cie_lab::xyz_to_lab(xyz1, white)
    } else {
        [0.0; 3]
    };
    let luv = if needs.luv {
        cie_luv::xyz_to_luv(xyz1, white)
    } else {
        [0.0; 3]
    };
    let linear = match &cat {
        Some(m) => cs.xyz_to_rgb(common::mul(m, xyz1)),
        None => cs.xyz_to_rgb(xyz1),
    };
    let rgb = cs.transfer().encode3(linear);
    // hex, HSV, HSL, CMY and CMYK describe the displayable colour: clipped.
    let clipped = clip(rgb);
    let black = rel.iter().all(|&c| c == 0.0);
    let xy = cie_xyy::xyz_to_xy(xyz1);
    let cct = if black || !needs.cct {
        None
    } else {
        ohno2013::xy_to_cct_duv(xy).ok()
    };
    let dominant = if black || !needs.dominant {
        None
    } else {
        dominant_wavelength(xy, white_xy, s.observer)
            .ok()
            .filter(|d| d.wavelength.is_finite())
            .map(|d| Dominant {
                wavelength: d.wavelength,
                xy: d.xy_wl,
                // p_e = |xy − xy_n| / |xy_d − xy_n|, from the one locus search.
                purity: {
                    let far = (d.xy_wl[0] - white_xy[0]).hypot(d.xy_wl[1] - white_xy[1]);
                    let near = (xy[0] - white_xy[0]).hypot(xy[1] - white_xy[1]);
                    if far == 0.0 { 0.0 } else { near / far }
                },
                white: white_xy,
            })
    };
    Colour {
        name,
        xyz: report,
        xyy: cie_xyy::xyz_to_xyy(report),
        lab,
        luv,
        lch: if needs.lab {
            cie_lab::lab_to_lch(lab)
        } else {
            [0.0; 3]
        },
        rgb,
        in_gamut: in_gamut(rgb, GAMUT_TOLERANCE),
        hsv: if needs.rgb_models {
            rgb_to_hsv(clipped)
        } else {
            [0.0; 3]
        },
        hsl: if needs.rgb_models {
            rgb_to_hsl(clipped)
        } else {
            [0.0; 3]
        },
        cmy: if needs.rgb_models {
            rgb_to_cmy(clipped)
        } else {
            [0.0; 3]
        },
        cmyk: if needs.rgb_models {
            rgb_to_cmyk(clipped)
        } else {
            [0.0; 4]
        },
        cct,
        dominant,
    }
}

/// One spectrum's JSON object (the `prism color` contract).
pub(super) fn json_object(c: &Colour, fields: &[Field], cs: &RgbColourspace) -> String {
    use output::{num, nums, object, string};
    let mut p: Vec<(String, String)> = vec![("name".into(), string(&c.name))];
    for f in fields {
        match f {
            Field::Xyz => p.push(("XYZ".into(), nums(&c.xyz))),
            Field::Xyy => p.push(("xyY".into(), nums(&c.xyy))),
            Field::Lab => p.push(("Lab".into(), nums(&c.lab))),
            Field::Luv => p.push(("Luv".into(), nums(&c.luv))),
            Field::Lch => p.push(("LCh".into(), nums(&c.lch))),
            Field::Rgb => {
                p.push(("RGB".into(), nums(&c.rgb)));
                p.push(("colourspace".into(), string(cs.name())));
                p.push(("in_gamut".into(), c.in_gamut.to_string()));
            }
            Field::Hex => p.push(("hex".into(), string(&rgb_to_hex(c.rgb)))),
            Field::Hsv => p.push(("HSV".into(), nums(&c.hsv))),
            Field::Hsl => p.push(("HSL".into(), nums(&c.hsl))),
            Field::Cmy => p.push(("CMY".into(), nums(&c.cmy))),
            Field::Cmyk => p.push(("CMYK".into(), nums(&c.cmyk))),
            Field::Cct => p.push((
                "CCT".into(),
                c.cct.map_or_else(
                    || "null".into(),
                    |t| {
                        object(&[
                            ("K".into(), num(t.cct)),
                            ("Duv".into(), num(t.duv)),
                            ("method".into(), string("Ohno 2013")),
                        ])
                    },
                ),
            )),
            Field::Dominant => p.push((
                "dominant_wavelength".into(),
                c.dominant.as_ref().map_or_else(
                    || "null".into(),
                    |d| {
                        object(&[
                            ("nm".into(), num(d.wavelength)),
                            ("complementary".into(), (d.wavelength < 0.0).to_string()),
                            ("xy".into(), nums(&d.xy)),
                            ("excitation_purity".into(), num(d.purity)),
                            ("white_xy".into(), nums(&d.white)),
                        ])
                    },
                ),
            )),
        }
    }
    object(&p)
}

/// The CSV header row for `fields`.
pub(super) fn csv_header(fields: &[Field]) -> Vec<String> {
    let mut header: Vec<String> = vec!["name".into()];
    let triple = |h: &mut Vec<String>, prefix: &str, parts: &[&str]| {
        h.extend(parts.iter().map(|p| format!("{prefix}_{p}")));
    };
    for f in fields {
        match f {
            Field::Xyz => triple(&mut header, "XYZ", &["X", "Y", "Z"]),
            Field::Xyy => triple(&mut header, "xyY", &["x", "y", "Y"]),
            Field::Lab => triple(&mut header, "Lab", &["L", "a", "b"]),
            Field::Luv => triple(&mut header, "Luv", &["L", "u", "v"]),
            Field::Lch => triple(&mut header, "LCh", &["L", "C", "h"]),
            Field::Rgb => {
                triple(&mut header, "RGB", &["R", "G", "B"]);
                header.push("colourspace".into());
                header.push("in_gamut".into());
            }
            Field::Hex => header.push("hex".into()),
            Field::Hsv => triple(&mut header, "HSV", &["H", "S", "V"]),
            Field::Hsl => triple(&mut header, "HSL", &["H", "S", "L"]),
            Field::Cmy => triple(&mut header, "CMY", &["C", "M", "Y"]),
            Field::Cmyk => triple(&mut header, "CMYK", &["C", "M", "Y", "K"]),
            Field::Cct => triple(&mut header, "CCT", &["K", "Duv"]),
            Field::Dominant => {
                header.push("dominant_wavelength_nm".into());
                header.push("excitation_purity".into());
            }
        }
    }
    header
}

/// Append one spectrum's CSV record (and its line ending) to `out`, named
/// `name` (`c`'s own name, or one that `--rows` lends without allocating).
pub(super) fn csv_record_into(
    out: &mut String,
    name: &str,
    c: &Colour,
    fields: &[Field],
    cs: &RgbColourspace,
) {
    let nums = |out: &mut String, v: &[f64]| {
        for &x in v {
            out.push(',');
            output::push_f64(out, x);
        }
    };
    output::csv_cell_into(out, name);
    for f in fields {
        match f {
            Field::Xyz => nums(out, &c.xyz),
            Field::Xyy => nums(out, &c.xyy),
            Field::Lab => nums(out, &c.lab),
            Field::Luv => nums(out, &c.luv),
            Field::Lch => nums(out, &c.lch),
            Field::Rgb => {
                nums(out, &c.rgb);
                out.push(',');
                output::csv_cell_into(out, cs.name());
                out.push_str(if c.in_gamut { ",true" } else { ",false" });
            }
            Field::Hex => {
                out.push(',');
                out.push_str(&rgb_to_hex(c.rgb));
            }
            Field::Hsv => nums(out, &c.hsv),
            Field::Hsl => nums(out, &c.hsl),
            Field::Cmy => nums(out, &c.cmy),
            Field::Cmyk => nums(out, &c.cmyk),
            Field::Cct => match c.cct {
                Some(t) => nums(out, &[t.cct, t.duv]),
                None => out.push_str(",,"),
            },
            Field::Dominant => match &c.dominant {
                Some(d) => nums(out, &[d.wavelength, d.purity]),
                None => out.push_str(",,"),
            },
        }
    }
    out.push('\n');
}

/// One spectrum's block of the table format.
pub(super) fn table_entry(
    out: &mut String,
    c: &Colour,
    fields: &[Field],
    cs: &RgbColourspace,
    swatch: bool,
) {
    let row = |out: &mut String, label: &str, v: &[f64], decimals: usize| {
        let cells: Vec<String> = v.iter().map(|x| format!("{x:>10.decimals$}")).collect();
        out.push_str(&format!("  {label:<9}{}\n", cells.join(" ")));
    };
    if swatch {
        out.push_str(&format!("{} {}\n", output::swatch(c.rgb), c.name));
    } else {
        out.push_str(&format!("{}\n", c.name));
    }
    for f in fields {
        match f {
            Field::Xyz => row(out, "XYZ", &c.xyz, 4),
            Field::Xyy => row(out, "xyY", &c.xyy, 5),
            Field::Lab => row(out, "Lab", &c.lab, 4),
            Field::Luv => row(out, "Luv", &c.luv, 4),
            Field::Lch => row(out, "LCh", &c.lch, 4),
            Field::Rgb => {
                let cells: Vec<String> = c.rgb.iter().map(|x| format!("{x:>10.6}")).collect();
                out.push_str(&format!(
                    "  {:<9}{}  {}{}\n",
                    "RGB",
                    cells.join(" "),
                    cs.name(),
                    if c.in_gamut { "" } else { " (out of gamut)" }
                ));
            }
            Field::Hex => out.push_str(&format!("  {:<9}{}\n", "hex", rgb_to_hex(c.rgb))),
            Field::Hsv => row(out, "HSV", &c.hsv, 4),
            Field::Hsl => row(out, "HSL", &c.hsl, 4),
            Field::Cmy => row(out, "CMY", &c.cmy, 4),
            Field::Cmyk => row(out, "CMYK", &c.cmyk, 4),
            Field::Cct => match c.cct {
                Some(t) => out.push_str(&format!(
                    "  {:<9}{:.1} K, Duv {:.5} (Ohno 2013)\n",
                    "CCT", t.cct, t.duv
                )),
                None => out.push_str(&format!("  {:<9}undefined\n", "CCT")),
            },
            Field::Dominant => match &c.dominant {
                Some(d) if d.wavelength < 0.0 => out.push_str(&format!(
                    "  {:<9}complementary {:.0} nm, purity {:.4}\n",
                    "λd", -d.wavelength, d.purity
                )),
                Some(d) => out.push_str(&format!(
                    "  {:<9}{:.0} nm, purity {:.4}\n",
                    "λd", d.wavelength, d.purity
                )),
                None => out.push_str(&format!("  {:<9}undefined\n", "λd")),
            },
        }
    }
}

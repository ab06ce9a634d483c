//! The `prism color` fields (`--to`) of a [`Colour`] as JSON, CSV and table
//! text, shared by the spectra given as arguments and `--rows`.

use prism::Error;
use prism::models::rgb::RgbColourspace;
use prism::models::rgb::hex::rgb_to_hex;
use prism::report::{Colour, Needs};

use super::Field;
use super::output;

/// A hint for errors that a different method would avoid.
pub fn hint(e: &Error) -> &'static str {
    match e {
        Error::AstmE308Interval { .. }
        | Error::AstmE308Grid { .. }
        | Error::AstmE308TooShort { .. } => {
            " (use `--method integration`, or resample the data to 1, 5, 10 or 20 nm)"
        }
        _ => "",
    }
}

/// Which values `fields` need.
pub fn needs(fields: &[Field]) -> Needs {
    let any = |f: &[Field]| f.iter().any(|x| fields.contains(x));
    Needs {
        lab: any(&[Field::Lab, Field::Lch]),
        luv: any(&[Field::Luv]),
        rgb_models: any(&[Field::Hsv, Field::Hsl, Field::Cmy, Field::Cmyk]),
        cct: any(&[Field::Cct]),
        dominant: any(&[Field::Dominant]),
    }
}

/// One spectrum's JSON object (the `prism color` contract).
pub fn json_object(c: &Colour, fields: &[Field], cs: &RgbColourspace) -> String {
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
pub fn csv_header(fields: &[Field]) -> Vec<String> {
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
pub fn csv_record_into(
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
pub fn table_entry(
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

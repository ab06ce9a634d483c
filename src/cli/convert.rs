//! `prism convert` (closed-form conversions through XYZ) and `prism delta-e`.

use std::io::BufRead;

use prism::Error;
use prism::difference::DeltaE;
use prism::models::convert::{Converter, Space, Value};
use prism::models::rgb::hex::hex_to_rgb;

use super::output;
use super::{CliError, CliResult, ConvertArgs, DeltaEArgs, Format, default_format};

/// A value's parse error as the command line words it.
fn value_message(e: Error) -> String {
    match e {
        Error::HexNeedsRgb { text, expected, .. } => format!(
            "'{text}': a #rrggbb value needs --from hex or an RGB space; expected {expected} comma-separated numbers"
        ),
        e => e.to_string(),
    }
}

pub fn run(a: ConvertArgs) -> CliResult<()> {
    let ctx = Converter {
        colourspace: a.colourspace,
        adaptation: a.adaptation.0,
        scale: if a.scale == "100" { 100.0 } else { 1.0 },
    };
    let space = |name: &str| {
        Space::parse(name, ctx.colourspace).map_err(|e| CliError::usage(e.to_string()))
    };
    let from = space(&a.from)?;
    let targets: Vec<Space> = a.to.iter().map(|t| space(t)).collect::<CliResult<_>>()?;
    // (location, text) of each value.
    let mut values: Vec<(Option<usize>, String)> = Vec::new();
    if a.values.is_empty() || a.values == ["-"] {
        for (i, line) in std::io::stdin().lock().lines().enumerate() {
            let line =
                line.map_err(|e| CliError::data(format!("<stdin>:{}: cannot read: {e}", i + 1)))?;
            let t = line.trim();
            let comment = t.starts_with("//") || (t.starts_with('#') && hex_to_rgb(t).is_err());
            if !t.is_empty() && !comment {
                values.push((Some(i + 1), t.to_owned()));
            }
        }
    } else {
        values.extend(a.values.iter().map(|v| (None, v.clone())));
    }
    let mut results = Vec::new();
    for (line, text) in &values {
        let (space, v) = ctx.parse_value(from, text).map_err(|e| {
            let m = value_message(e);
            match line {
                Some(l) => CliError::data(format!("<stdin>:{l}: {m}")),
                None => CliError::usage(m),
            }
        })?;
        let xyz = ctx
            .to_xyz(space, &v)
            .map_err(|e| CliError::data(e.to_string()))?;
        results.push(
            targets
                .iter()
                .map(|&t| (t, ctx.from_xyz(t, xyz)))
                .collect::<Vec<_>>(),
        );
    }
    let format = a.format.unwrap_or_else(|| default_format(false));
    let text = match format {
        Format::Json => {
            let objects: Vec<String> = results
                .iter()
                .map(|r| {
                    let pairs: Vec<(String, String)> = r
                        .iter()
                        .map(|(s, v)| {
                            let rendered = match v {
                                Value::Numbers(n) => output::nums(n),
                                Value::Hex(h) => output::string(h),
                            };
                            (s.key(), rendered)
                        })
                        .collect();
                    output::object(&pairs)
                })
                .collect();
            output::array(&objects)
        }
        Format::Csv => {
            let mut header = Vec::new();
            for t in &targets {
                match t {
                    Space::Hex => header.push("hex".to_owned()),
                    _ => header.extend(t.components().iter().map(|c| format!("{}_{c}", t.key()))),
                }
            }
            let rows: Vec<Vec<String>> = results
                .iter()
                .map(|r| {
                    r.iter()
                        .flat_map(|(_, v)| match v {
                            Value::Numbers(n) => n.iter().map(|x| x.to_string()).collect(),
                            Value::Hex(h) => vec![h.clone()],
                        })
                        .collect()
                })
                .collect();
            output::csv(&header, &rows)?
        }
        Format::Table => {
            let mut out = String::new();
            for (i, r) in results.iter().enumerate() {
                if i > 0 {
                    out.push('\n');
                }
                out.push_str(&format!("{}\n", values[i].1));
                for (s, v) in r {
                    let shown = match v {
                        Value::Numbers(n) => n
                            .iter()
                            .map(|x| format!("{x:>12.6}"))
                            .collect::<Vec<_>>()
                            .join(" "),
                        Value::Hex(h) => h.clone(),
                    };
                    out.push_str(&format!("  {:<16}{shown}\n", s.key()));
                }
            }
            out
        }
    };
    output::emit(&text, None)
}

fn parse_lab(text: &str, which: &str) -> CliResult<[f64; 3]> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let nums: Vec<f64> = parts
        .iter()
        .filter_map(|p| p.parse::<f64>().ok().filter(|x| x.is_finite()))
        .collect();
    if parts.len() != 3 || nums.len() != 3 {
        return Err(CliError::usage(format!(
            "{which} '{text}' is not a CIELAB colour; expected three finite comma-separated numbers L,a,b"
        )));
    }
    Ok([nums[0], nums[1], nums[2]])
}

pub fn run_delta_e(a: DeltaEArgs) -> CliResult<()> {
    let lab1 = parse_lab(&a.lab1, "LAB1")?;
    let lab2 = parse_lab(&a.lab2, "LAB2")?;
    let name = match a.method.trim() {
        "2000" => "cie2000",
        "1994" => "cie1994",
        "1976" => "cie1976",
        other => other,
    };
    let method = DeltaE::from_name(name)
        .map_err(|e| CliError::usage(format!("--method: {e}; or 2000, 1994, 1976, cmc")))?;
    let label = match method {
        DeltaE::Cie1976 => "CIE 1976",
        DeltaE::Cie1994(_) => "CIE 1994",
        DeltaE::Cmc(_) => "CMC",
        DeltaE::Ciede2000(_) => "CIE 2000",
    };
    let de = method.delta_e(lab1, lab2);
    let text = match a.format.unwrap_or(Format::Table) {
        Format::Table => format!("{de}\n"),
        Format::Json => format!(
            "{}\n",
            output::object(&[
                ("delta_E".into(), output::num(de)),
                ("method".into(), output::string(label)),
            ])
        ),
        Format::Csv => output::csv(
            &["delta_E".into(), "method".into()],
            &[vec![de.to_string(), label.into()]],
        )?,
    };
    output::emit(&text, None)
}

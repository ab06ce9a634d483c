//! `prism color`: spectra → every colour value.

use prism::Error;
use prism::colorimetry::{Tristimulus, TristimulusMethod};
use prism::report::{Setup, compute};

use super::fields::{self, csv_header, csv_record_into, hint, json_object, table_entry};
use super::input::{self, Input};
use super::output;
use super::{CliError, CliResult, ColorArgs, Field, Format, Method, default_format};

fn spectrum_error(input: &Input, e: Error) -> CliError {
    let at = if input.source == input.name {
        format!("'{}'", input.source)
    } else {
        format!("{}: spectrum '{}'", input.source, input.name)
    };
    CliError::data(format!("{at}: {e}{}", hint(&e)))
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
    let needs = fields::needs(&fields);
    let mut colours = Vec::new();
    for arg in &a.inputs {
        for input in input::load(arg)? {
            colours.push(
                compute(&setup, &input.name, &input.spectrum, needs)
                    .map_err(|e| spectrum_error(&input, e))?,
            );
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

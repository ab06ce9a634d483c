//! The header row (its delimiter, name column and wavelengths) and what
//! its wavelengths give once: the weights and the reference white.

use prism::colorimetry::{KM, Tristimulus, XyzWeights};
use prism::report::{self, Setup};
use prism::spectra::SampledSpectrum;

use crate::cli::{CliError, CliResult};

/// The layout `--rows` expects, for messages.
pub(super) const LAYOUT: &str = "expected a header row of wavelengths in nm (optionally after a name \
     column: 'name,380,385,…'), then one spectrum per row";

/// The header: the delimiter, whether a name column leads, the wavelengths.
pub(super) struct Header {
    pub line: usize,
    pub delimiter: char,
    pub has_name: bool,
    pub wavelengths: Vec<f64>,
}

impl Header {
    pub fn cells(&self) -> usize {
        self.wavelengths.len() + usize::from(self.has_name)
    }
}

pub(super) fn utf8<'a>(source: &str, line: usize, bytes: &'a [u8]) -> CliResult<&'a str> {
    std::str::from_utf8(bytes).map_err(|e| {
        CliError::data(format!(
            "{source}:{line}:{}: byte 0x{:02x} is not UTF-8 text; expected a CSV text file",
            1 + e.valid_up_to(),
            bytes[e.valid_up_to()]
        ))
    })
}

pub(super) fn parse_header(source: &str, line: usize, text: &str) -> CliResult<Header> {
    let delimiter = [',', '\t', ';']
        .into_iter()
        .find(|&d| text.contains(d))
        .unwrap_or(',');
    let cells: Vec<&str> = text.split(delimiter).map(str::trim).collect();
    let has_name = cells[0].parse::<f64>().is_err();
    let first = usize::from(has_name);
    if cells.len() <= first {
        return Err(CliError::data(format!(
            "{source}:{line}: the header has no wavelengths; {LAYOUT}"
        )));
    }
    let mut wavelengths = Vec::with_capacity(cells.len() - first);
    for (i, cell) in cells.iter().enumerate().skip(first) {
        let col = i + 1;
        match cell.parse::<f64>() {
            Ok(w) if w.is_finite() && w > 0.0 => wavelengths.push(w),
            Ok(_) => {
                return Err(CliError::data(format!(
                    "{source}:{line}:{col}: header cell '{cell}' is not a positive finite \
                     wavelength; {LAYOUT}"
                )));
            }
            Err(_) => {
                return Err(CliError::data(format!(
                    "{source}:{line}:{col}: header cell '{cell}' is not a wavelength; {LAYOUT}"
                )));
            }
        }
    }
    Ok(Header {
        line,
        delimiter,
        has_name,
        wavelengths,
    })
}

/// What the header's wavelengths give once: the weights and the white.
pub(super) struct Prepared {
    pub weights: XyzWeights,
    /// The reference white, Y = 1.
    pub white: [f64; 3],
}

pub(super) fn prepare(setup: &Setup, template: &SampledSpectrum) -> prism::Result<Prepared> {
    match &setup.reflectance {
        Some(t) => Ok(Prepared {
            weights: t.weights_like(template)?,
            white: t
                .xyz(&report::perfect_reflector(template)?)?
                .to_unit_scale(),
        }),
        None => {
            let t = Tristimulus::new(setup.observer, None, setup.method)?;
            let weights = if setup.absolute {
                t.weights_with_k(template.wavelengths(), template.interpolation(), KM)?
            } else {
                t.weights_like(template)?
            };
            Ok(Prepared {
                weights,
                white: setup.colourspace.white_xyz(),
            })
        }
    }
}

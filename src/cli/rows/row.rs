//! One data row: its cells into values (the fast whole-row pass, else cell
//! by cell with messages that name line, column and wavelength), and its
//! name cell.

use std::borrow::Cow;
use std::ops::Range;

use super::header::{Header, utf8};
use super::number::{fast_f64, parse_plain_row};
use crate::cli::{CliError, CliResult};

/// Parse one data row into `values`; returns the name cell's range in `buf`
/// (empty without a name column).
pub(super) fn parse_row(
    source: &str,
    header: &Header,
    buf: &[u8],
    line: usize,
    range: Range<usize>,
    values: &mut [f64],
    by: &mut [f64],
) -> CliResult<Range<usize>> {
    let bytes = &buf[range.clone()];
    let delimiter = header.delimiter as u8;
    let ragged = || {
        let got = bytes.split(|&b| b == delimiter).count();
        CliError::data(format!(
            "{source}:{line}: the row has {got} cell(s) but the header (line {}) has {}; \
             expected {}one value per wavelength",
            header.line,
            header.cells(),
            if header.has_name { "a name, then " } else { "" }
        ))
    };
    let mut name = range.start..range.start;
    let mut cells = bytes.split(|&b| b == delimiter);
    if header.has_name {
        let cell = cells.next().unwrap_or(b"");
        let cell = cell.trim_ascii();
        let offset = cell.as_ptr() as usize - bytes.as_ptr() as usize;
        utf8(source, line, cell)?;
        name = range.start + offset..range.start + offset + cell.len();
    }
    let first = usize::from(header.has_name);
    let rest = if header.has_name {
        bytes
            .iter()
            .position(|&b| b == delimiter)
            .map(|p| &bytes[p + 1..])
    } else {
        Some(bytes)
    };
    if rest.is_some_and(|r| parse_plain_row(r, delimiter, values, by)) {
        return Ok(name);
    }
    let mut filled = 0;
    for (j, cell) in cells.enumerate() {
        let Some(slot) = values.get_mut(j) else {
            return Err(ragged());
        };
        let cell = cell.trim_ascii();
        if let Some(v) = fast_f64(cell) {
            *slot = v;
            filled = j + 1;
            continue;
        }
        let col = first + j + 1;
        let nm = header.wavelengths[j];
        let text = utf8(source, line, cell)?;
        match text.parse::<f64>() {
            Ok(v) if v.is_finite() => *slot = v,
            Ok(_) => {
                return Err(CliError::data(format!(
                    "{source}:{line}:{col}: '{text}' is not finite; expected a finite spectral \
                     value (at {nm} nm)"
                )));
            }
            Err(_) => {
                return Err(CliError::data(format!(
                    "{source}:{line}:{col}: '{text}' is not a number; expected a spectral value \
                     (at {nm} nm)"
                )));
            }
        }
        filled = j + 1;
    }
    if filled != values.len() {
        return Err(ragged());
    }
    Ok(name)
}

/// A name cell, its CSV quotes removed.
pub(super) fn unquote(cell: &str) -> Cow<'_, str> {
    match cell.strip_prefix('"').and_then(|c| c.strip_suffix('"')) {
        Some(inner) => Cow::Owned(inner.replace("\"\"", "\"")),
        None => Cow::Borrowed(cell),
    }
}

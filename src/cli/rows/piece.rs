//! The work on one chunk: cut into pieces at line ends, each piece's rows
//! parsed and integrated with the prepared weights, then turned into
//! colours and text, the pieces in parallel.

use std::borrow::Cow;
use std::ops::Range;

use prism::Error;
use prism::colorimetry::{Xyz, XyzWeights};
use prism::report::{self, Setup, White};
use rayon::prelude::*;

use super::header::Header;
use super::row::{parse_row, unquote};
use crate::cli::fields;
use crate::cli::{CliError, CliResult, Field, Format};

/// Pieces a chunk is split into for parsing and rendering in parallel.
pub(super) const PIECES: usize = 32;

/// Rows parsed before each call of the batch kernel within a piece.
pub(super) const BLOCK_ROWS: usize = 64;

/// One piece's data rows, parsed and integrated: per row its line (counted
/// from 1 at the piece's start) and its name's range in the chunk, and XYZ.
struct Piece {
    /// Lines in the piece, comments and blank lines included.
    lines: usize,
    rows: Vec<(usize, Range<usize>)>,
    xyz: Vec<Xyz>,
}

/// What every piece of every chunk shares.
pub(super) struct Job<'a> {
    pub source: &'a str,
    pub header: &'a Header,
    pub weights: &'a XyzWeights,
    pub setup: &'a Setup,
    pub white: &'a White,
    pub fields: &'a [Field],
    pub format: Format,
    pub swatch: bool,
    pub stem: &'a str,
}

impl Job<'_> {
    /// One chunk (whole lines after `lines_before` lines and `done` rows):
    /// its text per piece, its number of lines and of rows.
    pub fn chunk(
        &self,
        buf: &[u8],
        lines_before: usize,
        done: usize,
        scratch: &mut [Vec<f64>],
        spare: &mut Vec<String>,
    ) -> CliResult<(Vec<String>, usize, usize)> {
        // Pieces cut at line ends, each parsed and integrated by one task.
        let mut cuts = vec![0usize];
        for k in 1..PIECES {
            let at = (buf.len() * k / PIECES).max(*cuts.last().unwrap_or(&0));
            let cut = memchr::memchr(b'\n', &buf[at..]).map_or(buf.len(), |i| at + i + 1);
            cuts.push(cut);
        }
        cuts.push(buf.len());
        // Each piece's text goes into a buffer of an earlier chunk's (so
        // the pages are touched once per run, not once per chunk).
        let outs: Vec<String> = (1..cuts.len())
            .map(|_| spare.pop().unwrap_or_default())
            .collect();
        if self.header.has_name && self.format == Format::Csv {
            return self.chunk_fused(buf, &cuts, lines_before, scratch, outs);
        }
        let parsed: Vec<CliResult<Piece>> = cuts
            .par_windows(2)
            .zip(scratch.par_iter_mut())
            .map(|(w, values)| self.parse_piece(buf, w[0]..w[1], lines_before, values))
            .collect();
        // The first parse error of the chunk, in row order, wins (as before
        // any colour is derived).
        let pieces = parsed.into_iter().collect::<CliResult<Vec<Piece>>>()?;
        // Each piece's first line and row, for messages and default names.
        let mut starts = Vec::with_capacity(pieces.len());
        let (mut line, mut row) = (lines_before, done);
        for p in &pieces {
            starts.push((line, row));
            line += p.lines;
            row += p.xyz.len();
        }
        let first_chunk = done == 0;
        let rendered: Vec<CliResult<String>> = pieces
            .par_iter()
            .zip(starts.par_iter())
            .zip(outs.into_par_iter())
            .map(|((p, &(line, row)), out)| {
                self.render_piece(buf, p, &|| line, row, first_chunk && row == 0, out)
            })
            .collect();
        let rendered = rendered.into_iter().collect::<CliResult<Vec<String>>>()?;
        Ok((rendered, line - lines_before, row - done))
    }

    /// [`chunk`](Job::chunk) when no row needs anything of the pieces before
    /// it (named rows, CSV: no running index, no leading separator): each
    /// task parses, integrates and renders its piece in one go, with no
    /// barrier between.  A piece's line numbers, needed only for a message,
    /// are counted then.  Messages keep their order: the chunk's first bad
    /// row, else its first bad colour.
    fn chunk_fused(
        &self,
        buf: &[u8],
        cuts: &[usize],
        lines_before: usize,
        scratch: &mut [Vec<f64>],
        outs: Vec<String>,
    ) -> CliResult<(Vec<String>, usize, usize)> {
        type Rendered = CliResult<(String, usize, usize)>;
        let results: Vec<CliResult<Rendered>> = cuts
            .par_windows(2)
            .zip(scratch.par_iter_mut())
            .zip(outs.into_par_iter())
            .map(|((w, values), out)| {
                let piece = self.parse_piece(buf, w[0]..w[1], lines_before, values)?;
                let base = || lines_before + memchr::memchr_iter(b'\n', &buf[..w[0]]).count();
                Ok(self
                    .render_piece(buf, &piece, &base, 0, false, out)
                    .map(|text| (text, piece.lines, piece.xyz.len())))
            })
            .collect();
        let pieces = results.into_iter().collect::<CliResult<Vec<Rendered>>>()?;
        let pieces = pieces.into_iter().collect::<CliResult<Vec<_>>>()?;
        let (mut lines, mut rows) = (0, 0);
        let texts = pieces
            .into_iter()
            .map(|(text, l, r)| {
                lines += l;
                rows += r;
                text
            })
            .collect();
        Ok((texts, lines, rows))
    }

    /// Parse the whole lines of `buf[range]` and integrate them, `values`
    /// holding [`BLOCK_ROWS`] rows at a time.  On a bad row the piece stops:
    /// its line number, counted only then, goes into the message.
    fn parse_piece(
        &self,
        buf: &[u8],
        range: Range<usize>,
        lines_before: usize,
        values: &mut [f64],
    ) -> CliResult<Piece> {
        let bands = self.header.wavelengths.len();
        let mut piece = Piece {
            lines: 0,
            rows: Vec::with_capacity((range.end - range.start) / (bands * 4 + 1) + 1),
            xyz: Vec::new(),
        };
        let mut block = 0;
        let mut by = vec![0.0; bands];
        let mut start = range.start;
        while start < range.end {
            let stop =
                memchr::memchr(b'\n', &buf[start..range.end]).map_or(range.end, |i| start + i);
            piece.lines += 1;
            let mut end = stop;
            while end > start && buf[end - 1] == b'\r' {
                end -= 1;
            }
            let content = buf[start..end].trim_ascii();
            if !content.is_empty() && !content.starts_with(b"#") {
                let slot = &mut values[block * bands..(block + 1) * bands];
                let line = piece.lines;
                match parse_row(
                    self.source,
                    self.header,
                    buf,
                    line,
                    start..end,
                    slot,
                    &mut by,
                ) {
                    Ok(name) => piece.rows.push((piece.lines, name)),
                    Err(_) => {
                        let line = lines_before
                            + memchr::memchr_iter(b'\n', &buf[..range.start]).count()
                            + piece.lines;
                        return Err(parse_row(
                            self.source,
                            self.header,
                            buf,
                            line,
                            start..end,
                            slot,
                            &mut by,
                        )
                        .err()
                        .unwrap_or_else(|| {
                            CliError::data(format!("{}:{line}: bad row", self.source))
                        }));
                    }
                }
                block += 1;
                if block == BLOCK_ROWS {
                    self.integrate(&values[..block * bands], &mut piece.xyz)?;
                    block = 0;
                }
            }
            start = stop + 1;
        }
        self.integrate(&values[..block * bands], &mut piece.xyz)?;
        Ok(piece)
    }

    /// Append the XYZ of the rows in `values` to `xyz`.
    fn integrate(&self, values: &[f64], xyz: &mut Vec<Xyz>) -> CliResult<()> {
        let bands = self.header.wavelengths.len();
        let k = values.len() / bands;
        if k == 0 {
            return Ok(());
        }
        let at = xyz.len();
        xyz.resize(at + k, Xyz::default());
        self.weights
            .apply_batch_into(values, &mut xyz[at..])
            .map_err(|e| CliError::data(format!("{}: {e}", self.source)))
    }

    /// A piece's output: its first line is `line_base + 1`-based counting
    /// from there, its first row is the `row_base`-th of the input.
    fn render_piece(
        &self,
        buf: &[u8],
        piece: &Piece,
        line_base: &dyn Fn() -> usize,
        row_base: usize,
        first: bool,
        mut out: String,
    ) -> CliResult<String> {
        let (setup, source) = (self.setup, self.source);
        let cs = setup.colourspace;
        let needs = fields::needs(self.fields);
        out.clear();
        out.reserve(piece.xyz.len() * 160);
        for (i, ((local, name), xyz)) in piece.rows.iter().zip(&piece.xyz).enumerate() {
            let line = || line_base() + local;
            let raw = xyz.to_array();
            if raw.iter().any(|v| !v.is_finite()) {
                let e = Error::Overflow {
                    operation: "the tristimulus sum",
                };
                return Err(CliError::data(format!(
                    "{source}:{}: {e}; expected spectral values of moderate size",
                    line()
                )));
            }
            let (report, rel) = if setup.reflectance.is_some() {
                (raw, raw)
            } else {
                let y = raw[1];
                if y.is_nan() || y <= 0.0 {
                    let e = Error::ZeroNormalisation {
                        what: "the source's luminance Y",
                        value: y,
                    };
                    return Err(CliError::data(format!(
                        "{source}:{}: {e}; expected an emission spectrum with Y > 0 \
                         (or use --reflectance)",
                        line()
                    )));
                }
                let rel = [raw[0] / y * 100.0, 100.0, raw[2] / y * 100.0];
                (if setup.absolute { raw } else { rel }, rel)
            };
            let name = if self.header.has_name {
                unquote(std::str::from_utf8(&buf[name.clone()]).unwrap_or_default())
            } else {
                Cow::Owned(format!("{}[{}]", self.stem, row_base + i))
            };
            // CSV takes the name as it is; the other formats read it from
            // the colour.
            let owned = if self.format == Format::Csv {
                String::new()
            } else {
                name.clone().into_owned()
            };
            let c = report::derive(setup, owned, report, rel, self.white, needs);
            match self.format {
                Format::Json => {
                    out.push_str(if first && i == 0 { "  " } else { ",\n  " });
                    out.push_str(&fields::json_object(&c, self.fields, cs));
                }
                Format::Csv => fields::csv_record_into(&mut out, &name, &c, self.fields, cs),
                Format::Table => {
                    if !(first && i == 0) {
                        out.push('\n');
                    }
                    fields::table_entry(&mut out, &c, self.fields, cs, self.swatch);
                }
            }
        }
        Ok(out)
    }
}

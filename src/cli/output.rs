//! Writing results: to stdout, or to a file atomically (a temporary file in
//! the same directory, renamed over the target only once complete).

use std::io::Write;
use std::path::{Path, PathBuf};

use super::{CliError, CliResult};

/// Write `text` to `path` (atomically) or to stdout.
pub fn emit(text: &str, path: Option<&Path>) -> CliResult<()> {
    let mut sink = Sink::open(path)?;
    sink.write(text)?;
    sink.finish()
}

/// Where output goes, written piece by piece: stdout, or a temporary file in
/// the target's directory that [`finish`](Sink::finish) renames over the
/// target (dropping an unfinished sink removes the temporary file, so a
/// failing run leaves nothing behind and clobbers nothing).
pub struct Sink {
    kind: SinkKind,
    /// stdout was closed by the reader (`prism … | head`): not an error of
    /// ours, but nothing more need be computed.
    closed: bool,
}

enum SinkKind {
    Stdout(std::io::BufWriter<std::io::StdoutLock<'static>>),
    File {
        writer: std::io::BufWriter<tempfile::NamedTempFile>,
        path: PathBuf,
    },
}

fn file_error(path: &Path, e: &dyn std::fmt::Display) -> CliError {
    CliError::data(format!(
        "cannot write output file '{}': {e}; expected a writable file path",
        path.display()
    ))
}

impl Sink {
    /// Stdout (`None`) or a temporary file beside `path`.
    pub fn open(path: Option<&Path>) -> CliResult<Sink> {
        let kind = match path {
            None => SinkKind::Stdout(std::io::BufWriter::with_capacity(
                1 << 16,
                std::io::stdout().lock(),
            )),
            Some(path) => {
                if path.is_dir() {
                    return Err(file_error(path, &"it is a directory"));
                }
                let dir = match path.parent() {
                    Some(d) if !d.as_os_str().is_empty() => d,
                    _ => Path::new("."),
                };
                let tmp = tempfile::NamedTempFile::new_in(dir).map_err(|e| file_error(path, &e))?;
                SinkKind::File {
                    writer: std::io::BufWriter::with_capacity(1 << 16, tmp),
                    path: path.to_owned(),
                }
            }
        };
        Ok(Sink {
            kind,
            closed: false,
        })
    }

    /// Whether stdout has been closed by its reader.
    pub fn closed(&self) -> bool {
        self.closed
    }

    /// Append `text`.
    pub fn write(&mut self, text: &str) -> CliResult<()> {
        if self.closed {
            return Ok(());
        }
        match &mut self.kind {
            SinkKind::Stdout(w) => match w.write_all(text.as_bytes()) {
                Ok(()) => Ok(()),
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => {
                    self.closed = true;
                    Ok(())
                }
                Err(e) => Err(CliError::data(format!("cannot write to stdout: {e}"))),
            },
            SinkKind::File { writer, path } => writer
                .write_all(text.as_bytes())
                .map_err(|e| file_error(path, &e)),
        }
    }

    /// To a file: flush and sync what is written so far, so that the disk
    /// writes overlap the work still to come and the final sync in
    /// [`finish`](Sink::finish) has little left to wait for.  Stdout: nothing.
    pub fn sync_data(&mut self) -> CliResult<()> {
        match &mut self.kind {
            SinkKind::Stdout(_) => Ok(()),
            SinkKind::File { writer, path } => writer
                .flush()
                .and_then(|()| writer.get_ref().as_file().sync_data())
                .map_err(|e| file_error(path, &e)),
        }
    }

    /// Flush stdout, or sync the temporary file and rename it over the target.
    pub fn finish(self) -> CliResult<()> {
        match self.kind {
            SinkKind::Stdout(mut w) => match w.flush() {
                Ok(()) => Ok(()),
                Err(_) if self.closed => Ok(()),
                Err(e) if e.kind() == std::io::ErrorKind::BrokenPipe => Ok(()),
                Err(e) => Err(CliError::data(format!("cannot write to stdout: {e}"))),
            },
            SinkKind::File { writer, path } => {
                let tmp = writer
                    .into_inner()
                    .map_err(|e| file_error(&path, &e.error().to_string()))?;
                // The data and size on disk before the rename (fdatasync:
                // the timestamps fsync would add are not worth the wait).
                tmp.as_file()
                    .sync_data()
                    .map_err(|e| file_error(&path, &e))?;
                tmp.persist(&path)
                    .map_err(|e| file_error(&path, &e.error))?;
                Ok(())
            }
        }
    }
}

/// Append `v` exactly as `{v}` (Rust's `Display`: the shortest round-trip
/// digits, plain decimal notation, never an exponent) would, but from
/// Żmij's faster shortest digits (the `zmij` crate: 1.5–1.9× ryu's speed
/// here, the same text), re-laid out.
pub fn push_f64(out: &mut String, v: f64) {
    // Where two shortest candidates tie (the exact value a midpoint: it then
    // has at most 18 significant digits, so it is m·2^e with e ≥ -26), the
    // fast formatters may pick another than core's: leave those (integers
    // among them), and inf/NaN, to core.
    let scaled = v * (1u64 << 26) as f64;
    // `scaled.fract() == 0.0` without a call to libm's trunc (the x86-64
    // baseline has no rounding instruction): from 2^52 up every f64 is an
    // integer, below it the round trip through i64 is exact iff it is one.
    let integral = scaled.abs() >= 4_503_599_627_370_496.0 || (scaled as i64) as f64 == scaled;
    if !scaled.is_finite() || integral {
        use std::fmt::Write;
        let _ = write!(out, "{v}");
        return;
    }
    let mut buffer = zmij::Buffer::new();
    let text = buffer.format_finite(v);
    // Without an exponent (1e-5 <= |v| < 1e16: Żmij's fixed range, its
    // decimal exponent in -5..=15) the text, non-integral here, is already
    // `Display`'s: the same shortest digits, plainly laid.
    if (1e-5..1e16).contains(&v.abs()) || !text.bytes().any(|b| b == b'e') {
        out.push_str(text);
        return;
    }
    let s = text.as_bytes();
    let (negative, s) = match s.split_first() {
        Some((b'-', rest)) => (true, rest),
        _ => (false, s),
    };
    let (mantissa, exp) = match s.iter().position(|&c| c == b'e') {
        Some(i) => {
            let (neg, e) = match &s[i + 1..] {
                [b'-', rest @ ..] => (true, rest),
                rest => (false, rest),
            };
            let e = e
                .iter()
                .fold(0i32, |acc, &c| acc * 10 + i32::from(c - b'0'));
            (&s[..i], if neg { -e } else { e })
        }
        None => (s, 0),
    };
    let mut digits = [0u8; 32];
    let mut nd = 0usize;
    let mut point: Option<usize> = None;
    for &c in mantissa {
        if c == b'.' {
            point = Some(nd);
        } else {
            digits[nd] = c;
            nd += 1;
        }
    }
    let mut point = point.unwrap_or(nd) as i32 + exp;
    let mut start = 0;
    while start < nd && digits[start] == b'0' {
        start += 1;
        point -= 1;
    }
    while nd > start && digits[nd - 1] == b'0' {
        nd -= 1;
    }
    // ASCII digits only.
    let d = std::str::from_utf8(&digits[start..nd]).unwrap_or_default();
    if negative {
        out.push('-');
    }
    if d.is_empty() {
        out.push('0');
        return;
    }
    const ZEROS: &str = "0000000000000000000000000000000000000000";
    let zeros = |out: &mut String, mut k: usize| {
        while k > 0 {
            let m = k.min(ZEROS.len());
            out.push_str(&ZEROS[..m]);
            k -= m;
        }
    };
    if point <= 0 {
        out.push_str("0.");
        zeros(out, (-point) as usize);
        out.push_str(d);
    } else if point as usize >= d.len() {
        out.push_str(d);
        zeros(out, point as usize - d.len());
    } else {
        let (a, b) = d.split_at(point as usize);
        out.push_str(a);
        out.push('.');
        out.push_str(b);
    }
}

/// A JSON number (shortest round-trip form), `null` for NaN/∞.
pub fn num(v: f64) -> String {
    serde_json::to_string(&v).unwrap_or_else(|_| "null".into())
}

/// A JSON array of numbers.
pub fn nums(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|&x| num(x)).collect();
    format!("[{}]", items.join(", "))
}

/// A JSON string.
pub fn string(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into())
}

/// One JSON object from ordered (key, rendered value) pairs.
pub fn object(pairs: &[(String, String)]) -> String {
    let items: Vec<String> = pairs
        .iter()
        .map(|(k, v)| format!("{}: {v}", string(k)))
        .collect();
    format!("{{{}}}", items.join(", "))
}

/// A JSON array of rendered objects, one per line.
pub fn array(objects: &[String]) -> String {
    if objects.is_empty() {
        return "[]\n".into();
    }
    format!("[\n  {}\n]\n", objects.join(",\n  "))
}

/// CSV text from a header and rows (quoted where needed).
pub fn csv(header: &[String], rows: &[Vec<String>]) -> CliResult<String> {
    let mut w = csv::Writer::from_writer(Vec::new());
    let err = |e: csv::Error| CliError::data(format!("cannot format CSV: {e}"));
    w.write_record(header).map_err(err)?;
    for r in rows {
        w.write_record(r).map_err(err)?;
    }
    let bytes = w
        .into_inner()
        .map_err(|e| CliError::data(format!("cannot format CSV: {e}")))?;
    String::from_utf8(bytes).map_err(|e| CliError::data(format!("cannot format CSV: {e}")))
}

/// Append one CSV cell to `out`, quoted where needed (as the csv crate's
/// default writer: a comma, quote or line break inside).
pub fn csv_cell_into(out: &mut String, cell: &str) {
    if cell.contains([',', '"', '\n', '\r']) {
        out.push('"');
        out.push_str(&cell.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(cell);
    }
}

/// One CSV record with its line ending.
pub fn csv_line(cells: &[String]) -> String {
    let mut out = String::new();
    for (i, c) in cells.iter().enumerate() {
        if i > 0 {
            out.push(',');
        }
        csv_cell_into(&mut out, c);
    }
    out.push('\n');
    out
}

/// A 24-bit ANSI background swatch of `hex`-clipped RGB.
pub fn swatch(encoded: [f64; 3]) -> String {
    let [r, g, b] = prism::models::rgb::clip(encoded).map(|c| (c * 255.0).round() as u8);
    format!("\x1b[48;2;{r};{g};{b}m      \x1b[0m")
}

/// Write a file through a temporary beside `path` (same extension, so
/// encoders that go by it pick the right format), then rename it over
/// `path`: on any failure no partial output is left and an existing file
/// is untouched.
pub fn write_atomic(path: &Path, write: impl FnOnce(&Path) -> CliResult<()>) -> CliResult<()> {
    let shown = path.display();
    let fail = |e: &dyn std::fmt::Display| {
        CliError::data(format!(
            "cannot write output file '{shown}': {e}; expected a writable file path"
        ))
    };
    if path.is_dir() {
        return Err(fail(&"it is a directory"));
    }
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let suffix = format!(
        ".{}",
        path.extension().and_then(|e| e.to_str()).unwrap_or("out")
    );
    let tmp = tempfile::Builder::new()
        .prefix(".prism-")
        .suffix(&suffix)
        .tempfile_in(dir)
        .map_err(|e| fail(&e))?;
    write(tmp.path())?;
    tmp.persist(path).map_err(|e| fail(&e.error))?;
    Ok(())
}

/// The image format an output path asks for: "png" or "exr" (lower case),
/// else a usage error.
pub fn image_extension(path: &Path) -> CliResult<String> {
    match path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
    {
        Some(e) if e == "png" || e == "exr" => Ok(e),
        _ => Err(CliError::usage(format!(
            "output '{}': expected a .png or .exr file name",
            path.display()
        ))),
    }
}

#[cfg(test)]
mod tests {
    use super::push_f64;

    fn check(v: f64) {
        let mut s = String::new();
        push_f64(&mut s, v);
        assert_eq!(s, format!("{v}"), "{:e} ({:#x})", v, v.to_bits());
    }

    #[test]
    fn push_f64_equals_display() {
        for v in [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.1,
            100.0,
            1e15,
            1e16,
            1e17,
            1.5e300,
            1e-5,
            1e-7,
            1.234e-300,
            5e-324,
            f64::MAX,
            f64::MIN_POSITIVE,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.375522,
            123456.789,
        ] {
            check(v);
        }
        let mut state: u64 = 7;
        for i in 0..600_000u64 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1_442_695_040_888_963_407);
            let v = if i % 3 == 0 {
                f64::from_bits(state)
            } else if i % 3 == 1 {
                // Few fractional bits: where ties live.
                ((state >> 11) as f64) / f64::from(1u32 << (i % 31))
                    * 2f64.powi((i % 7) as i32 - 20)
            } else {
                (state >> 11) as f64 / (1u64 << 53) as f64 * 10f64.powi((i % 40) as i32 - 20)
            };
            check(v);
        }
    }
}

//! `prism color --rows FILE`: the transposed layout for large batches, streamed.
//!
//! A header row of wavelengths (its first cell may name a name column:
//! `name,380,385,…`), then one spectrum per row; `#` comments and blank lines
//! skipped; `,`, `;` or tab delimited (the header's delimiter holds for the
//! whole file).  The file is read in chunks of whole lines (256 KB growing
//! to [`CHUNK_BYTES`], shrinking again towards a file's end) by a reader
//! thread; each chunk is cut at line ends into [`PIECES`] pieces, and one
//! rayon task per piece parses its lines (memchr for line ends; cells of a
//! learnt `DDD.DDDD` layout four at a time with AVX2, others by an
//! eight-bytes-at-a-time decimal parser) and integrates them with one
//! [`XyzWeights`] prepared from the header; a second parallel pass turns
//! each piece into colours and text; the chunk is written (and synced) in
//! order while the next one is computed — memory stays constant whatever the
//! number of rows.

use std::borrow::Cow;
use std::io::{BufRead, BufReader, IsTerminal};
use std::ops::Range;
use std::path::Path;

use indicatif::{ProgressBar, ProgressStyle};
use prism::Error;
use prism::colorimetry::{KM, Tristimulus, Xyz, XyzWeights};
use prism::spectra::SampledSpectrum;
use rayon::prelude::*;

use prism::report::{self, Setup, White};

use super::fields;
use super::output::{self, Sink};
use super::{CliError, CliResult, Field, Format};

/// Inputs above either size get a progress bar (when stderr is a terminal).
const LARGE_ROWS: u64 = 10_000;
const LARGE_BYTES: u64 = 10 << 20;

const LAYOUT: &str = "expected a header row of wavelengths in nm (optionally after a name \
     column: 'name,380,385,…'), then one spectrum per row";

/// The header: the delimiter, whether a name column leads, the wavelengths.
struct Header {
    line: usize,
    delimiter: char,
    has_name: bool,
    wavelengths: Vec<f64>,
}

impl Header {
    fn cells(&self) -> usize {
        self.wavelengths.len() + usize::from(self.has_name)
    }
}

/// Raw input read ahead by the reader thread: whole lines (the last one may
/// lack its line ending only at the end of the input).
struct Chunk {
    /// The chunk is `buf[..len]`.
    buf: Vec<u8>,
    len: usize,
    /// Bytes of the input read so far.
    bytes: u64,
}

/// Bytes of input handed over at a time (more when a line is longer).
const CHUNK_BYTES: usize = 4 << 20;
/// The first chunk's size; each next one is four times larger, up to
/// [`CHUNK_BYTES`] (and, for a file, a quarter of what is left): work
/// starts after a short read, a small input never touches (page-faults)
/// megabytes of buffer, and little work is left after the last read.
const FIRST_CHUNK_BYTES: usize = 256 << 10;
/// Room read past a chunk's end to finish its last line, at least.
const SLACK: usize = 64 << 10;
/// Pieces a chunk is split into for parsing and rendering in parallel.
const PIECES: usize = 32;

/// Lines of the input, comments and blank lines skipped, appended to a
/// caller's buffer.
struct Lines {
    source: String,
    reader: Box<dyn BufRead + Send>,
    line: usize,
    bytes: u64,
}

impl Lines {
    /// The next data line: its number and its range in `buf` (without the
    /// line ending), or None at the end of the input.
    fn next(&mut self, buf: &mut Vec<u8>) -> CliResult<Option<(usize, Range<usize>)>> {
        loop {
            let start = buf.len();
            let n = self.reader.read_until(b'\n', buf).map_err(|e| {
                CliError::data(format!(
                    "{}:{}: cannot read: {e}",
                    self.source,
                    self.line + 1
                ))
            })?;
            if n == 0 {
                return Ok(None);
            }
            self.line += 1;
            self.bytes += n as u64;
            let mut end = buf.len();
            while end > start && matches!(buf[end - 1], b'\n' | b'\r') {
                end -= 1;
            }
            let mut begin = start;
            if self.line == 1 && buf[begin..end].starts_with("\u{feff}".as_bytes()) {
                begin += 3;
            }
            let content = buf[begin..end].trim_ascii();
            if content.is_empty() || content.starts_with(b"#") {
                buf.truncate(start);
                continue;
            }
            return Ok(Some((self.line, begin..end)));
        }
    }
}

fn open(arg: &str) -> CliResult<(Lines, Option<u64>)> {
    let expected = format!("expected a --rows file or '-' for stdin; {LAYOUT}");
    let (source, reader, size): (String, Box<dyn BufRead + Send>, Option<u64>) = if arg == "-" {
        (
            "<stdin>".into(),
            Box::new(BufReader::with_capacity(1 << 20, std::io::stdin())),
            None,
        )
    } else {
        let path = Path::new(arg);
        if !path.exists() {
            return Err(CliError::data(format!("{arg}: no such file; {expected}")));
        }
        if path.is_dir() {
            return Err(CliError::data(format!("{arg}: is a directory; {expected}")));
        }
        let file = std::fs::File::open(path)
            .map_err(|e| CliError::data(format!("{arg}: cannot read: {e}")))?;
        let size = file.metadata().ok().map(|m| m.len());
        (
            arg.to_owned(),
            Box::new(BufReader::with_capacity(64 << 10, file)),
            size,
        )
    };
    Ok((
        Lines {
            source,
            reader,
            line: 0,
            bytes: 0,
        },
        size,
    ))
}

fn utf8<'a>(source: &str, line: usize, bytes: &'a [u8]) -> CliResult<&'a str> {
    std::str::from_utf8(bytes).map_err(|e| {
        CliError::data(format!(
            "{source}:{line}:{}: byte 0x{:02x} is not UTF-8 text; expected a CSV text file",
            1 + e.valid_up_to(),
            bytes[e.valid_up_to()]
        ))
    })
}

fn parse_header(source: &str, line: usize, text: &str) -> CliResult<Header> {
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
struct Prepared {
    weights: XyzWeights,
    /// The reference white, Y = 1.
    white: [f64; 3],
}

fn prepare(setup: &Setup, template: &SampledSpectrum) -> prism::Result<Prepared> {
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

/// Powers of ten exactly representable in an f64.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// 10^k for the up to eight digits [`digits_value`] reads at once.
const POW10_U64: [u64; 9] = [
    1,
    10,
    100,
    1_000,
    10_000,
    100_000,
    1_000_000,
    10_000_000,
    100_000_000,
];

/// How many of the eight bytes of `word` (little-endian: the first byte is
/// the lowest) are ASCII digits before the first that is not.  Per byte,
/// `b − '0'` has its top bit set when `b < '0'`, and `b − '0' + 0x76` when
/// `b > '9'`; below the first non-digit no byte borrows or carries, so the
/// lowest flagged byte is exact (bytes above it may be garbage: ignored).
#[inline]
fn leading_digits(word: u64) -> usize {
    let d = word.wrapping_sub(0x3030_3030_3030_3030);
    let flags = (d | d.wrapping_add(0x7676_7676_7676_7676)) & 0x8080_8080_8080_8080;
    (flags.trailing_zeros() / 8) as usize
}

/// The value of the first `k` (1..=8) bytes of `word`, ASCII digits: moved
/// to the top so that they read as an eight-digit number with leading
/// zeros, then combined in pairs, quads and halves by three multiplications
/// (the SWAR method of simdjson and fast_float).
#[inline]
fn digits_value(word: u64, k: usize) -> u64 {
    combine_digits(word.wrapping_sub(0x3030_3030_3030_3030), k)
}

/// [`digits_value`] of digit values (0..=9 per byte) rather than ASCII.
#[inline]
fn combine_digits(d: u64, k: usize) -> u64 {
    let v = d << (8 * (8 - k));
    let v = v.wrapping_mul(10).wrapping_add(v >> 8);
    let lo = (v & 0x0000_00ff_0000_00ff).wrapping_mul(100 + (1_000_000 << 32));
    let hi = ((v >> 16) & 0x0000_00ff_0000_00ff).wrapping_mul(1 + (10_000 << 32));
    lo.wrapping_add(hi) >> 32
}

/// The layout of a cell `DDD.DDDD` (no sign or blanks) of at most eight
/// bytes, learnt from one cell and tried first on the next: columns of a
/// file tend to share it, and checking a known layout takes a few word
/// operations and one predictable branch, where finding it takes a chain
/// of dependent steps per cell.
#[derive(Clone, Copy)]
struct Shape {
    /// Bytes of the cell (digits and dot).
    width: usize,
    /// Integer digits (the dot's index).
    int: usize,
    /// 0xff over the cell's digit bytes.
    digits: u64,
    /// 0xff over the integer digits' bytes.
    low: u64,
    /// 10^fraction digits.
    scale: f64,
}

impl Shape {
    fn new(int: usize, frac: usize) -> Option<Shape> {
        let width = int + 1 + frac;
        if !(2..=8).contains(&width) {
            return None;
        }
        let bytes = |k: usize| if k == 0 { 0 } else { u64::MAX >> (64 - 8 * k) };
        Some(Shape {
            width,
            int,
            digits: bytes(width) & !(0xff << (8 * int)),
            low: bytes(int),
            scale: POW10[frac],
        })
    }

    /// The digits of `word`'s first bytes as an integer (divided by
    /// `scale` it is the value) if they have this layout (the byte after
    /// them is the caller's to check).
    #[inline]
    fn digits(&self, word: u64) -> Option<f64> {
        let y = word ^ 0x3030_3030_3030_3030;
        // Per byte, exactly: a digit's `y` is 0..=9, i.e. a clear high
        // nibble and a low nibble that 6 does not carry out of.
        let bad = (y & 0xf0f0_f0f0_f0f0_f0f0)
            | ((y & 0x0f0f_0f0f_0f0f_0f0f).wrapping_add(0x0606_0606_0606_0606)
                & 0x1010_1010_1010_1010);
        if bad & self.digits != 0 || (word >> (8 * self.int)) as u8 != b'.' {
            return None;
        }
        // The digits without the dot, in the low `width - 1` bytes.
        let packed = (y & self.low) | ((y >> 8) & !self.low);
        let mantissa = combine_digits(packed, self.width - 1);
        Some((mantissa as i64) as f64)
    }
}

/// Plain decimals (`-0.375522`, `12`, `3.`) with at most 15 digits: the
/// digits as an exact integer over an exact power of ten, one correctly
/// rounded division — the same f64 `str::parse` gives (Clinger's fast path).
/// Anything else (exponents, long mantissas, inf, nan, junk): None.
#[inline]
fn fast_f64(s: &[u8]) -> Option<f64> {
    let (negative, s) = match s.first() {
        Some(b'-') => (true, &s[1..]),
        Some(b'+') => (false, &s[1..]),
        _ => (false, s),
    };
    let mut mantissa: u64 = 0;
    let mut digits = 0usize;
    let mut decimals = 0usize;
    let mut dot = false;
    for &b in s {
        match b {
            b'0'..=b'9' => {
                mantissa = mantissa * 10 + u64::from(b - b'0');
                digits += 1;
                decimals += usize::from(dot);
            }
            b'.' if !dot => dot = true,
            _ => return None,
        }
    }
    if digits == 0 || digits > 15 {
        return None;
    }
    let v = mantissa as f64 / POW10[decimals];
    Some(if negative { -v } else { v })
}

/// `values[i] /= by[i]`, compiled for AVX-512, AVX2 and the baseline and
/// chosen at run time (multiversion): each quotient correctly rounded, as
/// one at a time, several to an instruction.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl", "x86_64+avx2+avx"))]
fn divide(values: &mut [f64], by: &[f64]) {
    for (v, d) in values.iter_mut().zip(by) {
        *v /= *d;
    }
}

/// The whole row of numbers in one pass, every cell a plain decimal (see
/// [`fast_f64`]) with exactly `values.len()` cells; false sends the row to
/// the general parser (which also reports what is wrong).  Each cell's
/// digits go to `values` and its power of ten to `by` (scratch of the same
/// length); one [`divide`] at the end gives the values: the divisions, the
/// slowest step one by one, then run several to an instruction.
#[inline]
fn parse_plain_row(bytes: &[u8], delimiter: u8, values: &mut [f64], by: &mut [f64]) -> bool {
    if by.len() != values.len() {
        return false;
    }
    let n = bytes.len();
    let mut pos = 0;
    let blank = |b: u8| b == b' ' || (b == b'\t' && delimiter != b'\t');
    let last = values.len().wrapping_sub(1);
    let mut shape: Option<Shape> = None;
    let mut j = 0;
    while j < values.len() {
        // The previous cell's layout, then a delimiter: those cells are done.
        if let Some(s) = shape
            && j < last
        {
            let (k, next) = shape_run(
                bytes,
                pos,
                s,
                delimiter,
                (&mut values[j..last], &mut by[j..last]),
            );
            j += k;
            pos = next;
        }
        let (slot, div) = (&mut values[j], &mut by[j]);
        let cell_start = pos;
        while pos < n && blank(bytes[pos]) {
            pos += 1;
        }
        let negative = pos < n && bytes[pos] == b'-';
        if pos < n && (bytes[pos] == b'-' || bytes[pos] == b'+') {
            pos += 1;
        }
        let mut mantissa: u64 = 0;
        let int_start = pos;
        while pos < n && bytes[pos].is_ascii_digit() {
            mantissa = mantissa
                .wrapping_mul(10)
                .wrapping_add(u64::from(bytes[pos] - b'0'));
            pos += 1;
        }
        let mut digits = pos - int_start;
        let mut decimals = 0;
        let dotted = pos < n && bytes[pos] == b'.';
        if dotted {
            pos += 1;
            let frac_start = pos;
            // Eight bytes at a time while eight remain (`0.375522,` takes
            // one step), then byte by byte; overflow wraps, and more than 15
            // digits go to the general parser below anyway.
            while pos + 8 <= n {
                let word = u64::from_le_bytes(bytes[pos..pos + 8].try_into().unwrap_or([0; 8]));
                let k = leading_digits(word);
                if k == 0 {
                    break;
                }
                mantissa = mantissa
                    .wrapping_mul(POW10_U64[k])
                    .wrapping_add(digits_value(word, k));
                pos += k;
                if k < 8 {
                    break;
                }
            }
            while pos < n && bytes[pos].is_ascii_digit() {
                mantissa = mantissa
                    .wrapping_mul(10)
                    .wrapping_add(u64::from(bytes[pos] - b'0'));
                pos += 1;
            }
            decimals = pos - frac_start;
            digits += decimals;
        }
        // 15 digits: the mantissa is exact (< 2^53), 10^decimals too.
        if digits == 0 || digits > 15 {
            return false;
        }
        // Below 2^53 the signed conversion is exact (and cheaper than the
        // unsigned one without AVX-512); −m / 10^d is −(m / 10^d) exactly.
        let m = (mantissa as i64) as f64;
        *slot = if negative { -m } else { m };
        *div = POW10[decimals];
        // A bare `DDD.DDDD` cell: its layout is tried on the next one.
        shape = if dotted && int_start == cell_start {
            Shape::new(digits - decimals, decimals)
        } else {
            None
        };
        while pos < n && blank(bytes[pos]) {
            pos += 1;
        }
        if j == last {
            if pos != n {
                return false;
            }
            divide(values, by);
            return true;
        }
        if pos >= n || bytes[pos] != delimiter {
            return false;
        }
        pos += 1;
        j += 1;
    }
    false
}

/// The cells from `pos` on that have layout `s` and a delimiter after
/// them, into `values` and `by` (at most as many as they hold): how many,
/// and where the next cell starts.  Four cells at a time with AVX2 where
/// the CPU has it ([`shape_run_avx2`]), then (or else) one at a time
/// ([`shape_run_scalar`], the reference the other is tested against).
fn shape_run(
    bytes: &[u8],
    pos: usize,
    s: Shape,
    delimiter: u8,
    (values, by): (&mut [f64], &mut [f64]),
) -> (usize, usize) {
    #[cfg(target_arch = "x86_64")]
    if prism::simd::level() >= prism::simd::Level::Avx2 {
        // SAFETY: the level says the CPU has AVX2.
        let (k, next) =
            unsafe { shape_run_avx2(bytes, pos, s, delimiter, (&mut *values, &mut *by)) };
        let (more, next) =
            shape_run_scalar(bytes, next, s, delimiter, (&mut values[k..], &mut by[k..]));
        return (k + more, next);
    }
    shape_run_scalar(bytes, pos, s, delimiter, (values, by))
}

/// [`shape_run`] four cells at a time, while all four have the layout:
/// the 8-byte words of four cells in the lanes, checked (digits ≤ 9 where
/// the layout has digits, the dot where it has the dot) and combined as in
/// simdjson (pairs by `maddubs`, quads by `madd`, halves by `mul_epu32`;
/// the dot squeezed out first, as [`Shape::digits`] does), exact integers
/// below 10⁸ converted to f64.  Stops before the first four that don't all
/// fit, for the scalar loop to take on.
///
/// # Safety
/// The CPU must have AVX2.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
unsafe fn shape_run_avx2(
    bytes: &[u8],
    mut pos: usize,
    s: Shape,
    delimiter: u8,
    (values, by): (&mut [f64], &mut [f64]),
) -> (usize, usize) {
    use std::arch::x86_64::*;
    let n = bytes.len();
    let count = values.len().min(by.len());
    let step = s.width + 1;
    let lanes = |x: u64| _mm256_set1_epi64x(x as i64);
    let ascii = lanes(0x3030_3030_3030_3030);
    let digits = lanes(s.digits);
    let dot_mask = lanes(0xff << (8 * s.int));
    let dot = lanes(u64::from(b'.') << (8 * s.int));
    let (low, high) = (lanes(s.low), lanes(!s.low));
    let nine = _mm256_set1_epi8(9);
    let tens = _mm256_set1_epi16(0x010a); // bytes 10, 1: b₀·10 + b₁
    let hundreds = _mm256_set1_epi32(0x0001_0064); // words 100, 1
    let ten_thousand = lanes(10_000);
    let shift = _mm_cvtsi32_si128((8 * (8 - (s.width - 1))) as i32);
    let even = _mm256_setr_epi32(0, 2, 4, 6, 0, 2, 4, 6);
    let scale = _mm256_set1_pd(s.scale);
    let word = |p: usize| u64::from_le_bytes(bytes[p..p + 8].try_into().unwrap_or([0; 8])) as i64;
    let mut k = 0;
    // The fourth cell's word and delimiter must lie inside `bytes`.
    while k + 4 <= count && pos + 3 * step + 8 < n {
        let at = [pos, pos + step, pos + 2 * step, pos + 3 * step];
        if at.iter().any(|&p| bytes[p + s.width] != delimiter) {
            break;
        }
        let w = _mm256_setr_epi64x(word(at[0]), word(at[1]), word(at[2]), word(at[3]));
        let y = _mm256_xor_si256(w, ascii);
        let bad_digit = _mm256_and_si256(_mm256_subs_epu8(y, nine), digits);
        let bad_dot = _mm256_and_si256(_mm256_xor_si256(w, dot), dot_mask);
        if _mm256_testz_si256(_mm256_or_si256(bad_digit, bad_dot), _mm256_set1_epi8(-1)) == 0 {
            break;
        }
        let packed = _mm256_or_si256(
            _mm256_and_si256(y, low),
            _mm256_and_si256(_mm256_srli_epi64::<8>(y), high),
        );
        let v = _mm256_sll_epi64(packed, shift);
        let pairs = _mm256_maddubs_epi16(v, tens);
        let quads = _mm256_madd_epi16(pairs, hundreds);
        let eights = _mm256_add_epi64(
            _mm256_mul_epu32(quads, ten_thousand),
            _mm256_srli_epi64::<32>(quads),
        );
        let ints = _mm256_castsi256_si128(_mm256_permutevar8x32_epi32(eights, even));
        // SAFETY: k + 4 ≤ count ≤ both lengths.
        unsafe {
            _mm256_storeu_pd(values.as_mut_ptr().add(k), _mm256_cvtepi32_pd(ints));
            _mm256_storeu_pd(by.as_mut_ptr().add(k), scale);
        }
        pos += 4 * step;
        k += 4;
    }
    (k, pos)
}

/// [`shape_run`] one cell at a time: the reference.  A loop of its own, so
/// that its few values stay in registers (inside the general parser's loop
/// they didn't).
#[inline(never)]
fn shape_run_scalar(
    bytes: &[u8],
    mut pos: usize,
    s: Shape,
    delimiter: u8,
    (values, by): (&mut [f64], &mut [f64]),
) -> (usize, usize) {
    let n = bytes.len();
    let mut k = 0;
    for (slot, div) in values.iter_mut().zip(by.iter_mut()) {
        if pos + 8 >= n || bytes[pos + s.width] != delimiter {
            break;
        }
        let word = u64::from_le_bytes(bytes[pos..pos + 8].try_into().unwrap_or([0; 8]));
        let Some(m) = s.digits(word) else {
            break;
        };
        *slot = m;
        *div = s.scale;
        pos += s.width + 1;
        k += 1;
    }
    (k, pos)
}

/// Parse one data row into `values`; returns the name cell's range in `buf`
/// (empty without a name column).
fn parse_row(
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
fn unquote(cell: &str) -> Cow<'_, str> {
    match cell.strip_prefix('"').and_then(|c| c.strip_suffix('"')) {
        Some(inner) => Cow::Owned(inner.replace("\"\"", "\"")),
        None => Cow::Borrowed(cell),
    }
}

/// A progress bar on stderr, only when stderr is a terminal and the input is
/// large; cleared when dropped (before any error is printed).
struct Progress {
    enabled: bool,
    size: Option<u64>,
    bar: Option<ProgressBar>,
}

impl Progress {
    fn new(size: Option<u64>) -> Self {
        Progress {
            enabled: std::io::stderr().is_terminal(),
            size,
            bar: None,
        }
    }

    fn update(&mut self, rows: u64, bytes: u64) {
        if !self.enabled {
            return;
        }
        if self.bar.is_none() && (rows > LARGE_ROWS || self.size.is_some_and(|s| s > LARGE_BYTES)) {
            let bar = match self.size {
                Some(size) => ProgressBar::new(size).with_style(
                    ProgressStyle::with_template(
                        "{elapsed_precise} [{bar:40}] {bytes}/{total_bytes} ({bytes_per_sec}, \
                         eta {eta}) {msg}",
                    )
                    .unwrap_or_else(|_| ProgressStyle::default_bar())
                    .progress_chars("=> "),
                ),
                None => ProgressBar::new_spinner().with_style(
                    ProgressStyle::with_template("{spinner} {elapsed_precise} {msg}")
                        .unwrap_or_else(|_| ProgressStyle::default_spinner()),
                ),
            };
            self.bar = Some(bar);
        }
        if let Some(bar) = &self.bar {
            if self.size.is_some() {
                bar.set_position(bytes);
            } else {
                bar.tick();
            }
            bar.set_message(format!("{rows} spectra"));
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        if let Some(bar) = &self.bar {
            bar.finish_and_clear();
        }
    }
}

/// Stream `arg` (a file or '-') through `prism color`.
pub fn run(
    arg: &str,
    setup: &Setup,
    fields: &[Field],
    format: Format,
    swatch: bool,
    output: Option<&Path>,
) -> CliResult<()> {
    let (mut lines, size) = open(arg)?;
    let source = lines.source.clone();
    let mut buf = Vec::new();
    let Some((header_line, range)) = lines.next(&mut buf)? else {
        return Err(CliError::data(format!(
            "{source}: the file is empty; {LAYOUT}"
        )));
    };
    let header = parse_header(
        &source,
        header_line,
        utf8(&source, header_line, &buf[range])?,
    )?;
    let bands = header.wavelengths.len();
    let template =
        SampledSpectrum::new(header.wavelengths.clone(), vec![0.0; bands]).map_err(|e| {
            let col = match &e {
                Error::NotIncreasing { index, .. }
                | Error::NonFiniteWavelength { index, .. }
                | Error::NonPositiveWavelength { index, .. } => {
                    format!(":{}", index + 1 + usize::from(header.has_name))
                }
                _ => String::new(),
            };
            CliError::data(format!(
                "{source}:{header_line}{col}: header: {e}; expected strictly increasing \
                 wavelengths in nm"
            ))
        })?;
    let prepared = prepare(setup, &template).map_err(|e| {
        CliError::data(format!(
            "{source}:{header_line}: header wavelengths: {e}{}",
            fields::hint(&e)
        ))
    })?;
    let stem = Path::new(&source)
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or(&source)
        .to_owned();

    let white = White::new(setup, prepared.white);
    let job = Job {
        source: &source,
        header: &header,
        weights: &prepared.weights,
        setup,
        white: &white,
        fields,
        format,
        swatch,
        stem: &stem,
    };

    let mut sink = Sink::open(output)?;
    let mut progress = Progress::new(size);
    progress.update(0, 0);
    let mut done = 0usize;
    // Lines before the current chunk (the header's included).
    let mut lines_before = lines.line;
    // One values buffer per piece, kept over chunks (no per-chunk allocation).
    let mut scratch: Vec<Vec<f64>> = (0..PIECES).map(|_| vec![0.0; BLOCK_ROWS * bands]).collect();
    // A reader thread fills the next chunk while this one is computed; at
    // most three chunks exist at once (filling, queued, in work).
    let (tx, rx) = std::sync::mpsc::sync_channel::<std::io::Result<Chunk>>(1);
    let (recycle, recycled) = std::sync::mpsc::channel::<Chunk>();
    let reader = std::thread::spawn(move || read_chunks(lines, size, &tx, &recycled));
    // The previous chunk's text, written (and, to a file, synced) on this
    // thread while the next chunk is computed on the rayon pool.
    let mut pending: Vec<String> = Vec::new();
    // Text buffers of written chunks, for the next ones.
    let mut spare: Vec<String> = Vec::new();
    let write = |sink: &mut Sink, texts: &[String]| -> CliResult<()> {
        for text in texts {
            sink.write(text)?;
        }
        sink.sync_data()
    };
    for chunk in rx.iter() {
        let chunk = match chunk {
            Ok(chunk) => chunk,
            Err(e) => {
                write(&mut sink, &pending)?;
                return Err(CliError::data(format!(
                    "{source}:{}: cannot read: {e}",
                    lines_before + 1
                )));
            }
        };
        let buf = &chunk.buf[..chunk.len];
        if buf.is_empty() {
            break;
        }
        let (written, computed) = std::thread::scope(|scope| {
            let work = scope.spawn(|| job.chunk(buf, lines_before, done, &mut scratch, &mut spare));
            let written = write(&mut sink, &pending);
            let computed = work
                .join()
                .unwrap_or_else(|panic| std::panic::resume_unwind(panic));
            (written, computed)
        });
        // In order: the earlier chunk's write, then this chunk's errors
        // (all before any of its output: in a file the temporary is dropped;
        // on stdout only whole earlier chunks are out).
        written?;
        let (mut rendered, lines, n) = computed?;
        spare.extend(pending.drain(..).filter(|t| t.capacity() > 0));
        lines_before += lines;
        if n > 0 {
            if done == 0 {
                match format {
                    Format::Json => pending.push("[\n".into()),
                    Format::Csv => pending.push(output::csv_line(&fields::csv_header(fields))),
                    Format::Table => {}
                }
            }
            pending.append(&mut rendered);
            done += n;
        }
        progress.update(done as u64, chunk.bytes);
        if sink.closed() {
            pending.clear();
            break;
        }
        let _ = recycle.send(chunk);
    }
    write(&mut sink, &pending)?;
    drop(rx);
    // The reader ends at the end of the input, or at its next send once the
    // receiver is gone; it holds nothing that needs reporting.
    let _ = reader.join();
    if done == 0 {
        return Err(CliError::data(format!(
            "{source}: no spectra after the header (line {header_line}); {LAYOUT}"
        )));
    }
    if format == Format::Json {
        sink.write("\n]\n")?;
    }
    drop(progress);
    sink.finish()
}

/// Fill chunks of whole lines from `lines` and send them, until the end of
/// the input (an empty chunk), a read error, or the receiver hanging up.
/// Buffers come back through `recycled` and are reused as they are: bytes
/// past `len` are stale, never zeroed again.
fn read_chunks(
    mut lines: Lines,
    size: Option<u64>,
    tx: &std::sync::mpsc::SyncSender<std::io::Result<Chunk>>,
    recycled: &std::sync::mpsc::Receiver<Chunk>,
) {
    let mut carry: Vec<u8> = Vec::new();
    let mut target = FIRST_CHUNK_BYTES;
    // A buffer of `len` zeros: a fresh zeroed allocation is the kernel's
    // zero pages, touched only as the reads fill them (resize would write
    // every byte first).
    let grow = |buf: &mut Vec<u8>, len: usize| {
        if buf.len() < len {
            let mut bigger = vec![0u8; len];
            bigger[..buf.len()].copy_from_slice(buf);
            *buf = bigger;
        }
    };
    loop {
        let mut chunk = recycled.try_recv().unwrap_or_else(|_| Chunk {
            buf: Vec::new(),
            len: 0,
            bytes: 0,
        });
        let need = target.max(carry.len()) + SLACK;
        grow(&mut chunk.buf, need);
        chunk.buf[..carry.len()].copy_from_slice(&carry);
        chunk.len = carry.len();
        carry.clear();
        let filled = (|| -> std::io::Result<bool> {
            loop {
                let len = chunk.len;
                let want = target.max(len + SLACK);
                grow(&mut chunk.buf, want);
                let n = loop {
                    match std::io::Read::read(&mut lines.reader, &mut chunk.buf[len..want]) {
                        Ok(n) => break n,
                        Err(e) if e.kind() == std::io::ErrorKind::Interrupted => {}
                        Err(e) => return Err(e),
                    }
                };
                chunk.len = len + n;
                lines.bytes += n as u64;
                if n == 0 {
                    return Ok(true);
                }
                if chunk.len >= target
                    && let Some(p) = memchr::memrchr(b'\n', &chunk.buf[..chunk.len])
                {
                    carry.extend_from_slice(&chunk.buf[p + 1..chunk.len]);
                    chunk.len = p + 1;
                    return Ok(false);
                }
            }
        })();
        // Chunks shrink again towards the end of a file of known size, so
        // the work left after the last read (its chunk's colours, write
        // and sync) is short.
        let left = size.map_or(usize::MAX, |n| n.saturating_sub(lines.bytes) as usize);
        target = (target * 4)
            .min(CHUNK_BYTES)
            .min((left / 4).max(FIRST_CHUNK_BYTES));
        chunk.bytes = lines.bytes;
        let (sent, last) = match filled {
            Ok(eof) => {
                let last = eof && chunk.len == 0;
                (tx.send(Ok(chunk)), last)
            }
            Err(e) => (tx.send(Err(e)), true),
        };
        if sent.is_err() || last {
            return;
        }
    }
}

/// Rows parsed before each call of the batch kernel within a piece.
const BLOCK_ROWS: usize = 64;

/// One piece's data rows, parsed and integrated: per row its line (counted
/// from 1 at the piece's start) and its name's range in the chunk, and XYZ.
struct Piece {
    /// Lines in the piece, comments and blank lines included.
    lines: usize,
    rows: Vec<(usize, Range<usize>)>,
    xyz: Vec<Xyz>,
}

/// What every piece of every chunk shares.
struct Job<'a> {
    source: &'a str,
    header: &'a Header,
    weights: &'a XyzWeights,
    setup: &'a Setup,
    white: &'a White,
    fields: &'a [Field],
    format: Format,
    swatch: bool,
    stem: &'a str,
}

impl Job<'_> {
    /// One chunk (whole lines after `lines_before` lines and `done` rows):
    /// its text per piece, its number of lines and of rows.
    fn chunk(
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

#[cfg(test)]
mod tests {
    #[cfg(target_arch = "x86_64")]
    use super::shape_run_avx2;
    use super::{Shape, digits_value, fast_f64, leading_digits, parse_plain_row, shape_run_scalar};
    use proptest::prelude::*;

    proptest! {
        #![proptest_config(ProptestConfig::with_cases(20_000))]

        /// The eight-byte digit scan and value against byte-by-byte.
        #[test]
        fn swar_digits_equal_bytewise(bytes in proptest::array::uniform8(prop_oneof![
            4 => b'0'..=b'9',
            1 => any::<u8>(),
        ])) {
            let word = u64::from_le_bytes(bytes);
            let k = bytes.iter().take_while(|b| b.is_ascii_digit()).count();
            prop_assert_eq!(leading_digits(word), k);
            for j in 1..=k {
                let want = bytes[..j].iter().fold(0u64, |a, &b| a * 10 + u64::from(b - b'0'));
                prop_assert_eq!(digits_value(word, j), want);
            }
        }

        /// The AVX2 run (then the scalar tail, as `shape_run` does) equals
        /// the scalar run exactly — cells taken, where it stops, every value
        /// — on rows of one layout with a byte changed anywhere (so that
        /// runs stop at every position, on digits, dots and delimiters).
        #[test]
        fn layout_run_avx2_equals_scalar(
            int in 0usize..4,
            frac in 1usize..7,
            cells in 1usize..40,
            seed in any::<u64>(),
            hit in any::<usize>(),
            with in prop_oneof![Just(b'x'), Just(b','), Just(b'.'), Just(b'5'), Just(b'-')],
        ) {
            let int = int.min(7 - frac);
            #[cfg(target_arch = "x86_64")]
            if prism::simd::level() >= prism::simd::Level::Avx2 {
                let Some(shape) = Shape::new(int, frac) else {
                    return Err(TestCaseError::fail("a layout of at most 8 bytes"));
                };
                let mut state = seed;
                let mut row = String::new();
                for c in 0..cells {
                    let mut cell = String::new();
                    for i in 0..int + frac {
                        state = state.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1_442_695_040_888_963_407);
                        if i == int {
                            cell.push('.');
                        }
                        cell.push(char::from(b'0' + (state >> 60) as u8 % 10));
                    }
                    if c > 0 {
                        row.push(',');
                    }
                    row.push_str(&cell);
                }
                row.push_str(",0");
                let mut bytes = row.into_bytes();
                let at = hit % bytes.len();
                bytes[at] = with;
                let run = |simd: bool| {
                    let (mut values, mut by) = (vec![-1.0f64; cells], vec![-1.0f64; cells]);
                    let (k, pos) = if simd {
                        // SAFETY: the level says the CPU has AVX2.
                        let (k, pos) = unsafe {
                            shape_run_avx2(&bytes, 0, shape, b',', (&mut values, &mut by))
                        };
                        let (more, pos) = shape_run_scalar(&bytes, pos, shape, b',', (&mut values[k..], &mut by[k..]));
                        (k + more, pos)
                    } else {
                        shape_run_scalar(&bytes, 0, shape, b',', (&mut values, &mut by))
                    };
                    (k, pos, values.iter().chain(&by).map(|v| v.to_bits()).collect::<Vec<_>>())
                };
                prop_assert_eq!(run(true), run(false));
            }
        }

        /// Rows whose cells mostly share one layout (the learnt-layout path),
        /// with odd cells between, parse to the bits of `str::parse`.
        #[test]
        fn shared_layout_rows_equal_std_parse(
            int in 0usize..5,
            frac in 0usize..8,
            seeds in proptest::collection::vec(any::<u64>(), 2..12),
            odd in proptest::collection::vec("[-+ ]?[0-9]{0,9}(\\.[0-9]{0,9})?", 0..3),
        ) {
            let mut cells: Vec<String> = seeds
                .iter()
                .map(|s| {
                    let digits = format!("{:016}", s % 10_000_000_000_000_000);
                    format!("{}.{}", &digits[..int], &digits[8..8 + frac])
                })
                .collect();
            for (k, o) in odd.iter().enumerate() {
                let at = (k * 7) % cells.len();
                cells[at] = o.clone();
            }
            let row = cells.join(",");
            let mut got = vec![0.0; cells.len()];
            if parse_plain_row(row.as_bytes(), b',', &mut got, &mut vec![0.0; cells.len()]) {
                for (c, g) in cells.iter().zip(&got) {
                    let want: f64 = c.trim().parse().unwrap();
                    prop_assert_eq!(g.to_bits(), want.to_bits(), "{} in {}", c, row);
                }
            } else {
                prop_assert!(cells.iter().any(|c| {
                    let digits = c.bytes().filter(u8::is_ascii_digit).count();
                    digits == 0 || digits > 15 || c.contains("+ ") || c.contains("- ")
                }), "{}", row);
            }
        }

        /// Rows of decimals (and near misses) parse to the bits of
        /// `str::parse`, or go to the general parser.
        #[test]
        fn plain_rows_equal_std_parse(
            cells in proptest::collection::vec("[-+]?[0-9]{0,4}(\\.[0-9]{0,18})?([eE][0-9])?", 1..6),
            pad in " ?",
        ) {
            let row = cells.iter().map(|c| format!("{pad}{c}")).collect::<Vec<_>>().join(",");
            let mut got = vec![0.0; cells.len()];
            if parse_plain_row(row.as_bytes(), b',', &mut got, &mut vec![0.0; cells.len()]) {
                for (c, g) in cells.iter().zip(&got) {
                    let want: f64 = c.parse().unwrap();
                    prop_assert_eq!(g.to_bits(), want.to_bits(), "{} in {}", c, row);
                }
            } else {
                // Only cells the fast path must not take are refused.
                prop_assert!(cells.iter().any(|c| {
                    let digits = c.bytes().filter(u8::is_ascii_digit).count();
                    digits == 0 || digits > 15 || c.contains(['e', 'E'])
                }), "{}", row);
            }
        }
    }

    /// The AVX2 run does take a whole row of one layout (all but the last
    /// few cells, which the scalar loop finishes), to the bits of
    /// `str::parse`.
    #[test]
    #[cfg(target_arch = "x86_64")]
    fn layout_run_avx2_takes_whole_rows() {
        if prism::simd::level() < prism::simd::Level::Avx2 {
            return;
        }
        let cells: Vec<String> = (0..81)
            .map(|i| format!("0.{:06}", (i * 7919 + 13) % 1_000_000))
            .collect();
        let row = cells.join(",");
        let shape = Shape::new(1, 6).expect("an 8-byte layout");
        let (mut values, mut by) = (vec![0.0; 80], vec![0.0; 80]);
        // SAFETY: the level says the CPU has AVX2.
        let (k, _) =
            unsafe { shape_run_avx2(row.as_bytes(), 0, shape, b',', (&mut values, &mut by)) };
        assert!(k >= 76, "{k} cells");
        for (i, (v, b)) in values.iter().zip(&by).take(k).enumerate() {
            let want: f64 = cells[i].parse().expect("a number");
            assert_eq!((v / b).to_bits(), want.to_bits(), "cell {i}");
        }
    }

    #[test]
    fn plain_rows() {
        let mut v = [0.0; 3];
        assert!(parse_plain_row(
            b"0.5, -1.25 ,3",
            b',',
            &mut v,
            &mut [0.0; 3]
        ));
        assert_eq!(v, [0.5, -1.25, 3.0]);
        assert!(parse_plain_row(b"1\t2\t3", b'\t', &mut v, &mut [0.0; 3]));
        assert_eq!(v, [1.0, 2.0, 3.0]);
        for bad in [
            &b"1,2"[..],
            b"1,2,3,4",
            b"1,,3",
            b"1,2,x",
            b"1,2,3,",
            b"1e2,2,3",
            b"1;2;3",
        ] {
            assert!(
                !parse_plain_row(bad, b',', &mut v, &mut [0.0; 3]),
                "{bad:?}"
            );
        }
    }

    #[test]
    fn fast_path_equals_std_parse() {
        let mut state: u64 = 1;
        for i in 0..200_000u64 {
            state = state
                .wrapping_mul(6_364_136_223_846_793_005)
                .wrapping_add(1);
            let digits = 1 + (i % 15) as usize;
            let m = (state >> 8) % 10u64.pow(digits as u32);
            let text = format!("{m:0digits$}");
            let dot = (state >> 3) as usize % (digits + 1);
            let (a, b) = text.split_at(dot);
            let s = if i % 3 == 0 {
                format!("-{a}.{b}")
            } else {
                format!("{a}.{b}")
            };
            let want: f64 = s.parse().unwrap();
            assert_eq!(
                fast_f64(s.as_bytes()).map(f64::to_bits),
                Some(want.to_bits()),
                "{s}"
            );
            let mut v = [0.0];
            assert!(
                parse_plain_row(s.as_bytes(), b',', &mut v, &mut [0.0]),
                "{s}"
            );
            assert_eq!(v[0].to_bits(), want.to_bits(), "{s}");
        }
        for s in ["0.375522", "1", "3.", ".5", "+2.25", "-0", "100"] {
            assert_eq!(fast_f64(s.as_bytes()), s.parse().ok(), "{s}");
        }
        for s in [
            "",
            ".",
            "-",
            "1e3",
            "nan",
            "inf",
            "1.2.3",
            "1,2",
            "12345678901234567",
        ] {
            assert_eq!(fast_f64(s.as_bytes()), None, "{s}");
        }
    }
}

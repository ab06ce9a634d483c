//! `prism color --rows FILE`: the transposed layout for large batches, streamed.
//!
//! A header row of wavelengths (its first cell may name a name column:
//! `name,380,385,…`), then one spectrum per row; `#` comments and blank lines
//! skipped; `,`, `;` or tab delimited (the header's delimiter holds for the
//! whole file).  The file is read in chunks of whole lines (256 KB growing
//! to [`CHUNK_BYTES`](reader::CHUNK_BYTES), shrinking again towards a file's end) by a reader
//! thread; each chunk is cut at line ends into [`PIECES`](piece::PIECES) pieces, and one
//! rayon task per piece parses its lines (memchr for line ends; cells of a
//! learnt `DDD.DDDD` layout four at a time with AVX2, others by an
//! eight-bytes-at-a-time decimal parser) and integrates them with one
//! [`XyzWeights`](prism::colorimetry::XyzWeights) prepared from the header; a second parallel pass turns
//! each piece into colours and text; the chunk is written (and synced) in
//! order while the next one is computed — memory stays constant whatever the
//! number of rows.
//!
//! The parts: [`reader`] (lines and chunks), [`header`] (the header row and
//! what it prepares), [`row`] and [`number`] (a data row's cells into
//! values), [`piece`] (a chunk's pieces: parse, integrate, render) and
//! [`progress`] (the bar on a terminal).

mod header;
mod number;
mod piece;
mod progress;
mod reader;
mod row;

use std::path::Path;

use prism::Error;
use prism::report::{Setup, White};
use prism::spectra::SampledSpectrum;

use super::fields;
use super::output::{self, Sink};
use super::{CliError, CliResult, Field, Format};
use header::{LAYOUT, parse_header, prepare, utf8};
use piece::{BLOCK_ROWS, Job, PIECES};
use progress::Progress;
use reader::{Chunk, open, read_chunks};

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

//! Reading the input: its lines (comments and blank lines skipped) up to
//! the header, then chunks of whole lines handed to the workers by a
//! reader thread.

use std::io::{BufRead, BufReader};
use std::ops::Range;
use std::path::Path;

use super::header::LAYOUT;
use crate::cli::{CliError, CliResult};

/// Raw input read ahead by the reader thread: whole lines (the last one may
/// lack its line ending only at the end of the input).
pub(super) struct Chunk {
    /// The chunk is `buf[..len]`.
    pub buf: Vec<u8>,
    pub len: usize,
    /// Bytes of the input read so far.
    pub bytes: u64,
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
/// Lines of the input, comments and blank lines skipped, appended to a
/// caller's buffer.
pub(super) struct Lines {
    pub source: String,
    reader: Box<dyn BufRead + Send>,
    pub line: usize,
    bytes: u64,
}

impl Lines {
    /// The next data line: its number and its range in `buf` (without the
    /// line ending), or None at the end of the input.
    pub fn next(&mut self, buf: &mut Vec<u8>) -> CliResult<Option<(usize, Range<usize>)>> {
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

pub(super) fn open(arg: &str) -> CliResult<(Lines, Option<u64>)> {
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

/// Fill chunks of whole lines from `lines` and send them, until the end of
/// the input (an empty chunk), a read error, or the receiver hanging up.
/// Buffers come back through `recycled` and are reused as they are: bytes
/// past `len` are stale, never zeroed again.
pub(super) fn read_chunks(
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

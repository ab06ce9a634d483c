//! The progress bar of large inputs.

use std::io::IsTerminal;

use indicatif::{ProgressBar, ProgressStyle};

/// Inputs above either size get a progress bar (when stderr is a terminal).
const LARGE_ROWS: u64 = 10_000;
const LARGE_BYTES: u64 = 10 << 20;

/// A progress bar on stderr, only when stderr is a terminal and the input is
/// large; cleared when dropped (before any error is printed).
pub(super) struct Progress {
    enabled: bool,
    size: Option<u64>,
    bar: Option<ProgressBar>,
}

impl Progress {
    pub fn new(size: Option<u64>) -> Self {
        Progress {
            enabled: std::io::stderr().is_terminal(),
            size,
            bar: None,
        }
    }

    pub fn update(&mut self, rows: u64, bytes: u64) {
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

//! Helpers shared by the integration tests, the benches and the examples:
//! running the `prism` binary ([`cli`]), temporary directories and files
//! ([`files`]), numbers out of JSON ([`json`]), float comparison
//! ([`float`]), one seeded pseudo-random stream ([`rng`]) and wall-clock
//! medians for the examples' timings ([`timing`]).
//!
//! A test file takes them with `mod common;` (cargo does not build
//! `tests/common/mod.rs` as a test of its own); a bench or an example with
//! `#[path = "../tests/common/mod.rs"] mod common;`. Each user needs only
//! some of them, hence the `allow`s.
#![allow(dead_code, unused_imports)]

pub mod cli;
pub mod files;
pub mod float;
pub mod json;
pub mod rng;
pub mod timing;

pub use cli::{fails, prism_cmd, run, run_limited};
pub use files::{temp_dir, write_file};
pub use float::{all_close, all_within, assert_all_close, close, max_abs_diff};
pub use json::{floats, json};
pub use rng::Rng;
pub use timing::{median_secs, median_secs_lasting};

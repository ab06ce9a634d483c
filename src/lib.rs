//! prism — spectral colour science.
//!
//! # Layers
//!
//! The modules form layers, bottom first; a module imports only from the
//! layers below its own (`tests/layering.rs` checks this, and that no two
//! files import from each other):
//!
//! | layer | modules | what |
//! |---|---|---|
//! | L0 | [`error`], [`math`], [`simd`] | the error type, generic numeric helpers, CPU dispatch |
//! | L1 | [`spectra`] | sampled spectra, spectral shapes, interpolation, CSV |
//! | L2 | [`data`] | the embedded CIE tables |
//! | L3 | [`colorimetry`] | observers, spectrum → XYZ, blackbody, illuminants from xy, dominant wavelength |
//! | L4 | [`adaptation`] | chromatic adaptation |
//! | L5 | [`models`] | XYZ ↔ xyY, UCS, Lab, Luv, RGB colourspaces |
//! | L6 | [`temperature`], [`difference`] | CCT and the daylight locus (D-series from a CCT); colour difference |
//! | L7 | [`recovery`] | RGB → spectrum |
//! | L8 | `io`, `report` | image and spectrum files; XYZ → every reported value |
//! | L9 | [`render`] | the spectral Phong renderer |
//! | L10 | `cli` | the `prism` command line (the binary, not the library) |
//!
//! `ARCHITECTURE.md` gives the reasons and the data's way through them.

pub mod adaptation;
pub mod colorimetry;
pub mod data;
pub mod difference;
pub mod error;
pub mod io;
pub mod math;
pub mod models;
pub mod recovery;
#[cfg(feature = "render")]
pub mod render;
pub mod report;
pub mod simd;
pub mod spectra;
pub mod temperature;

pub use error::{Error, Result};

/// The README's examples, compiled and run as doctests so it stays true.
#[doc = include_str!("../README.md")]
#[cfg(doctest)]
pub struct ReadmeDoctests;

//! prism — spectral colour science.
//!
//! Data flows one way: [`spectra`] (sampled spectra, their grids and
//! interpolation) and [`data`] (the embedded CIE tables) feed [`colorimetry`]
//! (spectrum → CIE XYZ), on which colour models and the renderer build.
//! See `docs/DESIGN.md`.

pub mod adaptation;
pub mod colorimetry;
pub mod data;
pub mod difference;
pub mod error;
pub mod io;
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

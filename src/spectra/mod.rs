//! Spectra and their sampling: [`SpectralShape`], [`SampledSpectrum`],
//! interpolation / extrapolation, and CSV input.

#[cfg(feature = "render")]
pub mod fichet2021;
pub mod interpolation;
pub mod io;
pub mod sampled;
pub mod shape;

pub use interpolation::{Extrapolation, Interpolation};
pub use io::{NamedSpectrum, read_csv, read_csv_str};
pub use sampled::SampledSpectrum;
pub use shape::SpectralShape;

//! Input and output of colour data, as colour-science's `colour.io`:
//! [`spectrum`] reads spectrum inputs (CSV and JSON files, stdin, built-in
//! names); with the `render` feature, [`image`] writes PNG and OpenEXR of
//! linear RGB and [`fichet2021`] reads and writes the spectral OpenEXR layout.

#[cfg(feature = "render")]
pub mod fichet2021;
#[cfg(feature = "render")]
pub mod image;
pub mod spectrum;

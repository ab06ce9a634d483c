//! Input and output of colour data, as colour-science's `colour.io`:
//! [`spectrum`] reads the spectrum inputs of the command line (CSV and JSON
//! files, stdin, built-in names).

pub mod spectrum;

//! Spectrum inputs ([`prism::io::spectrum`]), their errors mapped to exit
//! codes: a name that is nothing valid is bad usage, unreadable or
//! malformed data bad data.

use prism::Error;
pub use prism::io::spectrum::SpectrumInput as Input;

use super::{CliError, CliResult};

/// Resolve one command-line input to its spectra.
pub fn load(arg: &str) -> CliResult<Vec<Input>> {
    prism::io::spectrum::load(arg).map_err(|e| match e {
        Error::UnknownInput { .. }
        | Error::NotATemperature { .. }
        | Error::BuiltInParameter { .. }
        | Error::UnknownName { .. } => CliError::usage(e.to_string()),
        e => CliError::data(e.to_string()),
    })
}

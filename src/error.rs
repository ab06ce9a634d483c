//! The one error type of prism's library.
//!
//! Every variant says what was wrong and what is expected, so that the CLI can
//! print it as it stands next to the file, line and value it came from.

use thiserror::Error;

/// Everything that can go wrong in prism's library.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum Error {
    #[error("spectrum is empty: at least one sample is needed")]
    EmptySpectrum,

    #[error("length mismatch: {wavelengths} wavelengths but {values} values; they must pair up")]
    LengthMismatch { wavelengths: usize, values: usize },

    #[error("wavelength #{index} is {value}: wavelengths must be finite numbers in nm")]
    NonFiniteWavelength { index: usize, value: f64 },

    #[error("wavelength #{index} ({wavelength} nm) must be positive (nm > 0)")]
    NonPositiveWavelength { index: usize, wavelength: f64 },

    #[error("value #{index} at {wavelength} nm is {value}: spectral values must be finite")]
    NonFiniteValue {
        index: usize,
        wavelength: f64,
        value: f64,
    },

    #[error(
        "wavelengths must be strictly increasing: #{index} ({wavelength} nm) follows {previous} nm"
    )]
    NotIncreasing {
        index: usize,
        previous: f64,
        wavelength: f64,
    },

    #[error("spectral shape interval is {0}: it must be a finite number > 0 nm")]
    InvalidInterval(f64),

    #[error("spectral shape bounds ({start}, {end}) must be finite with start <= end")]
    InvalidBounds { start: f64, end: f64 },

    #[error(
        "spectral shape end {end} nm is not reachable from {start} nm in steps of {interval} nm; \
         (end - start) must be a whole multiple of the interval"
    )]
    ShapeEndUnreachable { start: f64, end: f64, interval: f64 },

    #[error(
        "spectral shape {start}..{end} nm @ {interval} nm has too many samples; at most {max} are supported"
    )]
    TooManySamples {
        start: f64,
        end: f64,
        interval: f64,
        max: usize,
    },

    #[error(
        "{operation} overflowed to a non-finite result: the values' magnitude (≳ 1e300) is beyond f64 arithmetic"
    )]
    Overflow { operation: &'static str },

    #[error(
        "{method} interpolation needs at least {needed} samples, the spectrum has {got}; \
         choose another interpolation (linear needs 1, cubic spline 4, Sprague 6)"
    )]
    TooFewSamples {
        method: &'static str,
        needed: usize,
        got: usize,
    },

    #[error("Sprague interpolation needs uniformly spaced wavelengths; use cubic spline or linear")]
    SpragueNeedsUniform,

    #[error(
        "no wavelength of the target grid ({target_start}..{target_end} nm) lies within the \
         spectrum's range ({start}..{end} nm)"
    )]
    NoOverlap {
        start: f64,
        end: f64,
        target_start: f64,
        target_end: f64,
    },

    #[error(
        "spectra must share their wavelengths for {operation}: \
         {left_len} samples at {left_start}..{left_end} nm vs {right_len} at {right_start}..{right_end} nm; align one first"
    )]
    WavelengthsDiffer {
        operation: &'static str,
        left_len: usize,
        left_start: f64,
        left_end: f64,
        right_len: usize,
        right_start: f64,
        right_end: f64,
    },

    #[error(
        "ASTM E308 is defined for uniformly sampled data at 1, 5, 10 or 20 nm only; got {got}. \
         Use the Integration method for other sampling"
    )]
    AstmE308Interval { got: String },

    #[error(
        "ASTM E308 needs {interval} nm data starting and ending on a multiple of {grid} nm; \
         got {start}..{end} nm. Use the Integration method or resample first"
    )]
    AstmE308Grid {
        interval: f64,
        grid: f64,
        start: f64,
        end: f64,
    },

    #[error(
        "ASTM E308 needs at least {needed} samples at {interval} nm inside 360..780 nm, got {got}"
    )]
    AstmE308TooShort {
        interval: f64,
        needed: usize,
        got: usize,
    },

    #[error("normalisation is undefined: {what} is {value}, it must be > 0")]
    ZeroNormalisation { what: &'static str, value: f64 },

    #[error("batch has {len} values, not a whole number of spectra of {bands} bands")]
    BatchLength { len: usize, bands: usize },

    #[error("{what} must be {expected}, got {value}")]
    OutOfDomain {
        what: &'static str,
        expected: &'static str,
        value: f64,
    },

    #[error("unknown {kind} '{name}'; known: {known}")]
    UnknownName {
        kind: &'static str,
        name: String,
        known: String,
    },

    #[error("'{text}' is not a hex colour; expected #rrggbb or #rgb")]
    NotHex { text: String },

    #[error(
        "'{text}': a #rrggbb value is RGB, not {space}; expected {expected} comma-separated numbers"
    )]
    HexNeedsRgb {
        text: String,
        space: String,
        expected: usize,
    },

    #[error(
        "'{text}' has {got} component(s); expected {expected} comma-separated numbers ({components})"
    )]
    ComponentCount {
        text: String,
        got: usize,
        expected: usize,
        components: String,
    },

    #[error(
        "'{text}': component {index} ('{component}') is not a finite number; \
         expected {expected} comma-separated numbers ({components})"
    )]
    ComponentNotANumber {
        text: String,
        index: usize,
        component: String,
        expected: usize,
        components: String,
    },

    #[error("{at}: {message}")]
    Input { at: String, message: String },

    #[error(
        "'{arg}' is neither an existing file nor a known input: unknown illuminant '{arg}'; \
         known: {known}; or planck:K, daylight:K, colorchecker[:NAME], '-'"
    )]
    UnknownInput { arg: String, known: String },

    #[error(
        "'{arg}': '{text}' is not a temperature; expected a number of kelvin, e.g. planck:3200"
    )]
    NotATemperature { arg: String, text: String },

    #[error("'{arg}': {error}")]
    BuiltInParameter { arg: String, error: Box<Error> },

    #[error("CSV line {line}: {message}")]
    Csv { line: u64, message: String },
}

/// Result alias for prism's library.
pub type Result<T> = std::result::Result<T, Error>;

impl Error {
    /// `Ok(())` if `ok`, else [`Error::OutOfDomain`] naming `what`, the
    /// `expected` domain and the offending `value`.
    pub(crate) fn domain(
        ok: bool,
        what: &'static str,
        expected: &'static str,
        value: f64,
    ) -> Result<()> {
        if ok {
            Ok(())
        } else {
            Err(Error::OutOfDomain {
                what,
                expected,
                value,
            })
        }
    }
}

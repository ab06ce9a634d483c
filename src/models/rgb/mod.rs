//! RGB colourspaces and the models built on RGB (`colour.models.rgb`):
//! transfer functions, HSV/HSL, CMY/CMYK, hexadecimal notation.

pub mod cmyk;
pub mod colourspace;
pub mod cylindrical;
pub mod hex;
pub mod transfer_functions;

pub use colourspace::{
    RgbColourspace, clip, colourspace, colourspaces, in_gamut, normalised_primary_matrix,
};
pub use transfer_functions::TransferFunction;

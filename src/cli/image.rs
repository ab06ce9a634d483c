//! `prism color --image`: a spectral OpenEXR → an image of its colours.

use std::path::Path;

use prism::io::fichet2021;
use prism::io::image::{self, Encoding};

use super::{CliError, CliResult, output};

pub fn run(input: &Path, out: &Path) -> CliResult<()> {
    output::image_extension(out)?;
    let spectral = fichet2021::read(input).map_err(CliError::data)?;
    let pixels = spectral.to_linear_srgb();
    let (w, h) = (spectral.width as u32, spectral.height as u32);
    output::write_atomic(out, |tmp| {
        image::write(tmp, w, h, &pixels, Encoding::Srgb).map_err(CliError::data)
    })
}

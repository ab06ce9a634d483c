//! `prism color --image`: a spectral OpenEXR → an image of its colours.

use std::path::Path;

use glam::DVec3;
use prism::render::colour::{srgb, weights_for};
use prism::render::pipeline::Frame;
use prism::render::scene::Mode;
use prism::io::fichet2021;

use super::{CliError, CliResult, output};

pub fn run(input: &Path, out: &Path) -> CliResult<()> {
    output::image_extension(out)?;
    let image = fichet2021::read(input).map_err(CliError::data)?;
    let w = weights_for(&image.wavelengths);
    let m = srgb().matrix_xyz_to_rgb();
    let n = image.wavelengths.len();
    let pixels = image
        .values
        .chunks_exact(n)
        .map(|s| {
            let mut xyz = [0.0f64; 3];
            for (v, wk) in s.iter().zip(&w) {
                for c in 0..3 {
                    xyz[c] += *v as f64 * wk[c];
                }
            }
            let rgb = m * DVec3::from_array(xyz);
            [rgb.x as f32, rgb.y as f32, rgb.z as f32]
        })
        .collect();
    let frame = Frame {
        width: image.width as u32,
        height: image.height as u32,
        mode: Mode::Spectral,
        pixels,
    };
    output::write_atomic(out, |tmp| frame.write(tmp).map_err(CliError::data))
}

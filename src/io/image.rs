//! RGB images out: PNG (8-bit) or OpenEXR (linear f32), chosen by the
//! file's extension.
//!
//! Pixels are linear RGB, row-major, top row first.  An 8-bit image either
//! stores the values as they are ([`Encoding::Linear`]: what a GL
//! framebuffer holds) or sRGB-encodes them ([`Encoding::Srgb`], IEC
//! 61966-2-1); both clip to [0, 1].  OpenEXR stores the linear values
//! unchanged.

use std::path::Path;

use crate::models::rgb::colourspace;

/// How linear values become 8-bit codes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Encoding {
    /// Stored as they are, clipped.
    Linear,
    /// sRGB-encoded, clipped.
    Srgb,
}

/// 8-bit RGB of `pixels`: each value encoded, clipped to [0, 1] and
/// rounded to the nearest of 0..=255.
pub fn to_rgb8(pixels: &[[f32; 3]], encoding: Encoding) -> Vec<u8> {
    let tf = colourspace("srgb").expect("sRGB is built in").transfer();
    pixels
        .iter()
        .flat_map(|p| {
            p.map(|v| {
                let v = v as f64;
                let e = if encoding == Encoding::Srgb {
                    tf.encode(v)
                } else {
                    v
                };
                (e.clamp(0.0, 1.0) * 255.0).round() as u8
            })
        })
        .collect()
}

/// Write a `width` × `height` image of `pixels` as PNG (8-bit, by
/// `encoding`) or OpenEXR (linear f32) by the extension of `path`.
pub fn write(
    path: &Path,
    width: u32,
    height: u32,
    pixels: &[[f32; 3]],
    encoding: Encoding,
) -> Result<(), String> {
    if pixels.len() as u64 != u64::from(width) * u64::from(height) {
        return Err(format!(
            "{}: {} pixels for a {width} × {height} image; expected width × height",
            path.display(),
            pixels.len()
        ));
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("png") => ::image::save_buffer_with_format(
            path,
            &to_rgb8(pixels, encoding),
            width,
            height,
            ::image::ColorType::Rgb8,
            ::image::ImageFormat::Png,
        )
        .map_err(|e| e.to_string()),
        Some("exr") => {
            let w = width as usize;
            exr::prelude::write_rgb_file(path, w, height as usize, |x, y| {
                let p = pixels[y * w + x];
                (p[0], p[1], p[2])
            })
            .map_err(|e| e.to_string())
        }
        _ => Err(format!(
            "{}: the output must end in .png or .exr",
            path.display()
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn encodings_clip_and_round() {
        let px = [[0.0, 0.5, 1.5], [-1.0, 0.2, 1.0]];
        assert_eq!(to_rgb8(&px, Encoding::Linear), [0, 128, 255, 0, 51, 255]);
        let srgb = to_rgb8(&px, Encoding::Srgb);
        assert_eq!((srgb[0], srgb[1], srgb[2]), (0, 188, 255));
    }

    #[test]
    fn a_wrong_pixel_count_or_extension_is_an_error() {
        let dir = tempfile::tempdir().unwrap();
        let png = dir.path().join("a.png");
        let e = write(&png, 2, 2, &[[0.0; 3]; 3], Encoding::Linear).unwrap_err();
        assert!(e.contains("3 pixels for a 2 × 2 image"), "{e}");
        let e = write(
            &dir.path().join("a.tiff"),
            1,
            1,
            &[[0.0; 3]],
            Encoding::Linear,
        );
        assert!(e.unwrap_err().contains(".png or .exr"));
        write(&png, 1, 1, &[[0.25; 3]], Encoding::Srgb).unwrap();
    }
}

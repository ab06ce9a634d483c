//! Spectral images in OpenEXR: the layout of Fichet, Pacanowski & Wilkie,
//! *An OpenEXR Layout for Spectral Images*, JCGT 10(3), 2021.
//!
//! An emissive spectral image stores one f32 channel per wavelength, named
//! `S0.<wavelength>nm` with the decimal comma of the paper
//! (`S0.550,000000nm`: Stokes component 0, i.e. unpolarised radiance), and
//! the header attributes `spectralLayoutVersion = "1.0"` and
//! `emissiveUnits = "W.m^-2.sr^-1"`.  [`write`](fn@write) writes that; [`read`](fn@read) reads
//! it back (also a `.` as decimal point and the `Hz`-free wavelength units
//! nm, um, mm, m), ignoring other channels.  [`SpectralImage::to_linear_srgb`]
//! gives its colours (`prism color --image`).

use std::path::Path;

use exr::prelude::*;
use glam::DVec3;

use crate::colorimetry::Observer;
use crate::data;
use crate::models::rgb::colourspace;

/// A spectral image: `values[(y · width + x) · n + k]` is the radiance at
/// pixel (x, y) (top row first) and `wavelengths[k]` nm.
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralImage {
    pub width: usize,
    pub height: usize,
    pub wavelengths: Vec<f64>,
    pub values: Vec<f32>,
}

impl SpectralImage {
    /// Pixel (x, y)'s spectrum; None outside the image (or if `values`
    /// is shorter than the size says).
    pub fn pixel(&self, x: usize, y: usize) -> Option<&[f32]> {
        if x >= self.width || y >= self.height {
            return None;
        }
        let n = self.wavelengths.len();
        let i = (y * self.width + x) * n;
        self.values.get(i..i + n)
    }

    /// Every pixel's colour in linear sRGB: its spectrum integrated to XYZ
    /// with [`weights_for`] its wavelengths (so in the renderer's units:
    /// radiance relative to D65, Y = 1), then XYZ → linear sRGB.
    pub fn to_linear_srgb(&self) -> Vec<[f32; 3]> {
        let w = weights_for(&self.wavelengths);
        let m = colourspace("srgb")
            .expect("sRGB is built in")
            .matrix_xyz_to_rgb();
        let n = self.wavelengths.len();
        self.values
            .chunks_exact(n.max(1))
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
            .collect()
    }
}

/// The channel name of `nm`: `S0.550,000000nm`.
pub fn channel_name(nm: f64) -> String {
    format!("S0.{}nm", format!("{nm:.6}").replace('.', ","))
}

/// The wavelength (nm) an emissive channel name gives, or None for any
/// other channel.
pub fn parse_channel_name(name: &str) -> Option<f64> {
    let rest = name.strip_prefix("S0.")?;
    let (number, scale) = [("nm", 1.0), ("um", 1e3), ("mm", 1e6), ("m", 1e9)]
        .iter()
        .find_map(|(unit, scale)| rest.strip_suffix(unit).map(|n| (n, *scale)))?;
    let v: f64 = number.replace(',', ".").parse().ok()?;
    (v.is_finite() && v > 0.0).then_some(v * scale)
}

/// Write `image` as an emissive spectral EXR (f32, one channel per
/// wavelength).
pub fn write(path: &Path, image: &SpectralImage) -> std::result::Result<(), String> {
    let n = image.wavelengths.len();
    if n == 0 || image.values.len() != image.width * image.height * n {
        return Err(format!(
            "spectral image: {} values for {}×{} pixels × {n} wavelengths",
            image.values.len(),
            image.width,
            image.height
        ));
    }
    let mut names: Vec<String> = image.wavelengths.iter().map(|&l| channel_name(l)).collect();
    names.sort();
    names.dedup();
    if names.len() != n {
        return Err("spectral image: two wavelengths share a channel name".into());
    }
    let channels: SmallVec<[AnyChannel<FlatSamples>; 4]> = image
        .wavelengths
        .iter()
        .enumerate()
        .map(|(k, &l)| {
            let samples: Vec<f32> = image.values.iter().skip(k).step_by(n).copied().collect();
            AnyChannel::new(channel_name(l).as_str(), FlatSamples::F32(samples))
        })
        .collect();
    let mut attributes = LayerAttributes::default();
    attributes.other.insert(
        Text::from("spectralLayoutVersion"),
        AttributeValue::Text(Text::from("1.0")),
    );
    attributes.other.insert(
        Text::from("emissiveUnits"),
        AttributeValue::Text(Text::from("W.m^-2.sr^-1")),
    );
    let layer = Layer::new(
        (image.width, image.height),
        attributes,
        Encoding::FAST_LOSSLESS,
        AnyChannels::sort(channels),
    );
    Image::from_layer(layer)
        .write()
        .to_file(path)
        .map_err(|e| format!("{}: {e}", path.display()))
}

/// Read the emissive spectral channels of an EXR's first layer.
pub fn read(path: &Path) -> std::result::Result<SpectralImage, String> {
    let shown = path.display();
    let image = read_first_flat_layer_from_file(path).map_err(|e| format!("{shown}: {e}"))?;
    let layer = &image.layer_data;
    let (width, height) = (layer.size.width(), layer.size.height());
    let mut channels: Vec<(f64, &FlatSamples)> = layer
        .channel_data
        .list
        .iter()
        .filter_map(|c| parse_channel_name(&c.name.to_string()).map(|l| (l, &c.sample_data)))
        .collect();
    if channels.is_empty() {
        return Err(format!(
            "{shown}: no emissive spectral channels (expected names like S0.550,000000nm, Fichet et al. 2021)"
        ));
    }
    channels.sort_by(|a, b| a.0.total_cmp(&b.0));
    let n = channels.len();
    let mut values = vec![0.0f32; width * height * n];
    for (k, (_, samples)) in channels.iter().enumerate() {
        for (i, v) in samples.values_as_f32().enumerate() {
            values[i * n + k] = v;
        }
    }
    if let Some(v) = values.iter().find(|v| !v.is_finite()) {
        return Err(format!(
            "{shown}: a spectral value is {v}; values must be finite"
        ));
    }
    Ok(SpectralImage {
        width,
        height,
        wavelengths: channels.iter().map(|c| c.0).collect(),
        values,
    })
}

/// XYZ weights for samples at arbitrary increasing `wavelengths` (nm), in
/// the renderer's units: w_k = cmf(λ_k) Δλ_k / Σ_j D65(λ_j) ȳ(λ_j) Δλ_j
/// with Δλ_k half the distance between λ_k's neighbours (the full spacing
/// at the ends, 1 nm for a single sample), so that on the renderer's own
/// bins it equals [`crate::render::colour::SpectralContext::weights`].  CMFs and D65 linearly
/// interpolated, zero outside their tables.
pub fn weights_for(wavelengths: &[f64]) -> Vec<[f64; 3]> {
    let n = wavelengths.len();
    let cmfs = Observer::Cie1931.cmfs();
    let d65 = data::illuminant("D65").expect("D65 is built in");
    let (dl, dv) = (d65.wavelengths(), d65.values());
    let d65_at = |l: f64| {
        let i = dl.partition_point(|&x| x <= l);
        if i == 0 || i >= dl.len() {
            return if l == dl[dl.len() - 1] {
                dv[dv.len() - 1]
            } else {
                0.0
            };
        }
        let f = (l - dl[i - 1]) / (dl[i] - dl[i - 1]);
        dv[i - 1] * (1.0 - f) + dv[i] * f
    };
    let width = |k: usize| {
        if n == 1 {
            1.0
        } else if k == 0 {
            wavelengths[1] - wavelengths[0]
        } else if k == n - 1 {
            wavelengths[n - 1] - wavelengths[n - 2]
        } else {
            (wavelengths[k + 1] - wavelengths[k - 1]) / 2.0
        }
    };
    let raw: Vec<[f64; 3]> = (0..n)
        .map(|k| cmfs.linear_at(wavelengths[k]).map(|v| v * width(k)))
        .collect();
    let y: f64 = (0..n).map(|k| d65_at(wavelengths[k]) * raw[k][1]).sum();
    let y = if y > 0.0 { y } else { 1.0 };
    raw.iter().map(|w| w.map(|v| v / y)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn channel_names_follow_the_layout() {
        assert_eq!(channel_name(550.0), "S0.550,000000nm");
        assert_eq!(channel_name(386.25), "S0.386,250000nm");
        assert_eq!(parse_channel_name("S0.550,000000nm"), Some(550.0));
        assert_eq!(parse_channel_name("S0.0.55um"), Some(550.0));
        assert_eq!(parse_channel_name("R"), None);
        assert_eq!(parse_channel_name("S1.550,000000nm"), None);
        assert_eq!(parse_channel_name("S0.-3nm"), None);
    }

    #[test]
    fn write_then_read_is_exact() {
        let (w, h) = (5, 3);
        let wavelengths: Vec<f64> = (0..7).map(|k| 400.0 + 50.0 * k as f64).collect();
        let values: Vec<f32> = (0..w * h * 7)
            .map(|i| (i as f32 * 0.37).sin().abs())
            .collect();
        let image = SpectralImage {
            width: w,
            height: h,
            wavelengths,
            values,
        };
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("s.exr");
        write(&path, &image).unwrap();
        assert_eq!(read(&path).unwrap(), image);
        let bad = SpectralImage {
            values: vec![0.0; 3],
            ..image
        };
        assert!(write(&path, &bad).is_err());
    }

    #[test]
    fn pixels_outside_the_image_are_none() {
        let image = SpectralImage {
            width: 2,
            height: 1,
            wavelengths: vec![500.0, 600.0],
            values: vec![1.0, 2.0, 3.0, 4.0],
        };
        assert_eq!(image.pixel(1, 0), Some(&[3.0f32, 4.0][..]));
        assert_eq!(image.pixel(2, 0), None);
        assert_eq!(image.pixel(0, 1), None);
        let short = SpectralImage {
            values: vec![1.0],
            ..image
        };
        assert_eq!(short.pixel(1, 0), None);
    }
}

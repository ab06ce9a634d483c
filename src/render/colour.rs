//! Scene colours → channels: RGB for `rgb` mode, samples at the render's
//! wavelengths for `spectral` mode, and spectra → XYZ.
//!
//! Units: an emission is relative to D65 with luminance Y = 1 (the white of
//! linear sRGB (1, 1, 1)), integrated on the render's own wavelengths so
//! that D65 at scale 1 has Y = 1 exactly at any sample count:
//!
//! ```text
//! XYZ = Σ_k c(λ_k) · cmf(λ_k) · Δλ / Σ_k D65(λ_k) · ȳ(λ_k) · Δλ · Y_norm
//! ```
//!
//! with λ_k the centres of N equal bins over 380–780 nm.  RGB light colours
//! become D65 × an RGB reflectance from the chosen upsampling method (as
//! pbrt-v4's RGBIlluminantSpectrum), RGB material colours that reflectance.

use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::sync::{Arc, Mutex};

use super::scene::{ColourSpec, Upsampling};
use crate::colorimetry::Observer;
use crate::colorimetry::blackbody::sd_blackbody;
use crate::data;
use crate::models::rgb::{RgbColourspace, colourspace};
use crate::recovery::jakob2019::Jakob2019;
use crate::recovery::{Method, upsample};
use crate::spectra::io::NamedSpectrum;
use crate::spectra::{Extrapolation, Interpolation, SampledSpectrum, SpectralShape, read_csv};

/// Whether a colour is emitted (lights, emission, scene ambient,
/// background) or reflected (material ambient/diffuse/specular).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Role {
    Emission,
    Reflectance,
}

/// The wavelengths of a render and their XYZ weights.
#[derive(Debug)]
pub struct SpectralContext {
    pub shape: SpectralShape,
    /// cmf(λ_k) Δλ / Σ_k D65(λ_k) ȳ(λ_k) Δλ.
    pub weights: Vec<[f64; 3]>,
    /// D65 as tabulated: Y = 1 under `weights`.
    pub d65: Vec<f64>,
    upsampling: Upsampling,
    /// CSV files read so far, by path: a scene takes many columns of one
    /// file (a ColorChecker), which is read once.
    csv: Mutex<HashMap<PathBuf, Arc<Vec<NamedSpectrum>>>>,
}

fn to_err(what: &str, e: impl std::fmt::Display) -> String {
    format!("{what}: {e}")
}

impl SpectralContext {
    /// `n` bins over 380–780 nm.
    pub fn new(n: usize, upsampling: Upsampling) -> Result<Self, String> {
        let step = 400.0 / n as f64;
        let shape = SpectralShape::new(380.0 + step / 2.0, 780.0 - step / 2.0, step)
            .map_err(|e| to_err("wavelengths", e))?;
        let cmfs = Observer::Cie1931.cmfs();
        let raw: Vec<[f64; 3]> = (0..shape.len())
            .map(|k| cmfs.linear_at(shape.wavelength(k)).map(|v| v * step))
            .collect();
        let d65 = data::illuminant("D65")
            .and_then(|s| s.align(shape))
            .map_err(|e| to_err("D65", e))?;
        let y: f64 = d65.values().iter().zip(&raw).map(|(s, w)| s * w[1]).sum();
        // Normalised by D65's own Σ S ȳ Δλ, so D65 as tabulated has Y = 1.
        let weights = raw.iter().map(|w| w.map(|v| v / y)).collect();
        let d65 = d65.values().to_vec();
        Ok(SpectralContext {
            shape,
            weights,
            d65,
            upsampling,
            csv: Mutex::default(),
        })
    }

    /// XYZ of samples on this context's wavelengths.
    pub fn xyz(&self, samples: &[f64]) -> [f64; 3] {
        let mut xyz = [0.0; 3];
        for (v, w) in samples.iter().zip(&self.weights) {
            for c in 0..3 {
                xyz[c] += v * w[c];
            }
        }
        xyz
    }

    fn luminance(&self, samples: &[f64]) -> f64 {
        self.xyz(samples)[1]
    }

    fn upsample_reflectance(&self, rgb: [f64; 3]) -> Result<(Vec<f64>, f64), String> {
        let method = match self.upsampling {
            Upsampling::Jakob2019 => Method::Jakob2019,
            Upsampling::Mallett2019 => Method::Mallett2019,
            Upsampling::Smits1999 => Method::Smits1999,
        };
        let r = upsample(rgb, method, self.shape).map_err(|e| to_err("upsampling", e))?;
        Ok((r.spectrum.values().to_vec(), r.delta_e_2000))
    }

    /// The spectra of CSV file `path`, read once per context.
    fn read_csv(&self, path: &Path) -> Result<Arc<Vec<NamedSpectrum>>, String> {
        let mut cache = self.csv.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(s) = cache.get(path) {
            return Ok(s.clone());
        }
        let name = path.display().to_string();
        let file = std::fs::File::open(path).map_err(|e| to_err(&name, e))?;
        let spectra = Arc::new(read_csv(file).map_err(|e| to_err(&name, e))?);
        cache.insert(path.to_path_buf(), spectra.clone());
        Ok(spectra)
    }

    /// Samples of `spec` in `role`, with the upsampling round-trip ΔE2000
    /// of an RGB colour (0 for spectra).
    pub fn samples(
        &self,
        spec: &ColourSpec,
        role: Role,
        base: &Path,
    ) -> Result<(Vec<f64>, f64), String> {
        Ok(match spec {
            ColourSpec::Rgb(rgb) => match role {
                Role::Reflectance => self.upsample_reflectance(*rgb)?,
                Role::Emission => {
                    // RGB of any magnitude: D65 × scale × a reflectance.
                    let m = rgb.iter().fold(0.0f64, |m, v| m.max(*v));
                    if m <= 0.0 {
                        (vec![0.0; self.shape.len()], 0.0)
                    } else if self.upsampling == Upsampling::Jakob2019 {
                        let s = Jakob2019::srgb().recover_unbounded(*rgb);
                        let v = (0..self.shape.len())
                            .map(|k| self.d65[k] * s.eval(self.shape.wavelength(k)))
                            .collect();
                        (v, s.delta_e)
                    } else {
                        let (r, e) = self.upsample_reflectance(rgb.map(|v| v / m))?;
                        (r.iter().zip(&self.d65).map(|(r, d)| m * r * d).collect(), e)
                    }
                }
            },
            ColourSpec::Illuminant { name, scale } => {
                let s = data::illuminant(name)
                    .and_then(|s| s.align(self.shape))
                    .map_err(|e| to_err("illuminant", e))?;
                (self.normalised(s.values(), *scale)?, 0.0)
            }
            ColourSpec::Blackbody { kelvin, scale } => {
                let s = sd_blackbody(*kelvin, self.shape).map_err(|e| to_err("blackbody", e))?;
                (self.normalised(s.values(), *scale)?, 0.0)
            }
            ColourSpec::Csv {
                path,
                column,
                scale,
            } => {
                let full = base.join(path);
                let spectra = self.read_csv(&full)?;
                let chosen = match column {
                    Some(c) => spectra.iter().find(|s| &s.name == c).ok_or_else(|| {
                        let names: Vec<_> = spectra.iter().map(|s| s.name.as_str()).collect();
                        format!("{}: no column '{c}' (columns: {names:?})", full.display())
                    })?,
                    None => spectra
                        .first()
                        .ok_or_else(|| format!("{}: no spectra", full.display()))?,
                };
                (self.given(&chosen.spectrum, *scale)?, 0.0)
            }
            ColourSpec::Sampled {
                wavelengths,
                values,
                scale,
            } => {
                let s = SampledSpectrum::new(wavelengths.clone(), values.clone())
                    .map_err(|e| to_err("spectrum", e))?;
                (self.given(&s, *scale)?, 0.0)
            }
        })
    }

    fn normalised(&self, values: &[f64], scale: f64) -> Result<Vec<f64>, String> {
        let y = self.luminance(values);
        if !(y > 0.0 && y.is_finite()) {
            return Err(format!(
                "luminance {y} on the render's wavelengths: can't normalise"
            ));
        }
        Ok(values.iter().map(|v| v * scale / y).collect())
    }

    /// A given spectrum on the render's wavelengths: linear interpolation
    /// (no overshoot on spiky data; any number of samples ≥ 2), constant
    /// extrapolation.
    fn given(&self, s: &SampledSpectrum, scale: f64) -> Result<Vec<f64>, String> {
        let a = s
            .align_with(self.shape, Interpolation::Linear, Extrapolation::Constant)
            .map_err(|e| to_err("spectrum", e))?;
        Ok(a.values().iter().map(|v| v * scale).collect())
    }
}

/// `rgb` mode's colours: RGB as given; spectra through XYZ (reflectances
/// under D65 at Y = 1) to linear sRGB, on 81 bins (5 nm).
#[derive(Debug)]
pub struct RgbContext {
    spectral: SpectralContext,
    srgb: &'static RgbColourspace,
}

impl RgbContext {
    pub fn new() -> Result<Self, String> {
        Ok(RgbContext {
            spectral: SpectralContext::new(81, Upsampling::Jakob2019)?,
            srgb: srgb(),
        })
    }

    pub fn rgb(&self, spec: &ColourSpec, role: Role, base: &Path) -> Result<[f64; 3], String> {
        if let ColourSpec::Rgb(c) = spec {
            return Ok(*c);
        }
        let (mut s, _) = self.spectral.samples(spec, role, base)?;
        if role == Role::Reflectance {
            for (v, d) in s.iter_mut().zip(&self.spectral.d65) {
                *v *= d;
            }
        }
        Ok(self.srgb.xyz_to_rgb(self.spectral.xyz(&s)))
    }
}

/// sRGB (IEC 61966-2-1).
pub fn srgb() -> &'static RgbColourspace {
    colourspace("srgb").expect("sRGB is built in")
}

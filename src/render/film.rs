//! The film: pixel sinks that turn lit channels into a pixel (`Output`s:
//! clamped RGB, XYZ by wavelength or hoisted, a spectrum per pixel) and
//! the image they fill ([`Frame`], written by [`crate::io::image`]).

use std::path::Path;

use super::colour::SpectralContext;
use super::lighting::{LightFactors, Lighting, Material};
use super::scene::Mode;
use super::world::{Output, Shaded};
use crate::io::image::{self, Encoding};

/// A rendered image: per pixel, linear RGB (row-major, top row first):
/// `rgb` mode the clamped values a GL framebuffer holds; `spectral` mode
/// linear sRGB, unclamped.
#[derive(Debug, Clone)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    pub mode: Mode,
    pub pixels: Vec<[f32; 3]>,
}

/// A render with the notes it produced (e.g. RGB colours the upsampling
/// doesn't reproduce).
#[derive(Debug, Clone)]
pub struct Rendered {
    pub frame: Frame,
    pub warnings: Vec<String>,
    /// Materials whose diffuse + specular reflectance exceeds 1 on some
    /// channel or wavelength (each names the worst one): they reflect more
    /// than they receive.  Also among `warnings`; `prism render --strict`
    /// makes them errors.
    pub energy: Vec<String>,
}

pub(super) struct RgbOut;
impl Output for RgbOut {
    type C = [f64; 3];
    fn colour(
        &self,
        _id: usize,
        _back: bool,
        lighting: &Lighting<[f64; 3]>,
        material: &Material<[f64; 3]>,
        factors: &[LightFactors],
    ) -> [f64; 3] {
        let mut c = [0.0; 3];
        lighting.shade_into(material, factors, |i, v| c[i] = v.clamp(0.0, 1.0));
        c
    }
    /// Each lit colour clamped as the framebuffer would hold it, then
    /// weighted; the sum clamped again.
    fn deposit(&self, acc: &mut [f64], k: usize, v: f64, weight: f64) {
        acc[k] += weight * v.clamp(0.0, 1.0);
    }
    fn finish(&self, acc: [f64; 3]) -> [f64; 3] {
        acc.map(|v| v.clamp(0.0, 1.0))
    }
}

/// Spectral output: the per-wavelength channel loop folded into XYZ, or —
/// exact hoisting — the same sum regrouped.  XYZ is linear in every
/// spectral factor, so for spectra constant over a surface
///
/// ```text
/// XYZ = Σ_λ w(λ) [e + a_m a_s + Σ_i f_a,i a_m a_i + f_d,i d_m d_i + f_s,i s_m s_i]
///     = E + Σ_i f_a,i A_i + f_d,i D_i + f_s,i S_i
/// ```
///
/// with E = Σ w (e + a_m a_s), A_i = Σ w a_m a_i, … precomputed per material
/// and light: a few multiply-adds per light and pixel instead of three per
/// light and wavelength, and equal to the per-wavelength result to
/// rounding (tested).
pub(super) struct SpectralOut<'a> {
    ctx: &'a SpectralContext,
    /// Per material: front and back (E, per light [A, D, S]); None: the
    /// per-wavelength loop.
    hoisted: Option<Vec<[Hoisted; 2]>>,
}

struct Hoisted {
    base: [f64; 3],
    terms: Vec<[[f64; 3]; 3]>,
}

impl<'a> SpectralOut<'a> {
    pub(super) fn new(
        ctx: &'a SpectralContext,
        lightings: &[Lighting<Vec<f64>>],
        hoist: bool,
    ) -> Self {
        let xyz_of = |f: &dyn Fn(usize) -> f64| {
            let mut xyz = [0.0; 3];
            for (k, w) in ctx.weights.iter().enumerate() {
                let v = f(k);
                for c in 0..3 {
                    xyz[c] += v * w[c];
                }
            }
            xyz
        };
        let fold = |l: &Lighting<Vec<f64>>, m: &Material<Vec<f64>>| Hoisted {
            base: xyz_of(&|k| m.emission[k] + m.ambient[k] * l.model.ambient[k]),
            terms: l
                .lights
                .iter()
                .map(|light| {
                    [
                        xyz_of(&|k| m.ambient[k] * light.ambient[k]),
                        xyz_of(&|k| m.diffuse[k] * light.diffuse[k]),
                        xyz_of(&|k| m.specular[k] * light.specular[k]),
                    ]
                })
                .collect(),
        };
        SpectralOut {
            ctx,
            hoisted: hoist.then(|| {
                lightings
                    .iter()
                    .map(|l| [fold(l, &l.front), fold(l, &l.back)])
                    .collect()
            }),
        }
    }
}

impl Output for SpectralOut<'_> {
    type C = Vec<f64>;
    fn colour(
        &self,
        id: usize,
        back: bool,
        lighting: &Lighting<Vec<f64>>,
        material: &Material<Vec<f64>>,
        factors: &[LightFactors],
    ) -> [f64; 3] {
        if let Some(h) = &self.hoisted {
            let h = &h[id][back as usize];
            let mut xyz = h.base;
            for (t, f) in h.terms.iter().zip(factors) {
                for c in 0..3 {
                    xyz[c] += f.ambient * t[0][c] + f.diffuse * t[1][c] + f.specular * t[2][c];
                }
            }
            return xyz;
        }
        let w = &self.ctx.weights;
        let mut xyz = [0.0; 3];
        lighting.shade_into(material, factors, |i, v| {
            for c in 0..3 {
                xyz[c] += v * w[i][c];
            }
        });
        xyz
    }
    fn deposit(&self, acc: &mut [f64], k: usize, v: f64, weight: f64) {
        let w = &self.ctx.weights[k];
        for c in 0..3 {
            acc[c] += weight * v * w[c];
        }
    }
    fn finish(&self, acc: [f64; 3]) -> [f64; 3] {
        acc
    }
}

/// A spectral image's output: the accumulator is the pixel's spectrum,
/// one value per bin (emission units of [`super::colour`]).
pub(super) struct SpectrumOut;

impl Output for SpectrumOut {
    type C = Vec<f64>;
    /// Not a colour: a spectral image has no per-vertex shading.
    fn colour(
        &self,
        _id: usize,
        _back: bool,
        _lighting: &Lighting<Vec<f64>>,
        _material: &Material<Vec<f64>>,
        _factors: &[LightFactors],
    ) -> [f64; 3] {
        [f64::NAN; 3]
    }
    fn deposit(&self, acc: &mut [f64], k: usize, v: f64, weight: f64) {
        acc[k] += weight * v;
    }
    fn add_lit(&self, acc: &mut [f64], weight: f64, _id: usize, s: &Shaded<'_, Vec<f64>>) {
        s.lighting
            .shade_into(s.material, s.factors(), |k, v| acc[k] += weight * v);
    }
    fn finish(&self, acc: [f64; 3]) -> [f64; 3] {
        acc
    }
}

impl Frame {
    /// How 8-bit output encodes the pixels: `rgb` mode the clamped values
    /// as stored (a GL framebuffer's), `spectral` mode sRGB-encoded.
    pub fn encoding(&self) -> Encoding {
        if self.mode == Mode::Spectral {
            Encoding::Srgb
        } else {
            Encoding::Linear
        }
    }

    /// 8-bit RGB: `rgb` mode the clamped values as stored (a GL
    /// framebuffer's), `spectral` mode sRGB-encoded and clipped.
    pub fn to_rgb8(&self) -> Vec<u8> {
        image::to_rgb8(&self.pixels, self.encoding())
    }

    /// Write PNG (8-bit) or OpenEXR (linear f32) by the extension.
    pub fn write(&self, path: &Path) -> Result<(), String> {
        image::write(path, self.width, self.height, &self.pixels, self.encoding())
    }
}

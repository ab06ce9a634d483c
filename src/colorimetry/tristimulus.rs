//! Spectrum → CIE XYZ tristimulus values (CIE 15:2018 §7; ASTM E308-15).
//!
//! For a spectrum R(λ) under an illuminant S(λ) and observer x̄ȳz̄:
//!
//! ```text
//! X = k Σ R(λ) S(λ) x̄(λ) Δλ,   k = 100 / Σ S(λ) ȳ(λ) Δλ
//! ```
//!
//! (likewise Y, Z), so the perfect reflector has Y = 100.  A fixed k (e.g.
//! K_m = 683 lm/W for absolute photometric units) is honoured the way
//! colour-science honours it: the sum is divided by 100 as well, which with
//! illuminant E (S = 100) gives `X = k Σ R x̄ Δλ`.
//!
//! Two methods, the same two colour-science 0.4.7 offers:
//! - [`TristimulusMethod::Integration`]: align R and S to the 1 nm CMF grid
//!   (360–830 nm) and sum.
//! - [`TristimulusMethod::AstmE308`]: the ASTM E308-15 practice on its
//!   360–780 nm range: 1 and 5 nm data are summed at their own interval, 10 and
//!   20 nm data are weighted by ASTM E2022-11 factors (20 nm first
//!   interpolated to 10 nm per the practice).  Other intervals are errors.

use std::sync::OnceLock;

use rayon::prelude::*;

use super::astm_e308;
use super::cmfs::Observer;
use crate::data;
use crate::error::{Error, Result};
use crate::spectra::{Interpolation, SampledSpectrum, SpectralShape};

/// K_m, the maximum luminous efficacy of radiation for photopic vision, lm/W.
pub const KM: f64 = 683.0;

/// CIE XYZ tristimulus values.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Xyz {
    pub x: f64,
    pub y: f64,
    pub z: f64,
}

impl Xyz {
    /// `[X, Y, Z]`.
    pub fn to_array(self) -> [f64; 3] {
        [self.x, self.y, self.z]
    }

    /// From `[X, Y, Z]`.
    pub fn from_array(a: [f64; 3]) -> Self {
        Xyz {
            x: a[0],
            y: a[1],
            z: a[2],
        }
    }

    /// Every component times `f`.
    pub fn scaled(self, f: f64) -> Self {
        Xyz::from_array(self.to_array().map(|v| v * f))
    }

    /// `[X, Y, Z] / 100`: from the Y = 100 scale [`Tristimulus`] returns to
    /// the Y = 1 scale the colour models (`prism::models`) take.
    pub fn to_unit_scale(self) -> [f64; 3] {
        self.to_array().map(|v| v / 100.0)
    }
}

impl From<[f64; 3]> for Xyz {
    fn from(a: [f64; 3]) -> Self {
        Xyz::from_array(a)
    }
}

/// How the sum over wavelengths is formed.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum TristimulusMethod {
    /// Align to the 1 nm CMFs (360–830 nm) and sum.
    Integration,
    /// ASTM E308-15 (colour-science's default).
    #[default]
    AstmE308,
}

/// How to normalise: k chosen so the illuminant's Y is 100, or a given k.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Scale {
    Relative,
    Fixed(f64),
}

/// Spectrum → XYZ for one observer, illuminant and method, with everything
/// that doesn't depend on the spectrum computed once.
///
/// ```
/// use prism::colorimetry::{Observer, Tristimulus, TristimulusMethod};
/// let d65 = prism::data::illuminant("D65")?;
/// let patch = prism::data::colorchecker_patch("dark skin")?;
/// let t = Tristimulus::new(Observer::Cie1931, Some(d65), TristimulusMethod::AstmE308)?;
/// let xyz = t.xyz(patch)?;
/// assert!((xyz.y - 9.70279).abs() < 1e-5);
/// # Ok::<(), prism::Error>(())
/// ```
#[derive(Debug)]
pub struct Tristimulus {
    observer: Observer,
    method: TristimulusMethod,
    /// The illuminant aligned to the CMF grid (360–830 nm, 1 nm).
    illuminant: Vec<f64>,
    /// Unnormalised E2022 weights over 360–780 nm for 10 nm data (20 nm data
    /// are interpolated to 10 nm first, as the practice says).
    e2022_10nm: OnceLock<Vec<[f64; 3]>>,
}

impl Tristimulus {
    /// Prepare for `observer`, `illuminant` (None: CIE illuminant E, i.e. the
    /// spectrum is weighted by the CMFs alone) and `method`.
    pub fn new(
        observer: Observer,
        illuminant: Option<&SampledSpectrum>,
        method: TristimulusMethod,
    ) -> Result<Self> {
        let illuminant = illuminant.unwrap_or(data::illuminant("E")?);
        let aligned = illuminant.align(observer.cmfs().shape())?;
        Ok(Tristimulus {
            observer,
            method,
            illuminant: aligned.values().to_vec(),
            e2022_10nm: OnceLock::new(),
        })
    }

    /// The observer.
    pub fn observer(&self) -> Observer {
        self.observer
    }

    /// The method.
    pub fn method(&self) -> TristimulusMethod {
        self.method
    }

    /// XYZ with k = 100 / Σ S ȳ Δλ: Y = 100 for the perfect reflector.
    pub fn xyz(&self, sd: &SampledSpectrum) -> Result<Xyz> {
        self.compute(sd, Scale::Relative)
    }

    /// XYZ with a fixed k, colour-science's convention (the sum divided by 100).
    /// With no illuminant (E) and `k = KM` this is absolute: a spectrum in W/nm
    /// gives Y in lm; 1 W at 555 nm gives Y ≈ 683.
    pub fn xyz_with_k(&self, sd: &SampledSpectrum, k: f64) -> Result<Xyz> {
        check_k(k)?;
        self.compute(sd, Scale::Fixed(k))
    }

    /// Weights for many spectra sharing `wavelengths` and preferring
    /// `interpolation` (and constant extrapolation, the default): XYZ = W · R,
    /// equal to [`xyz`](Self::xyz) of each such spectrum.
    pub fn weights(&self, wavelengths: &[f64], interpolation: Interpolation) -> Result<XyzWeights> {
        let template = SampledSpectrum::new(wavelengths.to_vec(), vec![0.0; wavelengths.len()])?
            .with_interpolation(interpolation);
        self.weights_scaled(&template, Scale::Relative)
    }

    /// Weights for spectra on `template`'s wavelengths with its preferred
    /// interpolation and extrapolation (its values are ignored).
    pub fn weights_like(&self, template: &SampledSpectrum) -> Result<XyzWeights> {
        self.weights_scaled(template, Scale::Relative)
    }

    /// [`weights`](Self::weights) with a fixed k, as [`xyz_with_k`](Self::xyz_with_k).
    pub fn weights_with_k(
        &self,
        wavelengths: &[f64],
        interpolation: Interpolation,
        k: f64,
    ) -> Result<XyzWeights> {
        check_k(k)?;
        let template = SampledSpectrum::new(wavelengths.to_vec(), vec![0.0; wavelengths.len()])?
            .with_interpolation(interpolation);
        self.weights_scaled(&template, Scale::Fixed(k))
    }

    /// Alignment and every method are linear in the spectrum's values, so
    /// the weights are the response to each unit spectrum: one code path
    /// serves single spectra and batches alike.
    fn weights_scaled(&self, template: &SampledSpectrum, scale: Scale) -> Result<XyzWeights> {
        let wavelengths = template.wavelengths();
        let n = wavelengths.len();
        let mut w = [vec![0.0; n], vec![0.0; n], vec![0.0; n]];
        let mut unit = vec![0.0; n];
        for i in 0..n {
            unit.fill(0.0);
            unit[i] = 1.0;
            let sd = SampledSpectrum::new(wavelengths.to_vec(), unit.clone())?
                .with_interpolation(template.interpolation())
                .with_extrapolation(template.extrapolation());
            let xyz = self.compute(&sd, scale)?.to_array();
            for c in 0..3 {
                w[c][i] = xyz[c];
            }
        }
        Ok(XyzWeights {
            wavelengths: wavelengths.to_vec(),
            w,
        })
    }

    fn compute(&self, sd: &SampledSpectrum, scale: Scale) -> Result<Xyz> {
        let xyz = match self.method {
            TristimulusMethod::Integration => {
                let shape = self.observer.cmfs().shape();
                self.integrate(sd, shape, scale)
            }
            TristimulusMethod::AstmE308 => self.astm_e308(sd, scale),
        }?;
        if xyz.to_array().iter().any(|v| !v.is_finite()) {
            return Err(Error::Overflow {
                operation: "the tristimulus sum",
            });
        }
        Ok(xyz)
    }

    /// Rectangular sum on `grid` (a sub-grid of the CMF grid).
    fn integrate(&self, sd: &SampledSpectrum, grid: SpectralShape, scale: Scale) -> Result<Xyz> {
        let r = sd.align(grid)?;
        let cmfs = self.observer.cmfs();
        let offset = (grid.start() - cmfs.shape().start()).round() as usize;
        let stride = grid.interval().round() as usize;
        let idx = (0..grid.len()).map(|i| offset + i * stride);
        let (x, y, z) = (cmfs.x_bar(), cmfs.y_bar(), cmfs.z_bar());
        let dw = grid.interval();
        let mut sums = [0.0; 3];
        let mut norm = 0.0;
        for (j, i) in idx.enumerate() {
            let rs = r.values()[j] * self.illuminant[i];
            sums[0] += rs * x[i];
            sums[1] += rs * y[i];
            sums[2] += rs * z[i];
            norm += y[i] * self.illuminant[i];
        }
        let k = self.k(scale, norm * dw)?;
        let xyz = sums.map(|s| k * s * dw);
        Ok(Xyz::from_array(match scale {
            Scale::Relative => xyz,
            Scale::Fixed(_) => xyz.map(|v| v / 100.0),
        }))
    }

    fn k(&self, scale: Scale, luminance_sum: f64) -> Result<f64> {
        match scale {
            Scale::Fixed(k) => Ok(k),
            Scale::Relative if luminance_sum > 0.0 => Ok(100.0 / luminance_sum),
            Scale::Relative => Err(Error::ZeroNormalisation {
                what: "the illuminant's Σ S(λ) ȳ(λ) Δλ",
                value: luminance_sum,
            }),
        }
    }

    fn astm_e308(&self, sd: &SampledSpectrum, scale: Scale) -> Result<Xyz> {
        let shape = sd.shape().ok_or_else(|| Error::AstmE308Interval {
            got: "non-uniformly sampled data".into(),
        })?;
        let interval = shape.interval();
        let whole = interval.round();
        if (interval - whole).abs() > 1e-9 || ![1.0, 5.0, 10.0, 20.0].contains(&whole) {
            return Err(Error::AstmE308Interval {
                got: format!("{interval} nm"),
            });
        }
        let grid_step = if whole >= 10.0 { 10.0 } else { whole };
        let on_grid = |w: f64| ((w / grid_step) - (w / grid_step).round()).abs() < 1e-9;
        if !on_grid(shape.start()) || !on_grid(shape.end()) {
            return Err(Error::AstmE308Grid {
                interval: whole,
                grid: grid_step,
                start: shape.start(),
                end: shape.end(),
            });
        }
        let practice = SpectralShape::ASTM_E308;
        if whole < 10.0 {
            return self.integrate(sd, practice.with_interval(whole)?, scale);
        }
        // 10 and 20 nm: trim to the practice range, then weighting factors.
        let trimmed = sd.trim(practice.start(), practice.end())?;
        let (start, end) = trimmed.range();
        let values = if whole == 20.0 {
            if trimmed.len() < 3 {
                return Err(Error::AstmE308TooShort {
                    interval: 20.0,
                    needed: 3,
                    got: trimmed.len(),
                });
            }
            astm_e308::interpolate_20_to_10(trimmed.values())
        } else {
            trimmed.values().to_vec()
        };
        // 20 nm data are at 10 nm now; both use the 10 nm E2022 factors.
        let raw = self.e2022_10nm.get_or_init(|| {
            let cmfs = self.observer.cmfs();
            let n = practice.len();
            let comps = cmfs.components().map(|c| &c[..n]);
            astm_e308::weighting_factors(comps, &self.illuminant[..n], 10)
        });
        let band = 10.0;
        let first = ((start - practice.start()) / band).round() as usize;
        let last = ((end - practice.start()) / band).round() as usize;
        let w = astm_e308::fold_to_range(raw, first, last);
        let k = self.k(scale, raw.iter().map(|w| w[1]).sum())?;
        let mut sums = [0.0; 3];
        for (wi, v) in w.iter().zip(&values) {
            for c in 0..3 {
                sums[c] += wi[c] * v;
            }
        }
        let xyz = sums.map(|s| s * k);
        Ok(Xyz::from_array(match scale {
            Scale::Relative => xyz,
            Scale::Fixed(_) => xyz.map(|v| v / 100.0),
        }))
    }
}

fn check_k(k: f64) -> Result<()> {
    if k.is_finite() {
        Ok(())
    } else {
        Err(Error::OutOfDomain {
            what: "k",
            expected: "a finite number",
            value: k,
        })
    }
}

/// Precomputed weights for spectra sharing one set of wavelengths:
/// `X = Σ_i W_x[i] R[i]` (likewise Y, Z).
#[derive(Debug, Clone, PartialEq)]
pub struct XyzWeights {
    wavelengths: Vec<f64>,
    w: [Vec<f64>; 3],
}

impl XyzWeights {
    /// The wavelengths the weights apply to.
    pub fn wavelengths(&self) -> &[f64] {
        &self.wavelengths
    }

    /// W_x (0), W_y (1) or W_z (2); `None` for any other index.
    pub fn component(&self, i: usize) -> Option<&[f64]> {
        self.w.get(i).map(Vec::as_slice)
    }

    /// [W_x, W_y, W_z].
    pub fn components(&self) -> [&[f64]; 3] {
        self.w.each_ref().map(Vec::as_slice)
    }

    /// Number of bands.
    pub fn bands(&self) -> usize {
        self.wavelengths.len()
    }

    /// XYZ of one spectrum given as values on [`wavelengths`](Self::wavelengths).
    pub fn apply<T: SpectralValue>(&self, values: &[T]) -> Result<Xyz> {
        if values.len() != self.bands() {
            return Err(Error::BatchLength {
                len: values.len(),
                bands: self.bands(),
            });
        }
        Ok(Xyz::from_array(self.dot(values)))
    }

    /// XYZ of `values.len() / bands` spectra stored one after another
    /// (row-major), in parallel with rayon.  Values may be `f64` or `f32`
    /// (half the memory traffic for large batches; sums are always `f64`).
    pub fn apply_batch<T: SpectralValue>(&self, values: &[T]) -> Result<Vec<Xyz>> {
        let mut out = vec![Xyz::default(); values.len() / self.bands().max(1)];
        self.apply_batch_into(values, &mut out)?;
        Ok(out)
    }

    /// [`apply_batch`](Self::apply_batch) into a caller's buffer.
    pub fn apply_batch_into<T: SpectralValue>(&self, values: &[T], out: &mut [Xyz]) -> Result<()> {
        let n = self.bands();
        if n == 0 || !values.len().is_multiple_of(n) || values.len() / n != out.len() {
            return Err(Error::BatchLength {
                len: values.len(),
                bands: n,
            });
        }
        const BLOCK: usize = 1024;
        out.par_chunks_mut(BLOCK)
            .zip(values.par_chunks(BLOCK * n))
            .for_each(|(o, v)| apply_block(&self.w, n, v, o));
        Ok(())
    }

    fn dot<T: SpectralValue>(&self, r: &[T]) -> [f64; 3] {
        dot(&self.w, r)
    }
}

/// One block of a batch, compiled for AVX-512, AVX2 and the SSE2 baseline and
/// chosen at run time for this CPU (multiversion): the same plain code, wider
/// lanes.  No FMA contraction, so every level rounds alike.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl", "x86_64+avx2+avx"))]
fn apply_block<T: SpectralValue>(w: &[Vec<f64>; 3], n: usize, values: &[T], out: &mut [Xyz]) {
    for (xyz, r) in out.iter_mut().zip(values.chunks_exact(n)) {
        *xyz = Xyz::from_array(dot(w, r));
    }
}

/// Three dot products with eight independent accumulators each, written
/// over `chunks_exact` so there are no bounds checks and the compiler
/// vectorises the lanes (the order of summation differs from a plain loop by
/// rounding only).
#[inline(always)]
fn dot<T: SpectralValue>(w3: &[Vec<f64>; 3], r: &[T]) -> [f64; 3] {
    const L: usize = 8;
    let mut acc = [[0.0f64; L]; 3];
    let chunks = r.chunks_exact(L);
    let tail = chunks.remainder();
    for (c, w) in w3.iter().enumerate() {
        for (rv, wv) in chunks.clone().zip(w.chunks_exact(L)) {
            for l in 0..L {
                acc[c][l] += rv[l].to_f64() * wv[l];
            }
        }
    }
    let n = r.len() - tail.len();
    let mut out = acc.map(|a| a.iter().sum::<f64>());
    for (c, w) in w3.iter().enumerate() {
        out[c] += tail
            .iter()
            .zip(&w[n..])
            .map(|(a, b)| a.to_f64() * b)
            .sum::<f64>();
    }
    out
}

/// A sample value a batch may be stored as: `f64`, or `f32` to halve the
/// memory a large batch streams through.
pub trait SpectralValue: Copy + Send + Sync {
    /// The value as `f64`, in which every sum is formed.
    fn to_f64(self) -> f64;
}

impl SpectralValue for f64 {
    #[inline]
    fn to_f64(self) -> f64 {
        self
    }
}

impl SpectralValue for f32 {
    #[inline]
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
}

/// XYZ of a reflectance / transmittance under `illuminant` (Y = 100 for the
/// perfect reflector).
pub fn reflective_xyz(
    sd: &SampledSpectrum,
    illuminant: &SampledSpectrum,
    observer: Observer,
    method: TristimulusMethod,
) -> Result<Xyz> {
    Tristimulus::new(observer, Some(illuminant), method)?.xyz(sd)
}

/// Relative XYZ of a light source, scaled so that Y = 100.
pub fn emissive_xyz_relative(
    sd: &SampledSpectrum,
    observer: Observer,
    method: TristimulusMethod,
) -> Result<Xyz> {
    let xyz = Tristimulus::new(observer, None, method)?.xyz(sd)?;
    if xyz.y.is_nan() || xyz.y <= 0.0 {
        return Err(Error::ZeroNormalisation {
            what: "the source's luminance Y",
            value: xyz.y,
        });
    }
    // Ratios first: 100 / Y alone overflows for a tiny (but positive) Y.
    Ok(Xyz {
        x: xyz.x / xyz.y * 100.0,
        y: 100.0,
        z: xyz.z / xyz.y * 100.0,
    })
}

/// Absolute XYZ of a light source, `X = K_m Σ S(λ) x̄(λ) Δλ` with K_m = 683 lm/W:
/// spectral radiance in W/(sr·m²·nm) gives cd/m², spectral flux in W/nm gives lm.
pub fn emissive_xyz_absolute(
    sd: &SampledSpectrum,
    observer: Observer,
    method: TristimulusMethod,
) -> Result<Xyz> {
    Tristimulus::new(observer, None, method)?.xyz_with_k(sd, KM)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weights_by_index_and_all_three() {
        let t = Tristimulus::new(Observer::Cie1931, None, TristimulusMethod::Integration).unwrap();
        let wavelengths: Vec<f64> = (0..31).map(|i| 400.0 + 10.0 * i as f64).collect();
        let w = t.weights(&wavelengths, Interpolation::Auto).unwrap();
        let all = w.components();
        assert_eq!(w.component(1), Some(all[1]));
        assert_eq!(all[2].len(), 31);
        assert_eq!(w.component(3), None);
        assert_eq!(w.component(usize::MAX), None);
    }
}

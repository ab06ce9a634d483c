//! Jakob & Hanika (2019): RGB → reflectance as the sigmoid of a quadratic.
//!
//! W. Jakob and J. Hanika, *A Low-Dimensional Function Space for Efficient
//! Spectral Upsampling*, Computer Graphics Forum 38(2), 147–155 (2019).
//!
//! ```text
//! R(λ) = S(c₀ λ² + c₁ λ + c₂),   S(x) = ½ + x / (2 √(1 + x²))
//! ```
//!
//! R is in (0, 1) for every finite x, so every result is a valid reflectance.
//! The three coefficients of a colour are found by Gauss-Newton in CIELAB
//! ([`Fitter::fit`]); for speed they are precomputed on a 3-D table over RGB
//! ([`Table`], built by [`build_table`]), which a lookup interpolates
//! tricubically ([`Table::lookup`]: cubic Hermite with the fit's exact
//! tangents, on q √z, q the quadratic's values at three wavelengths, from
//! the cell's 8 corners; see there).  As in the paper (and pbrt-v4's
//! `rgb2spec_opt`), the table is split by the largest channel: for each of
//! R, G, B a cube indexed by (the largest value z, the next channel / z, the
//! one after / z), the nodes crowding towards black and the brightest
//! colours ([`z_scale`]) and towards the cube's faces ([`xy_scale`]), where
//! the coefficients change fastest.

//! # Conventions
//!
//! * **Linear RGB.** Table and fit take *linear* RGB of the colourspace (no
//!   transfer function); decode first with the colourspace's
//!   [`TransferFunction`](crate::models::rgb::TransferFunction).
//! * **Wavelength normalisation.** The optimiser works on t = (λ − 360) / 470
//!   ∈ [0, 1] (the CIE 1931 CMF range, as pbrt); the table stores those
//!   normalised coefficients as f32, and [`Coefficients`] carries the
//!   dimensional ones (λ in nm, f64), the form pbrt and colour-science use.
//! * **Integration.** The spectrum's XYZ is the rectangular sum on the 1 nm
//!   grid 360–830 nm under the colourspace's illuminant aligned to it, with
//!   k so that the perfect reflector has Y = 1: exactly
//!   [`Tristimulus`](crate::colorimetry::Tristimulus) with
//!   [`TristimulusMethod::Integration`](crate::colorimetry::TristimulusMethod)
//!   (divided by 100).
//! * **Round-trip error.** The target's CIELAB is taken relative to the
//!   colourspace's white (RGB = 1, 1, 1 through its matrix), the spectrum's
//!   relative to the illuminant's white (the perfect reflector) — i.e. the
//!   XYZ-scaling adaptation from one white to the other.  The two whites
//!   differ slightly (sRGB's published matrix gives Z = 1.0890, the D65
//!   spectrum under the 1931 observer Z = 1.08883); without this, RGB
//!   (1, 1, 1) would be unreachable by ΔE00 ≈ 0.013, an artefact of the
//!   rounded matrix rather than of the method.  The error reported
//!   everywhere is ΔE2000 ([`delta_e_cie2000`]) between the two.
//!
//! # Failure, made visible
//!
//! A reflectance can't reach colours outside the object-colour solid of the
//! illuminant (e.g. BT.2020's green expressed in sRGB, negative components,
//! components > 1).  colour-science silently returns its best fit there.
//! prism returns every result together with its round-trip ΔE2000
//! ([`Recovery`], [`Fit`]); the `_bounded` variants return
//! [`Error::OutOfDomain`] when it exceeds the caller's bound.  No input
//! panics or produces NaN: non-finite RGB gives ΔE = ∞ (and an error from
//! the bounded variants).

use std::sync::OnceLock;

use rayon::prelude::*;

use super::round_trip::check_rgb;
use crate::colorimetry::Observer;
use crate::data;
use crate::difference::{ParametricFactors, delta_e_cie2000};
use crate::error::{Error, Result};
use crate::models::cie_lab::xyz_to_lab;
use crate::models::rgb::RgbColourspace;
use crate::spectra::{SampledSpectrum, SpectralShape};

/// Shortest wavelength of the normalised range, nm (t = 0).
pub const LAMBDA_MIN: f64 = 360.0;
/// Longest wavelength of the normalised range, nm (t = 1).
pub const LAMBDA_MAX: f64 = 830.0;
/// The table resolution of the paper, of pbrt-v4 and of the committed table.
pub const RESOLUTION: usize = 64;

/// Largest |normalised coefficient| the optimiser allows.  Colours on the
/// boundary of the object-colour solid need ever sharper sigmoids, and dark
/// colours |c| ∝ 1/√z (≈ 1e4 at z ≈ 2e-6 for saturated ones: a cap of 1e4
/// left the darkest table nodes unconverged); beyond 1e6 the spectrum is a
/// box function to within f64 anyway.
pub const MAX_COEFFICIENT: f64 = 1.0e6;

/// |x| beyond which S(x) is 0 or 1 in f64 (S(1e10) = 1 − 2.5e-21).  Clamping
/// keeps x² finite, so S never returns NaN for an infinite argument.
const X_CLAMP: f64 = 1.0e10;

/// The sigmoid S(x) = ½ + x / (2 √(1 + x²)), in (0, 1) (0 and 1 for ±∞);
/// NaN only for NaN.
#[inline(always)]
pub fn sigmoid(x: f64) -> f64 {
    let x = x.clamp(-X_CLAMP, X_CLAMP);
    0.5 + 0.5 * x / (1.0 + x * x).sqrt()
}

/// dS/dx = 1 / (2 (1 + x²)^{3/2}).
#[inline(always)]
fn sigmoid_derivative(x: f64) -> f64 {
    let x = x.clamp(-X_CLAMP, X_CLAMP);
    let q = 1.0 + x * x;
    0.5 / (q * q.sqrt())
}

/// The three coefficients of R(λ) = S(c₀ λ² + c₁ λ + c₂), λ in nm.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Coefficients {
    pub c0: f64,
    pub c1: f64,
    pub c2: f64,
}

impl Coefficients {
    /// From dimensional coefficients (λ in nm), the form pbrt-v4's tables
    /// and colour-science's `sd_Jakob2019` use.
    pub const fn new(c0: f64, c1: f64, c2: f64) -> Self {
        Coefficients { c0, c1, c2 }
    }

    /// The flat reflectance `r` (clamped to [0, 1]; 0 and 1 become ∓1e8,
    /// i.e. R = 0 or 1 to f64 precision).
    pub fn constant(r: f64) -> Self {
        let r = if r.is_nan() { 0.0 } else { r.clamp(0.0, 1.0) };
        let c = ((r - 0.5) / (r * (1.0 - r)).sqrt()).clamp(-1.0e8, 1.0e8);
        Coefficients::new(0.0, 0.0, c)
    }

    /// From coefficients on the normalised wavelength t = (λ − 360) / 470:
    /// `a t² + b t + c`.
    pub fn from_normalised([a, b, c]: [f64; 3]) -> Self {
        let s = 1.0 / (LAMBDA_MAX - LAMBDA_MIN);
        let l0 = LAMBDA_MIN;
        Coefficients {
            c0: a * s * s,
            c1: b * s - 2.0 * a * l0 * s * s,
            c2: a * (l0 * s) * (l0 * s) - b * l0 * s + c,
        }
    }

    /// The coefficients on the normalised wavelength t = (λ − 360) / 470.
    pub fn normalised(&self) -> [f64; 3] {
        let span = LAMBDA_MAX - LAMBDA_MIN;
        let l0 = LAMBDA_MIN;
        [
            self.c0 * span * span,
            (2.0 * self.c0 * l0 + self.c1) * span,
            (self.c0 * l0 + self.c1) * l0 + self.c2,
        ]
    }

    /// `[c0, c1, c2]`.
    pub fn to_array(self) -> [f64; 3] {
        [self.c0, self.c1, self.c2]
    }

    /// R at `wavelength_nm`.
    #[inline(always)]
    pub fn eval(&self, wavelength_nm: f64) -> f64 {
        sigmoid((self.c0 * wavelength_nm + self.c1) * wavelength_nm + self.c2)
    }

    /// R at each of `wavelengths` (nm) into `out` (the shorter length wins).
    /// The per-texel path: no allocation, vectorised by the compiler.
    #[inline]
    pub fn eval_into(&self, wavelengths: &[f64], out: &mut [f64]) {
        eval_kernel(self.to_array(), wavelengths, out);
    }

    /// [`eval_into`](Self::eval_into) in f32 (twice the SIMD width); the
    /// polynomial is formed in normalised t, where f32 loses nothing.
    #[inline]
    pub fn eval_into_f32(&self, wavelengths: &[f32], out: &mut [f32]) {
        eval_kernel_f32(self.normalised().map(|v| v as f32), wavelengths, out);
    }

    /// The reflectance at `wavelengths` (nm), as a spectrum.
    pub fn spectrum_at(&self, wavelengths: &[f64]) -> Result<SampledSpectrum> {
        let mut values = vec![0.0; wavelengths.len()];
        self.eval_into(wavelengths, &mut values);
        SampledSpectrum::new(wavelengths.to_vec(), values)
    }

    /// The reflectance on `shape`.
    pub fn spectrum(&self, shape: SpectralShape) -> Result<SampledSpectrum> {
        SampledSpectrum::from_fn(shape, |l| self.eval(l))
    }

    fn is_finite(&self) -> bool {
        self.c0.is_finite() && self.c1.is_finite() && self.c2.is_finite()
    }
}

/// The sigmoid over many wavelengths, compiled for AVX-512 / AVX2 too and
/// chosen at run time (multiversion), as the tristimulus batch kernel.
#[multiversion::multiversion(targets("x86_64+avx512f+avx512vl", "x86_64+avx2+avx+fma"))]
fn eval_kernel(c: [f64; 3], wavelengths: &[f64], out: &mut [f64]) {
    let [c0, c1, c2] = c;
    for (o, &l) in out.iter_mut().zip(wavelengths) {
        let x = ((c0 * l + c1) * l + c2).clamp(-X_CLAMP, X_CLAMP);
        *o = 0.5 + 0.5 * x / (1.0 + x * x).sqrt();
    }
}

/// f32 kernel on normalised coefficients, wavelengths in nm.
fn eval_kernel_f32(c: [f32; 3], wavelengths: &[f32], out: &mut [f32]) {
    let inv = (1.0 / (LAMBDA_MAX - LAMBDA_MIN)) as f32;
    let l0 = LAMBDA_MIN as f32;
    let mut t = [0.0f32; 64];
    for (w, o) in wavelengths.chunks(64).zip(out.chunks_mut(64)) {
        for (t, &l) in t.iter_mut().zip(w) {
            *t = (l - l0) * inv;
        }
        eval_normalised_f32(c, &t[..w.len()], o);
    }
}

/// The wavelengths `nm` as the table's normalised t = (λ − 360) / 470,
/// the input of [`eval_normalised_f32`] (compute once per wavelength set).
pub fn normalised_wavelengths(nm: &[f32]) -> Vec<f32> {
    let inv = (1.0 / (LAMBDA_MAX - LAMBDA_MIN)) as f32;
    nm.iter().map(|&l| (l - LAMBDA_MIN as f32) * inv).collect()
}

/// R = S(a t² + b t + c) at each normalised wavelength `t` into `out` (the
/// shorter length wins): the per-texel evaluation, with
/// [`Table::lookup_f32`].  AVX2 + FMA when present (8 wavelengths a step,
/// the scalar reference's formula with IEEE square root and division),
/// else the scalar reference [`eval_normalised_f32_scalar`];
/// `PRISM_SIMD=scalar` forces it.
#[inline]
pub fn eval_normalised_f32(c: [f32; 3], t: &[f32], out: &mut [f32]) {
    #[cfg(target_arch = "x86_64")]
    if use_avx2() {
        // SAFETY: AVX2 and FMA are present (checked).
        return unsafe { eval_normalised_avx2(c, t, out) };
    }
    eval_normalised_f32_scalar(c, t, out)
}

/// The scalar reference of [`eval_normalised_f32`].
///
/// In the form S(x) = h for x < 0, 1 − h for x ≥ 0, h = ½ / (q + |x| √q),
/// q = 1 + x² — the same function as ½ + x / (2 √q), without its
/// cancellation: f32 keeps the tails' (dark colours') relative precision.
pub fn eval_normalised_f32_scalar(c: [f32; 3], t: &[f32], out: &mut [f32]) {
    let [a, b, c] = c;
    for (o, &t) in out.iter_mut().zip(t) {
        let x = ((a * t + b) * t + c).clamp(-1.0e10, 1.0e10);
        let q = 1.0 + x * x;
        let h = 0.5 / (q + x.abs() * q.sqrt());
        *o = if x < 0.0 { h } else { 1.0 - h };
    }
}

/// [`eval_normalised_f32_scalar`] on AVX2 + FMA, 8 wavelengths a step.
/// √ and ÷ are the exact instructions, not estimates refined by Newton
/// steps: fewer instructions and registers (no constants spilled), and at
/// one division per 8 wavelengths the divider keeps up — measured 15–20 ns
/// per RGB faster at 32 wavelengths on this machine.
///
/// # Safety
/// The CPU must support AVX2 and FMA.
#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
#[inline]
unsafe fn eval_normalised_avx2(c: [f32; 3], t: &[f32], out: &mut [f32]) {
    use std::arch::x86_64::*;
    let n = t.len().min(out.len());
    let (a, b, cc) = (
        _mm256_set1_ps(c[0]),
        _mm256_set1_ps(c[1]),
        _mm256_set1_ps(c[2]),
    );
    let (big, half, one) = (
        _mm256_set1_ps(1.0e10),
        _mm256_set1_ps(0.5),
        _mm256_set1_ps(1.0),
    );
    let sign = _mm256_set1_ps(-0.0);
    let mut i = 0;
    while i + 8 <= n {
        // SAFETY: i + 8 ≤ n ≤ both lengths.
        let tv = unsafe { _mm256_loadu_ps(t.as_ptr().add(i)) };
        let x = _mm256_fmadd_ps(_mm256_fmadd_ps(a, tv, b), tv, cc);
        // |x| clamped (x² stays finite); the sign picks h or 1 − h.
        let ax = _mm256_min_ps(_mm256_andnot_ps(sign, x), big);
        let q = _mm256_fmadd_ps(ax, ax, one);
        // h = ½ / (q + |x| √q), by the exact square root and division.
        let h = _mm256_div_ps(half, _mm256_fmadd_ps(ax, _mm256_sqrt_ps(q), q));
        // blendv selects by the sign bit: h where x < 0 (or −0, where
        // h = 1 − h = ½).
        let y = _mm256_blendv_ps(_mm256_sub_ps(one, h), h, x);
        // SAFETY: as the load.
        unsafe { _mm256_storeu_ps(out.as_mut_ptr().add(i), y) };
        i += 8;
    }
    eval_normalised_f32_scalar(c, &t[i..n], &mut out[i..n]);
}

/// R(λ) = S(c₀ λ² + c₁ λ + c₂) at `wavelength_nm`.
#[inline(always)]
pub fn eval(coefficients: &Coefficients, wavelength_nm: f64) -> f64 {
    coefficients.eval(wavelength_nm)
}

/// Coefficients with their round-trip error: ΔE2000 between the target RGB's
/// colour and the colour of the sigmoid spectrum (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Fit {
    pub coefficients: Coefficients,
    /// Round-trip ΔE2000; ∞ for non-finite RGB.
    pub delta_e: f64,
}

/// The illuminant spectrum of a colourspace's white, by its whitepoint name:
/// D65, D50, D60 for ACES (its white is "approximately D60"), else any
/// built-in illuminant of that name.
pub fn colourspace_illuminant(colourspace: &RgbColourspace) -> Result<&'static SampledSpectrum> {
    let name = colourspace.whitepoint_name();
    let name = if name.eq_ignore_ascii_case("ACES") {
        "D60"
    } else {
        name
    };
    data::illuminant(name)
}

/// Everything the optimiser and the round-trip error need for one
/// colourspace and illuminant, computed once: the CIE 1931 weights on the
/// 1 nm grid, both whites, the RGB → XYZ matrix.
#[derive(Debug, Clone)]
pub struct Fitter {
    /// Normalised wavelengths t of the 1 nm grid 360–830 nm.
    t: Vec<f64>,
    /// S(λ) x̄ȳz̄(λ) Δλ / Σ S ȳ Δλ on the grid.
    w: Vec<[f64; 3]>,
    /// XYZ of the perfect reflector (Y = 1).
    white_spectral: [f64; 3],
    /// XYZ of RGB (1, 1, 1).
    white_target: [f64; 3],
    rgb_to_xyz: [[f64; 3]; 3],
}

/// One iterate of [`Fitter::solve`]: coefficients, Jacobian, residual, cost.
struct Iterate {
    n: [f64; 3],
    jac: [[f64; 3]; 3],
    r: [f64; 3],
    cost: f64,
}

/// Stop when ΔE76 (the Lab distance minimised) is below this.
const CONVERGED: f64 = 1.0e-10;
const MAX_ITERATIONS: usize = 200;

impl Fitter {
    /// For `colourspace` under its own white's illuminant
    /// ([`colourspace_illuminant`]).
    pub fn new(colourspace: &RgbColourspace) -> Result<Self> {
        Fitter::with_illuminant(colourspace, colourspace_illuminant(colourspace)?)
    }

    /// For `colourspace` under `illuminant` (aligned to the 1 nm CMF grid
    /// with its preferred interpolation, as `Tristimulus` aligns it).
    pub fn with_illuminant(
        colourspace: &RgbColourspace,
        illuminant: &SampledSpectrum,
    ) -> Result<Self> {
        let cmfs = Observer::Cie1931.cmfs();
        let shape = cmfs.shape();
        let s = illuminant.align(shape)?;
        let s = s.values();
        let (x, y, z) = (cmfs.x_bar(), cmfs.y_bar(), cmfs.z_bar());
        let norm: f64 = (0..shape.len()).map(|i| s[i] * y[i]).sum();
        if !(norm > 0.0 && norm.is_finite()) {
            return Err(Error::ZeroNormalisation {
                what: "the illuminant's Σ S(λ) ȳ(λ) Δλ",
                value: norm,
            });
        }
        let k = 1.0 / norm;
        let w: Vec<[f64; 3]> = (0..shape.len())
            .map(|i| [k * s[i] * x[i], k * s[i] * y[i], k * s[i] * z[i]])
            .collect();
        let t = (0..shape.len())
            .map(|i| (shape.wavelength(i) - LAMBDA_MIN) / (LAMBDA_MAX - LAMBDA_MIN))
            .collect();
        let mut white_spectral = [0.0; 3];
        for wi in &w {
            for c in 0..3 {
                white_spectral[c] += wi[c];
            }
        }
        let m = colourspace
            .matrix_rgb_to_xyz()
            .transpose()
            .to_cols_array_2d();
        let white_target = [0, 1, 2].map(|r| m[r][0] + m[r][1] + m[r][2]);
        Ok(Fitter {
            t,
            w,
            white_spectral,
            white_target,
            rgb_to_xyz: m,
        })
    }

    /// The target's XYZ: the colourspace matrix times linear `rgb`.
    pub fn target_xyz(&self, rgb: [f64; 3]) -> [f64; 3] {
        let m = &self.rgb_to_xyz;
        [0, 1, 2].map(|r| m[r][0] * rgb[0] + m[r][1] * rgb[1] + m[r][2] * rgb[2])
    }

    /// The target's CIELAB, relative to the colourspace's white.
    pub fn target_lab(&self, rgb: [f64; 3]) -> [f64; 3] {
        xyz_to_lab(self.target_xyz(rgb), self.white_target)
    }

    /// XYZ of the sigmoid spectrum (Y = 1 for the perfect reflector).
    pub fn xyz(&self, coefficients: &Coefficients) -> [f64; 3] {
        let [a, b, c] = coefficients.normalised();
        let mut sum = [0.0; 3];
        for (t, w) in self.t.iter().zip(&self.w) {
            let r = sigmoid((a * t + b) * t + c);
            sum[0] += r * w[0];
            sum[1] += r * w[1];
            sum[2] += r * w[2];
        }
        sum
    }

    /// CIELAB of the sigmoid spectrum, relative to the illuminant's white.
    pub fn lab(&self, coefficients: &Coefficients) -> [f64; 3] {
        xyz_to_lab(self.xyz(coefficients), self.white_spectral)
    }

    /// XYZ of the illuminant's white (the perfect reflector), Y = 1.
    pub fn white_spectral(&self) -> [f64; 3] {
        self.white_spectral
    }

    /// XYZ of RGB (1, 1, 1).
    pub fn white_target(&self) -> [f64; 3] {
        self.white_target
    }

    /// Round-trip ΔE2000 of `coefficients` against linear `rgb`; ∞ when
    /// either colour is not finite.
    pub fn delta_e(&self, coefficients: &Coefficients, rgb: [f64; 3]) -> f64 {
        self.delta_e_scaled(coefficients, 1.0, rgb)
    }

    /// Round-trip ΔE2000 of `scale` · R(λ) against `rgb`.
    pub fn delta_e_scaled(&self, coefficients: &Coefficients, scale: f64, rgb: [f64; 3]) -> f64 {
        let target = self.target_lab(rgb);
        let xyz = self.xyz(coefficients).map(|v| v * scale);
        let lab = xyz_to_lab(xyz, self.white_spectral);
        finite_delta_e(target, lab)
    }

    /// Lab of the spectrum and its Jacobian d Lab / d (a, b, c) (normalised).
    fn lab_and_jacobian(&self, n: [f64; 3]) -> ([f64; 3], [[f64; 3]; 3]) {
        let [a, b, c] = n;
        let mut xyz = [0.0; 3];
        // d XYZ / d (a, b, c): row = XYZ component, column = coefficient.
        let mut d = [[0.0; 3]; 3];
        for (&t, w) in self.t.iter().zip(&self.w) {
            let x = (a * t + b) * t + c;
            let r = sigmoid(x);
            let dr = sigmoid_derivative(x);
            let g = [dr * t * t, dr * t, dr];
            for k in 0..3 {
                xyz[k] += r * w[k];
                for j in 0..3 {
                    d[k][j] += g[j] * w[k];
                }
            }
        }
        let wn = self.white_spectral;
        let mut f = [0.0; 3];
        let mut df = [[0.0; 3]; 3];
        for k in 0..3 {
            let (v, dv) = lab_f_and_derivative(xyz[k] / wn[k]);
            f[k] = v;
            for j in 0..3 {
                df[k][j] = dv * d[k][j] / wn[k];
            }
        }
        let lab = [
            116.0 * f[1] - 16.0,
            500.0 * (f[0] - f[1]),
            200.0 * (f[1] - f[2]),
        ];
        (lab, lab_rows(df))
    }

    /// d (normalised a, b, c) / d (linear r, g, b) of the fit at
    /// `coefficients` for `rgb` (row = coefficient, column = channel), by
    /// the implicit function theorem on Lab(n) = Lab_target(rgb): J⁻¹ ·
    /// d Lab_target / d rgb, J = d Lab / d n.  Exact where the fit is
    /// (its residual is 0); None where J is singular.  The table's exact
    /// Hermite tangents ([`build_table_with`]).
    pub fn coefficient_gradient(
        &self,
        coefficients: &Coefficients,
        rgb: [f64; 3],
    ) -> Option<[[f64; 3]; 3]> {
        let (_, jac) = self.lab_and_jacobian(coefficients.normalised());
        let xyz = self.target_xyz(rgb);
        let wn = self.white_target;
        let m = &self.rgb_to_xyz;
        let df: [[f64; 3]; 3] = std::array::from_fn(|k| {
            let (_, dv) = lab_f_and_derivative(xyz[k] / wn[k]);
            m[k].map(|v| dv * v / wn[k])
        });
        let target = lab_rows(df);
        let mut out = [[0.0; 3]; 3];
        for channel in 0..3 {
            let column = solve3(jac, target.map(|row| row[channel]))?;
            for (row, v) in out.iter_mut().zip(column) {
                row[channel] = v;
            }
        }
        out.iter().flatten().all(|v| v.is_finite()).then_some(out)
    }

    /// Levenberg–Marquardt-damped Gauss-Newton on the Lab residual from the
    /// normalised `start`; returns the normalised coefficients and ΔE76.
    fn solve(&self, target: [f64; 3], start: [f64; 3]) -> ([f64; 3], f64) {
        let n = clamp_coefficients(start);
        let (lab, jac) = self.lab_and_jacobian(n);
        let r = sub(target, lab);
        let mut at = Iterate {
            n,
            jac,
            r,
            cost: norm2(r),
        };
        // Take the step δ if it lowers the cost; returns whether it did.
        let step = |at: &mut Iterate, delta: [f64; 3]| -> bool {
            let n =
                clamp_coefficients([at.n[0] + delta[0], at.n[1] + delta[1], at.n[2] + delta[2]]);
            let (lab, jac) = self.lab_and_jacobian(n);
            let r = sub(target, lab);
            let cost = norm2(r);
            let better = cost.is_finite() && cost < at.cost;
            if better {
                *at = Iterate { n, jac, r, cost };
            }
            better
        };
        let mut mu = 1.0e-6;
        for _ in 0..MAX_ITERATIONS {
            if at.cost.sqrt() < CONVERGED || !at.cost.is_finite() {
                break;
            }
            // The system is square (3 coefficients, 3 Lab values): try the
            // plain Newton step J δ = r first.  It keeps J's condition; the
            // normal equations square it (~1e8 → 1e16 for dark saturated
            // colours, where J's columns t², t, 1 are nearly parallel) and
            // stall there at ΔE ~ 1e-5.
            if let Some(delta) = solve3(at.jac, at.r)
                && step(&mut at, delta)
            {
                continue;
            }
            // Damped: normal equations (Jᵀ J + μ diag(Jᵀ J)) δ = Jᵀ r.
            let (jac, r) = (at.jac, at.r);
            let mut jtj = [[0.0; 3]; 3];
            let mut jtr = [0.0; 3];
            for i in 0..3 {
                for j in 0..3 {
                    jtj[i][j] = (0..3).map(|k| jac[k][i] * jac[k][j]).sum();
                }
                jtr[i] = (0..3).map(|k| jac[k][i] * r[k]).sum();
            }
            let mut improved = false;
            for _ in 0..30 {
                let mut a = jtj;
                for (i, row) in a.iter_mut().enumerate() {
                    row[i] += mu * jtj[i][i].max(1e-12);
                }
                if let Some(delta) = solve3(a, jtr)
                    && step(&mut at, delta)
                {
                    mu = (mu / 10.0).max(1e-12);
                    improved = true;
                    break;
                }
                mu = mu.max(1e-6) * 10.0;
            }
            if !improved {
                break;
            }
        }
        (at.n, at.cost.sqrt())
    }

    /// Fit linear `rgb` from `start` (None: a flat grey of the target's
    /// luminance), returning the coefficients and the round-trip ΔE2000.
    ///
    /// Gauss-Newton (Levenberg–Marquardt damped, analytic Jacobian) on the
    /// CIELAB residual.  When the first attempt doesn't converge, the target
    /// is approached from grey in steps, each starting at the previous
    /// solution (the continuation colour-science uses), and the better of
    /// the two is kept.  Colours no reflectance reaches end at the closest
    /// sigmoid found, with their (large) ΔE: never a silent wrong colour.
    pub fn fit(&self, rgb: [f64; 3], start: Option<Coefficients>) -> Fit {
        if !rgb.iter().all(|v| v.is_finite()) {
            return Fit {
                coefficients: start.filter(Coefficients::is_finite).unwrap_or_default(),
                delta_e: f64::INFINITY,
            };
        }
        let target = self.target_lab(rgb);
        if !target.iter().all(|v| v.is_finite()) {
            return Fit {
                coefficients: start.filter(Coefficients::is_finite).unwrap_or_default(),
                delta_e: f64::INFINITY,
            };
        }
        let grey = self.grey_start(rgb);
        let start = start.filter(Coefficients::is_finite);
        let first = start.map(|c| c.normalised()).unwrap_or(grey.normalised());
        let (n, e76) = self.solve(target, first);
        let mut candidates = vec![n];
        if e76 > 1e-6 {
            // Continuation from grey.
            let steps = 12;
            let g = self.grey_rgb(rgb);
            let mut n = grey.normalised();
            for s in 1..=steps {
                let f = s as f64 / steps as f64;
                let rgb_s = [0, 1, 2].map(|i| g + (rgb[i] - g) * f);
                n = self.solve(self.target_lab(rgb_s), n).0;
            }
            candidates.push(self.solve(target, n).0);
        }
        // The best by the reported metric (ΔE2000; the solver minimises
        // ΔE76), never worse than the start.
        let mut best = Fit {
            coefficients: start.unwrap_or(grey),
            delta_e: self.delta_e(&start.unwrap_or(grey), rgb),
        };
        for n in candidates {
            let coefficients = Coefficients::from_normalised(n);
            let delta_e = self.delta_e(&coefficients, rgb);
            if delta_e < best.delta_e {
                best = Fit {
                    coefficients,
                    delta_e,
                };
            }
        }
        best
    }

    /// [`fit`](Self::fit), or [`Error::OutOfDomain`] when its round-trip
    /// ΔE2000 exceeds `max_delta_e`.
    pub fn fit_bounded(
        &self,
        rgb: [f64; 3],
        start: Option<Coefficients>,
        max_delta_e: f64,
    ) -> Result<Fit> {
        check_bound(max_delta_e)?;
        check_rgb(rgb)?;
        bounded(self.fit(rgb, start), max_delta_e)
    }

    /// Grey level with the target's luminance, inside (0, 1).
    fn grey_rgb(&self, rgb: [f64; 3]) -> f64 {
        let y = self.target_xyz(rgb)[1] / self.white_target[1];
        if y.is_finite() {
            y.clamp(1e-3, 0.999)
        } else {
            0.5
        }
    }

    fn grey_start(&self, rgb: [f64; 3]) -> Coefficients {
        Coefficients::constant(self.grey_rgb(rgb))
    }
}

/// ΔE2000, ∞ when not finite.
fn finite_delta_e(a: [f64; 3], b: [f64; 3]) -> f64 {
    if !(a.iter().chain(&b).all(|v| v.is_finite())) {
        return f64::INFINITY;
    }
    let e = delta_e_cie2000(a, b, ParametricFactors::REFERENCE);
    if e.is_finite() { e } else { f64::INFINITY }
}

fn check_bound(max_delta_e: f64) -> Result<()> {
    if max_delta_e >= 0.0 {
        Ok(())
    } else {
        Err(Error::OutOfDomain {
            what: "the ΔE2000 bound",
            expected: "a number ≥ 0",
            value: max_delta_e,
        })
    }
}

fn bounded(fit: Fit, max_delta_e: f64) -> Result<Fit> {
    if fit.delta_e <= max_delta_e {
        Ok(fit)
    } else {
        Err(Error::OutOfDomain {
            what: "Jakob-Hanika round-trip ΔE2000 (the colour is outside what a reflectance reaches)",
            expected: "within the caller's bound",
            value: fit.delta_e,
        })
    }
}

/// CIE 1976 f(t) and df/dt.
#[inline]
/// The CIELAB rows from d f(X/Xn, Y/Yn, Z/Zn) / d v (row = X, Y, Z):
/// d (L*, a*, b*) / d v.
fn lab_rows(df: [[f64; 3]; 3]) -> [[f64; 3]; 3] {
    [
        df[1].map(|v| 116.0 * v),
        std::array::from_fn(|j| 500.0 * (df[0][j] - df[1][j])),
        std::array::from_fn(|j| 200.0 * (df[1][j] - df[2][j])),
    ]
}

fn lab_f_and_derivative(t: f64) -> (f64, f64) {
    const EPSILON: f64 = (24.0 / 116.0) * (24.0 / 116.0) * (24.0 / 116.0);
    if t > EPSILON {
        let c = t.cbrt();
        (c, 1.0 / (3.0 * c * c))
    } else {
        (841.0 / 108.0 * t + 16.0 / 116.0, 841.0 / 108.0)
    }
}

fn clamp_coefficients(n: [f64; 3]) -> [f64; 3] {
    let m = n.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if m > MAX_COEFFICIENT {
        n.map(|v| v * (MAX_COEFFICIENT / m))
    } else {
        n
    }
}

fn sub(a: [f64; 3], b: [f64; 3]) -> [f64; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

fn norm2(r: [f64; 3]) -> f64 {
    r[0] * r[0] + r[1] * r[1] + r[2] * r[2]
}

/// Solve the 3×3 system by Cramer's rule; None when (near) singular.
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
    let det = |m: &[[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(&a);
    let scale = a.iter().flatten().fold(0.0f64, |m, v| m.max(v.abs()));
    if !(d.is_finite() && d.abs() > 1e-300 && d.abs() > scale * scale * scale * 1e-30) {
        return None;
    }
    let mut x = [0.0; 3];
    for (c, xc) in x.iter_mut().enumerate() {
        let mut m = a;
        for r in 0..3 {
            m[r][c] = b[r];
        }
        *xc = det(&m) / d;
    }
    x.iter().all(|v| v.is_finite()).then_some(x)
}

/// Fit linear `rgb` of `colourspace` (under its white's illuminant) from
/// `start`: the coefficients and their round-trip ΔE2000.  Builds a
/// [`Fitter`] (≈ 20 µs); keep one for many colours.
pub fn fit(
    rgb: [f64; 3],
    colourspace: &RgbColourspace,
    start: Option<Coefficients>,
) -> Result<Fit> {
    Ok(Fitter::new(colourspace)?.fit(rgb, start))
}

// ---------------------------------------------------------------------------
// The table.

/// File magic of a table part: "PJH" + format version 3 (1: uniform x, y
/// nodes; 2: the paper's z nodes).
pub const MAGIC: [u8; 4] = *b"PJH3";
/// File magic of a tangent part ([`Table::tangents_to_bytes`]).
pub const TANGENT_MAGIC: [u8; 4] = *b"PJT1";
/// Bytes before the tangents: magic, resolution, channel.
pub const TANGENT_HEADER_LEN: usize = 4 + 4 + 4;
/// Bytes before the scale array: magic, resolution, channel, λ range.
pub const HEADER_LEN: usize = 4 + 4 + 4 + 4 + 4;

/// The coefficient table: for each largest channel l ∈ {R, G, B}, a cube of
/// normalised coefficients at (z = [`z_scale`][k], x = [`xy_scale`][i], y = [`xy_scale`][j])
/// for RGB with rgb[l] = z, rgb[(l + 1) % 3] = x z, rgb[(l + 2) % 3] = y z.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    resolution: usize,
    /// `coefficients[l][((k · n + j) · n + i)]`, normalised, f32.
    coefficients: [Vec<[f32; 3]>; 3],
    /// What the lookup reads ([`Node`]: each node's n √z with its
    /// tangents and mixed differences), same index.
    nodes: [Vec<Node>; 3],
    /// The coefficients from the quadratic's values ([`vandermonde_inverse`]).
    inverse: [[f64; 3]; 3],
    inverse_f32: [[f32; 3]; 3],
    /// The z axis (largest channel) and the x, y axes (the other two / z).
    z_axis: Axis,
    xy_axis: Axis,
}

/// One table node as the lookup reads it: f = n √z, n the node's three
/// normalised coefficients q, and `d[q][m]`, m = dx + 2 dy + 4 dz ∈ 1..8:
/// for m = 1, 2, 4 the exact tangent along x, y, z in central-difference
/// units ([`tangent_slopes`]: ∂f/∂v · (v_{i+1} − v_{i−1})), for the mixed
/// m the central differences of those (Δ f_i = f_{i+1} − f_{i−1}, indices
/// clamped: m = 3 is Δy of the x tangent, 5 Δz of x, 6 Δz of y, 7 Δz Δy of
/// x), as f16 bits (`d[q][0]` is 0).
///
/// Why: the tricubic interpolant (cubic Hermite on each axis,
/// [`Table::lookup`]) is a sum over the cell's eight corners of f and these
/// seven terms times products of 1-D Hermite basis functions, so a lookup
/// reads the 8 corner nodes — one cache line each, in 4 pairs of x
/// neighbours — instead of the 4 × 4 × 4 nodes around the point (about 28
/// lines).  The terms enter with weights ≤ 0.15 (first order) down to
/// ≤ 0.003 (third), so f16's 2⁻¹¹ relative rounding stays below the
/// interpolation error, while f keeps f32 (24 bits).  64 bytes, aligned to
/// a cache line.
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(64))]
struct Node {
    f: [f32; 4],
    d: [[u16; 8]; 3],
}

/// Cells of an axis's locator: the interval of a value in [0, 1] is found
/// from its cell in one or two steps.
const AXIS_CELLS: usize = 4096;

/// A non-uniform interpolation axis on [0, 1].
#[derive(Debug, Clone, PartialEq)]
struct Axis {
    nodes: Vec<f32>,
    /// For v in [m / AXIS_CELLS, (m + 1) / AXIS_CELLS): the last node k with
    /// nodes[k] ≤ m / AXIS_CELLS.
    cells: Vec<u16>,
    /// Per interval k, what a lookup in it reads (one load): its ends
    /// v[k], v[k+1], 1 / (v[k+1] − v[k]) and the Hermite tangent factors
    /// (h / (v[k+1] − v[k−1]), h / (v[k+2] − v[k])), h = v[k+1] − v[k],
    /// indices clamped to the axis (so one-sided at its ends, Catmull-Rom
    /// where it is uniform).
    intervals: Vec<Interval>,
}

impl Axis {
    fn new(nodes: Vec<f32>) -> Self {
        let n = nodes.len();
        let cells: Vec<u16> = (0..=AXIS_CELLS)
            .map(|m| {
                let v = (m as f64 / AXIS_CELLS as f64) as f32;
                nodes[1..n - 1].partition_point(|&s| s <= v) as u16
            })
            .collect();
        let intervals = (0..n - 1)
            .map(|k| {
                let v = |i: usize| nodes[i] as f64;
                let h = v(k + 1) - v(k);
                let (km1, kp2) = (k.saturating_sub(1), (k + 2).min(n - 1));
                Interval {
                    start: nodes[k],
                    end: nodes[k + 1],
                    inv_h: (1.0 / h) as f32,
                    t0: (h / (v(k + 1) - v(km1))) as f32,
                    t1: (h / (v(kp2) - v(k))) as f32,
                }
            })
            .collect();
        Axis {
            nodes,
            cells,
            intervals,
        }
    }

    /// The interval k ∈ [0, n − 2] of `v` ∈ [0, 1] and the cubic Hermite
    /// basis there ([`hermite_basis`]).
    #[inline(always)]
    fn basis(&self, v: f32) -> (usize, [f32; 4]) {
        // [0, 1] (NaN → 0), so the cell index is in 0..=AXIS_CELLS.
        let v = unit(v);
        let last = self.intervals.len() - 1;
        // SAFETY: v · AXIS_CELLS ∈ [0, AXIS_CELLS] is finite and fits in
        // u32 (no saturating conversion in the per-texel path).
        let m = unsafe { (v * AXIS_CELLS as f32).to_int_unchecked::<u32>() } as usize;
        let mut k = self.cells[m] as usize;
        // Almost always no step (a node inside the cell is rare except
        // where the nodes crowd): a predicted branch keeps the node load
        // off the lookup's dependency chain, which branch-free steps don't.
        while k < last && self.intervals[k].end <= v {
            k += 1;
        }
        let i = &self.intervals[k];
        let d = ((v - i.start) * i.inv_h).clamp(0.0, 1.0);
        (k, hermite_basis(d, i.t0, i.t1))
    }
}

/// `v` limited to [0, 1], NaN → 0.  As selects these are one max and one
/// min instruction; `f32::max` / `min` add NaN fix-ups and `clamp` keeps
/// the NaN.
#[inline(always)]
fn unit(v: f32) -> f32 {
    let v = if v > 0.0 { v } else { 0.0 };
    if v < 1.0 { v } else { 1.0 }
}

/// One interval of an [`Axis`].
#[derive(Debug, Clone, Copy, PartialEq)]
#[repr(C, align(32))]
struct Interval {
    start: f32,
    end: f32,
    inv_h: f32,
    t0: f32,
    t1: f32,
}

/// How far (in units of the cell's corner range) the interpolated q √z may
/// leave the range of its eight corner values.  Exact tangents let the
/// cubic follow q √z's curvature, so the limit must not be tight (at 0 the
/// 17³ grid's worst rises from 4.0e-4 to 1.9e-3), but it must exist: in a
/// few very dark purple cells (largest channel 1e-7 … 1e-5, one channel
/// near 0) q √z bends faster than the cubic follows, and there the
/// unlimited cubic overshot to ΔE2000 31 (0.13 with this limit alone; the
/// tangent limit in `build_nodes` does the rest).
const MARGIN: f32 = 0.1;

/// Wavelengths (nm) at which the table holds the quadratic of R = S(q):
/// its values there ([`Node`]), not its monomial coefficients, because
/// a t² + b t + c cancels (|a|, |b| ≫ |q| where R is between 0 and 1) and
/// rounding the coefficients' tangents to f16 then moves the colour 7 ×
/// more (mean ΔE2000 3.9e-4 against 5.6e-5 in a f64 prototype).
pub const SAMPLE_WAVELENGTHS: [f64; 3] = [440.0, 540.0, 620.0];

fn sample_t() -> [f64; 3] {
    SAMPLE_WAVELENGTHS.map(|l| (l - LAMBDA_MIN) / (LAMBDA_MAX - LAMBDA_MIN))
}

/// The quadratic a t² + b t + c at the sample wavelengths' t.
fn at_samples([a, b, c]: [f64; 3]) -> [f64; 3] {
    sample_t().map(|t| (a * t + b) * t + c)
}

/// Inverse of the Vandermonde matrix rows (t², t, 1): the coefficients
/// from the values at the sample wavelengths.
fn vandermonde_inverse(t: [f64; 3]) -> [[f64; 3]; 3] {
    let mut inv = [[0.0; 3]; 3];
    for col in 0..3 {
        let mut e = [0.0; 3];
        e[col] = 1.0;
        let v = t.map(|t| [t * t, t, 1.0]);
        let x = solve3(v, e).expect("distinct sample wavelengths");
        for row in 0..3 {
            inv[row][col] = x[row];
        }
    }
    inv
}

/// The cubic Hermite basis at local position `d` ∈ [0, 1] of interval k,
/// on [f_k, Δ_k, f_{k+1}, Δ_{k+1}] (Δ_i = f_{i+1} − f_{i−1}, indices
/// clamped): p(d) = h₀₀ f_k + h₁₀ t0 Δ_k + h₀₁ f_{k+1} + h₁₁ t1 Δ_{k+1}.
/// `t0`, `t1` ([`Axis`]'s intervals) turn a difference into the tangent in
/// units of the interval (½ on a uniform grid: Catmull-Rom; 1 at the
/// table's edges: one-sided).
#[inline(always)]
fn hermite_basis(d: f32, t0: f32, t1: f32) -> [f32; 4] {
    let d2 = d * d;
    let d3 = d2 * d;
    let h00 = 2.0 * d3 - 3.0 * d2 + 1.0;
    let h10 = d3 - 2.0 * d2 + d;
    let h01 = 3.0 * d2 - 2.0 * d3;
    let h11 = d3 - d2;
    [h00, h10 * t0, h01, h11 * t1]
}

fn smoothstep(x: f64) -> f64 {
    x * x * (3.0 - 2.0 * x)
}

/// The nodes along the largest channel: smoothstep(smoothstep(g)),
/// g = t (1 + t) / 2, t = k / (n − 1).  The paper's smoothstep∘smoothstep
/// (g = t) crowds the nodes towards black (z ≈ 27 t⁴) and towards 1
/// (1 − z ≈ 27 (1 − t)⁴), where the coefficients change fastest; g's
/// slope ½ at 0 moves about twice as many nodes into the dark decades
/// (z ≈ 1.7 t⁴: node 1 at 1.2e-7, 1e-3 reached at node 9 instead of 5)
/// and keeps the quartic crowding at 1.  Towards black the fit tends to
/// n ∝ 1 / √z (the sigmoid's tail S(q) ≈ 1 / 4q²), and n √z, which the
/// lookup interpolates, is smooth in log z rather than in z: its error
/// over a dark cell goes with the cell's width in log z.  Measured (f64
/// prototype, exact tangents) over 200 000 random in-cube colours: worst
/// ΔE2000 0.0096 with the paper's nodes, 0.0048 with these (slope 0.44 at
/// 0: 0.0049, but the 17³ grid's worst 3.6 × larger).
pub fn z_scale(resolution: usize) -> Vec<f32> {
    (0..resolution)
        .map(|k| {
            let t = k as f64 / (resolution - 1) as f64;
            smoothstep(smoothstep(0.5 * t * (1.0 + t))) as f32
        })
        .collect()
}

/// The nodes along x and y (the other channels over the largest):
/// ½ (smoothstep(t) + smoothstep(smoothstep(t))), t = i / (n − 1).  Denser
/// than the paper's uniform i / (n − 1) near 0 and 1, where the
/// reflectance changes fastest: the most saturated colours (a channel ≈ 0)
/// and the bright edge (two channels equal); first node 8.6e-7, central
/// spacing 1.9 / (n − 1).  Over 200 000 random in-cube colours (skewed
/// towards dark and saturated) the worst lookup went from ΔE2000 3.1 with
/// uniform x, y to 0.016 (the blend beats smoothstep alone, 0.041, and
/// smoothstep∘smoothstep, 0.018).
pub fn xy_scale(resolution: usize) -> Vec<f32> {
    (0..resolution)
        .map(|i| {
            let t = i as f64 / (resolution - 1) as f64;
            (0.5 * (smoothstep(t) + smoothstep(smoothstep(t)))) as f32
        })
        .collect()
}

impl Table {
    /// A table from its parts per largest channel, `resolution³` each,
    /// index `(k · n + j) · n + i`: the normalised coefficients, and each
    /// node's tangents `slopes[l][idx][axis][q]` of q √z, q the quadratic
    /// at the [`SAMPLE_WAVELENGTHS`] ([`tangent_slopes`]; the table holds
    /// them as f16, so they are rounded to it here).
    pub fn from_parts(
        resolution: usize,
        coefficients: [Vec<[f32; 3]>; 3],
        slopes: [Vec<[[f32; 3]; 3]>; 3],
    ) -> Result<Self> {
        if !(2..=1024).contains(&resolution) {
            return Err(Error::OutOfDomain {
                what: "Jakob 2019 table resolution",
                expected: "2..=1024",
                value: resolution as f64,
            });
        }
        let cube = resolution * resolution * resolution;
        for len in coefficients
            .iter()
            .map(Vec::len)
            .chain(slopes.iter().map(Vec::len))
        {
            if len != cube {
                return Err(Error::BatchLength { len, bands: cube });
            }
        }
        if slopes
            .iter()
            .flatten()
            .flatten()
            .flatten()
            .any(|v| !v.is_finite())
        {
            return Err(Error::OutOfDomain {
                what: "Jakob 2019 table tangent",
                expected: "finite",
                value: f64::NAN,
            });
        }
        let zs = z_scale(resolution);
        let xys = xy_scale(resolution);
        let nodes = std::array::from_fn(|l| {
            build_nodes(&coefficients[l], &slopes[l], resolution, &zs, &xys)
        });
        let inverse = vandermonde_inverse(sample_t());
        let (z_axis, xy_axis) = (
            Axis::new(z_scale(resolution)),
            Axis::new(xy_scale(resolution)),
        );
        Ok(Table {
            resolution,
            coefficients,
            nodes,
            inverse,
            inverse_f32: inverse.map(|r| r.map(|v| v as f32)),
            z_axis,
            xy_axis,
        })
    }

    /// The sRGB table (IEC 61966-2-1 matrices, D65, CIE 1931, resolution 64),
    /// embedded in the binary and parsed on first use.
    pub fn srgb() -> &'static Table {
        static CELL: OnceLock<Table> = OnceLock::new();
        CELL.get_or_init(|| {
            Table::from_bytes(
                [
                    include_bytes!("../../../data/recovery/jakob2019_srgb_r.bin"),
                    include_bytes!("../../../data/recovery/jakob2019_srgb_g.bin"),
                    include_bytes!("../../../data/recovery/jakob2019_srgb_b.bin"),
                ],
                [
                    include_bytes!("../../../data/recovery/jakob2019_srgb_r_tangents.bin"),
                    include_bytes!("../../../data/recovery/jakob2019_srgb_g_tangents.bin"),
                    include_bytes!("../../../data/recovery/jakob2019_srgb_b_tangents.bin"),
                ],
            )
            .expect("the embedded Jakob 2019 sRGB table is valid")
        })
    }

    /// Resolution n (nodes per axis).
    pub fn resolution(&self) -> usize {
        self.resolution
    }

    /// The nodes along the largest channel (z).
    pub fn scale(&self) -> &[f32] {
        &self.z_axis.nodes
    }

    /// The nodes along x and y (the other channels over the largest).
    pub fn xy_nodes(&self) -> &[f32] {
        &self.xy_axis.nodes
    }

    /// Normalised coefficients of node (l, k, j, i).
    pub fn node(&self, l: usize, k: usize, j: usize, i: usize) -> [f32; 3] {
        let n = self.resolution;
        self.coefficients[l][(k * n + j) * n + i]
    }

    /// The file of largest channel `l` (0 = R, 1 = G, 2 = B), all
    /// little-endian:
    ///
    /// | offset | type | content |
    /// |---|---|---|
    /// | 0 | 4 bytes | magic `PJH3` ([`MAGIC`]) |
    /// | 4 | u32 | resolution n |
    /// | 8 | u32 | largest channel l |
    /// | 12 | f32 | λ_min = 360 (t = 0) |
    /// | 16 | f32 | λ_max = 830 (t = 1) |
    /// | 20 | n × f32 | z nodes ([`z_scale`]) |
    /// | 20 + 4n | n × f32 | x, y nodes |
    /// | 20 + 8n | n³ × 3 × f32 | normalised (a, b, c), index (k · n + j) · n + i |
    pub fn part_to_bytes(&self, l: usize) -> Vec<u8> {
        let n = self.resolution;
        let mut out = Vec::with_capacity(HEADER_LEN + 8 * n + 12 * n * n * n);
        out.extend_from_slice(&MAGIC);
        out.extend_from_slice(&(n as u32).to_le_bytes());
        out.extend_from_slice(&(l as u32).to_le_bytes());
        out.extend_from_slice(&(LAMBDA_MIN as f32).to_le_bytes());
        out.extend_from_slice(&(LAMBDA_MAX as f32).to_le_bytes());
        for s in self.scale().iter().chain(self.xy_nodes()) {
            out.extend_from_slice(&s.to_le_bytes());
        }
        for c in &self.coefficients[l] {
            for v in c {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
        out
    }

    /// The tangents of largest channel `l`, little-endian:
    ///
    /// | offset | type | content |
    /// |---|---|---|
    /// | 0 | 4 bytes | magic `PJT1` ([`TANGENT_MAGIC`]) |
    /// | 4 | u32 | resolution n |
    /// | 8 | u32 | largest channel l |
    /// | 12 | n³ × 9 × f16 | per node (index as the part's): for x, y, z, the tangent of q √z, q = the quadratic at the [`SAMPLE_WAVELENGTHS`] ([`tangent_slopes`]) |
    pub fn tangents_to_bytes(&self, l: usize) -> Vec<u8> {
        let n = self.resolution;
        let mut out = Vec::with_capacity(TANGENT_HEADER_LEN + 18 * n * n * n);
        out.extend_from_slice(&TANGENT_MAGIC);
        out.extend_from_slice(&(n as u32).to_le_bytes());
        out.extend_from_slice(&(l as u32).to_le_bytes());
        for node in &self.nodes[l] {
            for m in [1, 2, 4] {
                for q in 0..3 {
                    out.extend_from_slice(&node.d[q][m].to_le_bytes());
                }
            }
        }
        out
    }

    /// Parse the three parts (largest channel R, G, B) written by
    /// [`part_to_bytes`](Self::part_to_bytes) and their tangents
    /// ([`tangents_to_bytes`](Self::tangents_to_bytes)).
    pub fn from_bytes(parts: [&[u8]; 3], tangents: [&[u8]; 3]) -> Result<Self> {
        let bad = |what: &'static str, value: f64| Error::OutOfDomain {
            what,
            expected: "as written by Table::part_to_bytes (see data/README.md)",
            value,
        };
        let u32_at = |b: &[u8], o: usize| u32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]);
        let f32_at = |b: &[u8], o: usize| f32::from_le_bytes([b[o], b[o + 1], b[o + 2], b[o + 3]]);
        let mut resolution = 0;
        let mut coefficients: [Vec<[f32; 3]>; 3] = Default::default();
        for (l, b) in parts.iter().enumerate() {
            if b.len() < HEADER_LEN || b[0..4] != MAGIC {
                return Err(bad("Jakob 2019 table part: magic/length", b.len() as f64));
            }
            let n = u32_at(b, 4) as usize;
            if !(2..=1024).contains(&n) || (l > 0 && n != resolution) {
                return Err(bad("Jakob 2019 table part: resolution", n as f64));
            }
            resolution = n;
            if u32_at(b, 8) as usize != l {
                return Err(bad("Jakob 2019 table part: channel", u32_at(b, 8) as f64));
            }
            if f32_at(b, 12) != LAMBDA_MIN as f32 || f32_at(b, 16) != LAMBDA_MAX as f32 {
                return Err(bad("Jakob 2019 table part: λ range", f32_at(b, 12) as f64));
            }
            let expected = HEADER_LEN + 8 * n + 12 * n * n * n;
            if b.len() != expected {
                return Err(bad("Jakob 2019 table part: length", b.len() as f64));
            }
            let nodes = z_scale(n).into_iter().chain(xy_scale(n));
            for (k, s) in nodes.enumerate() {
                if f32_at(b, HEADER_LEN + 4 * k) != s {
                    return Err(bad("Jakob 2019 table part: axis nodes", k as f64));
                }
            }
            let base = HEADER_LEN + 8 * n;
            coefficients[l] = (0..n * n * n)
                .map(|idx| {
                    let o = base + 12 * idx;
                    [f32_at(b, o), f32_at(b, o + 4), f32_at(b, o + 8)]
                })
                .collect();
            if coefficients[l].iter().flatten().any(|v| !v.is_finite()) {
                return Err(bad(
                    "Jakob 2019 table part: non-finite coefficient",
                    l as f64,
                ));
            }
        }
        let n = resolution;
        let mut slopes: [Vec<[[f32; 3]; 3]>; 3] = Default::default();
        for (l, b) in tangents.iter().enumerate() {
            if b.len() != TANGENT_HEADER_LEN + 18 * n * n * n || b[0..4] != TANGENT_MAGIC {
                return Err(bad("Jakob 2019 tangent part: magic/length", b.len() as f64));
            }
            if u32_at(b, 4) as usize != n || u32_at(b, 8) as usize != l {
                return Err(bad("Jakob 2019 tangent part: resolution/channel", l as f64));
            }
            let f16_at = |o: usize| half::f16::from_le_bytes([b[o], b[o + 1]]).to_f32();
            slopes[l] = (0..n * n * n)
                .map(|idx| {
                    let o = TANGENT_HEADER_LEN + 18 * idx;
                    std::array::from_fn(|axis| {
                        std::array::from_fn(|q| f16_at(o + 6 * axis + 2 * q))
                    })
                })
                .collect();
        }
        Table::from_parts(resolution, coefficients, slopes)
    }

    /// Coefficients for linear `rgb` by tricubic interpolation of the
    /// table.  The fast path: no error is computed (use [`Jakob2019`] for
    /// that).
    ///
    /// What is interpolated is q √z: q the quadratic a t² + b t + c at the
    /// three [`SAMPLE_WAVELENGTHS`] (a fixed linear map of the normalised
    /// coefficients, undone by the 3 × 3 inverse Vandermonde matrix), z
    /// the largest channel.  Towards black the fit's coefficients run off
    /// as 1 / √z (the sigmoid's tail, S(q) ≈ 1 / 4q², keeps the shape) and
    /// q √z tends to a constant; q rather than (a, b, c) because the
    /// monomial coefficients cancel and their f16 tangents would move the
    /// colour 7 × more.  The interpolation is cubic Hermite on each axis
    /// with the fit's *exact* first derivatives as tangents
    /// ([`Fitter::coefficient_gradient`], stored per node in the table's
    /// tangent files) and central differences of those for the mixed
    /// terms.  Finite-difference tangents on these non-uniform nodes are
    /// only first-order accurate: with them (and R / z at the three
    /// wavelengths interpolated, the previous scheme) the worst colour was
    /// ΔE2000 0.016.  It is evaluated in its corner form: per axis
    /// p(d) = h₀₀ f_k + h₁₀ t0 Δ_k + h₀₁ f_{k+1} + h₁₁ t1 Δ_{k+1}
    /// ([`hermite_basis`]; Δ a tangent in units of v_{k+1} − v_{k−1}), so
    /// the tensor product is a sum over the cell's 8 corners of f and its 7
    /// tangent terms, which each [`Node`] stores (the terms as f16): 8 cache
    /// lines a lookup instead of ~28, 24 FMAs of 8 lanes.
    ///
    /// Whitish colours (every channel above ½) are looked up as their
    /// complement 1 − rgb and the coefficients negated (`prepare`:
    /// the fit's exact complement symmetry), because the table's cells
    /// collapse into one node at white.
    ///
    /// Over the 17³ sRGB grid the round-trip ΔE2000 is max 4.0e-4 / mean
    /// 5.0e-5; over 200 000 random in-cube colours skewed towards dark and
    /// saturated ones, max 0.0044, and over 2 000 000, max 0.0056; within
    /// 1e-1 … 1e-5 of white, max 4e-4; with the largest channel in
    /// 1e-7 … 1e-4 (very dark), max 0.0089 — none above issue 4's 0.01
    /// (`cargo run --release --example jakob_accuracy 2000000`).  Two
    /// limits keep the cubic from running off where q √z bends sharply
    /// (very dark purples): each tangent at most its steeper secant, and
    /// the value within its cell's corner range widened by [`MARGIN`].  (Trilinear on coefficients, pbrt's way, with
    /// uniform x, y: 0.10 on the grid, 3.1 at random.)
    /// [`Jakob2019::recover`] reports the error and
    /// [`Jakob2019::recover_bounded`] refines by a direct fit.
    /// Components are clamped to [0, 1] first (NaN → 0), so any
    /// input gives a valid reflectance; for RGB outside the cube that is a
    /// different colour, which [`Jakob2019::recover`] reports.
    #[inline]
    pub fn lookup(&self, rgb: [f64; 3]) -> Coefficients {
        Coefficients::from_normalised(self.lookup_normalised(rgb))
    }

    /// [`lookup`](Self::lookup), as normalised coefficients.
    #[inline]
    pub fn lookup_normalised(&self, rgb: [f64; 3]) -> [f64; 3] {
        match self.interpolate(rgb.map(|v| v as f32), Kernel::best()) {
            Interpolated::Fixed(c) => c.map(f64::from),
            Interpolated::Values { u, root } => {
                let q = u.map(|v| v as f64 / root as f64);
                let m = &self.inverse;
                [0, 1, 2].map(|r| m[r][0] * q[0] + m[r][1] * q[1] + m[r][2] * q[2])
            }
        }
    }

    /// The per-texel fast path: [`lookup_normalised`](Self::lookup_normalised)
    /// in f32 (the table's precision), for [`eval_normalised_f32`]; both in
    /// one call: [`spectrum_f32`](Self::spectrum_f32); many at once:
    /// [`spectra_f32`](Self::spectra_f32) (the fastest: it prefetches the
    /// table a few lookups ahead).
    #[inline]
    pub fn lookup_f32(&self, rgb: [f32; 3]) -> [f32; 3] {
        #[cfg(target_arch = "x86_64")]
        if Kernel::best() == Kernel::Avx2 {
            // SAFETY: AVX2, FMA and F16C are present (checked).
            return unsafe { self.lookup_f32_avx2(rgb) };
        }
        self.lookup_f32_with(rgb, Kernel::Scalar)
    }

    /// One RGB's reflectance at the normalised wavelengths `t`
    /// ([`normalised_wavelengths`]) into `out` (the shorter length wins):
    /// [`lookup_f32`](Self::lookup_f32) then [`eval_normalised_f32`] in one
    /// CPU dispatch.  For many texels prefer [`spectra_f32`](Self::spectra_f32):
    /// a lookup whose table lines are not in cache waits on memory (here
    /// ≈ 180 ns per RGB at 32 wavelengths for back-to-back calls on random
    /// colours, against ≈ 80 ns from L2 or in a batch, which prefetches).
    #[inline]
    pub fn spectrum_f32(&self, rgb: [f32; 3], t: &[f32], out: &mut [f32]) {
        #[cfg(target_arch = "x86_64")]
        if Kernel::best() == Kernel::Avx2 {
            // SAFETY: AVX2, FMA and F16C are present (checked).
            return unsafe { self.spectrum_f32_avx2(rgb, t, out) };
        }
        eval_normalised_f32_scalar(self.lookup_f32_with(rgb, Kernel::Scalar), t, out)
    }

    /// # Safety
    /// The CPU must support AVX2, FMA and F16C.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,f16c")]
    unsafe fn spectrum_f32_avx2(&self, rgb: [f32; 3], t: &[f32], out: &mut [f32]) {
        // SAFETY: AVX2, FMA, F16C (caller).
        unsafe { self.texel_avx2(self.prepare(rgb), t, out) }
    }

    /// # Safety
    /// The CPU must support AVX2, FMA and F16C.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,f16c")]
    unsafe fn lookup_f32_avx2(&self, rgb: [f32; 3]) -> [f32; 3] {
        // SAFETY: AVX2, FMA, F16C (caller).
        unsafe { self.coefficients_avx2(self.prepare(rgb)) }
    }

    /// The normalised coefficients of a prepared lookup: the AVX2 sum, then
    /// [`finish_f32`](Self::finish_f32) in SSE lanes (the same operations
    /// in the same order, without FMA, so the same result bit for bit).
    ///
    /// # Safety
    /// The CPU must support AVX2, FMA and F16C.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,f16c")]
    #[inline]
    unsafe fn coefficients_avx2(&self, prepared: Prepared<'_>) -> [f32; 3] {
        let cell = match prepared {
            Prepared::Fixed(c) => return c,
            Prepared::Cell(cell) => cell,
        };
        // SAFETY: AVX2, FMA, F16C (caller).
        let [a, b, c, _] =
            lanes(unsafe { self.finish_avx2(cell.limit_avx2(cell.sum_lanes_avx2()), cell.root) });
        [a, b, c]
    }

    /// [`finish_avx2`](Self::finish_avx2) from an array (for the tests).
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(all(test, target_arch = "x86_64"))]
    #[target_feature(enable = "avx2,fma,f16c")]
    unsafe fn finish_lanes_avx2(&self, u: [f32; 3], root: f32) -> [f32; 3] {
        use std::arch::x86_64::_mm_setr_ps;
        // SAFETY: AVX2 (caller).
        let [a, b, c, _] =
            lanes(unsafe { self.finish_avx2(_mm_setr_ps(u[0], u[1], u[2], 0.5), root) });
        [a, b, c]
    }

    /// [`finish_f32`](Self::finish_f32) in SSE lanes: q √z in lanes
    /// [u0, u1, u2, ·] and ±√z → the normalised coefficients [a, b, c, ·].
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,f16c")]
    #[inline]
    unsafe fn finish_avx2(
        &self,
        u: std::arch::x86_64::__m128,
        root: f32,
    ) -> std::arch::x86_64::__m128 {
        use std::arch::x86_64::*;
        let x = _mm_div_ps(u, _mm_set1_ps(root));
        // Rows of the inverse Vandermonde matrix times x, as columns.
        let m = &self.inverse_f32;
        let col = |j: usize| _mm_setr_ps(m[0][j], m[1][j], m[2][j], 0.0);
        let lane = |j: i32| match j {
            0 => _mm_shuffle_ps::<0x00>(x, x),
            1 => _mm_shuffle_ps::<0x55>(x, x),
            _ => _mm_shuffle_ps::<0xaa>(x, x),
        };
        let c = _mm_add_ps(_mm_mul_ps(col(0), lane(0)), _mm_mul_ps(col(1), lane(1)));
        _mm_add_ps(c, _mm_mul_ps(col(2), lane(2)))
    }

    /// One texel on AVX2: coefficients, then the sigmoid at `t` into `out`.
    ///
    /// # Safety
    /// The CPU must support AVX2, FMA and F16C.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,f16c")]
    #[inline]
    unsafe fn texel_avx2(&self, prepared: Prepared<'_>, t: &[f32], out: &mut [f32]) {
        // SAFETY: AVX2, FMA, F16C (caller).
        unsafe { eval_normalised_avx2(self.coefficients_avx2(prepared), t, out) }
    }

    /// Reflectances of many linear RGB (clamped to [0, 1], as
    /// [`lookup`](Self::lookup)) at the normalised wavelengths `t`
    /// ([`normalised_wavelengths`]): spectrum i is
    /// `out[i · t.len() .. (i + 1) · t.len()]`.  One CPU dispatch for the
    /// batch; the kernels are those of [`lookup_f32`](Self::lookup_f32) and
    /// [`eval_normalised_f32`], and the table lines of lookup i + 4 are
    /// prefetched before lookup i reads its own: for random colours (the
    /// table, 50 MB, does not stay in cache) this hides most of the memory
    /// latency a single [`spectrum_f32`](Self::spectrum_f32) waits for.
    pub fn spectra_f32(&self, rgbs: &[[f32; 3]], t: &[f32], out: &mut [f32]) -> Result<()> {
        if out.len() != rgbs.len() * t.len() {
            return Err(Error::BatchLength {
                len: out.len(),
                bands: rgbs.len() * t.len(),
            });
        }
        if t.is_empty() {
            return Ok(());
        }
        #[cfg(target_arch = "x86_64")]
        if Kernel::best() == Kernel::Avx2 {
            // SAFETY: AVX2 and FMA are present (checked).
            unsafe { self.spectra_avx2(rgbs, t, out) };
            return Ok(());
        }
        for (rgb, o) in rgbs.iter().zip(out.chunks_exact_mut(t.len())) {
            let c = self.lookup_f32_with(*rgb, Kernel::Scalar);
            eval_normalised_f32_scalar(c, t, o);
        }
        Ok(())
    }

    /// # Safety
    /// The CPU must support AVX2, FMA and F16C.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,f16c")]
    unsafe fn spectra_avx2(&self, rgbs: &[[f32; 3]], t: &[f32], out: &mut [f32]) {
        // Software-pipelined: lookup i + AHEAD is prepared and its table
        // lines prefetched before lookup i reads the table, so the table's
        // latency (L3 for random colours) overlaps the work in between.
        const AHEAD: usize = 4;
        let mut ahead = [Prepared::Fixed([0.0; 3]); AHEAD];
        for (slot, rgb) in ahead.iter_mut().zip(rgbs) {
            *slot = self.prepare_prefetched(*rgb);
        }
        for (i, o) in out.chunks_exact_mut(t.len()).enumerate() {
            let current = ahead[i % AHEAD];
            if let Some(rgb) = rgbs.get(i + AHEAD) {
                ahead[i % AHEAD] = self.prepare_prefetched(*rgb);
            }
            // SAFETY: AVX2, FMA, F16C (caller).
            unsafe { self.texel_avx2(current, t, o) };
        }
    }

    /// [`prepare`](Self::prepare), then ask for the cell's cache lines.
    #[inline(always)]
    fn prepare_prefetched(&self, rgb: [f32; 3]) -> Prepared<'_> {
        let p = self.prepare(rgb);
        p.prefetch();
        p
    }

    #[inline(always)]
    fn lookup_f32_with(&self, rgb: [f32; 3], kernel: Kernel) -> [f32; 3] {
        self.finish_f32(self.interpolate(rgb, kernel))
    }

    /// The normalised coefficients of an interpolation, in f32.
    #[inline(always)]
    fn finish_f32(&self, interpolated: Interpolated) -> [f32; 3] {
        match interpolated {
            Interpolated::Fixed(c) => c,
            Interpolated::Values { u, root } => {
                let q = u.map(|v| v / root);
                let m = &self.inverse_f32;
                [0, 1, 2].map(|r| m[r][0] * q[0] + m[r][1] * q[1] + m[r][2] * q[2])
            }
        }
    }

    /// Clamp to [0, 1] (NaN → 0), pick the largest channel (ties as pbrt)
    /// and interpolate q √z there with `kernel`.
    #[inline(always)]
    fn interpolate(&self, rgb: [f32; 3], kernel: Kernel) -> Interpolated {
        self.combine(self.prepare(rgb), kernel)
    }

    /// [`largest_of`](Self::largest_of) of the clamped RGB (for the tests).
    #[cfg(test)]
    fn largest(rgb: [f32; 3]) -> (usize, [f32; 3]) {
        Self::largest_of(rgb.map(unit))
    }

    /// The largest channel of RGB already in [0, 1], and that RGB: the
    /// start of a lookup.
    #[inline(always)]
    fn largest_of(rgb: [f32; 3]) -> (usize, [f32; 3]) {
        let [r, g, b] = rgb;
        // pbrt's choice (r > g ? (r > b ? R : B) : (g > b ? G : B)) without
        // branches, which mispredict on random colours.
        let red = (r > g) & (r > b);
        let green = (r <= g) & (g > b);
        (2 - 2 * red as usize - green as usize, rgb)
    }

    /// Everything of a lookup before the table is read: the largest
    /// channel, the cell and the Hermite basis on each axis.
    #[inline(always)]
    fn prepare(&self, rgb: [f32; 3]) -> Prepared<'_> {
        // The fit's complement symmetry: S(−q) = 1 − S(q), and RGB
        // (1, 1, 1) is the perfect reflector's colour (the round trip's XYZ
        // scaling), so −n reproduces rgb exactly where n reproduces 1 − rgb.
        // Next to white the table's cells collapse into one node, whose
        // limit depends on the direction of approach (ΔE2000 up to 60
        // within 1e-3 of white); next to black they don't (q √z tends to a
        // shape indexed by x, y).  So whitish colours (every channel above
        // ½) are looked up as their complement, and the coefficients
        // negated (through the sign of the root).
        // In bits, without branches (which mispredict on random colours and
        // which selects compile to here): the complement is 1 + (−v), the
        // sign flipped by `flip` and 1.0 added as `offset`.
        let rgb = rgb.map(unit);
        let mirror = (rgb[0] > 0.5) & (rgb[1] > 0.5) & (rgb[2] > 0.5);
        let mask = 0u32.wrapping_sub(mirror as u32);
        let (flip, offset) = (mask & 0x8000_0000, f32::from_bits(mask & 0x3f80_0000));
        let negate = |v: f32| f32::from_bits(v.to_bits() ^ flip);
        let (l, rgb) = Self::largest_of(rgb.map(|v| negate(v) + offset));
        let z = rgb[l];
        if z <= 1e-10 {
            return Prepared::Fixed(self.node(l, 0, 0, 0).map(negate));
        }
        let (x, y) = (rgb[(l + 1) % 3] / z, rgb[(l + 2) % 3] / z);
        let n = self.resolution;
        let (i, bx) = self.xy_axis.basis(x);
        let (j, by) = self.xy_axis.basis(y);
        let (k, bz) = self.z_axis.basis(z);
        let nodes = &self.nodes[l];
        let base = (k * n + j) * n + i;
        // i, j, k ≤ n − 2, so the far corner base + n² + n + 1 is a node.
        assert!(base + n * n + n + 1 < nodes.len());
        Prepared::Cell(Cell {
            nodes,
            base,
            n,
            basis: [bx, by, bz],
            root: negate(z.sqrt()),
        })
    }

    /// The table read and summed by `kernel`.
    #[inline(always)]
    fn combine(&self, prepared: Prepared<'_>, kernel: Kernel) -> Interpolated {
        match prepared {
            Prepared::Fixed(c) => Interpolated::Fixed(c),
            Prepared::Cell(cell) => {
                let u = match kernel {
                    // SAFETY: Kernel::Avx2 is only chosen where the CPU has
                    // AVX2 and FMA (Kernel::best); the corners are inside
                    // the table (asserted by prepare).
                    #[cfg(target_arch = "x86_64")]
                    Kernel::Avx2 => unsafe { cell.sum_avx2() },
                    _ => cell.sum(),
                };
                Interpolated::Values { u, root: cell.root }
            }
        }
    }
}

/// A lookup up to the table read ([`Table::prepare`]).
#[derive(Clone, Copy)]
enum Prepared<'t> {
    /// Black, or white looked up as its complement (to 1e-10): those
    /// normalised coefficients.
    Fixed([f32; 3]),
    Cell(Cell<'t>),
}

impl Prepared<'_> {
    /// Ask for the corners' cache lines (the batch path reads them a few
    /// lookups later, so the table's latency overlaps other work).
    #[inline(always)]
    fn prefetch(&self) {
        #[cfg(target_arch = "x86_64")]
        if let Prepared::Cell(cell) = self {
            use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
            for pair in [0, cell.n, cell.n * cell.n, cell.n * cell.n + cell.n] {
                // Two x neighbours: two cache lines.
                let p = cell.nodes[cell.base + pair..][..2].as_ptr().cast::<u8>();
                // SAFETY: prefetching is a hint; p .. p + 127 are inside
                // the two nodes, and SSE is part of x86_64.
                unsafe {
                    _mm_prefetch::<_MM_HINT_T0>(p.cast());
                    _mm_prefetch::<_MM_HINT_T0>(p.add(64).cast());
                }
            }
        }
    }
}

/// Which tricubic kernel runs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Kernel {
    Scalar,
    #[cfg_attr(not(target_arch = "x86_64"), allow(dead_code))]
    Avx2,
}

impl Kernel {
    /// AVX2 + FMA where present and not turned off by `PRISM_SIMD=scalar`.
    #[inline]
    fn best() -> Kernel {
        #[cfg(target_arch = "x86_64")]
        if use_avx2() {
            return Kernel::Avx2;
        }
        Kernel::Scalar
    }
}

enum Interpolated {
    /// Black or white (to 1e-10): the normalised coefficients.
    Fixed([f32; 3]),
    /// q √z (q the quadratic at the sample wavelengths), and ±√z: negative
    /// for a colour looked up as its complement ([`Table::prepare`]).
    Values { u: [f32; 3], root: f32 },
}

/// AVX2 + FMA (+ F16C, which every AVX2 CPU has, for the table's f16
/// differences) present and not turned off by `PRISM_SIMD` (see
/// [`crate::simd::level`]: the override can only lower the level, so tests
/// can run both paths).
#[cfg(target_arch = "x86_64")]
#[inline]
fn use_avx2() -> bool {
    static AVX2: OnceLock<bool> = OnceLock::new();
    *AVX2.get_or_init(|| {
        crate::simd::level() >= crate::simd::Level::Avx2
            && std::arch::is_x86_feature_detected!("f16c")
    })
}

/// The four lanes of `v`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
fn lanes(v: std::arch::x86_64::__m128) -> [f32; 4] {
    let mut out = [0.0f32; 4];
    // SAFETY: out has room for four f32; SSE is part of x86_64.
    unsafe { std::arch::x86_64::_mm_storeu_ps(out.as_mut_ptr(), v) };
    out
}

/// One tricubic lookup's cell: the eight corner nodes from `base` (corner
/// a + 2b + 4c at base + a + b n + c n²) and the Hermite basis on x, y, z.
#[derive(Clone, Copy)]
struct Cell<'t> {
    nodes: &'t [Node],
    base: usize,
    n: usize,
    /// [`hermite_basis`] on x, y, z: corner bit a, difference bit d → [2a + d].
    basis: [[f32; 4]; 3],
    /// √z, negative for a complement lookup ([`Table::prepare`]).
    root: f32,
}

impl Cell<'_> {
    /// Node of corner a + 2b + 4c.
    #[inline(always)]
    fn corner(&self, corner: usize) -> &Node {
        let n = self.n;
        let i = self.base + (corner & 1) + ((corner >> 1) & 1) * n + (corner >> 2) * n * n;
        debug_assert!(i < self.nodes.len());
        // SAFETY: Table::prepare asserts base + n² + n + 1 < nodes.len(),
        // the farthest corner (no bounds check per corner in the kernel).
        unsafe { self.nodes.get_unchecked(i) }
    }

    /// The scalar reference: q √z (q the quadratic at the three sample
    /// wavelengths),
    /// Σ_corners Σ_m bx[2a + dx] · (by[2b + dy] · bz[2c + dz]) · node[q][m].
    /// Limited to the corner values widened by [`MARGIN`] of their range:
    /// q √z may peak inside a cell, but not run off.
    fn sum(&self) -> [f32; 3] {
        let [bx, by, bz] = self.basis;
        let mut out = [0.0f32; 3];
        let (mut lo, mut hi) = ([f32::INFINITY; 3], [f32::NEG_INFINITY; 3]);
        for corner in 0..8 {
            let (a, b, c) = (corner & 1, (corner >> 1) & 1, corner >> 2);
            let node = self.corner(corner);
            for m in 0..8 {
                let w = bx[2 * a + (m & 1)] * (by[2 * b + ((m >> 1) & 1)] * bz[2 * c + (m >> 2)]);
                for (q, o) in out.iter_mut().enumerate() {
                    let v = if m == 0 {
                        node.f[q]
                    } else {
                        half::f16::from_bits(node.d[q][m]).to_f32()
                    };
                    *o += w * v;
                }
            }
            for q in 0..3 {
                lo[q] = lo[q].min(node.f[q]);
                hi[q] = hi[q].max(node.f[q]);
            }
        }
        [0, 1, 2].map(|q| {
            let m = MARGIN * (hi[q] - lo[q]);
            out[q].clamp(lo[q] - m, hi[q] + m)
        })
    }

    /// [`sum`](Self::sum) on AVX2 + FMA + F16C, in lanes [u0, u1, u2, ·]:
    /// the eight m of a node's q are one vector, so the lookup is 24 FMAs.
    ///
    /// # Safety
    /// The CPU must support AVX2, FMA and F16C.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,f16c")]
    #[inline]
    unsafe fn sum_lanes_avx2(&self) -> std::arch::x86_64::__m128 {
        use std::arch::x86_64::*;
        // Lane m of corner (a, b, c)'s weight: bx[2a + (m & 1)] ·
        // (by[2b + (m >> 1 & 1)] · bz[2c + (m >> 2)]), each factor a
        // permutation of its axis's four basis values.
        let axis = |v: [f32; 4]| {
            // SAFETY: v holds four f32; the upper half is never selected.
            _mm256_castps128_ps256(unsafe { _mm_loadu_ps(v.as_ptr()) })
        };
        let pick = |v: __m256, idx: [i32; 8]| {
            // SAFETY: idx holds eight i32.
            _mm256_permutevar8x32_ps(v, unsafe { _mm256_loadu_si256(idx.as_ptr().cast()) })
        };
        let [bx, by, bz] = self.basis.map(axis);
        let x = [
            pick(bx, [0, 1, 0, 1, 0, 1, 0, 1]),
            pick(bx, [2, 3, 2, 3, 2, 3, 2, 3]),
        ];
        let y = [
            pick(by, [0, 0, 1, 1, 0, 0, 1, 1]),
            pick(by, [2, 2, 3, 3, 2, 2, 3, 3]),
        ];
        let z = [
            pick(bz, [0, 0, 0, 0, 1, 1, 1, 1]),
            pick(bz, [2, 2, 2, 2, 3, 3, 3, 3]),
        ];
        let yz = [
            [y[0], y[1]].map(|y| _mm256_mul_ps(y, z[0])),
            [y[0], y[1]].map(|y| _mm256_mul_ps(y, z[1])),
        ];
        // The differences (lanes 1..8; lane 0 is 0) in `acc`, the values
        // f (lanes q) times lane 0 of the weight in `acc_f`; two sets
        // (corners with c = 0, 1) halve the FMA dependency chains.
        let mut acc = [[_mm256_setzero_ps(); 3]; 2];
        let mut acc_f = [_mm_setzero_ps(); 2];
        for corner in 0..8 {
            let (a, b, c) = (corner & 1, (corner >> 1) & 1, corner >> 2);
            let w = _mm256_mul_ps(x[a], yz[c][b]);
            let node = self.corner(corner);
            for (q, acc) in acc[c].iter_mut().enumerate() {
                // SAFETY: d[q] is eight u16 (16 bytes, aligned to 16).
                let d = _mm256_cvtph_ps(unsafe { _mm_load_si128(node.d[q].as_ptr().cast()) });
                *acc = _mm256_fmadd_ps(w, d, *acc);
            }
            // SAFETY: f is four f32, aligned to 16.
            let f = unsafe { _mm_load_ps(node.f.as_ptr()) };
            acc_f[c] = _mm_fmadd_ps(_mm_broadcastss_ps(_mm256_castps256_ps128(w)), f, acc_f[c]);
        }
        let acc = [0, 1, 2].map(|q| _mm256_add_ps(acc[0][q], acc[1][q]));
        let acc_f = _mm_add_ps(acc_f[0], acc_f[1]);
        // Horizontal sums of the three: [Σ0, Σ1, Σ2, Σ2].
        let s01 = _mm256_hadd_ps(acc[0], acc[1]);
        let s22 = _mm256_hadd_ps(acc[2], acc[2]);
        let s = _mm256_hadd_ps(s01, s22);
        let s = _mm_add_ps(_mm256_castps256_ps128(s), _mm256_extractf128_ps::<1>(s));
        _mm_add_ps(s, acc_f)
    }

    /// `v` limited to the corners' range widened by [`MARGIN`] (as
    /// [`sum`](Self::sum) limits it), in lanes.
    ///
    /// # Safety
    /// The CPU must support AVX2.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,f16c")]
    #[inline]
    unsafe fn limit_avx2(&self, v: std::arch::x86_64::__m128) -> std::arch::x86_64::__m128 {
        use std::arch::x86_64::*;
        // SAFETY: f is four f32, aligned to 16.
        let f = |corner: usize| unsafe { _mm_load_ps(self.corner(corner).f.as_ptr()) };
        let (mut lo, mut hi) = (f(0), f(0));
        for corner in 1..8 {
            lo = _mm_min_ps(lo, f(corner));
            hi = _mm_max_ps(hi, f(corner));
        }
        let m = _mm_mul_ps(_mm_set1_ps(MARGIN), _mm_sub_ps(hi, lo));
        _mm_min_ps(_mm_max_ps(v, _mm_sub_ps(lo, m)), _mm_add_ps(hi, m))
    }

    /// [`sum_lanes_avx2`](Self::sum_lanes_avx2), limited, as an array.
    ///
    /// # Safety
    /// The CPU must support AVX2, FMA and F16C.
    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx2,fma,f16c")]
    #[inline]
    unsafe fn sum_avx2(&self) -> [f32; 3] {
        // SAFETY: AVX2, FMA, F16C (caller).
        let [u0, u1, u2, _] = lanes(unsafe { self.limit_avx2(self.sum_lanes_avx2()) });
        [u0, u1, u2]
    }
}

/// The [`Node`]s of one largest channel from its normalised coefficients
/// and tangents (index `(k · n + j) · n + i`), in f64 and rounded once.
fn build_nodes(
    part: &[[f32; 3]],
    slopes: &[[[f32; 3]; 3]],
    n: usize,
    zs: &[f32],
    xys: &[f32],
) -> Vec<Node> {
    let n2 = n * n;
    // f = q √z, q the quadratic at the sample wavelengths (a linear
    // function of the coefficients n): towards black n grows as 1 / √z
    // (the sigmoid's tail, S(q) ≈ 1 / 4q²) and n √z tends to a constant
    // shape, which interpolates along z almost exactly.  Node 0 (black)
    // takes node 1's: the limit.
    let f: Vec<[f64; 3]> = (0..part.len())
        .into_par_iter()
        .map(|idx| {
            let k = (idx / n2).max(1);
            let root = (zs[k] as f64).sqrt();
            at_samples(part[k * n2 + idx % n2].map(f64::from)).map(|v| v * root)
        })
        .collect();
    // The tangents rounded to f16 first, so the mixed differences are
    // those of what the node stores.
    // Each tangent limited to the steeper of its two secants (a magnitude
    // limit in the spirit of Fritsch–Carlson, not their monotone one):
    // exact tangents that run away from the neighbouring nodes (a few very
    // dark purple cells, where q √z bends sharply) otherwise make the cubic
    // overshoot.  Measured: it changes the 17³ grid by < 1 % and takes the
    // very dark set (largest channel 1e-7 … 1e-4) from 0.049 to 0.0067.
    let limited_slope = |idx: usize, axis: usize| {
        let raw = slopes[idx][axis].map(|v| half::f16::from_f32(v).to_f64());
        let i = [idx % n, (idx / n) % n, idx / n2][axis];
        let stride = [1, n, n2][axis];
        let v: &[f32] = if axis == 2 { zs } else { xys };
        let pos = |i: usize| v[i] as f64;
        let s = pos((i + 1).min(n - 1)) - pos(i.saturating_sub(1));
        let mut limit = [0.0f64; 3];
        for (lo, hi) in [(i.saturating_sub(1), i), (i, (i + 1).min(n - 1))] {
            if hi > lo {
                let (a, b) = (
                    f[idx - i * stride + lo * stride],
                    f[idx - i * stride + hi * stride],
                );
                for q in 0..3 {
                    limit[q] = limit[q].max((b[q] - a[q]).abs() * s / (pos(hi) - pos(lo)));
                }
            }
        }
        // Rounded to f16 again, so the limited tangent is what the node
        // and the tangent file hold, and reading that file back gives the
        // same table (the limit is then idempotent).
        [0, 1, 2].map(|q| half::f16::from_f64(raw[q].clamp(-limit[q], limit[q])).to_f64())
    };
    // Once per node and axis: the mixed terms below read each tangent up
    // to nine times.
    let limited: Vec<[[f64; 3]; 3]> = (0..part.len())
        .into_par_iter()
        .map(|idx| std::array::from_fn(|axis| limited_slope(idx, axis)))
        .collect();
    let slope = |idx: usize, axis: usize| limited[idx][axis];
    let mut nodes = Vec::with_capacity(part.len());
    huge_pages(&mut nodes);
    (0..part.len())
        .into_par_iter()
        .map(|idx| {
            // Δ along `axis` of `value`: (i + 1) − (i − 1), clamped.
            let along = |axis: usize, idx: usize, value: &dyn Fn(usize) -> [f64; 3]| {
                let i = [idx % n, (idx / n) % n, idx / n2][axis];
                let stride = [1, n, n2][axis];
                let (up, down) = ((i + 1).min(n - 1), i.saturating_sub(1));
                let (a, b) = (
                    value(idx - i * stride + up * stride),
                    value(idx - i * stride + down * stride),
                );
                [0, 1, 2].map(|q| a[q] - b[q])
            };
            let x = |i: usize| slope(i, 0);
            let xy = |i: usize| along(1, i, &x);
            let terms: [[f64; 3]; 8] = [
                [0.0; 3],
                x(idx),
                slope(idx, 1),
                xy(idx),
                slope(idx, 2),
                along(2, idx, &x),
                along(2, idx, &|i| slope(i, 1)),
                along(2, idx, &xy),
            ];
            // Clamped to f16's range, so never ∞ (0 · ∞ = NaN in the sum).
            let d = std::array::from_fn(|q| {
                std::array::from_fn(|m| match m {
                    0 => 0,
                    _ => half::f16::from_f64(terms[m][q].clamp(-65504.0, 65504.0)).to_bits(),
                })
            });
            let [f0, f1, f2] = f[idx].map(|v| v as f32);
            Node {
                f: [f0, f1, f2, 0.0],
                d,
            }
        })
        .collect_into_vec(&mut nodes);
    nodes
}

/// Ask the kernel to back the (not yet touched) capacity of `v` with 2 MiB
/// pages where it can: a lookup touches 4 far-apart places of a ~17 MB part,
/// and with 4 KiB pages each is a TLB miss.  A hint: nothing changes if
/// transparent huge pages are off.
fn huge_pages<T>(v: &mut Vec<T>) {
    #[cfg(target_os = "linux")]
    {
        const HUGE: usize = 2 << 20;
        let start = v.as_mut_ptr() as usize;
        let end = start + v.capacity() * std::mem::size_of::<T>();
        let (a, b) = (start.div_ceil(HUGE) * HUGE, end / HUGE * HUGE);
        if a < b {
            // SAFETY: [a, b) is inside v's allocation; MADV_HUGEPAGE only
            // changes how it is backed, not its contents.
            unsafe { libc::madvise(a as *mut libc::c_void, b - a, libc::MADV_HUGEPAGE) };
        }
    }
}

/// Build the table for `colourspace` (under its white's illuminant) at
/// `resolution`, in parallel (rayon), as pbrt-v4's `rgb2spec_opt` does:
/// for each largest channel and each chromaticity column (x, y), start at
/// z = scale[n / 5] and walk up, then down, the z axis, each fit starting
/// from the previous solution; each column's first fit starts from its
/// neighbour column's (walking from the less saturated side).
pub fn build_table(colourspace: &RgbColourspace, resolution: usize) -> Result<Table> {
    let fitter = Fitter::new(colourspace)?;
    build_table_with(&fitter, resolution)
}

/// [`build_table`] with a given [`Fitter`] (e.g. another illuminant).
pub fn build_table_with(fitter: &Fitter, resolution: usize) -> Result<Table> {
    let n = resolution;
    if !(2..=1024).contains(&n) {
        return Err(Error::OutOfDomain {
            what: "Jakob 2019 table resolution",
            expected: "2..=1024",
            value: n as f64,
        });
    }
    let scale = z_scale(n);
    let xy = xy_scale(n);
    // One task per (l, j) row: n columns × n z nodes.
    type Row = (usize, usize, Vec<[f32; 3]>, Vec<[[f32; 3]; 3]>);
    let rows: Vec<Row> = (0..3 * n)
        .into_par_iter()
        .map(|task| {
            let (l, j) = (task / n, task % n);
            let y = xy[j] as f64;
            let rgb_at = |k: usize, i: usize| {
                let z = scale[k] as f64;
                let mut rgb = [0.0; 3];
                rgb[l] = z;
                rgb[(l + 1) % 3] = xy[i] as f64 * z;
                rgb[(l + 2) % 3] = y * z;
                rgb
            };
            let mut row = vec![Coefficients::constant(0.5); n * n]; // [k][i]
            let start_k = n / 5;
            let mut column_start: Option<Coefficients> = None;
            for i in (0..n).rev() {
                let first = fitter.fit(rgb_at(start_k, i), column_start);
                column_start = Some(first.coefficients);
                row[start_k * n + i] = first.coefficients;
                let mut c = first.coefficients;
                for k in start_k + 1..n {
                    c = fitter.fit(rgb_at(k, i), Some(c)).coefficients;
                    row[k * n + i] = c;
                }
                let mut c = first.coefficients;
                for k in (0..start_k).rev() {
                    c = fitter.fit(rgb_at(k, i), Some(c)).coefficients;
                    row[k * n + i] = c;
                }
            }
            let slopes = (0..n * n)
                .map(|at| {
                    let (k, i) = (at / n, at % n);
                    // Black: node 1's x, y slopes and a flat z (the
                    // interpolated q √z tends to a constant).
                    let node_slopes = tangent_slopes(
                        fitter,
                        l,
                        &row[k.max(1) * n + i],
                        rgb_at(k.max(1), i),
                        [&xy, &xy, &scale],
                        [i, j, k.max(1)],
                    );
                    if k == 0 {
                        [node_slopes[0], node_slopes[1], [0.0; 3]]
                    } else {
                        node_slopes
                    }
                })
                .collect();
            let coefficients = row
                .iter()
                .map(|c| c.normalised().map(|v| v as f32))
                .collect();
            (l, j, coefficients, slopes)
        })
        .collect();
    let mut coefficients: [Vec<[f32; 3]>; 3] =
        std::array::from_fn(|_| vec![[0.0f32; 3]; n * n * n]);
    let mut slopes: [Vec<[[f32; 3]; 3]>; 3] =
        std::array::from_fn(|_| vec![[[0.0f32; 3]; 3]; n * n * n]);
    for (l, j, row, row_slopes) in rows {
        for k in 0..n {
            for i in 0..n {
                coefficients[l][(k * n + j) * n + i] = row[k * n + i];
                slopes[l][(k * n + j) * n + i] = row_slopes[k * n + i];
            }
        }
    }
    Table::from_parts(n, coefficients, slopes)
}

/// The Hermite tangents of one node, as the lookup reads them: for each
/// axis v ∈ (x, y, z), d(q √z)/dv · (v_{i+1} − v_{i−1}) (indices clamped
/// to the axis), q the quadratic at the [`SAMPLE_WAVELENGTHS`] — in the
/// units of the central difference Δ f_i = f_{i+1} − f_{i−1} that the
/// lookup's basis ([`hermite_basis`]) scales, so exact tangents and
/// differences share it.
/// From [`Fitter::coefficient_gradient`] (exact at the fitted node) and
/// the node's RGB: r_l = z, r_{l+1} = x z, r_{l+2} = y z; 0 where the
/// gradient is undefined, limited to ±65504 (f16).
fn tangent_slopes(
    fitter: &Fitter,
    l: usize,
    coefficients: &Coefficients,
    rgb: [f64; 3],
    axes: [&[f32]; 3],
    at: [usize; 3],
) -> [[f32; 3]; 3] {
    let Some(grad) = fitter.coefficient_gradient(coefficients, rgb) else {
        return [[0.0; 3]; 3];
    };
    let z = rgb[l];
    let (x, y) = (rgb[(l + 1) % 3] / z, rgb[(l + 2) % 3] / z);
    let (rz, n) = (z.sqrt(), coefficients.normalised());
    // d rgb / d (x, y, z).
    let mut d_rgb = [[0.0; 3]; 3];
    d_rgb[0][(l + 1) % 3] = z;
    d_rgb[1][(l + 2) % 3] = z;
    d_rgb[2][l] = 1.0;
    d_rgb[2][(l + 1) % 3] = x;
    d_rgb[2][(l + 2) % 3] = y;
    std::array::from_fn(|axis| {
        let nodes = axes[axis];
        let i = at[axis];
        let spacing = (nodes[(i + 1).min(nodes.len() - 1)] - nodes[i.saturating_sub(1)]) as f64;
        let dg: [f64; 3] = std::array::from_fn(|q| {
            let dn: f64 = (0..3).map(|c| grad[q][c] * d_rgb[axis][c]).sum();
            rz * dn + if axis == 2 { n[q] / (2.0 * rz) } else { 0.0 }
        });
        // Within f16's range, as the table stores it (only next to white,
        // where n runs off towards +∞, does it pass 1e4).
        at_samples(dg).map(|v| (v * spacing).clamp(-65504.0, 65504.0) as f32)
    })
}

// ---------------------------------------------------------------------------
// Table + round-trip error.

/// A table with the [`Fitter`] of its colourspace: lookups that come with
/// their round-trip error, bounded variants, direct fits for colours the
/// table doesn't reach.
#[derive(Debug, Clone)]
pub struct Jakob2019<'a> {
    table: &'a Table,
    fitter: Fitter,
}

/// Coefficients for an RGB with their round-trip error.
pub type Recovery = Fit;

/// The unbounded (illuminant / emission) variant of pbrt-v4's
/// `RGBUnboundedSpectrum`: `scale · S(…)`, where RGB / scale (scale = 2 ·
/// max channel) is looked up as a reflectance.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Scaled {
    pub coefficients: Coefficients,
    pub scale: f64,
    /// Round-trip ΔE2000 of scale · R(λ); ∞ for non-finite RGB.
    pub delta_e: f64,
}

impl Scaled {
    /// scale · R(λ).
    #[inline]
    pub fn eval(&self, wavelength_nm: f64) -> f64 {
        self.scale * self.coefficients.eval(wavelength_nm)
    }
}

impl Jakob2019<'static> {
    /// The embedded sRGB table with the sRGB fitter (D65).
    pub fn srgb() -> &'static Jakob2019<'static> {
        static CELL: OnceLock<Jakob2019<'static>> = OnceLock::new();
        CELL.get_or_init(|| {
            let cs = crate::models::rgb::colourspace("srgb").expect("sRGB is built in");
            Jakob2019::new(Table::srgb(), Fitter::new(cs).expect("D65 is built in"))
        })
    }
}

impl<'a> Jakob2019<'a> {
    /// `table` (built for `fitter`'s colourspace and illuminant) with `fitter`.
    pub fn new(table: &'a Table, fitter: Fitter) -> Self {
        Jakob2019 { table, fitter }
    }

    /// The table.
    pub fn table(&self) -> &Table {
        self.table
    }

    /// The fitter.
    pub fn fitter(&self) -> &Fitter {
        &self.fitter
    }

    /// Fast path: [`Table::lookup`], no error computed.
    #[inline]
    pub fn lookup(&self, rgb: [f64; 3]) -> Coefficients {
        self.table.lookup(rgb)
    }

    /// Table lookup with its round-trip ΔE2000 against the *unclamped*
    /// `rgb` (≈ 1 µs for the error: one 471-band integration).
    pub fn recover(&self, rgb: [f64; 3]) -> Recovery {
        let coefficients = self.table.lookup(rgb);
        let delta_e = if rgb.iter().all(|v| v.is_finite()) {
            self.fitter.delta_e(&coefficients, rgb)
        } else {
            f64::INFINITY
        };
        Fit {
            coefficients,
            delta_e,
        }
    }

    /// Table lookup, refined by a direct fit from it when its error exceeds
    /// `max_delta_e`; [`Error::OutOfDomain`] if even the fit exceeds it
    /// (the colour is outside what a reflectance reaches, to that bound) or
    /// `rgb` is not finite.
    pub fn recover_bounded(&self, rgb: [f64; 3], max_delta_e: f64) -> Result<Recovery> {
        check_bound(max_delta_e)?;
        check_rgb(rgb)?;
        let table = self.recover(rgb);
        if table.delta_e <= max_delta_e {
            return Ok(table);
        }
        let fit = self.fitter.fit(rgb, Some(table.coefficients));
        bounded(
            if fit.delta_e < table.delta_e {
                fit
            } else {
                table
            },
            max_delta_e,
        )
    }

    /// The best the method can do for `rgb`: the table lookup, refined by a
    /// direct fit when its error exceeds `tolerance`; the better of the two.
    pub fn recover_best(&self, rgb: [f64; 3], tolerance: f64) -> Recovery {
        let table = self.recover(rgb);
        if table.delta_e <= tolerance || tolerance.is_nan() || !rgb.iter().all(|v| v.is_finite()) {
            return table;
        }
        let fit = self.fitter.fit(rgb, Some(table.coefficients));
        if fit.delta_e < table.delta_e {
            fit
        } else {
            table
        }
    }

    /// The reflectance of `rgb` on `shape`, with its round-trip ΔE2000.
    pub fn spectrum(&self, rgb: [f64; 3], shape: SpectralShape) -> Result<(SampledSpectrum, f64)> {
        let r = self.recover(rgb);
        Ok((r.coefficients.spectrum(shape)?, r.delta_e))
    }

    /// [`spectrum`](Self::spectrum), or an error beyond `max_delta_e`.
    pub fn spectrum_bounded(
        &self,
        rgb: [f64; 3],
        shape: SpectralShape,
        max_delta_e: f64,
    ) -> Result<(SampledSpectrum, f64)> {
        let r = self.recover_bounded(rgb, max_delta_e)?;
        Ok((r.coefficients.spectrum(shape)?, r.delta_e))
    }

    /// Unbounded variant (lights, emission): RGB ≥ 0 of any magnitude as
    /// scale · R(λ), scale = 2 · max(r, g, b) (pbrt-v4's
    /// `RGBUnboundedSpectrum`), with its round-trip ΔE2000.  Negative
    /// components are clamped for the lookup and show in the error.
    pub fn recover_unbounded(&self, rgb: [f64; 3]) -> Scaled {
        if !rgb.iter().all(|v| v.is_finite()) {
            return Scaled {
                coefficients: self.table.lookup([0.0; 3]),
                scale: 0.0,
                delta_e: f64::INFINITY,
            };
        }
        let m = rgb.iter().fold(0.0f64, |m, &v| m.max(v));
        let (coefficients, scale) = if m > 0.0 {
            let s = 2.0 * m;
            (self.table.lookup(rgb.map(|v| v / s)), s)
        } else {
            (Coefficients::constant(0.0), 0.0)
        };
        Scaled {
            coefficients,
            scale,
            delta_e: self.fitter.delta_e_scaled(&coefficients, scale, rgb),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn random_rgb(n: usize) -> Vec<[f32; 3]> {
        let mut state = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 40) as f32 / (1u64 << 24) as f32
        };
        (0..n)
            .map(|i| {
                let c = [next(), next(), next()];
                // Half pushed towards black and saturation; some exact
                // edges (0, 1) and ties.
                match i % 4 {
                    0 => c,
                    1 => c.map(|v| v.powi(4)),
                    2 => [c[0], 0.0, 1.0],
                    _ => [c[0], c[0], c[1]],
                }
            })
            .collect()
    }

    /// The cubic Hermite interpolant from its definition, along x between
    /// two nodes (y, z on nodes, so the other axes' weights are 0 or 1):
    /// p(d) = h₀₀ f_i + h₁₀ h f′_i + h₀₁ f_{i+1} + h₁₁ h f′_{i+1}, h the
    /// interval, f = q √z from the node's coefficients and f′ the stored
    /// tangent (f16, in units of v_{i+1} − v_{i−1}), all in f64.
    fn hermite_along_x(table: &Table, l: usize, k: usize, j: usize, i: usize, x: f64) -> [f64; 3] {
        let n = table.resolution;
        let v = |i: usize| table.xy_nodes()[i] as f64;
        let z = table.scale()[k] as f64;
        let f = |i: usize| at_samples(table.node(l, k, j, i).map(f64::from)).map(|q| q * z.sqrt());
        let tangent = |i: usize| {
            let node = &table.nodes[l][(k * n + j) * n + i];
            let s = v((i + 1).min(n - 1)) - v(i.saturating_sub(1));
            [0, 1, 2].map(|q| half::f16::from_bits(node.d[q][1]).to_f64() / s)
        };
        let h = v(i + 1) - v(i);
        let d = (x - v(i)) / h;
        let (d2, d3) = (d * d, d * d * d);
        let b = [
            2.0 * d3 - 3.0 * d2 + 1.0,
            d3 - 2.0 * d2 + d,
            3.0 * d2 - 2.0 * d3,
            d3 - d2,
        ];
        let (f0, f1, t0, t1) = (f(i), f(i + 1), tangent(i), tangent(i + 1));
        [0, 1, 2].map(|q| b[0] * f0[q] + b[1] * h * t0[q] + b[2] * f1[q] + b[3] * h * t1[q])
    }

    /// The corner form ([`Node`]: f + f16 tangents and differences,
    /// [`Cell::sum`]) is the Hermite interpolant: at the nodes it returns
    /// the node's q √z, and along x between nodes the 1-D Hermite of
    /// [`hermite_along_x`], limited as the lookup limits it ([`MARGIN`]) —
    /// measured worst 1.9e-7 relative to the largest
    /// |q √z| of the cell (f32 arithmetic; bound 1e-5).
    #[test]
    fn corner_form_is_the_hermite_interpolant() {
        let table = Table::srgb();
        let n = table.resolution;
        let mut worst = 0.0f64;
        let mut state = 0x853c_49e6_748f_ea9bu64;
        let mut next = |m: usize| {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            (state >> 11) as usize % m
        };
        for case in 0..4000 {
            let (l, k, j, i) = (next(3), 1 + next(n - 1), next(n), next(n - 1));
            let (v0, v1) = (table.xy_nodes()[i], table.xy_nodes()[i + 1]);
            // At the node itself for some cases, else inside the interval.
            let x = if case % 4 == 0 {
                v0
            } else {
                v0 + (v1 - v0) * (1 + next(999)) as f32 / 1000.0
            };
            let z = table.scale()[k];
            let mut rgb = [0.0f32; 3];
            rgb[l] = z;
            rgb[(l + 1) % 3] = x * z;
            rgb[(l + 2) % 3] = table.xy_nodes()[j] * z;
            let Prepared::Cell(cell) = table.prepare(rgb) else {
                continue;
            };
            // Only where the lookup lands on this cell with y, z on nodes.
            let on_nodes = cell.basis[1][..] == [1.0, 0.0, 0.0, 0.0]
                && cell.basis[2][..] == [1.0, 0.0, 0.0, 0.0];
            if Table::largest(rgb).0 != l || !on_nodes || cell.base != (k * n + j) * n + i {
                continue;
            }
            let x_used = (rgb[(l + 1) % 3] / z) as f64;
            let want = hermite_along_x(table, l, k, j, i, x_used);
            // Limited as the lookup limits it: the 8 corners' range widened
            // by MARGIN.
            let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
            for corner in 0..8 {
                let (a, b, c) = (corner & 1, (corner >> 1) & 1, corner >> 2);
                let zc = table.scale()[k + c] as f64;
                let v = at_samples(table.node(l, k + c, j + b, i + a).map(f64::from))
                    .map(|q| q * zc.sqrt());
                for q in 0..3 {
                    lo[q] = lo[q].min(v[q]);
                    hi[q] = hi[q].max(v[q]);
                }
            }
            let want: [f64; 3] = std::array::from_fn(|q| {
                let m = MARGIN as f64 * (hi[q] - lo[q]);
                want[q].clamp(lo[q] - m, hi[q] + m)
            });
            let got = cell.sum();
            let scale = want.iter().fold(1e-30f64, |m, v| m.max(v.abs()));
            for q in 0..3 {
                worst = worst.max((got[q] as f64 - want[q]).abs() / scale);
            }
        }
        println!("corner form vs 1-D Hermite definition: {worst:e} relative");
        assert!(worst > 0.0 && worst <= 1e-5, "{worst}");
    }

    /// Every dispatch level against the scalar references, on the same
    /// input (levels: scalar, and AVX2 + FMA + F16C where present; an
    /// AVX-512 machine runs the AVX2 kernels): the corner sum (q √z) to
    /// 1e-6 of its largest component (measured 6.1e-7: FMA and summation
    /// order), the sigmoid to 1e-5 relative (measured 7.8e-6: the
    /// quadratic's terms reach ±1e3 and cancel, so FMA vs separate rounding
    /// shows), the coefficients from the same sum bit for bit (the SSE
    /// division and matrix do the scalar operations in the same order), and
    /// end to end — the single-RGB paths `lookup_f32` +
    /// `eval_normalised_f32` and `spectrum_f32`, and the batch
    /// `spectra_f32` — to 1e-4 absolute in R (measured 2.1e-5).
    #[test]
    fn simd_kernels_match_the_scalar_reference() {
        if !use_avx2() {
            return; // Only the scalar level on this CPU: nothing to compare.
        }
        let table = Table::srgb();
        let t =
            normalised_wavelengths(&(0..37).map(|i| 360.0 + 13.0 * i as f32).collect::<Vec<_>>());
        let rgbs = random_rgb(4000);
        let mut batch = vec![0.0f32; rgbs.len() * t.len()];
        table.spectra_f32(&rgbs, &t, &mut batch).unwrap();
        let (mut worst_u, mut worst_s, mut worst_e2e) = (0.0f32, 0.0f32, 0.0f32);
        let rel = |g: f32, w: f32| (g - w).abs() / w.abs().max(f32::MIN_POSITIVE);
        for (rgb, got) in rgbs.iter().zip(batch.chunks_exact(t.len())) {
            if let Prepared::Cell(cell) = table.prepare(*rgb) {
                let (u, root) = (cell.sum(), cell.root);
                // SAFETY: AVX2 + FMA + F16C checked above.
                let v = unsafe { cell.sum_avx2() };
                // Relative to the largest of the three: q √z changes sign.
                let scale = u.iter().fold(f32::MIN_POSITIVE, |m, v| m.max(v.abs()));
                for q in 0..3 {
                    worst_u = worst_u.max((v[q] - u[q]).abs() / scale);
                }
                // The same sum through both finishes.
                let scalar = table.finish_f32(Interpolated::Values { u: v, root });
                // SAFETY: as above.
                let simd = unsafe { table.finish_lanes_avx2(v, root) };
                assert_eq!(scalar, simd, "{rgb:?}");
            }
            let c = table.lookup_f32_with(*rgb, Kernel::Scalar);
            let mut want = vec![0.0f32; t.len()];
            let mut simd = vec![0.0f32; t.len()];
            eval_normalised_f32_scalar(c, &t, &mut want);
            // SAFETY: AVX2 + FMA checked above.
            unsafe { eval_normalised_avx2(c, &t, &mut simd) };
            let mut single = vec![0.0f32; t.len()];
            table.spectrum_f32(*rgb, &t, &mut single);
            let mut pair = vec![0.0f32; t.len()];
            eval_normalised_f32(table.lookup_f32(*rgb), &t, &mut pair);
            for i in 0..t.len() {
                worst_s = worst_s.max(rel(simd[i], want[i]));
                for g in [got[i], single[i], pair[i]] {
                    worst_e2e = worst_e2e.max((g - want[i]).abs());
                }
            }
        }
        println!(
            "SIMD vs scalar: corner sum {worst_u:e}, sigmoid {worst_s:e} relative; spectra {worst_e2e:e} absolute"
        );
        assert!(worst_u <= 1e-6, "corner sum {worst_u}");
        assert!(worst_s <= 1e-5, "sigmoid {worst_s}");
        assert!(worst_e2e <= 1e-4, "spectra {worst_e2e}");
        assert!(table.spectra_f32(&rgbs, &t, &mut batch[1..]).is_err());
    }

    /// The f32 fast path gives the f64 lookup's spectrum to f32 precision.
    #[test]
    fn f32_lookup_matches_the_f64_lookup() {
        let table = Table::srgb();
        let wl: Vec<f32> = (0..81).map(|i| 380.0 + 5.0 * i as f32).collect();
        let t = normalised_wavelengths(&wl);
        let mut out = vec![0.0f32; wl.len()];
        for rgb in random_rgb(2000) {
            let c64 = table.lookup(rgb.map(f64::from));
            eval_normalised_f32(table.lookup_f32(rgb), &t, &mut out);
            for (&l, &v) in wl.iter().zip(&out) {
                let want = c64.eval(l as f64);
                assert!(
                    (v as f64 - want).abs() < 2e-4,
                    "{rgb:?} at {l}: {v} vs {want}"
                );
            }
        }
    }
}

//! The sigmoid of a quadratic, R(λ) = S(c₀ λ² + c₁ λ + c₂), its
//! coefficients, and its evaluation over many wavelengths: f64, f32, and
//! the per-texel f32 kernel on AVX2 + FMA.

use std::sync::OnceLock;

use crate::error::Result;
use crate::spectra::{SampledSpectrum, SpectralShape};

/// Shortest wavelength of the normalised range, nm (t = 0).
pub const LAMBDA_MIN: f64 = 360.0;
/// Longest wavelength of the normalised range, nm (t = 1).
pub const LAMBDA_MAX: f64 = 830.0;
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
pub(super) fn sigmoid_derivative(x: f64) -> f64 {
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

    pub(super) fn is_finite(&self) -> bool {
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
/// [`Table::lookup_f32`](super::Table::lookup_f32).  AVX2 + FMA when present (8 wavelengths a step,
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
pub(super) unsafe fn eval_normalised_avx2(c: [f32; 3], t: &[f32], out: &mut [f32]) {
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

/// AVX2 + FMA (+ F16C, which every AVX2 CPU has, for the table's f16
/// differences) present and not turned off by `PRISM_SIMD` (see
/// [`crate::simd::level`]: the override can only lower the level, so tests
/// can run both paths).
#[cfg(target_arch = "x86_64")]
#[inline]
pub(super) fn use_avx2() -> bool {
    static AVX2: OnceLock<bool> = OnceLock::new();
    *AVX2.get_or_init(|| {
        crate::simd::level() >= crate::simd::Level::Avx2
            && std::arch::is_x86_feature_detected!("f16c")
    })
}

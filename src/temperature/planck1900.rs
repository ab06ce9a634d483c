//! The Planckian locus: CIE 1960 uv of a blackbody from Planck's law (1900)
//! and the CIE 1931 2° colour-matching functions, as colour-science's
//! `CCT_to_uv_Planck1900` computes it.
//!
//! ```text
//! L(λ, T) = c₁/π · λ⁻⁵ / (exp(c₂ / (λ T)) − 1)          c₁ = 3.741771e−16 W·m², c₂ = 1.4388e−2 m·K
//! X, Y, Z = Σ_λ L(λ, T) · (x̄, ȳ, z̄)(λ)                  λ = 360, 361, …, 780 nm
//! u = 4X / (X + 15Y + 3Z),  v = 6Y / (X + 15Y + 3Z)       (via U, V, W = 2X/3, Y, (−X + 3Y + Z)/2)
//! ```
//!
//! The CMFs are trimmed to 360–780 nm at 1 nm: colour-science's default
//! spectral shape (`SPECTRAL_SHAPE_DEFAULT`), which its Ohno 2013 tables use.
//! Normalisation (k, Δλ, the ×100 of illuminant E) does not change uv but is
//! applied in colour-science's order so that rounding matches closely.

use std::f64::consts::PI;
use std::sync::OnceLock;

use super::check_range;
use crate::colorimetry::Observer;
use crate::colorimetry::blackbody::{C1, C2};
use crate::error::Result;
use crate::models::cie_ucs::uv_to_xy;

/// Lowest temperature accepted, K: below ~100 K the exponential overflows at
/// the short wavelengths and, below ~26 K, everywhere (XYZ = 0, uv undefined).
pub const CCT_MIN: f64 = 100.0;

/// First and last CMF wavelength used, nm (colour-science's default shape).
const START_NM: f64 = 360.0;
const LEN: usize = 421;

/// Per-wavelength constants: λ in metres, c₁ λ⁻⁵ / π and the CMFs.
struct Kernel {
    l: [f64; LEN],
    a: [f64; LEN],
    xyz: [[f64; LEN]; 3],
    /// k = 100 / (Σ ȳ · 100 · Δλ), colour-science's normalisation for illuminant E.
    k: f64,
}

fn kernel() -> &'static Kernel {
    static K: OnceLock<Kernel> = OnceLock::new();
    K.get_or_init(|| {
        let cmfs = Observer::Cie1931.cmfs();
        let first = ((START_NM - cmfs.shape().start()) / cmfs.shape().interval()).round() as usize;
        let mut kern = Kernel {
            l: [0.0; LEN],
            a: [0.0; LEN],
            xyz: [[0.0; LEN]; 3],
            k: 0.0,
        };
        for i in 0..LEN {
            let l = (START_NM + i as f64) * 1e-9;
            kern.l[i] = l;
            kern.a[i] = C1 * l.powf(-5.0) / PI;
            for (row, bar) in kern.xyz.iter_mut().zip(cmfs.components()) {
                row[i] = bar[first + i];
            }
        }
        let sum_y: f64 = kern.xyz[1].iter().map(|y| y * 100.0).sum();
        kern.k = 100.0 / (sum_y * 1.0);
        kern
    })
}

/// uv of a blackbody at `cct` K without the domain check.
pub(crate) fn uv_unchecked(cct: f64) -> [f64; 2] {
    let kern = kernel();
    let (mut x, mut y, mut z) = (0.0, 0.0, 0.0);
    for i in 0..LEN {
        let d = 1.0 / (C2 / (kern.l[i] * cct)).exp_m1();
        let s = kern.a[i] * d * 1e-9 * 100.0;
        x += s * kern.xyz[0][i];
        y += s * kern.xyz[1][i];
        z += s * kern.xyz[2][i];
    }
    let k = kern.k;
    xyz_to_uv_ucs([k * x, k * y, k * z])
}

/// uv(T) − uv(T + δ) for δ > 0, without the cancellation of subtracting two
/// rounded uv: the radiance difference is formed analytically,
///
/// ```text
/// L(T+δ) − L(T) = c₁λ⁻⁵/π · (e₁ + 1) · expm1(x₀ − x₁) / (e₀ e₁),   eᵢ = expm1(xᵢ), xᵢ = c₂/(λ Tᵢ)
/// u₁ − u₀ = (ΔU S₀ − U₀ ΔS) / (S₀ S₁),  S = U + V + W   (likewise v)
/// ```
///
/// so it is accurate to ~1e−15 relative even where the chord is 1e−10 long
/// (T ≈ 100 000 K, δ = 0.01 K) and the plain difference keeps ~5 digits.
pub(crate) fn chord(cct: f64, delta: f64) -> [f64; 2] {
    let kern = kernel();
    let t1 = cct + delta;
    let mut sum0 = [0.0f64; 3];
    let mut dsum = [0.0f64; 3];
    for i in 0..LEN {
        let x0 = C2 / (kern.l[i] * cct);
        let x1 = C2 / (kern.l[i] * t1);
        let e0 = x0.exp_m1();
        let e1 = x1.exp_m1();
        let dx = x0 * (delta / t1);
        let l0 = kern.a[i] / e0;
        let dl = kern.a[i] * (e1 + 1.0) * dx.exp_m1() / (e0 * e1);
        for c in 0..3 {
            sum0[c] += l0 * kern.xyz[c][i];
            dsum[c] += dl * kern.xyz[c][i];
        }
    }
    let uvw = |[x, y, z]: [f64; 3]| [2.0 / 3.0 * x, y, 0.5 * (-x + 3.0 * y + z)];
    let [u0, v0, w0] = uvw(sum0);
    let [du, dv, dw] = uvw(dsum);
    let s0 = u0 + v0 + w0;
    let ds = du + dv + dw;
    let s1 = s0 + ds;
    // uv(T) − uv(T + δ) = −(u₁ − u₀, v₁ − v₀).
    [
        -(du * s0 - u0 * ds) / (s0 * s1),
        -(dv * s0 - v0 * ds) / (s0 * s1),
    ]
}

/// uv of the Rayleigh–Jeans limit T → ∞ (spectral radiance ∝ λ⁻⁴).
pub(crate) fn uv_infinite() -> [f64; 2] {
    let kern = kernel();
    let (mut x, mut y, mut z) = (0.0, 0.0, 0.0);
    for i in 0..LEN {
        let s = (kern.l[i] * 1e6).powi(-4);
        x += s * kern.xyz[0][i];
        y += s * kern.xyz[1][i];
        z += s * kern.xyz[2][i];
    }
    xyz_to_uv_ucs([x, y, z])
}

/// XYZ → UVW → uv as colour-science's `XYZ_to_UCS` then `UCS_to_uv`.
fn xyz_to_uv_ucs([x, y, z]: [f64; 3]) -> [f64; 2] {
    let u = 2.0 / 3.0 * x;
    let v = y;
    let w = 1.0 / 2.0 * (-x + 3.0 * y + z);
    let s = u + v + w;
    if s == 0.0 { [0.0, 0.0] } else { [u / s, v / s] }
}

/// CIE 1960 uv of a blackbody (full radiator) at `cct` K — the Planckian
/// locus, as colour-science's `CCT_to_uv_Planck1900` with its default CMFs
/// (CIE 1931 2°, 360–780 nm, 1 nm). ~3.5 µs per call.
///
/// Domain: finite `cct` ≥ [`CCT_MIN`] (100 K); larger temperatures converge
/// to the Rayleigh–Jeans limit (u, v) ≈ (0.18006, 0.26352).
pub fn cct_to_uv(cct: f64) -> Result<[f64; 2]> {
    check_range(
        "blackbody temperature",
        "a finite number of kelvin >= 100",
        cct,
        CCT_MIN,
        f64::MAX,
    )?;
    // Past ~1e290 K the radiance overflows f64 (∞/∞ in the chromaticity);
    // the locus has long reached its Rayleigh–Jeans limit there.
    if cct > 1e200 {
        return Ok(uv_infinite());
    }
    Ok(uv_unchecked(cct))
}

/// CIE 1931 xy of a blackbody at `cct` K: [`cct_to_uv`] then
/// [`uv_to_xy`]. Same domain.
pub fn cct_to_xy(cct: f64) -> Result<[f64; 2]> {
    cct_to_uv(cct).map(uv_to_xy)
}

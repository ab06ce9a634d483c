//! The per-wavelength reflectance loop of the lighting equation, for
//! surfaces whose reflectance changes from pixel to pixel (a Jakob-Hanika
//! sigmoid per texel), where exact XYZ hoisting does not apply:
//!
//! ```text
//! XYZ_p = Σ_λ w(λ) · R_p(λ) · Σ_i k_{p,i} · L_i(λ),   R_p(λ) = S(a_p t² + b_p t + c_p)
//! ```
//!
//! with w the CMF × Δλ weights, L_i light i's spectrum, k_{p,i} pixel p's
//! geometric factor for it (att · spot · N⊙L for the diffuse term) and t
//! the normalised wavelength of [`crate::recovery::jakob2019`].  Terms with
//! constant spectra fold into XYZ exactly and stay out of this loop.
//!
//! Two layouts of the same sum: pixels in the lanes ([`Tile`]: 8 pixels as
//! structure of arrays, wavelengths in the outer loop, four accumulator
//! sets, no horizontal sums) and wavelengths in the lanes (one pixel at a
//! time, 8 wavelengths per step, a horizontal sum per pixel).  The faster —
//! pixels in lanes, figures in docs/performance.md — is [`shade_tile`]; the
//! other stays for the bench.  Each runs at the [`crate::simd::level`]
//! chosen at run time; [`shade_tile_scalar`] is the plain reference the
//! tests trust.

// Lane loops index several arrays by the same lane: that is the layout
// the vectoriser turns into one vector operation per statement.
#![allow(clippy::needless_range_loop)]

use crate::simd::Level;

/// Pixels per tile.
pub const LANES: usize = 8;

/// The lights' spectra and the XYZ weights on the render's wavelengths.
#[derive(Debug, Clone)]
pub struct SpectralLights {
    /// Normalised wavelengths t (see [`crate::recovery::jakob2019`]).
    t: Vec<f32>,
    /// `lights[λ · count + i]`: light i at wavelength λ.
    lights: Vec<f32>,
    count: usize,
    /// CMF × Δλ (normalised) per wavelength.
    weights: Vec<[f32; 3]>,
}

impl SpectralLights {
    /// `lights[i][λ]` (one spectrum per light, each of `t.len()` values) and
    /// `weights[λ]`; None if the lengths disagree.
    pub fn new(t: Vec<f32>, lights: &[Vec<f32>], weights: Vec<[f32; 3]>) -> Option<Self> {
        let n = t.len();
        if weights.len() != n || lights.iter().any(|l| l.len() != n) {
            return None;
        }
        let count = lights.len();
        let mut flat = vec![0.0; n * count];
        for (i, l) in lights.iter().enumerate() {
            for (k, v) in l.iter().enumerate() {
                flat[k * count + i] = *v;
            }
        }
        Some(SpectralLights {
            t,
            lights: flat,
            count,
            weights,
        })
    }

    /// Number of lights.
    pub fn lights(&self) -> usize {
        self.count
    }

    /// Number of wavelengths.
    pub fn wavelengths(&self) -> usize {
        self.t.len()
    }
}

/// Eight pixels: sigmoid coefficients (normalised, as
/// [`crate::recovery::jakob2019::Table::lookup_f32`] gives them) and one
/// geometric factor per light.
#[derive(Debug, Clone, PartialEq)]
pub struct Tile {
    pub a: [f32; LANES],
    pub b: [f32; LANES],
    pub c: [f32; LANES],
    /// `factors[i][p]`: light i's factor at pixel p.
    pub factors: Vec<[f32; LANES]>,
}

/// S(x) = ½ + x / (2 √(1 + x²)) without its cancellation for x < 0 (as
/// [`crate::recovery::jakob2019::eval_normalised_f32_scalar`]).
#[inline(always)]
fn sigmoid(x: f32) -> f32 {
    let x = x.clamp(-1.0e10, 1.0e10);
    let q = 1.0 + x * x;
    let h = 0.5 / (q + x.abs() * q.sqrt());
    if x < 0.0 { h } else { 1.0 - h }
}

/// A tile needs one factor row per light.
fn check_tile(lights: &SpectralLights, tile: &Tile) -> Result<(), String> {
    if tile.factors.len() < lights.count {
        return Err(format!(
            "the tile has {} factor rows for {} lights; expected one row per light",
            tile.factors.len(),
            lights.count
        ));
    }
    Ok(())
}

/// The reference: pixel by pixel, wavelength by wavelength, in f64.  An
/// error if `tile.factors` has fewer rows than lights.
pub fn shade_tile_scalar(
    lights: &SpectralLights,
    tile: &Tile,
) -> Result<[[f32; 3]; LANES], String> {
    check_tile(lights, tile)?;
    Ok(scalar_body(lights, tile))
}

/// [`shade_tile_scalar`] on a checked tile.
fn scalar_body(lights: &SpectralLights, tile: &Tile) -> [[f32; 3]; LANES] {
    let mut out = [[0.0f32; 3]; LANES];
    for (p, o) in out.iter_mut().enumerate() {
        let mut xyz = [0.0f64; 3];
        for (k, &t) in lights.t.iter().enumerate() {
            let x = (tile.a[p] as f64 * t as f64 + tile.b[p] as f64) * t as f64 + tile.c[p] as f64;
            let r = sigmoid(x as f32) as f64;
            let mut e = 0.0f64;
            for i in 0..lights.count {
                e += tile.factors[i][p] as f64 * lights.lights[k * lights.count + i] as f64;
            }
            for (acc, w) in xyz.iter_mut().zip(lights.weights[k]) {
                *acc += w as f64 * r * e;
            }
        }
        *o = xyz.map(|v| v as f32);
    }
    out
}

/// Fused multiply-add where the level has FMA, else multiply then add
/// (`f32::mul_add` without FMA hardware is a slow library call).
#[inline(always)]
fn madd<const FMA: bool>(a: f32, b: f32, c: f32) -> f32 {
    if FMA { a.mul_add(b, c) } else { a * b + c }
}

/// Pixels in lanes: for each wavelength, the 8 pixels' reflectance and
/// irradiance side by side; four wavelengths per step into four
/// accumulator sets (breaking the add chains), summed at the end.
#[inline(always)]
fn tile_body<const FMA: bool>(lights: &SpectralLights, tile: &Tile) -> [[f32; 3]; LANES] {
    let n = lights.t.len();
    let count = lights.count;
    let mut acc = [[[0.0f32; LANES]; 3]; 4];
    for k in 0..n {
        let t = lights.t[k];
        let w = lights.weights[k];
        let set = &mut acc[k & 3];
        let mut r = [0.0f32; LANES];
        let mut e = [0.0f32; LANES];
        for p in 0..LANES {
            r[p] = sigmoid(madd::<FMA>(
                madd::<FMA>(tile.a[p], t, tile.b[p]),
                t,
                tile.c[p],
            ));
        }
        for i in 0..count {
            let l = lights.lights[k * count + i];
            let f = &tile.factors[i];
            for p in 0..LANES {
                e[p] = madd::<FMA>(f[p], l, e[p]);
            }
        }
        for p in 0..LANES {
            let v = r[p] * e[p];
            for c in 0..3 {
                set[c][p] = madd::<FMA>(w[c], v, set[c][p]);
            }
        }
    }
    let mut out = [[0.0f32; 3]; LANES];
    for (p, o) in out.iter_mut().enumerate() {
        for c in 0..3 {
            o[c] = (acc[0][c][p] + acc[1][c][p]) + (acc[2][c][p] + acc[3][c][p]);
        }
    }
    out
}

/// Wavelengths in lanes: one pixel at a time, 8 wavelengths per step.
#[inline(always)]
fn wavelengths_body<const FMA: bool>(lights: &SpectralLights, tile: &Tile) -> [[f32; 3]; LANES] {
    let n = lights.t.len();
    let count = lights.count;
    let mut out = [[0.0f32; 3]; LANES];
    for (p, o) in out.iter_mut().enumerate() {
        let mut acc = [[0.0f32; LANES]; 3];
        for k0 in (0..n).step_by(LANES) {
            let m = LANES.min(n - k0);
            let mut v = [0.0f32; LANES];
            for j in 0..m {
                let k = k0 + j;
                let t = lights.t[k];
                let r = sigmoid(madd::<FMA>(
                    madd::<FMA>(tile.a[p], t, tile.b[p]),
                    t,
                    tile.c[p],
                ));
                let mut e = 0.0f32;
                for i in 0..count {
                    e = madd::<FMA>(tile.factors[i][p], lights.lights[k * count + i], e);
                }
                v[j] = r * e;
            }
            for j in 0..m {
                let w = lights.weights[k0 + j];
                for c in 0..3 {
                    acc[c][j] = madd::<FMA>(w[c], v[j], acc[c][j]);
                }
            }
        }
        for c in 0..3 {
            o[c] = acc[c].iter().sum();
        }
    }
    out
}

macro_rules! levels {
    ($body:ident, $sse2:ident, $avx2:ident, $avx512:ident) => {
        fn $sse2(lights: &SpectralLights, tile: &Tile) -> [[f32; 3]; LANES] {
            $body::<false>(lights, tile)
        }

        /// # Safety
        /// The CPU must have AVX2 and FMA.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx2,fma")]
        unsafe fn $avx2(lights: &SpectralLights, tile: &Tile) -> [[f32; 3]; LANES] {
            $body::<true>(lights, tile)
        }

        /// # Safety
        /// The CPU must have AVX-512 F + VL, AVX2 and FMA.
        #[cfg(target_arch = "x86_64")]
        #[target_feature(enable = "avx512f,avx512vl,avx2,fma")]
        unsafe fn $avx512(lights: &SpectralLights, tile: &Tile) -> [[f32; 3]; LANES] {
            $body::<true>(lights, tile)
        }
    };
}

levels!(tile_body, tile_sse2, tile_avx2, tile_avx512);
levels!(wavelengths_body, wl_sse2, wl_avx2, wl_avx512);

/// The two layouts.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Layout {
    PixelsInLanes,
    WavelengthsInLanes,
}

/// XYZ of the tile's eight pixels at `level` (capped at
/// [`crate::simd::level`]: asking for more than the CPU has runs what it
/// has) in `layout`.  An error if `tile.factors` has fewer rows than
/// lights (the vector kernels read one row per light).
pub fn shade_tile_with(
    lights: &SpectralLights,
    tile: &Tile,
    level: Level,
    layout: Layout,
) -> Result<[[f32; 3]; LANES], String> {
    check_tile(lights, tile)?;
    let level = level.min(crate::simd::level());
    Ok(match (level, layout) {
        (Level::Scalar, _) => scalar_body(lights, tile),
        #[cfg(target_arch = "x86_64")]
        // SAFETY: `level` ≤ the detected level, so the CPU has the features.
        (Level::Avx512, Layout::PixelsInLanes) => unsafe { tile_avx512(lights, tile) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        (Level::Avx2, Layout::PixelsInLanes) => unsafe { tile_avx2(lights, tile) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        (Level::Avx512, Layout::WavelengthsInLanes) => unsafe { wl_avx512(lights, tile) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        (Level::Avx2, Layout::WavelengthsInLanes) => unsafe { wl_avx2(lights, tile) },
        (_, Layout::PixelsInLanes) => tile_sse2(lights, tile),
        (_, Layout::WavelengthsInLanes) => wl_sse2(lights, tile),
    })
}

/// XYZ of the tile's eight pixels: pixels in lanes at the run-time level
/// (errors as [`shade_tile_with`]).
pub fn shade_tile(lights: &SpectralLights, tile: &Tile) -> Result<[[f32; 3]; LANES], String> {
    shade_tile_with(lights, tile, crate::simd::level(), Layout::PixelsInLanes)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A tile with fewer factor rows than lights is an error at every
    /// level and layout, not a panic (nor a read past the rows).
    #[test]
    fn missing_factor_rows_are_an_error() {
        let lights = SpectralLights::new(
            vec![0.5; 4],
            &[vec![1.0; 4], vec![1.0; 4]],
            vec![[1.0; 3]; 4],
        )
        .expect("matching lengths");
        let tile = Tile {
            a: [0.0; LANES],
            b: [0.0; LANES],
            c: [0.0; LANES],
            factors: vec![[1.0; LANES]],
        };
        let e = shade_tile_scalar(&lights, &tile).unwrap_err();
        assert!(e.contains("1 factor rows for 2 lights"), "{e}");
        assert!(shade_tile(&lights, &tile).is_err());
        for level in [Level::Scalar, Level::Sse2, Level::Avx2, Level::Avx512] {
            for layout in [Layout::PixelsInLanes, Layout::WavelengthsInLanes] {
                assert!(shade_tile_with(&lights, &tile, level, layout).is_err());
            }
        }
        let full = Tile {
            factors: vec![[1.0; LANES]; 2],
            ..tile
        };
        assert!(shade_tile(&lights, &full).is_ok());
    }
}

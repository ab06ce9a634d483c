//! The table lookup: RGB → the cell and its Hermite basis, the corner sum
//! ([`Cell`]), the coefficients; one RGB or a prefetching batch, f64 or
//! f32, dispatched to the scalar reference or AVX2 at run time.

use super::cell::Cell;
#[cfg(target_arch = "x86_64")]
use super::cell::lanes;
use super::sigmoid::{Coefficients, eval_normalised_f32_scalar};
#[cfg(target_arch = "x86_64")]
use super::sigmoid::{eval_normalised_avx2, use_avx2};
use super::table::{Table, unit};
use crate::error::{Error, Result};

impl Table {
    /// Coefficients for linear `rgb` by tricubic interpolation of the
    /// table.  The fast path: no error is computed (use [`Jakob2019`](super::Jakob2019) for
    /// that).
    ///
    /// What is interpolated is q √z: q the quadratic a t² + b t + c at the
    /// three [`SAMPLE_WAVELENGTHS`](super::SAMPLE_WAVELENGTHS) (a fixed linear map of the normalised
    /// coefficients, undone by the 3 × 3 inverse Vandermonde matrix), z
    /// the largest channel.  Towards black the fit's coefficients run off
    /// as 1 / √z (the sigmoid's tail, S(q) ≈ 1 / 4q², keeps the shape) and
    /// q √z tends to a constant; q rather than (a, b, c) because the
    /// monomial coefficients cancel and their f16 tangents would move the
    /// colour 7 × more.  The interpolation is cubic Hermite on each axis
    /// with the fit's *exact* first derivatives as tangents
    /// ([`Fitter::coefficient_gradient`](super::Fitter::coefficient_gradient), stored per node in the table's
    /// tangent files) and central differences of those for the mixed
    /// terms.  Finite-difference tangents on these non-uniform nodes are
    /// only first-order accurate: with them (and R / z at the three
    /// wavelengths interpolated, the previous scheme) the worst colour was
    /// ΔE2000 0.016.  It is evaluated in its corner form: per axis
    /// p(d) = h₀₀ f_k + h₁₀ t0 Δ_k + h₀₁ f_{k+1} + h₁₁ t1 Δ_{k+1}
    /// ([`hermite_basis`](super::table::hermite_basis); Δ a tangent in units of v_{k+1} − v_{k−1}), so
    /// the tensor product is a sum over the cell's 8 corners of f and its 7
    /// tangent terms, which each [`Node`](super::table::Node) stores (the terms as f16): 8 cache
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
    /// the value within its cell's corner range widened by [`MARGIN`](super::cell::MARGIN).  (Trilinear on coefficients, pbrt's way, with
    /// uniform x, y: 0.10 on the grid, 3.1 at random.)
    /// [`Jakob2019::recover`](super::Jakob2019::recover) reports the error and
    /// [`Jakob2019::recover_bounded`](super::Jakob2019::recover_bounded) refines by a direct fit.
    /// Components are clamped to [0, 1] first (NaN → 0), so any
    /// input gives a valid reflectance; for RGB outside the cube that is a
    /// different colour, which [`Jakob2019::recover`](super::Jakob2019::recover) reports.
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
    /// in f32 (the table's precision), for [`eval_normalised_f32`](super::eval_normalised_f32); both in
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
    /// ([`normalised_wavelengths`](super::normalised_wavelengths)) into `out` (the shorter length wins):
    /// [`lookup_f32`](Self::lookup_f32) then [`eval_normalised_f32`](super::eval_normalised_f32) in one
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
    /// ([`normalised_wavelengths`](super::normalised_wavelengths)): spectrum i is
    /// `out[i · t.len() .. (i + 1) · t.len()]`.  One CPU dispatch for the
    /// batch; the kernels are those of [`lookup_f32`](Self::lookup_f32) and
    /// [`eval_normalised_f32`](super::eval_normalised_f32), and the table lines of lookup i + 4 are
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
            return Prepared::Fixed(self.coefficients[l][0].map(negate));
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

#[cfg(test)]
mod tests {
    use super::super::cell::MARGIN;
    use super::super::sigmoid::{eval_normalised_f32, normalised_wavelengths};
    use super::super::table::at_samples;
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
        let f = |i: usize| {
            at_samples(table.node(l, k, j, i).unwrap().map(f64::from)).map(|q| q * z.sqrt())
        };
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

    /// The corner form ([`Node`](super::table::Node): f + f16 tangents and differences,
    /// [`Cell::sum`]) is the Hermite interpolant: at the nodes it returns
    /// the node's q √z, and along x between nodes the 1-D Hermite of
    /// [`hermite_along_x`], limited as the lookup limits it ([`MARGIN`](super::cell::MARGIN)) —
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
                let v = at_samples(table.node(l, k + c, j + b, i + a).unwrap().map(f64::from))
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

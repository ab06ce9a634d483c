//! One lookup's cell: the sum over its eight corner nodes (the tricubic
//! interpolant in corner form), scalar and on AVX2 + FMA + F16C.

use super::table::Node;

/// How far (in units of the cell's corner range) the interpolated q √z may
/// leave the range of its eight corner values.  Exact tangents let the
/// cubic follow q √z's curvature, so the limit must not be tight (at 0 the
/// 17³ grid's worst rises from 4.0e-4 to 1.9e-3), but it must exist: in a
/// few very dark purple cells (largest channel 1e-7 … 1e-5, one channel
/// near 0) q √z bends faster than the cubic follows, and there the
/// unlimited cubic overshot to ΔE2000 31 (0.13 with this limit alone; the
/// tangent limit in `build_nodes` does the rest).
pub(super) const MARGIN: f32 = 0.1;

/// The four lanes of `v`.
#[cfg(target_arch = "x86_64")]
#[inline(always)]
pub(super) fn lanes(v: std::arch::x86_64::__m128) -> [f32; 4] {
    let mut out = [0.0f32; 4];
    // SAFETY: out has room for four f32; SSE is part of x86_64.
    unsafe { std::arch::x86_64::_mm_storeu_ps(out.as_mut_ptr(), v) };
    out
}

/// One tricubic lookup's cell: the eight corner nodes from `base` (corner
/// a + 2b + 4c at base + a + b n + c n²) and the Hermite basis on x, y, z.
#[derive(Clone, Copy)]
pub(super) struct Cell<'t> {
    pub(super) nodes: &'t [Node],
    pub(super) base: usize,
    pub(super) n: usize,
    /// [`hermite_basis`] on x, y, z: corner bit a, difference bit d → [2a + d].
    pub(super) basis: [[f32; 4]; 3],
    /// √z, negative for a complement lookup ([`Table::prepare`]).
    pub(super) root: f32,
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
    pub(super) fn sum(&self) -> [f32; 3] {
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
    pub(super) unsafe fn sum_lanes_avx2(&self) -> std::arch::x86_64::__m128 {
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
    pub(super) unsafe fn limit_avx2(
        &self,
        v: std::arch::x86_64::__m128,
    ) -> std::arch::x86_64::__m128 {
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
    pub(super) unsafe fn sum_avx2(&self) -> [f32; 3] {
        // SAFETY: AVX2, FMA, F16C (caller).
        let [u0, u1, u2, _] = lanes(unsafe { self.limit_avx2(self.sum_lanes_avx2()) });
        [u0, u1, u2]
    }
}

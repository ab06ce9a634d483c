//! Nearest point of a tabulated locus in CIE 1960 uv, and the Planckian-locus
//! distance that judges the domain of the closed-form CCT methods.

use std::sync::OnceLock;

use super::{CctDuv, check_finite2, planck1900};
use crate::error::Result;

/// Points per block of [`NearestIndex`]'s exact pruned search.
const BLOCK: usize = 32;
/// Largest nearest distance (uv) trusted from the unimodal fast path: half the
/// Planckian locus's smallest radius of curvature, and beyond every domain
/// (|Duv| ≤ 0.05).
const FAST_PATH_MAX: f64 = 0.05;

/// Exact nearest-neighbour search (first index among equal distances, as
/// numpy's `argmin`) over a fixed point list, pruned by bounding circles of
/// consecutive blocks of points.
///
/// The distance of every candidate is computed as `sqrt(du² + dv²)`, exactly
/// as a full scan would, and a block is skipped only when its circle's lower
/// bound exceeds the best distance so far by more than rounding can explain,
/// so the result equals the full scan's.
pub(crate) struct NearestIndex {
    u: Vec<f64>,
    v: Vec<f64>,
    /// (centre u, centre v, radius) of each block.
    circles: Vec<[f64; 3]>,
}

impl NearestIndex {
    pub(crate) fn new(u: Vec<f64>, v: Vec<f64>) -> Self {
        assert_eq!(u.len(), v.len());
        assert!(!u.is_empty());
        let circles = u
            .chunks(BLOCK)
            .zip(v.chunks(BLOCK))
            .map(|(bu, bv)| {
                let (min_u, max_u) = min_max(bu);
                let (min_v, max_v) = min_max(bv);
                let (cu, cv) = (0.5 * (min_u + max_u), 0.5 * (min_v + max_v));
                let r = bu
                    .iter()
                    .zip(bv)
                    .map(|(a, b)| ((a - cu) * (a - cu) + (b - cv) * (b - cv)).sqrt())
                    .fold(0.0, f64::max);
                // Inflate for rounding in the bound below (values are O(1)).
                [cu, cv, r * (1.0 + 1e-12) + 1e-15]
            })
            .collect();
        NearestIndex { u, v, circles }
    }

    pub(crate) fn u(&self) -> &[f64] {
        &self.u
    }

    pub(crate) fn v(&self) -> &[f64] {
        &self.v
    }

    pub(crate) fn len(&self) -> usize {
        self.u.len()
    }

    /// Distance from `p` to point `i`, as numpy's `linalg.norm(a − p, axis=−1)`.
    #[inline]
    pub(crate) fn dist(&self, i: usize, p: [f64; 2]) -> f64 {
        let du = self.u[i] - p[0];
        let dv = self.v[i] - p[1];
        (du * du + dv * dv).sqrt()
    }

    /// Index of the nearest point to `p` (the first one among equals).
    ///
    /// Fast path: the points trace a smooth convex curve (the Planckian locus,
    /// whose radius of curvature in uv is ≥ 0.100, at ~5200 K), so for a
    /// point near it the distance along the table falls, then rises: binary
    /// search for the turn, then a scan of ±3 rows settles rounding-level ties
    /// (first index, as numpy's `argmin`). If the nearest distance found
    /// exceeds [`FAST_PATH_MAX`] — farther than any domain accepts — the
    /// exact pruned scan is used instead. The unit tests check the result
    /// equals a full scan.
    pub(crate) fn nearest(&self, p: [f64; 2]) -> usize {
        let i = self.nearest_unimodal(p);
        if self.dist(i, p) <= FAST_PATH_MAX {
            i
        } else {
            self.nearest_pruned(p)
        }
    }

    fn nearest_unimodal(&self, p: [f64; 2]) -> usize {
        let n = self.len();
        // First i with d(i + 1) >= d(i) (n − 1 if the distance only falls).
        let (mut lo, mut hi) = (0, n - 1);
        while lo < hi {
            let mid = lo + (hi - lo) / 2;
            if self.dist(mid + 1, p) >= self.dist(mid, p) {
                hi = mid;
            } else {
                lo = mid + 1;
            }
        }
        self.nearest_scan(p, lo.saturating_sub(3), (lo + 4).min(n))
    }

    /// Exact nearest index by bounding circles (any `p`).
    pub(crate) fn nearest_pruned(&self, p: [f64; 2]) -> usize {
        let lower: Vec<f64> = self
            .circles
            .iter()
            .map(|c| {
                let du = c[0] - p[0];
                let dv = c[1] - p[1];
                (du * du + dv * dv).sqrt() - c[2]
            })
            .collect();
        let mut first = 0;
        for (b, &lb) in lower.iter().enumerate() {
            if lb < lower[first] {
                first = b;
            }
        }
        let mut best = self.nearest_scan(p, first * BLOCK, self.block_end(first));
        let mut best_d = self.dist(best, p);
        for (b, &lb) in lower.iter().enumerate() {
            if b == first || lb > best_d {
                continue;
            }
            let i = self.nearest_scan(p, b * BLOCK, self.block_end(b));
            let d = self.dist(i, p);
            if d < best_d || (d == best_d && i < best) {
                best = i;
                best_d = d;
            }
        }
        best
    }

    fn block_end(&self, b: usize) -> usize {
        ((b + 1) * BLOCK).min(self.len())
    }

    /// First index of the minimum distance in `lo..hi`.
    pub(super) fn nearest_scan(&self, p: [f64; 2], lo: usize, hi: usize) -> usize {
        let mut best = lo;
        let mut best_d = self.dist(lo, p);
        for i in lo + 1..hi {
            let d = self.dist(i, p);
            if d < best_d {
                best = i;
                best_d = d;
            }
        }
        best
    }
}

fn min_max(x: &[f64]) -> (f64, f64) {
    x.iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &a| {
            (lo.min(a), hi.max(a))
        })
}

/// Mired step of the Planckian table behind [`planckian_locus_nearest`].
const MIRED_STEP: f64 = 0.5;
/// Mired range of that table: 0 (T = ∞) to 1000 (T = 1000 K).
const MIRED_MAX: f64 = 1000.0;

struct MiredLocus {
    mired: Vec<f64>,
    index: NearestIndex,
}

fn mired_locus() -> &'static MiredLocus {
    static L: OnceLock<MiredLocus> = OnceLock::new();
    L.get_or_init(|| {
        let n = (MIRED_MAX / MIRED_STEP) as usize + 1;
        let mired: Vec<f64> = (0..n).map(|k| k as f64 * MIRED_STEP).collect();
        let (u, v): (Vec<f64>, Vec<f64>) = mired
            .iter()
            .map(|&m| {
                let [u, v] = if m == 0.0 {
                    planck1900::uv_infinite()
                } else {
                    planck1900::uv_unchecked(1e6 / m)
                };
                (u, v)
            })
            .unzip();
        MiredLocus {
            mired,
            index: NearestIndex::new(u, v),
        }
    })
}

/// The nearest point of the Planckian locus (CIE 1931 2°, c₂ = 1.4388e−2 m·K)
/// to `uv` in the CIE 1960 UCS, over 1000 K ≤ T ≤ ∞: its temperature (K,
/// `f64::INFINITY` at the T → ∞ end) and the signed distance Duv (> 0 when
/// `uv` lies above the locus, i.e. has the larger v).
///
/// This judges where a chromaticity lies for the closed-form methods
/// ([`mccamy1992`](super::mccamy1992), [`hernandez1999`](super::hernandez1999)),
/// including above 100 000 K where Ohno 2013's table ends. The locus is
/// tabulated every 0.5 mired (2001 blackbody chromaticities, built once); the
/// quartic through the nearest row and two neighbours on each side (in
/// mired) is then minimised by Newton's method. Points placed at a known
/// (T, Duv) as [`ohno2013::cct_to_uv`](super::ohno2013::cct_to_uv) places
/// them come back to ~1e−6 relative in T and ~1e−13 in Duv, from 1000 K to
/// 10⁶ K — ample for a domain test.
/// Points beyond the 1000 K end get T = 1000 K and their distance to that end.
///
/// Domain: finite `uv`.
pub fn planckian_locus_nearest(uv: [f64; 2]) -> Result<CctDuv> {
    check_finite2("uv chromaticity coordinate", uv)?;
    let loc = mired_locus();
    let idx = &loc.index;
    let k = idx.nearest(uv).clamp(2, idx.len() - 3);
    // Quartic through rows k−2 … k+2 (t in rows from k), per coordinate:
    // P(t) = c₀ + c₁t + c₂t² + c₃t³ + c₄t⁴.
    let coeffs = |f: &[f64]| {
        let [m2, m1, f0, p1, p2] = [f[k - 2], f[k - 1], f[k], f[k + 1], f[k + 2]];
        [
            f0,
            (m2 - 8.0 * m1 + 8.0 * p1 - p2) / 12.0,
            (-m2 + 16.0 * m1 - 30.0 * f0 + 16.0 * p1 - p2) / 24.0,
            (-m2 + 2.0 * m1 - 2.0 * p1 + p2) / 12.0,
            (m2 - 4.0 * m1 + 6.0 * f0 - 4.0 * p1 + p2) / 24.0,
        ]
    };
    let (cu, cv) = (coeffs(idx.u()), coeffs(idx.v()));
    // Value, first and second derivative at t.
    let eval = |c: &[f64; 5], t: f64| {
        let p = c[0] + t * (c[1] + t * (c[2] + t * (c[3] + t * c[4])));
        let d1 = c[1] + t * (2.0 * c[2] + t * (3.0 * c[3] + t * 4.0 * c[4]));
        let d2 = 2.0 * c[2] + t * (6.0 * c[3] + t * 12.0 * c[4]);
        (p, d1, d2)
    };
    let at = |t: f64| [eval(&cu, t).0, eval(&cv, t).0];
    let mut t = 0.0f64;
    for _ in 0..8 {
        let (pu, du1, du2) = eval(&cu, t);
        let (pv, dv1, dv2) = eval(&cv, t);
        let r = [pu - uv[0], pv - uv[1]];
        let g = r[0] * du1 + r[1] * dv1;
        let h = du1 * du1 + dv1 * dv1 + r[0] * du2 + r[1] * dv2;
        if h.is_nan() || h <= 0.0 {
            break;
        }
        let next = (t - g / h).clamp(-2.0, 2.0);
        if next == t {
            break;
        }
        t = next;
    }
    let foot = at(t);
    let m = (loc.mired[k] + t * MIRED_STEP).clamp(0.0, MIRED_MAX);
    let d = ((uv[0] - foot[0]).powi(2) + (uv[1] - foot[1]).powi(2)).sqrt();
    let cct = if m == 0.0 { f64::INFINITY } else { 1e6 / m };
    let duv = if uv[1] >= foot[1] { d } else { -d };
    Ok(CctDuv { cct, duv })
}

/// The 0.5-mired table's search index (for the search tests, which also
/// check Ohno 2013's table and live there).
#[cfg(test)]
pub(super) fn mired_index() -> &'static NearestIndex {
    &mired_locus().index
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn on_the_locus_the_distance_is_zero() {
        for t in [1500.0, 2856.0, 6504.0, 20000.0, 500000.0] {
            let uv = planck1900::cct_to_uv(t).unwrap();
            let n = planckian_locus_nearest(uv).unwrap();
            assert!(n.duv.abs() < 1e-9, "{t}: {n:?}");
            assert!((n.cct - t).abs() / t < 1e-6, "{t}: {n:?}");
        }
        assert!(planckian_locus_nearest([f64::NAN, 0.3]).is_err());
    }

    /// Off the locus too, 1000 K to 10⁶ K: points placed at (T, Duv) along
    /// Ohno's normal (as `ohno2013::cct_to_uv`, beyond its 100 000 K) come
    /// back to 2e−6 relative in T and 1e−12 in Duv. (Ohno's normal is that of
    /// the chord to T + 0.01 K, i.e. of the locus at T + 0.005 K; at Duv 0.05
    /// that tilt alone moves the nearest point by up to ~1e−6 of T.)
    #[test]
    fn recovers_points_placed_off_the_locus() {
        let (mut wt, mut wd) = (0.0f64, 0.0f64);
        for i in 0..=60 {
            let t = 1000.0 * 1000.0f64.powf(i as f64 / 60.0);
            let [u0, v0] = planck1900::uv_unchecked(t);
            let [du, dv] = planck1900::chord(t, 0.01);
            let h = du.hypot(dv);
            for j in -5..=5 {
                let duv = 0.01 * j as f64;
                let uv = [u0 - duv * dv / h, v0 + duv * du / h];
                let n = planckian_locus_nearest(uv).unwrap();
                wt = wt.max((n.cct - t).abs() / t);
                wd = wd.max((n.duv - duv).abs());
            }
        }
        assert!(wt < 2e-6 && wd < 1e-12, "T {wt:.2e}, Duv {wd:.2e}");
    }
}

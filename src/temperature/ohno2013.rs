//! CCT and Duv by Ohno (2013): nearest point of a fine Planckian table, then
//! a triangular or parabolic solution through its neighbours; and the inverse,
//! (CCT, Duv) → uv, along the locus normal.
//!
//! Ohno, Y. (2014). Practical Use and Calculation of CCT and Duv. LEUKOS,
//! 10(1), 47–55. doi:10.1080/15502724.2014.839020 — implemented as
//! colour-science 0.4.7 `colour.temperature.ohno2013` does (one table with a
//! 1.001 multiplicative step, not the paper's 1 % cascade), so that prism's
//! numbers are colour-science's: CCT to ~1e−11 relative below 20 000 K, 1e−9
//! up to 50 000 K and 5e−8 towards 100 000 K, Duv to 5e−10. (At the hot end
//! the rows are ~1e−7 apart in uv, the three distances of the parabolic fit
//! differ by ~1e−14, and the fit magnifies the last-bit differences between
//! colour's BLAS sums and prism's.)
//!
//! **Table.** T₀ = 1000 K, T₁ = 1001 K, then Tₖ₊₁ = Tₖ · sₖ while below
//! 100 000 K, with sₖ = 1.001 (1 − D) + 1.0001 D, D = clamp((Tₖ₊₁ − 1000) / 99 000, 0, 1)
//! (the step shrinks towards 0.01 % at the hot end), then 99 999 K and
//! 100 000 K: 6849 temperatures. Each row holds the blackbody's uv by
//! [`planck1900`] (CIE 1931 2°, 360–780 nm, 1 nm). Built
//! once, on first use (~25 ms on two cores).
//!
//! **Search.** i = the nearest row to (u, v) — the same index as numpy's
//! `argmin` over all rows, found by binary search along the locus (the
//! distance is unimodal within 0.05 of it) or, farther out, by a scan pruned
//! with bounding circles — moved in by one at either end of the table. With dₖ the distances to rows i−1, i, i+1 (temperatures
//! Tₚ, Tᵢ, Tₙ) and l the chord between rows i−1 and i+1:
//!
//! ```text
//! triangular:  x = (dₚ² − dₙ² + l²) / 2l,   T = Tₚ + (Tₙ − Tₚ) x/l,   Duv = ±√(dₚ² − x²)
//! parabolic:   d(T) = aT² + bT + c through the three (Tₖ, dₖ),  T = −b / 2a,  Duv = ±d(T)
//! ```
//!
//! The parabolic solution is used when the triangular |Duv| ≥ 0.002, as the
//! paper prescribes; the sign is that of v − v(foot of the triangle).

use std::sync::OnceLock;

use super::locus::NearestIndex;
use super::{CctDuv, check_finite2, check_range, planck1900};
use crate::error::{Error, Result};
use crate::models::cie_ucs::{uv_to_xy, xy_to_uv};

/// Lowest CCT of the table, K (colour-science's `CCT_MINIMAL_OHNO2013`).
pub const CCT_MIN: f64 = 1000.0;
/// Highest CCT of the table, K (colour-science's `CCT_MAXIMAL_OHNO2013`).
pub const CCT_MAX: f64 = 100_000.0;
/// Largest |Duv| accepted: the CIE's and ANSI C78.377's limit for a CCT to be
/// meaningful, which Ohno (2014) adopts.
pub const DUV_MAX: f64 = 0.05;
/// Multiplicative table step (colour-science's `CCT_DEFAULT_SPACING_OHNO2013`).
const SPACING: f64 = 1.001;

struct Table {
    t: Vec<f64>,
    index: NearestIndex,
}

/// The table's temperatures, generated exactly as colour-science's
/// `planckian_table(cmfs, 1000, 100000, 1.001)` does.
fn temperatures() -> Vec<f64> {
    let (start, end, spacing) = (CCT_MIN, CCT_MAX, SPACING);
    let mut ti = vec![start, start + 1.0];
    let mut next_ti = start + 1.0;
    let mut next_spacing = spacing;
    loop {
        next_ti *= next_spacing;
        if next_ti >= end {
            break;
        }
        ti.push(next_ti);
        let d = ((next_ti - CCT_MIN) / (CCT_MAX - CCT_MIN)).clamp(0.0, 1.0);
        next_spacing = spacing * (1.0 - d) + (1.0 + (spacing - 1.0) / 10.0) * d;
    }
    ti.push(end - 1.0);
    ti.push(end);
    ti
}

fn table() -> &'static Table {
    static T: OnceLock<Table> = OnceLock::new();
    T.get_or_init(|| {
        use rayon::prelude::*;
        let t = temperatures();
        let uv: Vec<[f64; 2]> = t.par_iter().map(|&k| planck1900::uv_unchecked(k)).collect();
        let (u, v) = uv.into_iter().map(|[u, v]| (u, v)).unzip();
        Table {
            t,
            index: NearestIndex::new(u, v),
        }
    })
}

/// The table's uv search structure (for the unit tests of `locus`).
#[cfg(test)]
pub(crate) fn index() -> &'static NearestIndex {
    &table().index
}

/// numpy's `sign`: −1, 0 or +1 (NaN stays NaN).
fn sign(x: f64) -> f64 {
    if x > 0.0 {
        1.0
    } else if x < 0.0 {
        -1.0
    } else {
        x
    }
}

/// CCT (K) and Duv (CIE 1960 uv units) of the CIE 1960 chromaticity `uv` by
/// Ohno (2014, LEUKOS 10(1) 47–55), as colour-science's `uv_to_CCT_Ohno2013`.
///
/// Nearest row i of the 1000–100 000 K Planckian table (module docs), then
/// with the distances dₚ, dᵢ, dₙ to rows i−1, i, i+1 and the chord l between
/// rows i−1 and i+1:
///
/// ```text
/// triangular:  x = (dₚ² − dₙ² + l²) / 2l,  T = Tₚ + (Tₙ − Tₚ) x/l,  Duv = ±√(dₚ² − x²)
/// parabolic:   d(T) = aT² + bT + c through (Tₖ, dₖ),  T = −b/2a,  Duv = ±d(T)   (if |Duv_tri| ≥ 0.002)
/// ```
///
/// the sign being that of v − v(triangle foot). ~0.2 µs per call once the
/// table is built.
///
/// Domain: a CCT in [`CCT_MIN`]..=[`CCT_MAX`] (1000–100 000 K, the table) and
/// |Duv| ≤ [`DUV_MAX`] (0.05); anything else — beyond either end of the table,
/// farther off the locus, NaN or ±∞ — is `Err(OutOfDomain)`. (colour-science
/// warns at the table ends and returns the extrapolated numbers.)
///
/// One deliberate difference: on the locus the triangular solution can take
/// √ of a rounding-negative dₚ² − x²; colour-science then returns Duv = NaN,
/// prism returns 0.
pub fn uv_to_cct_duv(uv: [f64; 2]) -> Result<CctDuv> {
    check_finite2("uv chromaticity coordinate", uv)?;
    let r = uv_to_cct_duv_unchecked(uv);
    check_range(
        "Ohno 2013 CCT",
        "in 1000..=100000 K (the Planckian table)",
        r.cct,
        CCT_MIN,
        CCT_MAX,
    )?;
    if r.duv.abs() > DUV_MAX {
        return Err(Error::OutOfDomain {
            what: "Ohno 2013 Duv",
            expected: "within -0.05..=0.05 (CIE: no CCT farther from the Planckian locus)",
            value: r.duv,
        });
    }
    Ok(r)
}

/// CCT (K) and Duv of the CIE 1931 chromaticity `xy`: [`xy_to_uv`] then
/// [`uv_to_cct_duv`]. Same domain.
pub fn xy_to_cct_duv(xy: [f64; 2]) -> Result<CctDuv> {
    check_finite2("xy chromaticity coordinate", xy)?;
    uv_to_cct_duv(xy_to_uv(xy))
}

/// The search without the domain checks (finite `uv`).
pub(crate) fn uv_to_cct_duv_unchecked(uv: [f64; 2]) -> CctDuv {
    let tab = table();
    let idx = &tab.index;
    let n = idx.len();
    let i = idx.nearest(uv).clamp(1, n - 2);
    let (tip, ti, tin) = (tab.t[i - 1], tab.t[i], tab.t[i + 1]);
    let (uip, vip) = (idx.u()[i - 1], idx.v()[i - 1]);
    let (uin, vin) = (idx.u()[i + 1], idx.v()[i + 1]);
    let (dip, di, din) = (idx.dist(i - 1, uv), idx.dist(i, uv), idx.dist(i + 1, uv));

    // Triangular solution (operation order as colour-science's numpy code).
    let l = (uin - uip).hypot(vin - vip);
    let x = (dip * dip - din * din + l * l) / (2.0 * l);
    let t_t = tip + (tin - tip) * (x / l);
    let vtx = vip + (vin - vip) * (x / l);
    let s = sign(uv[1] - vtx);
    let duv_t = (dip * dip - x * x).max(0.0).sqrt() * s;

    if duv_t.abs() >= 0.002 {
        // Parabolic solution.
        let big_x = (tin - ti) * (tip - tin) * (ti - tip);
        let inv = 1.0 / big_x;
        let a = (tip * (din - di) + ti * (dip - din) + tin * (di - dip)) * inv;
        let b = -(tip * tip * (din - di) + ti * ti * (dip - din) + tin * tin * (di - dip)) * inv;
        let c = -(dip * (tin - ti) * ti * tin
            + di * (tip - tin) * tip * tin
            + din * (ti - tip) * tip * ti)
            * inv;
        let t_p = -b / (2.0 * a);
        let duv_p = (a * (t_p * t_p) + b * t_p + c) * s;
        CctDuv {
            cct: t_p,
            duv: duv_p,
        }
    } else {
        CctDuv {
            cct: t_t,
            duv: duv_t,
        }
    }
}

/// CIE 1960 uv at `cct` K and `duv` from the Planckian locus (Ohno 2014 and
/// colour-science's `CCT_to_uv_Ohno2013`): the blackbody's (u₀, v₀) moved by
/// Duv along the locus normal, the normal taken from the chord to T + 0.01 K:
///
/// ```text
/// (du, dv) = uv(T) − uv(T + 0.01 K),  h = √(du² + dv²)
/// u = u₀ − Duv · dv / h,   v = v₀ + Duv · du / h
/// ```
///
/// The chord is formed without subtracting two rounded uv
/// (`planck1900::chord`): near 100 000 K it is only ~1e−10 long, and the plain
/// difference that colour-science takes keeps ~5 significant digits, which
/// turns its offset by up to ~2e−6 rad there (≈ 1e−7 in uv at Duv 0.05), by
/// ~2e−8 rad at 5000–10 000 K. prism's direction is the chord's to ~1e−15.
/// ~11 µs per call (three blackbody sums).
///
/// Domain: `cct` in 1000..=100 000 K and |`duv`| ≤ 0.05, as [`uv_to_cct_duv`]
/// (the blackbody uv itself is defined further: [`planck1900::cct_to_uv`]).
pub fn cct_to_uv(cct: f64, duv: f64) -> Result<[f64; 2]> {
    check_range("Ohno 2013 CCT", "in 1000..=100000 K", cct, CCT_MIN, CCT_MAX)?;
    check_range(
        "Ohno 2013 Duv",
        "within -0.05..=0.05",
        duv,
        -DUV_MAX,
        DUV_MAX,
    )?;
    let uv0 = planck1900::uv_unchecked(cct);
    if duv == 0.0 {
        return Ok(uv0);
    }
    let [du, dv] = planck1900::chord(cct, 0.01);
    let h = du.hypot(dv);
    let (nu, nv) = if h == 0.0 {
        (0.0, 0.0)
    } else {
        (dv / h, du / h)
    };
    Ok([uv0[0] - duv * nu, uv0[1] + duv * nv])
}

/// CIE 1931 xy at `cct` K and `duv`: [`cct_to_uv`] then [`uv_to_xy`]. Same domain.
pub fn cct_to_xy(cct: f64, duv: f64) -> Result<[f64; 2]> {
    cct_to_uv(cct, duv).map(uv_to_xy)
}

#[cfg(test)]
mod tests {
    use super::super::locus::mired_index;
    use super::*;

    /// A small deterministic generator (PCG-like LCG), uniform in [0, 1).
    fn lcg(state: &mut u64) -> f64 {
        *state = state
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Both searches equal a full scan: on the 0.5-mired table and on Ohno
    /// 2013's 6849-row table, for points within 0.06 of the locus (the fast
    /// path's region, by construction along the normal), anywhere in a box
    /// around the locus, and on table rows themselves (ties).
    #[test]
    fn searches_equal_full_scan() {
        let mut state = 12345u64;
        let tables: [&NearestIndex; 2] = [mired_index(), index()];
        for idx in tables {
            let n = idx.len();
            for _ in 0..4000 {
                let k = ((lcg(&mut state) * (n - 1) as f64) as usize).min(n - 2);
                let (du, dv) = (idx.u()[k + 1] - idx.u()[k], idx.v()[k + 1] - idx.v()[k]);
                let h = du.hypot(dv);
                let d = 0.12 * lcg(&mut state) - 0.06;
                let p = [idx.u()[k] - d * dv / h, idx.v()[k] + d * du / h];
                let full = idx.nearest_scan(p, 0, n);
                assert_eq!(idx.nearest(p), full, "{p:?}");
                assert_eq!(idx.nearest_pruned(p), full, "{p:?}");
            }
            for _ in 0..1000 {
                let p = [0.1 + 0.4 * lcg(&mut state), 0.2 + 0.2 * lcg(&mut state)];
                let full = idx.nearest_scan(p, 0, n);
                assert_eq!(idx.nearest(p), full, "{p:?}");
                assert_eq!(idx.nearest_pruned(p), full, "{p:?}");
            }
            for i in (0..n).step_by(7) {
                let p = [idx.u()[i], idx.v()[i]];
                assert_eq!(idx.nearest(p), idx.nearest_scan(p, 0, n));
            }
        }
    }

    #[test]
    fn table_has_colour_sciences_length_and_ends() {
        let t = temperatures();
        assert_eq!(t.len(), 6849);
        assert_eq!(&t[..3], &[1000.0, 1001.0, 1001.0 * 1.001]);
        assert_eq!(&t[t.len() - 2..], &[99999.0, 100000.0]);
    }

    #[test]
    fn round_trip() {
        for (t, d) in [
            (2856.0, 0.0),
            (6504.0, 0.0032),
            (1500.0, -0.04),
            (50000.0, 0.049),
        ] {
            let uv = cct_to_uv(t, d).unwrap();
            let r = uv_to_cct_duv(uv).unwrap();
            assert!((r.cct - t).abs() / t < 1e-5, "{t} {d}: {r:?}");
            assert!((r.duv - d).abs() < 1e-6, "{t} {d}: {r:?}");
        }
    }
}

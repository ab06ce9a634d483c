//! Dominant (and complementary) wavelength, excitation and colorimetric purity
//! (CIE 15:2018 §9.1).
//!
//! The dominant wavelength λ_d of a chromaticity `xy` seen against a white
//! `xy_n` is where the ray from `xy_n` through `xy` meets the spectral locus;
//! when the ray meets the purple line instead, λ_d is given as the negative of
//! the complementary wavelength (the ray from `xy` through `xy_n`).
//! Excitation purity is `p_e = |xy − xy_n| / |xy_d − xy_n|`, colorimetric
//! purity `p_c = p_e · y_d / y`.
//!
//! The geometry is colour-science's: the locus is the observer's 1 nm CMFs in
//! xy, closed by the purple line; the ray is the segment from the white to one
//! unit beyond the sample; λ_d is the wavelength of the locus *sample* nearest
//! the intersection (so it is quantised to 1 nm), while the returned
//! intersection point is exact.

use std::sync::OnceLock;

use super::cmfs::Observer;
use crate::error::{Error, Result};

/// Where a ray meets the spectral locus.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DominantWavelength {
    /// λ_d in nm; negative (−λ_c) for purples.
    pub wavelength: f64,
    /// The ray's intersection with the locus or the purple line.
    pub xy_wl: [f64; 2],
    /// The intersection that gave `wavelength` (the complementary one for purples).
    pub xy_cwl: [f64; 2],
}

fn distance(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1])
}

/// `b + (b − a) / |b − a|`: one unit beyond `b` on the line from `a`.
fn extend(a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
    let d = distance(a, b);
    let s = |v: f64| if d == 0.0 { 0.0 } else { v / d };
    [b[0] + s(b[0] - a[0]), b[1] + s(b[1] - a[1])]
}

/// Slack on the segment parameters, so a ray through a locus vertex meets
/// the two edges there despite rounding (colour-science can lose such hits).
const VERTEX_SLACK: f64 = 1e-12;

/// The intersection of segments p1→p2 and p3→p4, if any (end points included).
fn intersect(p1: [f64; 2], p2: [f64; 2], p3: [f64; 2], p4: [f64; 2]) -> Option<[f64; 2]> {
    let (x43, y43) = (p4[0] - p3[0], p4[1] - p3[1]);
    let (x21, y21) = (p2[0] - p1[0], p2[1] - p1[1]);
    let (x13, y13) = (p1[0] - p3[0], p1[1] - p3[1]);
    let den = y43 * x21 - x43 * y21;
    let ua = (x43 * y13 - y43 * x13) / den;
    let ub = (x21 * y13 - y21 * x13) / den;
    let range = -VERTEX_SLACK..=1.0 + VERTEX_SLACK;
    (range.contains(&ua) && range.contains(&ub)).then(|| [p1[0] + x21 * ua, p1[1] + y21 * ua])
}

/// CIE 1931 xy of `xyz`: x = X / (X + Y + Z), y = Y / (X + Y + Z); (0, 0)
/// for X + Y + Z = 0 (colour-science's `XYZ_to_xy` on the CMFs).  Here, and
/// not from `models::cie_xyy`, so that colorimetry stays below the models.
fn chromaticity([x, y, z]: [f64; 3]) -> [f64; 2] {
    let sum = x + y + z;
    if sum == 0.0 {
        return [0.0, 0.0];
    }
    [x / sum, y / sum]
}

/// The spectral locus in xy, one point per CMF wavelength (computed once).
fn locus(observer: Observer) -> &'static [[f64; 2]] {
    static C1931: OnceLock<Vec<[f64; 2]>> = OnceLock::new();
    static C1964: OnceLock<Vec<[f64; 2]>> = OnceLock::new();
    let cell = match observer {
        Observer::Cie1931 => &C1931,
        Observer::Cie1964 => &C1964,
    };
    cell.get_or_init(|| {
        let c = observer.cmfs();
        (0..c.shape().len())
            .map(|i| chromaticity([c.x_bar()[i], c.y_bar()[i], c.z_bar()[i]]))
            .collect()
    })
}

/// The nearest locus sample to where the segment `xy_n → end` meets the
/// closed locus, and the meeting point; `None` if it misses.
fn closest_locus_wavelength(
    xy_n: [f64; 2],
    end: [f64; 2],
    locus: &[[f64; 2]],
) -> Option<(usize, [f64; 2])> {
    let n = locus.len();
    // The closed locus: every sample to its predecessor, and the purple line.
    let mut hit: Option<[f64; 2]> = None;
    for j in 1..=n {
        let (a, b) = if j == n {
            (locus[0], locus[n - 1])
        } else {
            (locus[j], locus[j - 1])
        };
        if let Some(p) = intersect(xy_n, end, a, b) {
            hit = Some(match hit {
                None => p,
                Some(q) => [q[0].min(p[0]), q[1].min(p[1])],
            });
        }
    }
    let p = hit?;
    let nearest = (0..n)
        .min_by(|&i, &k| distance(p, locus[i]).total_cmp(&distance(p, locus[k])))
        .expect("locus is not empty");
    Some((nearest, p))
}

/// Whether `p` lies inside the polygon of the locus closed by the purple line
/// (even–odd crossing rule).
fn inside_locus(p: [f64; 2], locus: &[[f64; 2]]) -> bool {
    let n = locus.len();
    let mut inside = false;
    for i in 0..n {
        let (a, b) = (locus[i], locus[(i + 1) % n]);
        if (a[1] > p[1]) != (b[1] > p[1]) {
            let x = a[0] + (p[1] - a[1]) / (b[1] - a[1]) * (b[0] - a[0]);
            if p[0] < x {
                inside = !inside;
            }
        }
    }
    inside
}

/// The 1931 locus for the white check (both observers' loci enclose the
/// same region to within a fraction of a percent; the check is coarse).
fn locus_for_check() -> &'static [[f64; 2]] {
    locus(Observer::Cie1931)
}

fn check(xy: [f64; 2], xy_n: [f64; 2]) -> Result<()> {
    for v in xy.iter().chain(&xy_n) {
        if !v.is_finite() {
            return Err(Error::OutOfDomain {
                what: "chromaticity",
                expected: "finite x and y",
                value: *v,
            });
        }
    }
    if !inside_locus(xy_n, locus_for_check()) {
        return Err(Error::OutOfDomain {
            what: "white x (the white lies outside the spectral locus)",
            expected: "a white inside the spectral locus and purple line",
            value: xy_n[0],
        });
    }
    if distance(xy, xy_n) == 0.0 {
        return Err(Error::OutOfDomain {
            what: "distance between the sample and the white",
            expected: "> 0: a sample at the white has no dominant wavelength",
            value: 0.0,
        });
    }
    Ok(())
}

fn dominant(
    xy: [f64; 2],
    xy_n: [f64; 2],
    observer: Observer,
    inverse: bool,
) -> Result<DominantWavelength> {
    check(xy, xy_n)?;
    let locus = locus(observer);
    let wavelengths = observer.cmfs().shape();
    let miss = || Error::OutOfDomain {
        what: "sample x (its ray from the white meets no part of the spectral locus)",
        expected: "a sample whose ray from the white crosses the locus",
        value: xy[0],
    };
    // The segment from the white to one unit beyond the sample (or, inverse,
    // one unit beyond the white away from the sample).
    let end = |inv: bool| {
        if inv {
            extend(xy, xy_n)
        } else {
            extend(xy_n, xy)
        }
    };
    let (i, xy_wl) = closest_locus_wavelength(xy_n, end(inverse), locus).ok_or_else(miss)?;
    let purple = intersect(xy_n, end(inverse), locus[0], locus[locus.len() - 1]).is_some();
    if purple {
        let (ir, xy_cwl) = closest_locus_wavelength(xy_n, end(!inverse), locus).ok_or_else(miss)?;
        return Ok(DominantWavelength {
            wavelength: -wavelengths.wavelength(ir),
            xy_wl,
            xy_cwl,
        });
    }
    Ok(DominantWavelength {
        wavelength: wavelengths.wavelength(i),
        xy_wl,
        xy_cwl: xy_wl,
    })
}

/// Dominant wavelength of `xy` against the white `xy_n` (CIE 1931 xy of both).
pub fn dominant_wavelength(
    xy: [f64; 2],
    xy_n: [f64; 2],
    observer: Observer,
) -> Result<DominantWavelength> {
    dominant(xy, xy_n, observer, false)
}

/// Complementary wavelength of `xy` against `xy_n` (negative for colours whose
/// complement is a purple).
pub fn complementary_wavelength(
    xy: [f64; 2],
    xy_n: [f64; 2],
    observer: Observer,
) -> Result<DominantWavelength> {
    dominant(xy, xy_n, observer, true)
}

/// Excitation purity p_e = |xy − xy_n| / |xy_d − xy_n|.
pub fn excitation_purity(xy: [f64; 2], xy_n: [f64; 2], observer: Observer) -> Result<f64> {
    let d = dominant_wavelength(xy, xy_n, observer)?;
    Ok(purity_from(&d, xy, xy_n))
}

fn purity_from(d: &DominantWavelength, xy: [f64; 2], xy_n: [f64; 2]) -> f64 {
    let far = distance(xy_n, d.xy_wl);
    if far == 0.0 {
        0.0
    } else {
        distance(xy_n, xy) / far
    }
}

/// Colorimetric purity p_c = p_e · y_d / y.
pub fn colorimetric_purity(xy: [f64; 2], xy_n: [f64; 2], observer: Observer) -> Result<f64> {
    let d = dominant_wavelength(xy, xy_n, observer)?;
    let pe = purity_from(&d, xy, xy_n);
    Ok(pe
        * if xy[1] == 0.0 {
            0.0
        } else {
            d.xy_wl[1] / xy[1]
        })
}

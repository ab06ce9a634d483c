//! ASTM E308-15 practice pieces: ASTM E2022-11 tristimulus weighting factors
//! for 10 and 20 nm data, the bandpass-edge fold of weights outside the data's
//! range, and the practice's 20 → 10 nm interpolation.
//!
//! The weighting factors are built from 1 nm CMFs × illuminant with Lagrange
//! interpolating coefficients (E2022 §7): 3-point (quadratic) on the first and
//! last interval, 4-point (cubic) on every inner one.  They reproduce
//! colour-science's `tristimulus_weighting_factors_ASTME2022` loop for loop.

use super::cmfs::Observer;
use crate::error::{Error, Result};
use crate::spectra::{SampledSpectrum, SpectralShape};

/// ASTM E2022-11 tristimulus weighting factors `W[band] = [W_x, W_y, W_z]` for
/// data at `interval` nm (whole) starting at `range.0`, from the observer's
/// 1 nm CMFs over `range` (whole nm inside 360–830) and `illuminant` aligned
/// to the same 1 nm grid.  When `range` is not a whole number of intervals the
/// 1 nm samples past the last band are added to it, as E2022 does.
///
/// Normalised so that Σ W_y = 100, or multiplied by `k` when given — the same
/// definition as colour-science's `tristimulus_weighting_factors_ASTME2022`.
pub fn tristimulus_weighting_factors(
    observer: Observer,
    illuminant: &SampledSpectrum,
    range: (f64, f64),
    interval: usize,
    k: Option<f64>,
) -> Result<Vec<[f64; 3]>> {
    let cmfs = observer.cmfs();
    let whole = |v: f64| (v - v.round()).abs() < 1e-9;
    let (lo, hi) = (cmfs.shape().start(), cmfs.shape().end());
    let (start, end) = range;
    if !(whole(start) && whole(end) && start >= lo && end <= hi) {
        return Err(Error::OutOfDomain {
            what: "weighting-factor range",
            expected: "whole nm within 360..=830",
            value: if whole(start) && start >= lo {
                end
            } else {
                start
            },
        });
    }
    if interval == 0 {
        return Err(Error::AstmE308Interval { got: "0 nm".into() });
    }
    let grid = SpectralShape::new(start, end, 1.0)?;
    let bands = grid.len().div_ceil(interval);
    if bands < 3 {
        return Err(Error::AstmE308TooShort {
            interval: interval as f64,
            needed: 3,
            got: bands,
        });
    }
    let s = illuminant.align(grid)?;
    let offset = (start - lo).round() as usize;
    let comps = cmfs.components().map(|c| &c[offset..offset + grid.len()]);
    let mut w = weighting_factors(comps, s.values(), interval);
    let k = match k {
        Some(k) => k,
        None => {
            let sum_y: f64 = w.iter().map(|v| v[1]).sum();
            if sum_y.is_nan() || sum_y <= 0.0 {
                return Err(Error::ZeroNormalisation {
                    what: "Σ W_y of the weighting factors",
                    value: sum_y,
                });
            }
            100.0 / sum_y
        }
    };
    for v in &mut w {
        for c in v.iter_mut() {
            *c *= k;
        }
    }
    Ok(w)
}

/// Fold weights whose first band is at `weights_start` (and whose range ends
/// at `weights_end`), `interval` nm apart, into the data range `data`
/// (ASTM E308-15 §7.3.2.1): rows before the data are added to its first row,
/// rows after it to its last — colour-science's
/// `adjust_tristimulus_weighting_factors_ASTME308`, index arithmetic included.
pub fn adjust_weighting_factors(
    w: &[[f64; 3]],
    weights_start: f64,
    weights_end: f64,
    interval: f64,
    data: (f64, f64),
) -> Result<Vec<[f64; 3]>> {
    if !(interval.is_finite() && interval > 0.0) {
        return Err(Error::InvalidInterval(interval));
    }
    let start_index = ((data.0 - weights_start) / interval).trunc();
    let end_index = ((weights_end - data.1) / interval).trunc();
    let invalid = |value: f64| Error::OutOfDomain {
        what: "data range for adjusting weighting factors",
        expected: "a range inside the weights' range",
        value,
    };
    let bad = |v: f64| v.is_nan() || v < 0.0 || v >= w.len() as f64;
    if bad(start_index) || bad(end_index) {
        return Err(invalid(if bad(start_index) { data.0 } else { data.1 }));
    }
    let (first, skip_end) = (start_index as usize, end_index as usize);
    if first + skip_end >= w.len() {
        return Err(invalid(data.0));
    }
    Ok(fold_to_range(w, first, w.len() - 1 - skip_end))
}

/// Lagrange basis coefficients L_j(r), j = 0..n, for nodes 0, 1, …, n−1.
fn lagrange_coefficients(r: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|j| {
            (0..n)
                .filter(|&i| i != j)
                .map(|i| (r - i as f64) / (j as f64 - i as f64))
                .product()
        })
        .collect()
}

/// E2022 coefficients for the `interval − 1` points inside one interval:
/// boundary intervals use 3 nodes (r in (0, 1)), inner ones 4 nodes (r in (1, 2)).
fn lagrange_table(interval: usize, inner: bool) -> Vec<Vec<f64>> {
    let n = interval - 1;
    let (a, b) = (1.0 / interval as f64, 1.0 - 1.0 / interval as f64);
    let step = if n > 1 { (b - a) / (n - 1) as f64 } else { 0.0 };
    (0..n)
        .map(|k| {
            let r = if k + 1 == n { b } else { a + k as f64 * step };
            if inner {
                lagrange_coefficients(r + 1.0, 4)
            } else {
                lagrange_coefficients(r, 3)
            }
        })
        .collect()
}

/// Unnormalised E2022 weighting factors `W[band][xyz]` for data at `interval`
/// nm starting at the first 1 nm sample, from 1 nm `cmfs` (x̄, ȳ, z̄) and
/// illuminant `s` on the same grid.
///
/// Multiply by `100 / Σ W_y` (or an explicit k) to normalise.
///
/// The loops keep E2022's (and colour-science's) index arithmetic, and so its
/// order of summation, rather than iterator style.
#[allow(clippy::needless_range_loop)]
pub(crate) fn weighting_factors(cmfs: [&[f64]; 3], s: &[f64], interval: usize) -> Vec<[f64; 3]> {
    let w_c = s.len();
    let c_c = lagrange_table(interval, false);
    let c_b = lagrange_table(interval, true);
    let r_c = c_b.len();
    let w_lif = w_c - (w_c - 1) % interval - 1 - r_c;
    let mut w: Vec<[f64; 3]> = (0..w_c)
        .step_by(interval)
        .map(|i| [0, 1, 2].map(|c| s[i] * cmfs[c][i]))
        .collect();
    let i_c = w.len();
    let i_cm = i_c - 1;
    for c in 0..3 {
        let sy = |h: usize| s[h] * cmfs[c][h];
        for h in 0..r_c {
            for g in 0..3 {
                w[g][c] += c_c[h][g] * sy(h + 1);
            }
        }
        for h in 0..r_c {
            for g in (i_cm - 2..=i_cm).rev() {
                w[g][c] += c_c[r_c - h - 1][i_cm - g] * sy(h + w_lif);
            }
        }
        for h in 0..i_c.saturating_sub(3) {
            for g in 0..r_c {
                let w_i = (r_c + 1) * (h + 1) + 1 + g;
                for (j, coefficient) in c_b[g].iter().enumerate() {
                    w[h + j][c] += coefficient * sy(w_i);
                }
            }
        }
        for h in (w_c - (w_c - 1) % interval)..w_c {
            w[i_cm][c] += sy(h);
        }
    }
    w
}

/// Fold the weights of bands before `first` into band `first` and of bands
/// after `last` into band `last` (ASTM E308-15 §7.3.2.1, "bandpass edge"),
/// returning bands `first..=last`.
pub(crate) fn fold_to_range(w: &[[f64; 3]], first: usize, last: usize) -> Vec<[f64; 3]> {
    let mut out = w[first..=last].to_vec();
    let add = |acc: &mut [f64; 3], v: &[f64; 3]| {
        for c in 0..3 {
            acc[c] += v[c];
        }
    };
    for v in &w[..first] {
        add(&mut out[0], v);
    }
    let n = out.len();
    for v in w[last + 1..].iter().rev() {
        add(&mut out[n - 1], v);
    }
    out
}

/// ASTM E308-15 §7.3.3: 20 nm data to 10 nm.  One point is added beyond each
/// end by quadratic extrapolation (3v₀ − 3v₁ + v₂), then every midpoint is
/// (−v₋₁ + 9v₀ + 9v₁ − v₂) / 16.  Needs at least 3 samples.
pub(crate) fn interpolate_20_to_10(v: &[f64]) -> Vec<f64> {
    let m = v.len();
    let before = 3.0 * v[0] - 3.0 * v[1] + v[2];
    let after = v[m - 3] - 3.0 * v[m - 2] + 3.0 * v[m - 1];
    let at = |k: isize| -> f64 {
        if k < 0 {
            before
        } else if k as usize >= m {
            after
        } else {
            v[k as usize]
        }
    };
    let mut out = Vec::with_capacity(2 * m - 1);
    for (k, &vk) in v.iter().enumerate() {
        out.push(vk);
        if k + 1 < m {
            let k = k as isize;
            out.push(
                -0.0625 * at(k - 1) + 0.5625 * at(k) + 0.5625 * at(k + 1) - 0.0625 * at(k + 2),
            );
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lagrange_coefficients_sum_to_one_and_interpolate_nodes() {
        for r in [0.1, 0.5, 1.3, 2.0] {
            for n in [3, 4] {
                let c = lagrange_coefficients(r, n);
                assert!((c.iter().sum::<f64>() - 1.0).abs() < 1e-14);
            }
        }
        assert_eq!(lagrange_coefficients(1.0, 4), vec![0.0, 1.0, 0.0, 0.0]);
    }

    #[test]
    fn twenty_to_ten_is_exact_for_cubics_inside_and_quadratics_at_the_ends() {
        // The four-point midpoint is exact for cubics; the end extrapolation
        // 3v₀ − 3v₁ + v₂ only for quadratics.
        let cubic = |t: f64| 1.0 + 0.5 * t - 0.25 * t * t + 0.125 * t * t * t;
        let quadratic = |t: f64| 1.0 + 0.5 * t - 0.25 * t * t;
        for (p, inner_only) in [(&cubic as &dyn Fn(f64) -> f64, true), (&quadratic, false)] {
            let v: Vec<f64> = (0..6).map(|k| p(k as f64)).collect();
            let out = interpolate_20_to_10(&v);
            assert_eq!(out.len(), 11);
            for (i, o) in out.iter().enumerate() {
                if inner_only && (i == 1 || i == 9) {
                    continue;
                }
                assert!((o - p(i as f64 / 2.0)).abs() < 1e-12, "{i}");
            }
        }
    }

    #[test]
    fn folding_keeps_the_sum() {
        let w: Vec<[f64; 3]> = (0..10).map(|i| [i as f64, 1.0, 2.0]).collect();
        let f = fold_to_range(&w, 2, 6);
        assert_eq!(f.len(), 5);
        let total: f64 = f.iter().map(|v| v[0]).sum();
        assert_eq!(total, 45.0);
        assert_eq!(f[0][0], 0.0 + 1.0 + 2.0);
        assert_eq!(f[4][0], 6.0 + 7.0 + 8.0 + 9.0);
    }
}

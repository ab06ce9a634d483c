//! The Gauss-Newton fit of the coefficients to one colour, in CIELAB, and
//! its round-trip error ([`Fitter`]).

use super::sigmoid::{Coefficients, LAMBDA_MAX, LAMBDA_MIN, sigmoid, sigmoid_derivative};
use crate::colorimetry::Observer;
use crate::data;
use crate::difference::{ParametricFactors, delta_e_cie2000};
use crate::error::{Error, Result};
use crate::models::cie_lab::xyz_to_lab;
use crate::models::rgb::RgbColourspace;
use crate::recovery::round_trip::check_rgb;
use crate::spectra::SampledSpectrum;

/// Largest |normalised coefficient| the optimiser allows.  Colours on the
/// boundary of the object-colour solid need ever sharper sigmoids, and dark
/// colours |c| ∝ 1/√z (≈ 1e4 at z ≈ 2e-6 for saturated ones: a cap of 1e4
/// left the darkest table nodes unconverged); beyond 1e6 the spectrum is a
/// box function to within f64 anyway.
pub const MAX_COEFFICIENT: f64 = 1.0e6;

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
    /// Hermite tangents ([`build_table_with`](super::build_table_with)).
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

pub(super) fn check_bound(max_delta_e: f64) -> Result<()> {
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

pub(super) fn bounded(fit: Fit, max_delta_e: f64) -> Result<Fit> {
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
pub(super) fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> Option<[f64; 3]> {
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

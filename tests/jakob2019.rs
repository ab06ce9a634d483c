//! Jakob & Hanika (2019): round trips through the committed sRGB table,
//! failure outside the gamut, robustness, and the colour-science cross-check
//! (`tests/reference/colour_jakob2019.json`, from
//! `tests/reference/generate_colour_jakob2019.py`).

use prism::Error;
use prism::colorimetry::{Observer, Tristimulus, TristimulusMethod};
use prism::difference::{ParametricFactors, delta_e_cie2000};
use prism::models::cie_lab::xyz_to_lab;
use prism::models::rgb::{self, RgbColourspace};
use prism::recovery::jakob2019::{
    Coefficients, Fitter, Jakob2019, RESOLUTION, SAMPLE_WAVELENGTHS, Table, eval, fit, sigmoid,
};
use prism::spectra::{SampledSpectrum, SpectralShape};
use proptest::prelude::*;

mod common;
use common::Rng;

fn srgb() -> &'static RgbColourspace {
    rgb::colourspace("srgb").unwrap()
}

/// Round trip computed independently of the module: the spectrum on the
/// 1 nm CMF grid → prism's Tristimulus (D65, Integration) → CIELAB relative
/// to the perfect reflector; the target through sRGB's matrix, relative to
/// RGB (1, 1, 1); ΔE2000.
struct RoundTrip {
    t: Tristimulus,
    white_spectral: [f64; 3],
    white_target: [f64; 3],
}

impl RoundTrip {
    fn new() -> Self {
        let d65 = prism::data::illuminant("D65").unwrap();
        let t =
            Tristimulus::new(Observer::Cie1931, Some(d65), TristimulusMethod::Integration).unwrap();
        let ones = SampledSpectrum::constant(SpectralShape::CMFS, 1.0).unwrap();
        let white_spectral = t.xyz(&ones).unwrap().to_array().map(|v| v / 100.0);
        let white_target = srgb().rgb_to_xyz([1.0; 3]);
        RoundTrip {
            t,
            white_spectral,
            white_target,
        }
    }

    fn delta_e(&self, c: &Coefficients, rgb: [f64; 3]) -> f64 {
        let sd = c.spectrum(SpectralShape::CMFS).unwrap();
        let xyz = self.t.xyz(&sd).unwrap().to_array().map(|v| v / 100.0);
        let lab = xyz_to_lab(xyz, self.white_spectral);
        let target = xyz_to_lab(srgb().rgb_to_xyz(rgb), self.white_target);
        delta_e_cie2000(target, lab, ParametricFactors::REFERENCE)
    }
}

fn grid(steps: usize) -> Vec<[f64; 3]> {
    let mut out = Vec::new();
    for r in 0..steps {
        for g in 0..steps {
            for b in 0..steps {
                out.push([r, g, b].map(|v| v as f64 / (steps - 1) as f64));
            }
        }
    }
    out
}

#[test]
fn sigmoid_and_coefficients() {
    assert_eq!(sigmoid(0.0), 0.5);
    assert_eq!(sigmoid(f64::INFINITY), 1.0);
    assert_eq!(sigmoid(f64::NEG_INFINITY), 0.0);
    assert!((sigmoid(1.0) - (0.5 + 0.5 / 2f64.sqrt())).abs() < 1e-15);
    // colour-science's sd_Jakob2019 docstring example.
    let c = Coefficients::new(-9e-05, 8.5e-02, -20.0);
    for (l, r) in [
        (400.0, 0.3143046),
        (500.0, 0.5),
        (600.0, 0.0931332),
        (700.0, 0.0114118),
    ] {
        assert!((eval(&c, l) - r).abs() < 1e-6, "{l}: {}", eval(&c, l));
    }
    // Normalised ↔ dimensional.
    let n = c.normalised();
    let back = Coefficients::from_normalised(n);
    for l in [360.0, 555.0, 830.0] {
        assert!((back.eval(l) - c.eval(l)).abs() < 1e-12);
    }
    // Flat spectra.
    for r in [0.0, 0.18, 0.5, 1.0] {
        assert!((Coefficients::constant(r).eval(550.0) - r).abs() < 1e-12);
    }
    // eval_into / f32 agree with eval.
    let wl: Vec<f64> = (0..32).map(|i| 380.0 + 12.5 * i as f64).collect();
    let mut out = vec![0.0; 32];
    c.eval_into(&wl, &mut out);
    let wl32: Vec<f32> = wl.iter().map(|&v| v as f32).collect();
    let mut out32 = vec![0.0f32; 32];
    c.eval_into_f32(&wl32, &mut out32);
    for i in 0..32 {
        assert_eq!(out[i], c.eval(wl[i]));
        assert!((out32[i] as f64 - out[i]).abs() < 1e-5);
    }
}

#[test]
fn embedded_table_is_the_documented_format() {
    let t = Table::srgb();
    assert_eq!(t.resolution(), RESOLUTION);
    assert_eq!(t.scale()[0], 0.0);
    assert_eq!(t.scale()[63], 1.0);
    for l in 0..3 {
        let bytes = t.part_to_bytes(l).unwrap();
        assert_eq!(bytes.len(), 20 + 8 * 64 + 12 * 64 * 64 * 64);
        assert!(bytes.len() < 5 * 1024 * 1024);
        assert_eq!(&bytes[0..4], b"PJH3");
        let tangents = t.tangents_to_bytes(l).unwrap();
        assert_eq!(tangents.len(), 12 + 18 * 64 * 64 * 64);
        assert!(tangents.len() < 5 * 1024 * 1024);
        assert_eq!(&tangents[0..4], b"PJT1");
    }
    // A few nodes re-fitted from scratch agree with the table's colour.
    let f = Fitter::new(srgb()).unwrap();
    for (l, k, j, i) in [
        (0, 40, 10, 50),
        (1, 63, 0, 0),
        (2, 20, 63, 31),
        (0, 12, 5, 5),
    ] {
        let z = t.scale()[k] as f64;
        let mut c = [0.0; 3];
        c[l] = z;
        c[(l + 1) % 3] = t.xy_nodes()[i] as f64 * z;
        c[(l + 2) % 3] = t.xy_nodes()[j] as f64 * z;
        let node = Coefficients::from_normalised(t.node(l, k, j, i).unwrap().map(f64::from));
        assert!(f.delta_e(&node, c) < 1e-3, "node {l} {k} {j} {i}");
    }
    // Corrupt input is an error, not a panic.
    let parts = [0, 1, 2].map(|l| t.part_to_bytes(l).unwrap());
    let tangents = [0, 1, 2].map(|l| t.tangents_to_bytes(l).unwrap());
    let [p0, p1, p2] = [&parts[0][..], &parts[1], &parts[2]];
    let [t0, t1, t2] = [&tangents[0][..], &tangents[1], &tangents[2]];
    assert_eq!(&Table::from_bytes([p0, p1, p2], [t0, t1, t2]).unwrap(), t);
    assert!(Table::from_bytes([&p0[..100], p1, p2], [t0, t1, t2]).is_err());
    assert!(Table::from_bytes([p0, p0, p2], [t0, t1, t2]).is_err()); // channel mismatch
    assert!(Table::from_bytes([p0, p1, p2], [t0, t0, t2]).is_err());
    assert!(Table::from_bytes([p0, p1, p2], [&t0[..12], t1, t2]).is_err());
    assert!(Table::from_bytes([p0, p1, p2], [p0, t1, t2]).is_err());
}

/// The stored tangents are the derivatives of the fit: for a few nodes,
/// d(q √z)/dv (q the quadratic at the table's sample wavelengths) by
/// central differences of fresh fits at v ± 1e-6 · spacing, against the
/// table's (f16: 2⁻¹¹ relative, plus the differences' own error).
/// Measured worst 4.1e-4 of the largest tangent component; bound 2e-3.
#[test]
fn stored_tangents_are_the_fits_derivatives() {
    let t = Table::srgb();
    let f = Fitter::new(srgb()).unwrap();
    let n = t.resolution();
    let tw = SAMPLE_WAVELENGTHS.map(|l| (l - 360.0) / 470.0);
    let mut worst = 0.0f64;
    for (l, k, j, i) in [
        (0, 40, 10, 50),
        (1, 30, 5, 60),
        (2, 20, 33, 31),
        (0, 12, 5, 5),
        (1, 50, 40, 2),
    ] {
        let bytes = t.tangents_to_bytes(l).unwrap();
        let idx = (k * n + j) * n + i;
        let stored = |axis: usize, q: usize| {
            let o = 12 + 18 * idx + 6 * axis + 2 * q;
            half::f16::from_le_bytes([bytes[o], bytes[o + 1]]).to_f64()
        };
        let node_v = [t.xy_nodes()[i], t.xy_nodes()[j], t.scale()[k]].map(f64::from);
        let at = [i, j, k];
        let start = Coefficients::from_normalised(t.node(l, k, j, i).unwrap().map(f64::from));
        let g = |v: [f64; 3]| {
            let (x, y, z) = (v[0], v[1], v[2]);
            let mut rgb = [0.0; 3];
            rgb[l] = z;
            rgb[(l + 1) % 3] = x * z;
            rgb[(l + 2) % 3] = y * z;
            let [a, b, c] = f.fit(rgb, Some(start)).coefficients.normalised();
            tw.map(|t| ((a * t + b) * t + c) * z.sqrt())
        };
        for axis in 0..3 {
            let nodes: Vec<f64> = if axis == 2 { t.scale() } else { t.xy_nodes() }
                .iter()
                .map(|&v| v as f64)
                .collect();
            let spacing = nodes[(at[axis] + 1).min(n - 1)] - nodes[at[axis] - 1];
            let h = 1e-6 * spacing;
            let (mut up, mut down) = (node_v, node_v);
            up[axis] += h;
            down[axis] -= h;
            let (gu, gd) = (g(up), g(down));
            let want: Vec<f64> = (0..3)
                .map(|q| (gu[q] - gd[q]) / (2.0 * h) * spacing)
                .collect();
            let scale = want.iter().fold(1e-12f64, |m, v| m.max(v.abs()));
            for (q, want) in want.iter().enumerate() {
                worst = worst.max((stored(axis, q) - want).abs() / scale);
            }
        }
    }
    println!("stored tangents vs differences of fits: {worst:e} of the largest");
    assert!(worst <= 2e-3, "{worst}");
}

#[test]
fn round_trip_over_the_srgb_cube_via_the_table() {
    let rt = RoundTrip::new();
    let j = Jakob2019::srgb();
    let (mut max, mut sum, mut worst) = (0.0f64, 0.0, [0.0; 3]);
    let (mut max_refined, mut over) = (0.0f64, 0);
    let points = grid(17);
    for &c in &points {
        let r = j.recover(c);
        let e = rt.delta_e(&r.coefficients, c);
        // The module's own error is the independent one.
        assert!((e - r.delta_e).abs() < 1e-6, "{c:?}: {e} vs {}", r.delta_e);
        assert!(e.is_finite());
        if e > max {
            max = e;
            worst = c;
        }
        sum += e;
        if e > 0.01 {
            over += 1;
        }
        // Table + refinement (the bounded path) reaches 0.01 everywhere.
        let b = j.recover_bounded(c, 0.01).unwrap();
        let eb = rt.delta_e(&b.coefficients, c);
        max_refined = max_refined.max(eb);
    }
    let mean = sum / points.len() as f64;
    println!(
        "17³ via table (lookup + tricubic): ΔE2000 max {max:.4} at {worst:?}, mean {mean:.5}, \
         {over} of {} above 0.01; table + refinement: max {max_refined:.2e}",
        points.len()
    );
    // On the grid, tricubic interpolation at resolution 64 meets issue 4's
    // target (measured: max 4.0e-4, mean 5.3e-5; see the module docs).
    assert!(max <= 0.01, "max {max}");
    assert!(over == 0, "{over} above 0.01");
    assert!(mean < 1e-4, "mean {mean}");
    assert!(max_refined <= 0.01, "refined max {max_refined}");
    // Greys are exact (flat spectra).
    for v in [0.0, 0.01, 0.18, 0.5, 0.9, 1.0] {
        assert!(j.recover([v; 3]).delta_e < 1e-3, "grey {v}");
    }
}

/// Off the grid: random colours inside the cube, half of them pushed towards
/// black and towards saturation (each channel to a random power 1…5), where
/// the table is weakest.  Issue 4's target, ΔE2000 ≤ 0.01 everywhere in the
/// gamut, over 200 000 such colours: measured max 0.0044 (none above 0.01;
/// 2 000 000 with `cargo run --release --example jakob_accuracy 2000000`).
/// Before the exact tangents, the log-z-denser z nodes and the q √z
/// interpolation the worst was 0.016, and with the paper's uniform x, y
/// nodes 3.1.
#[test]
fn round_trip_at_random_inside_the_cube() {
    let j = Jakob2019::srgb();
    let mut rng = Rng::xorshift64(0x9e37_79b9_7f4a_7c15);
    let n = 200_000;
    let (mut max, mut over, mut worst) = (0.0f64, 0usize, [0.0; 3]);
    for i in 0..n {
        let c = rng.uniform3();
        let p = if i % 2 == 0 { 1.0 } else { rng.range(1.0, 5.0) };
        let c = c.map(|v| v.powf(p));
        let e = j.recover(c).delta_e;
        assert!(e.is_finite(), "{c:?}");
        if e > max {
            max = e;
            worst = c;
        }
        over += (e > 0.01) as usize;
    }
    println!("{n} random in-cube colours: ΔE2000 max {max:.4} at {worst:?}, {over} above 0.01");
    assert!(max <= 0.01, "max {max} at {worst:?}");
    assert_eq!(over, 0, "{over} of {n} above 0.01");
}

/// Next to white and along the greys, where uniform random colours almost
/// never land and the table's cells are smallest: issue 4's ΔE2000 ≤ 0.01
/// must hold there too.  Before whitish colours were looked up as their
/// complement the worst within 1e-3 of white was 60 (and 4.8 with the
/// first table).  Measured, 20 000 colours per band (each channel within
/// the band of 1): max 5.7e-5 (0.1), 1.8e-4 (1e-2), 4.1e-4 (1e-3), 2.3e-3
/// (1e-5); within 0.1 % of a grey, 5.7e-4.
#[test]
fn round_trip_next_to_white_and_grey() {
    let j = Jakob2019::srgb();
    let mut rng = Rng::xorshift64(0x1234_5678_9abc_def1);
    for width in [0.1, 1e-2, 1e-3, 1e-5] {
        let mut max = 0.0f64;
        for _ in 0..20_000 {
            let c = [0; 3].map(|_| 1.0 - width * rng.uniform());
            max = max.max(j.recover(c).delta_e);
        }
        println!("within {width:e} of white: ΔE2000 max {max:.2e}");
        assert!(max <= 0.01, "within {width} of white: {max}");
    }
    let mut max = 0.0f64;
    for _ in 0..20_000 {
        let g = rng.uniform();
        let c = [
            g,
            g * (1.0 - 1e-3 * rng.uniform()),
            g * (1.0 - 1e-3 * rng.uniform()),
        ];
        max = max.max(j.recover(c).delta_e);
    }
    println!("within 0.1 % of grey: ΔE2000 max {max:.2e}");
    assert!(max <= 0.01, "grey {max}");
}

/// Very dark colours: the largest channel log-uniform in 1e-7 … 1e-4
/// (linear sRGB; below 1/255 of the 8-bit code 1), the others uniform
/// below it — dark purples with a channel near 0 are the table's hardest
/// cells.  Issue 4's 0.01 holds: measured max 0.0089 over 500 000 (`cargo
/// run --release --example jakob_accuracy 2000000`).  Before the tangents
/// were limited to their secants the worst was 0.13 (and, before the
/// interpolant was limited to its cell, 31).  The bounded path stays at
/// ≤ 0.01 too.
#[test]
fn round_trip_very_dark() {
    let j = Jakob2019::srgb();
    let mut rng = Rng::xorshift64(0x9876_5432_1fed_cba9);
    let n = 20_000;
    let (mut max, mut over, mut max_bounded) = (0.0f64, 0usize, 0.0f64);
    for _ in 0..n {
        let z = rng.range(1e-7f64.ln(), 1e-4f64.ln()).exp();
        let c = rng.uniform3().map(|v| v * z);
        let e = j.recover(c).delta_e;
        max = max.max(e);
        over += (e > 0.01) as usize;
        max_bounded = max_bounded.max(j.recover_bounded(c, 0.01).unwrap().delta_e);
    }
    println!(
        "{n} very dark: ΔE2000 max {max:.4}, {over} above 0.01; bounded max {max_bounded:.2e}"
    );
    assert!(max <= 0.01, "max {max}");
    assert_eq!(over, 0, "{over} of {n} above 0.01");
    assert!(max_bounded <= 0.01, "bounded {max_bounded}");
}

/// The symmetry the table's complement lookup rests on: S(−q) = 1 − S(q)
/// and RGB (1, 1, 1) is the perfect reflector, so the negated fit of
/// 1 − rgb is as good a fit of rgb.  Over 300 random in-cube colours the
/// two round trips differ by at most 1.6e-10 ΔE2000; bound 1e-6.
#[test]
fn complement_fit_negated_fits_the_colour() {
    let f = Fitter::new(srgb()).unwrap();
    let mut rng = Rng::xorshift64(0x2545_f491_4f6c_dd1d);
    let mut worst = 0.0f64;
    for _ in 0..300 {
        let c = rng.uniform3();
        let complement = f.fit(c.map(|v| 1.0 - v), None);
        let [a, b, cc] = complement.coefficients.normalised();
        let negated = Coefficients::from_normalised([-a, -b, -cc]);
        let direct = f.fit(c, None);
        let e = f.delta_e(&negated, c);
        worst = worst.max((e - direct.delta_e).abs());
    }
    println!("negated complement fit vs direct fit: {worst:e}");
    assert!(worst <= 1e-6, "{worst}");
}

fn bt2020_in_srgb(rgb2020: [f64; 3]) -> [f64; 3] {
    let bt2020 = rgb::colourspace("bt2020").unwrap();
    srgb().xyz_to_rgb(bt2020.rgb_to_xyz(rgb2020))
}

#[test]
fn out_of_gamut_is_reported_and_bounded_errs() {
    let j = Jakob2019::srgb();
    let f = j.fitter();
    let cases = [
        ("BT.2020 red", bt2020_in_srgb([1.0, 0.0, 0.0])),
        ("BT.2020 green", bt2020_in_srgb([0.0, 1.0, 0.0])),
        ("BT.2020 blue", bt2020_in_srgb([0.0, 0.0, 1.0])),
        ("BT.2020 green 0.5", bt2020_in_srgb([0.0, 0.5, 0.0])),
        ("above 1", [1.5, 0.2, 0.2]),
        ("white 2", [2.0, 2.0, 2.0]),
    ];
    for (name, c) in cases {
        let table = j.recover(c);
        let best = f.fit(c, Some(table.coefficients));
        println!(
            "{name:18} rgb {c:.3?}: table ΔE00 {:.3}, direct fit ΔE00 {:.3}",
            table.delta_e, best.delta_e
        );
        assert!(table.delta_e.is_finite() && best.delta_e.is_finite());
        assert!(
            best.delta_e > 0.05,
            "{name} is not reachable: {}",
            best.delta_e
        );
        match j.recover_bounded(c, 0.01) {
            Err(Error::OutOfDomain { value, .. }) => assert!(value > 0.01),
            other => panic!("{name}: expected OutOfDomain, got {other:?}"),
        }
        assert!(f.fit_bounded(c, None, 0.01).is_err());
        assert!(j.spectrum_bounded(c, SpectralShape::CMFS, 0.01).is_err());
        let (sd, e) = j.spectrum(c, SpectralShape::CMFS).unwrap();
        assert_eq!(e, table.delta_e);
        assert!(sd.values().iter().all(|v| (0.0..=1.0).contains(v)));
    }
    // Negative components can still be a reflectance's colour (sRGB's gamut
    // is not the object-colour solid): the clamped table lookup is wrong and
    // says so; the bounded path refines it by a direct fit.
    let c = [-0.2, 0.5, 0.2];
    assert!(j.recover(c).delta_e > 1.0);
    let r = j.recover_bounded(c, 0.01).unwrap();
    assert!(r.delta_e < 1e-4);
    println!(
        "negative {c:?}: table ΔE00 {:.3}, bounded (refined) {:.1e}",
        j.recover(c).delta_e,
        r.delta_e
    );
    // Bounds are validated.
    assert!(j.recover_bounded([0.5; 3], f64::NAN).is_err());
    assert!(j.recover_bounded([0.5; 3], -1.0).is_err());
    // Bright colours are fine as an unbounded (scaled) spectrum.
    let s = j.recover_unbounded([2.0, 1.0, 0.5]);
    assert_eq!(s.scale, 4.0);
    assert!(s.delta_e < 0.05, "{}", s.delta_e);
    assert!(j.recover_unbounded([0.0; 3]).delta_e < 1e-6);
}

#[test]
fn direct_fit_of_single_colours() {
    let rt = RoundTrip::new();
    for c in [
        [0.9, 0.1, 0.05],
        [0.05, 0.6, 0.9],
        [1.0, 1.0, 0.0],
        [0.001, 0.0, 0.0],
    ] {
        let r = fit(c, srgb(), None).unwrap();
        assert!(r.delta_e < 1e-4, "{c:?}: {}", r.delta_e);
        assert!((rt.delta_e(&r.coefficients, c) - r.delta_e).abs() < 1e-6);
    }
    // Another colourspace (its own illuminant): Display P3, D65.
    let p3 = rgb::colourspace("display-p3").unwrap();
    let r = fit([0.2, 0.7, 0.3], p3, None).unwrap();
    assert!(r.delta_e < 1e-4);
}

#[test]
fn no_panic_no_nan_on_hostile_input() {
    let j = Jakob2019::srgb();
    let f = j.fitter();
    let hostile = [
        f64::NAN,
        f64::INFINITY,
        f64::NEG_INFINITY,
        1e300,
        -1e300,
        1e-300,
        -0.0,
        5.0,
    ];
    for &a in &hostile {
        for &b in &[0.0, 0.5, a] {
            let c = [a, b, 0.25];
            let k = j.lookup(c);
            for l in [360.0, 550.0, 830.0] {
                let v = k.eval(l);
                assert!((0.0..=1.0).contains(&v), "{c:?} → {v}");
            }
            let r = j.recover(c);
            assert!(!r.delta_e.is_nan());
            let fr = f.fit(c, None);
            assert!(!fr.delta_e.is_nan());
            let v = fr.coefficients.eval(550.0);
            assert!((0.0..=1.0).contains(&v));
            let u = j.recover_unbounded(c);
            assert!(!u.delta_e.is_nan() && !u.eval(550.0).is_nan());
            if !a.is_finite() {
                assert!(j.recover_bounded(c, 1.0).is_err());
                assert_eq!(r.delta_e, f64::INFINITY);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]
    #[test]
    fn any_rgb_gives_a_reflectance_and_an_error(r in -2.0f64..3.0, g in -2.0f64..3.0, b in -2.0f64..3.0) {
        let j = Jakob2019::srgb();
        let c = [r, g, b];
        let rec = j.recover(c);
        prop_assert!(rec.delta_e.is_finite());
        for l in [380.0, 480.0, 580.0, 680.0, 780.0] {
            let v = rec.coefficients.eval(l);
            prop_assert!((0.0..=1.0).contains(&v));
        }
        let fitted = j.recover_best(c, 1e-3);
        prop_assert!(fitted.delta_e.is_finite());
        prop_assert!(fitted.delta_e <= rec.delta_e);
        if rgb::in_gamut(c, 0.0) {
            prop_assert!(rec.delta_e < 0.1);
            prop_assert!(fitted.delta_e < 1e-3);
        }
    }
}

// ---------------------------------------------------------------------------
// colour-science 0.4.7 cross-check.

#[derive(serde::Deserialize)]
struct Reference {
    colour_version: String,
    shape: [f64; 3],
    cases: Vec<Case>,
}

#[derive(serde::Deserialize)]
struct Case {
    name: String,
    kind: String,
    rgb: [f64; 3],
    xyz: [f64; 3],
    coefficients: [f64; 3],
    error_cie1976: f64,
    delta_e_cie2000: f64,
    sd_360_780_5: Vec<f64>,
}

#[test]
fn colour_science_round_trip_errors_are_of_the_same_order() {
    let text = include_str!("reference/colour_jakob2019.json");
    let reference: Reference = serde_json::from_str(text).unwrap();
    assert_eq!(reference.colour_version, "0.4.7");
    assert_eq!(reference.shape, [360.0, 780.0, 5.0]);
    let j = Jakob2019::srgb();
    let f = j.fitter();
    let shape = SpectralShape::new(360.0, 780.0, 5.0).unwrap();
    for case in &reference.cases {
        assert!((srgb().rgb_to_xyz(case.rgb)[1] - case.xyz[1]).abs() < 1e-12);
        let table = j.recover(case.rgb);
        let best = f.fit(case.rgb, Some(table.coefficients));
        let ours = best.coefficients.spectrum(shape).unwrap();
        let theirs = Coefficients::new(
            case.coefficients[0],
            case.coefficients[1],
            case.coefficients[2],
        )
        .spectrum(shape)
        .unwrap();
        let max_diff = ours
            .values()
            .iter()
            .zip(theirs.values())
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        let max_diff_sd = theirs
            .values()
            .iter()
            .zip(&case.sd_360_780_5)
            .fold(0.0f64, |m, (a, b)| m.max((a - b).abs()));
        assert!(max_diff_sd < 1e-9, "colour's coefficients reproduce its sd");
        println!(
            "{:14} {:12} colour ΔE00 {:8.4} (ΔE76 {:8.4}) | prism table {:8.4} fit {:8.4} | max |ΔR| {:.4}",
            case.name,
            case.kind,
            case.delta_e_cie2000,
            case.error_cie1976,
            table.delta_e,
            best.delta_e,
            max_diff
        );
        if case.kind == "in_gamut" {
            // colour stops at ΔE76 ≤ 0.023; prism's fit converges, its table
            // interpolates: the same order or better.
            assert!(case.delta_e_cie2000 < 0.03);
            assert!(best.delta_e <= case.delta_e_cie2000 + 1e-3);
            assert!(table.delta_e < 0.05);
            assert!(
                max_diff < 0.02,
                "{}: spectra differ by {max_diff}",
                case.name
            );
        } else {
            // Both end at their best fit, which prism reports: no worse than
            // colour's by more than a factor 2, and the same verdict on
            // whether a reflectance reaches the colour (ΔE00 < 0.05).
            let (a, b) = (best.delta_e, case.delta_e_cie2000);
            assert!(
                a <= 2.0 * b + 0.02,
                "{}: prism {a} vs colour {b}",
                case.name
            );
            assert_eq!(a < 0.05, b < 0.05, "{}: prism {a} vs colour {b}", case.name);
        }
    }
}

//! prism against palette 0.7 on the conversions of `benches/models.rs`
//! (the same inputs: 1e6 deterministic values, f64, D65, one thread),
//! timed here without criterion and with the largest difference between
//! the two results, printed as JSON for `benches/readme_numbers.py`
//! (XYZ → sRGB over the in-gamut inputs only: palette clamps the others
//! to [0, 1], prism leaves them unclamped).
//!
//! ```sh
//! cargo run --release --example bench_vs_palette [N]
//! ```
//!
//! Times are medians of 7 passes over the N elements. prism's sRGB uses
//! the IEC 61966-2-1 matrix (as colour-science), palette derives its own
//! from the primaries, so XYZ → sRGB differs by ~1e-4; the other
//! differences are rounding.

use std::hint::black_box;

use palette::color_difference::Ciede2000;
use palette::white_point::D65;
use palette::{FromColor, Lab, Srgb, Xyz};
use prism::difference::{ParametricFactors, delta_e_cie2000};
use prism::models::cie_lab::xyz_to_lab;
use prism::models::cie_xyy::xy_to_xyz;
use prism::models::rgb::colourspace;

// The same inputs as benches/models.rs.
#[path = "../tests/common/mod.rs"]
mod common;
use common::{Rng, median_secs};

/// Median seconds per element of `f` (one pass over `n` elements) over 7 passes.
fn median_per_item(n: usize, mut f: impl FnMut()) -> f64 {
    f();
    median_secs(7, 1, f) / n as f64
}

fn max_diff(a: &[[f64; 3]], b: &[[f64; 3]]) -> f64 {
    a.iter()
        .zip(b)
        .flat_map(|(x, y)| (0..3).map(move |c| (x[c] - y[c]).abs()))
        .fold(0.0, f64::max)
}

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("N is a whole number"))
        .unwrap_or(1_000_000);
    let srgb = colourspace("sRGB").unwrap();
    let d65 = xy_to_xyz(srgb.whitepoint());
    let xyz: Vec<[f64; 3]> = Rng::lcg64(1)
        .triples(n)
        .into_iter()
        .map(|v| v.map(|c| c * 0.9))
        .collect();
    let rgb = Rng::lcg64(2).triples(n);
    let mut p = vec![[0.0f64; 3]; n];
    let mut q = vec![[0.0f64; 3]; n];
    let mut out = Vec::new();

    let prism_s = median_per_item(n, || {
        for (o, v) in p.iter_mut().zip(&xyz) {
            *o = srgb.xyz_to_encoded(*v);
        }
        black_box(&p);
    });
    let palette_s = median_per_item(n, || {
        for (o, v) in q.iter_mut().zip(&xyz) {
            let s: Srgb<f64> = Srgb::from_color(Xyz::<D65, f64>::new(v[0], v[1], v[2]));
            *o = [s.red, s.green, s.blue];
        }
        black_box(&q);
    });
    // palette clamps out-of-gamut results to [0, 1], prism does not: the
    // difference is taken over the in-gamut inputs.
    let inside: Vec<bool> = xyz
        .iter()
        .map(|v| srgb.xyz_to_rgb(*v).iter().all(|c| (0.0..=1.0).contains(c)))
        .collect();
    let keep = |a: &[[f64; 3]]| -> Vec<[f64; 3]> {
        a.iter()
            .zip(&inside)
            .filter(|(_, k)| **k)
            .map(|(v, _)| *v)
            .collect()
    };
    out.push(format!(
        "\"xyz_to_srgb_encoded\": {{\"prism_s\": {prism_s:e}, \"palette_s\": {palette_s:e}, \"max_diff\": {:e}, \"compared\": {}}}",
        max_diff(&keep(&p), &keep(&q)),
        inside.iter().filter(|k| **k).count()
    ));

    let prism_s = median_per_item(n, || {
        for (o, v) in p.iter_mut().zip(&rgb) {
            *o = xyz_to_lab(srgb.encoded_to_xyz(*v), d65);
        }
        black_box(&p);
    });
    let palette_s = median_per_item(n, || {
        for (o, v) in q.iter_mut().zip(&rgb) {
            let l: Lab<D65, f64> = Lab::from_color(Srgb::new(v[0], v[1], v[2]).into_linear());
            *o = [l.l, l.a, l.b];
        }
        black_box(&q);
    });
    out.push(format!(
        "\"srgb_to_lab\": {{\"prism_s\": {prism_s:e}, \"palette_s\": {palette_s:e}, \"max_diff\": {:e}}}",
        max_diff(&p, &q)
    ));

    let to_lab = |v: &[f64; 3]| [v[0] * 100.0, v[1] * 200.0 - 100.0, v[2] * 200.0 - 100.0];
    let lab1: Vec<[f64; 3]> = Rng::lcg64(3).triples(n).iter().map(to_lab).collect();
    let lab2: Vec<[f64; 3]> = Rng::lcg64(4).triples(n).iter().map(to_lab).collect();
    let mut dp = vec![0.0f64; n];
    let mut dq = vec![0.0f64; n];
    let prism_s = median_per_item(n, || {
        for ((o, a), c) in dp.iter_mut().zip(&lab1).zip(&lab2) {
            *o = delta_e_cie2000(*a, *c, ParametricFactors::REFERENCE);
        }
        black_box(&dp);
    });
    let palette_s = median_per_item(n, || {
        for ((o, a), c) in dq.iter_mut().zip(&lab1).zip(&lab2) {
            let a: Lab<D65, f64> = Lab::new(a[0], a[1], a[2]);
            let c: Lab<D65, f64> = Lab::new(c[0], c[1], c[2]);
            *o = a.difference(c);
        }
        black_box(&dq);
    });
    let d = dp
        .iter()
        .zip(&dq)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    out.push(format!(
        "\"delta_e_2000\": {{\"prism_s\": {prism_s:e}, \"palette_s\": {palette_s:e}, \"max_diff\": {d:e}}}"
    ));
    println!("{{\"n\": {n}, {}}}", out.join(", "));
}

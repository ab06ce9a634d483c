//! Per-pixel colour-model conversions on 1e6-element slices, prism against
//! palette (the crate Rust users would otherwise pick), in one run.
//! Both single-threaded, f64, D65; prism's sRGB uses the IEC 61966-2-1
//! matrix, palette derives its own from the primaries.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use palette::color_difference::Ciede2000;
use palette::white_point::D65;
use palette::{FromColor, Lab, Srgb, Xyz};
use prism::difference::{ParametricFactors, delta_e_cie2000};
use prism::models::cie_lab::xyz_to_lab;
use prism::models::cie_xyy::xy_to_xyz;
use prism::models::rgb::colourspace;

#[path = "../tests/common/mod.rs"]
mod common;
use common::Rng;

const N: usize = 1_000_000;

fn conversions(c: &mut Criterion) {
    let srgb = colourspace("sRGB").unwrap();
    let d65 = xy_to_xyz(srgb.whitepoint());
    let xyz = Rng::lcg64(1)
        .triples(N)
        .into_iter()
        .map(|v| v.map(|c| c * 0.9))
        .collect::<Vec<_>>();
    let rgb = Rng::lcg64(2).triples(N);
    let mut out = vec![[0.0f64; 3]; N];
    let mut g = c.benchmark_group("models_1e6");
    g.throughput(Throughput::Elements(N as u64));
    g.sample_size(10);

    g.bench_function(BenchmarkId::new("xyz_to_srgb_encoded", "prism"), |b| {
        b.iter(|| {
            for (o, v) in out.iter_mut().zip(&xyz) {
                *o = srgb.xyz_to_encoded(*v);
            }
            black_box(&out);
        })
    });
    g.bench_function(BenchmarkId::new("xyz_to_srgb_encoded", "palette"), |b| {
        b.iter(|| {
            for (o, v) in out.iter_mut().zip(&xyz) {
                let s: Srgb<f64> = Srgb::from_color(Xyz::<D65, f64>::new(v[0], v[1], v[2]));
                *o = [s.red, s.green, s.blue];
            }
            black_box(&out);
        })
    });
    g.bench_function(BenchmarkId::new("srgb_to_lab", "prism"), |b| {
        b.iter(|| {
            for (o, v) in out.iter_mut().zip(&rgb) {
                *o = xyz_to_lab(srgb.encoded_to_xyz(*v), d65);
            }
            black_box(&out);
        })
    });
    g.bench_function(BenchmarkId::new("srgb_to_lab", "palette"), |b| {
        b.iter(|| {
            for (o, v) in out.iter_mut().zip(&rgb) {
                let l: Lab<D65, f64> = Lab::from_color(Srgb::new(v[0], v[1], v[2]).into_linear());
                *o = [l.l, l.a, l.b];
            }
            black_box(&out);
        })
    });
    // ΔE2000 between pairs of Lab colours spread over the gamut.
    let to_lab = |v: &[f64; 3]| [v[0] * 100.0, v[1] * 200.0 - 100.0, v[2] * 200.0 - 100.0];
    let lab1: Vec<[f64; 3]> = Rng::lcg64(3).triples(N).iter().map(to_lab).collect();
    let lab2: Vec<[f64; 3]> = Rng::lcg64(4).triples(N).iter().map(to_lab).collect();
    let mut de = vec![0.0f64; N];
    g.bench_function(BenchmarkId::new("delta_e_2000", "prism"), |b| {
        b.iter(|| {
            for ((o, a), c) in de.iter_mut().zip(&lab1).zip(&lab2) {
                *o = delta_e_cie2000(*a, *c, ParametricFactors::REFERENCE);
            }
            black_box(&de);
        })
    });
    g.bench_function(BenchmarkId::new("delta_e_2000", "palette"), |b| {
        b.iter(|| {
            for ((o, a), c) in de.iter_mut().zip(&lab1).zip(&lab2) {
                let p: Lab<D65, f64> = Lab::new(a[0], a[1], a[2]);
                let q: Lab<D65, f64> = Lab::new(c[0], c[1], c[2]);
                *o = p.difference(q);
            }
            black_box(&de);
        })
    });
    g.finish();
}

criterion_group!(benches, conversions);
criterion_main!(benches);

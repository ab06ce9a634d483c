//! The wavelength kernel (`prism::render::kernel`): ns per pixel at 8, 16,
//! 32, 64 and 96 wavelengths, 4 lights, scalar reference vs every dispatch
//! level this CPU has, pixels in lanes vs wavelengths in lanes, one run.
//!
//! ```sh
//! cargo bench --bench kernel -- --noplot
//! ```
//!
//! Throughput is in pixels (8 per tile, 1024 tiles per iteration).

use std::hint::black_box;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use prism::recovery::jakob2019::{Jakob2019, normalised_wavelengths};
use prism::render::kernel::{
    LANES, Layout, SpectralLights, Tile, shade_tile_scalar, shade_tile_with,
};
use prism::simd::{Level, detected};

#[path = "../tests/common/mod.rs"]
mod common;
use common::Rng;

const TILES: usize = 1024;
const LIGHTS: usize = 4;

fn setup(n: usize) -> (SpectralLights, Vec<Tile>) {
    let mut rng = Rng::lcg64(n as u64);
    let nm: Vec<f32> = (0..n)
        .map(|k| 380.0 + (k as f32 + 0.5) * 400.0 / n as f32)
        .collect();
    let lights: Vec<Vec<f32>> = (0..LIGHTS)
        .map(|_| (0..n).map(|_| rng.uniform_f32()).collect())
        .collect();
    let weights = (0..n).map(|_| rng.uniform3_f32()).collect();
    let table = Jakob2019::srgb().table();
    let tiles = (0..TILES)
        .map(|_| {
            let c: Vec<[f32; 3]> = (0..LANES)
                .map(|_| table.lookup_f32(rng.uniform3_f32()))
                .collect();
            Tile {
                a: std::array::from_fn(|p| c[p][0]),
                b: std::array::from_fn(|p| c[p][1]),
                c: std::array::from_fn(|p| c[p][2]),
                factors: (0..LIGHTS)
                    .map(|_| std::array::from_fn(|_| rng.uniform_f32()))
                    .collect(),
            }
        })
        .collect();
    (
        SpectralLights::new(normalised_wavelengths(&nm), &lights, weights).unwrap(),
        tiles,
    )
}

fn kernel(c: &mut Criterion) {
    for n in [8, 16, 32, 64, 96] {
        let (lights, tiles) = setup(n);
        let mut g = c.benchmark_group(format!("kernel_{n}_wavelengths"));
        g.throughput(Throughput::Elements((TILES * LANES) as u64));
        g.bench_function("scalar_reference", |b| {
            b.iter(|| {
                for t in &tiles {
                    let _ = black_box(shade_tile_scalar(&lights, black_box(t)));
                }
            })
        });
        for level in detected()
            .up_to()
            .into_iter()
            .filter(|l| *l != Level::Scalar)
        {
            for layout in [Layout::PixelsInLanes, Layout::WavelengthsInLanes] {
                let id = BenchmarkId::new(format!("{layout:?}"), format!("{level:?}"));
                g.bench_function(id, |b| {
                    b.iter(|| {
                        for t in &tiles {
                            let _ =
                                black_box(shade_tile_with(&lights, black_box(t), level, layout));
                        }
                    })
                });
            }
        }
        g.finish();
    }
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_millis(300))
        .measurement_time(Duration::from_secs(1));
    targets = kernel
}
criterion_main!(benches);

//! RGB → spectrum conversions per second for each recovery method, in one
//! run (`cargo bench --bench recovery`). Batches of 1024 pseudo-random
//! linear sRGB colours in [0, 1)³, one thread, f64 unless named; criterion's
//! throughput is conversions per second.
//!
//! * `recovery_380_780_5nm`: one RGB → a spectrum on 380–780 nm @ 5 nm (81
//!   values) — through the front door `prism::recovery::upsample` (spectrum,
//!   value range and round-trip ΔE2000, allocating) and by each method's
//!   allocation-free per-texel path.
//! * `jakob2019_eval`: Jakob-Hanika table lookup + the sigmoid at 32 and 81
//!   wavelengths (f64 and f32), the renderer's per-texel path (issue 4
//!   target ≤ 100 ns per RGB at 32 wavelengths): f32 single-RGB as
//!   `lookup_f32` + `eval_normalised_f32` (`texel_`) and fused
//!   `spectrum_f32` (`texel_spectrum_`), and batch `spectra_f32`.
//! * `jakob2019_per_rgb`: the f32 single-RGB and batch paths as time per
//!   RGB, on an L2-resident set and on 2^20 colours (beyond L2).

use std::hint::black_box;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use prism::recovery::jakob2019::{Jakob2019, eval_normalised_f32, normalised_wavelengths};
use prism::recovery::mallett2019::Basis;
use prism::recovery::{Method, smits1999, upsample};
use prism::spectra::SpectralShape;

#[path = "../tests/common/mod.rs"]
mod common;
use common::Rng;

const BATCH: usize = 1024;

/// `n` wavelengths stratified over 380–780 nm (bin centres).
fn stratified(n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| 380.0 + (i as f64 + 0.5) * 400.0 / n as f64)
        .collect()
}

fn to_380_780(c: &mut Criterion) {
    let shape = SpectralShape::new(380.0, 780.0, 5.0).unwrap();
    let rgb = Rng::lcg64(7).triples(BATCH);
    for m in Method::ALL {
        upsample([0.5; 3], m, shape).unwrap(); // build tables / pipelines
    }
    let mut g = c.benchmark_group("recovery_380_780_5nm");
    g.throughput(Throughput::Elements(BATCH as u64));
    for m in Method::ALL {
        g.bench_function(format!("{m}/front_door"), |b| {
            b.iter(|| {
                for &c in &rgb {
                    black_box(upsample(black_box(c), m, shape).unwrap());
                }
            })
        });
    }
    g.bench_function("Smits1999/rgb_to_sd_aligned", |b| {
        b.iter(|| {
            for &c in &rgb {
                black_box(smits1999::rgb_to_sd_aligned(black_box(c), shape).unwrap());
            }
        })
    });
    g.bench_function("Smits1999/values_10_bins", |b| {
        b.iter(|| {
            for &c in &rgb {
                black_box(smits1999::values(black_box(c)));
            }
        })
    });
    let basis = Basis::srgb();
    let mut out = vec![0.0; 81];
    g.bench_function("Mallett2019/values_into_81", |b| {
        b.iter(|| {
            for &c in &rgb {
                basis.values_into(black_box(c), &mut out).unwrap();
                black_box(&out);
            }
        })
    });
    let jakob = Jakob2019::srgb();
    let wl = shape.wavelengths();
    g.bench_function("Jakob2019/lookup_eval_into_81", |b| {
        b.iter(|| {
            for &c in &rgb {
                jakob.lookup(black_box(c)).eval_into(&wl, &mut out);
                black_box(&out);
            }
        })
    });
    g.finish();
}

fn jakob_eval(c: &mut Criterion) {
    let jakob = Jakob2019::srgb();
    let rgb = Rng::lcg64(11).triples(BATCH);
    let mut g = c.benchmark_group("jakob2019_eval");
    g.throughput(Throughput::Elements(BATCH as u64));
    g.bench_function("lookup_only", |b| {
        b.iter(|| {
            for &c in &rgb {
                black_box(jakob.lookup(black_box(c)));
            }
        })
    });
    for n in [32, 81] {
        let wl = stratified(n);
        let wl32: Vec<f32> = wl.iter().map(|&v| v as f32).collect();
        let mut out = vec![0.0f64; n];
        let mut out32 = vec![0.0f32; n];
        g.bench_function(format!("lookup_eval_{n}_f64"), |b| {
            b.iter(|| {
                for &c in &rgb {
                    jakob.lookup(black_box(c)).eval_into(&wl, &mut out);
                    black_box(&out);
                }
            })
        });
        g.bench_function(format!("lookup_eval_{n}_f32"), |b| {
            b.iter(|| {
                for &c in &rgb {
                    jakob.lookup(black_box(c)).eval_into_f32(&wl32, &mut out32);
                    black_box(&out32);
                }
            })
        });
        // The per-texel path: f32 lookup + sigmoid on prepared normalised
        // wavelengths, one RGB at a time and as a batch.
        let t = normalised_wavelengths(&wl32);
        let table = jakob.table();
        let rgb32: Vec<[f32; 3]> = rgb.iter().map(|c| c.map(|v| v as f32)).collect();
        g.bench_function(format!("texel_{n}_f32"), |b| {
            b.iter(|| {
                for &c in &rgb32 {
                    eval_normalised_f32(table.lookup_f32(black_box(c)), &t, &mut out32);
                    black_box(&out32);
                }
            })
        });
        g.bench_function(format!("texel_spectrum_{n}_f32"), |b| {
            b.iter(|| {
                for &c in &rgb32 {
                    table.spectrum_f32(black_box(c), &t, &mut out32);
                    black_box(&out32);
                }
            })
        });
        let mut batch = vec![0.0f32; rgb32.len() * n];
        g.bench_function(format!("texel_batch_{n}_f32"), |b| {
            b.iter(|| {
                table
                    .spectra_f32(black_box(&rgb32), &t, &mut batch)
                    .unwrap();
                black_box(&batch);
            })
        });
    }
    g.finish();
}

/// Time per RGB (criterion's "time" is one RGB) of the Jakob-Hanika f32
/// per-texel path — single-RGB `Table::spectrum_f32` and batch
/// `Table::spectra_f32` — on an L2-resident set (the same 1024 random
/// colours over and over: the table lines they touch fit in L2) and beyond
/// L2 (2^20 distinct random colours, 1024 a sample, so each lookup reads
/// the table from L3 or memory).  Issue 4's target: ≤ 100 ns at 32
/// wavelengths.
fn jakob_per_rgb(c: &mut Criterion) {
    let table = Jakob2019::srgb().table();
    let to32 =
        |v: Vec<[f64; 3]>| -> Vec<[f32; 3]> { v.iter().map(|c| c.map(|v| v as f32)).collect() };
    let l2 = to32(Rng::lcg64(11).triples(BATCH));
    let beyond = to32(Rng::lcg64(13).triples(1 << 20));
    let mut g = c.benchmark_group("jakob2019_per_rgb");
    for n in [32, 81] {
        let wl: Vec<f32> = stratified(n).iter().map(|&v| v as f32).collect();
        let t = normalised_wavelengths(&wl);
        let mut out = vec![0.0f32; n];
        let mut batch = vec![0.0f32; BATCH * n];
        for (set, rgbs) in [("l2", &l2), ("beyond_l2", &beyond)] {
            let chunks = rgbs.len() / BATCH;
            let mut next = 0;
            // Each sample is the next 1024 colours of the set; the time
            // returned is per RGB.
            let mut per_rgb = |b: &mut criterion::Bencher, run: &mut dyn FnMut(&[[f32; 3]])| {
                b.iter_custom(|iters| {
                    let start = std::time::Instant::now();
                    for _ in 0..iters {
                        run(&rgbs[next * BATCH..][..BATCH]);
                        next = (next + 1) % chunks;
                    }
                    start.elapsed() / BATCH as u32
                })
            };
            g.bench_function(format!("single_{n}_{set}"), |b| {
                per_rgb(b, &mut |chunk| {
                    for &c in chunk {
                        table.spectrum_f32(black_box(c), &t, &mut out);
                        black_box(&out);
                    }
                })
            });
            g.bench_function(format!("batch_{n}_{set}"), |b| {
                per_rgb(b, &mut |chunk| {
                    table.spectra_f32(black_box(chunk), &t, &mut batch).unwrap();
                    black_box(&batch);
                })
            });
        }
    }
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .sample_size(20)
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = to_380_780, jakob_eval, jakob_per_rgb
}
criterion_main!(benches);

//! Per-texel timing of the Jakob 2019 f32 path (lookup + sigmoid), the
//! whole spectrum consumed (summed), on an L1-resident set (1024 colours
//! within 1e-3 of grey 0.5, a few table cells: compute only), an L2-resident set (the same 1024
//! random colours cycled) and beyond L2 (2^20 distinct random colours):
//! `lookup_f32` alone, the sigmoid alone, single-RGB `lookup_f32` +
//! `eval_normalised_f32` ("pair") and `spectrum_f32` ("single"), batch
//! `spectra_f32` in chunks of 256.  Interleaved repeats, medians:
//! `cargo run --release --example jakob_texel_timing [repeats]`
//! (`JAKOB_CASE=<substring>` times only the matching cases).
use std::hint::black_box;
use std::time::Instant;

use prism::recovery::jakob2019::{Table, eval_normalised_f32, normalised_wavelengths};

#[path = "../tests/common/mod.rs"]
mod common;
use common::Rng;

/// Consume a spectrum: lane-wise sums (vectorised, no long dependency chain).
#[inline(always)]
fn consume(acc: &mut [f32; 8], v: &[f32]) {
    let mut c = v.chunks_exact(8);
    for x in &mut c {
        for k in 0..8 {
            acc[k] += x[k];
        }
    }
    for (a, x) in acc.iter_mut().zip(c.remainder()) {
        *a += x;
    }
}

fn lookup_only(table: &Table, rgbs: &[[f32; 3]], _t: &[f32], _out: &mut [f32]) -> f32 {
    let mut acc = [0.0f32; 8];
    for &c in rgbs {
        consume(&mut acc, &table.lookup_f32(black_box(c)));
    }
    acc.iter().sum()
}

fn eval_only(_table: &Table, rgbs: &[[f32; 3]], t: &[f32], out: &mut [f32]) -> f32 {
    let mut acc = [0.0f32; 8];
    for &c in rgbs {
        eval_normalised_f32(
            black_box([c[0] - 0.5, c[1], c[2] - 0.5].map(|v| 4.0 * v)),
            t,
            &mut out[..t.len()],
        );
        consume(&mut acc, &out[..t.len()]);
    }
    acc.iter().sum()
}

fn single(table: &Table, rgbs: &[[f32; 3]], t: &[f32], out: &mut [f32]) -> f32 {
    let mut acc = [0.0f32; 8];
    for &c in rgbs {
        table.spectrum_f32(black_box(c), t, &mut out[..t.len()]);
        consume(&mut acc, &out[..t.len()]);
    }
    acc.iter().sum()
}

fn pair(table: &Table, rgbs: &[[f32; 3]], t: &[f32], out: &mut [f32]) -> f32 {
    let mut acc = [0.0f32; 8];
    for &c in rgbs {
        eval_normalised_f32(table.lookup_f32(black_box(c)), t, &mut out[..t.len()]);
        consume(&mut acc, &out[..t.len()]);
    }
    acc.iter().sum()
}

fn batch(table: &Table, rgbs: &[[f32; 3]], t: &[f32], out: &mut [f32]) -> f32 {
    let mut acc = [0.0f32; 8];
    // Chunks of 256 so the output stays in L1/L2 and is consumed right away.
    for c in rgbs.chunks(256) {
        let o = &mut out[..c.len() * t.len()];
        table.spectra_f32(black_box(c), t, o).unwrap();
        consume(&mut acc, o);
    }
    acc.iter().sum()
}

fn main() {
    let table = Table::srgb();
    let reps: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(15);
    let small = Rng::lcg64(11).triples_f32(1024);
    let large = Rng::lcg64(12345).triples_f32(1 << 20);
    // L1-resident: 1024 colours within a few table cells (compute only).
    let tiny: Vec<[f32; 3]> = Rng::lcg64(3)
        .triples_f32(1024)
        .iter()
        .map(|c| c.map(|v| 0.5 + 1e-3 * v))
        .collect();
    for n in [32usize, 81] {
        let wl: Vec<f32> = (0..n)
            .map(|i| 380.0 + (i as f32 + 0.5) * 400.0 / n as f32)
            .collect();
        let t = normalised_wavelengths(&wl);
        let mut out = vec![0.0f32; 256 * n];
        type F = fn(&Table, &[[f32; 3]], &[f32], &mut [f32]) -> f32;
        let cases: [(&str, F, u8); 12] = [
            ("eval only", eval_only, 1),
            ("lookup L1", lookup_only, 0),
            ("lookup L2", lookup_only, 1),
            ("lookup >L2", lookup_only, 2),
            ("single L1", single, 0),
            ("batch  L1", batch, 0),
            ("pair   L2", pair, 1),
            ("single L2", single, 1),
            ("batch  L2", batch, 1),
            ("pair   >L2", pair, 2),
            ("single >L2", single, 2),
            ("batch  >L2", batch, 2),
        ];
        let mut times = vec![Vec::new(); cases.len()];
        // JAKOB_CASE=<substring> times only the matching cases (profiling).
        let only = std::env::var("JAKOB_CASE").unwrap_or_default();
        for _ in 0..reps {
            for (i, (name, f, big)) in cases.iter().enumerate() {
                if !name.contains(only.as_str()) {
                    continue;
                }
                let (set, loops) = match big {
                    0 => (&tiny, 256),
                    1 => (&small, 256),
                    _ => (&large, 1),
                };
                let start = Instant::now();
                let mut s = 0.0;
                for _ in 0..loops {
                    s += f(table, set, &t, &mut out);
                }
                black_box(s);
                times[i].push(start.elapsed().as_secs_f64() * 1e9 / (set.len() * loops) as f64);
            }
        }
        for (i, (name, _, _)) in cases.iter().enumerate() {
            let v = &mut times[i];
            if v.is_empty() {
                continue;
            }
            v.sort_by(|a, b| a.partial_cmp(b).unwrap());
            println!(
                "{n:3} wl {name}: median {:6.1} ns/RGB (min {:6.1}, max {:6.1})",
                v[v.len() / 2],
                v[0],
                v[v.len() - 1]
            );
        }
    }
}

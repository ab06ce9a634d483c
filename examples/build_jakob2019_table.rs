//! Build a Jakob & Hanika (2019) coefficient table and write it as three
//! files, one per largest channel (format: `Table::part_to_bytes`, also in
//! `data/README.md`).
//!
//! ```sh
//! cargo run --release --example build_jakob2019_table -- srgb data/recovery/jakob2019_srgb.bin [resolution]
//! ```
//!
//! writes `data/recovery/jakob2019_srgb_{r,g,b}.bin` and their tangents
//! `…_{r,g,b}_tangents.bin` (resolution 64 by default) and prints the
//! build time and the round-trip ΔE2000 at the nodes and on a 17³ grid
//! through the new table.
//!
//! `-- --bench` times the embedded sRGB table's lookup + evaluation at 32
//! and 81 wavelengths instead.

use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::Instant;

use prism::models::rgb;
use prism::recovery::jakob2019::{Coefficients, Fitter, Jakob2019, Table, build_table_with};

#[path = "../tests/common/mod.rs"]
mod common;
use common::Rng;

fn part_path(base: &Path, suffix: &str) -> PathBuf {
    let stem = base
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("jakob2019");
    let ext = base.extension().and_then(|s| s.to_str()).unwrap_or("bin");
    base.with_file_name(format!("{stem}_{suffix}.{ext}"))
}

fn grid_errors(j: &Jakob2019, steps: usize) -> (f64, f64, [f64; 3]) {
    let (mut max, mut sum, mut worst) = (0.0f64, 0.0, [0.0; 3]);
    let mut count = 0;
    for r in 0..steps {
        for g in 0..steps {
            for b in 0..steps {
                let rgb = [r, g, b].map(|v| v as f64 / (steps - 1) as f64);
                let e = j.recover(rgb).delta_e;
                if e > max {
                    max = e;
                    worst = rgb;
                }
                sum += e;
                count += 1;
            }
        }
    }
    (max, sum / count as f64, worst)
}

fn bench() {
    let j = Jakob2019::srgb();
    let n_rgb = 1 << 16;
    // Deterministic pseudo-random RGB in the cube.
    let random = Rng::xorshift64(0x2545_f491_4f6c_dd1d).triples(n_rgb);
    // Coherent: neighbouring texels of a smooth image (a raster sweep of the cube).
    let coherent: Vec<[f64; 3]> = (0..n_rgb)
        .map(|i| {
            let (r, g, b) = (i % 64, (i / 64) % 32, i / 2048);
            [r as f64 / 63.0, g as f64 / 31.0, b as f64 / 31.0]
        })
        .collect();
    for (label, colours) in [("random RGB", &random), ("coherent RGB", &coherent)] {
        println!("{label}:");
        for bands in [32usize, 81] {
            let wl: Vec<f64> = (0..bands)
                .map(|i| 380.0 + 400.0 * i as f64 / (bands - 1) as f64)
                .collect();
            let wl32: Vec<f32> = wl.iter().map(|&v| v as f32).collect();
            let mut out = vec![0.0f64; bands];
            let mut out32 = vec![0.0f32; bands];
            let mut best = f64::INFINITY;
            let mut best32 = f64::INFINITY;
            let mut best_lookup = f64::INFINITY;
            for _ in 0..5 {
                let t = Instant::now();
                let mut acc = 0.0;
                for c in colours.iter() {
                    let k = j.lookup(black_box(*c));
                    k.eval_into(&wl, &mut out);
                    acc += out[bands / 2];
                }
                black_box(acc);
                best = best.min(t.elapsed().as_secs_f64() / n_rgb as f64);
                let t = Instant::now();
                let mut acc = 0.0f32;
                for c in colours.iter() {
                    let k = j.lookup(black_box(*c));
                    k.eval_into_f32(&wl32, &mut out32);
                    acc += out32[bands / 2];
                }
                black_box(acc);
                best32 = best32.min(t.elapsed().as_secs_f64() / n_rgb as f64);
                let t = Instant::now();
                let mut acc = 0.0;
                for c in colours.iter() {
                    acc += j.lookup(black_box(*c)).c2;
                }
                black_box(acc);
                best_lookup = best_lookup.min(t.elapsed().as_secs_f64() / n_rgb as f64);
            }
            let t = Instant::now();
            let k0 = j.lookup([0.3, 0.5, 0.2]);
            for _ in 0..n_rgb {
                black_box(&k0).eval_into_f32(&wl32, &mut out32);
                black_box(&mut out32);
            }
            let eval_alone = t.elapsed().as_secs_f64() / n_rgb as f64;
            println!("eval alone f32 {:.1} ns", eval_alone * 1e9);
            println!(
                "{bands} wavelengths: lookup + eval {:.1} ns (f64), {:.1} ns (f32); lookup alone {:.1} ns",
                best * 1e9,
                best32 * 1e9,
                best_lookup * 1e9
            );
        }
    }
    let colours = &random;
    let t = Instant::now();
    let mut acc = 0.0;
    for c in colours.iter().take(4096) {
        acc += j.recover(*c).delta_e;
    }
    black_box(acc);
    println!(
        "recover (lookup + round-trip ΔE2000): {:.2} µs",
        t.elapsed().as_secs_f64() / 4096.0 * 1e6
    );
    let cs = rgb::colourspace("srgb").unwrap();
    let f = Fitter::new(cs).unwrap();
    let t = Instant::now();
    for c in colours.iter().take(256) {
        black_box(f.fit(*c, None));
    }
    println!(
        "fit from grey: {:.1} µs",
        t.elapsed().as_secs_f64() / 256.0 * 1e6
    );
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.first().map(String::as_str) == Some("--bench") {
        bench();
        return Ok(());
    }
    if args.len() < 2 {
        eprintln!(
            "usage: build_jakob2019_table <colourspace> <output.bin> [resolution]  |  --bench"
        );
        std::process::exit(2);
    }
    let cs = rgb::colourspace(&args[0])?;
    let base = PathBuf::from(&args[1]);
    let resolution: usize = args.get(2).map(|s| s.parse()).transpose()?.unwrap_or(64);
    let fitter = Fitter::new(cs)?;
    println!(
        "building {} table at resolution {resolution} on {} threads…",
        cs.name(),
        rayon::current_num_threads()
    );
    let t = Instant::now();
    let table = build_table_with(&fitter, resolution)?;
    let build = t.elapsed().as_secs_f64();
    println!("built in {build:.1} s");
    for (l, suffix) in ["r", "g", "b"].iter().enumerate() {
        for (path, bytes) in [
            (part_path(&base, suffix), table.part_to_bytes(l)?),
            (
                part_path(&base, &format!("{suffix}_tangents")),
                table.tangents_to_bytes(l)?,
            ),
        ] {
            std::fs::write(&path, &bytes)?;
            println!("wrote {} ({} bytes)", path.display(), bytes.len());
        }
    }
    // Check: parse back, node residuals, 17³ grid through the table.
    let read = |suffix: &str| std::fs::read(part_path(&base, suffix));
    let parts = [read("r")?, read("g")?, read("b")?];
    let tangents = [
        read("r_tangents")?,
        read("g_tangents")?,
        read("b_tangents")?,
    ];
    let back = Table::from_bytes(
        [&parts[0], &parts[1], &parts[2]],
        [&tangents[0], &tangents[1], &tangents[2]],
    )?;
    assert_eq!(back, table);
    let scale = back.scale().to_vec();
    let xy = back.xy_nodes().to_vec();
    let n = resolution;
    let (mut node_max, mut node_sum, mut node_worst) = (0.0f64, 0.0, [0.0; 3]);
    for l in 0..3 {
        for (k, &zk) in scale.iter().enumerate() {
            for jj in 0..n {
                for i in 0..n {
                    let z = zk as f64;
                    let mut c = [0.0; 3];
                    c[l] = z;
                    c[(l + 1) % 3] = xy[i] as f64 * z;
                    c[(l + 2) % 3] = xy[jj] as f64 * z;
                    let node = back.node(l, k, jj, i).unwrap().map(f64::from);
                    let e = fitter.delta_e(&Coefficients::from_normalised(node), c);
                    node_sum += e;
                    if e > node_max {
                        node_max = e;
                        node_worst = c;
                    }
                }
            }
        }
    }
    println!(
        "nodes: ΔE2000 max {node_max:.2e} at {node_worst:?}, mean {:.2e}",
        node_sum / (3 * n * n * n) as f64
    );
    let j = Jakob2019::new(&back, fitter);
    let (max, mean, worst) = grid_errors(&j, 17);
    println!("17³ grid via table: ΔE2000 max {max:.2e} at {worst:?}, mean {mean:.2e}");
    Ok(())
}

//! Round-trip ΔE2000 of the Jakob 2019 sRGB table lookup, f64 (`recover`)
//! and the f32 per-texel path (`Table::lookup_f32`): the 17³ grid of the
//! sRGB cube (max, mean) and random in-cube colours, half of them pushed
//! towards black and saturation (each channel to a random power 1…5; the
//! generator of tests/jakob2019.rs), and colours next to white (each
//! channel within 0.1 … 1e-5 of 1), next to grey, and very dark (the
//! largest channel 1e-7 … 1e-4, where issue 4's 0.01 is not met).  `cargo run --release --example
//! jakob_accuracy [colours]` (default 200 000).
use prism::recovery::jakob2019::{Coefficients, Jakob2019};

#[path = "../tests/common/mod.rs"]
mod common;
use common::Rng;

fn main() {
    let n: usize = std::env::args()
        .nth(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or(200_000);
    let j = Jakob2019::srgb();
    let f32_error = |c: [f64; 3]| {
        let k = j.table().lookup_f32(c.map(|v| v as f32)).map(f64::from);
        j.fitter().delta_e(&Coefficients::from_normalised(k), c)
    };
    let steps = 17;
    let (mut max, mut sum, mut max32, mut sum32) = (0.0f64, 0.0, 0.0f64, 0.0);
    for r in 0..steps {
        for g in 0..steps {
            for b in 0..steps {
                let c = [r, g, b].map(|v| v as f64 / (steps - 1) as f64);
                let e = j.recover(c).delta_e;
                let e32 = f32_error(c);
                (max, sum, max32, sum32) = (max.max(e), sum + e, max32.max(e32), sum32 + e32);
            }
        }
    }
    let cells = (steps * steps * steps) as f64;
    println!(
        "17³ grid: f64 max {max:.3e} mean {:.3e}; f32 max {max32:.3e} mean {:.3e}",
        sum / cells,
        sum32 / cells
    );
    let mut rng = Rng::xorshift64(0x9e37_79b9_7f4a_7c15);
    let (mut max, mut worst, mut over, mut max32, mut over32) = (0.0f64, [0.0; 3], 0, 0.0f64, 0);
    for i in 0..n {
        let c = rng.uniform3();
        let p = if i % 2 == 0 { 1.0 } else { rng.range(1.0, 5.0) };
        let c = c.map(|v| v.powf(p));
        let e = j.recover(c).delta_e;
        if e > max {
            (max, worst) = (e, c);
        }
        over += (e > 0.01) as usize;
        let e32 = f32_error(c);
        max32 = max32.max(e32);
        over32 += (e32 > 0.01) as usize;
    }
    println!(
        "{n} random in-cube: f64 max {max:.4} at {worst:?}, {over} above 0.01; f32 max {max32:.4}, {over32} above 0.01"
    );
    // Next to white and along the greys, where the table's cells are
    // smallest and uniform random colours almost never land; and very dark
    // colours (the largest channel log-uniform in 1e-7 … 1e-4).
    let mut band = |name: &str, count: usize, colour: &mut dyn FnMut(&mut Rng) -> [f64; 3]| {
        let (mut max, mut worst, mut over) = (0.0f64, [0.0; 3], 0);
        for _ in 0..count {
            let c = colour(&mut rng);
            let e = j.recover(c).delta_e.max(f32_error(c));
            if e > max {
                (max, worst) = (e, c);
            }
            over += (e > 0.01) as usize;
        }
        println!("{count} {name}: max {max:.4} at {worst:?}, {over} above 0.01");
    };
    for width in [0.1, 1e-2, 1e-3, 1e-5] {
        band(&format!("within {width:e} of white"), n / 10, &mut |rng| {
            [0; 3].map(|_| 1.0 - width * rng.uniform())
        });
    }
    band("within 0.1 % of grey", n / 10, &mut |rng| {
        let g = rng.uniform();
        [
            g,
            g * (1.0 - 1e-3 * rng.uniform()),
            g * (1.0 - 1e-3 * rng.uniform()),
        ]
    });
    band(
        "very dark (largest channel 1e-7 … 1e-4)",
        n / 4,
        &mut |rng| {
            let z = rng.range(1e-7f64.ln(), 1e-4f64.ln()).exp();
            rng.uniform3().map(|v| v * z)
        },
    );
}

//! Writes a `prism color --rows` CSV of smooth pseudo-random reflectances:
//! a `name,380,385,…,780` header and one 81-band spectrum per row.
//!
//!     cargo run --release --example make_rows_csv -- ROWS OUT.csv [--no-name]

use std::io::Write;

#[path = "../tests/common/mod.rs"]
mod common;
use common::Rng;

fn main() -> std::io::Result<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let usage = "usage: make_rows_csv ROWS OUT.csv [--no-name]";
    let rows: usize = args
        .first()
        .and_then(|a| a.parse().ok())
        .unwrap_or_else(|| panic!("{usage}"));
    let path = args.get(1).unwrap_or_else(|| panic!("{usage}"));
    let named = !args.iter().any(|a| a == "--no-name");
    let wavelengths: Vec<u32> = (0..81).map(|i| 380 + 5 * i).collect();
    let mut out = std::io::BufWriter::with_capacity(1 << 20, std::fs::File::create(path)?);
    let header: Vec<String> = wavelengths.iter().map(u32::to_string).collect();
    if named {
        write!(out, "name,")?;
    }
    writeln!(out, "{}", header.join(","))?;
    // An LCG drives a few sinusoids per row: smooth, in [0.02, 0.98].
    let mut rng = Rng::lcg64(0x2545_f491_4f6c_dd1d);
    let mut line = String::with_capacity(1024);
    for r in 0..rows {
        line.clear();
        if named {
            line.push_str(&format!("s{r},"));
        }
        let (a, b, p, q) = (
            rng.uniform(),
            rng.uniform(),
            rng.uniform() * 6.3,
            rng.uniform() * 6.3,
        );
        for (i, &w) in wavelengths.iter().enumerate() {
            let x = (f64::from(w) - 380.0) / 400.0;
            let v = 0.5 + 0.3 * a * (6.0 * x + p).sin() + 0.18 * b * (13.0 * x + q).cos();
            if i > 0 {
                line.push(',');
            }
            line.push_str(&format!("{v:.6}"));
        }
        line.push('\n');
        out.write_all(line.as_bytes())?;
    }
    out.flush()
}

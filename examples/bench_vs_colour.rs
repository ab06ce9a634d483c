//! Timings of prism's side of `benches/compare_colour.py`, printed as JSON.
//!
//! Run: `cargo run --release --example bench_vs_colour [batch_size]`.
//! Each figure is the median of several repeats; the Python script runs
//! colour-science on the same inputs in the same session and prints ratios;
//! the XYZ of the single-spectrum pool and of the batch's first 1000
//! spectra are printed too, for the error columns of
//! `benches/readme_numbers.py`.

use std::hint::black_box;

use prism::colorimetry::{Observer, Tristimulus, TristimulusMethod};
use prism::spectra::{Interpolation, SampledSpectrum, SpectralShape};

#[path = "../tests/common/mod.rs"]
mod common;
use common::median_secs;

/// A smooth reflectance, the kind both sides integrate.
fn reflectance(w: f64, phase: f64) -> f64 {
    0.5 + 0.4 * ((w - 380.0) / 60.0 + phase).sin()
}

fn main() -> prism::Result<()> {
    let batch: usize = std::env::args()
        .nth(1)
        .map(|a| a.parse().expect("batch size is a whole number"))
        .unwrap_or(1_000_000);
    let shape = SpectralShape::new(380.0, 780.0, 5.0)?;
    let d65 = prism::data::illuminant("D65")?;
    let mut out = Vec::new();
    for (label, method) in [
        ("astm_e308", TristimulusMethod::AstmE308),
        ("integration", TristimulusMethod::Integration),
    ] {
        // A fresh spectrum every call (built from raw values, then aligned),
        // with the observer/illuminant preparation done once…
        // The raw data are made beforehand; each call builds (and validates)
        // a new spectrum from them, as colour-science's caller builds an SD.
        let t = Tristimulus::new(Observer::Cie1931, Some(d65), method)?;
        let wavelengths = shape.wavelengths();
        let pool: Vec<Vec<f64>> = (0..64)
            .map(|p| {
                wavelengths
                    .iter()
                    .map(|&w| reflectance(w, p as f64 * 0.1))
                    .collect()
            })
            .collect();
        let mut k = 0;
        let mut next = || {
            k = (k + 1) % pool.len();
            SampledSpectrum::new(wavelengths.clone(), pool[k].clone()).unwrap()
        };
        let prepared = median_secs(15, 2000, || {
            black_box(t.xyz(&next()).unwrap());
        });
        // …and with it redone every call, as colour-science does with caching off.
        let fresh = median_secs(15, 500, || {
            let t = Tristimulus::new(Observer::Cie1931, Some(d65), method).unwrap();
            black_box(t.xyz(&next()).unwrap());
        });
        // The XYZ of the 64 pool spectra, for the comparison's error column.
        let xyz: Vec<String> = pool
            .iter()
            .map(|v| {
                let sd = SampledSpectrum::new(wavelengths.clone(), v.clone()).unwrap();
                let x = t.xyz(&sd).unwrap();
                format!("[{:e},{:e},{:e}]", x.x, x.y, x.z)
            })
            .collect();
        out.push(format!(
            "\"single_{label}_prepared_s\": {prepared:e}, \"single_{label}_fresh_s\": {fresh:e}, \
             \"single_{label}_xyz\": [{}]",
            xyz.join(",")
        ));
    }

    // Batch: `batch` spectra × 81 bands on one shape, Integration under D65.
    let t = Tristimulus::new(Observer::Cie1931, Some(d65), TristimulusMethod::Integration)?;
    let weights = t.weights(&shape.wavelengths(), Interpolation::Auto)?;
    let bands = shape.len();
    let values: Vec<f64> = (0..batch * bands)
        .map(|i| reflectance(shape.wavelength(i % bands), (i / bands) as f64 * 1e-4))
        .collect();
    let mut xyz = vec![prism::colorimetry::Xyz::default(); batch];
    let batch_s = median_secs(7, 1, || {
        weights.apply_batch_into(&values, &mut xyz).unwrap();
        black_box(&xyz);
    }) / batch as f64;
    // The same batch stored as f32: half the bytes to stream.
    let values32: Vec<f32> = values.iter().map(|&v| v as f32).collect();
    let batch32_s = median_secs(7, 1, || {
        weights.apply_batch_into(&values32, &mut xyz).unwrap();
        black_box(&xyz);
    }) / batch as f64;
    // What memory bandwidth allows: one parallel pass that reads the same data.
    use rayon::prelude::*;
    let stream_s = median_secs(7, 1, || {
        let s: f64 = values
            .par_chunks(1 << 16)
            .map(|c| c.iter().sum::<f64>())
            .sum();
        black_box(s);
    }) / batch as f64;
    let build_s = median_secs(5, 3, || {
        black_box(
            t.weights(&shape.wavelengths(), Interpolation::Auto)
                .unwrap(),
        );
    });
    // The first spectra's XYZ, for the comparison's error column.
    weights.apply_batch_into(&values, &mut xyz)?;
    let first: Vec<String> = xyz
        .iter()
        .take(1000)
        .map(|x| format!("[{:e},{:e},{:e}]", x.x, x.y, x.z))
        .collect();
    out.push(format!("\"batch_xyz_first\": [{}]", first.join(",")));
    out.push(format!(
        "\"batch_size\": {batch}, \"bands\": {bands}, \"threads\": {}, \"batch_per_spectrum_s\": {batch_s:e}, \"batch_f32_per_spectrum_s\": {batch32_s:e}, \
         \"stream_read_per_spectrum_s\": {stream_s:e}, \"weights_build_s\": {build_s:e}",
        rayon::current_num_threads()
    ));
    println!("{{{}}}", out.join(", "));
    Ok(())
}

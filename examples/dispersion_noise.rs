//! Noise vs samples for dispersion: renders `examples/scenes/prism.json`
//! (N-SF11, hero-wavelength sampling) at 1…64 samples per pixel and
//! `"auto"`, each against the exact render (every 1 nm bin followed,
//! samples = 100), and prints max / mean / RMS ΔE2000 over the pixels and
//! the time ratio to the exact render as CSV.
//!
//! `cargo run --release --example dispersion_noise -- [WIDTH HEIGHT] > docs/render/dispersion_noise.csv`

use std::path::Path;
use std::time::Instant;

use prism::difference::{ParametricFactors, delta_e_cie2000};
use prism::models::cie_lab::xyz_to_lab;
use prism::render::film::Frame;
use prism::render::pipeline::render;
use prism::render::scene::Scene;
use serde_json::{Value, json};

fn main() -> Result<(), String> {
    let args: Vec<u32> = std::env::args()
        .skip(1)
        .map(|a| a.parse().map_err(|e| format!("{a}: {e}")))
        .collect::<Result<_, _>>()?;
    let (w, h) = match args[..] {
        [w, h] => (w, h),
        _ => (120, 80),
    };
    let text = std::fs::read_to_string("examples/scenes/prism.json").map_err(|e| e.to_string())?;
    let mut v: Value = serde_json::from_str(&text).map_err(|e| e.to_string())?;
    v["image"] = json!({"width": w, "height": h});
    let run = |samples: Value| -> Result<(Frame, f64), String> {
        let mut v = v.clone();
        v["render"]["samples"] = samples;
        let scene = Scene::from_json(&v.to_string(), Path::new("examples/scenes"))
            .map_err(|e| e.to_string())?;
        let t = Instant::now();
        let f = render(&scene, &|_| {})?.frame;
        Ok((f, t.elapsed().as_secs_f64()))
    };
    let (exact, t_exact) = run(json!(100))?;
    let srgb = prism::render::colour::srgb();
    let white = [0.95047, 1.0, 1.08883];
    let lab = |p: &[f32; 3]| xyz_to_lab(srgb.rgb_to_xyz(p.map(f64::from)), white);
    println!("samples,max_de2000,mean_de2000,rms_de2000,time_s,time_vs_exact");
    println!("100 (exact),0,0,0,{t_exact:.3},1");
    for s in [
        json!(1),
        json!(2),
        json!(4),
        json!(8),
        json!(16),
        json!(32),
        json!(64),
        json!("auto"),
    ] {
        let (f, t) = run(s.clone())?;
        let de: Vec<f64> = f
            .pixels
            .iter()
            .zip(&exact.pixels)
            .map(|(a, b)| delta_e_cie2000(lab(a), lab(b), ParametricFactors::REFERENCE))
            .collect();
        let max = de.iter().fold(0.0f64, |m, v| m.max(*v));
        let mean = de.iter().sum::<f64>() / de.len() as f64;
        let rms = (de.iter().map(|v| v * v).sum::<f64>() / de.len() as f64).sqrt();
        println!(
            "{},{max:.4},{mean:.4},{rms:.4},{t:.3},{:.3}",
            s.to_string().trim_matches('"'),
            t / t_exact
        );
    }
    Ok(())
}

//! The renderer at 1920×1080: 8 lights (point, spot and directional, in eye
//! and world space), phong shading, five exact spheres and a quad floor;
//! `rgb` mode and `spectral` mode at 32 wavelengths.  Rayon uses every
//! core; pixels/s per core = 1920·1080 / frame time / cores.
//!
//! `cargo bench --bench render -- --noplot`

use std::hint::black_box;
use std::path::Path;
use std::time::Duration;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use prism::render::pipeline::render;
use prism::render::scene::Scene;

const WIDTH: u32 = 1920;
const HEIGHT: u32 = 1080;

/// The benchmark scene as JSON text, in `mode` with `wavelengths` bins.
fn scene_json(mode: &str, wavelengths: usize) -> String {
    format!(
        r#"{{
  "image": {{"width": {WIDTH}, "height": {HEIGHT}}},
  "camera": {{"eye": [0, 3, 9], "center": [0, 0.6, 0], "up": [0, 1, 0],
             "perspective": {{"fovy": 45, "near": 0.1, "far": 100}}}},
  "light_model": {{"ambient": [0.1, 0.1, 0.1], "local_viewer": true}},
  "lights": [
    {{"space": "eye",   "position": [-3, 4, 5, 1], "diffuse": [0.6, 0.6, 0.6], "specular": [1, 1, 1]}},
    {{"space": "world", "position": [4, 6, 2, 1], "diffuse": [0.4, 0.35, 0.3], "specular": [0.5, 0.5, 0.5],
      "quadratic_attenuation": 0.01}},
    {{"space": "world", "position": [-2.5, 5, 0, 1], "spot_direction": [0, -1, 0],
      "spot_cutoff": 30, "spot_exponent": 8, "diffuse": [0.8, 0.6, 0.3], "specular": [0.8, 0.8, 0.8]}},
    {{"space": "world", "position": [2.5, 5, 0, 1], "spot_direction": [0, -1, 0.2],
      "spot_cutoff": 25, "spot_exponent": 2, "diffuse": [0.3, 0.5, 0.9], "specular": [0.8, 0.8, 0.8]}},
    {{"space": "world", "position": [1, 1, 0.5, 0], "diffuse": [0.2, 0.2, 0.25], "specular": [0.2, 0.2, 0.2]}},
    {{"space": "eye",   "position": [0, 0, 1, 0], "diffuse": [0.1, 0.1, 0.1]}},
    {{"space": "world", "position": [0, 3, -4, 1], "diffuse": [0.3, 0.1, 0.1], "specular": [0.3, 0.3, 0.3],
      "constant_attenuation": 0.5, "linear_attenuation": 0.1}},
    {{"space": "world", "position": [0, 6, 3, 1], "spot_direction": [0, -1, -0.5],
      "spot_cutoff": 45, "spot_exponent": 16, "diffuse": [0.3, 0.3, 0.3], "specular": [0.5, 0.5, 0.5]}}
  ],
  "materials": {{
    "floor":  {{"ambient": [0.6, 0.6, 0.6], "diffuse": [0.6, 0.6, 0.6], "specular": [0.1, 0.1, 0.1], "shininess": 10}},
    "red":    {{"ambient": [0.7, 0.1, 0.1], "diffuse": [0.7, 0.1, 0.1], "specular": [0.6, 0.6, 0.6], "shininess": 40}},
    "green":  {{"ambient": [0.1, 0.6, 0.2], "diffuse": [0.1, 0.6, 0.2], "specular": [0.6, 0.6, 0.6], "shininess": 20}},
    "blue":   {{"ambient": [0.1, 0.2, 0.7], "diffuse": [0.1, 0.2, 0.7], "specular": [0.6, 0.6, 0.6], "shininess": 64}},
    "gold":   {{"ambient": [0.25, 0.2, 0.07], "diffuse": [0.35, 0.27, 0.09], "specular": [0.95, 0.75, 0.3], "shininess": 100}},
    "white":  {{"ambient": [0.8, 0.8, 0.8], "diffuse": [0.8, 0.8, 0.8], "specular": [0.3, 0.3, 0.3], "shininess": 8}}
  }},
  "objects": [
    {{"shape": "quad", "material": "floor", "transform": {{"rotate": [-90, 1, 0, 0], "scale": [8, 8, 1]}}}},
    {{"shape": "sphere", "center": [-2.4, 0.7, 0], "radius": 0.7, "material": "red"}},
    {{"shape": "sphere", "center": [-0.8, 0.7, -0.6], "radius": 0.7, "material": "green"}},
    {{"shape": "sphere", "center": [0.8, 0.7, -0.6], "radius": 0.7, "material": "blue"}},
    {{"shape": "sphere", "center": [2.4, 0.7, 0], "radius": 0.7, "material": "gold"}},
    {{"shape": "sphere", "center": [0, 0.5, 1.4], "radius": 0.5, "material": "white"}}
  ],
  "render": {{"mode": "{mode}", "shading": "phong", "wavelengths": {wavelengths}}}
}}"#
    )
}

fn frames(c: &mut Criterion) {
    let mut g = c.benchmark_group("render_1920x1080_8_lights_phong");
    g.sample_size(10);
    g.warm_up_time(Duration::from_secs(1));
    g.measurement_time(Duration::from_secs(5));
    g.throughput(Throughput::Elements(WIDTH as u64 * HEIGHT as u64));
    for (mode, wavelengths, hoist, label) in [
        ("rgb", 32, true, "rgb"),
        ("spectral", 32, true, "spectral_32"),
        ("spectral", 32, false, "spectral_32_per_wavelength"),
        ("spectral", 81, false, "spectral_81_per_wavelength"),
    ] {
        let mut scene = Scene::from_json(&scene_json(mode, wavelengths), Path::new("."))
            .expect("the bench scene is valid");
        scene.render.hoist = hoist;
        g.bench_function(BenchmarkId::from_parameter(label), |b| {
            b.iter(|| black_box(render(black_box(&scene), &|_| {}).expect("renders")))
        });
    }
    g.finish();
}

criterion_group!(benches, frames);
criterion_main!(benches);

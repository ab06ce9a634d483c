//! The lighting equation against a real OpenGL: Mesa's fixed-function
//! pipeline through OSMesa, each vertex's lit, clamped colour read back in
//! GL_FEEDBACK mode (`tests/reference/generate_opengl.py` wrote
//! `tests/reference/opengl_lighting.json`; its docstring has the layout).
//!
//! Tolerance: 1e-5 per channel (issue 6).  Mesa computes in f32, prism in
//! f64; the generator's own f64 evaluation of the spec agrees with Mesa to
//! ~3e-6.  Shininess exactly 0 with positional lights is left out of the
//! Mesa data (Mesa 22.3 gives less specular there than the spec's 0⁰ = 1);
//! `zero_shininess_follows_the_spec` tests the spec instead.

use glam::{DMat3, DMat4, DVec3, DVec4};
use prism::render::lighting::{
    Face, Light, LightFactors, LightModel, LightSpace, Lighting, Material, clamp_rgb,
    light_factors, shade,
};
use serde_json::Value;

mod common;
use common::json;

/// Per channel, absolute (colours are in [0, 1]).
const TOL: f64 = 1e-5;

fn doc() -> Value {
    json(include_str!("reference/opengl_lighting.json"))
}

fn f(v: &Value) -> f64 {
    v.as_f64().expect("number")
}

fn rgb(v: &Value) -> [f64; 3] {
    [f(&v[0]), f(&v[1]), f(&v[2])]
}

fn vec3(v: &Value) -> DVec3 {
    DVec3::new(f(&v[0]), f(&v[1]), f(&v[2]))
}

fn mat4(v: &Value) -> DMat4 {
    let a: Vec<f64> = v.as_array().expect("16 numbers").iter().map(f).collect();
    DMat4::from_cols_slice(&a)
}

fn light(v: &Value) -> Light<[f64; 3]> {
    let index = v["index"].as_u64().expect("index") as usize;
    if v.get("defaults").and_then(Value::as_bool) == Some(true) {
        return Light::gl_default(index);
    }
    let p = &v["position"];
    let light = Light {
        ambient: rgb(&v["ambient"]),
        diffuse: rgb(&v["diffuse"]),
        specular: rgb(&v["specular"]),
        position: DVec4::new(f(&p[0]), f(&p[1]), f(&p[2]), f(&p[3])),
        spot_direction: vec3(&v["spot_direction"]),
        spot_exponent: f(&v["spot_exponent"]),
        spot_cutoff: f(&v["spot_cutoff"]),
        attenuation: [
            f(&v["constant_attenuation"]),
            f(&v["linear_attenuation"]),
            f(&v["quadratic_attenuation"]),
        ],
        // Given under the modelview current at glLightfv: a world light
        // with that matrix as the view.
        space: LightSpace::World,
    };
    light.to_eye(&mat4(&v["modelview"]))
}

fn material(v: &Value) -> Material<[f64; 3]> {
    if v.is_null() {
        return Material::default();
    }
    Material {
        ambient: rgb(&v["ambient"]),
        diffuse: rgb(&v["diffuse"]),
        specular: rgb(&v["specular"]),
        emission: rgb(&v["emission"]),
        shininess: f(&v["shininess"]),
    }
}

fn diffuse_alpha(v: &Value) -> f64 {
    if v.is_null() {
        1.0
    } else {
        f(&v["diffuse"][3])
    }
}

#[test]
fn lit_vertices_match_mesa() {
    let doc = doc();
    let cases = doc["cases"].as_array().expect("cases");
    assert!(cases.len() >= 30, "{} cases", cases.len());
    let (mut worst, mut count, mut inside) = (0.0f64, 0usize, 0usize);
    for case in cases {
        let name = case["name"].as_str().unwrap_or("?");
        let lights: Vec<_> = case["lights"]
            .as_array()
            .expect("lights")
            .iter()
            .map(light)
            .collect();
        let model = LightModel {
            ambient: if case["scene_ambient"].is_null() {
                LightModel::default().ambient
            } else {
                rgb(&case["scene_ambient"])
            },
            local_viewer: case["local_viewer"].as_bool().expect("local_viewer"),
            two_sided: case["two_side"].as_bool().expect("two_side"),
        };
        let (front, back) = (material(&case["front"]), material(&case["back"]));
        let lighting = Lighting::new(&lights, model, front, back, &DMat4::IDENTITY)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
        let mv = mat4(&case["modelview"]);
        // GL's normal matrix: the inverse transpose of the upper 3 × 3
        // (GL_NORMALIZE off: the generator's normals and rigid matrices
        // keep them unit).
        let normal_matrix = DMat3::from_mat4(mv).inverse().transpose();
        let vertices = case["vertices"].as_array().expect("vertices");
        assert!(vertices.len() >= 64, "{name}: {} vertices", vertices.len());
        for v in vertices {
            let p = mv.transform_point3(vec3(&v["position"]));
            let n = normal_matrix * vec3(&v["normal"]);
            let face = match v["face"].as_str() {
                Some("back") => Face::Back,
                _ => Face::Front,
            };
            let ours = clamp_rgb(lighting.shade(p, n, face));
            let mesa = &v["color"];
            for c in 0..3 {
                let d = (ours[c] - f(&mesa[c])).abs();
                assert!(
                    d <= TOL,
                    "{name}: vertex {v}: channel {c}: prism {} vs Mesa {} (|Δ| {d:e})",
                    ours[c],
                    f(&mesa[c])
                );
                worst = worst.max(d);
                inside += (ours[c] > 0.0 && ours[c] < 1.0) as usize;
            }
            // Alpha is the lit face's diffuse alpha.
            let side = if face == Face::Back && case["two_side"] == true {
                &case["back"]
            } else {
                &case["front"]
            };
            let alpha = diffuse_alpha(side).clamp(0.0, 1.0);
            assert!((alpha - f(&mesa[3])).abs() <= TOL, "{name}: alpha");
            count += 1;
        }
    }
    println!(
        "{} cases, {count} vertices: max |prism − Mesa| {worst:.2e} per channel; \
         {:.1} % of channels strictly inside (0, 1)",
        cases.len(),
        100.0 * inside as f64 / (3 * count) as f64
    );
    assert!(count >= 30 * 64);
}

/// The lecture's worked example: diffuse (0.8, 0.2, 0.1) under a light
/// (0.15, 0.7, 0.15) reflects (0.12, 0.14, 0.015) — the channel-wise
/// product, with N·L = 1 and nothing else lit.
#[test]
fn lecture_diffuse_example() {
    let light = Light::with_colours([0.0; 3], [0.15, 0.7, 0.15], [0.0; 3]);
    let material = Material {
        ambient: [0.0; 3],
        diffuse: [0.8, 0.2, 0.1],
        specular: [0.0; 3],
        emission: [0.0; 3],
        shininess: 0.0,
    };
    let model = LightModel {
        ambient: [0.0; 3],
        ..LightModel::default()
    };
    let lighting = Lighting::new(
        &[light],
        model,
        material.clone(),
        material,
        &DMat4::IDENTITY,
    )
    .unwrap();
    // The default light shines from +z onto a surface facing +z.
    let c = lighting.shade(DVec3::ZERO, DVec3::Z, Face::Front);
    for (got, want) in c.iter().zip([0.12, 0.14, 0.015]) {
        assert!((got - want).abs() < 1e-15, "{c:?}");
    }
}

/// At shininess 0 the specular factor is (N⊙H)⁰ = 1 wherever N·L > 0, even
/// where N·H ≤ 0 (the spec's 0⁰ = 1) — here for a positional light, where
/// Mesa 22.3 departs from the spec.
#[test]
fn zero_shininess_follows_the_spec() {
    let mut l = Light::gl_default(0);
    l.position = DVec4::new(0.0, 3.0, 1.0, 1.0);
    let n = DVec3::new(0.0, 1.0, 0.0);
    let p = DVec3::ZERO;
    let f: LightFactors = light_factors(&l, p, n, 0.0, false);
    assert_eq!(f.specular, f.ambient); // att · spot · 1
    // Light behind the surface: no specular (f = 0), no diffuse.
    let g = light_factors(&l, p, -n, 0.0, false);
    assert_eq!((g.diffuse, g.specular), (0.0, 0.0));
    // And the whole equation: emission + ambient terms + diffuse + specular.
    let m = Material::uniform(0.2, 0.8, 0.5, 0.1, 0.0, [0.0; 3]);
    let c = shade(&m, &[0.2; 3], std::slice::from_ref(&l), &[f]);
    let want = 0.1 + 0.2 * 0.2 + f.diffuse * 0.8 + 0.5;
    assert!((c[0] - want).abs() < 1e-15, "{c:?} vs {want}");
}

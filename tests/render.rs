//! The renderer end to end: scene errors name their JSON path; rgb mode
//! writes exactly the lit (clamped) values of the lighting equation;
//! shading modes mean what OpenGL means; spectral mode integrates what the
//! colour core integrates; eye vs world lights; the CLI's exit codes.
//!
//! Tolerances: rgb mode 1e-6 (the frame stores f32); spectral mode against
//! its own discrete sum 1e-6, against rgb mode 0.02 (the RGB upsampling's
//! round trip plus 32-bin sampling; measured below).

use std::path::Path;

use glam::{DMat4, DVec3};
use prism::render::camera::look_at;
use prism::render::film::Frame;
use prism::render::lighting::{Face, Light, LightModel, Lighting, Material, clamp_rgb};
use prism::render::pipeline::render;
use prism::render::scene::Scene;
use serde_json::{Value, json};

mod common;
use common::{prism_cmd, temp_dir, write_file};

fn scene(v: Value) -> Scene {
    Scene::from_json(&v.to_string(), Path::new(".")).unwrap_or_else(|e| panic!("{e}"))
}

fn scene_err(v: Value) -> String {
    Scene::from_json(&v.to_string(), Path::new("."))
        .expect_err("must be rejected")
        .to_string()
}

/// A camera at +z looking at a quad of half-size 2 in z = 0 (ortho, one
/// pixel per 0.1 unit), lit by `lights`.
fn quad_scene(lights: Value, material: Value, render: Value) -> Value {
    json!({
        "image": {"width": 40, "height": 40},
        "camera": {"eye": [0, 0, 5], "center": [0, 0, 0], "up": [0, 1, 0],
                   "ortho": [-2, 2, -2, 2, 0.1, 100]},
        "lights": lights,
        "materials": {"m": material},
        "objects": [{"shape": "quad", "material": "m", "transform": {"scale": [2, 2, 1]}}],
        "render": render
    })
}

fn pixel(f: &Frame, i: u32, j: u32) -> [f64; 3] {
    f.pixels[(j * f.width + i) as usize].map(f64::from)
}

#[test]
fn scene_errors_name_the_json_path() {
    let base = || {
        quad_scene(
            json!([{"position": [0, 0, 1, 0]}, {}, {"spot_cutoff": 45}]),
            json!({"diffuse": [0.5, 0.5, 0.5]}),
            json!({}),
        )
    };
    let mut v = base();
    v["lights"][2]["spot_cutoff"] = json!(120);
    assert_eq!(
        scene_err(v),
        "lights[2].spot_cutoff: 120 is outside [0, 90] ∪ {180}"
    );
    let mut v = base();
    v["lights"][1]["spot_kutoff"] = json!(10);
    let e = scene_err(v);
    assert!(
        e.starts_with("lights[1]") && e.contains("spot_kutoff"),
        "{e}"
    );
    let mut v = base();
    v["materials"]["m"]["shininess"] = json!(200);
    assert_eq!(
        scene_err(v),
        "materials.m.shininess: 200 is outside [0, 128]"
    );
    let mut v = base();
    v["lights"][0]["quadratic_attenuation"] = json!(-1);
    assert!(scene_err(v).starts_with("lights[0].quadratic_attenuation: -1"));
    let mut v = base();
    v["objects"][0]["material"] = json!("nope");
    assert!(scene_err(v).starts_with("objects[0].material: 'nope'"));
    let mut v = base();
    v["materials"]["m"]["diffuse"] = json!({"colour": 3});
    let e = scene_err(v);
    assert!(
        e.starts_with("materials.m.diffuse") && e.contains("expected a colour"),
        "{e}"
    );
    let mut v = base();
    v["image"]["width"] = json!(20000);
    assert!(scene_err(v).starts_with("image.width: 20000 is outside [1, 16384]"));
    let mut v = base();
    v["lights"] = json!([{}, {}, {}, {}, {}, {}, {}, {}, {}]);
    assert!(scene_err(v).starts_with("lights: 9 lights"));
    let mut v = base();
    v["render"]["mode"] = json!("hdr");
    assert!(scene_err(v).starts_with("render.mode"));
    let mut v = base();
    v["camera"]["perspective"] = json!({"fovy": 40, "near": 0.1, "far": 10});
    assert!(scene_err(v).starts_with("camera: give exactly one"));
    let mut v = base();
    v["materials"]["m"]["back"] = json!({"back": {"shininess": 500}});
    assert!(scene_err(v).starts_with("materials.m.back.back"));
    let mut v = base();
    v["camera"]["ortho"] = json!([-1, 1, -1, 1, 10, 0.1]);
    assert!(scene_err(v).starts_with("camera.ortho: near 10 must be < far 0.1"));
    let e = scene_err(json!([1, 2]));
    assert!(e.starts_with("scene: "), "{e}");
}

/// In rgb mode each pixel is clamp(equation) at the point it sees; here
/// recomputed with the lighting module at the pixel centre's point.
#[test]
fn rgb_mode_writes_the_lit_values() {
    let lights = json!([
        {"position": [1, 1, 2, 1], "diffuse": [0.9, 0.7, 0.5], "specular": [1, 1, 1],
         "linear_attenuation": 0.2},
        {"position": [-1, 0, 1, 0], "diffuse": [0.1, 0.3, 0.2], "ambient": [0.1, 0.1, 0.1]}
    ]);
    let material = json!({"diffuse": [0.8, 0.6, 0.4], "specular": [0.5, 0.5, 0.5],
                          "shininess": 20, "ambient": [0.3, 0.2, 0.1]});
    let s = scene(quad_scene(lights, material, json!({"shading": "phong"})));
    let f = render(&s, &|_| {}).unwrap().frame;
    // The same lights and material through the library.
    let mut l0 = Light::with_colours([0.0; 3], [0.9, 0.7, 0.5], [1.0; 3]);
    l0.position = glam::DVec4::new(1.0, 1.0, 2.0, 1.0);
    l0.attenuation = [1.0, 0.2, 0.0];
    let mut l1 = Light::with_colours([0.1; 3], [0.1, 0.3, 0.2], [0.0; 3]);
    l1.position = glam::DVec4::new(-1.0, 0.0, 1.0, 0.0);
    let m = Material {
        ambient: [0.3, 0.2, 0.1],
        diffuse: [0.8, 0.6, 0.4],
        specular: [0.5; 3],
        emission: [0.0; 3],
        shininess: 20.0,
    };
    let lighting = Lighting::new(
        &[l0, l1],
        LightModel::default(),
        m.clone(),
        m,
        &DMat4::IDENTITY,
    )
    .unwrap();
    let view = look_at(DVec3::new(0.0, 0.0, 5.0), DVec3::ZERO, DVec3::Y);
    let mut worst = 0.0f64;
    for (i, j) in [(0, 0), (20, 20), (5, 31), (39, 12), (27, 3)] {
        let world = DVec3::new(
            -2.0 + (i as f64 + 0.5) * 0.1,
            2.0 - (j as f64 + 0.5) * 0.1,
            0.0,
        );
        let p = view.transform_point3(world);
        let want = clamp_rgb(lighting.shade(p, DVec3::Z, Face::Front));
        let got = pixel(&f, i, j);
        for c in 0..3 {
            worst = worst.max((got[c] - want[c]).abs());
        }
    }
    assert!(worst < 1e-6, "worst {worst}");
}

/// A flat quad under a directional light with an infinite viewer lights
/// every point alike: phong, gouraud and flat give the same colour, and
/// wireframe draws only the edges in it.
#[test]
fn shading_modes_agree_where_lighting_is_uniform() {
    let lights = json!([{"position": [0.3, 0.4, 1, 0], "diffuse": [0.9, 0.8, 0.7], "specular": [0.4, 0.4, 0.4]}]);
    let material = json!({"diffuse": [0.7, 0.5, 0.3], "specular": [1, 1, 1], "shininess": 8});
    let colours: Vec<[f64; 3]> = ["phong", "gouraud", "flat"]
        .iter()
        .map(|sh| {
            let s = scene(quad_scene(
                lights.clone(),
                material.clone(),
                json!({"shading": sh}),
            ));
            pixel(&render(&s, &|_| {}).unwrap().frame, 13, 21)
        })
        .collect();
    for c in &colours[1..] {
        for k in 0..3 {
            assert!((c[k] - colours[0][k]).abs() < 1e-6, "{colours:?}");
        }
    }
    let s = scene(quad_scene(
        lights,
        material,
        json!({"shading": "wireframe"}),
    ));
    let f = render(&s, &|_| {}).unwrap().frame;
    assert_eq!(pixel(&f, 13, 21), [0.0; 3], "inside a face: background");
    let edge = pixel(&f, 0, 21); // the quad's left edge, x = −2
    assert!(
        (edge[0] - colours[0][0]).abs() < 1e-6,
        "{edge:?} vs {:?}",
        colours[0]
    );
}

/// Spectral mode: a diffuse quad, light and material given as spectra,
/// N·L = 1: the pixel is M⁻¹ Σ_k E(λ_k) R(λ_k) w(λ_k) — the discrete sum of
/// the colour core's weights — and, for RGB colours under a white light,
/// close to rgb mode's value.
#[test]
fn spectral_mode_integrates_per_wavelength() {
    let lights = json!([{"position": [0, 0, 1, 0], "diffuse": {"illuminant": "A", "scale": 0.8}, "specular": [0, 0, 0]}]);
    let refl: Vec<f64> = (0..9).map(|i| 0.2 + 0.07 * i as f64).collect();
    let wl: Vec<f64> = (0..9).map(|i| 380.0 + 50.0 * i as f64).collect();
    let material = json!({"diffuse": {"wavelengths": wl, "values": refl}, "ambient": [0, 0, 0]});
    let mut v = quad_scene(
        lights,
        material,
        json!({"mode": "spectral", "wavelengths": 16}),
    );
    v["light_model"] = json!({"ambient": [0, 0, 0]});
    let f = render(&scene(v), &|_| {}).unwrap().frame;
    let got = pixel(&f, 20, 20);
    // Independently: the same 16 bins, CIE 1931 CMFs interpolated, A
    // normalised to Y = 0.8, the reflectance linearly interpolated.
    let ctx = prism::render::colour::SpectralContext::new(
        16,
        prism::render::scene::Upsampling::Jakob2019,
    )
    .unwrap();
    let a = prism::data::illuminant("A")
        .unwrap()
        .align(ctx.shape)
        .unwrap();
    let ya = ctx.xyz(a.values())[1];
    let r =
        prism::spectra::SampledSpectrum::new(wl, (0..9).map(|i| 0.2 + 0.07 * i as f64).collect())
            .unwrap()
            .align(ctx.shape)
            .unwrap();
    let e: Vec<f64> = a
        .values()
        .iter()
        .zip(r.values())
        .map(|(a, r)| 0.8 * a / ya * r)
        .collect();
    let xyz = ctx.xyz(&e);
    let want = prism::render::colour::srgb().xyz_to_rgb(xyz);
    for c in 0..3 {
        assert!((got[c] - want[c]).abs() < 1e-6, "{got:?} vs {want:?}");
    }
    // Under A the grey-ish reflector is warm: red > blue.
    assert!(got[0] > 1.5 * got[2], "{got:?}");

    // RGB colours under a white (D65-like) light: spectral ≈ rgb mode.
    let lights =
        json!([{"position": [0.2, 0.3, 1, 0], "diffuse": [0.9, 0.9, 0.9], "specular": [0, 0, 0]}]);
    let material = json!({"diffuse": [0.7, 0.35, 0.15], "ambient": [0.2, 0.2, 0.2]});
    let mut worst = 0.0f64;
    let rgb = render(
        &scene(quad_scene(lights.clone(), material.clone(), json!({}))),
        &|_| {},
    )
    .unwrap()
    .frame;
    let spec = render(
        &scene(quad_scene(
            lights,
            material,
            json!({"mode": "spectral", "wavelengths": 32}),
        )),
        &|_| {},
    )
    .unwrap()
    .frame;
    for (a, b) in rgb.pixels.iter().zip(&spec.pixels) {
        for c in 0..3 {
            worst = worst.max((a[c] as f64 - b[c] as f64).abs());
        }
    }
    println!("spectral (32 bins) vs rgb mode, white light: max |Δ| {worst:.2e} (linear)");
    assert!(worst < 0.02, "{worst}");
}

/// A world light stays put when the camera moves (the quad's centre keeps
/// its colour); an eye light moves with it.
#[test]
fn eye_lights_move_with_the_camera_world_lights_do_not() {
    let centre = |space: &str, eye: [f64; 3]| {
        let mut v = quad_scene(
            json!([{"space": space, "position": [0, 0, 1, 0], "diffuse": [1, 1, 1], "specular": [0, 0, 0]}]),
            json!({"diffuse": [0.8, 0.8, 0.8], "ambient": [0, 0, 0]}),
            json!({}),
        );
        v["camera"]["eye"] = json!(eye);
        v["light_model"] = json!({"ambient": [0, 0, 0]});
        pixel(&render(&scene(v), &|_| {}).unwrap().frame, 20, 20)[0]
    };
    let (w1, w2) = (
        centre("world", [0.0, 0.0, 5.0]),
        centre("world", [3.0, 0.0, 4.0]),
    );
    let (e1, e2) = (
        centre("eye", [0.0, 0.0, 5.0]),
        centre("eye", [3.0, 0.0, 4.0]),
    );
    assert!((w1 - w2).abs() < 1e-6, "world light: {w1} vs {w2}");
    assert!((e1 - e2).abs() > 0.05, "eye light: {e1} vs {e2}");
}

/// `prism render SCENE -o OUT EXTRA…`.
fn render_cli(scene: &Path, out: &Path, extra: &[&str]) -> std::process::Output {
    prism_cmd()
        .arg("render")
        .arg(scene)
        .arg("-o")
        .arg(out)
        .args(extra)
        .output()
        .unwrap()
}

#[test]
fn cli_render_errors_and_atomic_output() {
    let dir = temp_dir();
    let good = quad_scene(json!([{}]), json!({"diffuse": [0.5, 0.5, 0.5]}), json!({}));
    let path = write_file(dir.path(), "s.json", &good.to_string());
    let out = dir.path().join("out.png");
    let ok = render_cli(&path, &out, &[]);
    assert!(
        ok.status.success(),
        "{}",
        String::from_utf8_lossy(&ok.stderr)
    );
    assert!(out.exists());
    let exr = dir.path().join("out.exr");
    let ok = render_cli(&path, &exr, &[]);
    assert!(ok.status.success() && exr.exists());

    let mut bad = good.clone();
    bad["lights"][0]["spot_cutoff"] = json!(120);
    std::fs::write(&path, bad.to_string()).unwrap();
    let target = dir.path().join("bad.png");
    let r = render_cli(&path, &target, &[]);
    assert_eq!(r.status.code(), Some(1));
    let e = String::from_utf8_lossy(&r.stderr);
    assert!(
        e.contains("lights[0].spot_cutoff: 120 is outside [0, 90] ∪ {180}"),
        "{e}"
    );
    assert!(!target.exists(), "no output on failure");

    let r = prism_cmd()
        .args(["render", path.to_str().unwrap(), "-o", "x.jpg"])
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2));
    let r = prism_cmd()
        .args([
            "render",
            path.to_str().unwrap(),
            "-o",
            "x.png",
            "--width",
            "100000",
        ])
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2));
    // Only the temporary files' directory entries: none left behind.
    let left: Vec<_> = std::fs::read_dir(dir.path())
        .unwrap()
        .filter_map(|e| e.ok())
        .filter(|e| e.file_name().to_string_lossy().starts_with(".prism"))
        .collect();
    assert!(left.is_empty());
}

/// OBJ meshes (tobj), CSV colours, two-sided lighting through the renderer.
#[test]
fn obj_meshes_csv_colours_and_back_faces() {
    let dir = temp_dir();
    // A square in z = 0 as an OBJ, wound counter-clockwise from +z.
    write_file(
        dir.path(),
        "sq.obj",
        "v -2 -2 0\nv 2 -2 0\nv 2 2 0\nv -2 2 0\nf 1 2 3\nf 1 3 4\n",
    );
    write_file(dir.path(), "r.csv", "wavelength,flat\n380,0.25\n780,0.25\n");
    let mk = |eye: [f64; 3], two_sided: bool| {
        let v = json!({
            "image": {"width": 20, "height": 20},
            "camera": {"eye": eye, "center": [0, 0, 0], "up": [0, 1, 0], "ortho": [-1, 1, -1, 1, 0.1, 100]},
            "light_model": {"ambient": [0, 0, 0], "two_sided": two_sided},
            "lights": [{"space": "eye", "position": [0, 0, 1, 0], "diffuse": [1, 1, 1], "specular": [0, 0, 0]}],
            "materials": {"m": {"diffuse": {"csv": "r.csv", "column": "flat"}, "ambient": [0, 0, 0],
                                "back": {"diffuse": [0.1, 0.6, 0.1], "ambient": [0, 0, 0]}}},
            "objects": [{"shape": "mesh", "file": "sq.obj", "material": "m"}]
        });
        let s = Scene::from_json(&v.to_string(), dir.path()).unwrap();
        pixel(&render(&s, &|_| {}).unwrap().frame, 10, 10)
    };
    // Front: the CSV's flat 0.25 reflectance under a white light, N·L = 1
    // (the colour core's XYZ of 0.25 × D65 → sRGB: 0.25 each to 1e-3).
    let front = mk([0.0, 0.0, 5.0], true);
    for c in front {
        assert!((c - 0.25).abs() < 1e-3, "{front:?}");
    }
    // Back, two-sided: the back material with −N facing the eye light.
    let back = mk([0.0, 0.0, -5.0], true);
    assert!(
        (back[0] - 0.1).abs() < 1e-6 && (back[1] - 0.6).abs() < 1e-6,
        "{back:?}"
    );
    // Back, one-sided: the front material with N facing away: black.
    assert_eq!(mk([0.0, 0.0, -5.0], false), [0.0; 3]);
    // A missing OBJ names the object.
    let v = json!({
        "image": {"width": 4, "height": 4},
        "camera": {"eye": [0, 0, 5], "center": [0, 0, 0], "ortho": [-1, 1, -1, 1, 0.1, 100]},
        "materials": {"m": {}},
        "objects": [{"shape": "mesh", "file": "missing.obj", "material": "m"}]
    });
    let s = Scene::from_json(&v.to_string(), dir.path()).unwrap();
    let e = render(&s, &|_| {}).unwrap_err();
    assert!(e.starts_with("objects[0].file"), "{e}");
}

/// Exact hoisting: spectral renders with the (material, light, term)
/// products folded into XYZ equal the per-wavelength loop to rounding
/// (the frame is f32: 1e-6 of the brightest pixel).
#[test]
fn hoisting_equals_the_per_wavelength_loop() {
    let text = std::fs::read_to_string("examples/scenes/readme.json").unwrap();
    let mut v = common::json(&text);
    v["image"] = json!({"width": 96, "height": 64});
    v["light_model"]["two_sided"] = json!(true);
    v["render"]["wavelengths"] = json!(32);
    for shading in ["phong", "gouraud"] {
        v["render"]["shading"] = json!(shading);
        let mut frame = |hoist: bool| {
            v["render"]["hoist"] = json!(hoist);
            let s = Scene::from_json(&v.to_string(), Path::new("examples/scenes")).unwrap();
            render(&s, &|_| {}).unwrap().frame
        };
        let (a, b) = (frame(true), frame(false));
        let peak = b
            .pixels
            .iter()
            .flatten()
            .fold(0.0f32, |m, v| m.max(v.abs())) as f64;
        let worst = a
            .pixels
            .iter()
            .flatten()
            .zip(b.pixels.iter().flatten())
            .fold(0.0f64, |m, (x, y)| m.max((*x as f64 - *y as f64).abs()));
        assert!(
            peak > 0.1 && worst <= 1e-6 * peak,
            "{shading}: {worst} of {peak}"
        );
    }
}

/// Energy conservation per wavelength: diffuse + specular above 1 at some
/// wavelength is a warning naming it (spectral) or the channel (rgb), and
/// an error under `prism render --strict`.
#[test]
fn energy_conservation_is_checked_per_wavelength() {
    let v = |mode: &str| {
        json!({
            "image": {"width": 8, "height": 8},
            "camera": {"eye": [0, 0, 5], "center": [0, 0, 0], "ortho": [-1, 1, -1, 1, 0.1, 10]},
            "materials": {
                "hot": {"diffuse": {"wavelengths": [380, 600, 780], "values": [0.5, 0.9, 0.5]},
                        "specular": [0.3, 0.3, 0.3]},
                "fine": {"diffuse": [0.5, 0.5, 0.5], "specular": [0.4, 0.4, 0.4]}
            },
            "objects": [{"shape": "quad", "material": "hot"}],
            "render": {"mode": mode, "wavelengths": 16}
        })
    };
    let spectral = render(&scene(v("spectral")), &|_| {}).unwrap();
    assert_eq!(spectral.energy.len(), 1, "{:?}", spectral.energy);
    let e = &spectral.energy[0];
    assert!(
        e.starts_with("materials.hot: diffuse + specular = 1.18") && e.contains("592.5 nm"),
        "{e}"
    );
    assert!(spectral.warnings.contains(e));
    let rgb = render(&scene(v("rgb")), &|_| {}).unwrap();
    assert!(
        rgb.energy.len() == 1 && rgb.energy[0].contains(" at R "),
        "{:?}",
        rgb.energy
    );

    let dir = temp_dir();
    let path = write_file(dir.path(), "hot.json", &v("spectral").to_string());
    let out = dir.path().join("hot.png");
    let r = render_cli(&path, &out, &["--strict"]);
    assert_eq!(r.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&r.stderr).contains("592.5 nm"));
    assert!(!out.exists());
    let r = render_cli(&path, &out, &[]);
    assert!(r.status.success() && out.exists());
    assert!(String::from_utf8_lossy(&r.stderr).contains("warning"));
}

/// Spectral OpenEXR (Fichet et al. 2021) out of the renderer and back
/// through `prism color --image`: the same colours as the direct render (to
/// one 8-bit code: the direct render hoists in f64, the EXR holds f32
/// spectra), and the channels named by wavelength.
#[test]
fn spectral_exr_round_trip() {
    let dir = temp_dir();
    let scene = "examples/scenes/readme.json";
    let exr = dir.path().join("s.exr");
    let png = dir.path().join("from_exr.png");
    let direct = dir.path().join("direct.png");
    let run = |args: &[&str]| {
        let r = prism_cmd().args(args).output().unwrap();
        assert!(
            r.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&r.stderr)
        );
    };
    let size = ["--width", "96", "--height", "64", "--wavelengths", "32"];
    let render_to = |out: &Path, extra: &[&str]| {
        run(&[
            &["render", scene, "-o", out.to_str().unwrap()][..],
            &size,
            extra,
        ]
        .concat())
    };
    render_to(&exr, &["--spectral-exr"]);
    run(&[
        "color",
        "--image",
        exr.to_str().unwrap(),
        "-o",
        png.to_str().unwrap(),
    ]);
    render_to(&direct, &[]);
    let image = prism::io::fichet2021::read(&exr).unwrap();
    assert_eq!(
        (image.width, image.height, image.wavelengths.len()),
        (96, 64, 32)
    );
    assert_eq!(image.wavelengths[0], 386.25);
    let a = image::open(&png).unwrap().to_rgb8();
    let b = image::open(&direct).unwrap().to_rgb8();
    let worst = a
        .as_raw()
        .iter()
        .zip(b.as_raw())
        .map(|(x, y)| x.abs_diff(*y))
        .max()
        .unwrap();
    assert!(worst <= 1, "max 8-bit difference {worst}");
    // Wrong uses are usage errors.
    let r = prism_cmd()
        .args(["render", scene, "-o", "x.png", "--spectral-exr"])
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2));
    let r = prism_cmd()
        .args(["color", "--image", exr.to_str().unwrap()])
        .output()
        .unwrap();
    assert_eq!(r.status.code(), Some(2));
}

/// Review findings, fixed: wireframe edges are clipped (a huge quad
/// finishes at once and a floor reaching behind the camera still draws),
/// a flat quad is one colour, two-sided wireframe takes the back colours,
/// and oversized colours are errors at their own path.
#[test]
fn wireframe_clipping_flat_quads_and_colour_bounds() {
    let base = |objects: Value, shading: &str| {
        json!({
            "image": {"width": 64, "height": 48},
            "camera": {"eye": [0, 1, 0], "center": [0, 0.5, -10], "perspective": {"fovy": 60, "near": 0.1, "far": 100}},
            "light_model": {"two_sided": true, "ambient": [0, 0, 0]},
            "lights": [{"position": [1.5, 1.5, 1, 1]}],
            "materials": {"m": {"diffuse": [0, 0.8, 0], "ambient": [0, 0, 0], "back": {"diffuse": [0.8, 0, 0], "ambient": [0, 0, 0]}}},
            "objects": objects,
            "render": {"shading": shading}
        })
    };
    let lit = |f: &Frame| {
        f.pixels
            .iter()
            .filter(|p| p.iter().any(|c| *c > 0.0))
            .count()
    };
    // A quad of side 2e12 in wireframe: clipped, so it returns promptly.
    let huge = base(
        json!([{"shape": "quad", "material": "m", "transform": {"scale": [1e12, 1e12, 1]}}]),
        "wireframe",
    );
    render(&scene(huge), &|_| {}).unwrap();
    // A floor under the camera, reaching behind it, its right edge in
    // view: that edge is clipped at the near plane, not dropped.
    let floor =
        json!([{"shape": "quad", "material": "m", "transform": {"rotate": [-90, 1, 0, 0]}}]);
    let mut v = base(floor.clone(), "wireframe");
    v["camera"] = json!({"eye": [0.95, 0.5, 0], "center": [0.95, 0.3, -5], "perspective": {"fovy": 60, "near": 0.1, "far": 100}});
    let wire = render(&scene(v), &|_| {}).unwrap().frame;
    assert!(lit(&wire) > 20, "{} wireframe pixels", lit(&wire));
    // A flat-shaded quad is one colour (both triangles provoke from vertex 3).
    let mut v = base(
        json!([{"shape": "quad", "material": "m", "transform": {"translate": [0, 0.5, -3]}}]),
        "flat",
    );
    v["camera"] = json!({"eye": [0, 0.5, 0], "center": [0, 0.5, -3], "ortho": [-1.5, 1.5, -1.5, 1.5, 0.1, 10]});
    let f = render(&scene(v.clone()), &|_| {}).unwrap().frame;
    let mut colours: Vec<[u32; 3]> = f
        .pixels
        .iter()
        .filter(|p| p[1] > 0.0)
        .map(|p| p.map(|c| c.to_bits()))
        .collect();
    colours.sort();
    colours.dedup();
    assert_eq!(colours.len(), 1, "{colours:?}");
    // Seen from behind, two-sided: the wireframe has the back (red) colour.
    v["objects"][0]["transform"]["rotate"] = json!([180, 0, 1, 0]);
    v["render"]["shading"] = json!("wireframe");
    let f = render(&scene(v), &|_| {}).unwrap().frame;
    assert!(f.pixels.iter().any(|p| p[0] > 0.0) && f.pixels.iter().all(|p| p[1] == 0.0));
    // Colours beyond ±1e9: an error at the light's path, not NaN pixels.
    let mut v = base(floor, "phong");
    v["lights"][0]["diffuse"] = json!([1e300, 1e300, 1e300]);
    let e = render(&scene(v), &|_| {}).unwrap_err();
    assert!(e.starts_with("lights[0].diffuse: a value is"), "{e}");
}

/// `render.wavelengths: "auto"` (the default) hoists on 1 nm bins: within
/// ΔE2000 0.5 (issue 7's bound; measured 0: the f32 pixels are identical)
/// of a 1 nm per-wavelength render on every example scene (in spectral
/// mode), the dispersive prism included (its split rays follow every bin),
/// and `--explain` says so.
#[test]
fn auto_wavelengths_match_a_1_nm_render() {
    use prism::difference::{ParametricFactors, delta_e_cie2000};
    use prism::models::cie_lab::xyz_to_lab;
    let srgb = prism::render::colour::srgb();
    let mut names: Vec<String> = std::fs::read_dir("examples/scenes")
        .unwrap()
        .filter_map(|e| {
            let name = e.unwrap().file_name().into_string().unwrap();
            name.strip_suffix(".json").map(str::to_owned)
        })
        .collect();
    names.sort();
    assert!(names.len() >= 20, "{names:?}");
    for name in &names {
        let text = std::fs::read_to_string(format!("examples/scenes/{name}.json")).unwrap();
        let mut v = common::json(&text);
        // Every example scene, the rgb ones rendered spectrally too.
        v["render"]["mode"] = json!("spectral");
        v["image"] = json!({"width": 48, "height": 32});
        v["render"]["wavelengths"] = json!("auto");
        let auto = render(&scene_in(&v), &|_| {}).unwrap().frame;
        v["render"]["wavelengths"] = json!(400);
        v["render"]["hoist"] = json!(false);
        let reference = render(&scene_in(&v), &|_| {}).unwrap().frame;
        let white = [0.95047, 1.0, 1.08883];
        let lab = |p: &[f32; 3]| xyz_to_lab(srgb.rgb_to_xyz(p.map(f64::from)), white);
        let worst = auto
            .pixels
            .iter()
            .zip(&reference.pixels)
            .map(|(a, b)| delta_e_cie2000(lab(a), lab(b), ParametricFactors::REFERENCE))
            .fold(0.0f64, f64::max);
        eprintln!("{name}: auto vs 1 nm worst ΔE2000 {worst:.2e}");
        assert!(worst <= 0.5, "{name}: ΔE2000 {worst}");
    }
    let r = prism_cmd()
        .args(["render", "examples/scenes/readme.json", "-o"])
        .arg(std::env::temp_dir().join("prism-explain.png"))
        .args(["--explain", "--width", "16", "--height", "12"])
        .output()
        .unwrap();
    let e = String::from_utf8_lossy(&r.stderr);
    assert!(r.status.success() && e.contains("400 bins, hoisted"), "{e}");
}

fn scene_in(v: &Value) -> Scene {
    Scene::from_json(&v.to_string(), Path::new("examples/scenes")).unwrap_or_else(|e| panic!("{e}"))
}

/// A camera at +z looking at a glass or mirror quad (rgb or spectral),
/// an emitter behind the camera that only reflections see.
fn optics_scene(material: Value, render: Value) -> Value {
    let lamp = if render["mode"] == "spectral" {
        json!({"illuminant": "D65"})
    } else {
        json!([1, 1, 1])
    };
    json!({
        "image": {"width": 9, "height": 9},
        "camera": {"eye": [0, 0, 5], "center": [0, 0, 0], "up": [0, 1, 0],
                   "perspective": {"fovy": 10, "near": 0.1, "far": 100}},
        "light_model": {"ambient": [0, 0, 0]},
        "lights": [{"diffuse": [0, 0, 0], "specular": [0, 0, 0]}],
        "materials": {
            "m": material,
            "lamp": {"emission": lamp, "ambient": [0, 0, 0], "diffuse": [0, 0, 0]}
        },
        "objects": [
            {"shape": "quad", "material": "m", "transform": {"scale": [3, 3, 1]}},
            {"shape": "quad", "material": "lamp",
             "transform": {"translate": [0, 0, 8], "rotate": [180, 0, 1, 0], "scale": [20, 20, 1]}}
        ],
        "render": render
    })
}

/// Whitted rays against closed forms.  A mirror of reflectance 0.5 shows
/// half the emitter (rgb: 0.5 exactly).  Glass at normal incidence
/// reflects Fresnel's ((n − 1)/(n + 1))² (0.04 for n = 1.5); in spectral
/// mode, BK7's n(λ) makes it Σ_λ R(λ) S(λ) w(λ), computed here from the
/// Sellmeier formula directly (1e-6 relative).  max_depth 0 turns optics
/// off.
#[test]
fn mirrors_and_glass_match_closed_forms() {
    use prism::render::colour::SpectralContext;
    use prism::render::dielectric::Ior;
    use prism::render::scene::Upsampling;
    let black = json!({"ambient": [0, 0, 0], "diffuse": [0, 0, 0], "specular": [0, 0, 0]});
    let with = |k: &str, v: Value| {
        let mut m = black.clone();
        m[k] = v;
        m
    };
    let centre = |v: Value| pixel(&render(&scene(v), &|_| {}).unwrap().frame, 4, 4);
    let mirror = centre(optics_scene(
        with("mirror", json!([0.5, 0.5, 0.5])),
        json!({}),
    ));
    for c in mirror {
        assert!((c - 0.5).abs() < 1e-6, "{mirror:?}"); // f32 pixels
    }
    let glass = centre(optics_scene(with("ior", json!(1.5)), json!({})));
    for c in glass {
        assert!((c - 0.04).abs() < 1e-6, "{glass:?}");
    }
    let off = centre(optics_scene(
        with("ior", json!(1.5)),
        json!({"max_depth": 0}),
    ));
    assert_eq!(off, [0.0; 3]);
    // Energy: diffuse 0.5 + mirror 0.8 reflects more than it receives.
    let mut m = with("mirror", json!([0.8, 0.8, 0.8]));
    m["diffuse"] = json!([0.5, 0.5, 0.5]);
    let r = render(&scene(optics_scene(m, json!({}))), &|_| {}).unwrap();
    assert!(
        r.energy.len() == 1 && r.energy[0].contains("diffuse + specular + mirror = 1.3"),
        "{:?}",
        r.energy
    );
    // The spectral image of the same glass holds R(λ) S(λ) per bin (81
    // bins; 1e-6 relative, the image's f32).
    let v = optics_scene(
        with("ior", json!("BK7")),
        json!({"mode": "spectral", "wavelengths": 81}),
    );
    let image = prism::render::pipeline::render_spectra(&scene(v), &|_| {}).unwrap();
    let ctx81 = SpectralContext::new(81, Upsampling::Jakob2019).unwrap();
    let mid = &image.values[(4 * 9 + 4) * 81..][..81];
    for (k, v) in mid.iter().enumerate() {
        let n = Ior::bk7().at(ctx81.shape.wavelength(k));
        let expected = ((n - 1.0) / (n + 1.0)).powi(2) * ctx81.d65[k];
        assert!(
            (f64::from(*v) - expected).abs() <= 1e-6 * expected,
            "bin {k}: {v} vs {expected}"
        );
    }
    // Optics need ray tracing; a bad glass names its path.
    let mut v = optics_scene(with("ior", json!(1.5)), json!({"shading": "gouraud"}));
    assert!(scene_err(v.clone()).starts_with("render.shading: mirrors and glass"));
    v["render"] = json!({});
    v["materials"]["m"]["ior"] = json!("crown");
    assert!(
        scene_err(v.clone()).contains("unknown glass \"crown\""),
        "{}",
        scene_err(v.clone())
    );
    v["materials"]["m"]["ior"] = json!({"sellmeier": {"b": [1, 0, 0], "c": [0.2, 0, 0]}});
    let e = scene_err(v);
    assert!(e.starts_with("materials.m.ior: index of refraction"), "{e}");
    // Spectral, dispersive: every bin followed (samples 100 = 400 / 4).
    let bk7 = centre(optics_scene(
        with("ior", json!("BK7")),
        json!({"mode": "spectral", "samples": 100}),
    ));
    let ctx = SpectralContext::new(400, Upsampling::Jakob2019).unwrap();
    let ior = Ior::bk7();
    let mut xyz = [0.0; 3];
    for k in 0..400 {
        let n = ior.at(ctx.shape.wavelength(k));
        let r = ((n - 1.0) / (n + 1.0)).powi(2);
        for (x, w) in xyz.iter_mut().zip(ctx.weights[k]) {
            *x += r * ctx.d65[k] * w;
        }
    }
    let expected = prism::render::colour::srgb().xyz_to_rgb(xyz);
    for c in 0..3 {
        assert!(
            (bk7[c] - expected[c]).abs() <= 1e-6 * expected[c].abs().max(1e-3),
            "{bk7:?} vs {expected:?}"
        );
    }
}

/// White furnace: a lossless glass sphere (BK7, dispersive) in a uniform
/// D65 surround, nothing lit: every path ends in the surround, Fresnel
/// splits conserve energy, so every pixel is the surround — up to the
/// throughput cutoff and depth limit (measured 1.0e-4 relative in Y, bound
/// 2e-3) when every bin is followed (samples 100, and "auto"); 16
/// hero-wavelength samples stay within ΔE2000 0.5 of it (measured 0.18;
/// the D65 surround is smooth between its 5 nm knots).
#[test]
fn glass_in_a_furnace_is_invisible() {
    use prism::difference::{ParametricFactors, delta_e_cie2000};
    use prism::models::cie_lab::xyz_to_lab;
    let srgb = prism::render::colour::srgb();
    let v = |samples: Value| {
        json!({
            "image": {"width": 24, "height": 24},
            "camera": {"eye": [0, 0, 5], "center": [0, 0, 0], "up": [0, 1, 0],
                       "perspective": {"fovy": 30, "near": 0.1, "far": 100}},
            "background": {"illuminant": "D65"},
            "light_model": {"ambient": [0, 0, 0]},
            "lights": [{"diffuse": [0, 0, 0], "specular": [0, 0, 0]}],
            "materials": {"glass": {"ior": "BK7", "ambient": [0, 0, 0],
                                    "diffuse": [0, 0, 0], "specular": [0, 0, 0]}},
            "objects": [{"shape": "sphere", "radius": 1, "material": "glass"}],
            "render": {"mode": "spectral", "samples": samples, "max_depth": 16}
        })
    };
    let white = [0.95047, 1.0, 1.08883];
    for (samples, tol) in [(json!(100), 2e-3), (json!("auto"), 2e-3), (json!(16), 0.0)] {
        let f = render(&scene(v(samples.clone())), &|_| {}).unwrap().frame;
        let bg = pixel(&f, 0, 0);
        let mut worst_y: f64 = 0.0;
        let mut worst_de: f64 = 0.0;
        for j in 0..24 {
            for i in 0..24 {
                let p = pixel(&f, i, j);
                let (a, b) = (srgb.rgb_to_xyz(p), srgb.rgb_to_xyz(bg));
                worst_y = worst_y.max((a[1] / b[1] - 1.0).abs());
                worst_de = worst_de.max(delta_e_cie2000(
                    xyz_to_lab(a, white),
                    xyz_to_lab(b, white),
                    ParametricFactors::REFERENCE,
                ));
            }
        }
        eprintln!("furnace, samples {samples}: worst Y {worst_y:.2e}, worst ΔE2000 {worst_de:.3}");
        if tol > 0.0 {
            assert!(worst_y <= tol, "{worst_y}");
        } else {
            assert!(worst_de <= 0.5, "{worst_de}");
        }
    }
}

/// A key given twice is refused with its path and line (serde_json alone
/// keeps the last one silently).
#[test]
fn duplicate_scene_keys_are_refused() {
    let text = r#"{"image": {"width": 4, "height": 4},
        "camera": {"eye": [0, 0, 5], "center": [0, 0, 0],
                   "perspective": {"fovy": 30, "near": 0.1, "far": 10}},
        "lights": [{"diffuse": [1, 0, 0], "diffuse": [0, 1, 0]}]}"#;
    let e = Scene::from_json(text, Path::new(".")).unwrap_err();
    assert_eq!(e.path, "lights[0].diffuse");
    assert!(
        e.message.starts_with("the key is given twice (line 4"),
        "{e}"
    );
}

//! Properties of the scene reader and the renderer: no panic on any input,
//! finite pixels for any valid scene, rejections that name a path.

use std::path::Path;

use prism::render::pipeline::render;
use prism::render::scene::Scene;
use proptest::prelude::*;
use serde_json::json;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Any text: an error with a path and a message, or a scene; no panic.
    #[test]
    fn any_text_is_a_scene_or_an_error(text in "\\PC{0,200}") {
        if let Err(e) = Scene::from_json(&text, Path::new(".")) {
            prop_assert!(!e.path.is_empty() && !e.message.is_empty());
        }
    }

    /// Any number in any numeric slot of a valid scene: accepted and
    /// rendered to finite pixels, or rejected with the slot's path.
    #[test]
    fn any_numbers_render_finite_or_are_rejected(
        pos in prop::array::uniform4(-1e3f64..1e3),
        w in prop::sample::select(vec![0.0, 1.0]),
        atten in prop::array::uniform3(prop_oneof![Just(0.0), -1.0f64..3.0]),
        cutoff in prop_oneof![Just(180.0), -10.0f64..100.0],
        exponent in -5.0f64..140.0,
        shininess in -5.0f64..140.0,
        colour in prop::array::uniform3(prop_oneof![-2.0f64..1e4, -1e300f64..1e300]),
        mode in prop::sample::select(vec!["rgb", "spectral"]),
        shading in prop::sample::select(vec!["phong", "gouraud", "flat", "wireframe"]),
        two_sided: bool,
        local_viewer: bool,
    ) {
        let v = json!({
            "image": {"width": 8, "height": 6},
            "camera": {"eye": [0, 0, 5], "center": [0, 0, 0], "perspective": {"fovy": 50, "near": 0.1, "far": 50}},
            "light_model": {"two_sided": two_sided, "local_viewer": local_viewer},
            "lights": [{"position": [pos[0], pos[1], pos[2], w], "diffuse": colour, "specular": [1, 1, 1],
                        "constant_attenuation": atten[0], "linear_attenuation": atten[1],
                        "quadratic_attenuation": atten[2], "spot_cutoff": cutoff, "spot_exponent": exponent,
                        "spot_direction": [0, 0, -1]}],
            "materials": {"m": {"diffuse": [0.5, 0.4, 0.3], "specular": [0.5, 0.5, 0.5], "shininess": shininess}},
            "objects": [{"shape": "sphere", "material": "m", "slices": 8, "stacks": 4},
                        {"shape": "box", "material": "m", "transform": {"translate": [0, -2, 0]}}],
            "render": {"mode": mode, "shading": shading, "wavelengths": 8, "shadows": true}
        });
        match Scene::from_json(&v.to_string(), Path::new(".")) {
            Ok(scene) => match render(&scene, &|_| {}) {
                Ok(r) => {
                    for p in r.frame.pixels {
                        prop_assert!(p.iter().all(|c| c.is_finite()), "{p:?}");
                    }
                }
                // Values too large to light with (colours beyond ±1e9).
                Err(e) => prop_assert!(e.starts_with("lights[0].diffuse: a value is"), "{e}"),
            },
            Err(e) => {
                prop_assert!(e.path.starts_with("lights[0].") || e.path.starts_with("materials.m."), "{e}");
            }
        }
    }
}

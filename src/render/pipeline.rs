//! The renderer's driver: a scene [assembled](super::assemble) on its
//! channels, [planned](super::plan) if spectral, then primary visibility by
//! ray casting in eye space ([`super::camera`], [`super::geometry`]),
//! lighting by [`super::lighting`] per pixel (phong) or per vertex
//! (gouraud, flat, wireframe), on three channels (`rgb`) or per wavelength
//! (`spectral`), into the [`super::film`]; rayon over rows.
//!
//! What the shading modes mean is OpenGL's: `gouraud` lights the vertices
//! and interpolates the clamped colours, `flat` takes the provoking (last)
//! vertex's colour for the whole triangle, `wireframe` draws the edges
//! (all of them: no hidden-line removal, as glPolygonMode(GL_LINE)) with
//! their lit vertex colours, `phong` lights every pixel with the
//! interpolated normal, and exact spheres, quads and boxes.  `shadows` casts a ray to each
//! light; a shadowed light keeps its ambient term.

use glam::DVec3;
use rayon::prelude::*;

use super::assemble::{check_magnitude, geometry, lightings, lightings_on_bins};
use super::camera::Camera;
use super::colour::{RgbContext, Role, SpectralContext, srgb};
use super::dielectric::LINE_D;
use super::film::{Frame, Rendered, RgbOut, SpectralOut, SpectrumOut};
use super::geometry::{Hit, Mesh};
use super::lighting::{Channels, Face, Lighting};
use super::plan::spectral_plan;
use super::scene::{ColourSpec, Mode, Scene, Shading, Wavelengths};
use super::whitted::Tracer;
use super::wireframe::draw_wireframe;
use super::world::{ALL_OCCLUDERS, Optics, Output, World};
use crate::io::fichet2021::SpectralImage;

/// Per-vertex colours of a mesh (front and back), for gouraud, flat and
/// wireframe.
fn vertex_colours<C: Channels, O: Output<C = C>>(
    world: &World<C>,
    out: &O,
    mesh: &Mesh,
) -> [Vec<[f64; 3]>; 2] {
    [Face::Front, Face::Back].map(|face| {
        mesh.positions
            .iter()
            .zip(&mesh.normals)
            .map(|(p, n)| world.lit(out, mesh.material, (*p, *n, face), &ALL_OCCLUDERS))
            .collect()
    })
}

/// Render `scene`; `progress(rows_done)` is called as rows finish.  The
/// scene is [validated](Scene::validate) first: a scene changed after
/// parsing is checked again, and a bad one is an error.
pub fn render(scene: &Scene, progress: &(dyn Fn(u64) + Sync)) -> Result<Rendered, String> {
    scene.validate().map_err(|e| e.to_string())?;
    let camera = Camera::new(scene)?;
    let mut warnings = Vec::new();
    let base = scene.base_dir.clone();
    match scene.render.mode {
        Mode::Rgb => {
            let ctx = RgbContext::new()?;
            let mut resolve = |c: &ColourSpec, role: Role, path: &str| {
                let v = ctx
                    .rgb(c, role, &base)
                    .map_err(|e| format!("{path}: {e}"))?;
                check_magnitude(&v, path)?;
                Ok(v)
            };
            let names = ["R", "G", "B"];
            // RGB has no wavelengths: glass refracts all three channels at
            // n_d (587.56 nm), so it can't disperse.
            let (lightings, optics, energy) = lightings(
                scene,
                &camera.view,
                &mut resolve,
                &|k| names[k].to_string(),
                &|_| LINE_D,
            )?;
            warnings.extend(energy.iter().cloned());
            let background = match &scene.background {
                Some(b) => ctx
                    .rgb(b, Role::Emission, &base)
                    .map_err(|e| format!("background: {e}"))?,
                None => [0.0; 3],
            };
            check_magnitude(&background, "background")?;
            let frame = render_with(
                scene,
                &camera,
                (lightings, optics, background),
                &RgbOut,
                background.map(|v| v.clamp(0.0, 1.0)),
                progress,
            )?;
            Ok(Rendered {
                frame,
                warnings,
                energy,
            })
        }
        Mode::Spectral => {
            let plan = spectral_plan(scene);
            let ctx = SpectralContext::new(plan.bins, scene.render.upsampling)?;
            let mut resolve = |c: &ColourSpec, role: Role, path: &str| {
                let (s, de) = ctx
                    .samples(c, role, &base)
                    .map_err(|e| format!("{path}: {e}"))?;
                check_magnitude(&s, path)?;
                if de > 0.01 {
                    warnings.push(format!(
                        "{path}: the RGB upsampling misses by ΔE2000 {de:.3}"
                    ));
                }
                Ok(s)
            };
            let (lightings, optics, energy) =
                lightings_on_bins(scene, &camera.view, &ctx, &mut resolve)?;
            let shape = ctx.shape;
            let background = match &scene.background {
                Some(b) => {
                    ctx.samples(b, Role::Emission, &base)
                        .map_err(|e| format!("background: {e}"))?
                        .0
                }
                None => vec![0.0; shape.len()],
            };
            let background_xyz = ctx.xyz(&background);
            check_magnitude(&background_xyz, "background")?;
            warnings.extend(energy.iter().cloned());
            let out = SpectralOut::new(&ctx, &lightings, plan.hoisted);
            let mut frame = render_with(
                scene,
                &camera,
                (lightings, optics, background),
                &out,
                background_xyz,
                progress,
            )?;
            // XYZ (Y = 1 for white) → linear sRGB.
            let m = srgb().matrix_xyz_to_rgb();
            for p in frame.pixels.iter_mut() {
                let rgb = m * DVec3::new(p[0] as f64, p[1] as f64, p[2] as f64);
                *p = [rgb.x as f32, rgb.y as f32, rgb.z as f32];
            }
            Ok(Rendered {
                frame,
                warnings,
                energy,
            })
        }
    }
}

/// Pixels of a row that share one list of the exact shapes they may hit
/// ([`Fan`](super::geometry::Fan)): short enough that a small shape is tested only near where
/// it is seen, long enough that the list costs little per pixel.
const SPAN: usize = 16;

fn render_with<C: Channels + Send + Sync, O: Output<C = C>>(
    scene: &Scene,
    camera: &Camera,
    (lightings, optics, background_channels): (Vec<Lighting<C>>, Vec<Optics<C>>, C),
    out: &O,
    background: [f64; 3],
    progress: &(dyn Fn(u64) + Sync),
) -> Result<Frame, String> {
    let shading = scene.render.shading;
    let (meshes, shapes) = geometry(scene, &camera.view, shading == Shading::Phong)?;
    let world = World {
        meshes,
        shapes,
        lightings,
        optics,
        background: background_channels,
        shadows: scene.render.shadows,
    };
    let tracer = (scene.has_optics() && scene.render.max_depth > 0).then(|| Tracer {
        world: &world,
        out,
        channels: world.background.channels(),
        max_depth: scene.render.max_depth,
    });
    let (w, h) = (camera.width, camera.height);
    let bg = background.map(|v| v as f32);
    let mut pixels = vec![bg; w as usize * h as usize];
    let per_vertex: Vec<[Vec<[f64; 3]>; 2]> = if shading == Shading::Phong {
        Vec::new()
    } else {
        world
            .meshes
            .par_iter()
            .map(|m| vertex_colours(&world, out, m))
            .collect()
    };
    if shading == Shading::Wireframe {
        draw_wireframe(camera, &world.meshes, &per_vertex, &mut pixels);
        progress(h as u64);
    } else {
        pixels
            .par_chunks_mut(w as usize)
            .enumerate()
            .for_each(|(j, row)| {
                let j = j as u32;
                // The shapes the row's fan may meet, then each span's among them.
                let row_fan = camera.fan(0, w - 1, j);
                let row_near: Vec<usize> = (0..world.shapes.len())
                    .filter(|&k| world.shapes[k].may_meet(&row_fan))
                    .collect();
                let mut near: Vec<usize> = Vec::with_capacity(row_near.len());
                let mut hits: [Option<Hit>; SPAN] = [None; SPAN];
                for (s, span) in row.chunks_mut(SPAN).enumerate() {
                    let i0 = (s * SPAN) as u32;
                    if let Some(tracer) = &tracer {
                        for (i, px) in (i0..).zip(span.iter_mut()) {
                            let (o, d, t0, t1) = camera.ray(i, j);
                            let pixel = u64::from(j) * u64::from(w) + u64::from(i);
                            let c = tracer.pixel(o, d, (t0, t1), pixel, scene.render.samples);
                            *px = c.map(|v| v as f32);
                        }
                        continue;
                    }
                    // Visibility for the whole span, then its shading: two
                    // short loops of independent pixels overlap in the CPU
                    // where one long chain per pixel would wait on itself.
                    near.clear();
                    let fan = camera.fan(i0, i0 + span.len() as u32 - 1, j);
                    near.extend(
                        row_near
                            .iter()
                            .copied()
                            .filter(|&k| world.shapes[k].may_meet(&fan)),
                    );
                    for (i, hit) in (i0..).zip(hits.iter_mut().take(span.len())) {
                        let (o, d, t0, t1) = camera.ray(i, j);
                        *hit = world.hit_among(o, d, (t0, t1), near.iter().copied());
                    }
                    let occluders = if world.shadows {
                        let points = || hits[..span.len()].iter().flatten().map(|h| h.point);
                        let n = points().count().max(1) as f64;
                        let centre = points().fold(DVec3::ZERO, |a, p| a + p) / n;
                        // The shadow rays start a hair off the surface.
                        let radius = points()
                            .map(|p| (p - centre).length() + 1e-7 * (1.0 + p.length()))
                            .fold(0.0, f64::max);
                        world.occluders(centre, radius)
                    } else {
                        ALL_OCCLUDERS
                    };
                    for (px, hit) in span.iter_mut().zip(&hits) {
                        let Some(hit) = hit else {
                            continue;
                        };
                        let face = if hit.front { Face::Front } else { Face::Back };
                        let c = match (shading, hit.triangle) {
                            (Shading::Phong, _) | (_, None) => world.lit(
                                out,
                                hit.material,
                                (hit.point, hit.normal, face),
                                &occluders,
                            ),
                            (_, Some((mi, ti, u, v))) => {
                                let side = &per_vertex[mi][(face == Face::Back) as usize];
                                let [a, b, c] =
                                    world.meshes[mi].triangles[ti].map(|x| side[x as usize]);
                                if shading == Shading::Flat {
                                    c // the provoking vertex: the triangle's last
                                } else {
                                    [0, 1, 2].map(|k| a[k] * (1.0 - u - v) + b[k] * u + c[k] * v)
                                }
                            }
                        };
                        *px = c.map(|v| v as f32);
                    }
                }
                progress(1);
            });
    }
    Ok(Frame {
        width: w,
        height: h,
        mode: scene.render.mode,
        pixels,
    })
}

/// A spectral render kept per wavelength: each pixel's emitted spectrum
/// (the lighting equation at each of the render's wavelengths, unclamped,
/// in the emission units of [`super::colour`]), for a spectral OpenEXR
/// ([`crate::io::fichet2021`]).  Phong shading only: the other modes
/// interpolate colours, not spectra.  The scene is validated first, as by
/// [`render`].
pub fn render_spectra(
    scene: &Scene,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<SpectralImage, String> {
    if scene.render.mode != Mode::Spectral || scene.render.shading != Shading::Phong {
        return Err("a spectral image needs render.mode \"spectral\" and shading \"phong\"".into());
    }
    scene.validate().map_err(|e| e.to_string())?;
    let camera = Camera::new(scene)?;
    let base = scene.base_dir.clone();
    // A spectral image stores every bin: "auto" means 5 nm here (81
    // channels), not the 1 nm a hoisted render folds away.
    let bins = match scene.render.wavelengths {
        Wavelengths::Auto => 81,
        Wavelengths::Count(n) => n,
    };
    let ctx = SpectralContext::new(bins, scene.render.upsampling)?;
    let mut resolve = |c: &ColourSpec, role: Role, path: &str| {
        let s = ctx
            .samples(c, role, &base)
            .map(|s| s.0)
            .map_err(|e| format!("{path}: {e}"))?;
        check_magnitude(&s, path)?;
        Ok(s)
    };
    let (lightings, optics, _) = lightings_on_bins(scene, &camera.view, &ctx, &mut resolve)?;
    let shape = ctx.shape;
    let n = shape.len();
    let background = match &scene.background {
        Some(b) => {
            ctx.samples(b, Role::Emission, &base)
                .map_err(|e| format!("background: {e}"))?
                .0
        }
        None => vec![0.0; n],
    };
    let (meshes, shapes) = geometry(scene, &camera.view, true)?;
    let world = World {
        meshes,
        shapes,
        lightings,
        optics,
        background: background.clone(),
        shadows: scene.render.shadows,
    };
    let tracer = (scene.has_optics() && scene.render.max_depth > 0).then_some(Tracer {
        world: &world,
        out: &SpectrumOut,
        channels: n,
        max_depth: scene.render.max_depth,
    });
    let (w, h) = (camera.width as usize, camera.height as usize);
    let mut values = vec![0.0f32; w * h * n];
    values
        .par_chunks_mut(w * n)
        .enumerate()
        .for_each(|(j, row)| {
            let mut acc = vec![0.0; n];
            for (i, px) in row.chunks_exact_mut(n).enumerate() {
                let (o, d, t0, t1) = camera.ray(i as u32, j as u32);
                if let Some(tracer) = &tracer {
                    acc.fill(0.0);
                    let pixel = (j * w + i) as u64;
                    tracer.pixel_into(o, d, (t0, t1), pixel, scene.render.samples, &mut acc);
                    for (p, v) in px.iter_mut().zip(&acc) {
                        *p = *v as f32;
                    }
                    continue;
                }
                let Some(hit) = world.hit(o, d, t0, t1) else {
                    for (p, b) in px.iter_mut().zip(&background) {
                        *p = *b as f32;
                    }
                    continue;
                };
                let face = if hit.front { Face::Front } else { Face::Back };
                let s = world.shading(hit.material, (hit.point, hit.normal, face), &ALL_OCCLUDERS);
                s.lighting
                    .shade_into(s.material, s.factors(), |k, v| px[k] = v as f32);
            }
            progress(1);
        });
    Ok(SpectralImage {
        width: w,
        height: h,
        wavelengths: (0..n).map(|k| shape.wavelength(k)).collect(),
        values,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::scene::{MaterialSpec, Shape};

    fn scene(mode: &str) -> Scene {
        let json = format!(
            r#"{{
  "image": {{"width": 8, "height": 6}},
  "camera": {{"eye": [0, 0, 5], "center": [0, 0, 0],
             "perspective": {{"fovy": 40, "near": 0.1, "far": 100}}}},
  "lights": [{{"position": [3, 4, 5, 1]}}],
  "materials": {{"m": {{"diffuse": [0.8, 0.2, 0.1]}}}},
  "objects": [{{"shape": "sphere", "material": "m"}}, {{"shape": "box", "material": "m"}}],
  "render": {{"mode": "{mode}", "shading": "phong"}}
}}"#
        );
        Scene::from_json(&json, std::path::Path::new(".")).expect("a valid scene")
    }

    /// A scene changed after parsing into one that does not validate is an
    /// error from `render` and `render_spectra` (with the scene's path of
    /// what is wrong), not a panic.
    #[test]
    fn unvalidated_scenes_are_errors() {
        type Break = (&'static str, fn(&mut Scene));
        let breaks: [Break; 5] = [
            ("camera", |s| s.camera.perspective = None),
            ("objects[1].material", |s| {
                s.objects[1].material = "none".into()
            }),
            ("objects[0].file", |s| s.objects[0].shape = Shape::Mesh),
            ("image.width", |s| s.image.width = 0),
            ("lights", |s| s.lights = vec![Default::default(); 9]),
        ];
        for (mode, spectra) in [("rgb", false), ("spectral", false), ("spectral", true)] {
            assert!(render(&scene(mode), &|_| {}).is_ok());
            for (path, bad) in &breaks {
                let mut s = scene(mode);
                bad(&mut s);
                let e = if spectra {
                    render_spectra(&s, &|_| {}).map(|_| ()).unwrap_err()
                } else {
                    render(&s, &|_| {}).map(|_| ()).unwrap_err()
                };
                assert!(e.starts_with(path), "{mode}: {e}");
            }
        }
        let mut s = scene("spectral");
        s.materials.insert(
            "m".into(),
            MaterialSpec {
                shininess: Some(f64::NAN),
                ..Default::default()
            },
        );
        assert!(render_spectra(&s, &|_| {}).is_err());
    }
}

//! Scene → runtime: every scene colour resolved on the render's channels,
//! lights and materials lit in eye space ([`Lighting`], with the optics of
//! [`super::whitted`] and the energy notes), and the objects placed as
//! meshes (OBJ files read) or analytic shapes.

use std::path::Path;

use glam::{DMat4, DVec3, DVec4};

use super::colour::{Role, SpectralContext};
use super::geometry::{AnalyticShape, Mesh, UnitShape};
use super::lighting::{Channels, Light, LightModel, LightSpace, Lighting, Material};
use super::scene::{
    ColourSpec, MAX_TRIANGLES, MaterialSpec, ObjectSpec, Scene, Shape, Space,
    default_material_colour,
};
use super::world::{Dielectric, Optics, Spectrum};

/// An object's unit shape → scene transform: its `transform`, with a
/// sphere's centre and radius folded in.
fn object_matrix(o: &ObjectSpec) -> DMat4 {
    let mut m = o.transform.matrix();
    if o.shape == Shape::Sphere {
        let c = DVec3::from_array(o.center.unwrap_or([0.0; 3]));
        m = m
            * DMat4::from_translation(c)
            * DMat4::from_scale(DVec3::splat(o.radius.unwrap_or(1.0)));
    }
    m
}

/// An OBJ file's faces (triangulated, all its models in one) as a mesh
/// under `to_eye`, with smooth normals where the file gives none.
fn load_obj(path: &Path, material: usize, to_eye: &DMat4) -> Result<Mesh, String> {
    let (models, _) = tobj::load_obj(
        path,
        &tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ..Default::default()
        },
    )
    .map_err(|e| format!("{}: {e}", path.display()))?;
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut triangles = Vec::new();
    for m in models {
        let mesh = m.mesh;
        let base = positions.len() as u32;
        let p: Vec<DVec3> = mesh
            .positions
            .chunks_exact(3)
            .map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64))
            .collect();
        let tris: Vec<[u32; 3]> = mesh
            .indices
            .chunks_exact(3)
            .map(|c| [c[0], c[1], c[2]])
            .collect();
        let mut n: Vec<DVec3> = if mesh.normals.len() == mesh.positions.len() {
            mesh.normals
                .chunks_exact(3)
                .map(|c| DVec3::new(c[0] as f64, c[1] as f64, c[2] as f64))
                .collect()
        } else {
            // Smooth normals: area-weighted face normals at each vertex.
            let mut n = vec![DVec3::ZERO; p.len()];
            for t in &tris {
                let [a, b, c] = t.map(|v| p[v as usize]);
                let f = (b - a).cross(c - a);
                for v in t {
                    n[*v as usize] += f;
                }
            }
            n
        };
        for v in n.iter_mut() {
            *v = v.normalize_or_zero();
        }
        if tris.iter().flatten().any(|&v| v as usize >= p.len()) {
            return Err(format!(
                "{}: a face indexes a missing vertex",
                path.display()
            ));
        }
        positions.extend(p);
        normals.append(&mut n);
        triangles.extend(tris.iter().map(|t| t.map(|v| v + base)));
    }
    if triangles.is_empty() {
        return Err(format!("{}: no faces", path.display()));
    }
    Ok(Mesh::new(&positions, &normals, triangles, material, to_eye))
}

/// Largest |value| of a resolved colour or spectrum: keeps every product
/// of the lighting equation (≤ 8 lights, attenuation ≤ 1e12) far from f64
/// overflow, so no finite scene renders NaN or ∞.
pub const MAX_COLOUR: f64 = 1e9;

pub(super) fn check_magnitude(values: &[f64], path: &str) -> Result<(), String> {
    match values
        .iter()
        .find(|v| !v.is_finite() || v.abs() > MAX_COLOUR)
    {
        Some(v) => Err(format!(
            "{path}: a value is {v:e}; colours and spectra (times their scale) must be finite and within ±{MAX_COLOUR:e}"
        )),
        None => Ok(()),
    }
}

/// Resolves a scene colour (in a role, at a JSON path) to channels `C`.
pub(super) type Resolver<'a, C> = dyn FnMut(&ColourSpec, Role, &str) -> Result<C, String> + 'a;

/// Per material its lighting and optics, and the energy notes.
pub(super) type Resolved<C> = (Vec<Lighting<C>>, Vec<Optics<C>>, Vec<String>);

/// Resolve every scene colour on channels `C` with `resolve`; also the
/// energy-conservation notes (see [`super::film::Rendered::energy`]), channel k named by
/// `channel(k)`.
pub(super) fn lightings<C: Channels>(
    scene: &Scene,
    view: &DMat4,
    resolve: &mut dyn FnMut(&ColourSpec, Role, &str) -> Result<C, String>,
    channel: &dyn Fn(usize) -> String,
    wavelength: &dyn Fn(usize) -> f64,
) -> Result<Resolved<C>, String> {
    let lights = scene
        .lights
        .iter()
        .enumerate()
        .map(|(i, l)| {
            let p = |k: &str| format!("lights[{i}].{k}");
            let on = if i == 0 { 1.0 } else { 0.0 };
            let colour = |c: &Option<ColourSpec>,
                              default: f64,
                              k: &str,
                              resolve: &mut dyn FnMut(
                    &ColourSpec,
                    Role,
                    &str,
                ) -> Result<C, String>| {
                    resolve(
                        c.as_ref().unwrap_or(&ColourSpec::Rgb([default; 3])),
                        Role::Emission,
                        &p(k),
                    )
                };
            let gl = Light::<[f64; 3]>::gl_default(i);
            Ok(Light {
                ambient: colour(&l.ambient, 0.0, "ambient", resolve)?,
                diffuse: colour(&l.diffuse, on, "diffuse", resolve)?,
                specular: colour(&l.specular, on, "specular", resolve)?,
                position: l.position.map_or(gl.position, DVec4::from_array),
                spot_direction: l
                    .spot_direction
                    .map_or(gl.spot_direction, DVec3::from_array),
                spot_exponent: l.spot_exponent.unwrap_or(gl.spot_exponent),
                spot_cutoff: l.spot_cutoff.unwrap_or(gl.spot_cutoff),
                attenuation: [
                    l.constant_attenuation.unwrap_or(1.0),
                    l.linear_attenuation.unwrap_or(0.0),
                    l.quadratic_attenuation.unwrap_or(0.0),
                ],
                space: match l.space {
                    Space::Eye => LightSpace::Eye,
                    Space::World => LightSpace::World,
                },
            })
        })
        .collect::<Result<Vec<_>, String>>()?;
    let model = LightModel {
        ambient: resolve(
            &scene.light_model.ambient,
            Role::Emission,
            "light_model.ambient",
        )?,
        local_viewer: scene.light_model.local_viewer,
        two_sided: scene.light_model.two_sided,
    };
    let material = |m: &MaterialSpec,
                    path: &str,
                    resolve: &mut dyn FnMut(&ColourSpec, Role, &str) -> Result<C, String>|
     -> Result<Material<C>, String> {
        let mut field = |c: &Option<ColourSpec>, k: &str, role: Role| {
            resolve(
                c.as_ref().unwrap_or(&default_material_colour(k)),
                role,
                &format!("{path}.{k}"),
            )
        };
        Ok(Material {
            ambient: field(&m.ambient, "ambient", Role::Reflectance)?,
            diffuse: field(&m.diffuse, "diffuse", Role::Reflectance)?,
            specular: field(&m.specular, "specular", Role::Reflectance)?,
            emission: field(&m.emission, "emission", Role::Emission)?,
            shininess: m.shininess.unwrap_or(0.0),
        })
    };
    let mut out = Vec::new();
    let mut all_optics = Vec::new();
    let mut energy = Vec::new();
    let mut check = |m: &Material<C>, optics: &Optics<C>, path: &str| {
        let n = m.diffuse.channels();
        let mirror = |k| optics.mirror.as_ref().map_or(0.0, |s| s.values.get(k));
        let glass = |k| {
            optics
                .dielectric
                .as_ref()
                .map_or(0.0, |g| g.transmission.values.get(k))
        };
        let over = (0..n)
            .map(|k| {
                (
                    k,
                    m.diffuse.get(k) + m.specular.get(k) + mirror(k) + glass(k),
                )
            })
            .filter(|(_, v)| *v > 1.0 + 1e-9)
            .max_by(|a, b| a.1.total_cmp(&b.1));
        if let Some((k, v)) = over {
            let terms = format!(
                "diffuse + specular{}{}",
                if optics.mirror.is_some() {
                    " + mirror"
                } else {
                    ""
                },
                if optics.dielectric.is_some() {
                    " + transmission"
                } else {
                    ""
                }
            );
            energy.push(format!(
                "{path}: {terms} = {v:.4} > 1 at {} — it reflects more light than it receives",
                channel(k)
            ));
        }
    };
    for (name, m) in &scene.materials {
        let path = format!("materials.{name}");
        let front = material(m, &path, resolve)?;
        let mut field = |c: &ColourSpec, k: &str| -> Result<Spectrum<C>, String> {
            Ok(Spectrum::new(resolve(
                c,
                Role::Reflectance,
                &format!("{path}.{k}"),
            )?))
        };
        let optics = Optics {
            mirror: m.mirror.as_ref().map(|c| field(c, "mirror")).transpose()?,
            dielectric: match &m.ior {
                Some(ior) => Some(Dielectric {
                    ior: (0..front.diffuse.channels())
                        .map(|k| ior.0.at(wavelength(k)))
                        .collect(),
                    disperses: ior.0.disperses(),
                    // Clear glass is exactly 1, not an upsampled white.
                    transmission: match &m.transmission {
                        Some(c) => field(c, "transmission")?,
                        None => Spectrum::new(front.diffuse.splat_like(1.0)),
                    },
                }),
                None => None,
            },
        };
        check(&front, &optics, &path);
        all_optics.push(optics);
        let back = match &m.back {
            Some(b) => {
                let back = material(b, &format!("{path}.back"), resolve)?;
                // Optics are the front material's (render::whitted).
                let none = Optics {
                    mirror: None,
                    dielectric: None,
                };
                check(&back, &none, &format!("{path}.back"));
                back
            }
            None => front.clone(),
        };
        out.push(
            Lighting::new(&lights, model.clone(), front, back, view)
                .map_err(|e| format!("{path}: {e}"))?,
        );
    }
    Ok((out, all_optics, energy))
}

/// [`lightings`] on a spectral context's bins (channel k is its k-th
/// wavelength).
pub(super) fn lightings_on_bins(
    scene: &Scene,
    view: &DMat4,
    ctx: &SpectralContext,
    resolve: &mut Resolver<'_, Vec<f64>>,
) -> Result<Resolved<Vec<f64>>, String> {
    let shape = ctx.shape;
    lightings(
        scene,
        view,
        resolve,
        &|k| format!("{} nm", shape.wavelength(k)),
        &|k| shape.wavelength(k),
    )
}

pub(super) fn geometry(
    scene: &Scene,
    view: &DMat4,
    exact_shapes: bool,
) -> Result<(Vec<Mesh>, Vec<AnalyticShape>), String> {
    let names: Vec<&String> = scene.materials.keys().collect();
    let mut meshes = Vec::new();
    let mut exact = Vec::new();
    for (i, o) in scene.objects.iter().enumerate() {
        let material = names
            .iter()
            .position(|n| **n == o.material)
            .ok_or_else(|| {
                format!(
                    "objects[{i}].material: '{}' is not in materials",
                    o.material
                )
            })?;
        let to_eye = *view * object_matrix(o);
        // Phong shading intersects spheres, quads and boxes exactly: the
        // same surfaces as their meshes (tested), without a BVH walk.
        let kind = match o.shape {
            Shape::Sphere => Some(UnitShape::Sphere),
            Shape::Quad => Some(UnitShape::Quad),
            Shape::Box => Some(UnitShape::Cube),
            Shape::Mesh => None,
        };
        match (o.shape, kind) {
            (_, Some(kind)) if exact_shapes => {
                exact.push(AnalyticShape::new(kind, material, &to_eye))
            }
            (Shape::Sphere, _) => meshes.push(Mesh::sphere(
                o.slices.unwrap_or(32),
                o.stacks.unwrap_or(16),
                material,
                &to_eye,
            )),
            (Shape::Quad, _) => meshes.push(Mesh::quad(material, &to_eye)),
            (Shape::Box, _) => meshes.push(Mesh::cube(material, &to_eye)),
            (Shape::Mesh, _) => {
                let file = o
                    .file
                    .as_deref()
                    .ok_or_else(|| format!("objects[{i}].file: a mesh needs an OBJ `file`"))?;
                meshes.push(
                    load_obj(&scene.base_dir.join(file), material, &to_eye)
                        .map_err(|e| format!("objects[{i}].file: {e}"))?,
                );
            }
        }
        let total: u64 = meshes.iter().map(|m| m.triangles.len() as u64).sum();
        if total > MAX_TRIANGLES {
            return Err(format!(
                "objects[{i}]: the scene has more than {} triangles",
                MAX_TRIANGLES
            ));
        }
    }
    Ok((meshes, exact))
}

//! The renderer: primary visibility by ray casting in eye space, lighting by
//! [`super::lighting`] per pixel (phong) or per vertex (gouraud, flat,
//! wireframe), on three channels (`rgb`) or per wavelength (`spectral`);
//! rayon over rows; PNG and OpenEXR out.
//!
//! What the shading modes mean is OpenGL's: `gouraud` lights the vertices
//! and interpolates the clamped colours, `flat` takes the provoking (last)
//! vertex's colour for the whole triangle, `wireframe` draws the edges
//! (all of them: no hidden-line removal, as glPolygonMode(GL_LINE)) with
//! their lit vertex colours, `phong` lights every pixel with the
//! interpolated normal, and exact spheres, quads and boxes.  `shadows` casts a ray to each
//! light; a shadowed light keeps its ambient term.

use std::path::Path;

use glam::{DMat4, DVec3, DVec4};
use rayon::prelude::*;

use super::colour::{RgbContext, Role, SpectralContext, srgb};
use super::dielectric::LINE_D;
use super::geometry::{AnalyticShape, Fan, Hit, Mesh, UnitShape};
use super::lighting::{
    Channels, Face, Light, LightFactors, LightModel, LightSpace, Lighting, MAX_LIGHTS, Material,
};
use super::scene::{
    ColourSpec, MaterialSpec, Mode, Scene, Shading, Shape, Space, Wavelengths,
    default_material_colour,
};
use super::whitted::{Dielectric, Optics, Spectrum, Tracer};

/// A rendered image: per pixel, linear RGB (row-major, top row first):
/// `rgb` mode the clamped values a GL framebuffer holds; `spectral` mode
/// linear sRGB, unclamped.
#[derive(Debug, Clone)]
pub struct Frame {
    pub width: u32,
    pub height: u32,
    pub mode: Mode,
    pub pixels: Vec<[f32; 3]>,
}

/// A render with the notes it produced (e.g. RGB colours the upsampling
/// doesn't reproduce).
#[derive(Debug, Clone)]
pub struct Rendered {
    pub frame: Frame,
    pub warnings: Vec<String>,
    /// Materials whose diffuse + specular reflectance exceeds 1 on some
    /// channel or wavelength (each names the worst one): they reflect more
    /// than they receive.  Also among `warnings`; `prism render --strict`
    /// makes them errors.
    pub energy: Vec<String>,
}

/// How a pixel's colour is formed from lit channels.
pub(super) trait Output: Sync {
    type C: Channels + Send + Sync;
    /// The colour (clamped RGB, or XYZ) of material `id`'s front or back
    /// (`back`) under `factors`.
    fn colour(
        &self,
        id: usize,
        back: bool,
        lighting: &Lighting<Self::C>,
        material: &Material<Self::C>,
        factors: &[LightFactors],
    ) -> [f64; 3];
    /// Channel `k`'s lit value `v` reaching the eye with throughput
    /// `weight` (a ray reflected or refracted on the way), added to `acc`
    /// (3 values, or one per channel for a spectrum).
    fn deposit(&self, acc: &mut [f64], k: usize, v: f64, weight: f64);
    /// Every channel of a lit point, times `weight`, added to `acc` (the
    /// [`colour`](Self::colour), hoisted where it is).
    fn add_lit(&self, acc: &mut [f64], weight: f64, id: usize, s: &Shaded<'_, Self::C>) {
        let c = self.colour(id, s.back, s.lighting, s.material, s.factors());
        for (a, c) in acc.iter_mut().zip(c) {
            *a += weight * c;
        }
    }
    /// The pixel from what was deposited.
    fn finish(&self, acc: [f64; 3]) -> [f64; 3];
}

struct RgbOut;
impl Output for RgbOut {
    type C = [f64; 3];
    fn colour(
        &self,
        _id: usize,
        _back: bool,
        lighting: &Lighting<[f64; 3]>,
        material: &Material<[f64; 3]>,
        factors: &[LightFactors],
    ) -> [f64; 3] {
        let mut c = [0.0; 3];
        lighting.shade_into(material, factors, |i, v| c[i] = v.clamp(0.0, 1.0));
        c
    }
    /// Each lit colour clamped as the framebuffer would hold it, then
    /// weighted; the sum clamped again.
    fn deposit(&self, acc: &mut [f64], k: usize, v: f64, weight: f64) {
        acc[k] += weight * v.clamp(0.0, 1.0);
    }
    fn finish(&self, acc: [f64; 3]) -> [f64; 3] {
        acc.map(|v| v.clamp(0.0, 1.0))
    }
}

/// Spectral output: the per-wavelength channel loop folded into XYZ, or —
/// exact hoisting — the same sum regrouped.  XYZ is linear in every
/// spectral factor, so for spectra constant over a surface
///
/// ```text
/// XYZ = Σ_λ w(λ) [e + a_m a_s + Σ_i f_a,i a_m a_i + f_d,i d_m d_i + f_s,i s_m s_i]
///     = E + Σ_i f_a,i A_i + f_d,i D_i + f_s,i S_i
/// ```
///
/// with E = Σ w (e + a_m a_s), A_i = Σ w a_m a_i, … precomputed per material
/// and light: a few multiply-adds per light and pixel instead of three per
/// light and wavelength, and equal to the per-wavelength result to
/// rounding (tested).
struct SpectralOut<'a> {
    ctx: &'a SpectralContext,
    /// Per material: front and back (E, per light [A, D, S]); None: the
    /// per-wavelength loop.
    hoisted: Option<Vec<[Hoisted; 2]>>,
}

struct Hoisted {
    base: [f64; 3],
    terms: Vec<[[f64; 3]; 3]>,
}

impl<'a> SpectralOut<'a> {
    fn new(ctx: &'a SpectralContext, lightings: &[Lighting<Vec<f64>>], hoist: bool) -> Self {
        let xyz_of = |f: &dyn Fn(usize) -> f64| {
            let mut xyz = [0.0; 3];
            for (k, w) in ctx.weights.iter().enumerate() {
                let v = f(k);
                for c in 0..3 {
                    xyz[c] += v * w[c];
                }
            }
            xyz
        };
        let fold = |l: &Lighting<Vec<f64>>, m: &Material<Vec<f64>>| Hoisted {
            base: xyz_of(&|k| m.emission[k] + m.ambient[k] * l.model.ambient[k]),
            terms: l
                .lights
                .iter()
                .map(|light| {
                    [
                        xyz_of(&|k| m.ambient[k] * light.ambient[k]),
                        xyz_of(&|k| m.diffuse[k] * light.diffuse[k]),
                        xyz_of(&|k| m.specular[k] * light.specular[k]),
                    ]
                })
                .collect(),
        };
        SpectralOut {
            ctx,
            hoisted: hoist.then(|| {
                lightings
                    .iter()
                    .map(|l| [fold(l, &l.front), fold(l, &l.back)])
                    .collect()
            }),
        }
    }
}

impl Output for SpectralOut<'_> {
    type C = Vec<f64>;
    fn colour(
        &self,
        id: usize,
        back: bool,
        lighting: &Lighting<Vec<f64>>,
        material: &Material<Vec<f64>>,
        factors: &[LightFactors],
    ) -> [f64; 3] {
        if let Some(h) = &self.hoisted {
            let h = &h[id][back as usize];
            let mut xyz = h.base;
            for (t, f) in h.terms.iter().zip(factors) {
                for c in 0..3 {
                    xyz[c] += f.ambient * t[0][c] + f.diffuse * t[1][c] + f.specular * t[2][c];
                }
            }
            return xyz;
        }
        let w = &self.ctx.weights;
        let mut xyz = [0.0; 3];
        lighting.shade_into(material, factors, |i, v| {
            for c in 0..3 {
                xyz[c] += v * w[i][c];
            }
        });
        xyz
    }
    fn deposit(&self, acc: &mut [f64], k: usize, v: f64, weight: f64) {
        let w = &self.ctx.weights[k];
        for c in 0..3 {
            acc[c] += weight * v * w[c];
        }
    }
    fn finish(&self, acc: [f64; 3]) -> [f64; 3] {
        acc
    }
}

/// A spectral image's output: the accumulator is the pixel's spectrum,
/// one value per bin (emission units of [`super::colour`]).
struct SpectrumOut;

impl Output for SpectrumOut {
    type C = Vec<f64>;
    /// Not a colour: a spectral image has no per-vertex shading.
    fn colour(
        &self,
        _id: usize,
        _back: bool,
        _lighting: &Lighting<Vec<f64>>,
        _material: &Material<Vec<f64>>,
        _factors: &[LightFactors],
    ) -> [f64; 3] {
        [f64::NAN; 3]
    }
    fn deposit(&self, acc: &mut [f64], k: usize, v: f64, weight: f64) {
        acc[k] += weight * v;
    }
    fn add_lit(&self, acc: &mut [f64], weight: f64, _id: usize, s: &Shaded<'_, Vec<f64>>) {
        s.lighting
            .shade_into(s.material, s.factors(), |k, v| acc[k] += weight * v);
    }
    fn finish(&self, acc: [f64; 3]) -> [f64; 3] {
        acc
    }
}

/// Eye-space geometry and per-material lighting and optics on channels
/// `C`.
pub(super) struct World<C> {
    pub meshes: Vec<Mesh>,
    /// Exact spheres, quads and boxes (phong shading).
    pub exact: Vec<AnalyticShape>,
    pub lightings: Vec<Lighting<C>>,
    pub optics: Vec<Optics<C>>,
    /// What rays that hit nothing see.
    pub background: C,
    pub shadows: bool,
}

impl<C: Channels> World<C> {
    pub fn hit(&self, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> Option<Hit> {
        self.hit_among(o, d, (t_min, t_max), 0..self.exact.len())
    }

    /// [`hit`](Self::hit) with only the exact shapes `exact` (indices)
    /// tested: those a [`Fan`] of rays around this one may meet.
    pub fn hit_among(
        &self,
        o: DVec3,
        d: DVec3,
        (t_min, t_max): (f64, f64),
        exact: impl IntoIterator<Item = usize>,
    ) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        let mut far = t_max;
        for (i, m) in self.meshes.iter().enumerate() {
            if let Some(h) = m.intersect(i, o, d, t_min, far) {
                far = h.t;
                best = Some(h);
            }
        }
        // The exact shapes' hit is built once, for the nearest.
        let mut nearest = None;
        for i in exact {
            if let Some(c) = self.exact[i].crossing(o, d, t_min, far) {
                far = c.0;
                nearest = Some((i, c));
            }
        }
        match nearest {
            Some((i, c)) => Some(self.exact[i].hit_at(d, c)),
            None => best,
        }
    }

    /// Whether anything lies on the ray with t in (t_min, t_max); of the
    /// exact shapes only those in `mask` (bit k: shape k; shapes past the
    /// 64th always) are tested.
    fn occluded(&self, o: DVec3, d: DVec3, (t_min, t_max): (f64, f64), mask: u64) -> bool {
        self.meshes.iter().any(|m| m.occludes(o, d, t_min, t_max))
            || self
                .exact
                .iter()
                .enumerate()
                .any(|(k, s)| (k >= 64 || mask >> k & 1 == 1) && s.occludes(o, d, t_min, t_max))
    }

    /// Per light, the exact shapes that may shadow a point within `radius`
    /// of `centre` ([`occluded`](Self::occluded)'s masks): those whose
    /// bounding sphere comes within `radius` of the segment from `centre`
    /// to the light (for a directional light, the ray towards it).  Every
    /// material's lighting holds the same lights, so the first one's
    /// positions serve.
    pub fn occluders(&self, centre: DVec3, radius: f64) -> Occluders {
        let mut masks = ALL_OCCLUDERS;
        let Some(lighting) = self.lightings.first() else {
            return masks;
        };
        if !self.shadows || self.exact.len() > 64 || !(centre.is_finite() && radius.is_finite()) {
            return masks;
        }
        for (i, mask) in masks.iter_mut().enumerate().take(lighting.lights.len()) {
            let (at, positional) = lighting.light_at(i);
            // The point of the path nearest to c: on the segment
            // centre → light, or the ray centre + t·direction, t ≥ 0.
            let (span, limit) = if positional {
                (at - centre, 1.0)
            } else {
                (at, f64::INFINITY)
            };
            let l2 = span.length_squared();
            let nearest = |c: DVec3| {
                let t = if l2 > 0.0 && l2.is_finite() {
                    ((c - centre).dot(span) / l2).clamp(0.0, limit)
                } else {
                    0.0
                };
                centre + span * t
            };
            *mask = 0;
            for (k, s) in self.exact.iter().enumerate() {
                let (c, r) = s.bounding_sphere();
                let reach = r + radius;
                let slack = 1e-9 * (c.length() + reach + at.length());
                if (c - nearest(c)).length() <= reach + slack {
                    *mask |= 1 << k;
                }
            }
        }
        masks
    }

    pub fn lit<O: Output<C = C>>(
        &self,
        out: &O,
        material_id: usize,
        (p, n, face): (DVec3, DVec3, Face),
        occluders: &Occluders,
    ) -> [f64; 3] {
        let s = self.shading(material_id, (p, n, face), occluders);
        out.colour(material_id, s.back, s.lighting, s.material, s.factors())
    }

    /// What lighting material `material_id` at `p` (normal `n` as seen
    /// from `face`) needs: its lighting, the side's material and the
    /// lights' factors, shadowed lights' diffuse and specular removed (a
    /// light that adds neither needs no shadow ray); shadow rays test the
    /// exact shapes in `occluders` (per light, as
    /// [`occluders`](Self::occluders) gives).
    #[inline]
    pub fn shading(
        &self,
        material_id: usize,
        (p, n, face): (DVec3, DVec3, Face),
        occluders: &Occluders,
    ) -> Shaded<'_, C> {
        let lighting = &self.lightings[material_id];
        let (side, n_lit) = lighting.side(n, face);
        let count = lighting.lights.len();
        let mut s = Shaded {
            lighting,
            material: lighting.material(side),
            back: side == Face::Back,
            count,
            factors: [LightFactors::default(); MAX_LIGHTS],
        };
        let f = &mut s.factors[..count];
        lighting.factors_into(side, p, n_lit, f);
        if self.shadows {
            let eps = 1e-7 * (1.0 + p.length());
            let origin = p + n_lit * eps;
            for (i, (fi, &mask)) in f.iter_mut().zip(occluders).enumerate() {
                if fi.diffuse == 0.0 && fi.specular == 0.0 {
                    continue;
                }
                let (dir, dist) = lighting.shadow_ray(i, origin);
                if dir != DVec3::ZERO && self.occluded(origin, dir, (eps, dist), mask) {
                    fi.diffuse = 0.0;
                    fi.specular = 0.0;
                }
            }
        }
        s
    }
}

/// [`World::shading`]'s answer.
pub(super) struct Shaded<'a, C> {
    pub lighting: &'a Lighting<C>,
    pub material: &'a Material<C>,
    /// Whether the back material lights it (two-sided lighting).
    pub back: bool,
    count: usize,
    factors: [LightFactors; MAX_LIGHTS],
}

impl<C> Shaded<'_, C> {
    pub fn factors(&self) -> &[LightFactors] {
        &self.factors[..self.count]
    }
}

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

/// gluLookAt: rows s, u, −f with f = normalize(center − eye),
/// s = normalize(f × up), u = s × f, then the translation by −eye.
pub fn look_at(eye: DVec3, center: DVec3, up: DVec3) -> DMat4 {
    let f = (center - eye).normalize();
    let s = f.cross(up).normalize();
    let u = s.cross(f);
    DMat4::from_cols(
        DVec4::new(s.x, u.x, -f.x, 0.0),
        DVec4::new(s.y, u.y, -f.y, 0.0),
        DVec4::new(s.z, u.z, -f.z, 0.0),
        DVec4::new(-s.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    )
}

struct Camera {
    view: DMat4,
    /// Perspective: (tan(fovy/2)·aspect, tan(fovy/2), near, far); ortho:
    /// l, r, b, t, near, far.
    projection: Projection,
    width: u32,
    height: u32,
}

enum Projection {
    Perspective {
        right: f64,
        top: f64,
        near: f64,
        far: f64,
    },
    Ortho([f64; 6]),
}

impl Camera {
    fn new(scene: &Scene) -> Camera {
        let c = &scene.camera;
        let view = look_at(
            DVec3::from_array(c.eye),
            DVec3::from_array(c.center),
            DVec3::from_array(c.up),
        );
        let (w, h) = (scene.image.width, scene.image.height);
        let projection = match (&c.perspective, &c.ortho) {
            (Some(p), _) => {
                let top = p.near * (p.fovy.to_radians() / 2.0).tan();
                Projection::Perspective {
                    right: top * w as f64 / h as f64,
                    top,
                    near: p.near,
                    far: p.far,
                }
            }
            (None, Some(o)) => Projection::Ortho(*o),
            (None, None) => unreachable!("validated: one projection"),
        };
        Camera {
            view,
            projection,
            width: w,
            height: h,
        }
    }

    /// Eye-space ray through pixel (i, j)'s centre, and its t range (the
    /// near and far planes): x = l + (i + ½)(r − l)/W, y = t − (j + ½)(t − b)/H.
    fn ray(&self, i: u32, j: u32) -> (DVec3, DVec3, f64, f64) {
        let (fx, fy) = (
            (i as f64 + 0.5) / self.width as f64,
            (j as f64 + 0.5) / self.height as f64,
        );
        match self.projection {
            Projection::Perspective {
                right,
                top,
                near,
                far,
            } => {
                let d = DVec3::new(-right + fx * 2.0 * right, top - fy * 2.0 * top, -near);
                (DVec3::ZERO, d, 1.0, far / near)
            }
            Projection::Ortho([l, r, b, t, n, f]) => (
                DVec3::new(l + fx * (r - l), t - fy * (t - b), 0.0),
                DVec3::new(0.0, 0.0, -1.0),
                n,
                f,
            ),
        }
    }

    /// The rays through pixels i₀ and i₁ of row j and every one between.
    fn fan(&self, i0: u32, i1: u32, j: u32) -> Fan {
        let edge = |i| {
            let (o, d, _, _) = self.ray(i, j);
            (o, d)
        };
        Fan::new(edge(i0), edge(i1))
    }

    /// The visible depths −z: [near, far].
    fn depth_range(&self) -> (f64, f64) {
        match self.projection {
            Projection::Perspective { near, far, .. } => (near, far),
            Projection::Ortho([.., n, f]) => (n, f),
        }
    }

    /// Whether a triangle with winding normal `n` through eye-space point
    /// `p` faces the viewer (counter-clockwise on screen: GL's front).
    fn faces_viewer(&self, n: DVec3, p: DVec3) -> bool {
        match self.projection {
            Projection::Perspective { .. } => n.dot(-p) > 0.0,
            Projection::Ortho(_) => n.z > 0.0,
        }
    }

    /// Pixel coordinates (continuous, pixel centres at +½) and depth of an
    /// eye-space point; None behind the near plane.
    fn project(&self, p: DVec3) -> Option<(f64, f64, f64)> {
        let (w, h) = (self.width as f64, self.height as f64);
        match self.projection {
            Projection::Perspective {
                right, top, near, ..
            } => {
                // (A hair below near passes: clipped points land on it.)
                if -p.z < near * (1.0 - 1e-12) {
                    return None;
                }
                let (x, y) = (p.x * near / -p.z, p.y * near / -p.z);
                Some((
                    (x + right) / (2.0 * right) * w,
                    (top - y) / (2.0 * top) * h,
                    -p.z,
                ))
            }
            Projection::Ortho([l, r, b, t, ..]) => {
                Some(((p.x - l) / (r - l) * w, (t - p.y) / (t - b) * h, -p.z))
            }
        }
    }
}

fn object_matrix(o: &super::scene::ObjectSpec) -> DMat4 {
    let mut m = o.transform.matrix();
    if o.shape == Shape::Sphere {
        let c = DVec3::from_array(o.center.unwrap_or([0.0; 3]));
        m = m
            * DMat4::from_translation(c)
            * DMat4::from_scale(DVec3::splat(o.radius.unwrap_or(1.0)));
    }
    m
}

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

/// Resolve every scene colour on channels `C` with `resolve`.
/// Largest |value| of a resolved colour or spectrum: keeps every product
/// of the lighting equation (≤ 8 lights, attenuation ≤ 1e12) far from f64
/// overflow, so no finite scene renders NaN or ∞.
pub const MAX_COLOUR: f64 = 1e9;

fn check_magnitude(values: &[f64], path: &str) -> Result<(), String> {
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
type Resolver<'a, C> = dyn FnMut(&ColourSpec, Role, &str) -> Result<C, String> + 'a;

/// Per material its lighting and optics, and the energy notes.
type Resolved<C> = (Vec<Lighting<C>>, Vec<Optics<C>>, Vec<String>);

/// Resolve every scene colour on channels `C` with `resolve`; also the
/// energy-conservation notes (see [`Rendered::energy`]), channel k named by
/// `channel(k)`.
fn lightings<C: Channels>(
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
fn lightings_on_bins(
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

fn geometry(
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
            .expect("validated");
        let to_eye = *view * object_matrix(o);
        // Phong shading intersects spheres, quads and boxes exactly: the
        // same surfaces as their meshes (tested), without a BVH walk.
        let kind = match o.shape {
            Shape::Sphere => Some(UnitShape::Sphere),
            Shape::Quad => Some(UnitShape::Quad),
            Shape::Box => Some(UnitShape::Cube),
            Shape::Mesh => None,
        };
        match o.shape {
            _ if exact_shapes && kind.is_some() => exact.push(AnalyticShape::new(
                kind.expect("just matched"),
                material,
                &to_eye,
            )),
            Shape::Sphere => meshes.push(Mesh::sphere(
                o.slices.unwrap_or(32),
                o.stacks.unwrap_or(16),
                material,
                &to_eye,
            )),
            Shape::Quad => meshes.push(Mesh::quad(material, &to_eye)),
            Shape::Box => meshes.push(Mesh::cube(material, &to_eye)),
            Shape::Mesh => {
                let file = o.file.as_deref().expect("validated");
                meshes.push(
                    load_obj(&scene.base_dir.join(file), material, &to_eye)
                        .map_err(|e| format!("objects[{i}].file: {e}"))?,
                );
            }
        }
        let total: u64 = meshes.iter().map(|m| m.triangles.len() as u64).sum();
        if total > super::scene::MAX_TRIANGLES {
            return Err(format!(
                "objects[{i}]: the scene has more than {} triangles",
                super::scene::MAX_TRIANGLES
            ));
        }
    }
    Ok((meshes, exact))
}

/// Render `scene`; `progress(rows_done)` is called as rows finish.
pub fn render(scene: &Scene, progress: &(dyn Fn(u64) + Sync)) -> Result<Rendered, String> {
    let camera = Camera::new(scene);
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

/// Per light, a mask of the exact shapes its shadow rays test (bit k:
/// shape k); see [`World::occluders`].
pub(super) type Occluders = [u64; MAX_LIGHTS];

/// Every shape tested.
pub(super) const ALL_OCCLUDERS: Occluders = [u64::MAX; MAX_LIGHTS];

/// Pixels of a row that share one list of the exact shapes they may hit
/// ([`Fan`]): short enough that a small shape is tested only near where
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
    let (meshes, exact) = geometry(scene, &camera.view, shading == Shading::Phong)?;
    let world = World {
        meshes,
        exact,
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
                let row_near: Vec<usize> = (0..world.exact.len())
                    .filter(|&k| world.exact[k].may_meet(&row_fan))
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
                            .filter(|&k| world.exact[k].may_meet(&fan)),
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

/// Every mesh edge as a 1-pixel line (DDA), colours and depth interpolated
/// along it, nearest line wins; each edge in its triangle's colours (front
/// or back, as two-sided lighting picks for a GL_LINE polygon).  Edges are
/// clipped to the near and far planes in eye space, then to the viewport,
/// so no edge costs more than W + H steps.
fn draw_wireframe(
    camera: &Camera,
    meshes: &[Mesh],
    colours: &[[Vec<[f64; 3]>; 2]],
    pixels: &mut [[f32; 3]],
) {
    let (w, h) = (camera.width as i64, camera.height as i64);
    let (near, far) = camera.depth_range();
    let mut depth = vec![f64::INFINITY; pixels.len()];
    for (mesh, col) in meshes.iter().zip(colours) {
        let mut edges: Vec<(u32, u32, bool)> = Vec::with_capacity(3 * mesh.triangles.len());
        for (ti, t) in mesh.triangles.iter().enumerate() {
            let back = !camera.faces_viewer(mesh.face_normal(ti), mesh.positions[t[0] as usize]);
            for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                edges.push((a.min(b), a.max(b), back));
            }
        }
        edges.sort_unstable();
        edges.dedup();
        for (a, b, back) in edges {
            let side = &col[back as usize];
            let (pa, pb) = (mesh.positions[a as usize], mesh.positions[b as usize]);
            // Eye-space clip to near ≤ −z ≤ far: the parameter range kept.
            let (da, db) = (-pa.z, -pb.z);
            let (mut s0, mut s1) = (0.0f64, 1.0f64);
            for (bound, keep_above) in [(near, true), (far, false)] {
                let (fa, fb) = if keep_above {
                    (da - bound, db - bound)
                } else {
                    (bound - da, bound - db)
                };
                if fa < 0.0 && fb < 0.0 {
                    s1 = -1.0;
                } else if fa < 0.0 {
                    s0 = s0.max(fa / (fa - fb));
                } else if fb < 0.0 {
                    s1 = s1.min(fa / (fa - fb));
                }
            }
            if s0 > s1 {
                continue;
            }
            let at = |s: f64| pa + (pb - pa) * s;
            let colour = |s: f64| {
                let (ca, cb) = (side[a as usize], side[b as usize]);
                [0, 1, 2].map(|c| ca[c] + (cb[c] - ca[c]) * s)
            };
            let (Some(qa), Some(qb)) = (camera.project(at(s0)), camera.project(at(s1))) else {
                continue;
            };
            let (ca, cb) = (colour(s0), colour(s1));
            // Viewport clip (Liang–Barsky) of the screen segment.
            let (dx, dy) = (qb.0 - qa.0, qb.1 - qa.1);
            let (mut u0, mut u1) = (0.0f64, 1.0f64);
            let mut visible = true;
            for (p, q) in [
                (-dx, qa.0),
                (dx, w as f64 - qa.0),
                (-dy, qa.1),
                (dy, h as f64 - qa.1),
            ] {
                if p == 0.0 {
                    if q < 0.0 {
                        visible = false;
                    }
                } else {
                    let r = q / p;
                    if p < 0.0 {
                        u0 = u0.max(r);
                    } else {
                        u1 = u1.min(r);
                    }
                }
            }
            if !visible || u0 > u1 || !(u0.is_finite() && u1.is_finite()) {
                continue;
            }
            let steps =
                ((dx * (u1 - u0)).abs().max((dy * (u1 - u0)).abs()).ceil() as i64).clamp(1, w + h);
            for k in 0..=steps {
                let f = u0 + (u1 - u0) * k as f64 / steps as f64;
                let (x, y, z) = (qa.0 + dx * f, qa.1 + dy * f, qa.2 + (qb.2 - qa.2) * f);
                let (i, j) = (x.floor() as i64, y.floor() as i64);
                if i < 0 || j < 0 || i >= w || j >= h {
                    continue;
                }
                let idx = (j * w + i) as usize;
                if z < depth[idx] {
                    depth[idx] = z;
                    pixels[idx] = [0, 1, 2].map(|c| (ca[c] + (cb[c] - ca[c]) * f) as f32);
                }
            }
        }
    }
}

impl Frame {
    /// 8-bit RGB: `rgb` mode the clamped values as stored (a GL
    /// framebuffer's), `spectral` mode sRGB-encoded and clipped.
    pub fn to_rgb8(&self) -> Vec<u8> {
        let tf = srgb().transfer();
        self.pixels
            .iter()
            .flat_map(|p| {
                p.map(|v| {
                    let v = v as f64;
                    let e = if self.mode == Mode::Spectral {
                        tf.encode(v)
                    } else {
                        v
                    };
                    (e.clamp(0.0, 1.0) * 255.0).round() as u8
                })
            })
            .collect()
    }

    /// Write PNG (8-bit) or OpenEXR (linear f32) by the extension.
    pub fn write(&self, path: &Path) -> Result<(), String> {
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("png") => image::save_buffer_with_format(
                path,
                &self.to_rgb8(),
                self.width,
                self.height,
                image::ColorType::Rgb8,
                image::ImageFormat::Png,
            )
            .map_err(|e| e.to_string()),
            Some("exr") => {
                let w = self.width as usize;
                exr::prelude::write_rgb_file(path, w, self.height as usize, |x, y| {
                    let p = self.pixels[y * w + x];
                    (p[0], p[1], p[2])
                })
                .map_err(|e| e.to_string())
            }
            _ => Err(format!(
                "{}: the output must end in .png or .exr",
                path.display()
            )),
        }
    }
}

/// A spectral render kept per wavelength: each pixel's emitted spectrum
/// (the lighting equation at each of the render's wavelengths, unclamped,
/// in the emission units of [`super::colour`]), for a spectral OpenEXR
/// ([`crate::io::fichet2021`]).  Phong shading only: the other modes
/// interpolate colours, not spectra.
pub fn render_spectra(
    scene: &Scene,
    progress: &(dyn Fn(u64) + Sync),
) -> Result<crate::io::fichet2021::SpectralImage, String> {
    if scene.render.mode != Mode::Spectral || scene.render.shading != Shading::Phong {
        return Err("a spectral image needs render.mode \"spectral\" and shading \"phong\"".into());
    }

    let camera = Camera::new(scene);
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
    let (meshes, exact) = geometry(scene, &camera.view, true)?;
    let world = World {
        meshes,
        exact,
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
    Ok(crate::io::fichet2021::SpectralImage {
        width: w,
        height: h,
        wavelengths: (0..n).map(|k| shape.wavelength(k)).collect(),
        values,
    })
}

/// What a spectral render does and why ([`spectral_plan`]; `prism render
/// --explain` prints it).
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralPlan {
    /// Bins over 380–780 nm.
    pub bins: usize,
    /// Whether the channel loop is folded into XYZ.
    pub hoisted: bool,
    /// ΔE2000 predicted against a 1 nm per-wavelength render (None: not
    /// predicted — a fixed count the scene asked for).
    pub predicted_delta_e: Option<f64>,
    pub reason: String,
}

/// The cheapest representation that is exact enough: with every
/// material's spectra constant over its surface and only local lighting
/// (all that prism's scenes hold today), hoisting is exact and its cost per
/// pixel does not depend on the wavelength count, so `"auto"` hoists on
/// 400 bins (1 nm) — the 1 nm render itself, to rounding, at the cost of a
/// few multiply-adds per light and pixel.  With `"hoist": false`, `"auto"`
/// takes 81 bins (5 nm, ASTM E308's practice).  A number is taken as given.
pub fn spectral_plan(scene: &Scene) -> SpectralPlan {
    let mut plan = local_plan(scene);
    if scene.has_optics() && scene.render.max_depth > 0 {
        plan.reason = plan
            .reason
            .replace("all lighting is local", "the lighting at each hit is local");
        plan.reason += "; mirrors/glass add Whitted rays (up to render.max_depth), each \
                        hit lit as above with its throughput";
        if scene.disperses() {
            match scene.render.samples {
                super::scene::Samples::Auto => {
                    plan.reason += "; a ray a dispersive glass splits follows every bin \
                                    (exact) — set render.samples for hero-wavelength sampling"
                }
                super::scene::Samples::Count(n) => {
                    plan.predicted_delta_e = None;
                    plan.reason += &format!(
                        "; where dispersive glass splits a ray, {n} hero-wavelength samples \
                         ({} wavelengths) per pixel: noisy, no bound predicted",
                        4 * n
                    );
                }
            }
        }
    }
    plan
}

fn local_plan(scene: &Scene) -> SpectralPlan {
    match (scene.render.wavelengths, scene.render.hoist) {
        (Wavelengths::Auto, true) => SpectralPlan {
            bins: 400,
            hoisted: true,
            predicted_delta_e: Some(0.0),
            reason: "every material's spectra are constant over its surface and all lighting is \
                     local, so each (material, light, term) product folds into XYZ exactly: 400 \
                     bins (1 nm) at no per-pixel cost; equal to a 1 nm render to rounding"
                .into(),
        },
        (Wavelengths::Auto, false) => SpectralPlan {
            bins: 81,
            hoisted: false,
            predicted_delta_e: None,
            reason: "hoisting turned off: the per-wavelength loop on 81 bins (5 nm)".into(),
        },
        (Wavelengths::Count(n), hoisted) => SpectralPlan {
            bins: n,
            hoisted,
            predicted_delta_e: None,
            reason: format!(
                "{n} bins as the scene asks{}",
                if hoisted {
                    ", hoisted (exact on those bins)"
                } else {
                    ", per-wavelength loop"
                }
            ),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::whitted::Rng;

    /// A shadow mask never drops a shape that blocks a shadow ray from a
    /// point of its ball: random spheres, quads and boxes, point and
    /// directional lights, points anywhere within the ball; and the masks
    /// do cull (most shapes are far from most paths).
    #[test]
    fn occluder_masks_keep_every_blocker() {
        let mut rng = Rng::new(11, 3);
        let mut u = |a: f64, b: f64| a + (b - a) * rng.uniform();
        let (mut blocked, mut dropped) = (0, 0);
        for case in 0..300 {
            let exact: Vec<AnalyticShape> = (0..12)
                .map(|k| {
                    let to_eye =
                        DMat4::from_translation(DVec3::new(
                            u(-4.0, 4.0),
                            u(-4.0, 4.0),
                            u(-12.0, -2.0),
                        )) * DMat4::from_axis_angle(
                            DVec3::new(u(-1.0, 1.0), 1.0, 0.3).normalize(),
                            u(0.0, 3.0),
                        ) * DMat4::from_scale(DVec3::new(u(0.2, 1.0), u(0.2, 1.0), u(0.2, 1.0)));
                    let kind = [UnitShape::Sphere, UnitShape::Quad, UnitShape::Cube][k % 3];
                    AnalyticShape::new(kind, 0, &to_eye)
                })
                .collect();
            let lights: Vec<Light<[f64; 3]>> = (0..3)
                .map(|i| Light {
                    position: DVec4::new(
                        u(-6.0, 6.0),
                        u(2.0, 8.0),
                        u(-10.0, 2.0),
                        if i == 2 { 0.0 } else { 1.0 },
                    ),
                    ..Light::gl_default(0)
                })
                .collect();
            let lighting = Lighting::new(
                &lights,
                LightModel::default(),
                Material::default(),
                Material::default(),
                &DMat4::IDENTITY,
            )
            .expect("valid lights");
            let world = World {
                meshes: Vec::new(),
                exact,
                lightings: vec![lighting],
                optics: Vec::new(),
                background: [0.0; 3],
                shadows: true,
            };
            let centre = DVec3::new(u(-3.0, 3.0), u(-3.0, 3.0), u(-10.0, -3.0));
            let radius = if case % 2 == 0 {
                u(0.0, 0.05)
            } else {
                u(0.0, 1.0)
            };
            let masks = world.occluders(centre, radius);
            let lighting = &world.lightings[0];
            for _ in 0..40 {
                let dir = DVec3::new(u(-1.0, 1.0), u(-1.0, 1.0), u(-1.0, 1.0)).normalize();
                let p = centre + dir * radius * u(0.0, 1.0);
                for (i, &mask) in masks.iter().enumerate().take(lights.len()) {
                    let (d, dist) = lighting.shadow_ray(i, p);
                    for (k, s) in world.exact.iter().enumerate() {
                        if s.occludes(p, d, 1e-9, dist) {
                            blocked += 1;
                            assert!(
                                mask >> k & 1 == 1,
                                "case {case}: light {i} shape {k} dropped"
                            );
                        } else if mask >> k & 1 == 0 {
                            dropped += 1;
                        }
                    }
                }
            }
        }
        assert!(
            blocked > 1000 && dropped > 100_000,
            "blocked {blocked}, culled {dropped}"
        );
    }
}

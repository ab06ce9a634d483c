//! The world a ray meets: eye-space geometry with per-material lighting
//! and optics (`World`; a material's mirror and glass are [`Optics`]),
//! what lighting a hit needs (`Shaded`, shadow rays culled by
//! `Occluders`), and how a pixel is formed from lit channels (`Output`,
//! the film's interface).

use glam::DVec3;

use super::geometry::{AnalyticShape, Hit, Mesh};
use super::lighting::{Channels, Face, LightFactors, Lighting, MAX_LIGHTS, Material};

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

/// A material's mirror and dielectric, on the channels `C`.
#[derive(Debug, Clone)]
pub struct Optics<C> {
    /// Mirror reflectance per channel.
    pub mirror: Option<Spectrum<C>>,
    pub dielectric: Option<Dielectric<C>>,
}

/// A dielectric on the render's channels.
#[derive(Debug, Clone)]
pub struct Dielectric<C> {
    /// Index of refraction per channel.
    pub ior: Vec<f64>,
    pub disperses: bool,
    pub transmission: Spectrum<C>,
}

/// Channel values and, if they are all equal, that value (which keeps a
/// beam uniform and its local lighting hoisted).
#[derive(Debug, Clone)]
pub struct Spectrum<C> {
    pub values: C,
    pub uniform: Option<f64>,
}

impl<C: Channels> Spectrum<C> {
    pub fn new(values: C) -> Self {
        let v0 = values.get(0);
        let uniform = (0..values.channels())
            .all(|k| values.get(k) == v0)
            .then_some(v0);
        Spectrum { values, uniform }
    }
}

/// Eye-space geometry and per-material lighting and optics on channels
/// `C`.
pub(super) struct World<C> {
    pub meshes: Vec<Mesh>,
    /// Analytic spheres, quads and boxes, intersected exactly (phong shading).
    pub shapes: Vec<AnalyticShape>,
    pub lightings: Vec<Lighting<C>>,
    pub optics: Vec<Optics<C>>,
    /// What rays that hit nothing see.
    pub background: C,
    pub shadows: bool,
}

impl<C: Channels> World<C> {
    pub fn hit(&self, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> Option<Hit> {
        self.hit_among(o, d, (t_min, t_max), 0..self.shapes.len())
    }

    /// [`hit`](Self::hit) with only the exact shapes `exact` (indices)
    /// tested: those a [`Fan`](super::geometry::Fan) of rays around this one may meet.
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
            if let Some(c) = self.shapes[i].crossing(o, d, t_min, far) {
                far = c.0;
                nearest = Some((i, c));
            }
        }
        match nearest {
            Some((i, c)) => Some(self.shapes[i].hit_at(d, c)),
            None => best,
        }
    }

    /// Whether anything lies on the ray with t in (t_min, t_max); of the
    /// exact shapes only those in `mask` (bit k: shape k; shapes past the
    /// 64th always) are tested.
    fn occluded(&self, o: DVec3, d: DVec3, (t_min, t_max): (f64, f64), mask: u64) -> bool {
        self.meshes.iter().any(|m| m.occludes(o, d, t_min, t_max))
            || self
                .shapes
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
        if !self.shadows || self.shapes.len() > 64 || !(centre.is_finite() && radius.is_finite()) {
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
            for (k, s) in self.shapes.iter().enumerate() {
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

/// Per light, a mask of the exact shapes its shadow rays test (bit k:
/// shape k); see [`World::occluders`].
pub(super) type Occluders = [u64; MAX_LIGHTS];

/// Every shape tested.
pub(super) const ALL_OCCLUDERS: Occluders = [u64::MAX; MAX_LIGHTS];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::geometry::UnitShape;
    use crate::render::lighting::{Light, LightModel};
    use crate::render::sampling::Rng;
    use glam::{DMat4, DVec4};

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
                shapes: exact,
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
                    for (k, s) in world.shapes.iter().enumerate() {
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

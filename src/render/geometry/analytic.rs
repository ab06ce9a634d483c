//! Analytic shapes: the unit sphere, quad and cube under an affine
//! transform, intersected exactly (no tessellation), and the planar fans of
//! rays that tell which of them a span of pixels may meet.

use glam::{DMat3, DMat4, DVec3};

use super::{Hit, normal_matrix};

/// An exact shape (phong shading: no tessellation needed): the unit
/// sphere, the quad [−1, 1]² in z = 0 or the cube [−1, 1]³ under `to_eye`,
/// intersected in its own space — or, where the shape stays simple in eye
/// space (`EyeForm`), there, with no transform per ray.
#[derive(Debug, Clone)]
pub struct AnalyticShape {
    kind: UnitShape,
    eye: EyeForm,
    to_object: DMat4,
    to_eye: DMat4,
    /// `to_eye`'s linear part (its columns span the shape about its centre).
    linear: DMat3,
    normal_to_eye: DMat3,
    /// A sphere in eye space that holds the shape: most rays miss it, and
    /// testing it costs less than moving the ray into object space.
    bound_centre: DVec3,
    bound_radius2: f64,
    pub material: usize,
}

/// Where a ray crosses an [`AnalyticShape`]: t, the normal (unnormalised)
/// and the point — in object space, or in eye space for an `EyeForm`
/// (the shape knows which).
pub type Crossing = (f64, DVec3, DVec3);

/// An exact shape as it stands in eye space, when that is as simple as in
/// object space: the ray then needs no transform (two affine transforms
/// per candidate shape, and a third for the hit, were a third of a
/// pixel's time in the example scenes).
#[derive(Debug, Clone, Copy)]
enum EyeForm {
    /// Intersected in object space.
    Object,
    /// A sphere under a similarity transform (rotation, uniform scale,
    /// translation) is the sphere |p − centre| = radius.
    Sphere {
        centre: DVec3,
        radius2: f64,
        radius: f64,
    },
    /// Any affine image of the quad is the parallelogram centre + a u + b v,
    /// |a|, |b| ≤ 1: (a, b, c) = M⁻¹ (p − centre), so the rows of M⁻¹ give
    /// a and b (`du`, `dv`) and the plane's normal (`dn`, c = 0 on it);
    /// `normal` is that normal as the normal matrix maps +z, unit.
    Quad {
        centre: DVec3,
        du: DVec3,
        dv: DVec3,
        dn: DVec3,
        normal: DVec3,
    },
}

/// A planar fan of rays: those from origins on the segment o₀o₁ with
/// directions between d₀ and d₁, in one plane — a span of one row of a
/// camera's pixels (perspective: one origin; orthographic: one direction).
/// [`AnalyticShape::may_meet`] tells conservatively whether a shape can be hit by
/// any of them, so a span tests only the shapes near it.
#[derive(Debug, Clone, Copy)]
pub struct Fan {
    /// The fan's plane (normal, a point on it) and its two side planes,
    /// normals pointing into the fan.
    plane: (DVec3, DVec3),
    sides: [(DVec3, DVec3); 2],
}

impl Fan {
    /// The fan between the rays (o₀, d₀) and (o₁, d₁) (its edges).  Rays
    /// that span no plane (one ray, or parallel ones from one origin) give
    /// a fan that culls nothing.
    pub fn new((o0, d0): (DVec3, DVec3), (o1, d1): (DVec3, DVec3)) -> Fan {
        // The plane through o₀, o₀ + d₀ and o₁ + d₁ (o₁ lies on it).
        let n = d0.cross(o1 + d1 - o0).normalize_or_zero();
        let towards = |m: DVec3, from: DVec3, to: DVec3| {
            if m.dot(to - from) < 0.0 { -m } else { m }
        };
        // Unit normals: a shape's extent along them is then cheap (a
        // sphere's is its radius).
        let m0 = towards(n.cross(d0).normalize_or_zero(), o0, o1 + d1);
        let m1 = towards(d1.cross(n).normalize_or_zero(), o1, o0 + d0);
        Fan {
            plane: (n, o0),
            sides: [(m0, o0), (m1, o1)],
        }
    }
}

/// Which unit shape an [`AnalyticShape`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum UnitShape {
    Sphere,
    Quad,
    Cube,
}

impl AnalyticShape {
    /// The unit shape `kind` under `to_eye` (centre, size and transform
    /// folded in).
    pub fn new(kind: UnitShape, material: usize, to_eye: &DMat4) -> AnalyticShape {
        let m = DMat3::from_mat4(*to_eye);
        // |M p| ≤ σ_max |p| over the unit shape (|p| ≤ 1, √2, √3; the quad
        // spans only x and y, so only those columns count).  σ_max² is the
        // largest eigenvalue of MᵀM, bounded above by Gershgorin's row sums:
        // exact for rotations with uniform scale (a sphere's bound is then
        // the sphere itself), and never below σ_max (the Frobenius norm,
        // the simpler bound, is √3 too large for a sphere).
        let columns = [m.x_axis, m.y_axis, m.z_axis];
        let spans = match kind {
            UnitShape::Quad => 2,
            UnitShape::Sphere | UnitShape::Cube => 3,
        };
        let sigma2 = (0..spans)
            .map(|i| {
                (0..spans)
                    .map(|j| columns[i].dot(columns[j]).abs())
                    .sum::<f64>()
            })
            .fold(0.0, f64::max);
        let reach = match kind {
            UnitShape::Sphere => 1.0,
            UnitShape::Quad => std::f64::consts::SQRT_2,
            UnitShape::Cube => 3f64.sqrt(),
        };
        // A hair of slack keeps rounding from culling a grazing hit.
        let r = sigma2.sqrt() * reach * (1.0 + 1e-9);
        let centre = to_eye.transform_point3(DVec3::ZERO);
        // The normal matrix (M⁻¹)ᵀ: its columns are the rows of M⁻¹.
        let normal_to_eye = normal_matrix(to_eye);
        let eye = match kind {
            UnitShape::Sphere if is_similarity(&m) => EyeForm::Sphere {
                centre,
                radius2: m.x_axis.length_squared(),
                radius: m.x_axis.length(),
            },
            UnitShape::Quad if normal_to_eye.is_finite() => EyeForm::Quad {
                centre,
                du: normal_to_eye.x_axis,
                dv: normal_to_eye.y_axis,
                dn: normal_to_eye.z_axis,
                normal: normal_to_eye.z_axis.normalize_or_zero(),
            },
            _ => EyeForm::Object,
        };
        AnalyticShape {
            kind,
            eye,
            linear: m,
            to_object: to_eye.inverse(),
            to_eye: *to_eye,
            normal_to_eye,
            bound_centre: centre,
            bound_radius2: r * r,
            material,
        }
    }

    /// A sphere (centre, radius) that holds the shape.
    pub fn bounding_sphere(&self) -> (DVec3, f64) {
        (self.bound_centre, self.bound_radius2.sqrt())
    }

    /// The range of n·x over the shape (n unit or zero): n·centre ± h, with
    /// h = |Mᵀn| for the sphere (the ellipsoid's support function) and
    /// Σ|n·columnᵢ| over the quad's two and the cube's three columns (their
    /// corners').
    fn extent(&self, n: DVec3) -> (f64, f64) {
        let m = &self.linear;
        let h = match (self.kind, self.eye) {
            // |Mᵀn| = r |n| for a similarity, and n is unit (or zero: then
            // r over-states the extent, which only culls less).
            (UnitShape::Sphere, EyeForm::Sphere { radius, .. }) => radius,
            (UnitShape::Sphere, _) => (m.transpose() * n).length(),
            (UnitShape::Quad, _) => n.dot(m.x_axis).abs() + n.dot(m.y_axis).abs(),
            (UnitShape::Cube, _) => {
                n.dot(m.x_axis).abs() + n.dot(m.y_axis).abs() + n.dot(m.z_axis).abs()
            }
        };
        let c = n.dot(self.bound_centre);
        (c - h, c + h)
    }

    /// Whether any ray of `fan` can meet the shape (false only when the
    /// shape lies wholly off the fan's plane or beyond one of its sides,
    /// with a margin well above rounding).
    pub fn may_meet(&self, fan: &Fan) -> bool {
        let slack = |k: f64, (lo, hi): (f64, f64)| 1e-9 * (k.abs() + lo.abs() + hi.abs());
        let (n, p) = fan.plane;
        let k = n.dot(p);
        let (lo, hi) = self.extent(n);
        let e = slack(k, (lo, hi));
        if lo > k + e || hi < k - e {
            return false;
        }
        fan.sides.iter().all(|&(m, p)| {
            let k = m.dot(p);
            let (lo, hi) = self.extent(m);
            hi >= k - slack(k, (lo, hi))
        })
    }

    /// The same shape intersected in object space (to test the eye forms).
    #[cfg(test)]
    fn in_object_space(mut self) -> AnalyticShape {
        self.eye = EyeForm::Object;
        self
    }

    /// Nearest hit with t in (t_min, t_max), in the object's space (exact
    /// under any affine transform).
    pub fn intersect(&self, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> Option<Hit> {
        Some(self.hit_at(d, self.crossing(o, d, t_min, t_max)?))
    }

    /// The hit of direction `d` at a [`crossing`](Self::crossing).
    pub fn hit_at(&self, d: DVec3, (t, n, p): Crossing) -> Hit {
        let (point, n) = match self.eye {
            EyeForm::Object => (
                self.to_eye.transform_point3(p),
                (self.normal_to_eye * n).normalize_or_zero(),
            ),
            EyeForm::Sphere { .. } | EyeForm::Quad { .. } => (p, n.normalize_or_zero()),
        };
        Hit {
            t,
            point,
            normal: n,
            front: n.dot(d) < 0.0,
            material: self.material,
            triangle: None,
        }
    }

    /// Whether the shape lies on the ray with t in (t_min, t_max) (a
    /// shadow ray needs no normal).
    pub fn occludes(&self, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> bool {
        self.crossing(o, d, t_min, t_max).is_some()
    }

    /// The nearest crossing with t in (t_min, t_max).
    #[inline]
    pub fn crossing(&self, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> Option<Crossing> {
        match self.eye {
            EyeForm::Sphere {
                centre, radius2, ..
            } => {
                // The unit-sphere equation, |o − c + t d|² = r², as in object space.
                let oc = o - centre;
                let t = sphere_root(
                    d.length_squared(),
                    oc.dot(d),
                    oc.length_squared() - radius2,
                    t_min,
                    t_max,
                )?;
                let p = o + d * t;
                return Some((t, p - centre, p));
            }
            EyeForm::Quad {
                centre,
                du,
                dv,
                dn,
                normal,
            } => {
                let oc = o - centre;
                let t = -dn.dot(oc) / dn.dot(d);
                if !(t > t_min && t < t_max) {
                    return None;
                }
                let q = oc + d * t;
                if !(du.dot(q).abs() <= 1.0 && dv.dot(q).abs() <= 1.0) {
                    return None;
                }
                return Some((t, normal, o + d * t));
            }
            EyeForm::Object => {}
        }
        let oc = self.bound_centre - o;
        let along = oc.dot(d);
        let d2 = d.length_squared();
        if oc.length_squared() * d2 - along * along > self.bound_radius2 * d2 {
            return None;
        }
        let oo = self.to_object.transform_point3(o);
        let od = self.to_object.transform_vector3(d);
        let (t, n_obj) = match self.kind {
            UnitShape::Sphere => {
                let t = sphere_root(
                    od.length_squared(),
                    oo.dot(od),
                    oo.length_squared() - 1.0,
                    t_min,
                    t_max,
                )?;
                (t, oo + od * t)
            }
            UnitShape::Quad => {
                let t = -oo.z / od.z;
                let p = oo + od * t;
                if !(t > t_min && t < t_max && p.x.abs() <= 1.0 && p.y.abs() <= 1.0) {
                    return None;
                }
                (t, DVec3::Z)
            }
            UnitShape::Cube => unit_cube(oo, od, t_min, t_max)?,
        };
        Some((t, n_obj, oo + od * t))
    }
}

/// Whether the linear map `m` is a rotation (or reflection) with uniform
/// scale, to rounding: orthogonal columns of equal length.
fn is_similarity(m: &DMat3) -> bool {
    let c = [m.x_axis, m.y_axis, m.z_axis];
    let s2 = c[0].length_squared();
    let tol = 1e-12 * s2;
    s2 > 0.0
        && s2.is_finite()
        && (c[1].length_squared() - s2).abs() <= tol
        && (c[2].length_squared() - s2).abs() <= tol
        && c[0].dot(c[1]).abs() <= tol
        && c[0].dot(c[2]).abs() <= tol
        && c[1].dot(c[2]).abs() <= tol
}

/// The nearest root in (t_min, t_max) of a t² + 2 b t + c = 0 (a ray
/// against a sphere: a = |d|², b = (o − centre)·d, c = |o − centre|² − r²).
fn sphere_root(a: f64, b: f64, c: f64, t_min: f64, t_max: f64) -> Option<f64> {
    let disc = b * b - a * c;
    if disc < 0.0 || a == 0.0 {
        return None;
    }
    let sq = disc.sqrt();
    // Stable roots.
    let q = -(b + b.signum() * sq);
    let (mut t0, mut t1) = (q / a, if q != 0.0 { c / q } else { -b / a });
    if t0 > t1 {
        std::mem::swap(&mut t0, &mut t1);
    }
    [t0, t1].into_iter().find(|t| *t > t_min && *t < t_max)
}

/// The cube [−1, 1]³ by slabs: the nearest crossing in (t_min, t_max) and
/// the face normal there (the axis the crossing's slab belongs to).
fn unit_cube(oo: DVec3, od: DVec3, t_min: f64, t_max: f64) -> Option<(f64, DVec3)> {
    let (mut near, mut far) = ((f64::NEG_INFINITY, 0usize), (f64::INFINITY, 0usize));
    for axis in 0..3 {
        let (o, d) = (oo[axis], od[axis]);
        if d == 0.0 {
            if o.abs() > 1.0 {
                return None;
            }
            continue;
        }
        let (a, b) = ((-1.0 - o) / d, (1.0 - o) / d);
        let (lo, hi) = if a < b { (a, b) } else { (b, a) };
        if lo > near.0 {
            near = (lo, axis);
        }
        if hi < far.0 {
            far = (hi, axis);
        }
    }
    if near.0 > far.0 {
        return None;
    }
    let (t, axis) = [near, far]
        .into_iter()
        .find(|(t, _)| *t > t_min && *t < t_max)?;
    let mut n = DVec3::ZERO;
    n[axis] = (oo[axis] + od[axis] * t).signum();
    Some((t, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    struct Uniform(crate::render::sampling::Rng);
    impl Uniform {
        fn range(&mut self, r: std::ops::Range<f64>) -> f64 {
            r.start + (r.end - r.start) * self.0.uniform()
        }
    }

    /// A transform from eight numbers in [-1, 1]: rotation about a
    /// direction, scale (uniform or not), translation in front of the eye.
    fn transform(v: &[f64], uniform: bool) -> DMat4 {
        let axis = DVec3::new(v[0], v[1], v[2] + 1.5).normalize();
        let s = 0.5 + v[4].abs();
        let scale = if uniform {
            DVec3::splat(s)
        } else {
            DVec3::new(s, 0.4 + v[5].abs(), 0.3 + v[6].abs())
        };
        DMat4::from_translation(DVec3::new(v[5] * 2.0, v[6] * 2.0, -5.0 + v[7] * 2.0))
            * DMat4::from_axis_angle(axis, v[3] * 3.0)
            * DMat4::from_scale(scale)
    }

    /// Spheres under similarity transforms and quads under any affine one
    /// are intersected in eye space: the same t, point, normal and facing
    /// as in object space, to rounding.
    #[test]
    fn eye_forms_match_object_space() {
        let mut rng = Uniform(crate::render::sampling::Rng::new(7, 1));
        let mut hits = 0;
        for case in 0..200 {
            let v: Vec<f64> = (0..8).map(|_| rng.range(-1.0..1.0)).collect();
            let (kind, uniform) = if case % 2 == 0 {
                (UnitShape::Sphere, true)
            } else {
                (UnitShape::Quad, false)
            };
            let eye = AnalyticShape::new(kind, 0, &transform(&v, uniform));
            assert!(!matches!(eye.eye, EyeForm::Object), "{kind:?}");
            let object = eye.clone().in_object_space();
            for k in 0..50 {
                let d = DVec3::new(rng.range(-0.6..0.6), rng.range(-0.6..0.6), -1.0);
                let o = if k % 5 == 0 {
                    DVec3::new(0.1, -0.2, -4.0)
                } else {
                    DVec3::ZERO
                };
                let (a, b) = (
                    eye.intersect(o, d, 1e-9, f64::INFINITY),
                    object.intersect(o, d, 1e-9, f64::INFINITY),
                );
                match (a, b) {
                    (Some(a), Some(b)) => {
                        hits += 1;
                        assert!((a.t - b.t).abs() <= 1e-12 * b.t, "{case} {k}");
                        assert!((a.point - b.point).length() <= 1e-12 * b.point.length());
                        assert!((a.normal - b.normal).length() <= 1e-9, "{case} {k}");
                        assert_eq!(a.front, b.front);
                    }
                    // Within rounding of an edge or a tangent either may hold.
                    (a, b) => assert_eq!(a.is_some(), b.is_some(), "{case} {k}"),
                }
            }
        }
        assert!(hits > 1000, "{hits}");
        // A non-uniformly scaled sphere stays in object space.
        let v = [0.3, 0.2, 0.1, 0.5, 0.4, 0.6, 0.2, 0.1];
        let ellipsoid = AnalyticShape::new(UnitShape::Sphere, 0, &transform(&v, false));
        assert!(matches!(ellipsoid.eye, EyeForm::Object));
    }

    /// A fan culls a shape only if none of its rays hits it: every kind,
    /// eye and object forms, perspective (one origin) and orthographic
    /// (one direction) fans, rays interpolated between the edges as a
    /// camera's row is.  And it does cull (most random pairs miss).
    #[test]
    fn fans_never_cull_a_hit() {
        let mut rng = Uniform(crate::render::sampling::Rng::new(7, 1));
        let (mut culled, mut hit) = (0, 0);
        for case in 0..3000 {
            let v: Vec<f64> = (0..8).map(|_| rng.range(-1.0..1.0)).collect();
            let kind = [UnitShape::Sphere, UnitShape::Quad, UnitShape::Cube][case % 3];
            let shape = AnalyticShape::new(kind, 0, &transform(&v, case % 2 == 0));
            let y = rng.range(-0.5..0.5);
            let (x0, x1) = (rng.range(-0.7..0.5), rng.range(0.0..0.2));
            let ortho = case % 4 == 3;
            let ray = |s: f64| {
                let x = x0 + s * x1;
                if ortho {
                    (
                        DVec3::new(x * 5.0, y * 5.0, 0.0),
                        DVec3::new(0.0, 0.0, -1.0),
                    )
                } else {
                    (DVec3::ZERO, DVec3::new(x, y, -1.0))
                }
            };
            let fan = Fan::new(ray(0.0), ray(1.0));
            let meets = shape.may_meet(&fan);
            culled += usize::from(!meets);
            for k in 0..=64 {
                let (o, d) = ray(k as f64 / 64.0);
                if shape.intersect(o, d, 1e-9, f64::INFINITY).is_some() {
                    hit += 1;
                    assert!(meets, "case {case} {kind:?}: ray {k} hits a culled shape");
                }
            }
        }
        assert!(culled > 1000 && hit > 10_000, "culled {culled}, hit {hit}");
    }
}

//! Scene geometry in eye space: triangle meshes (quads, boxes, OBJ files,
//! tessellated spheres) with a BVH, and exact spheres, quads and boxes (phong
//! shading); ray intersection.
//!
//! Facing follows OpenGL: a triangle is front-facing when its vertices are
//! counter-clockwise as seen, i.e. its winding normal points at the viewer;
//! a sphere's outside is its front.

use glam::{DMat3, DMat4, DVec3};

/// A triangle mesh in eye space with per-vertex normals (unit) and one
/// material.
#[derive(Debug, Clone)]
pub struct Mesh {
    pub positions: Vec<DVec3>,
    pub normals: Vec<DVec3>,
    pub triangles: Vec<[u32; 3]>,
    pub material: usize,
    bvh: Bvh,
}

/// An exact shape (phong shading: no tessellation needed): the unit
/// sphere, the quad [−1, 1]² in z = 0 or the cube [−1, 1]³ under `to_eye`,
/// intersected in its own space — or, where the shape stays simple in eye
/// space ([`EyeForm`]), there, with no transform per ray.
#[derive(Debug, Clone)]
pub struct Exact {
    kind: ExactKind,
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

/// Where a ray crosses an [`Exact`] shape: t, the normal (unnormalised)
/// and the point — in object space, or in eye space for an [`EyeForm`]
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
/// [`Exact::may_meet`] tells conservatively whether a shape can be hit by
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

/// Which unit shape an [`Exact`] is.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ExactKind {
    Sphere,
    Quad,
    Cube,
}

/// Where a ray hits.
#[derive(Debug, Clone, Copy)]
pub struct Hit {
    pub t: f64,
    pub point: DVec3,
    /// Shading normal (interpolated vertex normals, or the sphere's), unit.
    pub normal: DVec3,
    /// Whether the front face is seen.
    pub front: bool,
    pub material: usize,
    /// Mesh, triangle and barycentrics (of vertices 1 and 2), for meshes.
    pub triangle: Option<(usize, usize, f64, f64)>,
}

/// Object → eye transform of normals: the inverse transpose.
fn normal_matrix(m: &DMat4) -> DMat3 {
    DMat3::from_mat4(*m).inverse().transpose()
}

impl Mesh {
    /// A mesh from object-space data, moved to eye space by `to_eye`.
    pub fn new(
        positions: &[DVec3],
        normals: &[DVec3],
        triangles: Vec<[u32; 3]>,
        material: usize,
        to_eye: &DMat4,
    ) -> Mesh {
        let nm = normal_matrix(to_eye);
        let positions: Vec<DVec3> = positions
            .iter()
            .map(|p| to_eye.transform_point3(*p))
            .collect();
        let normals = normals
            .iter()
            .map(|n| (nm * *n).normalize_or_zero())
            .collect();
        let bvh = Bvh::build(&positions, &triangles);
        Mesh {
            positions,
            normals,
            triangles,
            material,
            bvh,
        }
    }

    /// The square [−1, 1]² in z = 0, normal +z (counter-clockwise from +z).
    pub fn quad(material: usize, to_eye: &DMat4) -> Mesh {
        let p = [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)]
            .map(|(x, y)| DVec3::new(x, y, 0.0));
        // Both triangles end on vertex 3, so flat shading colours the quad
        // as one, as GL_QUADS does (its provoking vertex is the last).
        Mesh::new(
            &p,
            &[DVec3::Z; 4],
            vec![[0, 1, 3], [1, 2, 3]],
            material,
            to_eye,
        )
    }

    /// The cube [−1, 1]³: six quads with their face normals.
    pub fn cube(material: usize, to_eye: &DMat4) -> Mesh {
        let mut positions = Vec::new();
        let mut normals = Vec::new();
        let mut triangles = Vec::new();
        for axis in 0..3 {
            for sign in [-1.0, 1.0] {
                let n =
                    DVec3::from_array(std::array::from_fn(|i| if i == axis { sign } else { 0.0 }));
                // Two tangents with u × v = n, so the quad winds
                // counter-clockwise seen from outside.
                let u = DVec3::from_array(std::array::from_fn(|i| {
                    if i == (axis + 1) % 3 { 1.0 } else { 0.0 }
                }));
                let v = n.cross(u);
                let base = positions.len() as u32;
                for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
                    positions.push(n + u * a + v * b);
                    normals.push(n);
                }
                triangles.push([base, base + 1, base + 3]);
                triangles.push([base + 1, base + 2, base + 3]);
            }
        }
        Mesh::new(&positions, &normals, triangles, material, to_eye)
    }

    /// The unit sphere tessellated as gluSphere does: `slices` around z,
    /// `stacks` from +z to −z, normals radial.
    pub fn sphere(slices: u32, stacks: u32, material: usize, to_eye: &DMat4) -> Mesh {
        let mut positions = Vec::new();
        for j in 0..=stacks {
            let rho = std::f64::consts::PI * j as f64 / stacks as f64;
            for i in 0..=slices {
                let theta = 2.0 * std::f64::consts::PI * i as f64 / slices as f64;
                positions.push(DVec3::new(
                    -theta.sin() * rho.sin(),
                    theta.cos() * rho.sin(),
                    rho.cos(),
                ));
            }
        }
        let row = slices + 1;
        let mut triangles = Vec::new();
        for j in 0..stacks {
            for i in 0..slices {
                let (a, b) = (j * row + i, (j + 1) * row + i);
                // Counter-clockwise seen from outside, no slivers at the
                // poles; both triangles of a quad end on the same vertex,
                // so flat shading (the last vertex provokes) colours the
                // quad as one, as gluSphere's quad strips do.
                if j + 1 < stacks {
                    triangles.push([a, b, b + 1]);
                }
                if j > 0 {
                    triangles.push([a + 1, a, b + 1]);
                }
            }
        }
        let normals = positions.clone();
        Mesh::new(&positions, &normals, triangles, material, to_eye)
    }

    /// The winding (geometric) normal of triangle `i`, unnormalised.
    pub fn face_normal(&self, i: usize) -> DVec3 {
        let [a, b, c] = self.triangles[i].map(|v| self.positions[v as usize]);
        (b - a).cross(c - a)
    }

    /// Nearest hit with t in (t_min, t_max).
    pub fn intersect(
        &self,
        mesh_id: usize,
        o: DVec3,
        d: DVec3,
        t_min: f64,
        t_max: f64,
    ) -> Option<Hit> {
        let (t, ti, u, v) = self.traverse(o, d, t_min, t_max, false)?;
        let [i0, i1, i2] = self.triangles[ti].map(|v| v as usize);
        let n = (self.normals[i0] * (1.0 - u - v) + self.normals[i1] * u + self.normals[i2] * v)
            .normalize_or_zero();
        Some(Hit {
            t,
            point: o + d * t,
            normal: n,
            front: self.face_normal(ti).dot(d) < 0.0,
            material: self.material,
            triangle: Some((mesh_id, ti, u, v)),
        })
    }

    /// Whether anything lies on the ray with t in (t_min, t_max): a shadow
    /// ray stops at its first hit, not the nearest.
    pub fn occludes(&self, o: DVec3, d: DVec3, t_min: f64, t_max: f64) -> bool {
        self.traverse(o, d, t_min, t_max, true).is_some()
    }

    /// The BVH walk: nearest (t, triangle, u, v), or with `any` the first
    /// found.
    fn traverse(
        &self,
        o: DVec3,
        d: DVec3,
        t_min: f64,
        t_max: f64,
        any: bool,
    ) -> Option<(f64, usize, f64, f64)> {
        let inv = d.recip();
        let mut best: Option<(f64, usize, f64, f64)> = None;
        let mut t_far = t_max;
        let mut stack = [0u32; 64];
        let mut top = 1;
        stack[0] = 0;
        while top > 0 {
            top -= 1;
            let node = &self.bvh.nodes[stack[top] as usize];
            if !node.slab(o, inv, t_min, t_far) {
                continue;
            }
            if node.count > 0 {
                let leaf = node.start as usize..(node.start + node.count) as usize;
                for (&ti, &[a, e1, e2]) in self.bvh.order[leaf.clone()]
                    .iter()
                    .zip(&self.bvh.edges[leaf])
                {
                    if let Some((t, u, v)) = moller_trumbore(o, d, a, e1, e2)
                        && t > t_min
                        && t < t_far
                    {
                        t_far = t;
                        best = Some((t, ti as usize, u, v));
                        if any {
                            return best;
                        }
                    }
                }
            } else if top + 2 <= stack.len() {
                stack[top] = node.start;
                stack[top + 1] = node.start + 1;
                top += 2;
            }
        }
        best
    }
}

/// Ray–triangle (Möller–Trumbore) for the triangle a, a + e1, a + e2:
/// (t, u, v) with the hit at a + u e1 + v e2.
fn moller_trumbore(o: DVec3, d: DVec3, a: DVec3, e1: DVec3, e2: DVec3) -> Option<(f64, f64, f64)> {
    let p = d.cross(e2);
    let det = e1.dot(p);
    if det.abs() < 1e-300 {
        return None;
    }
    let inv = 1.0 / det;
    let s = o - a;
    // A hair of slack on the edges, so rays don't slip between triangles
    // that share one (rounding puts the point just outside both).
    const SLACK: f64 = 1e-9;
    let u = s.dot(p) * inv;
    if !(-SLACK..=1.0 + SLACK).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = d.dot(q) * inv;
    if v < -SLACK || u + v > 1.0 + SLACK {
        return None;
    }
    Some((e2.dot(q) * inv, u, v))
}

impl Exact {
    /// The unit shape `kind` under `to_eye` (centre, size and transform
    /// folded in).
    pub fn new(kind: ExactKind, material: usize, to_eye: &DMat4) -> Exact {
        let m = DMat3::from_mat4(*to_eye);
        // |M p| ≤ σ_max |p| over the unit shape (|p| ≤ 1, √2, √3; the quad
        // spans only x and y, so only those columns count).  σ_max² is the
        // largest eigenvalue of MᵀM, bounded above by Gershgorin's row sums:
        // exact for rotations with uniform scale (a sphere's bound is then
        // the sphere itself), and never below σ_max (the Frobenius norm,
        // the simpler bound, is √3 too large for a sphere).
        let columns = [m.x_axis, m.y_axis, m.z_axis];
        let spans = match kind {
            ExactKind::Quad => 2,
            ExactKind::Sphere | ExactKind::Cube => 3,
        };
        let sigma2 = (0..spans)
            .map(|i| {
                (0..spans)
                    .map(|j| columns[i].dot(columns[j]).abs())
                    .sum::<f64>()
            })
            .fold(0.0, f64::max);
        let reach = match kind {
            ExactKind::Sphere => 1.0,
            ExactKind::Quad => std::f64::consts::SQRT_2,
            ExactKind::Cube => 3f64.sqrt(),
        };
        // A hair of slack keeps rounding from culling a grazing hit.
        let r = sigma2.sqrt() * reach * (1.0 + 1e-9);
        let centre = to_eye.transform_point3(DVec3::ZERO);
        // The normal matrix (M⁻¹)ᵀ: its columns are the rows of M⁻¹.
        let normal_to_eye = normal_matrix(to_eye);
        let eye = match kind {
            ExactKind::Sphere if is_similarity(&m) => EyeForm::Sphere {
                centre,
                radius2: m.x_axis.length_squared(),
                radius: m.x_axis.length(),
            },
            ExactKind::Quad if normal_to_eye.is_finite() => EyeForm::Quad {
                centre,
                du: normal_to_eye.x_axis,
                dv: normal_to_eye.y_axis,
                dn: normal_to_eye.z_axis,
                normal: normal_to_eye.z_axis.normalize_or_zero(),
            },
            _ => EyeForm::Object,
        };
        Exact {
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
            (ExactKind::Sphere, EyeForm::Sphere { radius, .. }) => radius,
            (ExactKind::Sphere, _) => (m.transpose() * n).length(),
            (ExactKind::Quad, _) => n.dot(m.x_axis).abs() + n.dot(m.y_axis).abs(),
            (ExactKind::Cube, _) => {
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
    fn in_object_space(mut self) -> Exact {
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
            ExactKind::Sphere => {
                let t = sphere_root(
                    od.length_squared(),
                    oo.dot(od),
                    oo.length_squared() - 1.0,
                    t_min,
                    t_max,
                )?;
                (t, oo + od * t)
            }
            ExactKind::Quad => {
                let t = -oo.z / od.z;
                let p = oo + od * t;
                if !(t > t_min && t < t_max && p.x.abs() <= 1.0 && p.y.abs() <= 1.0) {
                    return None;
                }
                (t, DVec3::Z)
            }
            ExactKind::Cube => unit_cube(oo, od, t_min, t_max)?,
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

#[derive(Debug, Clone, Copy)]
struct Node {
    lo: DVec3,
    hi: DVec3,
    /// Leaf: first index into `order` and count > 0; inner: children at
    /// `start`, `start + 1`, count 0.
    start: u32,
    count: u32,
}

impl Node {
    #[inline]
    fn slab(&self, o: DVec3, inv: DVec3, t_min: f64, t_max: f64) -> bool {
        let t0 = (self.lo - o) * inv;
        let t1 = (self.hi - o) * inv;
        let near = t0.min(t1).max_element().max(t_min);
        let far = t0.max(t1).min_element().min(t_max);
        near <= far
    }
}

/// A bounding-volume hierarchy over a mesh's triangles: median split on
/// the widest axis of the centroids, leaves of ≤ 4 triangles.
#[derive(Debug, Clone, Default)]
struct Bvh {
    nodes: Vec<Node>,
    order: Vec<u32>,
    /// Per entry of `order`: the triangle's first vertex and its two edges,
    /// stored in leaf order so a leaf's tests read memory in sequence.
    edges: Vec<[DVec3; 3]>,
}

impl Bvh {
    fn build(positions: &[DVec3], triangles: &[[u32; 3]]) -> Bvh {
        let mut order: Vec<u32> = (0..triangles.len() as u32).collect();
        let bounds = |t: &[u32; 3]| {
            let p = t.map(|v| positions[v as usize]);
            (p[0].min(p[1]).min(p[2]), p[0].max(p[1]).max(p[2]))
        };
        let centroid = |t: &[u32; 3]| {
            let (lo, hi) = bounds(t);
            (lo + hi) * 0.5
        };
        let mut nodes = vec![Node {
            lo: DVec3::ZERO,
            hi: DVec3::ZERO,
            start: 0,
            count: triangles.len() as u32,
        }];
        // (node index, range in `order`)
        let mut work = vec![(0usize, 0usize, triangles.len())];
        while let Some((ni, start, end)) = work.pop() {
            let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
            let (mut clo, mut chi) = (lo, hi);
            for &ti in &order[start..end] {
                let (a, b) = bounds(&triangles[ti as usize]);
                lo = lo.min(a);
                hi = hi.max(b);
                let c = centroid(&triangles[ti as usize]);
                clo = clo.min(c);
                chi = chi.max(c);
            }
            nodes[ni].lo = lo;
            nodes[ni].hi = hi;
            // Depth stays ≤ 64 (the traversal stack): log2 of any mesh
            // this renderer takes is far below that.
            if end - start <= 4 {
                nodes[ni].start = start as u32;
                nodes[ni].count = (end - start) as u32;
                continue;
            }
            let ext = chi - clo;
            let axis = if ext.x >= ext.y && ext.x >= ext.z {
                0
            } else if ext.y >= ext.z {
                1
            } else {
                2
            };
            let mid = (start + end) / 2;
            order[start..end].select_nth_unstable_by(mid - start, |&a, &b| {
                centroid(&triangles[a as usize])[axis]
                    .total_cmp(&centroid(&triangles[b as usize])[axis])
            });
            let left = nodes.len();
            let empty = Node {
                lo: DVec3::ZERO,
                hi: DVec3::ZERO,
                start: 0,
                count: 0,
            };
            nodes.push(empty);
            nodes.push(empty);
            nodes[ni].start = left as u32;
            nodes[ni].count = 0;
            work.push((left, start, mid));
            work.push((left + 1, mid, end));
        }
        if triangles.is_empty() {
            nodes[0].lo = DVec3::splat(f64::INFINITY);
            nodes[0].hi = DVec3::splat(f64::NEG_INFINITY);
        }
        let edges = order
            .iter()
            .map(|&ti| {
                let [a, b, c] = triangles[ti as usize].map(|v| positions[v as usize]);
                [a, b - a, c - a]
            })
            .collect();
        Bvh {
            nodes,
            order,
            edges,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_and_tessellated_spheres_agree_at_the_centre() {
        let to_eye = DMat4::from_translation(DVec3::new(0.0, 0.0, -5.0));
        let s = Exact::new(ExactKind::Sphere, 0, &to_eye);
        let m = Mesh::sphere(64, 32, 0, &to_eye);
        let (o, d) = (DVec3::ZERO, DVec3::new(0.0, 0.0, -1.0));
        let a = s.intersect(o, d, 0.0, f64::INFINITY).unwrap();
        let b = m.intersect(0, o, d, 0.0, f64::INFINITY).unwrap();
        assert!((a.t - 4.0).abs() < 1e-12 && (b.t - 4.0).abs() < 1e-2);
        assert!(a.front && b.front);
        assert!((a.normal - DVec3::Z).length() < 1e-12);
        // From inside: the back face.
        let c = s
            .intersect(DVec3::new(0.0, 0.0, -5.0), d, 0.0, f64::INFINITY)
            .unwrap();
        assert!(!c.front);
    }

    /// Exact quads and cubes hit where their meshes do, with the same
    /// normals and facing, under a rotated, scaled, moved transform.
    #[test]
    fn exact_quads_and_cubes_match_their_meshes() {
        let to_eye = DMat4::from_translation(DVec3::new(0.3, -0.2, -6.0))
            * DMat4::from_axis_angle(DVec3::new(1.0, 2.0, 0.5).normalize(), 0.7)
            * DMat4::from_scale(DVec3::new(1.5, 0.7, 1.1));
        for (kind, mesh) in [
            (ExactKind::Quad, Mesh::quad(0, &to_eye)),
            (ExactKind::Cube, Mesh::cube(0, &to_eye)),
        ] {
            let exact = Exact::new(kind, 0, &to_eye);
            let mut hits = 0;
            for i in 0..41 {
                for j in 0..41 {
                    let d = DVec3::new(i as f64 / 20.0 - 1.0, j as f64 / 20.0 - 1.0, -3.0);
                    for o in [DVec3::ZERO, DVec3::new(0.3, -0.2, -6.0)] {
                        let a = exact.intersect(o, d, 1e-9, f64::INFINITY);
                        let b = mesh.intersect(0, o, d, 1e-9, f64::INFINITY);
                        // Rays within rounding of an edge may go either way.
                        if let (Some(a), Some(b)) = (a, b) {
                            hits += 1;
                            assert!((a.t - b.t).abs() < 1e-9 * b.t, "{kind:?} {i} {j}");
                            assert!((a.normal - b.normal).length() < 1e-9, "{kind:?} {i} {j}");
                            assert_eq!(a.front, b.front, "{kind:?} {i} {j}");
                        } else {
                            assert_eq!(a.is_some(), b.is_some(), "{kind:?} {i} {j} {o}");
                        }
                    }
                }
            }
            assert!(hits > 200, "{kind:?}: {hits}");
        }
    }

    #[test]
    fn sphere_faces_wind_outwards() {
        let m = Mesh::sphere(12, 6, 0, &DMat4::IDENTITY);
        for i in 0..m.triangles.len() {
            let [a, b, c] = m.triangles[i].map(|v| m.positions[v as usize]);
            let n = m.face_normal(i);
            assert!(n.length() > 1e-9, "degenerate triangle {i}");
            assert!(n.dot((a + b + c) / 3.0) > 0.0, "triangle {i}");
        }
    }

    #[test]
    fn cube_faces_wind_outwards() {
        let m = Mesh::cube(0, &DMat4::IDENTITY);
        for i in 0..m.triangles.len() {
            let [a, b, c] = m.triangles[i].map(|v| m.positions[v as usize]);
            let centre = (a + b + c) / 3.0;
            assert!(m.face_normal(i).dot(centre) > 0.0, "triangle {i}");
        }
        let hit = m
            .intersect(
                0,
                DVec3::new(0.3, 0.2, 5.0),
                DVec3::new(0.0, 0.0, -1.0),
                0.0,
                f64::INFINITY,
            )
            .unwrap();
        assert!((hit.t - 4.0).abs() < 1e-12 && hit.front);
    }

    struct Uniform(crate::render::whitted::Rng);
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
        let mut rng = Uniform(crate::render::whitted::Rng::new(7, 1));
        let mut hits = 0;
        for case in 0..200 {
            let v: Vec<f64> = (0..8).map(|_| rng.range(-1.0..1.0)).collect();
            let (kind, uniform) = if case % 2 == 0 {
                (ExactKind::Sphere, true)
            } else {
                (ExactKind::Quad, false)
            };
            let eye = Exact::new(kind, 0, &transform(&v, uniform));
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
        let ellipsoid = Exact::new(ExactKind::Sphere, 0, &transform(&v, false));
        assert!(matches!(ellipsoid.eye, EyeForm::Object));
    }

    /// A fan culls a shape only if none of its rays hits it: every kind,
    /// eye and object forms, perspective (one origin) and orthographic
    /// (one direction) fans, rays interpolated between the edges as a
    /// camera's row is.  And it does cull (most random pairs miss).
    #[test]
    fn fans_never_cull_a_hit() {
        let mut rng = Uniform(crate::render::whitted::Rng::new(7, 1));
        let (mut culled, mut hit) = (0, 0);
        for case in 0..3000 {
            let v: Vec<f64> = (0..8).map(|_| rng.range(-1.0..1.0)).collect();
            let kind = [ExactKind::Sphere, ExactKind::Quad, ExactKind::Cube][case % 3];
            let shape = Exact::new(kind, 0, &transform(&v, case % 2 == 0));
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

//! Triangle meshes in eye space: quads, boxes, tessellated spheres and OBJ
//! data, intersected through their BVH (Möller–Trumbore per triangle).

use glam::{DMat4, DVec3};

use super::bvh::Bvh;
use super::{Hit, normal_matrix};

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

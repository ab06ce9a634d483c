//! Scene geometry in eye space: triangle meshes (quads, boxes, OBJ files,
//! tessellated spheres; `mesh`) with a BVH (`bvh`), and analytic spheres,
//! quads and boxes intersected exactly (phong shading; `analytic`, with the
//! fans of rays that cull them); ray intersection.
//!
//! Facing follows OpenGL: a triangle is front-facing when its vertices are
//! counter-clockwise as seen, i.e. its winding normal points at the viewer;
//! a sphere's outside is its front.

mod analytic;
mod bvh;
mod mesh;

use glam::{DMat3, DMat4, DVec3};

pub use analytic::{AnalyticShape, Crossing, Fan, UnitShape};
pub use mesh::Mesh;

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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_and_tessellated_spheres_agree_at_the_centre() {
        let to_eye = DMat4::from_translation(DVec3::new(0.0, 0.0, -5.0));
        let s = AnalyticShape::new(UnitShape::Sphere, 0, &to_eye);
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
            (UnitShape::Quad, Mesh::quad(0, &to_eye)),
            (UnitShape::Cube, Mesh::cube(0, &to_eye)),
        ] {
            let exact = AnalyticShape::new(kind, 0, &to_eye);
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
}

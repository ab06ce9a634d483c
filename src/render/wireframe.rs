//! `wireframe` shading: mesh edges drawn as lines, as glPolygonMode(GL_LINE).

use super::camera::Camera;
use super::geometry::Mesh;

/// Every mesh edge as a 1-pixel line (DDA), colours and depth interpolated
/// along it, nearest line wins; each edge in its triangle's colours (front
/// or back, as two-sided lighting picks for a GL_LINE polygon).  Edges are
/// clipped to the near and far planes in eye space, then to the viewport,
/// so no edge costs more than W + H steps.
pub(super) fn draw_wireframe(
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

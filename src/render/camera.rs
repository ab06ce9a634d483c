//! The camera: gluLookAt's view and gluPerspective's or glOrtho's
//! projection, as eye-space rays through pixel centres (and back: points to
//! pixels, for the wireframe).

use glam::{DMat4, DVec3, DVec4};

use super::geometry::Fan;
use super::scene::Scene;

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

pub(super) struct Camera {
    pub(super) view: DMat4,
    /// Perspective: (tan(fovy/2)·aspect, tan(fovy/2), near, far); ortho:
    /// l, r, b, t, near, far.
    projection: Projection,
    pub(super) width: u32,
    pub(super) height: u32,
}

pub(super) enum Projection {
    Perspective {
        right: f64,
        top: f64,
        near: f64,
        far: f64,
    },
    Ortho([f64; 6]),
}

impl Camera {
    /// The camera of a scene; an error if it gives no projection.
    pub(super) fn new(scene: &Scene) -> Result<Camera, String> {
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
            (None, None) => {
                return Err(
                    "camera: give one of `perspective` {fovy, near, far} and `ortho` [l, r, b, t, n, f]"
                        .into(),
                );
            }
        };
        Ok(Camera {
            view,
            projection,
            width: w,
            height: h,
        })
    }

    /// Eye-space ray through pixel (i, j)'s centre, and its t range (the
    /// near and far planes): x = l + (i + ½)(r − l)/W, y = t − (j + ½)(t − b)/H.
    pub(super) fn ray(&self, i: u32, j: u32) -> (DVec3, DVec3, f64, f64) {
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
    pub(super) fn fan(&self, i0: u32, i1: u32, j: u32) -> Fan {
        let edge = |i| {
            let (o, d, _, _) = self.ray(i, j);
            (o, d)
        };
        Fan::new(edge(i0), edge(i1))
    }

    /// The visible depths −z: [near, far].
    pub(super) fn depth_range(&self) -> (f64, f64) {
        match self.projection {
            Projection::Perspective { near, far, .. } => (near, far),
            Projection::Ortho([.., n, f]) => (n, f),
        }
    }

    /// Whether a triangle with winding normal `n` through eye-space point
    /// `p` faces the viewer (counter-clockwise on screen: GL's front).
    pub(super) fn faces_viewer(&self, n: DVec3, p: DVec3) -> bool {
        match self.projection {
            Projection::Perspective { .. } => n.dot(-p) > 0.0,
            Projection::Ortho(_) => n.z > 0.0,
        }
    }

    /// Pixel coordinates (continuous, pixel centres at +½) and depth of an
    /// eye-space point; None behind the near plane.
    pub(super) fn project(&self, p: DVec3) -> Option<(f64, f64, f64)> {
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

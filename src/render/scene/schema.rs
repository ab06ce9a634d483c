//! The scene's records, as the JSON gives them: every object a `*Spec`,
//! every field with OpenGL's name and default.

use glam::{DMat4, DVec3};
use serde::Deserialize;

use crate::render::dielectric::Ior;
use crate::render::lighting::Material;

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImageSpec {
    pub width: u32,
    pub height: u32,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CameraSpec {
    pub eye: [f64; 3],
    pub center: [f64; 3],
    #[serde(default = "default_up")]
    pub up: [f64; 3],
    #[serde(default)]
    pub perspective: Option<PerspectiveSpec>,
    /// [left, right, bottom, top, near, far] (glOrtho).
    #[serde(default)]
    pub ortho: Option<[f64; 6]>,
}

fn default_up() -> [f64; 3] {
    [0.0, 1.0, 0.0]
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PerspectiveSpec {
    /// Vertical field of view, degrees (gluPerspective).
    pub fovy: f64,
    pub near: f64,
    pub far: f64,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightModelSpec {
    #[serde(default = "scene_ambient")]
    pub ambient: ColourSpec,
    #[serde(default)]
    pub local_viewer: bool,
    #[serde(default)]
    pub two_sided: bool,
}

fn scene_ambient() -> ColourSpec {
    ColourSpec::Rgb([0.2; 3])
}

impl Default for LightModelSpec {
    fn default() -> Self {
        LightModelSpec {
            ambient: scene_ambient(),
            local_viewer: false,
            two_sided: false,
        }
    }
}

/// Eye (moves with the camera) or world (fixed in the scene).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Space {
    #[default]
    Eye,
    World,
}

/// A light; every field optional with GL_LIGHTi's default (LIGHT0 diffuse
/// and specular white, the others black).
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LightSpec {
    #[serde(default)]
    pub space: Space,
    pub position: Option<[f64; 4]>,
    pub ambient: Option<ColourSpec>,
    pub diffuse: Option<ColourSpec>,
    pub specular: Option<ColourSpec>,
    pub spot_direction: Option<[f64; 3]>,
    pub spot_exponent: Option<f64>,
    pub spot_cutoff: Option<f64>,
    pub constant_attenuation: Option<f64>,
    pub linear_attenuation: Option<f64>,
    pub quadratic_attenuation: Option<f64>,
}

/// A material; fields optional with OpenGL's defaults.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    pub ambient: Option<ColourSpec>,
    pub diffuse: Option<ColourSpec>,
    pub specular: Option<ColourSpec>,
    pub emission: Option<ColourSpec>,
    pub shininess: Option<f64>,
    /// A perfect mirror's reflectance (a reflectance colour), added to the
    /// local lighting by a reflected ray (Whitted 1980).  Phong shading.
    pub mirror: Option<ColourSpec>,
    /// A dielectric: the index of refraction (a number, `"BK7"`, `"SF11"`,
    /// `{"cauchy": [A, B(, C)]}` with λ in µm, or `{"sellmeier": {"b":
    /// [B1, B2, B3], "c": [C1, C2, C3]}}` with C in µm²).  Rays split by
    /// Fresnel's equations into a reflected and a refracted one, per
    /// wavelength in spectral mode (dispersion).  Phong shading.
    pub ior: Option<IorSpec>,
    /// A dielectric's colour: transmittance applied as light enters it
    /// (default 1: clear).
    pub transmission: Option<ColourSpec>,
    /// The back face's material under two-sided lighting (default: the
    /// front's).
    pub back: Option<Box<MaterialSpec>>,
}

/// `materials.*.ior`, see [`MaterialSpec::ior`].
#[derive(Debug, Clone, PartialEq)]
pub struct IorSpec(pub Ior);

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Shape {
    Sphere,
    Quad,
    Box,
    Mesh,
}

/// translate · rotate · scale, applied to the shape's own coordinates.
#[derive(Debug, Clone, Copy, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransformSpec {
    pub translate: Option<[f64; 3]>,
    /// [angle in degrees, axis x, y, z] (glRotate).
    pub rotate: Option<[f64; 4]>,
    pub scale: Option<[f64; 3]>,
}

impl TransformSpec {
    pub fn matrix(&self) -> DMat4 {
        let t = self.translate.map_or(DMat4::IDENTITY, |t| {
            DMat4::from_translation(DVec3::from_array(t))
        });
        let r = self.rotate.map_or(DMat4::IDENTITY, |[a, x, y, z]| {
            DMat4::from_axis_angle(DVec3::new(x, y, z).normalize(), a.to_radians())
        });
        let s = self
            .scale
            .map_or(DMat4::IDENTITY, |s| DMat4::from_scale(DVec3::from_array(s)));
        t * r * s
    }
}

/// An object: a unit shape placed by `transform`.
///
/// * `sphere`: `center` (default origin), `radius` (1), tessellated with
///   `slices` × `stacks` (32 × 16) like gluSphere where shading needs
///   vertices; exact under phong.
/// * `quad`: the square [−1, 1]² in z = 0, normal +z.
/// * `box`: the cube [−1, 1]³.
///
/// Quads and boxes are triangles where shading needs vertices, exact
/// (the same surfaces) under phong.
/// * `mesh`: an OBJ `file` (relative to the scene file), its normals or
///   smooth ones computed.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ObjectSpec {
    pub shape: Shape,
    pub material: String,
    #[serde(default)]
    pub transform: TransformSpec,
    pub center: Option<[f64; 3]>,
    pub radius: Option<f64>,
    pub slices: Option<u32>,
    pub stacks: Option<u32>,
    pub file: Option<String>,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    #[default]
    Rgb,
    Spectral,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Shading {
    Wireframe,
    Flat,
    Gouraud,
    #[default]
    Phong,
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Upsampling {
    #[default]
    Jakob2019,
    Mallett2019,
    Smits1999,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RenderSpec {
    #[serde(default)]
    pub mode: Mode,
    #[serde(default)]
    pub shading: Shading,
    #[serde(default)]
    pub shadows: bool,
    /// Wavelengths of a spectral render: `"auto"` (default; see
    /// [`crate::render::plan::spectral_plan`]) or a number of equal bins
    /// over 380–780 nm, sampled at their centres.
    #[serde(default)]
    pub wavelengths: Wavelengths,
    #[serde(default)]
    pub upsampling: Upsampling,
    /// Spectral mode: fold each (material, light, term) product into XYZ
    /// once (exact: XYZ is linear in every spectral factor; equal to the
    /// per-wavelength sum to rounding); `false` runs the per-wavelength
    /// loop at every pixel.
    #[serde(default = "yes")]
    pub hoist: bool,
    /// Whitted recursion limit: reflected and refracted rays past this
    /// depth are dropped (default 8; 0 turns mirrors and glass off).
    #[serde(default = "default_depth")]
    pub max_depth: u32,
    /// Wavelength samples per pixel where dispersion splits a ray: `"auto"`
    /// (default: every bin followed, exact) or a number S of
    /// hero-wavelength samples, 4 wavelengths each (see
    /// [`crate::render::whitted`]).
    #[serde(default)]
    pub samples: Samples,
}

fn yes() -> bool {
    true
}

fn default_depth() -> u32 {
    8
}

/// `render.samples`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Samples {
    /// Every bin where a ray disperses: exact.
    #[default]
    Auto,
    /// This many hero-wavelength samples per pixel.
    Count(usize),
}

/// `render.wavelengths`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Wavelengths {
    /// The cheapest representation that is exact enough for the scene.
    #[default]
    Auto,
    /// This many bins.
    Count(usize),
}

impl Default for RenderSpec {
    fn default() -> Self {
        RenderSpec {
            mode: Mode::Rgb,
            shading: Shading::Phong,
            shadows: false,
            wavelengths: Wavelengths::Auto,
            upsampling: Upsampling::Jakob2019,
            hoist: true,
            max_depth: default_depth(),
            samples: Samples::Auto,
        }
    }
}

/// A colour as the scene gives it.
///
/// * `[r, g, b]`: linear sRGB; upsampled in spectral mode (a reflectance for
///   materials, an emission = RGB reflectance × D65 for lights).
/// * `{"illuminant": "D65", "scale": s}`, `{"blackbody": 3200, "scale": s}`:
///   an emission normalised to luminance Y = s (default 1; Y = 1 is the
///   white of RGB (1, 1, 1)).
/// * `{"csv": path, "column": name, "scale": s}`,
///   `{"wavelengths": [...], "values": [...], "scale": s}`: the spectrum as
///   given, times s.
#[derive(Debug, Clone, PartialEq)]
pub enum ColourSpec {
    Rgb([f64; 3]),
    Illuminant {
        name: String,
        scale: f64,
    },
    Blackbody {
        kelvin: f64,
        scale: f64,
    },
    Csv {
        path: String,
        column: Option<String>,
        scale: f64,
    },
    Sampled {
        wavelengths: Vec<f64>,
        values: Vec<f64>,
        scale: f64,
    },
}

/// OpenGL's default material colours as scene colours (for resolving
/// omitted fields).
pub fn default_material_colour(field: &str) -> ColourSpec {
    let m: Material<[f64; 3]> = Material::default();
    ColourSpec::Rgb(match field {
        "ambient" => m.ambient,
        "diffuse" => m.diffuse,
        "specular" => m.specular,
        _ => m.emission,
    })
}

//! The scene file: JSON (serde), OpenGL's names and defaults.
//!
//! Parsing reports the JSON path of a bad or unknown key
//! (`lights[2].spot_kutoff: unknown field …`, via serde_path_to_error);
//! [`Scene::validate`] then checks values with their paths
//! (`lights[2].spot_cutoff: 120 is outside [0, 90] ∪ {180}`).  The README
//! documents the format with examples.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use glam::{DMat4, DVec3};
use serde::Deserialize;
use serde::de::{self, Deserializer};
use serde_json::Value;

use super::dielectric::Ior;
use super::lighting::{MAX_LIGHTS, Material};

/// A scene error: the JSON path of the offending key and what is wrong.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{path}: {message}")]
pub struct SceneError {
    pub path: String,
    pub message: String,
}

fn err(path: impl Into<String>, message: impl Into<String>) -> SceneError {
    SceneError {
        path: path.into(),
        message: message.into(),
    }
}

/// Largest image side, pixels; and the largest pixel count (the frame
/// buffers take ~40 bytes a pixel: 16384² ≈ 10 GiB is the cap's order).
pub const MAX_IMAGE_SIDE: u32 = 16384;
pub const MAX_PIXELS: u64 = 16384 * 16384;

/// Most triangles a scene may tessellate to (spheres' 2 · slices · stacks,
/// quads, boxes, OBJ faces): ~1.5 GB of vertex data and BVH.
pub const MAX_TRIANGLES: u64 = 1 << 24;

/// Most wavelengths a spectral render takes.
pub const MAX_WAVELENGTHS: usize = 471;

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scene {
    pub image: ImageSize,
    pub camera: Camera,
    #[serde(default)]
    pub background: Option<ColourSpec>,
    #[serde(default)]
    pub light_model: LightModelSpec,
    #[serde(default)]
    pub lights: Vec<LightSpec>,
    #[serde(default)]
    pub materials: BTreeMap<String, MaterialSpec>,
    #[serde(default)]
    pub objects: Vec<ObjectSpec>,
    #[serde(default)]
    pub render: RenderSpec,
    /// Directory for relative paths (the scene file's); not in the JSON.
    #[serde(skip)]
    pub base_dir: PathBuf,
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImageSize {
    pub width: u32,
    pub height: u32,
}

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Camera {
    pub eye: [f64; 3],
    pub center: [f64; 3],
    #[serde(default = "default_up")]
    pub up: [f64; 3],
    #[serde(default)]
    pub perspective: Option<Perspective>,
    /// [left, right, bottom, top, near, far] (glOrtho).
    #[serde(default)]
    pub ortho: Option<[f64; 6]>,
}

fn default_up() -> [f64; 3] {
    [0.0, 1.0, 0.0]
}

#[derive(Debug, Clone, Copy, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Perspective {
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

/// A walk over JSON that fails on a key given twice in one object, naming
/// its path (`lights[0].diffuse`).
struct UniqueKeys(String);

impl<'de> de::DeserializeSeed<'de> for UniqueKeys {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> de::Visitor<'de> for UniqueKeys {
    type Value = ();
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("JSON")
    }
    fn visit_bool<E>(self, _: bool) -> Result<(), E> {
        Ok(())
    }
    fn visit_i64<E>(self, _: i64) -> Result<(), E> {
        Ok(())
    }
    fn visit_u64<E>(self, _: u64) -> Result<(), E> {
        Ok(())
    }
    fn visit_f64<E>(self, _: f64) -> Result<(), E> {
        Ok(())
    }
    fn visit_str<E>(self, _: &str) -> Result<(), E> {
        Ok(())
    }
    fn visit_unit<E>(self) -> Result<(), E> {
        Ok(())
    }
    fn visit_seq<A: de::SeqAccess<'de>>(self, mut a: A) -> Result<(), A::Error> {
        let mut i = 0;
        while a
            .next_element_seed(UniqueKeys(format!("{}[{i}]", self.0)))?
            .is_some()
        {
            i += 1;
        }
        Ok(())
    }
    fn visit_map<A: de::MapAccess<'de>>(self, mut a: A) -> Result<(), A::Error> {
        let mut seen = std::collections::HashSet::new();
        while let Some(k) = a.next_key::<String>()? {
            let path = if self.0.is_empty() {
                k.clone()
            } else {
                format!("{}.{k}", self.0)
            };
            if !seen.insert(k) {
                return Err(de::Error::custom(format!("{path}: the key is given twice")));
            }
            a.next_value_seed(UniqueKeys(path))?;
        }
        Ok(())
    }
}

/// `materials.*.ior`, see [`MaterialSpec::ior`].
#[derive(Debug, Clone, PartialEq)]
pub struct IorSpec(pub Ior);

impl<'de> Deserialize<'de> for IorSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Value::deserialize(d)?;
        IorSpec::from_value(&v)
            .map(IorSpec)
            .map_err(de::Error::custom)
    }
}

impl IorSpec {
    fn from_value(v: &Value) -> Result<Ior, String> {
        let bad = || {
            format!(
                "expected an index of refraction: a number, \"BK7\", \"SF11\", \
                 {{\"cauchy\": [A, B, C]}} or {{\"sellmeier\": {{\"b\": [3 numbers], \"c\": [3 numbers]}}}}; got {v}"
            )
        };
        let numbers = |v: &Value, n: std::ops::RangeInclusive<usize>| -> Result<Vec<f64>, String> {
            let a = v.as_array().ok_or_else(bad)?;
            if !n.contains(&a.len()) {
                return Err(bad());
            }
            a.iter().map(|x| x.as_f64().ok_or_else(bad)).collect()
        };
        if let Some(n) = v.as_f64() {
            return Ok(Ior::Constant(n));
        }
        if let Some(name) = v.as_str() {
            return Ior::named(name).ok_or_else(|| {
                format!("unknown glass {name:?}; built-in: \"BK7\", \"SF11\", \"N-SF11\"")
            });
        }
        let obj = v.as_object().filter(|o| o.len() == 1).ok_or_else(bad)?;
        if let Some(c) = obj.get("cauchy") {
            let c = numbers(c, 2..=3)?;
            return Ok(Ior::Cauchy {
                a: c[0],
                b: c[1],
                c: c.get(2).copied().unwrap_or(0.0),
            });
        }
        let s = obj
            .get("sellmeier")
            .and_then(Value::as_object)
            .ok_or_else(bad)?;
        if s.len() != 2 {
            return Err(bad());
        }
        let get = |k: &str| -> Result<[f64; 3], String> {
            let v = numbers(s.get(k).ok_or_else(bad)?, 3..=3)?;
            Ok([v[0], v[1], v[2]])
        };
        Ok(Ior::Sellmeier {
            b: get("b")?,
            c: get("c")?,
        })
    }
}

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
pub struct Transform {
    pub translate: Option<[f64; 3]>,
    /// [angle in degrees, axis x, y, z] (glRotate).
    pub rotate: Option<[f64; 4]>,
    pub scale: Option<[f64; 3]>,
}

impl Transform {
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
    pub transform: Transform,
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
    /// [`crate::render::pipeline::spectral_plan`]) or a number of equal bins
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

/// Deepest recursion `render.max_depth` may ask for.
pub const MAX_DEPTH: u32 = 32;

/// Most hero-wavelength samples `render.samples` may ask for.
pub const MAX_SAMPLES: usize = 1024;

/// `render.samples`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Samples {
    /// Every bin where a ray disperses: exact.
    #[default]
    Auto,
    /// This many hero-wavelength samples per pixel.
    Count(usize),
}

impl<'de> Deserialize<'de> for Samples {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Value::deserialize(d)?;
        if v.as_str() == Some("auto") {
            return Ok(Samples::Auto);
        }
        match v.as_u64() {
            Some(n) => Ok(Samples::Count(n.min(usize::MAX as u64) as usize)),
            None => Err(de::Error::custom(format!(
                "expected \"auto\" or a whole number of samples (1–{MAX_SAMPLES}); got {v}"
            ))),
        }
    }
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

impl<'de> Deserialize<'de> for Wavelengths {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Value::deserialize(d)?;
        if v.as_str() == Some("auto") {
            return Ok(Wavelengths::Auto);
        }
        match v.as_u64() {
            Some(n) => Ok(Wavelengths::Count(n.min(usize::MAX as u64) as usize)),
            None => Err(de::Error::custom(format!(
                "expected \"auto\" or a whole number of wavelengths (1–{MAX_WAVELENGTHS}); got {v}"
            ))),
        }
    }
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

const COLOUR_FORMS: &str = "[r, g, b], {\"illuminant\": NAME, \"scale\": s}, \
     {\"blackbody\": KELVIN, \"scale\": s}, {\"csv\": PATH, \"column\": NAME}, \
     or {\"wavelengths\": [...], \"values\": [...]}";

impl<'de> Deserialize<'de> for ColourSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Value::deserialize(d)?;
        ColourSpec::from_value(&v).map_err(de::Error::custom)
    }
}

impl ColourSpec {
    fn from_value(v: &Value) -> Result<Self, String> {
        let bad = || format!("expected a colour: {COLOUR_FORMS}; got {v}");
        let num = |v: &Value| v.as_f64().ok_or_else(bad);
        if let Some(a) = v.as_array() {
            if a.len() != 3 {
                return Err(bad());
            }
            return Ok(ColourSpec::Rgb([num(&a[0])?, num(&a[1])?, num(&a[2])?]));
        }
        let obj = v.as_object().ok_or_else(bad)?;
        let scale = match obj.get("scale") {
            Some(s) => num(s)?,
            None => 1.0,
        };
        let allowed: &[&str] = if obj.contains_key("illuminant") {
            &["illuminant", "scale"]
        } else if obj.contains_key("blackbody") {
            &["blackbody", "scale"]
        } else if obj.contains_key("csv") {
            &["csv", "column", "scale"]
        } else if obj.contains_key("wavelengths") {
            &["wavelengths", "values", "scale"]
        } else {
            return Err(bad());
        };
        if let Some(k) = obj.keys().find(|k| !allowed.contains(&k.as_str())) {
            return Err(format!(
                "unknown field `{k}` in a colour; expected one of {allowed:?}"
            ));
        }
        let text = |k: &str| {
            obj.get(k)
                .and_then(Value::as_str)
                .map(str::to_owned)
                .ok_or_else(|| format!("`{k}` must be a string"))
        };
        let list = |k: &str| -> Result<Vec<f64>, String> {
            obj.get(k)
                .and_then(Value::as_array)
                .ok_or_else(|| format!("`{k}` must be an array of numbers"))?
                .iter()
                .map(|x| {
                    x.as_f64()
                        .ok_or_else(|| format!("`{k}`: {x} is not a number"))
                })
                .collect()
        };
        Ok(match allowed[0] {
            "illuminant" => ColourSpec::Illuminant {
                name: text("illuminant")?,
                scale,
            },
            "blackbody" => ColourSpec::Blackbody {
                kelvin: num(&obj["blackbody"])?,
                scale,
            },
            "csv" => ColourSpec::Csv {
                path: text("csv")?,
                column: obj.get("column").map(|_| text("column")).transpose()?,
                scale,
            },
            _ => ColourSpec::Sampled {
                wavelengths: list("wavelengths")?,
                values: list("values")?,
                scale,
            },
        })
    }

    fn validate(&self, path: &str) -> Result<(), SceneError> {
        let finite = |v: f64, what: &str| {
            if v.is_finite() {
                Ok(())
            } else {
                Err(err(
                    format!("{path}{what}"),
                    format!("{v} is not a finite number"),
                ))
            }
        };
        match self {
            ColourSpec::Rgb(c) => {
                for (i, v) in c.iter().enumerate() {
                    finite(*v, &format!("[{i}]"))?;
                }
            }
            ColourSpec::Illuminant { scale, .. } | ColourSpec::Csv { scale, .. } => {
                finite(*scale, ".scale")?;
            }
            ColourSpec::Blackbody { kelvin, scale } => {
                finite(*scale, ".scale")?;
                if !(kelvin.is_finite() && *kelvin > 0.0) {
                    return Err(err(
                        format!("{path}.blackbody"),
                        format!("{kelvin} K: a temperature must be finite and > 0"),
                    ));
                }
            }
            ColourSpec::Sampled {
                wavelengths,
                values,
                scale,
            } => {
                finite(*scale, ".scale")?;
                if wavelengths.len() != values.len() || wavelengths.len() < 2 {
                    return Err(err(
                        path,
                        format!(
                            "{} wavelengths and {} values: they must pair up, at least 2",
                            wavelengths.len(),
                            values.len()
                        ),
                    ));
                }
            }
        }
        Ok(())
    }
}

fn range(path: String, v: f64, ok: bool, expected: &str) -> Result<(), SceneError> {
    if ok && v.is_finite() {
        Ok(())
    } else {
        Err(err(path, format!("{v} is outside {expected}")))
    }
}

impl Scene {
    /// Parse JSON text; relative paths resolve against `base_dir`.
    pub fn from_json(text: &str, base_dir: &Path) -> Result<Scene, SceneError> {
        let value: Value =
            serde_json::from_str(text).map_err(|e| err("scene", format!("not valid JSON: {e}")))?;
        // serde_json keeps the last of two equal keys; a scene that says a
        // thing twice is refused instead of half ignored.
        let mut d = serde_json::Deserializer::from_str(text);
        de::DeserializeSeed::deserialize(UniqueKeys(String::new()), &mut d).map_err(|e| {
            let (line, column) = (e.line(), e.column());
            let message = e.to_string();
            let message = message
                .strip_suffix(&format!(" at line {line} column {column}"))
                .unwrap_or(&message);
            let (path, what) = message.split_once(": ").unwrap_or(("scene", message));
            err(path, format!("{what} (line {line}, column {column})"))
        })?;
        if !value.is_object() {
            return Err(err(
                "scene",
                "expected a JSON object {\"image\", \"camera\", \"lights\", \"materials\", \"objects\", \"render\"}",
            ));
        }
        let mut scene: Scene = serde_path_to_error::deserialize(value).map_err(|e| {
            let path = e.path().to_string();
            let message = e.into_inner().to_string();
            err(if path == "." { "scene".into() } else { path }, message)
        })?;
        scene.base_dir = base_dir.to_path_buf();
        scene.validate()?;
        Ok(scene)
    }

    /// Read and parse a scene file.
    pub fn from_file(path: &Path) -> Result<Scene, SceneError> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| err(path.display().to_string(), e.to_string()))?;
        let base = path.parent().unwrap_or(Path::new("."));
        Scene::from_json(&text, base)
    }

    /// Value checks, each error with its JSON path.
    pub fn validate(&self) -> Result<(), SceneError> {
        let ImageSize { width, height } = self.image;
        for (v, k) in [(width, "width"), (height, "height")] {
            if v == 0 || v > MAX_IMAGE_SIDE {
                return Err(err(
                    format!("image.{k}"),
                    format!("{v} is outside [1, {MAX_IMAGE_SIDE}] pixels"),
                ));
            }
        }
        if width as u64 * height as u64 > MAX_PIXELS {
            return Err(err("image", "more than 16384 × 16384 pixels"));
        }
        self.validate_camera()?;
        if let Some(b) = &self.background {
            b.validate("background")?;
        }
        self.light_model.ambient.validate("light_model.ambient")?;
        if self.lights.len() > MAX_LIGHTS {
            return Err(err(
                "lights",
                format!(
                    "{} lights: fixed-function GL has at most {MAX_LIGHTS}",
                    self.lights.len()
                ),
            ));
        }
        for (i, l) in self.lights.iter().enumerate() {
            let p = |k: &str| format!("lights[{i}].{k}");
            if let Some(e) = l.spot_exponent {
                range(
                    p("spot_exponent"),
                    e,
                    (0.0..=128.0).contains(&e),
                    "[0, 128]",
                )?;
            }
            if let Some(c) = l.spot_cutoff {
                let ok = (0.0..=90.0).contains(&c) || c == 180.0;
                range(p("spot_cutoff"), c, ok, "[0, 90] ∪ {180}")?;
            }
            for (k, v) in [
                ("constant_attenuation", l.constant_attenuation),
                ("linear_attenuation", l.linear_attenuation),
                ("quadratic_attenuation", l.quadratic_attenuation),
            ] {
                if let Some(v) = v {
                    range(p(k), v, v >= 0.0, "[0, ∞)")?;
                }
            }
            if let Some(pos) = l.position {
                for (j, v) in pos.iter().enumerate() {
                    range(p(&format!("position[{j}]")), *v, true, "finite numbers")?;
                }
            }
            if let Some(d) = l.spot_direction {
                for (j, v) in d.iter().enumerate() {
                    range(
                        p(&format!("spot_direction[{j}]")),
                        *v,
                        true,
                        "finite numbers",
                    )?;
                }
            }
            for (k, c) in [
                ("ambient", &l.ambient),
                ("diffuse", &l.diffuse),
                ("specular", &l.specular),
            ] {
                if let Some(c) = c {
                    c.validate(&p(k))?;
                }
            }
        }
        for (name, m) in &self.materials {
            validate_material(m, &format!("materials.{name}"))?;
            if let Some(b) = &m.back {
                validate_material(b, &format!("materials.{name}.back"))?;
                if b.back.is_some() {
                    return Err(err(
                        format!("materials.{name}.back.back"),
                        "a back material has no back of its own",
                    ));
                }
            }
        }
        let mut triangles = 0u64;
        for (i, o) in self.objects.iter().enumerate() {
            let p = |k: &str| format!("objects[{i}].{k}");
            triangles += match o.shape {
                Shape::Sphere => 2 * o.slices.unwrap_or(32) as u64 * o.stacks.unwrap_or(16) as u64,
                Shape::Quad => 2,
                Shape::Box => 12,
                Shape::Mesh => 0, // counted when the file is read
            };
            if triangles > MAX_TRIANGLES {
                return Err(err(
                    p("slices"),
                    format!("the scene would tessellate to more than {MAX_TRIANGLES} triangles"),
                ));
            }
            if !self.materials.contains_key(&o.material) {
                let known: Vec<_> = self.materials.keys().cloned().collect();
                return Err(err(
                    p("material"),
                    format!("'{}' is not in materials (known: {known:?})", o.material),
                ));
            }
            if let Some(r) = o.radius {
                range(p("radius"), r, r > 0.0, "(0, ∞)")?;
            }
            for (k, v) in [("slices", o.slices), ("stacks", o.stacks)] {
                if let Some(v) = v {
                    range(p(k), v as f64, (3..=4096).contains(&v), "[3, 4096]")?;
                }
            }
            if o.shape == Shape::Mesh && o.file.is_none() {
                return Err(err(p("file"), "a mesh needs an OBJ `file`"));
            }
            if o.shape != Shape::Mesh && o.file.is_some() {
                return Err(err(p("file"), "only a mesh takes a `file`"));
            }
            if o.shape != Shape::Sphere
                && (o.center.is_some() || o.radius.is_some() || o.slices.is_some())
            {
                return Err(err(
                    p("shape"),
                    "center / radius / slices / stacks are for spheres; place other shapes by `transform`",
                ));
            }
            let m = o.transform.matrix();
            if !(m.is_finite() && m.determinant().abs() > 1e-300) {
                return Err(err(p("transform"), "must be finite and invertible"));
            }
        }
        let r = &self.render;
        range(
            "render.max_depth".into(),
            r.max_depth as f64,
            r.max_depth <= MAX_DEPTH,
            &format!("[0, {MAX_DEPTH}]"),
        )?;
        if let Samples::Count(n) = r.samples {
            range(
                "render.samples".into(),
                n as f64,
                (1..=MAX_SAMPLES).contains(&n),
                &format!("[1, {MAX_SAMPLES}]"),
            )?;
        }
        if self.has_optics() && r.shading != Shading::Phong {
            return Err(err(
                "render.shading",
                "mirrors and glass (`mirror`, `ior`) are ray traced: they need shading \"phong\"",
            ));
        }
        if let Wavelengths::Count(w) = self.render.wavelengths
            && self.render.mode == Mode::Spectral
            && !(1..=MAX_WAVELENGTHS).contains(&w)
        {
            return Err(err(
                "render.wavelengths",
                format!("{w} is outside [1, {MAX_WAVELENGTHS}]"),
            ));
        }
        Ok(())
    }

    /// Whether any material has a mirror or is a dielectric (Whitted rays).
    pub fn has_optics(&self) -> bool {
        self.materials
            .values()
            .any(|m| m.mirror.is_some() || m.ior.is_some())
    }

    /// Whether any dielectric's index changes with wavelength.
    pub fn disperses(&self) -> bool {
        self.materials
            .values()
            .any(|m| m.ior.as_ref().is_some_and(|i| i.0.disperses()))
    }

    fn validate_camera(&self) -> Result<(), SceneError> {
        let c = &self.camera;
        for (k, v) in [("eye", c.eye), ("center", c.center), ("up", c.up)] {
            if !v.iter().all(|x| x.is_finite()) {
                return Err(err(format!("camera.{k}"), "must be finite numbers"));
            }
        }
        let (eye, center, up) = (
            DVec3::from_array(c.eye),
            DVec3::from_array(c.center),
            DVec3::from_array(c.up),
        );
        if (center - eye).length() == 0.0 || (center - eye).cross(up).length() == 0.0 {
            return Err(err(
                "camera",
                "eye, center and up must give a view direction not parallel to up",
            ));
        }
        match (&c.perspective, &c.ortho) {
            (Some(p), None) => {
                range(
                    "camera.perspective.fovy".into(),
                    p.fovy,
                    p.fovy > 0.0 && p.fovy < 180.0,
                    "(0, 180) degrees",
                )?;
                range(
                    "camera.perspective.near".into(),
                    p.near,
                    p.near > 0.0,
                    "(0, ∞)",
                )?;
                range(
                    "camera.perspective.far".into(),
                    p.far,
                    p.far > p.near,
                    "(near, ∞)",
                )?;
            }
            (None, Some([l, r, b, t, n, f])) => {
                if !(l != r && b != t && [l, r, b, t, n, f].iter().all(|v| v.is_finite())) {
                    return Err(err(
                        "camera.ortho",
                        "[left, right, bottom, top, near, far] must be finite with left ≠ right, bottom ≠ top",
                    ));
                }
                // glOrtho takes near > far, but then its depth test keeps
                // the farthest surface; a ray caster shows the nearest.
                if n >= f {
                    return Err(err(
                        "camera.ortho",
                        format!(
                            "near {n} must be < far {f} (glOrtho's reversed depth range is not supported)"
                        ),
                    ));
                }
            }
            _ => {
                return Err(err(
                    "camera",
                    "give exactly one of `perspective` {fovy, near, far} and `ortho` [l, r, b, t, n, f]",
                ));
            }
        }
        Ok(())
    }
}

fn validate_material(m: &MaterialSpec, path: &str) -> Result<(), SceneError> {
    if let Some(s) = m.shininess {
        range(
            format!("{path}.shininess"),
            s,
            (0.0..=128.0).contains(&s),
            "[0, 128]",
        )?;
    }
    for (k, c) in [
        ("ambient", &m.ambient),
        ("diffuse", &m.diffuse),
        ("specular", &m.specular),
        ("emission", &m.emission),
        ("mirror", &m.mirror),
        ("transmission", &m.transmission),
    ] {
        if let Some(c) = c {
            c.validate(&format!("{path}.{k}"))?;
        }
    }
    if let Some(IorSpec(ior)) = &m.ior {
        ior.validate()
            .map_err(|e| err(format!("{path}.ior"), e.to_string()))?;
    }
    if m.transmission.is_some() && m.ior.is_none() {
        return Err(err(
            format!("{path}.transmission"),
            "a transmission colour needs an `ior` (only dielectrics transmit)",
        ));
    }
    Ok(())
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

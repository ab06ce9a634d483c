//! The scene file: JSON (serde), OpenGL's names and defaults.
//!
//! Parsing reports the JSON path of a bad or unknown key
//! (`lights[2].spot_kutoff: unknown field …`, via serde_path_to_error);
//! [`Scene::validate`] then checks values with their paths
//! (`lights[2].spot_cutoff: 120 is outside [0, 90] ∪ {180}`).  `docs/scene.md`
//! documents the format with examples.
//!
//! The records (`schema`: every JSON object is a `*Spec`, the whole file a
//! [`Scene`]), the hand-written deserialisers of the values that take more
//! than one form (`deserialise`) and the value checks (`validate`).

mod deserialise;
mod schema;
mod validate;

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

use serde::Deserialize;
use serde::de::DeserializeSeed;
use serde_json::Value;

use deserialise::UniqueKeys;
pub use schema::{
    CameraSpec, ColourSpec, ImageSpec, IorSpec, LightModelSpec, LightSpec, MaterialSpec, Mode,
    ObjectSpec, PerspectiveSpec, RenderSpec, Samples, Shading, Shape, Space, TransformSpec,
    Upsampling, Wavelengths, default_material_colour,
};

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
    pub image: ImageSpec,
    pub camera: CameraSpec,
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

/// Deepest recursion `render.max_depth` may ask for.
pub const MAX_DEPTH: u32 = 32;

/// Most hero-wavelength samples `render.samples` may ask for.
pub const MAX_SAMPLES: usize = 1024;

impl Scene {
    /// Parse JSON text; relative paths resolve against `base_dir`.
    pub fn from_json(text: &str, base_dir: &Path) -> Result<Scene, SceneError> {
        let value: Value =
            serde_json::from_str(text).map_err(|e| err("scene", format!("not valid JSON: {e}")))?;
        // serde_json keeps the last of two equal keys; a scene that says a
        // thing twice is refused instead of half ignored.
        let mut d = serde_json::Deserializer::from_str(text);
        UniqueKeys(String::new()).deserialize(&mut d).map_err(|e| {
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
}

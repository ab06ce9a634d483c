//! The scene's value checks, each error with the JSON path of its value.

use glam::DVec3;

use super::{
    ColourSpec, ImageSpec, IorSpec, MAX_DEPTH, MAX_IMAGE_SIDE, MAX_PIXELS, MAX_SAMPLES,
    MAX_TRIANGLES, MAX_WAVELENGTHS, MaterialSpec, Mode, Samples, Scene, SceneError, Shading, Shape,
    Wavelengths, err,
};
use crate::render::lighting::MAX_LIGHTS;

impl ColourSpec {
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
    /// Value checks, each error with its JSON path.
    pub fn validate(&self) -> Result<(), SceneError> {
        let ImageSpec { width, height } = self.image;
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

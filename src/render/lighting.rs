//! The OpenGL 2.1 fixed-function lighting equation (spec §2.14.1), on any
//! number of channels: three for `rgb` mode, one per wavelength for
//! `spectral` mode.
//!
//! ```text
//! c = e_m + a_m·a_scene
//!     + Σ_i att_i · spot_i · [ a_m·a_i + (N⊙L_i)·d_m·d_i + f_i·(N⊙H_i)^s·s_m·s_i ]
//! ```
//!
//! with u⊙v = max(u·v, 0); L_i the unit vector from the point to light i
//! (the light's direction for w = 0); H_i = normalize(L_i + V) (Blinn),
//! V = (0, 0, 1) (infinite viewer) or normalize(−P) (local viewer);
//! f_i = 1 where N·L_i > 0, else 0; 0⁰ = 1;
//! att_i = 1 / (k_c + k_l·d + k_q·d²) for w ≠ 0, 1 for w = 0;
//! spot_i = (−L_i·D̂_i)^e where −L_i·D̂_i ≥ cos(cutoff), 0 outside the
//! cone, 1 for cutoff 180.  Everything is in eye space; products of colours
//! are per channel.  Two-sided lighting lights back faces with the back
//! material and −N.  In `rgb` mode fixed-function GL clamps each channel to
//! [0, 1] ([`clamp_rgb`]); `spectral` mode integrates the unclamped spectrum.
//!
//! The geometry (att · spot and the two dot products) does not depend on the
//! channel, so it is computed once per point and light ([`LightFactors`])
//! and the channel loop is a plain sum of products ([`shade`]) — the loop a
//! SIMD kernel or an exact XYZ hoisting replaces.
//!
//! Defaults are OpenGL's ([`Light::gl_default`], [`Material::default`],
//! [`LightModel::default`]); out-of-range parameters are errors, as
//! GL_INVALID_VALUE is ([`Light::validate`], [`Material::validate`]).

use glam::{DMat4, DVec3, DVec4};

use crate::error::{Error, Result};

/// Largest attenuation factor 1 / (k_c + k_l d + k_q d²) used: beyond it
/// (a light with k_c ≈ 0 at the point itself) the light would overflow
/// the sum instead of lighting it.
pub const MAX_ATTENUATION: f64 = 1e12;

/// At most this many lights (GL_MAX_LIGHTS in fixed-function GL).
pub const MAX_LIGHTS: usize = 8;

/// Where a light's position and spot direction are given.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum LightSpace {
    /// Eye coordinates: the light moves with the camera (set with an
    /// identity modelview).
    #[default]
    Eye,
    /// World coordinates: fixed in the scene, transformed by the view
    /// (modelview) matrix as glLightfv(GL_POSITION) does.
    World,
}

/// One light, its colours on the channels `C`.
#[derive(Debug, Clone, PartialEq)]
pub struct Light<C> {
    pub ambient: C,
    pub diffuse: C,
    pub specular: C,
    /// Homogeneous position (x, y, z, w); w = 0 is a directional light
    /// shining from direction (x, y, z).
    pub position: DVec4,
    pub spot_direction: DVec3,
    /// In [0, 128].
    pub spot_exponent: f64,
    /// Degrees, in [0, 90] or 180 (no spot).
    pub spot_cutoff: f64,
    /// k_c, k_l, k_q, each ≥ 0.
    pub attenuation: [f64; 3],
    pub space: LightSpace,
}

/// A material, its colours on the channels `C`.
#[derive(Debug, Clone, PartialEq)]
pub struct Material<C> {
    pub ambient: C,
    pub diffuse: C,
    pub specular: C,
    pub emission: C,
    /// Specular exponent s, in [0, 128].
    pub shininess: f64,
}

/// GL_LIGHT_MODEL_*: the scene ambient, local viewer and two-sided lighting.
#[derive(Debug, Clone, PartialEq)]
pub struct LightModel<C> {
    pub ambient: C,
    pub local_viewer: bool,
    pub two_sided: bool,
}

/// Which side of a surface is lit (two-sided lighting).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Face {
    Front,
    Back,
}

/// A colour on some channels: what the equation needs of it.
pub trait Channels: Clone {
    /// The same number of channels, all `v`.
    fn splat_like(&self, v: f64) -> Self;
    /// Number of channels.
    fn channels(&self) -> usize;
    /// Channel `i`.
    fn get(&self, i: usize) -> f64;
    /// Set channel `i`.
    fn set(&mut self, i: usize, v: f64);
}

impl<const N: usize> Channels for [f64; N] {
    fn splat_like(&self, v: f64) -> Self {
        [v; N]
    }
    fn channels(&self) -> usize {
        N
    }
    fn get(&self, i: usize) -> f64 {
        self[i]
    }
    fn set(&mut self, i: usize, v: f64) {
        self[i] = v;
    }
}

impl Channels for Vec<f64> {
    fn splat_like(&self, v: f64) -> Self {
        vec![v; self.len()]
    }
    fn channels(&self) -> usize {
        self.len()
    }
    fn get(&self, i: usize) -> f64 {
        self[i]
    }
    fn set(&mut self, i: usize, v: f64) {
        self[i] = v;
    }
}

fn finite3(v: DVec3) -> bool {
    v.is_finite()
}

impl Light<[f64; 3]> {
    /// OpenGL's default for GL_LIGHT`index`: LIGHT0 diffuse and specular
    /// white, LIGHT1–7 black; ambient black; position (0, 0, 1, 0) in eye
    /// space; spot direction (0, 0, −1), exponent 0, cutoff 180;
    /// attenuation (1, 0, 0).
    pub fn gl_default(index: usize) -> Self {
        let on = if index == 0 { 1.0 } else { 0.0 };
        Light::with_colours([0.0; 3], [on; 3], [on; 3])
    }
}

impl<C: Channels> Light<C> {
    /// A light with the given colours and OpenGL's other defaults.
    pub fn with_colours(ambient: C, diffuse: C, specular: C) -> Self {
        Light {
            ambient,
            diffuse,
            specular,
            position: DVec4::new(0.0, 0.0, 1.0, 0.0),
            spot_direction: DVec3::new(0.0, 0.0, -1.0),
            spot_exponent: 0.0,
            spot_cutoff: 180.0,
            attenuation: [1.0, 0.0, 0.0],
            space: LightSpace::Eye,
        }
    }

    /// GL_INVALID_VALUE's checks: spot exponent in [0, 128], cutoff in
    /// [0, 90] ∪ {180}, attenuation ≥ 0; also finite position and direction.
    pub fn validate(&self) -> Result<()> {
        let e = self.spot_exponent;
        Error::domain(
            (0.0..=128.0).contains(&e),
            "spot_exponent",
            "in [0, 128]",
            e,
        )?;
        let c = self.spot_cutoff;
        Error::domain(
            (0.0..=90.0).contains(&c) || c == 180.0,
            "spot_cutoff",
            "in [0, 90] or 180",
            c,
        )?;
        for (k, name) in self.attenuation.iter().zip([
            "constant_attenuation",
            "linear_attenuation",
            "quadratic_attenuation",
        ]) {
            Error::domain(*k >= 0.0 && k.is_finite(), name, "a finite number ≥ 0", *k)?;
        }
        Error::domain(
            self.position.is_finite(),
            "light position",
            "finite",
            f64::NAN,
        )?;
        Error::domain(
            finite3(self.spot_direction),
            "spot_direction",
            "finite",
            f64::NAN,
        )?;
        Ok(())
    }

    /// This light in eye space: position by `view` (for world lights; eye
    /// lights are taken as given), spot direction by its upper 3 × 3, as
    /// glLightfv(GL_POSITION / GL_SPOT_DIRECTION) does with the current
    /// modelview.
    pub fn to_eye(&self, view: &DMat4) -> Light<C> {
        let mut l = self.clone();
        if self.space == LightSpace::World {
            l.position = *view * self.position;
            l.spot_direction = view.transform_vector3(self.spot_direction);
            l.space = LightSpace::Eye;
        }
        l
    }
}

impl Default for Material<[f64; 3]> {
    /// OpenGL's: ambient 0.2, diffuse 0.8, specular 0, emission 0,
    /// shininess 0.
    fn default() -> Self {
        Material::uniform(0.2, 0.8, 0.0, 0.0, 0.0, [0.0; 3])
    }
}

impl<C: Channels> Material<C> {
    /// Grey levels on the channels of `like`.
    pub fn uniform(a: f64, d: f64, s: f64, e: f64, shininess: f64, like: C) -> Self {
        Material {
            ambient: like.splat_like(a),
            diffuse: like.splat_like(d),
            specular: like.splat_like(s),
            emission: like.splat_like(e),
            shininess,
        }
    }

    /// Shininess in [0, 128] (GL_INVALID_VALUE otherwise).
    pub fn validate(&self) -> Result<()> {
        let s = self.shininess;
        Error::domain((0.0..=128.0).contains(&s), "shininess", "in [0, 128]", s)
    }
}

impl Default for LightModel<[f64; 3]> {
    /// OpenGL's: scene ambient (0.2, 0.2, 0.2), infinite viewer, one-sided.
    fn default() -> Self {
        LightModel {
            ambient: [0.2; 3],
            local_viewer: false,
            two_sided: false,
        }
    }
}

/// The geometric factors of one light at one point: the equation's light
/// term is `ambient·a_m·a_i + diffuse·d_m·d_i + specular·s_m·s_i`.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LightFactors {
    /// att · spot.
    pub ambient: f64,
    /// att · spot · (N⊙L).
    pub diffuse: f64,
    /// att · spot · f · (N⊙H)^s.
    pub specular: f64,
}

/// |v|, scaled by its largest component first: the plain √(v·v)
/// overflows to ∞ for components beyond ~1e154 (a far light) and
/// underflows to 0 below ~1e-154.
/// |v|, without overflow or underflow: the plain sum of squares where it
/// is safe (nearly always), else scaled by the largest component.
fn length(v: DVec3) -> f64 {
    let l2 = v.length_squared();
    if l2.is_finite() && l2 > 1e-290 {
        return l2.sqrt();
    }
    let m = v.abs().max_element();
    if m > 0.0 && m.is_finite() {
        m * (v / m).length()
    } else {
        m
    }
}

/// |v| and v / |v| (zero for a zero or non-finite v) from one square root
/// where that is safe (nearly always), else by the scaled forms.
fn length_and_direction(v: DVec3) -> (f64, DVec3) {
    let l2 = v.length_squared();
    if l2.is_finite() && l2 > 1e-290 {
        let d = l2.sqrt();
        (d, v * d.recip())
    } else {
        (length(v), normalize_or_zero(v))
    }
}

fn normalize_or_zero(v: DVec3) -> DVec3 {
    let l2 = v.length_squared();
    if l2.is_finite() && l2 > 1e-290 {
        return v * l2.sqrt().recip();
    }
    let len = length(v);
    if len > 0.0 && len.is_finite() {
        let m = v.abs().max_element();
        (v / m) / (len / m)
    } else {
        DVec3::ZERO
    }
}

/// The factors of `light` (eye space) at eye-space point `p` with unit
/// normal `n` (already flipped for a back face), for specular exponent
/// `shininess`.
///
/// Degenerate geometry stays finite: a zero normal gives no diffuse or
/// specular; a positional light at the point itself (d = 0) has L = 0 (no
/// diffuse, specular along V), and if then k_c = 0 too the attenuation's
/// denominator is 0 and the light contributes nothing rather than ∞.
pub fn light_factors<C>(
    light: &Light<C>,
    p: DVec3,
    n: DVec3,
    shininess: f64,
    local_viewer: bool,
) -> LightFactors {
    let v = viewer(p, local_viewer);
    factors_towards(light, &LightGeometry::of(light), (p, n, v), shininess, true)
}

/// V: towards the eye from `p` (local viewer), or +z.
fn viewer(p: DVec3, local_viewer: bool) -> DVec3 {
    if local_viewer {
        normalize_or_zero(-p)
    } else {
        DVec3::Z
    }
}

/// What the equation needs of a light at every point, worked out once
/// per light rather than per point.
#[derive(Debug, Clone, Copy)]
struct LightGeometry {
    /// Positional: the point (x, y, z)/w; directional: the unit direction
    /// (x, y, z)/|(x, y, z)|.
    at: DVec3,
    positional: bool,
    /// A spot light's cos(cutoff) and unit direction.
    spot: Option<(f64, DVec3)>,
}

impl LightGeometry {
    fn of<C>(light: &Light<C>) -> LightGeometry {
        let w = light.position.w;
        let p = light.position.truncate();
        LightGeometry {
            at: if w == 0.0 {
                normalize_or_zero(p)
            } else {
                p / w
            },
            positional: w != 0.0,
            spot: (light.spot_cutoff != 180.0).then(|| {
                (
                    light.spot_cutoff.to_radians().cos(),
                    normalize_or_zero(light.spot_direction),
                )
            }),
        }
    }
}

/// x^s for x in [0, 1] and s in [0, 128]: by squaring when s is a whole
/// number, as GL exponents mostly are (at most 14 multiplications, within
/// a few ulp of `powf`), else `powf`.  0⁰ = 1 either way, as the spec has
/// it.
#[inline]
fn pow_unit(x: f64, s: f64) -> f64 {
    // Whole and in range, without libm's trunc (no rounding instruction
    // in the x86-64 baseline).
    let n = s as u32;
    if !(f64::from(n) == s && n <= 128) {
        return x.powf(s);
    }
    let (mut n, mut base, mut acc) = (n, x, 1.0);
    while n > 0 {
        if n & 1 == 1 {
            acc *= base;
        }
        base *= base;
        n >>= 1;
    }
    acc
}

/// [`light_factors`] with the viewer direction `v` given (it is the same
/// for every light at a point) and the light's [`LightGeometry`];
/// `specular`: whether the specular factor is needed (it isn't where the
/// material's or the light's specular colour is zero: its term is zero
/// whatever the factor).
#[inline]
fn factors_towards<C>(
    light: &Light<C>,
    g: &LightGeometry,
    (p, n, v): (DVec3, DVec3, DVec3),
    shininess: f64,
    specular: bool,
) -> LightFactors {
    let (l, att) = if !g.positional {
        (g.at, 1.0)
    } else {
        let (d, l) = length_and_direction(g.at - p);
        let [kc, kl, kq] = light.attenuation;
        // A zero coefficient drops its term (0 · ∞ would be NaN at d = ∞).
        let term = |k: f64, x: f64| if k == 0.0 { 0.0 } else { k * x };
        let den = kc + term(kl, d) + term(kq, d * d);
        // Capped at 1e12 (k_c ≈ 0 at d ≈ 0): a finite light stays finite.
        let att = if den > 0.0 {
            (1.0 / den).min(MAX_ATTENUATION)
        } else {
            0.0
        };
        (l, att)
    };
    let spot = match g.spot {
        None => 1.0,
        Some((cos_cutoff, direction)) => {
            let cos = (-l).dot(direction);
            if cos >= cos_cutoff {
                pow_unit(cos.max(0.0), light.spot_exponent)
            } else {
                0.0
            }
        }
    };
    let k = att * spot;
    let n_dot_l = n.dot(l);
    let specular = if specular && n_dot_l > 0.0 {
        let h = normalize_or_zero(l + v);
        pow_unit(n.dot(h).max(0.0), shininess)
    } else {
        0.0
    };
    LightFactors {
        ambient: k,
        diffuse: k * n_dot_l.max(0.0),
        specular: k * specular,
    }
}

/// The lit colour: e_m + a_m·a_scene + Σ_i (factors_i · light_i terms),
/// unclamped, on the channels of the material.
pub fn shade<C: Channels>(
    material: &Material<C>,
    scene_ambient: &C,
    lights: &[Light<C>],
    factors: &[LightFactors],
) -> C {
    let mut out = material.emission.clone();
    shade_channels(material, scene_ambient, lights, factors, |i, c| {
        out.set(i, c)
    });
    out
}

/// The one channel loop of the equation: channel i's value goes to
/// `sink(i, value)`, so a spectral render can fold it into XYZ without
/// storing the spectrum.
pub fn shade_channels<C: Channels>(
    material: &Material<C>,
    scene_ambient: &C,
    lights: &[Light<C>],
    factors: &[LightFactors],
    mut sink: impl FnMut(usize, f64),
) {
    for i in 0..scene_ambient.channels() {
        sink(
            i,
            shade_channel(material, scene_ambient, lights, factors, i),
        );
    }
}

/// Channel `i` of the equation alone (a ray that carries few wavelengths,
/// e.g. one a dispersive glass has split off, needs only those).
#[inline]
pub(crate) fn shade_channel<C: Channels>(
    material: &Material<C>,
    scene_ambient: &C,
    lights: &[Light<C>],
    factors: &[LightFactors],
    i: usize,
) -> f64 {
    let am = material.ambient.get(i);
    let (dm, sm) = (material.diffuse.get(i), material.specular.get(i));
    let mut c = material.emission.get(i) + am * scene_ambient.get(i);
    for (light, f) in lights.iter().zip(factors) {
        c += f.ambient * am * light.ambient.get(i)
            + f.diffuse * dm * light.diffuse.get(i)
            + f.specular * sm * light.specular.get(i);
    }
    c
}

/// A lit scene's fixed part: lights in eye space, the light model, the
/// front and back materials.
#[derive(Debug, Clone)]
pub struct Lighting<C> {
    pub lights: Vec<Light<C>>,
    pub model: LightModel<C>,
    pub front: Material<C>,
    pub back: Material<C>,
    /// Per light, worked out by [`new`](Self::new) (the fields above are
    /// read, not changed, after it).
    geometry: Vec<LightGeometry>,
    /// Per side (front, back) and light: whether both specular colours
    /// have a non-zero channel.
    specular: [[bool; MAX_LIGHTS]; 2],
}

impl<C: Channels> Lighting<C> {
    /// Validated: ≤ 8 lights, each light and material in range, all colours
    /// with the same number of finite channels.  World lights are moved
    /// into eye space by `view`.
    pub fn new(
        lights: &[Light<C>],
        model: LightModel<C>,
        front: Material<C>,
        back: Material<C>,
        view: &DMat4,
    ) -> Result<Self> {
        Error::domain(
            lights.len() <= MAX_LIGHTS,
            "number of lights",
            "at most 8 (GL_MAX_LIGHTS)",
            lights.len() as f64,
        )?;
        let n = model.ambient.channels();
        let colours_ok = |c: &C| c.channels() == n && (0..n).all(|i| c.get(i).is_finite());
        for light in lights {
            light.validate()?;
            Error::domain(
                [&light.ambient, &light.diffuse, &light.specular]
                    .into_iter()
                    .all(colours_ok),
                "light colour",
                "finite, with as many channels as the scene ambient",
                n as f64,
            )?;
        }
        for m in [&front, &back] {
            m.validate()?;
            Error::domain(
                [&m.ambient, &m.diffuse, &m.specular, &m.emission]
                    .into_iter()
                    .all(colours_ok),
                "material colour",
                "finite, with as many channels as the scene ambient",
                n as f64,
            )?;
        }
        Error::domain(
            colours_ok(&model.ambient),
            "scene ambient",
            "finite",
            f64::NAN,
        )?;
        let lights: Vec<Light<C>> = lights.iter().map(|l| l.to_eye(view)).collect();
        let nonzero = |c: &C| (0..c.channels()).any(|i| c.get(i) != 0.0);
        let mut specular = [[false; MAX_LIGHTS]; 2];
        for (side, m) in specular.iter_mut().zip([&front, &back]) {
            for (s, l) in side.iter_mut().zip(&lights) {
                *s = nonzero(&m.specular) && nonzero(&l.specular);
            }
        }
        Ok(Lighting {
            geometry: lights.iter().map(LightGeometry::of).collect(),
            lights,
            model,
            front,
            back,
            specular,
        })
    }

    /// The side whose material lights `face`, and the normal it is lit
    /// with (two-sided lighting lights back faces with the back material
    /// and −N; one-sided lights both faces as the front, as GL does).
    pub fn side(&self, n: DVec3, face: Face) -> (Face, DVec3) {
        match (face, self.model.two_sided) {
            (Face::Back, true) => (Face::Back, -n),
            _ => (Face::Front, n),
        }
    }

    /// The material of `side`.
    pub fn material(&self, side: Face) -> &Material<C> {
        match side {
            Face::Front => &self.front,
            Face::Back => &self.back,
        }
    }

    /// The shadow ray from `origin` towards light `i`: its unit direction
    /// and how far the light is (∞ for a directional one); a zero
    /// direction where there is none (the light at the point itself).
    pub fn shadow_ray(&self, i: usize, origin: DVec3) -> (DVec3, f64) {
        let g = &self.geometry[i];
        if g.positional {
            let (d, l) = length_and_direction(g.at - origin);
            (l, d)
        } else {
            (g.at, f64::INFINITY)
        }
    }

    /// Where light `i` is: its point, or (directional) the unit direction
    /// towards it and `false`.
    pub fn light_at(&self, i: usize) -> (DVec3, bool) {
        let g = &self.geometry[i];
        (g.at, g.positional)
    }

    /// Every light's factors at eye-space point `p` with unit normal `n`
    /// (as [`side`](Self::side) gives them) under `side`'s material.
    pub fn factors(&self, side: Face, p: DVec3, n: DVec3) -> [LightFactors; MAX_LIGHTS] {
        let mut factors = [LightFactors::default(); MAX_LIGHTS];
        self.factors_into(side, p, n, &mut factors);
        factors
    }

    /// [`factors`](Self::factors) into `out` (one per light; any more are
    /// left alone).
    #[inline]
    pub fn factors_into(&self, side: Face, p: DVec3, n: DVec3, out: &mut [LightFactors]) {
        let v = viewer(p, self.model.local_viewer);
        let shininess = self.material(side).shininess;
        let needs = &self.specular[(side == Face::Back) as usize];
        for (((f, light), g), &specular) in out
            .iter_mut()
            .zip(&self.lights)
            .zip(&self.geometry)
            .zip(needs)
        {
            *f = factors_towards(light, g, (p, n, v), shininess, specular);
        }
    }

    /// The colour of eye-space point `p` with unit normal `n` seen from
    /// `face` (unclamped).
    pub fn shade(&self, p: DVec3, n: DVec3, face: Face) -> C {
        let (side, n) = self.side(n, face);
        let factors = self.factors(side, p, n);
        shade(
            self.material(side),
            &self.model.ambient,
            &self.lights,
            &factors[..self.lights.len()],
        )
    }

    /// [`shade_channels`] with this scene's ambient and lights.
    pub fn shade_into(
        &self,
        material: &Material<C>,
        factors: &[LightFactors],
        sink: impl FnMut(usize, f64),
    ) {
        shade_channels(material, &self.model.ambient, &self.lights, factors, sink)
    }
}

/// Fixed-function GL's colour clamp: each channel to [0, 1].
pub fn clamp_rgb(c: [f64; 3]) -> [f64; 3] {
    c.map(|v| v.clamp(0.0, 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Whole exponents by squaring agree with `powf` to 1e-14 relative
    /// (at most 14 roundings) over x in [0, 1] and s = 0..=128; others are
    /// `powf` itself; 0⁰ = 1.
    #[test]
    fn pow_unit_is_powf() {
        for s in 0..=128 {
            for k in 0..=1000 {
                let x = k as f64 / 1000.0;
                let (a, b) = (pow_unit(x, s as f64), x.powf(s as f64));
                assert!((a - b).abs() <= 1e-14 * b, "{x}^{s}: {a} vs {b}");
            }
        }
        assert_eq!(pow_unit(0.0, 0.0), 1.0);
        assert_eq!(pow_unit(0.3, 2.5), 0.3f64.powf(2.5));
        assert_eq!(pow_unit(0.3, 129.0), 0.3f64.powf(129.0));
    }

    #[test]
    fn out_of_range_parameters_are_errors() {
        let mut l = Light::gl_default(0);
        l.spot_cutoff = 120.0;
        assert!(
            l.validate()
                .unwrap_err()
                .to_string()
                .contains("spot_cutoff")
        );
        l.spot_cutoff = 180.0;
        l.attenuation[1] = -1.0;
        assert!(l.validate().is_err());
        let m = Material {
            shininess: 128.5,
            ..Material::default()
        };
        assert!(m.validate().is_err());
        let lights = vec![Light::gl_default(1); 9];
        let r = Lighting::new(
            &lights,
            LightModel::default(),
            Material::default(),
            Material::default(),
            &DMat4::IDENTITY,
        );
        assert!(r.is_err());
    }

    #[test]
    fn degenerate_geometry_is_finite() {
        let mut l = Light::gl_default(0);
        l.position = DVec4::new(1.0, 2.0, 3.0, 1.0);
        l.attenuation = [0.0, 1.0, 0.0];
        for (p, n) in [
            (DVec3::new(1.0, 2.0, 3.0), DVec3::Z), // light at the point
            (DVec3::ZERO, DVec3::ZERO),            // zero normal
        ] {
            let f = light_factors(&l, p, n, 0.0, true);
            assert!(f.ambient.is_finite() && f.diffuse.is_finite() && f.specular.is_finite());
        }
    }

    /// Regression: a light beyond ~1e154 had |L|² = ∞, so L = 0 and
    /// att = 1 / (1 + 0 · ∞) = 1 / NaN → 0: no light at all, where GL's
    /// equation gives att = 1 and L = +z (full diffuse).
    #[test]
    fn a_far_unattenuated_light_still_lights() {
        let mut l = Light::gl_default(0);
        l.position = DVec4::new(0.0, 0.0, 1e200, 1.0);
        let f = light_factors(&l, DVec3::ZERO, DVec3::Z, 1.0, false);
        assert_eq!((f.ambient, f.diffuse, f.specular), (1.0, 1.0, 1.0));
        l.attenuation = [0.0, 0.0, 1.0];
        let f = light_factors(&l, DVec3::ZERO, DVec3::Z, 1.0, false);
        assert_eq!(f.ambient, 0.0, "1 / ∞");
    }
}

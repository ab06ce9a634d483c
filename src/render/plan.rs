//! What a spectral render computes: how many wavelength bins, whether the
//! channel loop is hoisted into XYZ, and why (`"auto"`'s choice).

use super::scene::{Samples, Scene, Wavelengths};

/// What a spectral render does and why ([`spectral_plan`]; `prism render
/// --explain` prints it).
#[derive(Debug, Clone, PartialEq)]
pub struct SpectralPlan {
    /// Bins over 380–780 nm.
    pub bins: usize,
    /// Whether the channel loop is folded into XYZ.
    pub hoisted: bool,
    /// ΔE2000 predicted against a 1 nm per-wavelength render (None: not
    /// predicted — a fixed count the scene asked for).
    pub predicted_delta_e: Option<f64>,
    pub reason: String,
}

/// The cheapest representation that is exact enough: with every
/// material's spectra constant over its surface and only local lighting
/// (all that prism's scenes hold today), hoisting is exact and its cost per
/// pixel does not depend on the wavelength count, so `"auto"` hoists on
/// 400 bins (1 nm) — the 1 nm render itself, to rounding, at the cost of a
/// few multiply-adds per light and pixel.  With `"hoist": false`, `"auto"`
/// takes 81 bins (5 nm, ASTM E308's practice).  A number is taken as given.
pub fn spectral_plan(scene: &Scene) -> SpectralPlan {
    let mut plan = local_plan(scene);
    if scene.has_optics() && scene.render.max_depth > 0 {
        plan.reason = plan
            .reason
            .replace("all lighting is local", "the lighting at each hit is local");
        plan.reason += "; mirrors/glass add Whitted rays (up to render.max_depth), each \
                        hit lit as above with its throughput";
        if scene.disperses() {
            match scene.render.samples {
                Samples::Auto => {
                    plan.reason += "; a ray a dispersive glass splits follows every bin \
                                    (exact) — set render.samples for hero-wavelength sampling"
                }
                Samples::Count(n) => {
                    plan.predicted_delta_e = None;
                    plan.reason += &format!(
                        "; where dispersive glass splits a ray, {n} hero-wavelength samples \
                         ({} wavelengths) per pixel: noisy, no bound predicted",
                        4 * n
                    );
                }
            }
        }
    }
    plan
}

fn local_plan(scene: &Scene) -> SpectralPlan {
    match (scene.render.wavelengths, scene.render.hoist) {
        (Wavelengths::Auto, true) => SpectralPlan {
            bins: 400,
            hoisted: true,
            predicted_delta_e: Some(0.0),
            reason: "every material's spectra are constant over its surface and all lighting is \
                     local, so each (material, light, term) product folds into XYZ exactly: 400 \
                     bins (1 nm) at no per-pixel cost; equal to a 1 nm render to rounding"
                .into(),
        },
        (Wavelengths::Auto, false) => SpectralPlan {
            bins: 81,
            hoisted: false,
            predicted_delta_e: None,
            reason: "hoisting turned off: the per-wavelength loop on 81 bins (5 nm)".into(),
        },
        (Wavelengths::Count(n), hoisted) => SpectralPlan {
            bins: n,
            hoisted,
            predicted_delta_e: None,
            reason: format!(
                "{n} bins as the scene asks{}",
                if hoisted {
                    ", hoisted (exact on those bins)"
                } else {
                    ", per-wavelength loop"
                }
            ),
        },
    }
}

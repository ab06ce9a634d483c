//! Whitted-style ray tracing (Whitted 1980, "An improved illumination
//! model for shaded display"): at every hit the local lighting of
//! [`super::lighting`], plus a perfect mirror's reflected ray and a
//! dielectric's reflected and refracted rays weighted by Fresnel's
//! equations, recursively to `render.max_depth`.
//!
//! A ray carries a *beam*: the channels (RGB, or wavelength bins) it still
//! holds, each with its throughput.  Where a dielectric's index depends on
//! the wavelength, each wavelength refracts its own way and the beam must
//! split.  Following every bin is the exact 1 nm answer but costs one path
//! per bin; instead the beam is sampled there with hero wavelengths
//! (Wilkie et al. 2014; pbrt-v4's `SampledWavelengths`): one random hero
//! and the others equally spaced from it, wrapping around the range —
//! here 4 S of them for S samples, each standing for m / (4 S) of the
//! beam's m bins.  The estimate is unbiased, and exact at S = m / 4.  The
//! equal spacing matters: jittering each pick in its own stratum instead
//! was 30× noisier on D65 (its 1 nm spikes alias against independent
//! picks; measured on the furnace test, ΔE2000 5.7 vs 0.18 at S = 16).
//! Where pbrt-v4 terminates the secondary wavelengths at a dispersive
//! interface, the paths here are deterministic (no Russian roulette), so
//! every sampled wavelength goes on, each on its own refracted path.
//!
//! `render.samples: "auto"` traces a pixel once with all bins together;
//! only if a dispersive interface splits its rays does it follow every bin
//! (S = m / 4, the exact 1 nm answer).  Sampling is left to a number of
//! samples the scene asks for: a pair of sampled estimates that agree is
//! no proof — on the prism scene a pair of 16-sample estimates agreeing
//! within ΔE2000 0.125 still missed the narrow sliver of the slit's spectrum
//! a near-black pixel sees (ΔE2000 7 there), and 64 samples (0.55 of the exact cost)
//! still leave ΔE2000 2.1 at the worst pixel, 0.06 on average
//! (`examples/dispersion_noise.rs`, docs/render/dispersion_noise.csv).
//!
//! Shadow rays treat mirrors and glass as opaque (Whitted's model: no
//! caustics); optics are the front material's.

use glam::DVec3;

use super::dielectric::{fresnel_dielectric, reflect, refract};
use super::lighting::{Channels, Face, shade_channel};
use super::sampling::{Rng, hero_sample};
use super::scene::Samples;
use super::world::{ALL_OCCLUDERS, Output, Spectrum, World};

/// The channels a ray carries, with their throughputs.
#[derive(Debug, Clone)]
pub enum Beam {
    /// Every channel, the same throughput.
    All(f64),
    /// These channels (index, throughput).
    Some(Vec<(usize, f64)>),
}

impl Beam {
    /// `f(channel, throughput)` for each channel carried.
    fn each(&self, channels: usize, mut f: impl FnMut(usize, f64)) {
        match self {
            Beam::All(w) => (0..channels).for_each(|k| f(k, *w)),
            Beam::Some(v) => v.iter().for_each(|&(k, w)| f(k, w)),
        }
    }

    fn entries(&self, channels: usize) -> Vec<(usize, f64)> {
        match self {
            Beam::All(w) => (0..channels).map(|k| (k, *w)).collect(),
            Beam::Some(v) => v.clone(),
        }
    }

    /// Each channel's throughput times `s`; None if nothing is left.
    fn times<C: Channels>(&self, s: &Spectrum<C>, channels: usize) -> Option<Beam> {
        let b = match (self, s.uniform) {
            (Beam::All(w), Some(u)) => Beam::All(w * u),
            _ => Beam::Some(
                self.entries(channels)
                    .into_iter()
                    .map(|(k, w)| (k, w * s.values.get(k)))
                    .filter(|e| e.1 != 0.0)
                    .collect(),
            ),
        };
        match &b {
            Beam::All(w) if *w == 0.0 => None,
            Beam::Some(v) if v.is_empty() => None,
            _ => Some(b),
        }
    }

    fn scaled(&self, f: f64) -> Option<Beam> {
        if f == 0.0 {
            return None;
        }
        Some(match self {
            Beam::All(w) => Beam::All(w * f),
            Beam::Some(v) => Beam::Some(v.iter().map(|&(k, w)| (k, w * f)).collect()),
        })
    }

    fn len(&self, channels: usize) -> usize {
        match self {
            Beam::All(_) => channels,
            Beam::Some(v) => v.len(),
        }
    }

    fn max(&self) -> f64 {
        match self {
            Beam::All(w) => w.abs(),
            Beam::Some(v) => v.iter().fold(0.0, |m, e| m.max(e.1.abs())),
        }
    }

    fn first(&self) -> usize {
        match self {
            Beam::All(_) => 0,
            Beam::Some(v) => v[0].0,
        }
    }
}

/// Rays whose throughput falls below this are not followed: a bounded
/// bias (the dropped rays' throughputs sum to at most the pixel's, times
/// what they would have seen) instead of the noise Russian roulette would
/// add; inside glass it cuts the 2^depth tree of internal reflections to a
/// few branches.
pub const MIN_THROUGHPUT: f64 = 1e-4;

pub(super) struct Tracer<'a, C, O> {
    pub(super) world: &'a World<C>,
    pub(super) out: &'a O,
    pub(super) channels: usize,
    pub(super) max_depth: u32,
}

impl<C: Channels, O: Output<C = C>> Tracer<'_, C, O> {
    /// The pixel seen along (o, d) with t in (t0, t1): `samples` as the
    /// scene asks.
    pub fn pixel(
        &self,
        o: DVec3,
        d: DVec3,
        t: (f64, f64),
        pixel: u64,
        samples: Samples,
    ) -> [f64; 3] {
        let mut acc = [0.0; 3];
        self.pixel_into(o, d, t, pixel, samples, &mut acc);
        self.out.finish(acc)
    }

    /// [`pixel`](Self::pixel)'s radiance, not finished, into `acc` (zeroed
    /// by the caller; as many values as the output accumulates: 3, or one
    /// per bin).
    pub fn pixel_into(
        &self,
        o: DVec3,
        d: DVec3,
        (t0, t1): (f64, f64),
        pixel: u64,
        samples: Samples,
        acc: &mut [f64],
    ) {
        // Snell and Fresnel want unit directions; the camera's are not.
        let len = d.length();
        let (d, t0, t1) = (d / len, t0 * len, t1 * len);
        let exact = self.channels.div_ceil(4);
        let mut stream = 0;
        let mut run = |s: usize, acc: &mut [f64]| {
            stream += 1;
            self.trace(
                o,
                d,
                (t0, t1),
                &Beam::All(1.0),
                (0, MIN_THROUGHPUT),
                s,
                &mut Rng::new(pixel, stream),
                acc,
            )
        };
        match samples {
            Samples::Count(s) => {
                run(s, acc);
            }
            Samples::Auto => {
                if run(1, acc) {
                    // A sampled estimate can't vouch for a pixel's worst
                    // case (see the module notes): every bin is followed.
                    acc.fill(0.0);
                    run(exact, acc);
                }
            }
        }
    }

    /// Adds the radiance `beam` carries back along (o, d) to `acc`;
    /// whether a dispersive split sampled wavelengths on the way.
    #[allow(clippy::too_many_arguments)]
    fn trace(
        &self,
        o: DVec3,
        d: DVec3,
        (t0, t1): (f64, f64),
        beam: &Beam,
        (depth, cutoff): (u32, f64),
        samples: usize,
        rng: &mut Rng,
        acc: &mut [f64],
    ) -> bool {
        let world = self.world;
        let Some(hit) = world.hit(o, d, t0, t1) else {
            beam.each(self.channels, |k, w| {
                self.out.deposit(acc, k, world.background.get(k), w)
            });
            return false;
        };
        let face = if hit.front { Face::Front } else { Face::Back };
        match beam {
            Beam::All(w) => {
                let s = world.shading(hit.material, (hit.point, hit.normal, face), &ALL_OCCLUDERS);
                self.out.add_lit(acc, *w, hit.material, &s);
            }
            Beam::Some(entries) => {
                let s = world.shading(hit.material, (hit.point, hit.normal, face), &ALL_OCCLUDERS);
                for &(k, w) in entries {
                    let v = shade_channel(
                        s.material,
                        &s.lighting.model.ambient,
                        &s.lighting.lights,
                        s.factors(),
                        k,
                    );
                    self.out.deposit(acc, k, v, w);
                }
            }
        }
        let optics = &world.optics[hit.material];
        if depth >= self.max_depth {
            return false;
        }
        let n = if hit.front { hit.normal } else { -hit.normal };
        let eps = 1e-7 * (1.0 + hit.point.length());
        let mut split = false;
        let follow =
            |dir: DVec3, side: f64, b: Beam, cutoff: f64, rng: &mut Rng, acc: &mut [f64]| {
                if b.max() < cutoff {
                    return false;
                }
                let origin = hit.point + n * (side * eps);
                self.trace(
                    origin,
                    dir,
                    (eps, f64::INFINITY),
                    &b,
                    (depth + 1, cutoff),
                    samples,
                    rng,
                    acc,
                )
            };
        if let Some(m) = &optics.mirror
            && let Some(b) = beam.times(m, self.channels)
        {
            split |= follow(reflect(d, n), 1.0, b, cutoff, rng, acc);
        }
        if let Some(g) = &optics.dielectric {
            // Entering through the front face from air, or leaving it.
            let entering = hit.front;
            let interface = |b: Beam, ior: f64, cutoff: f64, rng: &mut Rng, acc: &mut [f64]| {
                let eta = if entering { 1.0 / ior } else { ior };
                let f = fresnel_dielectric(-d.dot(n), eta);
                let mut split = false;
                if let Some(r) = b.scaled(f) {
                    split |= follow(reflect(d, n), 1.0, r, cutoff, rng, acc);
                }
                if let Some(t) = refract(d, n, eta)
                    && let Some(tb) = b.scaled(1.0 - f)
                {
                    let tb = if entering {
                        tb.times(&g.transmission, self.channels)
                    } else {
                        Some(tb)
                    };
                    if let Some(tb) = tb {
                        split |= follow(t, -1.0, tb, cutoff, rng, acc);
                    }
                }
                split
            };
            if g.disperses && beam.len(self.channels) > 1 {
                let entries = beam.entries(self.channels);
                // Sampled bins carry their estimator weight; the cutoff
                // stays relative to the throughput.
                let scale = (entries.len() as f64 / (4 * samples) as f64).max(1.0);
                for (k, w) in hero_sample(&entries, samples, rng) {
                    interface(Beam::Some(vec![(k, w)]), g.ior[k], cutoff * scale, rng, acc);
                }
                split = true;
            } else {
                split |= interface(beam.clone(), g.ior[beam.first()], cutoff, rng, acc);
            }
        }
        split
    }
}

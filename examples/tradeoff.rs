//! Error against time, measured in one run (issue 8): for the tristimulus
//! methods, the renderer's modes and the RGB upsampling methods, the
//! CIEDE2000 error against each group's reference and the time per item.
//! Writes `OUT.csv` (group, method, case, max_de2000, mean_de2000,
//! time_s_per_item, items) and the chart `OUT.png` / `OUT.svg`.
//!
//! ```sh
//! cargo run --release --example tradeoff -- docs/tradeoff [--quick]
//! ```
//!
//! * **tristimulus**: XYZ of the 24 ColorChecker patches (N. Ohta, 5 nm)
//!   under D65, A and FL11, and of every built-in illuminant as emission
//!   (relative, Y = 100), CIE 1931. Reference: Integration of the data as
//!   shipped (aligned to 1 nm). The coarse inputs are the shipped 5 nm data
//!   resampled onto the coarser grid (at 10 and 20 nm: the 5 nm samples at
//!   those wavelengths, what a 10 nm spectrometer reports; at 1 nm: the
//!   data interpolated as prism aligns them); the illuminant a reflectance
//!   is weighted by stays the CIE table. "rectangle sum" is Σ S(λ) x̄(λ) Δλ
//!   on the raw samples, with no alignment (the CMFs read at the samples'
//!   wavelengths). ΔE2000 in CIELAB relative to the illuminant's white
//!   (reflectances) or to D65 (emission, both normalised to Y = 100, so
//!   only chromaticity errors count). Time per spectrum, observer and
//!   illuminant prepared once, one thread.
//! * **renderer**: example scenes at their own size in each mode; reference
//!   a spectral render with 400 bins (1 nm) and the per-wavelength loop.
//!   ΔE2000 per pixel (linear sRGB → XYZ → CIELAB, white D65, as
//!   tests/render.rs); `rgb` mode against the reference clipped to [0, 1]
//!   (what fixed-function GL's clamped framebuffer can hold). Time per
//!   frame (`render::pipeline::render`, both cores, median of 5 repeats of at
//!   least 50 ms each).
//! * **upsampling**: `recovery::upsample` over the 17³ sRGB grid, round-trip
//!   ΔE2000 in each method's own pipeline; time per conversion of the
//!   spectrum alone on 380–780 nm @ 5 nm (as docs/recovery_table.md's
//!   "spectrum only"), one thread.
//!
//! Zero errors (a method that is the reference on that data) are plotted at
//! the chart's floor, [`FLOOR`]. The machine is shared: read the ratios.

use std::fmt::Write as _;
use std::hint::black_box;
use std::path::Path;
use std::time::Instant;

use plotters::prelude::*;
use plotters::style::FontStyle;
use plotters::style::text_anchor::{HPos, Pos, VPos};
use prism::colorimetry::{Observer, Tristimulus, TristimulusMethod};
use prism::difference::{ParametricFactors, delta_e_cie2000};
use prism::models::cie_lab::xyz_to_lab;
use prism::recovery::jakob2019::Jakob2019;
use prism::recovery::mallett2019::Basis;
use prism::recovery::{Method, smits1999, upsample};
use prism::render::pipeline::render;
use prism::render::scene::{Mode, Scene, Wavelengths};
use prism::spectra::{SampledSpectrum, SpectralShape};

#[path = "../tests/common/mod.rs"]
mod common;
use common::median_secs_lasting;

type Res<T> = Result<T, Box<dyn std::error::Error>>;

static FONT: &[u8] = include_bytes!("../data/fonts/DejaVuSans.ttf");
const FAMILY: &str = "sans-serif";
/// Errors below this are drawn at it (ΔE2000 0 is common: the reference itself).
const FLOOR: f64 = 1e-6;
const D65_WHITE: [f64; 3] = [95.047, 100.0, 108.883];

fn de(a: [f64; 3], b: [f64; 3], white: [f64; 3]) -> f64 {
    delta_e_cie2000(
        xyz_to_lab(a, white),
        xyz_to_lab(b, white),
        ParametricFactors::REFERENCE,
    )
}

#[derive(Clone)]
struct Row {
    group: &'static str,
    method: String,
    case: String,
    max: f64,
    mean: f64,
    time: f64,
    items: usize,
}

/// The aggregate row of `rows` (one method, several cases): worst max,
/// item-weighted mean error and mean time per item.
fn aggregate(rows: &[Row], case: &str) -> Row {
    let items: usize = rows.iter().map(|r| r.items).sum();
    let w = |f: &dyn Fn(&Row) -> f64| {
        rows.iter().map(|r| f(r) * r.items as f64).sum::<f64>() / items as f64
    };
    Row {
        group: rows[0].group,
        method: rows[0].method.clone(),
        case: case.into(),
        max: rows.iter().map(|r| r.max).fold(0.0, f64::max),
        mean: w(&|r| r.mean),
        time: w(&|r| r.time),
        items,
    }
}

// ───────────────────────────── tristimulus ─────────────────────────────

/// A grid from `start` in steps of `step` up to the last point ≤ `end`.
fn grid(start: f64, end: f64, step: f64) -> Res<SpectralShape> {
    let n = ((end - start) / step + 1e-9).floor();
    Ok(SpectralShape::new(start, start + n * step, step)?)
}

/// `sd` on the grid of `step` nm within its range (start rounded up to a
/// multiple of the step, so 10/20 nm data sit on ASTM E308's grid).
fn coarse(sd: &SampledSpectrum, step: f64) -> Res<SampledSpectrum> {
    let (lo, hi) = sd.range();
    let start = (lo / step).ceil() * step;
    Ok(sd.resample(grid(start, hi, step)?)?)
}

#[derive(Clone, Copy)]
enum TriMethod {
    Prism(TristimulusMethod, f64),
    /// Rectangle sum on the raw samples, resampled to this step (nm) first (0: as shipped).
    Naive(u32),
}

impl TriMethod {
    fn name(self) -> String {
        match self {
            TriMethod::Prism(TristimulusMethod::Integration, s) => format!("Integration {s} nm"),
            TriMethod::Prism(_, s) => format!("ASTM E308 {s} nm"),
            TriMethod::Naive(0) => "rectangle sum (raw 5 nm)".into(),
            TriMethod::Naive(s) => format!("rectangle sum ({s} nm)"),
        }
    }
}

const TRI_METHODS: [TriMethod; 8] = [
    TriMethod::Prism(TristimulusMethod::Integration, 1.0),
    TriMethod::Prism(TristimulusMethod::Integration, 5.0),
    TriMethod::Prism(TristimulusMethod::Integration, 10.0),
    TriMethod::Prism(TristimulusMethod::Integration, 20.0),
    TriMethod::Prism(TristimulusMethod::AstmE308, 10.0),
    TriMethod::Prism(TristimulusMethod::AstmE308, 20.0),
    TriMethod::Naive(0),
    TriMethod::Naive(10),
];

/// Naive weights: S(λ) x̄(λ) Δλ at the samples' own wavelengths, k from the
/// same sum over the illuminant (None: emission, normalised to Y = 100 later).
struct Naive {
    w: Vec<[f64; 3]>,
}

impl Naive {
    fn new(wavelengths: &[f64], illuminant: Option<&SampledSpectrum>) -> Res<Naive> {
        let cmfs = Observer::Cie1931.cmfs();
        let start = cmfs.shape().start();
        let step = if wavelengths.len() > 1 {
            wavelengths[1] - wavelengths[0]
        } else {
            1.0
        };
        let s = match illuminant {
            Some(i) => i.sample(wavelengths)?,
            None => vec![1.0; wavelengths.len()],
        };
        let mut w: Vec<[f64; 3]> = wavelengths
            .iter()
            .zip(&s)
            .map(|(&l, &s)| {
                let k = (l - start).round() as usize;
                cmfs.components()
                    .map(|c| c.get(k).copied().unwrap_or(0.0) * s * step)
            })
            .collect();
        if illuminant.is_some() {
            let y: f64 = w.iter().map(|v| v[1]).sum();
            for v in &mut w {
                *v = v.map(|x| x * 100.0 / y);
            }
        }
        Ok(Naive { w })
    }

    fn xyz(&self, values: &[f64]) -> [f64; 3] {
        let mut xyz = [0.0; 3];
        for (v, w) in values.iter().zip(&self.w) {
            for c in 0..3 {
                xyz[c] += v * w[c];
            }
        }
        xyz
    }
}

fn relative(xyz: [f64; 3]) -> [f64; 3] {
    xyz.map(|v| v * 100.0 / xyz[1])
}

/// One case: `spectra` under `illuminant` (None: emission).
fn tristimulus_case(
    case: &str,
    spectra: &[&SampledSpectrum],
    illuminant: Option<&SampledSpectrum>,
    rows: &mut Vec<Row>,
) -> Res<()> {
    let emission = illuminant.is_none();
    let reference_t = Tristimulus::new(
        Observer::Cie1931,
        illuminant,
        TristimulusMethod::Integration,
    )?;
    let fix = |x: [f64; 3]| if emission { relative(x) } else { x };
    let reference: Vec<[f64; 3]> = spectra
        .iter()
        .map(|s| Ok(fix(reference_t.xyz(s)?.to_array())))
        .collect::<Res<_>>()?;
    let white = match illuminant {
        Some(_) => {
            let one = SampledSpectrum::constant(SpectralShape::new(360.0, 830.0, 1.0)?, 1.0)?;
            reference_t.xyz(&one)?.to_array()
        }
        None => D65_WHITE,
    };
    for m in TRI_METHODS {
        let (xyz, time): (Vec<[f64; 3]>, f64) = match m {
            TriMethod::Prism(method, step) => {
                let t = Tristimulus::new(Observer::Cie1931, illuminant, method)?;
                let inputs: Vec<SampledSpectrum> = spectra
                    .iter()
                    .map(|s| {
                        if step == 1.0 {
                            let (lo, hi) = s.range();
                            Ok(s.align(grid(lo, hi, 1.0)?)?)
                        } else if step == 5.0 {
                            Ok((*s).clone())
                        } else {
                            coarse(s, step)
                        }
                    })
                    .collect::<Res<_>>()?;
                let xyz = inputs
                    .iter()
                    .map(|s| Ok(fix(t.xyz(s)?.to_array())))
                    .collect::<Res<_>>()?;
                let time = median_secs_lasting(5, 0.01, || {
                    for s in &inputs {
                        black_box(t.xyz(black_box(s)).unwrap());
                    }
                }) / inputs.len() as f64;
                (xyz, time)
            }
            TriMethod::Naive(step) => {
                let inputs: Vec<SampledSpectrum> = spectra
                    .iter()
                    .map(|s| {
                        if step == 0 {
                            Ok((*s).clone())
                        } else {
                            coarse(s, f64::from(step))
                        }
                    })
                    .collect::<Res<_>>()?;
                // Prepared per distinct grid (the illuminants' ranges differ).
                let mut xyz = Vec::new();
                let mut naives = Vec::new();
                for s in &inputs {
                    let n = Naive::new(s.wavelengths(), illuminant)?;
                    xyz.push(fix(n.xyz(s.values())));
                    naives.push(n);
                }
                let time = median_secs_lasting(5, 0.01, || {
                    for (s, n) in inputs.iter().zip(&naives) {
                        black_box(fix(n.xyz(black_box(s.values()))));
                    }
                }) / inputs.len() as f64;
                (xyz, time)
            }
        };
        let errors: Vec<f64> = xyz
            .iter()
            .zip(&reference)
            .map(|(a, b)| de(*a, *b, white))
            .collect();
        rows.push(Row {
            group: if emission {
                "tristimulus emission"
            } else {
                "tristimulus reflectance"
            },
            method: m.name(),
            case: case.into(),
            max: errors.iter().copied().fold(0.0, f64::max),
            mean: errors.iter().sum::<f64>() / errors.len() as f64,
            time,
            items: errors.len(),
        });
    }
    Ok(())
}

fn tristimulus(rows: &mut Vec<Row>) -> Res<()> {
    let patches: Vec<&SampledSpectrum> = prism::data::colorchecker()
        .iter()
        .map(|p| &p.spectrum)
        .collect();
    for name in ["D65", "A", "FL11"] {
        let illuminant = prism::data::illuminant(name)?;
        tristimulus_case(
            &format!("ColorChecker under {name}"),
            &patches,
            Some(illuminant),
            rows,
        )?;
    }
    let all: Vec<&SampledSpectrum> = prism::data::illuminants()
        .iter()
        .map(|i| &i.spectrum)
        .collect();
    tristimulus_case(
        &format!("{} illuminants as emission", all.len()),
        &all,
        None,
        rows,
    )?;
    Ok(())
}

// ───────────────────────────── renderer ─────────────────────────────

const SCENES: [&str; 10] = [
    "illuminant_A",
    "illuminant_D65",
    "illuminant_FL11",
    "illuminant_LED-B5",
    "illuminant_planck4000",
    "readme",
    "plastic_metal",
    "shadows",
    "spot",
    "shininess",
];

/// (label, mode, wavelengths, hoist)
fn render_modes() -> Vec<(String, Mode, Wavelengths, bool)> {
    let mut v = vec![(
        "rgb (3 channels)".to_string(),
        Mode::Rgb,
        Wavelengths::Auto,
        true,
    )];
    for n in [4, 8, 16, 32, 81] {
        v.push((
            format!("spectral {n}"),
            Mode::Spectral,
            Wavelengths::Count(n),
            false,
        ));
    }
    v.push((
        "spectral 32 hoisted".into(),
        Mode::Spectral,
        Wavelengths::Count(32),
        true,
    ));
    v.push((
        "1 nm per-wavelength (reference)".into(),
        Mode::Spectral,
        Wavelengths::Count(400),
        false,
    ));
    v.push((
        "auto (400 hoisted)".into(),
        Mode::Spectral,
        Wavelengths::Auto,
        true,
    ));
    v
}

fn lab_of_rgb(p: [f32; 3], clip: bool) -> [f64; 3] {
    let srgb = prism::render::colour::srgb();
    let c = p.map(|v| {
        if clip {
            f64::from(v).clamp(0.0, 1.0)
        } else {
            f64::from(v)
        }
    });
    xyz_to_lab(srgb.rgb_to_xyz(c), [0.95047, 1.0, 1.08883])
}

fn renderer(rows: &mut Vec<Row>, scale: f64, reps: usize) -> Res<()> {
    let modes = render_modes();
    let mut per_method: Vec<Vec<Row>> = vec![Vec::new(); modes.len()];
    for name in SCENES {
        let mut base = Scene::from_file(Path::new(&format!("examples/scenes/{name}.json")))
            .map_err(|e| format!("{name}: {e}"))?;
        base.image.width = ((base.image.width as f64 * scale).round() as u32).max(1);
        base.image.height = ((base.image.height as f64 * scale).round() as u32).max(1);
        let pixels = (base.image.width * base.image.height) as usize;
        let mut reference_scene = base.clone();
        reference_scene.render.mode = Mode::Spectral;
        reference_scene.render.wavelengths = Wavelengths::Count(400);
        reference_scene.render.hoist = false;
        let reference = render(&reference_scene, &|_| {})?.frame;
        let ref_lab: Vec<[f64; 3]> = reference
            .pixels
            .iter()
            .map(|p| lab_of_rgb(*p, false))
            .collect();
        let ref_lab_clipped: Vec<[f64; 3]> = reference
            .pixels
            .iter()
            .map(|p| lab_of_rgb(*p, true))
            .collect();
        for (k, (label, mode, wl, hoist)) in modes.iter().enumerate() {
            let mut s = base.clone();
            s.render.mode = *mode;
            s.render.wavelengths = *wl;
            s.render.hoist = *hoist;
            let frame = render(&s, &|_| {})?.frame;
            let rl = if *mode == Mode::Rgb {
                &ref_lab_clipped
            } else {
                &ref_lab
            };
            let errors: Vec<f64> = frame
                .pixels
                .iter()
                .zip(rl)
                .map(|(p, r)| {
                    delta_e_cie2000(
                        lab_of_rgb(*p, *mode == Mode::Rgb),
                        *r,
                        ParametricFactors::REFERENCE,
                    )
                })
                .collect();
            let time = median_secs_lasting(reps, 0.05, || {
                black_box(render(&s, &|_| {}).unwrap());
            });
            let row = Row {
                group: "renderer",
                method: label.clone(),
                case: format!("{name} ({}×{})", s.image.width, s.image.height),
                max: errors.iter().copied().fold(0.0, f64::max),
                mean: errors.iter().sum::<f64>() / pixels as f64,
                time,
                items: 1,
            };
            per_method[k].push(row.clone());
            rows.push(row);
        }
        eprintln!("renderer: {name} done");
    }
    for r in per_method {
        rows.push(aggregate(&r, &format!("all {} scenes", SCENES.len())));
    }
    Ok(())
}

// ───────────────────────────── upsampling ─────────────────────────────

fn upsampling(rows: &mut Vec<Row>) -> Res<()> {
    let shape = SpectralShape::new(380.0, 780.0, 5.0)?;
    let wavelengths = shape.wavelengths();
    let grid: Vec<[f64; 3]> = (0..17 * 17 * 17)
        .map(|i| [i / 289, (i / 17) % 17, i % 17].map(|v| v as f64 / 16.0))
        .collect();
    let basis = Basis::srgb();
    let jakob = Jakob2019::srgb();
    for m in Method::ALL {
        upsample([0.5; 3], m, shape)?; // warm the lazy tables
        let errors: Vec<f64> = grid
            .iter()
            .map(|&c| Ok(upsample(c, m, shape)?.delta_e_2000))
            .collect::<Res<_>>()?;
        let mut out = vec![0.0; wavelengths.len()];
        let time = median_secs_lasting(5, 0.02, || {
            for &c in &grid {
                match m {
                    Method::Smits1999 => {
                        black_box(smits1999::rgb_to_sd_aligned(black_box(c), shape).unwrap());
                    }
                    Method::Mallett2019 => {
                        basis.values_into(black_box(c), &mut out).unwrap();
                        black_box(&out);
                    }
                    Method::Jakob2019 => {
                        jakob.lookup(black_box(c)).eval_into(&wavelengths, &mut out);
                        black_box(&out);
                    }
                }
            }
        }) / grid.len() as f64;
        rows.push(Row {
            group: "upsampling",
            method: m.to_string(),
            case: "sRGB 17³ grid".into(),
            max: errors.iter().copied().fold(0.0, f64::max),
            mean: errors.iter().sum::<f64>() / errors.len() as f64,
            time,
            items: errors.len(),
        });
    }
    Ok(())
}

// ───────────────────────────── chart ─────────────────────────────

const GROUPS: [(&str, RGBColor); 4] = [
    ("tristimulus reflectance", RGBColor(0, 114, 178)),
    ("tristimulus emission", RGBColor(204, 121, 167)),
    ("renderer", RGBColor(213, 94, 0)),
    ("upsampling", RGBColor(0, 158, 115)),
];

fn chart_rows(rows: &[Row]) -> Vec<Row> {
    let mut out = Vec::new();
    for (g, _) in GROUPS {
        let mut methods: Vec<String> = Vec::new();
        for r in rows.iter().filter(|r| r.group == g) {
            if !methods.contains(&r.method) {
                methods.push(r.method.clone());
            }
        }
        for m in methods {
            let of: Vec<Row> = rows
                .iter()
                .filter(|r| r.group == g && r.method == m)
                .cloned()
                .collect();
            // The renderer has its own "all" row; the others aggregate here.
            let all = of.iter().find(|r| r.case.starts_with("all")).cloned();
            out.push(all.unwrap_or_else(|| aggregate(&of, "all")));
        }
    }
    out
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, plotters::coord::Shift>, rows: &[Row]) -> Res<()>
where
    DB::ErrorType: 'static,
{
    root.fill(&WHITE)?;
    let pts = chart_rows(rows);
    let tmin = pts.iter().map(|r| r.time).fold(f64::INFINITY, f64::min);
    let tmax = pts.iter().map(|r| r.time).fold(0.0, f64::max);
    let emax = pts.iter().map(|r| r.max).fold(0.0, f64::max);
    let x0 = 10f64.powf(tmin.log10().floor());
    let x1 = 10f64.powf(tmax.log10().ceil() + 0.5);
    let y1 = 10f64.powf(emax.log10().ceil() + 0.3);
    let mut chart = ChartBuilder::on(root)
        .caption(
            "Error against time: max ΔE2000 vs each group's reference, time per item (one run)",
            (FAMILY, 26),
        )
        .margin(20)
        .x_label_area_size(60)
        .y_label_area_size(90)
        .build_cartesian_2d((x0..x1).log_scale(), (FLOOR / 2.0..y1).log_scale())?;
    chart
        .configure_mesh()
        .x_desc("time per item, s (log scale)")
        .y_desc(format!("max ΔE2000 (log; 0 plotted at {FLOOR:.0e})"))
        .axis_desc_style((FAMILY, 20))
        .label_style((FAMILY, 17))
        .x_label_formatter(&|v| format!("{v:.0e}"))
        .y_label_formatter(&|v| format!("{v:.0e}"))
        .draw()?;
    // Reference line: ΔE2000 = 1, about a just-noticeable difference.
    chart.draw_series(LineSeries::new(
        [(x0, 1.0), (x1, 1.0)],
        ShapeStyle::from(&RGBColor(150, 150, 150)).stroke_width(1),
    ))?;
    chart.draw_series(std::iter::once(Text::new(
        "ΔE2000 = 1",
        (x0 * 1.3, 1.25),
        (FAMILY, 15).into_font().color(&RGBColor(120, 120, 120)),
    )))?;
    for (g, colour) in GROUPS {
        let of: Vec<&Row> = pts.iter().filter(|r| r.group == g).collect();
        let style = ShapeStyle::from(&colour).filled();
        chart
            .draw_series(
                of.iter()
                    .map(|r| Circle::new((r.time, r.max.max(FLOOR)), 6, style)),
            )?
            .label(match g {
                "tristimulus reflectance" => {
                    "tristimulus: 24 ColorChecker × D65, A, FL11 (per spectrum)"
                }
                "tristimulus emission" => "tristimulus: 48 illuminants as emission (per spectrum)",
                "renderer" => "renderer modes: 10 example scenes vs 1 nm (per frame)",
                _ => "RGB upsampling: 17³ sRGB grid, round trip (per conversion)",
            })
            .legend(move |(x, y)| Circle::new((x, y), 6, style));
        for r in of {
            let (dx, dy) = label_offset(g, &r.method);
            let pos = if dx < 0 {
                Pos::new(HPos::Right, VPos::Center)
            } else {
                Pos::new(HPos::Left, VPos::Center)
            };
            let font = (FAMILY, 15).into_font().color(&colour).pos(pos);
            // A leader line when the label sits away from its marker.
            let lead = (dx.abs() > 14 || dy.abs() > 14).then(|| (dx - dx.signum() * 3, dy));
            let lead_style = ShapeStyle::from(&colour.mix(0.6)).stroke_width(1);
            chart.draw_series(std::iter::once(
                EmptyElement::at((r.time, r.max.max(FLOOR)))
                    + PathElement::new(lead.map_or(vec![], |l| vec![(0, 0), l]), lead_style)
                    + Text::new(r.method.clone(), (dx, dy), font),
            ))?;
        }
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::Coordinate(640, 420))
        .background_style(WHITE.mix(0.9))
        .border_style(BLACK)
        .label_font((FAMILY, 17))
        .draw()?;
    Ok(())
}

/// Pixel offset of a marker's label, left of it when dx < 0 (tuned by
/// looking at the chart: the zero-error markers share the floor, the
/// renderer's modes cluster at one frame time).
fn label_offset(group: &str, method: &str) -> (i32, i32) {
    let emission = group == "tristimulus emission";
    match (group, method) {
        (_, "Integration 1 nm") if emission => (-30, -26),
        (_, "Integration 5 nm") if emission => (-45, -50),
        (_, "Integration 1 nm") => (30, -26),
        (_, "Integration 5 nm") => (45, -50),
        (_, "rectangle sum (10 nm)") if emission => (10, -12),
        (_, "rectangle sum (10 nm)") => (10, 12),
        (_, "rectangle sum (raw 5 nm)") if emission => (10, 8),
        (_, "rectangle sum (raw 5 nm)") => (10, -8),
        ("renderer", "auto (400 hoisted)") => (-30, -30),
        ("renderer", "spectral 16" | "spectral 32" | "spectral 81") => (10, 0),
        ("renderer", "1 nm per-wavelength (reference)") => (14, -30),
        ("renderer", _) => (-10, 0),
        _ => (10, 0),
    }
}

fn chart(rows: &[Row], out: &str) -> Res<()> {
    plotters::style::register_font(FAMILY, FontStyle::Normal, FONT).map_err(|_| "font")?;
    let size = (1500, 900);
    {
        let png = format!("{out}.png");
        let root = BitMapBackend::new(&png, size).into_drawing_area();
        draw(&root, rows)?;
        root.present()?;
    }
    let mut svg = String::new();
    {
        let root = SVGBackend::with_string(&mut svg, size).into_drawing_area();
        draw(&root, rows)?;
        root.present()?;
    }
    std::fs::write(format!("{out}.svg"), svg)?;
    Ok(())
}

fn main() -> Res<()> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let out = args
        .iter()
        .find(|a| !a.starts_with("--"))
        .cloned()
        .unwrap_or_else(|| "docs/tradeoff".into());
    // --quick: quarter-size frames and one repeat, for development.
    let quick = args.iter().any(|a| a == "--quick");
    let started = Instant::now();
    let mut rows = Vec::new();
    tristimulus(&mut rows)?;
    eprintln!(
        "tristimulus: done ({:.1} s)",
        started.elapsed().as_secs_f64()
    );
    upsampling(&mut rows)?;
    eprintln!(
        "upsampling: done ({:.1} s)",
        started.elapsed().as_secs_f64()
    );
    renderer(
        &mut rows,
        if quick { 0.25 } else { 1.0 },
        if quick { 1 } else { 5 },
    )?;
    eprintln!("renderer: done ({:.1} s)", started.elapsed().as_secs_f64());

    let mut csv = String::from("group,method,case,max_de2000,mean_de2000,time_s_per_item,items\n");
    for r in &rows {
        writeln!(
            csv,
            "{},{},{},{:.6e},{:.6e},{:.4e},{}",
            r.group, r.method, r.case, r.max, r.mean, r.time, r.items
        )?;
    }
    std::fs::write(format!("{out}.csv"), &csv)?;
    chart(&rows, &out)?;
    for r in chart_rows(&rows) {
        println!(
            "{:<24} {:<26} max {:>10.3e} mean {:>10.3e}  {:>10.3e} s/item",
            r.group, r.method, r.max, r.mean, r.time
        );
    }
    eprintln!("total {:.1} s", started.elapsed().as_secs_f64());
    Ok(())
}

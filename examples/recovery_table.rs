//! The recovery failure table (issue 4): for Smits 1999, Mallett-Yuksel
//! 2019 and Jakob-Hanika 2019, through the front door
//! `prism::recovery::upsample` on 380–780 nm @ 5 nm —
//!
//! * round-trip ΔE2000 max / mean (each method's own pipeline, see
//!   `prism::recovery`),
//! * the spectra's value range and the fraction that is not a reflectance
//!   (outside [0, 1] by more than 1e-6),
//! * the fraction `upsample_bounded(…, 0.01)` refuses,
//! * median time per conversion (median of 7 repeats, one thread): the
//!   front door (spectrum + range + ΔE) and the spectrum alone,
//!
//! over the 17³ grid of the sRGB cube and over an out-of-gamut set (BT.2020
//! primaries and secondaries in linear sRGB, negative components, values > 1,
//! spectral-locus colours). Writes `docs/recovery_table.csv` and
//! `docs/recovery_table.md`.
//!
//! ```sh
//! cargo run --release --example recovery_table
//! ```

use std::fmt::Write as _;
use std::hint::black_box;
use std::time::Instant;

use prism::colorimetry::Observer;
use prism::models::rgb;
use prism::recovery::jakob2019::Jakob2019;
use prism::recovery::mallett2019::Basis;
use prism::recovery::{Method, smits1999, upsample, upsample_bounded};
use prism::spectra::SpectralShape;

const BOUND: f64 = 0.01;
const REPEATS: usize = 7;

fn grid17() -> Vec<[f64; 3]> {
    let mut g = Vec::with_capacity(4913);
    for i in 0..17 {
        for j in 0..17 {
            for k in 0..17 {
                g.push([i, j, k].map(|v| v as f64 / 16.0));
            }
        }
    }
    g
}

/// BT.2020 primaries and secondaries, negative components, values > 1,
/// spectral-locus colours — all as linear sRGB.
fn out_of_gamut() -> Vec<(String, [f64; 3])> {
    let bt2020 = rgb::colourspace("BT.2020").unwrap();
    let srgb = rgb::colourspace("sRGB").unwrap();
    let mut v = Vec::new();
    for (name, c) in [
        ("BT.2020 red", [1.0, 0.0, 0.0]),
        ("BT.2020 green", [0.0, 1.0, 0.0]),
        ("BT.2020 blue", [0.0, 0.0, 1.0]),
        ("BT.2020 yellow", [1.0, 1.0, 0.0]),
        ("BT.2020 cyan", [0.0, 1.0, 1.0]),
        ("BT.2020 magenta", [1.0, 0.0, 1.0]),
    ] {
        v.push((name.to_string(), srgb.xyz_to_rgb(bt2020.rgb_to_xyz(c))));
    }
    for c in [
        [-0.1, 0.5, 0.5],
        [0.5, -0.2, 0.3],
        [0.3, 0.3, -0.25],
        [-0.05, -0.05, 0.4],
        [-0.5, 0.2, 0.2],
    ] {
        v.push(("negative".to_string(), c));
    }
    for c in [
        [1.5, 1.2, 1.1],
        [2.0, 2.0, 2.0],
        [1.2, 0.3, 0.1],
        [0.2, 1.4, 0.2],
        [4.0, 0.5, 0.5],
    ] {
        v.push(("above one".to_string(), c));
    }
    // Monochromatic light at λ (CIE 1931), scaled to largest component 1.
    let cmfs = Observer::Cie1931.cmfs();
    for l in [450usize, 470, 490, 510, 530, 550, 570, 590, 610, 630] {
        let xyz = cmfs.components().map(|c| c[l - 360]);
        let c = srgb.xyz_to_rgb(xyz);
        let m = c.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        v.push((format!("{l} nm"), c.map(|x| x / m)));
    }
    v
}

struct Row {
    method: Method,
    set: &'static str,
    n: usize,
    de_max: f64,
    de_mean: f64,
    value_min: f64,
    value_max: f64,
    non_physical: f64,
    refused: f64,
    ns_front_door: f64,
    ns_spectrum: f64,
}

/// Median over `REPEATS` of the time per element of `f` over `inputs`,
/// each repeat at least ~20 ms.
fn median_ns(inputs: &[[f64; 3]], mut f: impl FnMut([f64; 3])) -> f64 {
    let t = Instant::now();
    for &rgb in inputs {
        f(rgb);
    }
    let once = t.elapsed().as_secs_f64();
    let loops = ((0.02 / once.max(1e-9)).ceil() as usize).max(1);
    let mut times: Vec<f64> = (0..REPEATS)
        .map(|_| {
            let t = Instant::now();
            for _ in 0..loops {
                for &rgb in inputs {
                    f(black_box(rgb));
                }
            }
            t.elapsed().as_secs_f64() * 1e9 / (loops * inputs.len()) as f64
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[REPEATS / 2]
}

/// The spectrum on 380–780 @ 5 nm without the round trip: the per-texel
/// paths (Smits aligned linearly from its 10 bins; Mallett's basis, native
/// on that grid; Jakob's table lookup and sigmoid at 81 wavelengths).
fn spectrum_only(method: Method, shape: SpectralShape) -> impl FnMut([f64; 3]) {
    let wavelengths = shape.wavelengths();
    let mut out = vec![0.0; wavelengths.len()];
    let basis = Basis::srgb();
    let jakob = Jakob2019::srgb();
    move |rgb| match method {
        Method::Smits1999 => {
            black_box(smits1999::rgb_to_sd_aligned(rgb, shape).unwrap());
        }
        Method::Mallett2019 => {
            basis.values_into(rgb, &mut out).unwrap();
            black_box(&out);
        }
        Method::Jakob2019 => {
            jakob.lookup(rgb).eval_into(&wavelengths, &mut out);
            black_box(&out);
        }
    }
}

fn measure(method: Method, set: &'static str, inputs: &[[f64; 3]], shape: SpectralShape) -> Row {
    let mut row = Row {
        method,
        set,
        n: inputs.len(),
        de_max: 0.0,
        de_mean: 0.0,
        value_min: f64::INFINITY,
        value_max: f64::NEG_INFINITY,
        non_physical: 0.0,
        refused: 0.0,
        ns_front_door: 0.0,
        ns_spectrum: 0.0,
    };
    let n = inputs.len() as f64;
    for &rgb in inputs {
        let r = upsample(rgb, method, shape).unwrap();
        row.de_max = row.de_max.max(r.delta_e_2000);
        row.de_mean += r.delta_e_2000 / n;
        row.value_min = row.value_min.min(r.min);
        row.value_max = row.value_max.max(r.max);
        row.non_physical += f64::from(u8::from(!r.is_reflectance())) / n;
        row.refused += f64::from(u8::from(
            upsample_bounded(rgb, method, shape, BOUND).is_err(),
        )) / n;
    }
    row.ns_front_door = median_ns(inputs, |rgb| {
        black_box(upsample(rgb, method, shape).unwrap());
    });
    row.ns_spectrum = median_ns(inputs, spectrum_only(method, shape));
    row
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let shape = SpectralShape::new(380.0, 780.0, 5.0)?;
    let grid = grid17();
    let oog = out_of_gamut();
    let oog_rgb: Vec<[f64; 3]> = oog.iter().map(|(_, c)| *c).collect();
    // Warm the lazily built tables and pipelines.
    for m in Method::ALL {
        upsample([0.5; 3], m, shape)?;
    }
    let mut rows = Vec::new();
    for m in Method::ALL {
        rows.push(measure(m, "sRGB 17³ grid", &grid, shape));
        rows.push(measure(m, "out of gamut", &oog_rgb, shape));
        eprintln!("{m}: done");
    }

    let mut csv = String::from(
        "method,set,n,delta_e_2000_max,delta_e_2000_mean,value_min,value_max,\
         fraction_non_physical,fraction_refused_bounded_0.01,ns_per_conversion_front_door,\
         ns_per_conversion_spectrum_only\n",
    );
    for r in &rows {
        writeln!(
            csv,
            "{},{},{},{:.6e},{:.6e},{:.6},{:.6},{:.4},{:.4},{:.0},{:.0}",
            r.method,
            r.set,
            r.n,
            r.de_max,
            r.de_mean,
            r.value_min,
            r.value_max,
            r.non_physical,
            r.refused,
            r.ns_front_door,
            r.ns_spectrum
        )?;
    }
    std::fs::write("docs/recovery_table.csv", &csv)?;

    let get = |m: Method, set: &str| rows.iter().find(|r| r.method == m && r.set == set).unwrap();
    let (g, o) = ("sRGB 17³ grid", "out of gamut");
    let mut md = String::new();
    writeln!(md, "# RGB → spectrum: round trip, value range, time\n")?;
    writeln!(
        md,
        "Written by `cargo run --release --example recovery_table` (also \
         [`recovery_table.csv`](recovery_table.csv)). Every conversion goes through \
         `prism::recovery::upsample(rgb, method, 380–780 nm @ 5 nm)`; ΔE2000 is each \
         method's round trip RGB → spectrum → XYZ → RGB in its own pipeline (Smits: \
         illuminant E, colour-science's; Mallett-Yuksel: the paper's D65 at 5 nm; \
         Jakob-Hanika: D65 at 1 nm, table lookup unrefined — see `prism::recovery`). \
         *Non-physical* = the spectrum leaves [0, 1] by more than 1e-6; *refused* = \
         `upsample_bounded(…, {BOUND})` returns an error (ΔE2000 > {BOUND} after Jakob's \
         refit, or non-physical).\n"
    )?;
    writeln!(
        md,
        "Out-of-gamut set ({} colours, linear sRGB): BT.2020 primaries and secondaries, \
         5 with negative components, 5 with components > 1, 10 spectral-locus colours \
         (450–630 nm, scaled to largest component 1).\n",
        oog.len()
    )?;
    writeln!(
        md,
        "| method | set | ΔE2000 max | ΔE2000 mean | values min … max | non-physical | \
         refused (ΔE ≤ {BOUND}) | ns / conversion (front door) | ns / conversion (spectrum only) |"
    )?;
    writeln!(md, "|---|---|---|---|---|---|---|---|---|")?;
    let de = |v: f64| {
        if v != 0.0 && v.abs() < 1e-3 {
            format!("{v:.1e}")
        } else {
            format!("{v:.3}")
        }
    };
    for r in &rows {
        writeln!(
            md,
            "| {} | {} ({}) | {} | {} | {:.3} … {:.3} | {:.1} % | {:.1} % | {:.0} | {:.0} |",
            r.method,
            r.set,
            r.n,
            de(r.de_max),
            de(r.de_mean),
            r.value_min,
            r.value_max,
            100.0 * r.non_physical,
            100.0 * r.refused,
            r.ns_front_door,
            r.ns_spectrum
        )?;
    }
    let (sg, so) = (get(Method::Smits1999, g), get(Method::Smits1999, o));
    let (mg, mo) = (get(Method::Mallett2019, g), get(Method::Mallett2019, o));
    let (jg, jo) = (get(Method::Jakob2019, g), get(Method::Jakob2019, o));
    writeln!(
        md,
        "\n**Reading.** Inside the sRGB cube Mallett-Yuksel is exact (ΔE2000 ≤ {}) and \
         always a reflectance; Jakob-Hanika's table lookup misses by at most {} (mean {}), \
         and its bounded variant refuses {:.1} % of the grid at {BOUND} (the misses are \
         refitted); Smits is approximate (max {}, mean {}) and its red and cyan bases \
         exceed 1 (max {:.4}, {:.1} % of the grid non-physical). Outside the gamut the \
         failures differ in kind: Mallett-Yuksel keeps the colour (round trip ≤ {}) but \
         its spectrum leaves [0, 1] ({:.2} … {:.2}, {:.0} % of the set non-physical); \
         Smits both misses the colour (ΔE2000 up to {:.1}, mean {:.1}) and leaves [0, 1] \
         ({:.2} … {:.2}, {:.0} %); Jakob-Hanika stays a reflectance ({:.3} … {:.3}) and \
         misses the colour instead (ΔE2000 up to {:.1}, mean {:.1}, from the table). Every \
         miss is in the result (`delta_e_2000`, `min`/`max`), and `upsample_bounded` \
         refuses {:.0} % / {:.0} % / {:.0} % of the out-of-gamut set (Smits / Mallett / \
         Jakob; Jakob's refit reaches the few colours of the set that a reflectance can). \
         Per conversion, Mallett-Yuksel's basis is the cheapest spectrum, Jakob's lookup \
         + 81 sigmoids next, Smits (aligned from 10 bins) the dearest; the front door adds \
         the round trip (for Jakob one 471-band integration) and, for Smits and Mallett, \
         the alignment to the requested shape. Times are medians of {REPEATS} repeats, one \
         thread, release build, on a shared 2-core machine: read the ratios, not the \
         absolute values.",
        de(mg.de_max),
        de(jg.de_max),
        de(jg.de_mean),
        100.0 * jg.refused,
        de(sg.de_max),
        de(sg.de_mean),
        sg.value_max,
        100.0 * sg.non_physical,
        de(mo.de_max),
        mo.value_min,
        mo.value_max,
        100.0 * mo.non_physical,
        so.de_max,
        so.de_mean,
        so.value_min,
        so.value_max,
        100.0 * so.non_physical,
        jo.value_min,
        jo.value_max,
        jo.de_max,
        jo.de_mean,
        100.0 * so.refused,
        100.0 * mo.refused,
        100.0 * jo.refused,
    )?;
    std::fs::write("docs/recovery_table.md", &md)?;
    print!("{md}");
    Ok(())
}

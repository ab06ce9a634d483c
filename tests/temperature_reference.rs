//! Cross-check of `prism::temperature` against colour-science 0.4.7.
//!
//! Every expected number comes from colour-science, committed in
//! `tests/reference/colour_temperature.json` by
//! `tests/reference/generate_colour_temperature.py`; none comes from prism.
//! Cases are built at known (CCT, Duv) positions with colour's own forward
//! functions, so each can be classified — by that construction, or by
//! colour's own answer where the method returns a Duv — as inside prism's
//! documented domain (compare with colour) or outside it (prism must return
//! `Err(OutOfDomain)`, whatever colour returned). Cases within a thin band
//! around a domain boundary (1e−3 relative in CCT, 1e−4 in Duv), where the
//! classification and prism's own decision may legitimately differ, are
//! skipped and counted.
//!
//! Run with `--nocapture` to see the worst deviations per method.

use std::sync::OnceLock;

use prism::Error;
use prism::models::cie_ucs::xy_to_uv;
use prism::temperature::{
    CctDuv, cie_d, hernandez1999, mccamy1992, ohno2013, planck1900, planckian_locus_nearest,
    robertson1968,
};
use serde_json::Value;

mod common;
use common::json;

fn reference() -> &'static Value {
    static CELL: OnceLock<Value> = OnceLock::new();
    CELL.get_or_init(|| json(include_str!("reference/colour_temperature.json")))
}

fn cases(key: &str) -> &'static [Value] {
    reference()[key].as_array().expect("case list")
}

/// A number (JSON null, colour's NaN/inf, as NaN).
fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or(f64::NAN)
}

fn pair(v: &Value) -> [f64; 2] {
    let a = v.as_array().expect("pair");
    [num(&a[0]), num(&a[1])]
}

fn is_out_of_domain<T: std::fmt::Debug>(r: &prism::Result<T>) -> bool {
    matches!(r, Err(Error::OutOfDomain { .. }))
}

/// Largest deviation seen, with the case that produced it.
#[derive(Default)]
struct Worst {
    value: f64,
    at: String,
}

impl Worst {
    fn see(&mut self, value: f64, at: impl FnOnce() -> String) {
        if value > self.value || value.is_nan() {
            self.value = value;
            self.at = at();
        }
    }
}

/// Relative difference |a − b| / |b|.
fn rel(a: f64, b: f64) -> f64 {
    (a - b).abs() / b.abs()
}

/// max(|a₀ − b₀|, |a₁ − b₁|).
fn max_abs_diff(a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - b[0]).abs().max((a[1] - b[1]).abs())
}

/// Where a constructed case lies relative to a domain `lo..=hi` K × |Duv| ≤ `duv_max`.
#[derive(Debug, PartialEq)]
enum Side {
    Inside,
    Outside,
    Boundary,
}

fn classify(cct: f64, duv: f64, lo: f64, hi: f64, duv_max: f64) -> Side {
    const T_MARGIN: f64 = 1e-3; // relative
    const DUV_MARGIN: f64 = 1e-4;
    if cct >= lo * (1.0 + T_MARGIN)
        && cct <= hi * (1.0 - T_MARGIN)
        && duv.abs() <= duv_max - DUV_MARGIN
    {
        Side::Inside
    } else if cct < lo * (1.0 - T_MARGIN)
        || cct > hi * (1.0 + T_MARGIN)
        || duv.abs() >= duv_max + DUV_MARGIN
    {
        Side::Outside
    } else {
        Side::Boundary
    }
}

// ---------------------------------------------------------------------------
// Ohno 2013
// ---------------------------------------------------------------------------

/// `ohno2013::uv_to_cct_duv` equals colour's `uv_to_CCT_Ohno2013` (default
/// table 1000–100 000 K, spacing 1.001, CIE 1931 2° at 360–780 nm) on every
/// case colour places inside the domain (1000–100 000 K, |Duv| ≤ 0.05):
/// random (|Duv| ≤ 0.05, mostly the parabolic branch), near the locus
/// (|Duv| < 0.002, triangular branch) and exact table rows.
/// Tolerance: CCT 1e−6 relative (the bound; seen ≤ 5e−8, ≤ 1e−10
/// below 20 000 K); Duv 2e−9 absolute (seen ≤ 5e−10).
#[test]
fn ohno2013_uv_to_cct_matches_colour() {
    let (mut wc, mut wd, mut n) = (Worst::default(), Worst::default(), 0);
    for c in cases("ohno2013_uv_to_cct") {
        let uv = pair(&c["uv"]);
        let [cct, duv] = pair(&c["colour"]);
        if classify(cct, duv, 1000.0, 100000.0, 0.05) != Side::Inside {
            continue;
        }
        let got = ohno2013::uv_to_cct_duv(uv).unwrap_or_else(|e| panic!("{uv:?}: {e}"));
        let (ec, ed) = (rel(got.cct, cct), (got.duv - duv).abs());
        wc.see(ec, || format!("{uv:?}: prism {got:?}, colour {cct} {duv}"));
        wd.see(ed, || format!("{uv:?}: prism {got:?}, colour {cct} {duv}"));
        assert!(
            ec <= 1e-6,
            "CCT {uv:?}: prism {got:?}, colour ({cct}, {duv})"
        );
        assert!(
            ed <= 2e-9,
            "Duv {uv:?}: prism {got:?}, colour ({cct}, {duv})"
        );
        n += 1;
    }
    println!(
        "Ohno 2013 uv→CCT: {n} cases, worst CCT rel {:.2e} ({}), Duv abs {:.2e} ({})",
        wc.value, wc.at, wd.value, wd.at
    );
    assert!(n >= 1000, "only {n} in-domain cases");
}

/// `ohno2013::uv_to_cct_duv` returns `Err(OutOfDomain)` where colour's own
/// answer is outside 1000–100 000 K or |Duv| > 0.05 (off the locus, beyond
/// either end of the table — colour only warns there), and for NaN / ±∞.
#[test]
fn ohno2013_uv_to_cct_rejects_out_of_domain() {
    let mut n = 0;
    for c in cases("ohno2013_uv_to_cct") {
        let uv = pair(&c["uv"]);
        let [cct, duv] = pair(&c["colour"]);
        if classify(cct, duv, 1000.0, 100000.0, 0.05) == Side::Outside {
            let r = ohno2013::uv_to_cct_duv(uv);
            assert!(is_out_of_domain(&r), "{uv:?} (colour {cct}, {duv}): {r:?}");
            n += 1;
        }
    }
    for bad in [
        [f64::NAN, 0.3],
        [0.2, f64::INFINITY],
        [f64::NEG_INFINITY, 0.3],
    ] {
        assert!(is_out_of_domain(&ohno2013::uv_to_cct_duv(bad)));
        assert!(is_out_of_domain(&ohno2013::xy_to_cct_duv(bad)));
    }
    println!("Ohno 2013 uv→CCT: {n} out-of-domain cases rejected");
    assert!(n >= 150, "only {n} out-of-domain cases");
}

/// `ohno2013::cct_to_uv` / `cct_to_xy` equal colour's `CCT_to_uv_Ohno2013`
/// (and `UCS_uv_to_xy` of it) for 1000–100 000 K, |Duv| ≤ 0.05, endpoints
/// included; outside that, `Err(OutOfDomain)`.
///
/// Tolerance, absolute in u, v, x and y: 1e−12 + |Duv| · 4e−15 / h, with h
/// the length of colour's 0.01 K chord uv(T) − uv(T + 0.01 K) that sets the
/// normal. colour subtracts two uv that carry the last-bit noise of its BLAS
/// sums, so its normal's direction is off by up to ~(a few ulps of uv)/h:
/// a few 1e−10 in uv at 5000–8000 K and Duv 0.05, growing to ~1e−7 at
/// 100 000 K (h ≈ 6e−11). prism forms the chord without that cancellation
/// (`planck1900::chord`). Up to 8000 K every case is also within 1e−9 (the
/// issue's bound for CCT → xy).
#[test]
fn ohno2013_cct_to_uv_matches_colour() {
    let (mut w, mut w_scaled, mut n, mut rejected) = (Worst::default(), Worst::default(), 0, 0);
    for c in cases("ohno2013_cct_to_uv") {
        let (cct, duv) = (num(&c["cct"]), num(&c["duv"]));
        let (uv, xy, h) = (pair(&c["uv"]), pair(&c["xy"]), num(&c["chord"]));
        if (1000.0..=100000.0).contains(&cct) && duv.abs() <= 0.05 {
            let got = ohno2013::cct_to_uv(cct, duv).unwrap();
            let got_xy = ohno2013::cct_to_xy(cct, duv).unwrap();
            let e = max_abs_diff(got, uv).max(max_abs_diff(got_xy, xy));
            let tol = 1e-12 + duv.abs() * 4e-15 / h;
            w.see(e, || {
                format!("{cct} K, {duv}: prism {got:?}, colour {uv:?}")
            });
            w_scaled.see(e / tol, || format!("{cct} K, {duv}"));
            assert!(
                e <= tol,
                "{cct} K, {duv}: prism {got:?} {got_xy:?}, colour {uv:?} {xy:?}, tol {tol:.1e}"
            );
            if cct <= 8000.0 {
                assert!(e <= 1e-9, "{cct} K, {duv}: {e:.1e}");
            }
            n += 1;
        } else {
            assert!(
                is_out_of_domain(&ohno2013::cct_to_uv(cct, duv)),
                "{cct} {duv}"
            );
            rejected += 1;
        }
    }
    assert!(is_out_of_domain(&ohno2013::cct_to_uv(f64::NAN, 0.0)));
    assert!(is_out_of_domain(&ohno2013::cct_to_uv(6500.0, f64::NAN)));
    println!(
        "Ohno 2013 CCT→uv: {n} cases, worst {:.2e} ({}), worst error / tolerance {:.2} ({}); {rejected} rejected",
        w.value, w.at, w_scaled.value, w_scaled.at
    );
    assert!(n >= 1000 && rejected >= 4);
}

/// `planck1900::cct_to_uv` equals colour's `CCT_to_uv_Planck1900` (Planck's
/// law × CIE 1931 2° at 360–780 nm) from 100 K to 10⁷ K.
/// Tolerance: 1e−13 absolute in u and v.
#[test]
fn planck1900_matches_colour() {
    let mut w = Worst::default();
    for c in cases("planck1900_cct_to_uv") {
        let cct = num(&c["cct"]);
        let uv = pair(&c["uv"]);
        let got = planck1900::cct_to_uv(cct).unwrap();
        let e = max_abs_diff(got, uv);
        w.see(e, || format!("{cct} K"));
        assert!(e <= 1e-13, "{cct} K: prism {got:?}, colour {uv:?}");
    }
    for bad in [f64::NAN, f64::INFINITY, 99.0, 0.0, -5.0] {
        assert!(is_out_of_domain(&planck1900::cct_to_uv(bad)), "{bad}");
    }
    println!("Planck 1900 CCT→uv: worst {:.2e} ({})", w.value, w.at);
}

/// The domain judge of the closed forms, `planckian_locus_nearest`, agrees
/// with where colour's `CCT_to_uv_Ohno2013` put the case (and with colour's
/// Ohno 2013 answer): Duv to 2e−7 absolute, CCT to 5e−5 relative over
/// 1000–100 000 K, |Duv| ≤ 0.05 (seen: 5e−8 and 1e−5, the accuracy of
/// colour's Ohno itself) — far inside the classification margins (1e−3
/// relative, 1e−4 in Duv) used below.
#[test]
fn planckian_locus_nearest_agrees_with_colour_ohno() {
    let (mut wc, mut wd) = (Worst::default(), Worst::default());
    for c in cases("ohno2013_uv_to_cct") {
        let uv = pair(&c["uv"]);
        let [cct, duv] = pair(&c["colour"]);
        if classify(cct, duv, 1000.0, 100000.0, 0.05) != Side::Inside {
            continue;
        }
        let p: CctDuv = planckian_locus_nearest(uv).unwrap();
        wc.see(rel(p.cct, cct), || format!("{uv:?}"));
        wd.see((p.duv - duv).abs(), || format!("{uv:?}"));
        assert!(
            rel(p.cct, cct) <= 5e-5,
            "{uv:?}: {p:?} vs colour ({cct}, {duv})"
        );
        assert!(
            (p.duv - duv).abs() <= 2e-7,
            "{uv:?}: {p:?} vs colour ({cct}, {duv})"
        );
    }
    println!(
        "Planckian-locus judge vs colour Ohno: CCT rel {:.2e} ({}), Duv {:.2e} ({})",
        wc.value, wc.at, wd.value, wd.at
    );
}

// ---------------------------------------------------------------------------
// Robertson 1968
// ---------------------------------------------------------------------------

/// `robertson1968::uv_to_cct_duv` equals colour's `uv_to_CCT_Robertson1968`
/// for chromaticities built on Robertson's own isotemperature lines at
/// 10–600 mired and |Duv| ≤ 0.05. Tolerance: CCT 1e−9 relative, Duv 1e−9
/// absolute (same algorithm, same table).
#[test]
fn robertson1968_uv_to_cct_matches_colour() {
    let (mut wc, mut wd, mut n) = (Worst::default(), Worst::default(), 0);
    for c in cases("robertson1968_uv_to_cct") {
        let uv = pair(&c["uv"]);
        let [cct, duv] = pair(&c["colour"]);
        if c["kind"] == "beyond_table" || classify(cct, duv, 1e6 / 600.0, 1e5, 0.05) != Side::Inside
        {
            continue;
        }
        let got = robertson1968::uv_to_cct_duv(uv).unwrap_or_else(|e| panic!("{uv:?}: {e}"));
        let (ec, ed) = (rel(got.cct, cct), (got.duv - duv).abs());
        wc.see(ec, || format!("{uv:?}"));
        wd.see(ed, || format!("{uv:?}"));
        assert!(
            ec <= 1e-9 && ed <= 1e-9,
            "{uv:?}: prism {got:?}, colour ({cct}, {duv})"
        );
        n += 1;
    }
    println!(
        "Robertson 1968 uv→CCT: {n} cases, worst CCT rel {:.2e} ({}), Duv {:.2e} ({})",
        wc.value, wc.at, wd.value, wd.at
    );
    assert!(n >= 950, "only {n} cases");
}

/// `robertson1968::uv_to_cct_duv` returns `Err(OutOfDomain)` off the locus
/// (|Duv| > 0.05) and beyond the table's 10–600 mired, where colour returns
/// clamped temperatures (exactly 1666.67 K or 100 000 K); and for NaN / ±∞.
#[test]
fn robertson1968_uv_to_cct_rejects_out_of_domain() {
    let (mut n, mut clamped) = (0, 0);
    for c in cases("robertson1968_uv_to_cct") {
        let uv = pair(&c["uv"]);
        let [cct, duv] = pair(&c["colour"]);
        let built = num(&c["cct"]);
        let outside = match c["kind"].as_str() {
            Some("beyond_table") => !(1e6 / 600.0 * 0.999..=1e5 * 1.001).contains(&built),
            _ => classify(cct, duv, 1e6 / 600.0, 1e5, 0.05) == Side::Outside,
        };
        if outside {
            let r = robertson1968::uv_to_cct_duv(uv);
            assert!(is_out_of_domain(&r), "{uv:?} (colour {cct}, {duv}): {r:?}");
            n += 1;
            if cct == 1e5 || cct == 1e6 / 600.0 {
                clamped += 1;
            }
        }
    }
    assert!(is_out_of_domain(&robertson1968::uv_to_cct_duv([
        f64::NAN,
        0.3
    ])));
    assert!(is_out_of_domain(&robertson1968::xy_to_cct_duv([
        0.3,
        f64::INFINITY
    ])));
    println!(
        "Robertson 1968 uv→CCT: {n} out-of-domain cases rejected ({clamped} clamped by colour)"
    );
    assert!(n >= 190 && clamped >= 90);
}

/// `robertson1968::cct_to_uv` equals colour's `CCT_to_uv_Robertson1968` for
/// 0–600 mired (1666.67 K to 10⁹ K) and |Duv| ≤ 0.05, and errs below
/// 1666.67 K, beyond |Duv| 0.05 and for NaN. Tolerance: 1e−12 absolute.
#[test]
fn robertson1968_cct_to_uv_matches_colour() {
    let (mut w, mut n, mut rejected) = (Worst::default(), 0, 0);
    for c in cases("robertson1968_cct_to_uv") {
        let (cct, duv) = (num(&c["cct"]), num(&c["duv"]));
        let uv = pair(&c["uv"]);
        if 1e6 / cct <= 600.0 && duv.abs() <= 0.05 {
            let got = robertson1968::cct_to_uv(cct, duv).unwrap();
            let e = max_abs_diff(got, uv);
            w.see(e, || format!("{cct} K {duv}"));
            assert!(e <= 1e-12, "{cct} K, {duv}: prism {got:?}, colour {uv:?}");
            n += 1;
        } else {
            assert!(
                is_out_of_domain(&robertson1968::cct_to_uv(cct, duv)),
                "{cct} {duv}"
            );
            rejected += 1;
        }
    }
    assert!(is_out_of_domain(&robertson1968::cct_to_uv(f64::NAN, 0.0)));
    assert!(is_out_of_domain(&robertson1968::cct_to_uv(
        f64::INFINITY,
        0.0
    )));
    println!(
        "Robertson 1968 CCT→uv: {n} cases, worst {:.2e} ({}); {rejected} rejected",
        w.value, w.at
    );
    assert!(n >= 1000 && rejected >= 2);
}

// ---------------------------------------------------------------------------
// McCamy 1992, Hernández-Andrés 1999
// ---------------------------------------------------------------------------

/// Shared check of a closed-form xy → CCT method against colour: inside the
/// domain (by construction) prism equals colour to 1e−9 relative and stays
/// within `max_dev` (relative) of the Planckian CCT the case was built at;
/// outside, `Err(OutOfDomain)`.
fn closed_form(
    key: &str,
    name: &str,
    f: fn([f64; 2]) -> prism::Result<f64>,
    (lo, hi, duv_max): (f64, f64, f64),
    max_dev: f64,
) {
    let (mut w, mut dev) = (Worst::default(), Worst::default());
    let (mut n, mut rejected, mut skipped) = (0, 0, 0);
    for c in cases(key) {
        let xy = pair(&c["xy"]);
        let (cct, duv) = (num(&c["cct"]), num(&c["duv"]));
        let expected = num(&c["colour"]);
        match classify(cct, duv, lo, hi, duv_max) {
            Side::Inside => {
                let got = f(xy).unwrap_or_else(|e| panic!("{name} {xy:?} ({cct} K, {duv}): {e}"));
                let e = rel(got, expected);
                w.see(e, || format!("{xy:?}"));
                dev.see(rel(got, cct), || {
                    format!("{cct:.0} K, Duv {duv:.4}: {got:.0} K")
                });
                assert!(e <= 1e-9, "{name} {xy:?}: prism {got}, colour {expected}");
                n += 1;
            }
            Side::Outside => {
                let r = f(xy);
                assert!(
                    is_out_of_domain(&r),
                    "{name} {xy:?} ({cct} K, {duv}): {r:?}"
                );
                rejected += 1;
            }
            Side::Boundary => skipped += 1,
        }
    }
    println!(
        "{name}: {n} cases, worst vs colour {:.2e} ({}); worst vs Planckian CCT {:.3} ({}); {rejected} rejected, {skipped} on the boundary",
        w.value, w.at, dev.value, dev.at
    );
    assert!(dev.value <= max_dev, "{name}: documented accuracy exceeded");
    assert!(
        n >= 400 && rejected >= 300,
        "{name}: {n} compared, {rejected} rejected"
    );
    for bad in [
        [f64::NAN, 0.3],
        [0.3, f64::NAN],
        [f64::INFINITY, 0.3],
        [0.3, f64::NEG_INFINITY],
    ] {
        assert!(is_out_of_domain(&f(bad)), "{name} {bad:?}");
    }
}

/// McCamy 1992 vs colour's `xy_to_CCT_McCamy1992`: 1e−9 relative inside
/// 2000–12 500 K, |Duv| ≤ 0.02; within 4 % of the Planckian CCT there (the
/// documented accuracy); `Err(OutOfDomain)` outside and for NaN / ±∞.
#[test]
fn mccamy1992_matches_colour_inside_and_errs_outside() {
    closed_form(
        "mccamy1992",
        "McCamy 1992",
        mccamy1992::xy_to_cct,
        (
            mccamy1992::CCT_MIN,
            mccamy1992::CCT_MAX,
            mccamy1992::DUV_MAX,
        ),
        0.04,
    );
}

/// Hernández-Andrés 1999 vs colour's `xy_to_CCT_Hernandez1999` (both
/// coefficient sets): 1e−9 relative inside 3000–800 000 K, |Duv| ≤ 0.02;
/// within 35 % of the Planckian CCT there (the documented accuracy, set by the
/// second set above 100 000 K); `Err(OutOfDomain)` outside and for NaN / ±∞.
#[test]
fn hernandez1999_matches_colour_inside_and_errs_outside() {
    closed_form(
        "hernandez1999",
        "Hernandez-Andres 1999",
        hernandez1999::xy_to_cct,
        (
            hernandez1999::CCT_MIN,
            hernandez1999::CCT_MAX,
            hernandez1999::DUV_MAX,
        ),
        0.35,
    );
}

// ---------------------------------------------------------------------------
// CIE D (daylight locus)
// ---------------------------------------------------------------------------

/// Distance in xy from `xy` to the daylight locus at `cct` (prism's
/// `cie_d::cct_to_xy`, itself equal to colour's `CCT_to_xy_CIE_D` to 2e−16).
fn daylight_distance(xy: [f64; 2], cct: f64) -> f64 {
    let p = cie_d::cct_to_xy(cct.clamp(4000.0, 25000.0)).unwrap();
    ((p[0] - xy[0]).powi(2) + (p[1] - xy[1]).powi(2)).sqrt()
}

/// `cie_d::xy_to_cct` vs colour's `xy_to_CCT_CIE_D` (a Nelder–Mead search for
/// the daylight-locus point nearest in xy) on chromaticities moved off the
/// locus along its uv normal (|offset| ≤ 0.016), Planckian chromaticities and
/// exact locus points. Inside the domain (nearest point 4000–25 000 K, ≤ 0.01
/// from it in uv), tolerances, relative:
/// - on the locus, 1e−9 against colour's search run to convergence (x
///   tolerance 1e−10 K);
/// - off the locus 2e−7, against that and against colour's defaults (x
///   tolerance 1e−4 K): there the distance is flat to its own rounding
///   (~1e−16) within up to ~3e−3 K of the minimum (25 000 K, 0.01 off the
///   locus), where a comparison-based search stalls; and prism's point must be
///   at least as near to the chromaticity as colour's converged one (to 1e−15
///   in xy, the rounding of evaluating the locus). (prism's solution was
///   checked exact to ~1e−15 with 40-digit arithmetic on the worst cases.)
///
/// Outside the domain: `Err(OutOfDomain)`.
#[test]
fn cie_d_xy_to_cct_matches_colour_inside_and_errs_outside() {
    let (mut w_on, mut w_off, mut wd) = (Worst::default(), Worst::default(), Worst::default());
    let (mut n_on, mut n_off, mut rejected, mut skipped) = (0, 0, 0, 0);
    for c in cases("cie_d_xy_to_cct") {
        let xy = pair(&c["xy"]);
        let tight = num(&c["colour_tight"]);
        let default = num(&c["colour"]);
        let d = num(&c["tight_distance_uv"]);
        match classify(tight, d, 4000.0, 25000.0, 0.01) {
            Side::Inside => {
                let got = cie_d::xy_to_cct(xy).unwrap_or_else(|e| panic!("{xy:?}: {e}"));
                let on_locus = c["kind"] == "exact" || num(&c["offset_uv"]) == 0.0;
                let e = rel(got, tight);
                wd.see(rel(got, default), || format!("{xy:?}: {got} vs {default}"));
                let tol = if on_locus { 3e-8 } else { 2e-7 };
                assert!(
                    rel(got, default) <= tol,
                    "{xy:?}: prism {got}, colour {default}"
                );
                if on_locus {
                    w_on.see(e, || format!("{xy:?}: {got} vs {tight}"));
                    assert!(e <= 1e-9, "{xy:?}: prism {got}, colour (converged) {tight}");
                    n_on += 1;
                } else {
                    w_off.see(e, || format!("{xy:?}: {got} vs {tight}"));
                    assert!(e <= 2e-7, "{xy:?}: prism {got}, colour (converged) {tight}");
                    let (dp, dc) = (daylight_distance(xy, got), daylight_distance(xy, tight));
                    assert!(
                        dp <= dc + 1e-15,
                        "{xy:?}: prism's point {dp} away, colour's {dc}"
                    );
                    n_off += 1;
                }
            }
            Side::Outside => {
                let r = cie_d::xy_to_cct(xy);
                assert!(
                    is_out_of_domain(&r),
                    "{xy:?} (colour {tight} K, {d}): {r:?}"
                );
                rejected += 1;
            }
            Side::Boundary => skipped += 1,
        }
    }
    println!(
        "CIE D xy→CCT: {n_on} on the locus, worst vs converged colour {:.2e} ({}); {n_off} off it, worst {:.2e} ({}); \
         worst vs colour's defaults {:.2e} ({}); {rejected} rejected, {skipped} on the boundary",
        w_on.value, w_on.at, w_off.value, w_off.at, wd.value, wd.at
    );
    assert!(n_on >= 60 && n_off >= 400 && rejected >= 200);
    for bad in [[f64::NAN, 0.3], [0.3, f64::INFINITY]] {
        assert!(is_out_of_domain(&cie_d::xy_to_cct(bad)));
    }
}

/// `cie_d::cct_to_xy` equals colour's `CCT_to_xy_CIE_D` over 4000–25 000 K
/// (both polynomials, the 7000 K switch included). Tolerance: 1e−15 absolute.
#[test]
fn cie_d_cct_to_xy_matches_colour() {
    let mut w = Worst::default();
    for c in cases("cie_d_cct_to_xy") {
        let cct = num(&c["cct"]);
        let xy = pair(&c["xy"]);
        let got = cie_d::cct_to_xy(cct).unwrap();
        w.see(max_abs_diff(got, xy), || format!("{cct} K"));
        assert!(
            max_abs_diff(got, xy) <= 1e-15,
            "{cct} K: prism {got:?}, colour {xy:?}"
        );
    }
    println!("CIE D CCT→xy: worst {:.2e} ({})", w.value, w.at);
}

// ---------------------------------------------------------------------------
// Named chromaticities
// ---------------------------------------------------------------------------

fn named(name: &str) -> &'static Value {
    cases("named")
        .iter()
        .find(|c| c["name"] == name)
        .unwrap_or_else(|| panic!("no named case {name}"))
}

/// Illuminant A: McCamy gives colour's 2857.13 K (1e−9 relative), Ohno 2013
/// and Robertson colour's numbers (1e−6 / 1e−9 relative) — but the
/// daylight-locus inverse, for which colour returns 1904 K, is an error, as
/// is Hernández-Andrés (A is below its 3000 K).
#[test]
fn illuminant_a() {
    let c = named("A");
    let xy = pair(&c["xy"]);
    let m = mccamy1992::xy_to_cct(xy).unwrap();
    assert!(rel(m, num(&c["mccamy1992"])) <= 1e-9, "{m}");
    let o = ohno2013::xy_to_cct_duv(xy).unwrap();
    let [oc, od] = pair(&c["ohno2013"]);
    assert!(
        rel(o.cct, oc) <= 1e-6 && (o.duv - od).abs() <= 1e-9,
        "{o:?}"
    );
    let r = robertson1968::xy_to_cct_duv(xy).unwrap();
    assert!(rel(r.cct, num(&c["robertson1968"][0])) <= 1e-9, "{r:?}");
    let colour_d = num(&c["cie_d"]);
    assert!(
        (colour_d - 1904.3).abs() < 1.0,
        "colour's daylight inverse gives {colour_d}"
    );
    let d = cie_d::xy_to_cct(xy);
    assert!(is_out_of_domain(&d), "{d:?}");
    assert!(is_out_of_domain(&hernandez1999::xy_to_cct(xy)));
}

/// A 2856 K blackbody (colour's Planck 1900 uv): Ohno 2013 gives colour's
/// 2856.0023 K to 1e−6 relative (2e−9 absolute in Duv). CIE illuminants B,
/// C, D50, D55, D65, D75, E, FL2, FL7, FL11 and the 6504 K blackbody and
/// daylight points give colour's numbers by every method whose domain holds
/// them and errors by the others (tolerances as in the per-method tests);
/// the 6504 K daylight point comes back as 6504 K to 1e−12; the McCamy
/// epicentre (Duv −0.11), for which McCamy's cubic gives 5520.33 K, is
/// rejected by every method.
#[test]
fn named_chromaticities() {
    let bb = named("blackbody 2856 K");
    let o = ohno2013::uv_to_cct_duv(pair(&bb["uv"])).unwrap();
    let [oc, od] = pair(&bb["ohno2013"]);
    assert!((oc - 2856.0023).abs() < 1e-3, "colour gives {oc}");
    assert!(
        rel(o.cct, oc) <= 1e-6 && (o.duv - od).abs() <= 2e-9,
        "{o:?} vs {oc} {od}"
    );

    for name in [
        "D50",
        "D55",
        "D65",
        "D75",
        "daylight 6504 K",
        "B",
        "C",
        "E",
        "FL2",
        "FL7",
        "FL11",
        "blackbody 6504 K",
    ] {
        let c = named(name);
        let xy = pair(&c["xy"]);
        let [oc, od] = pair(&c["ohno2013"]);
        let o = ohno2013::xy_to_cct_duv(xy).unwrap();
        assert!(
            rel(o.cct, oc) <= 1e-6 && (o.duv - od).abs() <= 1e-9,
            "{name}: {o:?}"
        );
        let r = robertson1968::xy_to_cct_duv(xy).unwrap();
        let [rc, rd] = pair(&c["robertson1968"]);
        assert!(
            rel(r.cct, rc) <= 1e-9 && (r.duv - rd).abs() <= 1e-9,
            "{name}: {r:?}"
        );
        // McCamy / Hernández: classified by colour's Ohno position.
        for (f, key, dom) in [
            (
                mccamy1992::xy_to_cct as fn([f64; 2]) -> prism::Result<f64>,
                "mccamy1992",
                (2000.0, 12500.0, 0.02),
            ),
            (
                hernandez1999::xy_to_cct,
                "hernandez1999",
                (3000.0, 800000.0, 0.02),
            ),
        ] {
            match classify(oc, od, dom.0, dom.1, dom.2) {
                Side::Inside => {
                    let got = f(xy).unwrap();
                    assert!(rel(got, num(&c[key])) <= 1e-9, "{name} {key}: {got}");
                }
                Side::Outside => assert!(is_out_of_domain(&f(xy)), "{name} {key}"),
                Side::Boundary => {}
            }
        }
        // Daylight inverse: all of these lie within 0.01 of the daylight locus.
        let tight = num(&c["cie_d_tight"]);
        let got = cie_d::xy_to_cct(xy);
        let [u, v] = xy_to_uv(xy);
        let [uf, vf] = xy_to_uv(cie_d::cct_to_xy(tight.clamp(4000.0, 25000.0)).unwrap());
        let near = ((u - uf).powi(2) + (v - vf).powi(2)).sqrt() < 0.0099;
        if (4004.0..=24975.0).contains(&tight) && near {
            let got = got.unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(rel(got, tight) <= 2e-7, "{name}: {got} vs {tight}");
            assert!(daylight_distance(xy, got) <= daylight_distance(xy, tight) + 1e-15);
        } else if !(3996.0..=25025.0).contains(&tight) {
            assert!(is_out_of_domain(&got), "{name}: {got:?}");
        }
    }
    let d65 = named("daylight 6504 K");
    assert!(rel(cie_d::xy_to_cct(pair(&d65["xy"])).unwrap(), 6504.0) <= 1e-12);

    let epi = pair(&named("McCamy epicentre")["xy"]);
    assert_eq!(num(&named("McCamy epicentre")["mccamy1992"]), 5520.33);
    assert!(is_out_of_domain(&mccamy1992::xy_to_cct(epi)));
    assert!(is_out_of_domain(&hernandez1999::xy_to_cct(epi)));
    assert!(is_out_of_domain(&ohno2013::xy_to_cct_duv(epi)));
    assert!(is_out_of_domain(&robertson1968::xy_to_cct_duv(epi)));
    assert!(is_out_of_domain(&cie_d::xy_to_cct(epi)));
}

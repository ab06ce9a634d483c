//! Property tests (proptest) of prism's invariants.
//!
//! Each property states its invariant and tolerance in its doc comment.  Case
//! counts are modest (see [`config`]) so that the whole file runs in a few
//! seconds under `cargo test --release --test properties`.
//!
//! Generators stay inside the domain the invariants are stated for: valid
//! spectra have strictly increasing finite wavelengths in 300–900 nm and
//! values in [-10, 10].  Defects these properties found in `src/` were fixed;
//! a regression test for each stands at the end of the file.

use std::sync::LazyLock;

use prism::Error;
use prism::colorimetry::blackbody::sd_blackbody;
use prism::colorimetry::{
    Observer, Tristimulus, TristimulusMethod, Xyz, XyzWeights, emissive_xyz_relative,
};
use prism::data;
use prism::spectra::{Extrapolation, Interpolation, SampledSpectrum, SpectralShape, read_csv_str};
use prism::temperature::cie_d;
use prism::temperature::cie_d::sd_from_cct;
use proptest::prelude::*;
use proptest::test_runner::TestCaseError;

// ---------------------------------------------------------------------------
// Configuration and shared helpers
// ---------------------------------------------------------------------------

/// `cases` cases per property, no regression files written into the tree,
/// and room for the few `prop_assume!` rejections some properties make.
fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        max_global_rejects: 1024 + cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

const INTERPOLATIONS: [Interpolation; 4] = [
    Interpolation::Auto,
    Interpolation::Linear,
    Interpolation::Sprague,
    Interpolation::CubicSpline,
];
const EXTRAPOLATIONS: [Extrapolation; 2] = [Extrapolation::Constant, Extrapolation::Linear];
const METHODS: [TristimulusMethod; 2] =
    [TristimulusMethod::Integration, TristimulusMethod::AstmE308];
const OBSERVERS: [Observer; 2] = [Observer::Cie1931, Observer::Cie1964];

fn shape(start: f64, end: f64, interval: f64) -> SpectralShape {
    SpectralShape::new(start, end, interval).expect("test shape is valid")
}

fn max_abs(v: &[f64]) -> f64 {
    v.iter().fold(0.0, |m, x| m.max(x.abs()))
}

/// `|got - want| <= tol` for each of X, Y, Z.
fn check_xyz(got: Xyz, want: Xyz, tol: f64, what: &str) -> Result<(), TestCaseError> {
    for (g, w) in got.to_array().into_iter().zip(want.to_array()) {
        prop_assert!(
            (g - w).abs() <= tol,
            "{what}: got {got:?}, want {want:?} (tolerance {tol:e})"
        );
    }
    Ok(())
}

fn finite_xyz(xyz: Xyz) -> bool {
    xyz.to_array().iter().all(|v| v.is_finite())
}

/// Errors `align` documents for valid input.
fn documented_align_error(e: &Error) -> bool {
    matches!(
        e,
        Error::TooFewSamples { .. } | Error::SpragueNeedsUniform | Error::NoOverlap { .. }
    )
}

/// Errors `Tristimulus::xyz` documents for a valid spectrum and a built-in
/// illuminant (whose luminance is positive, so never `ZeroNormalisation`).
fn documented_xyz_error(e: &Error) -> bool {
    documented_align_error(e)
        || matches!(
            e,
            Error::AstmE308Interval { .. }
                | Error::AstmE308Grid { .. }
                | Error::AstmE308TooShort { .. }
        )
}

/// The interpolation `align` actually uses for `method` on `sd`.
fn effective(method: Interpolation, sd: &SampledSpectrum) -> Interpolation {
    match method {
        Interpolation::Auto if sd.is_uniform() => Interpolation::Sprague,
        Interpolation::Auto => Interpolation::CubicSpline,
        m => m,
    }
}

// ---------------------------------------------------------------------------
// Generators
// ---------------------------------------------------------------------------

/// Any f64, biased towards the awkward ones.
fn wild_f64() -> BoxedStrategy<f64> {
    prop_oneof![
        4 => 300.0f64..900.0,
        2 => -1e3f64..1e3,
        1 => prop::sample::select(vec![
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            5e-324,
            f64::MAX,
            f64::MIN,
            f64::EPSILON,
        ]),
        1 => proptest::num::f64::ANY,
    ]
    .boxed()
}

/// A uniform grid inside 300–900 nm, 1–200 samples, at a common or random interval.
fn uniform_wavelengths() -> BoxedStrategy<Vec<f64>> {
    (
        300.0f64..800.0,
        prop_oneof![
            prop::sample::select(vec![0.5, 1.0, 2.0, 2.5, 5.0, 10.0, 20.0]),
            0.1f64..30.0,
        ],
        1usize..200,
    )
        .prop_map(|(start, interval, n)| {
            let fit = ((900.0 - start) / interval).floor() as usize + 1;
            let n = n.clamp(1, fit);
            shape(start, start + (n - 1) as f64 * interval, interval).wavelengths()
        })
        .boxed()
}

/// A uniform grid ASTM E308 accepts: 1, 5, 10 or 20 nm, starting on the
/// practice's grid (a multiple of 1, 5, 10 and 10 nm respectively).
fn astm_wavelengths() -> BoxedStrategy<Vec<f64>> {
    (
        prop::sample::select(vec![1.0, 5.0, 10.0, 20.0]),
        0usize..=50,
        1usize..200,
    )
        .prop_map(|(interval, k, n)| {
            let step = if interval >= 10.0 { 10.0 } else { interval };
            let start = 300.0 + (k as f64 * step).min(500.0);
            let fit = ((900.0 - start) / interval).floor() as usize + 1;
            let n = n.clamp(1, fit);
            shape(start, start + (n - 1) as f64 * interval, interval).wavelengths()
        })
        .boxed()
}

/// Irregular, strictly increasing wavelengths in 300–900 nm, 1–200 samples:
/// sorted random points, or random gaps some of which are tiny (1e-9–1e-3 nm).
fn irregular_wavelengths() -> BoxedStrategy<Vec<f64>> {
    let sorted = prop::collection::vec(300.0f64..900.0, 1..200).prop_map(|mut w| {
        w.sort_by(f64::total_cmp);
        w.dedup();
        w
    });
    let gaps = (
        300.0f64..600.0,
        prop::collection::vec(prop_oneof![4 => 0.5f64..20.0, 1 => 1e-9f64..1e-3], 0..199),
    )
        .prop_map(|(start, gaps)| {
            let mut w = vec![start];
            for g in gaps {
                let next = w[w.len() - 1] + g;
                if next > 900.0 {
                    break;
                }
                w.push(next);
            }
            w
        });
    prop_oneof![sorted, gaps].boxed()
}

/// Irregular wavelengths whose gaps stay in 0.5–20 nm (well conditioned).
fn tame_irregular_wavelengths() -> BoxedStrategy<Vec<f64>> {
    (300.0f64..600.0, prop::collection::vec(0.5f64..20.0, 3..150))
        .prop_map(|(start, gaps)| {
            let mut w = vec![start];
            for g in gaps {
                let next = w[w.len() - 1] + g;
                if next > 900.0 {
                    break;
                }
                w.push(next);
            }
            w
        })
        .boxed()
}

/// Any valid set of wavelengths: uniform, ASTM-friendly or irregular.
fn valid_wavelengths() -> BoxedStrategy<Vec<f64>> {
    prop_oneof![
        uniform_wavelengths(),
        astm_wavelengths(),
        irregular_wavelengths()
    ]
    .boxed()
}

/// `n` finite values: random in [-10, 10], non-negative, or constant.
fn values(n: usize) -> BoxedStrategy<Vec<f64>> {
    prop_oneof![
        3 => prop::collection::vec(-10.0f64..10.0, n),
        1 => prop::collection::vec(0.0f64..10.0, n),
        1 => (-10.0f64..10.0).prop_map(move |c| vec![c; n]),
    ]
    .boxed()
}

/// A valid spectrum on wavelengths drawn from `wavelengths`.
fn spectrum_on(wavelengths: BoxedStrategy<Vec<f64>>) -> BoxedStrategy<SampledSpectrum> {
    wavelengths
        .prop_flat_map(|w| {
            let n = w.len();
            (Just(w), values(n))
        })
        .prop_map(|(w, v)| SampledSpectrum::new(w, v).expect("generated spectrum is valid"))
        .boxed()
}

fn valid_spectrum() -> BoxedStrategy<SampledSpectrum> {
    spectrum_on(valid_wavelengths())
}

fn interpolation() -> impl Strategy<Value = Interpolation> {
    prop::sample::select(INTERPOLATIONS.to_vec())
}

fn extrapolation() -> impl Strategy<Value = Extrapolation> {
    prop::sample::select(EXTRAPOLATIONS.to_vec())
}

/// A valid spectrum with random preferred interpolation and extrapolation.
fn valid_spectrum_with_preferences() -> BoxedStrategy<SampledSpectrum> {
    (valid_spectrum(), interpolation(), extrapolation())
        .prop_map(|(s, i, e)| s.with_interpolation(i).with_extrapolation(e))
        .boxed()
}

// ---------------------------------------------------------------------------
// 1. Constructors never panic
// ---------------------------------------------------------------------------

/// What `SampledSpectrum::new` documents as valid input.
fn valid_input(w: &[f64], v: &[f64]) -> bool {
    !w.is_empty()
        && w.len() == v.len()
        && w.iter().all(|x| x.is_finite() && *x > 0.0)
        && w.windows(2).all(|p| p[0] < p[1])
        && v.iter().all(|x| x.is_finite())
}

/// Wavelength / value pairs of every kind: wild vectors of independent
/// lengths, and sorted valid ones with one sample corrupted.
fn constructor_input() -> BoxedStrategy<(Vec<f64>, Vec<f64>)> {
    let wild = (
        prop::collection::vec(wild_f64(), 0..24),
        prop::collection::vec(wild_f64(), 0..24),
    );
    let paired = prop::collection::vec(wild_f64(), 0..24).prop_flat_map(|w| {
        let n = w.len();
        (Just(w), prop::collection::vec(wild_f64(), n))
    });
    let corrupted = (
        irregular_wavelengths(),
        any::<prop::sample::Index>(),
        wild_f64(),
        any::<bool>(),
    )
        .prop_flat_map(|(w, at, bad, in_values)| {
            let n = w.len();
            (
                Just((w, at, bad, in_values)),
                prop::collection::vec(-10.0f64..10.0, n),
            )
        })
        .prop_map(|((mut w, at, bad, in_values), mut v)| {
            let i = at.index(w.len());
            if in_values {
                v[i] = bad;
            } else {
                w[i] = bad;
            }
            (w, v)
        });
    prop_oneof![wild, paired, corrupted].boxed()
}

/// Shape bounds: three wild f64s, or `end = start + (k + ε) · interval`
/// with ε exactly 0, tiny, or half a step, so that both outcomes are common.
fn shape_input() -> BoxedStrategy<(f64, f64, f64)> {
    let near_whole = (
        wild_f64(),
        0u32..1000,
        prop_oneof![3 => 0.01f64..100.0, 1 => wild_f64()],
        prop::sample::select(vec![0.0, 0.0, 1e-12, -1e-12, 1e-9, -1e-6, 1e-3, 0.5]),
    )
        .prop_map(|(start, k, interval, eps)| {
            (start, start + (f64::from(k) + eps) * interval, interval)
        });
    prop_oneof![(wild_f64(), wild_f64(), wild_f64()), near_whole].boxed()
}

proptest! {
    #![proptest_config(config(1024))]

    /// `SampledSpectrum::new` never panics: it is `Ok` exactly for valid
    /// input (non-empty, equal lengths, finite positive strictly increasing
    /// wavelengths, finite values), an `Ok` keeps the data bit for bit, and
    /// every `Err` has a non-empty message and names a sample that really is
    /// at fault.
    #[test]
    fn sampled_new_is_total((w, v) in constructor_input()) {
        let valid = valid_input(&w, &v);
        match SampledSpectrum::new(w.clone(), v.clone()) {
            Ok(s) => {
                prop_assert!(valid, "accepted invalid input {w:?} / {v:?}");
                prop_assert_eq!(s.wavelengths(), &w[..]);
                prop_assert_eq!(s.values(), &v[..]);
                prop_assert!(!s.is_empty());
            }
            Err(e) => {
                prop_assert!(!valid, "rejected valid input: {e}");
                prop_assert!(!e.to_string().is_empty());
                match e {
                    Error::EmptySpectrum => prop_assert!(w.is_empty() && v.is_empty()),
                    Error::LengthMismatch { wavelengths, values } => {
                        prop_assert_eq!((wavelengths, values), (w.len(), v.len()));
                        prop_assert_ne!(wavelengths, values);
                    }
                    Error::NonFiniteWavelength { index, .. } => {
                        prop_assert!(!w[index].is_finite());
                    }
                    Error::NonPositiveWavelength { index, .. } => prop_assert!(w[index] <= 0.0),
                    Error::NotIncreasing { index, .. } => {
                        prop_assert!(index > 0 && w[index] <= w[index - 1]);
                    }
                    Error::NonFiniteValue { index, .. } => prop_assert!(!v[index].is_finite()),
                    other => prop_assert!(false, "undocumented error {other:?}"),
                }
            }
        }
    }

    /// `SpectralShape::new` never panics on any three f64s; an `Ok` shape is
    /// finite, has `start <= end`, `interval > 0`, `len >= 1`, and its first
    /// and last wavelengths are exactly `start` and `end`; every `Err` has a
    /// non-empty message.
    /// (Huge step counts and sub-step spans, once mishandled, are covered
    /// here and by the regression tests at the end.)
    #[test]
    fn shape_new_is_total((start, end, interval) in shape_input()) {
        let plausible = start.is_finite() && end.is_finite() && interval.is_finite()
            && interval > 0.0 && start <= end;
        match SpectralShape::new(start, end, interval) {
            Ok(s) => {
                prop_assert!(plausible);
                prop_assert_ne!(s.len(), 0);
                prop_assert_eq!(s.wavelength(0), start);
                prop_assert_eq!(s.wavelength(s.len() - 1), end);
                prop_assert_eq!((s.start(), s.end(), s.interval()), (start, end, interval));
                prop_assert!(!s.to_string().is_empty());
            }
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }

    /// A shape built as `start + k·interval` is `Ok` with `k + 1` strictly
    /// increasing wavelengths from exactly `start` to exactly `end`, and
    /// `matches` its own wavelengths.
    #[test]
    fn shape_whole_steps_are_accepted(
        start in -1e3f64..1e3,
        k in 0usize..2000,
        interval in prop_oneof![0.01f64..100.0, (1u32..50).prop_map(f64::from)],
    ) {
        let end = start + k as f64 * interval;
        let s = SpectralShape::new(start, end, interval).expect("whole steps");
        prop_assert_eq!(s.len(), k + 1);
        let w = s.wavelengths();
        prop_assert_eq!(w.len(), k + 1);
        prop_assert_eq!(w[0], start);
        prop_assert_eq!(w[k], end);
        prop_assert!(w.windows(2).all(|p| p[0] < p[1]));
        prop_assert!(s.matches(&w));
    }
}

// ---------------------------------------------------------------------------
// 2. CSV input never panics and always names its line
// ---------------------------------------------------------------------------

/// The line number in an error's message, if it is a CSV error.
fn csv_line(e: &Error) -> Option<u64> {
    let text = e.to_string();
    let rest = text.strip_prefix("CSV line ")?;
    let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
    digits.parse().ok()
}

/// Every outcome of `read_csv_str(text)` is well formed: an `Err` reads
/// "CSV line N: …" with 1 <= N <= lines + 1, an `Ok` holds one or more
/// valid spectra of equal length.
fn check_csv_outcome(text: &str) -> Result<(), TestCaseError> {
    match read_csv_str(text) {
        Ok(spectra) => {
            prop_assert!(!spectra.is_empty());
            let n = spectra[0].spectrum.len();
            for s in &spectra {
                let sd = &s.spectrum;
                prop_assert_eq!(sd.len(), n);
                prop_assert!(valid_input(sd.wavelengths(), sd.values()));
            }
        }
        Err(e) => {
            let line = csv_line(&e);
            prop_assert!(line.is_some(), "error without a line number: {e}");
            let line = line.unwrap_or(0);
            let lines = text.lines().count() as u64;
            prop_assert!(
                line >= 1 && line <= lines + 1,
                "line {line} of {lines}: {e}"
            );
        }
    }
    Ok(())
}

/// A field of a CSV-like row: a number, a token that looks like one, garbage, or nothing.
fn csv_field() -> BoxedStrategy<String> {
    prop_oneof![
        4 => (300.0f64..900.0).prop_map(|v| format!("{v}")),
        2 => (-10.0f64..10.0).prop_map(|v| format!("{v}")),
        1 => (1u32..1000).prop_map(|v| format!("  {v} ")),
        1 => prop::sample::select(vec![
            "nan", "inf", "-inf", "NaN", "1e400", "-0", "", " ", "\"400\"", "\"a,b\"", "\"",
            "1,5", "0x10", "١٢", "４００",
        ])
        .prop_map(str::to_owned),
        1 => "[a-zA-Z.+-]{1,6}",
    ]
    .boxed()
}

/// A CSV-like row: fields that are numbers or garbage, blank, a comment,
/// or the wrong separator.
fn csv_row() -> BoxedStrategy<String> {
    prop_oneof![
        6 => prop::collection::vec(csv_field(), 1..=5).prop_map(|f| f.join(",")),
        1 => Just(String::new()),
        1 => "# [ -~]{0,20}",
        1 => prop::collection::vec(csv_field(), 1..=5).prop_map(|f| f.join(";")),
    ]
    .boxed()
}

/// CSV-like text, two ways: a header of 0–4 names after "wavelength" then
/// 0–30 random rows; or a valid CSV with 0–3 edits (a row inserted or
/// replaced by a random one, a field replaced, a row deleted), so that valid
/// and almost-valid files are both common.  Mixed line endings.
fn csv_like() -> BoxedStrategy<String> {
    let eol = || prop::sample::select(vec!["\n", "\r\n", "\r"]);
    let random = (
        prop::collection::vec("[a-z ]{0,6}", 0..=4),
        prop::collection::vec(csv_row(), 0..30),
        eol(),
    )
        .prop_map(|(names, rows, eol)| {
            let mut lines = vec![
                ["wavelength".to_owned()]
                    .into_iter()
                    .chain(names)
                    .collect::<Vec<_>>()
                    .join(","),
            ];
            lines.extend(rows);
            lines.join(eol)
        });
    let edit = (
        0u8..4,
        any::<prop::sample::Index>(),
        any::<prop::sample::Index>(),
        csv_row(),
        csv_field(),
    );
    let edited = (valid_csv(), prop::collection::vec(edit, 0..=3), eol()).prop_map(
        |((w, columns), edits, eol)| {
            let mut lines = write_csv(&w, &columns);
            for (kind, at, field, row, value) in edits {
                if lines.is_empty() {
                    lines.push(row);
                    continue;
                }
                let i = at.index(lines.len());
                match kind {
                    0 => lines.insert(i, row),
                    1 => lines[i] = row,
                    2 => {
                        let mut cells: Vec<String> =
                            lines[i].split(',').map(str::to_owned).collect();
                        let j = field.index(cells.len());
                        cells[j] = value;
                        lines[i] = cells.join(",");
                    }
                    _ => {
                        lines.remove(i);
                    }
                }
            }
            lines.join(eol)
        },
    );
    prop_oneof![random, edited].boxed()
}

/// A valid CSV: `columns` spectra (1–4) on shared valid wavelengths.
fn valid_csv() -> BoxedStrategy<(Vec<f64>, Vec<Vec<f64>>)> {
    (valid_wavelengths(), 1usize..=4)
        .prop_flat_map(|(w, k)| {
            let n = w.len();
            (
                Just(w),
                prop::collection::vec(prop::collection::vec(-10.0f64..10.0, n), k),
            )
        })
        .boxed()
}

fn write_csv(w: &[f64], columns: &[Vec<f64>]) -> Vec<String> {
    let mut header = vec!["wavelength".to_owned()];
    header.extend((0..columns.len()).map(|c| format!("s{c}")));
    let mut lines = vec![header.join(",")];
    for (i, wl) in w.iter().enumerate() {
        let mut row = vec![format!("{wl}")];
        row.extend(columns.iter().map(|c| format!("{}", c[i])));
        lines.push(row.join(","));
    }
    lines
}

proptest! {
    #![proptest_config(config(512))]

    /// `read_csv_str` never panics on arbitrary text, and every `Err` names
    /// its line ("CSV line N", N within the text); see `check_csv_outcome`.
    #[test]
    fn csv_arbitrary_text_is_total(
        text in prop_oneof![
            any::<String>(),
            "[0-9a-z.,;#\"eE+ \t\r\n-]{0,300}",
            "wavelength,[a-z]{1,3}\n[0-9., \n#-]{0,200}",
        ]
    ) {
        check_csv_outcome(&text)?;
    }

    /// `read_csv_str` never panics on CSV-like text (header, rows of
    /// numbers / garbage, comments, blank lines) and every `Err` names its
    /// line; see `check_csv_outcome`.
    #[test]
    fn csv_like_text_is_total(text in csv_like()) {
        check_csv_outcome(&text)?;
    }

    /// Valid CSV written with Rust's shortest round-trip formatting reads
    /// back exactly: same names, wavelengths and values, bit for bit.
    #[test]
    fn csv_round_trips((w, columns) in valid_csv(), eol in prop::sample::select(vec!["\n", "\r\n"])) {
        let text = write_csv(&w, &columns).join(eol);
        let spectra = read_csv_str(&text).expect("valid CSV");
        prop_assert_eq!(spectra.len(), columns.len());
        for (c, (s, values)) in spectra.iter().zip(&columns).enumerate() {
            prop_assert_eq!(&s.name, &format!("s{c}"));
            prop_assert_eq!(s.spectrum.wavelengths(), &w[..]);
            prop_assert_eq!(s.spectrum.values(), &values[..]);
        }
    }

    /// Corrupting one data row of a valid CSV (a non-number, a wrong field
    /// count, a NaN or infinite field, or a repeated wavelength) gives an
    /// error naming exactly that row's line (header = line 1).
    #[test]
    fn csv_error_names_the_corrupted_row(
        (w, columns) in valid_csv(),
        row in any::<prop::sample::Index>(),
        col in any::<prop::sample::Index>(),
        kind in 0usize..5,
        garbage in "[a-z]{1,6}".prop_filter("not a number", |g| g.parse::<f64>().is_err()),
    ) {
        let mut lines = write_csv(&w, &columns);
        let r = row.index(w.len());
        let fields = columns.len() + 1;
        let mut cells: Vec<String> = lines[r + 1].split(',').map(str::to_owned).collect();
        match kind {
            0 => cells[col.index(fields)] = garbage,
            1 => { cells.pop(); }
            2 => cells.push("1".to_owned()),
            3 => cells[col.index(fields)] = "nan".to_owned(),
            _ => {
                prop_assume!(r > 0);
                cells[0] = format!("{}", w[r - 1]);
            }
        }
        lines[r + 1] = cells.join(",");
        let e = read_csv_str(&lines.join("\n")).expect_err("corrupted CSV");
        prop_assert!(matches!(e, Error::Csv { .. }), "{e:?}");
        prop_assert_eq!(csv_line(&e), Some(r as u64 + 2), "{}", e);
    }
}

// ---------------------------------------------------------------------------
// 3. Alignment is total and finite
// ---------------------------------------------------------------------------

/// Target shapes: the CMF grid, common coarser grids, a fine grid over the
/// whole generator range, one wavelength, a partial and a disjoint range.
static ALIGN_TARGETS: LazyLock<Vec<SpectralShape>> = LazyLock::new(|| {
    vec![
        SpectralShape::CMFS,
        SpectralShape::ASTM_E308,
        shape(380.0, 780.0, 5.0),
        shape(400.0, 700.0, 10.0),
        shape(300.0, 900.0, 0.5),
        shape(555.0, 555.0, 1.0),
        shape(850.0, 1000.0, 2.0),
        shape(100.0, 250.0, 10.0),
    ]
});

proptest! {
    #![proptest_config(config(256))]

    /// For every valid spectrum (uniform or irregular), target shape,
    /// interpolation and extrapolation, `align_with` is either `Ok` with
    /// exactly the target's wavelengths and all-finite values, or one of the
    /// documented errors — `TooFewSamples` (fewer than 6 samples for Sprague,
    /// 4 for the spline), `SpragueNeedsUniform` (irregular data), `NoOverlap`
    /// (no target wavelength within the spectrum's range) — and only when
    /// that condition holds.  `align` (preferred methods) behaves the same.
    #[test]
    fn align_is_total_and_finite(sd in valid_spectrum_with_preferences()) {
        let (lo, hi) = sd.range();
        for &target in ALIGN_TARGETS.iter() {
            let overlap = target
                .wavelengths()
                .iter()
                .any(|&w| w >= lo - 1e-9 && w <= hi + 1e-9);
            let mut outcomes = vec![(sd.interpolation(), sd.align(target))];
            for m in INTERPOLATIONS {
                for e in EXTRAPOLATIONS {
                    outcomes.push((m, sd.align_with(target, m, e)));
                }
            }
            for (m, outcome) in outcomes {
                match outcome {
                    Ok(a) => {
                        prop_assert_eq!(a.len(), target.len());
                        prop_assert!(target.matches(a.wavelengths()));
                        prop_assert!(
                            a.values().iter().all(|v| v.is_finite()),
                            "{m:?} to {target}: non-finite values {:?}", a.values()
                        );
                    }
                    Err(err) => {
                        prop_assert!(documented_align_error(&err), "{m:?} to {target}: {err:?}");
                        prop_assert!(!target.matches(sd.wavelengths()));
                        let eff = effective(m, &sd);
                        let holds = match &err {
                            Error::NoOverlap { .. } => !overlap,
                            Error::SpragueNeedsUniform => {
                                eff == Interpolation::Sprague && !sd.is_uniform()
                            }
                            Error::TooFewSamples { needed, got, .. } => {
                                *got == sd.len()
                                    && *got < *needed
                                    && match eff {
                                        Interpolation::Sprague => *needed == 6,
                                        Interpolation::CubicSpline => *needed == 4,
                                        _ => false,
                                    }
                            }
                            _ => false,
                        };
                        prop_assert!(holds, "{m:?} to {target}: unjustified {err:?}");
                    }
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------
// 4. Interpolation passes through the samples
// ---------------------------------------------------------------------------

/// A spectrum that every method can interpolate: uniform with >= 6 samples.
fn uniform_spectrum_6() -> BoxedStrategy<SampledSpectrum> {
    spectrum_on(prop_oneof![uniform_wavelengths(), astm_wavelengths()].boxed())
        .prop_filter("Sprague needs 6 samples", |s| s.len() >= 6)
        .boxed()
}

proptest! {
    #![proptest_config(config(256))]

    /// Aligning a uniform spectrum to its own grid, by any interpolation and
    /// extrapolation, returns its wavelengths and values exactly.
    #[test]
    fn align_to_own_grid_is_identity(
        sd in spectrum_on(prop_oneof![uniform_wavelengths(), astm_wavelengths()].boxed())
    ) {
        let own = sd.shape().expect("uniform spectrum has a shape");
        for m in INTERPOLATIONS {
            for e in EXTRAPOLATIONS {
                let a = sd.align_with(own, m, e).expect("own grid");
                prop_assert_eq!(a.wavelengths(), sd.wavelengths());
                prop_assert_eq!(a.values(), sd.values());
            }
        }
    }

    /// Evaluated with `sample_with` at the sample wavelengths, Linear,
    /// Sprague, cubic spline and Auto return the sample values to 1e-9 ×
    /// max |value| (uniform data with >= 6 samples, so every method applies).
    #[test]
    fn sampling_at_uniform_samples_returns_values(sd in uniform_spectrum_6()) {
        let tol = 1e-9 * max_abs(sd.values());
        for m in INTERPOLATIONS {
            for e in EXTRAPOLATIONS {
                let got = sd.sample_with(sd.wavelengths(), m, e).expect("uniform, >= 6");
                for (g, v) in got.iter().zip(sd.values()) {
                    prop_assert!((g - v).abs() <= tol, "{m:?}: {g} vs {v}");
                }
            }
        }
    }

    /// On irregular data, Linear (any data, any length) and the cubic spline
    /// (>= 4 samples, gaps 0.5–20 nm so the spline is well conditioned)
    /// return the sample values at the samples to 1e-9 × max |value|.
    #[test]
    fn sampling_at_irregular_samples_returns_values(
        linear in spectrum_on(irregular_wavelengths()),
        spline in spectrum_on(tame_irregular_wavelengths()),
    ) {
        for (sd, m) in [(&linear, Interpolation::Linear), (&spline, Interpolation::CubicSpline)] {
            if sd.len() < 4 && m == Interpolation::CubicSpline {
                continue;
            }
            let tol = 1e-9 * max_abs(sd.values());
            let got = sd.sample_with(sd.wavelengths(), m, Extrapolation::Constant).expect("valid");
            for (g, v) in got.iter().zip(sd.values()) {
                prop_assert!((g - v).abs() <= tol, "{m:?}: {g} vs {v}");
            }
        }
    }

    /// Aligning a uniform spectrum at a whole-nm interval to the 1 nm grid
    /// of a wider range (which contains every sample wavelength), by any
    /// method, keeps the sample values at the sample wavelengths to 1e-9 ×
    /// max |value|.
    #[test]
    fn align_to_finer_grid_passes_through_samples(
        sd in spectrum_on(astm_wavelengths())
            .prop_filter("Sprague needs 6 samples", |s| s.len() >= 6),
        pad in 0u32..20,
    ) {
        let (lo, hi) = sd.range();
        let fine = shape(lo - f64::from(pad), hi + f64::from(pad), 1.0);
        let tol = 1e-9 * max_abs(sd.values());
        for m in INTERPOLATIONS {
            let a = sd.align_with(fine, m, Extrapolation::Constant).expect("aligns");
            for (w, v) in sd.wavelengths().iter().zip(sd.values()) {
                let i = (w - fine.start()).round() as usize;
                prop_assert_eq!(a.wavelengths()[i], *w);
                prop_assert!((a.values()[i] - v).abs() <= tol, "{m:?} at {w}");
            }
        }
    }

    /// Every method reproduces an affine spectrum a + b·λ everywhere: at
    /// each wavelength of any target shape, `align_with` with linear
    /// extrapolation gives a + b·λ to 1e-9 × (|a| + 900 |b|), whenever at
    /// least two target wavelengths lie inside the spectrum's range (with
    /// one, linear extrapolation has no slope to continue).
    #[test]
    fn affine_spectra_are_reproduced(
        w in prop_oneof![uniform_wavelengths(), astm_wavelengths(), tame_irregular_wavelengths()],
        a in -10.0f64..10.0,
        b in -0.02f64..0.02,
    ) {
        let f = |l: f64| a + b * l;
        let sd = SampledSpectrum::new(w.clone(), w.iter().map(|&l| f(l)).collect()).expect("valid");
        let (lo, hi) = sd.range();
        let tol = 1e-9 * (a.abs() + 900.0 * b.abs());
        for &target in ALIGN_TARGETS.iter() {
            let inside = target.wavelengths().iter().filter(|&&t| t >= lo && t <= hi).count();
            if inside < 2 {
                continue;
            }
            for m in INTERPOLATIONS {
                let Ok(aligned) = sd.align_with(target, m, Extrapolation::Linear) else {
                    continue;
                };
                for (l, v) in aligned.wavelengths().iter().zip(aligned.values()) {
                    prop_assert!((v - f(*l)).abs() <= tol, "{m:?} to {target} at {l}: {v} vs {}", f(*l));
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------
// 5. Tristimulus values are linear in the spectrum
// ---------------------------------------------------------------------------

/// Tristimulus calculators for both methods and observers, under D65 and
/// under no illuminant (E).
static LINEARITY: LazyLock<Vec<(String, Tristimulus)>> = LazyLock::new(|| {
    let d65 = data::illuminant("D65").expect("D65");
    let mut out = Vec::new();
    for method in METHODS {
        for observer in OBSERVERS {
            for (name, ill) in [("D65", Some(d65)), ("E", None)] {
                let t = Tristimulus::new(observer, ill, method).expect("tristimulus");
                out.push((format!("{method:?}/{observer:?}/{name}"), t));
            }
        }
    }
    out
});

/// Two spectra on one grid: the usual ASTM grids, a 2.5 nm grid, or an
/// irregular one (for which only Integration applies).
fn spectrum_pair() -> BoxedStrategy<(SampledSpectrum, SampledSpectrum)> {
    let grids = prop_oneof![
        prop::sample::select(vec![
            shape(380.0, 780.0, 5.0).wavelengths(),
            shape(400.0, 700.0, 10.0).wavelengths(),
            shape(380.0, 780.0, 20.0).wavelengths(),
            shape(360.0, 830.0, 1.0).wavelengths(),
            shape(390.0, 730.0, 2.5).wavelengths(),
        ]),
        tame_irregular_wavelengths().prop_filter("spline needs 4", |w| w.len() >= 4),
    ];
    grids
        .prop_flat_map(|w| {
            let n = w.len();
            (Just(w), values(n), values(n))
        })
        .prop_map(|(w, a, b)| {
            (
                SampledSpectrum::new(w.clone(), a).expect("valid"),
                SampledSpectrum::new(w, b).expect("valid"),
            )
        })
        .boxed()
}

proptest! {
    #![proptest_config(config(256))]

    /// XYZ(α a + β b) = α XYZ(a) + β XYZ(b) for spectra a, b on a common grid
    /// (both methods, both observers, D65 and E), to 1e-9 × 100 (|α| max|a| +
    /// |β| max|b|), the scale of the XYZ involved — alignment, the E308
    /// weights and the sums are all linear.  Where one of the three is an
    /// error (ASTM E308 on a grid it does not accept), all three are the
    /// same error.
    #[test]
    fn xyz_is_linear((a, b) in spectrum_pair(), alpha in -10.0f64..10.0, beta in -10.0f64..10.0) {
        let combined = a.scaled(alpha).sum(&b.scaled(beta)).expect("same grid");
        let scale = 100.0 * (alpha.abs() * max_abs(a.values()) + beta.abs() * max_abs(b.values()));
        for (name, t) in LINEARITY.iter() {
            match (t.xyz(&combined), t.xyz(&a), t.xyz(&b)) {
                (Ok(c), Ok(xa), Ok(xb)) => {
                    let want = Xyz {
                        x: alpha * xa.x + beta * xb.x,
                        y: alpha * xa.y + beta * xb.y,
                        z: alpha * xa.z + beta * xb.z,
                    };
                    check_xyz(c, want, 1e-9 * scale, name)?;
                }
                (Err(e1), Err(e2), Err(e3)) => {
                    prop_assert!(e1 == e2 && e2 == e3, "{name}: {e1:?} / {e2:?} / {e3:?}");
                    prop_assert!(documented_xyz_error(&e1), "{name}: {e1:?}");
                }
                other => prop_assert!(false, "{name}: inconsistent outcomes {other:?}"),
            }
        }
    }
}

// ---------------------------------------------------------------------------
// 6. Batch weights equal single-spectrum XYZ
// ---------------------------------------------------------------------------

/// For each grid (5 nm 380–780, 10 nm 360–830, 20 nm 380–780, 1 nm
/// 380–780), the D65 calculator and its `weights(grid, Auto)` for both
/// methods and observers, computed once.
/// A grid's wavelengths and, per method and observer, a name, the
/// calculator and its weights on that grid.
type BatchSetup = (Vec<f64>, Vec<(String, Tristimulus, XyzWeights)>);

static BATCH: LazyLock<Vec<BatchSetup>> = LazyLock::new(|| {
    let d65 = data::illuminant("D65").expect("D65");
    [
        shape(380.0, 780.0, 5.0),
        shape(360.0, 830.0, 10.0),
        shape(380.0, 780.0, 20.0),
        shape(380.0, 780.0, 1.0),
    ]
    .into_iter()
    .map(|grid| {
        let w = grid.wavelengths();
        let mut setups = Vec::new();
        for method in METHODS {
            for observer in OBSERVERS {
                let t = Tristimulus::new(observer, Some(d65), method).expect("tristimulus");
                let weights = t.weights(&w, Interpolation::Auto).expect("weights");
                setups.push((format!("{grid} {method:?}/{observer:?}"), t, weights));
            }
        }
        (w, setups)
    })
    .collect()
});

/// Compare `apply` and `apply_batch` of `weights` with `t.xyz` for each of
/// `spectra` (values on `w`), to 1e-9 relative to the scale of the sums:
/// max(100 max |value|, Σ_i |W_i| |value_i|) — the second term matters only
/// for ill-conditioned irregular grids (gaps down to 1e-9 nm), where the
/// spline's weights are huge and of both signs.
fn check_batch(
    name: &str,
    t: &Tristimulus,
    weights: &XyzWeights,
    w: &[f64],
    spectra: &[Vec<f64>],
) -> Result<(), TestCaseError> {
    prop_assert_eq!(weights.wavelengths(), w);
    prop_assert_eq!(weights.bands(), w.len());
    let flat: Vec<f64> = spectra.concat();
    let batch = weights.apply_batch(&flat).expect("whole spectra");
    prop_assert_eq!(batch.len(), spectra.len());
    for (v, from_batch) in spectra.iter().zip(&batch) {
        let single = t
            .xyz(&SampledSpectrum::new(w.to_vec(), v.clone()).expect("valid"))
            .expect("xyz");
        // The scale of the dot products: Σ |W_i| |v_i| (at least 100 max |v|).
        let magnitude = (0..3)
            .map(|c| {
                weights.components()[c]
                    .iter()
                    .zip(v)
                    .map(|(w, x)| (w * x).abs())
                    .sum::<f64>()
            })
            .fold(100.0 * max_abs(v), f64::max);
        let tol = 1e-9 * magnitude;
        let applied = weights.apply(v).expect("right length");
        check_xyz(applied, single, tol, &format!("{name} apply"))?;
        check_xyz(*from_batch, single, tol, &format!("{name} apply_batch"))?;
    }
    let err = weights.apply_batch(&flat[..flat.len() - 1]);
    prop_assert!(matches!(err, Err(Error::BatchLength { .. })), "{err:?}");
    let err = weights.apply(&flat[..w.len() - 1]);
    prop_assert!(matches!(err, Err(Error::BatchLength { .. })), "{err:?}");
    Ok(())
}

proptest! {
    #![proptest_config(config(128))]

    /// `Tristimulus::weights(grid, Auto)` then `XyzWeights::apply` /
    /// `apply_batch` equals `Tristimulus::xyz` of each spectrum, to 1e-9
    /// relative (see `check_batch`), for 1–8 random spectra on each of the 5, 10, 20 and
    /// 1 nm grids, both methods, both observers (D65).  A batch whose length
    /// is not a whole number of spectra is `BatchLength`.
    #[test]
    fn batch_equals_single(
        grid in 0usize..4,
        seeds in prop::collection::vec(prop::collection::vec(-10.0f64..10.0, 401), 1..=8),
    ) {
        let (w, setups) = &BATCH[grid];
        let spectra: Vec<Vec<f64>> = seeds.iter().map(|s| s[..w.len()].to_vec()).collect();
        for (name, t, weights) in setups {
            check_batch(name, t, weights, w, &spectra)?;
        }
    }

    /// The same on a random valid grid (uniform or irregular, >= 6 samples)
    /// with the Integration method, whose weights are computed per case.
    #[test]
    fn batch_equals_single_on_random_grids(
        (w, spectra) in prop_oneof![uniform_wavelengths(), irregular_wavelengths()]
            .prop_filter("Auto needs 6 samples", |w| w.len() >= 6 && w.len() <= 80)
            .prop_flat_map(|w| {
                let n = w.len();
                (Just(w), prop::collection::vec(prop::collection::vec(-10.0f64..10.0, n), 1..=4))
            }),
        observer in prop::sample::select(OBSERVERS.to_vec()),
    ) {
        let t = Tristimulus::new(observer, Some(data::illuminant("D65").expect("D65")),
            TristimulusMethod::Integration).expect("tristimulus");
        match t.weights(&w, Interpolation::Auto) {
            Ok(weights) => check_batch("random grid", &t, &weights, &w, &spectra)?,
            Err(e) => {
                // Only a grid the spectra cannot be aligned from.
                prop_assert!(documented_align_error(&e), "{e:?}");
                let sd = SampledSpectrum::new(w.clone(), spectra[0].clone()).expect("valid");
                prop_assert_eq!(t.xyz(&sd).unwrap_err(), e);
            }
        }
    }
}

// ---------------------------------------------------------------------------
// 7. No NaN from finite input
// ---------------------------------------------------------------------------

/// A calculator for every built-in illuminant, method and observer.
static ALL_ILLUMINANTS: LazyLock<Vec<(String, Tristimulus)>> = LazyLock::new(|| {
    let mut out = Vec::new();
    for named in data::illuminants() {
        for method in METHODS {
            for observer in OBSERVERS {
                let t = Tristimulus::new(observer, Some(&named.spectrum), method)
                    .expect("built-in illuminant");
                out.push((format!("{} {method:?}/{observer:?}", named.name), t));
            }
        }
    }
    out
});

proptest! {
    #![proptest_config(config(256))]

    /// `Tristimulus::xyz` of any valid spectrum (finite values in [-10, 10],
    /// any preferred interpolation / extrapolation) under every built-in
    /// illuminant, both methods and observers, is `Ok` with finite XYZ or a
    /// documented error (alignment or ASTM E308 preconditions; never
    /// `ZeroNormalisation`, the built-ins all having positive luminance).
    #[test]
    fn xyz_is_finite_under_every_illuminant(sd in valid_spectrum_with_preferences()) {
        for (name, t) in ALL_ILLUMINANTS.iter() {
            match t.xyz(&sd) {
                Ok(xyz) => prop_assert!(finite_xyz(xyz), "{name}: {xyz:?}"),
                Err(e) => prop_assert!(documented_xyz_error(&e), "{name}: {e:?}"),
            }
        }
    }
}

proptest! {
    #![proptest_config(config(256))]

    /// A constant reflectance c on any valid grid, with any preferred
    /// methods, has Y = 100 c (to 1e-9 × 100 |c|) under every built-in
    /// illuminant, both methods and observers, whenever `xyz` is `Ok`:
    /// constant extrapolation and the ASTM E308 bandpass-edge fold both keep
    /// the full weight of the illuminant.
    #[test]
    fn perfect_reflector_has_y_100(
        w in valid_wavelengths(),
        c in prop_oneof![Just(1.0), -10.0f64..10.0],
        m in interpolation(),
        e in extrapolation(),
    ) {
        let n = w.len();
        let sd = SampledSpectrum::new(w, vec![c; n])
            .expect("valid")
            .with_interpolation(m)
            .with_extrapolation(e);
        for (name, t) in ALL_ILLUMINANTS.iter() {
            if let Ok(xyz) = t.xyz(&sd) {
                prop_assert!((xyz.y - 100.0 * c).abs() <= 1e-9 * 100.0 * c.abs(), "{name}: {xyz:?}");
            }
        }
    }

    /// `emissive_xyz_relative` (both methods and observers) of a valid
    /// spectrum is `Ok` with Y = 100 (to 1e-9) and finite X, Z when its
    /// luminance Y under illuminant E is positive, `ZeroNormalisation` when
    /// it is <= 0, and otherwise the same documented error as `xyz`.
    /// (A subnormal Y, once an overflow, is covered by
    /// `regression_emissive_relative_with_subnormal_luminance`.)
    #[test]
    fn emissive_relative_has_y_100(sd in valid_spectrum_with_preferences()) {
        for method in METHODS {
            for observer in OBSERVERS {
                let plain = Tristimulus::new(observer, None, method).expect("E").xyz(&sd);
                let relative = emissive_xyz_relative(&sd, observer, method);
                match (plain, relative) {
                    (Ok(p), Ok(r)) => {
                        prop_assert!(p.y > 0.0, "{p:?}");
                        prop_assert!((r.y - 100.0).abs() <= 1e-9, "{r:?}");
                        prop_assert!(finite_xyz(r), "{r:?}");
                    }
                    (Ok(p), Err(e)) => {
                        prop_assert!(p.y <= 0.0, "{p:?}: {e:?}");
                        prop_assert!(matches!(e, Error::ZeroNormalisation { .. }), "{e:?}");
                    }
                    (Err(e1), Err(e2)) => prop_assert_eq!(e1, e2),
                    (Err(e), Ok(r)) => prop_assert!(false, "xyz {e:?} but relative {r:?}"),
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------
// 8. ASTM E308 accepts 1, 5, 10 and 20 nm only
// ---------------------------------------------------------------------------

static ASTM: LazyLock<Vec<(String, Tristimulus)>> = LazyLock::new(|| {
    let d65 = data::illuminant("D65").expect("D65");
    let mut out = Vec::new();
    for observer in OBSERVERS {
        for (name, ill) in [("D65", Some(d65)), ("E", None)] {
            let t =
                Tristimulus::new(observer, ill, TristimulusMethod::AstmE308).expect("tristimulus");
            out.push((format!("{observer:?}/{name}"), t));
        }
    }
    out
});

/// Intervals ASTM E308 must reject: random in 0.5..40, other whole numbers,
/// and near misses of the accepted ones.
fn rejected_interval() -> BoxedStrategy<f64> {
    prop_oneof![
        3 => 0.5f64..40.0,
        1 => (1u32..=40).prop_map(f64::from),
        1 => (prop::sample::select(vec![1.0, 5.0, 10.0, 20.0]),
              prop::sample::select(vec![-1e-6, 1e-6, -1e-3, 1e-3, 0.5]))
            .prop_map(|(i, d)| i + d),
    ]
    .prop_filter("accepted interval", |i| ![1.0, 5.0, 10.0, 20.0].contains(i))
    .boxed()
}

proptest! {
    #![proptest_config(config(256))]

    /// ASTM E308 on a uniform grid starting at 400 nm with 2–30 samples is
    /// `AstmE308Interval` for every interval other than 1, 5, 10 and 20 nm
    /// (both observers, D65 and E).
    #[test]
    fn astm_rejects_other_intervals(
        interval in rejected_interval(),
        n in 2usize..30,
        v in prop::collection::vec(0.0f64..1.0, 30),
    ) {
        let grid = SpectralShape::new(400.0, 400.0 + (n - 1) as f64 * interval, interval);
        prop_assume!(grid.is_ok());
        let sd = SampledSpectrum::from_shape(grid.expect("checked"), v[..n].to_vec())
            .expect("valid");
        for (name, t) in ASTM.iter() {
            let r = t.xyz(&sd);
            prop_assert!(matches!(r, Err(Error::AstmE308Interval { .. })), "{name} @ {interval}: {r:?}");
        }
    }

    /// Control: at exactly 1, 5, 10 or 20 nm from 400 nm with 6–30 samples,
    /// ASTM E308 is `Ok` and finite.
    #[test]
    fn astm_accepts_its_intervals(
        interval in prop::sample::select(vec![1.0, 5.0, 10.0, 20.0]),
        n in 6usize..30,
        v in prop::collection::vec(0.0f64..1.0, 30),
    ) {
        let grid = shape(400.0, 400.0 + (n - 1) as f64 * interval, interval);
        let sd = SampledSpectrum::from_shape(grid, v[..n].to_vec()).expect("valid");
        for (name, t) in ASTM.iter() {
            let r = t.xyz(&sd);
            prop_assert!(matches!(r, Ok(xyz) if finite_xyz(xyz)), "{name} @ {interval}: {r:?}");
        }
    }
}

// ---------------------------------------------------------------------------
// 9. Blackbodies and the D series
// ---------------------------------------------------------------------------

/// Shapes to sample blackbodies on: common ones, and random uniform ones
/// with at least one 1 nm CMF wavelength (360–830) inside their range.
fn blackbody_shape() -> BoxedStrategy<SpectralShape> {
    prop_oneof![
        prop::sample::select(vec![
            SpectralShape::CMFS,
            shape(380.0, 780.0, 5.0),
            shape(360.0, 830.0, 10.0),
            shape(380.0, 780.0, 20.0),
            shape(300.0, 900.0, 1.0),
        ]),
        uniform_wavelengths()
            .prop_filter("Sprague needs 6 and a CMF wavelength inside", |w| {
                let (lo, hi) = (w[0].ceil().max(360.0), w[w.len() - 1].floor().min(830.0));
                w.len() >= 6 && lo <= hi
            })
            .prop_map(|w| {
                SampledSpectrum::new(w.clone(), vec![0.0; w.len()])
                    .expect("valid")
                    .shape()
                    .expect("uniform")
            }),
    ]
    .boxed()
}

proptest! {
    #![proptest_config(config(256))]

    /// `sd_blackbody(T, shape)` for T in 500..50000 K is finite and positive
    /// at every wavelength of the shape, and its relative emissive XYZ (both
    /// methods, both observers) has Y = 100 (to 1e-9) and finite X and Z —
    /// or, for ASTM E308 on a grid it does not accept, a documented error.
    #[test]
    fn blackbody_is_finite_and_positive(t in 500.0f64..50000.0, grid in blackbody_shape()) {
        let sd = sd_blackbody(t, grid).expect("valid temperature");
        prop_assert_eq!(sd.len(), grid.len());
        prop_assert!(sd.values().iter().all(|v| v.is_finite() && *v > 0.0), "{:?}", sd.values());
        for method in METHODS {
            for observer in OBSERVERS {
                match emissive_xyz_relative(&sd, observer, method) {
                    Ok(xyz) => {
                        prop_assert!((xyz.y - 100.0).abs() <= 1e-9, "{xyz:?}");
                        prop_assert!(finite_xyz(xyz), "{xyz:?}");
                    }
                    Err(e) => {
                        prop_assert!(method == TristimulusMethod::AstmE308, "{e:?}");
                        prop_assert!(documented_xyz_error(&e), "{e:?}");
                    }
                }
            }
        }
    }

    /// The blackbody's chromaticity x = X / (X + Y + Z) falls as T rises
    /// (the Planckian locus runs from red to blue): for T₂ >= 1.01 T₁, both
    /// in 500..50000 K, x(T₁) > x(T₂) (CIE 1931, Integration, CMF grid).
    #[test]
    fn blackbody_chromaticity_falls_with_temperature(t1 in 500.0f64..49000.0, f in 1.01f64..100.0) {
        let t2 = (t1 * f).min(50000.0);
        prop_assume!(t2 >= 1.01 * t1);
        let x = |t: f64| {
            let sd = sd_blackbody(t, SpectralShape::CMFS).expect("valid");
            let xyz = emissive_xyz_relative(&sd, Observer::Cie1931, TristimulusMethod::Integration)
                .expect("xyz");
            xyz.x / (xyz.x + xyz.y + xyz.z)
        };
        prop_assert!(x(t1) > x(t2), "x({t1}) = {} <= x({t2}) = {}", x(t1), x(t2));
    }

    /// `sd_blackbody` rejects every non-finite or non-positive temperature
    /// with `OutOfDomain`.
    #[test]
    fn blackbody_rejects_bad_temperatures(
        t in prop_oneof![
            prop::sample::select(vec![f64::NAN, f64::INFINITY, f64::NEG_INFINITY, 0.0, -0.0]),
            -1e6f64..0.0,
        ]
    ) {
        let r = sd_blackbody(t, SpectralShape::CMFS);
        prop_assert!(matches!(r, Err(Error::OutOfDomain { .. })), "{r:?}");
    }

    /// `sd_from_cct(T)` is `Ok` (finite values, 300–830 nm) exactly for T in
    /// 4000..=25000 K — endpoints included — and `OutOfDomain` for every
    /// other f64, NaN and ±inf included; `cie_d::cct_to_xy` has the same
    /// domain and gives finite xy.
    #[test]
    fn sd_from_cct_domain(
        t in prop_oneof![
            4 => 4000.0f64..=25000.0,
            2 => wild_f64(),
            1 => prop::sample::select(vec![
                4000.0,
                25000.0,
                4000.0f64.next_down(),
                25000.0f64.next_up(),
                3999.999999,
                25000.000001,
                f64::NAN,
                f64::INFINITY,
                f64::NEG_INFINITY,
            ]),
        ]
    ) {
        let inside = (4000.0..=25000.0).contains(&t);
        match (sd_from_cct(t), cie_d::cct_to_xy(t)) {
            (Ok(sd), Ok(xy)) => {
                prop_assert!(inside, "{t} accepted");
                prop_assert!(sd.values().iter().all(|v| v.is_finite()));
                prop_assert_eq!(sd.range(), (300.0, 830.0));
                prop_assert!(xy.iter().all(|v| v.is_finite()));
            }
            (Err(e1), Err(e2)) => {
                prop_assert!(!inside, "{t} rejected: {e1}");
                prop_assert!(matches!(e1, Error::OutOfDomain { .. }), "{e1:?}");
                prop_assert!(matches!(e2, Error::OutOfDomain { .. }), "{e2:?}");
            }
            other => prop_assert!(false, "{t}: sd_from_cct and cct_to_xy disagree: {other:?}"),
        }
    }
}

// ---------------------------------------------------------------------------
// 10. Arithmetic
// ---------------------------------------------------------------------------

/// Two spectra on different wavelengths: one shifted by 1e-6–50 nm, or
/// with a sample dropped from either end.
fn mismatched_pair() -> BoxedStrategy<(SampledSpectrum, SampledSpectrum)> {
    (
        spectrum_on(valid_wavelengths()),
        prop_oneof![(1e-6f64..50.0).prop_map(Some), Just(None),],
        any::<bool>(),
    )
        .prop_filter_map("needs 2 samples to drop one", |(a, shift, front)| {
            let (w, v) = (a.wavelengths().to_vec(), a.values().to_vec());
            let b = match shift {
                Some(d) => SampledSpectrum::new(w.iter().map(|x| x + d).collect(), v),
                None if w.len() >= 2 && front => {
                    SampledSpectrum::new(w[1..].to_vec(), v[1..].to_vec())
                }
                None if w.len() >= 2 => {
                    let n = w.len() - 1;
                    SampledSpectrum::new(w[..n].to_vec(), v[..n].to_vec())
                }
                None => return None,
            };
            Some((a, b.expect("valid")))
        })
        .boxed()
}

proptest! {
    #![proptest_config(config(256))]

    /// On the same wavelengths, `product`, `sum` and `scaled` are exactly
    /// element-wise (bit for bit `a·b`, `a+b`, `a·f`), keep the wavelengths,
    /// and `sum` / `product` commute.
    #[test]
    fn arithmetic_is_element_wise(
        (w, va, vb) in valid_wavelengths().prop_flat_map(|w| {
            let n = w.len();
            (Just(w), values(n), values(n))
        }),
        factor in -10.0f64..10.0,
    ) {
        let a = SampledSpectrum::new(w.clone(), va.clone()).expect("valid");
        let b = SampledSpectrum::new(w.clone(), vb.clone()).expect("valid");
        let p = a.product(&b).expect("same grid");
        let s = a.sum(&b).expect("same grid");
        let k = a.scaled(factor);
        for sd in [&p, &s, &k] {
            prop_assert_eq!(sd.wavelengths(), &w[..]);
        }
        for i in 0..w.len() {
            prop_assert_eq!(p.values()[i].to_bits(), (va[i] * vb[i]).to_bits());
            prop_assert_eq!(s.values()[i].to_bits(), (va[i] + vb[i]).to_bits());
            prop_assert_eq!(k.values()[i].to_bits(), (va[i] * factor).to_bits());
        }
        let (bp, bs) = (b.product(&a).expect("same grid"), b.sum(&a).expect("same grid"));
        prop_assert_eq!(bp.values(), p.values());
        prop_assert_eq!(bs.values(), s.values());
    }

    /// On different wavelengths (shifted by >= 1e-6 nm, or one sample
    /// fewer), `product` and `sum` are `WavelengthsDiffer`, naming the
    /// operation and both lengths, in both orders.
    #[test]
    fn arithmetic_rejects_mismatched_wavelengths((a, b) in mismatched_pair()) {
        for (l, r) in [(&a, &b), (&b, &a)] {
            for (op, out) in [("product", l.product(r)), ("sum", l.sum(r))] {
                match out {
                    Err(Error::WavelengthsDiffer { operation, left_len, right_len, .. }) => {
                        prop_assert_eq!(operation, op);
                        prop_assert_eq!((left_len, right_len), (l.len(), r.len()));
                    }
                    other => prop_assert!(false, "{op}: {other:?}"),
                }
            }
        }
    }
}

// ---------------------------------------------------------------------------
// Regression tests for defects found by these properties (all fixed)
// ---------------------------------------------------------------------------

/// `SpectralShape::new` with more steps than a usize holds (here 1e20, or
/// an `end - start` that overflows to inf) should be an error; it panics
/// with "attempt to add with overflow" in debug builds and returns `Ok`
/// with `len() == 0` (yet `is_empty() == false`) in release builds.
#[test]
fn regression_shape_with_huge_step_count() {
    for (start, end, interval) in [(0.0, 1e20, 1.0), (-1e308, 1e308, 1.0), (0.0, 1e300, 1e-300)] {
        match SpectralShape::new(start, end, interval) {
            Ok(s) => assert_ne!(s.len(), 0, "{start}..{end} @ {interval}"),
            Err(e) => assert!(!e.to_string().is_empty()),
        }
    }
}

/// `SpectralShape::new(start, end, interval)` with `start < end` but an
/// interval so large that the span is under half a step (here 380..780 nm
/// at 1e12 nm) should be `ShapeEndUnreachable`; it is `Ok` with one
/// wavelength, which is `end`, while `start()` is `start`.  (The 1e-9
/// tolerance is absolute when the step count is below 1, and for step counts
/// above ~1e8 it grows past a tenth of a step, accepting unreachable ends.)
#[test]
fn regression_shape_with_span_below_one_step() {
    for (start, end, interval) in [(380.0, 780.0, 1e12), (0.0, 300.0, f64::MAX)] {
        match SpectralShape::new(start, end, interval) {
            Ok(s) => assert_eq!(s.wavelength(0), s.start(), "{s:?}: {:?}", s.wavelengths()),
            Err(e) => assert!(matches!(e, Error::ShapeEndUnreachable { .. }), "{e:?}"),
        }
    }
}

/// `emissive_xyz_relative` of a spectrum whose luminance is positive but
/// subnormal (a constant 1e-312) should give Y = 100 or an error; it returns
/// `Ok` with X = Y = Z = inf, because 100 / Y overflows.
#[test]
fn regression_emissive_relative_with_subnormal_luminance() {
    let sd = SampledSpectrum::constant(shape(380.0, 780.0, 5.0), 1e-312).expect("valid");
    for method in METHODS {
        match emissive_xyz_relative(&sd, Observer::Cie1931, method) {
            Ok(xyz) => assert!((xyz.y - 100.0).abs() <= 1e-9 && finite_xyz(xyz), "{xyz:?}"),
            Err(e) => assert!(matches!(e, Error::ZeroNormalisation { .. }), "{e:?}"),
        }
    }
}

/// `Tristimulus::xyz` of a valid spectrum with large but finite values (a
/// constant 1e307) returns `Ok` with NaN XYZ: the Sprague boundary padding
/// (coefficients up to 3033/209) overflows to ±inf and inf − inf is NaN.
#[test]
fn regression_xyz_of_huge_finite_values() {
    let sd = SampledSpectrum::constant(shape(380.0, 780.0, 5.0), 1e307).expect("valid");
    let t = Tristimulus::new(Observer::Cie1931, None, TristimulusMethod::Integration).expect("E");
    match t.xyz(&sd) {
        Ok(xyz) => assert!(finite_xyz(xyz), "{xyz:?}"),
        Err(e) => assert!(!e.to_string().is_empty()),
    }
}

/// `Tristimulus::weights_with_k` accepts a non-finite k that `xyz_with_k`
/// rejects with `OutOfDomain`, so the weights (and every XYZ applied from
/// them) are NaN.
#[test]
fn regression_weights_with_non_finite_k() {
    let t = Tristimulus::new(Observer::Cie1931, None, TristimulusMethod::Integration).expect("E");
    let w = shape(380.0, 780.0, 5.0).wavelengths();
    let sd = SampledSpectrum::new(w.clone(), vec![1.0; w.len()]).expect("valid");
    assert!(matches!(
        t.xyz_with_k(&sd, f64::NAN),
        Err(Error::OutOfDomain { .. })
    ));
    let r = t.weights_with_k(&w, Interpolation::Auto, f64::NAN);
    assert!(matches!(r, Err(Error::OutOfDomain { .. })), "{r:?}");
}

/// `Tristimulus::weights(&[], _)` should be `EmptySpectrum` (no spectrum
/// has no wavelengths); it is `Ok` with zero bands, whose `apply(&[])` is
/// `Ok(0, 0, 0)` while `apply_batch(&[])` is `BatchLength`.
#[test]
fn regression_weights_of_no_wavelengths() {
    let t = Tristimulus::new(Observer::Cie1931, None, TristimulusMethod::Integration).expect("E");
    let r = t.weights(&[], Interpolation::Auto);
    assert!(matches!(r, Err(Error::EmptySpectrum)), "{r:?}");
}

//! `prism::difference` against colour-science 0.4.7 and Sharma, Wu & Dalal (2005).
//!
//! * Every expected ΔE here comes from colour-science (committed in
//!   `tests/reference/colour_difference.json` by
//!   `tests/reference/generate_colour_difference.py`) or from the paper
//!   (`tests/reference/sharma2005_ciede2000.csv`); none from prism.
//! * Property tests (proptest) check identity, symmetry where the formula is
//!   symmetric, no NaN for finite input and no panic for any input.
//!
//! Each test states its tolerance in its doc comment.  Runs in well under a
//! second in release.

use std::collections::BTreeMap;
use std::sync::OnceLock;

use prism::difference::{
    Cie1994Application, CmcLc, DeltaE, ParametricFactors, delta_e, delta_e_batch, delta_e_cie1976,
    delta_e_cie1994, delta_e_cie2000, delta_e_cie2000_batch, delta_e_cmc,
};
use proptest::prelude::*;
use serde_json::Value;

mod common;
use common::json;

// ---------------------------------------------------------------------------
// Reference data
// ---------------------------------------------------------------------------

/// Agreement with colour-science required on every pair and formula.
const COLOUR_TOL: f64 = 1e-9;

struct Case {
    id: u64,
    group: String,
    lab_1: [f64; 3],
    lab_2: [f64; 3],
    /// colour's ΔE per formula column.
    colour: BTreeMap<String, f64>,
    /// CIEDE2000 hue-tie analysis, where colour's branch hinged on rounding.
    tie: Option<Value>,
}

/// A Lab triple stored as three repr strings, parsed exactly (serde_json's
/// default number parser can be 1 ulp off; `str::parse` is correctly
/// rounded, and at a hue tie 1 ulp is a different pair).
fn lab(v: &Value) -> [f64; 3] {
    let a = v.as_array().expect("Lab array");
    assert_eq!(a.len(), 3);
    [0, 1, 2].map(|i| {
        a[i].as_str()
            .expect("Lab component as a string")
            .parse()
            .unwrap()
    })
}

fn document() -> &'static Value {
    static DOC: OnceLock<Value> = OnceLock::new();
    DOC.get_or_init(|| json(include_str!("reference/colour_difference.json")))
}

fn formulas() -> Vec<String> {
    document()["formulas"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect()
}

fn cases() -> &'static [Case] {
    static CASES: OnceLock<Vec<Case>> = OnceLock::new();
    CASES.get_or_init(|| {
        let names = formulas();
        document()["cases"]
            .as_array()
            .unwrap()
            .iter()
            .map(|c| Case {
                id: c["id"].as_u64().unwrap(),
                group: c["group"].as_str().unwrap().to_string(),
                lab_1: lab(&c["lab_1"]),
                lab_2: lab(&c["lab_2"]),
                colour: names
                    .iter()
                    .map(|n| (n.clone(), c[n.as_str()].as_f64().expect("finite ΔE")))
                    .collect(),
                tie: c.get("colour_hue_tie").cloned(),
            })
            .collect()
    })
}

/// The prism formula behind each JSON column.
fn method(column: &str) -> DeltaE {
    match column {
        "cie1976" => DeltaE::Cie1976,
        "cie1994_graphic_arts" => DeltaE::Cie1994(Cie1994Application::GraphicArts),
        "cie1994_textiles" => DeltaE::Cie1994(Cie1994Application::Textiles),
        "cmc_2_1" => DeltaE::Cmc(CmcLc::ACCEPTABILITY),
        "cmc_1_1" => DeltaE::Cmc(CmcLc::PERCEPTIBILITY),
        "cie2000" => DeltaE::Ciede2000(ParametricFactors::REFERENCE),
        "cie2000_textiles" => DeltaE::Ciede2000(ParametricFactors::TEXTILES),
        "cie2000_k_1.5_0.8_1.3" => {
            DeltaE::Ciede2000(ParametricFactors::new(1.5, 0.8, 1.3).unwrap())
        }
        other => panic!("unknown formula column {other}"),
    }
}

/// colour's value for `column` on `case`, on the exact-arithmetic hue branch:
/// where colour's rounded CIEDE2000 hue angles took the other branch of a
/// tie, the generator's re-run of colour on a pair nudged 1e-13 rad to the
/// exact side (see the generator's `tie_analysis`).
fn expected(case: &Case, column: &str) -> f64 {
    if let Some(tie) = &case.tie
        && column.starts_with("cie2000")
        && !tie["colour_takes_exact_branch"].as_bool().unwrap()
    {
        return tie["exact_branch"][column].as_f64().unwrap();
    }
    case.colour[column]
}

/// Worst |prism − colour| over all pairs for one column; panics listing
/// every pair beyond [`COLOUR_TOL`].
fn check_column(column: &str) {
    let m = method(column);
    let mut worst = (0.0_f64, 0_u64, "");
    let mut worst_rel = 0.0_f64;
    let mut failures = Vec::new();
    for case in cases() {
        let want = expected(case, column);
        let got = m.delta_e(case.lab_1, case.lab_2);
        let err = (got - want).abs();
        if err.is_nan() || err > COLOUR_TOL {
            failures.push(format!(
                "#{} [{}] {:?} {:?}: prism {got} colour {want} (|Δ| {err:.3e})",
                case.id, case.group, case.lab_1, case.lab_2
            ));
        }
        if err > worst.0 {
            worst = (err, case.id, case.group.as_str());
        }
        if want != 0.0 {
            worst_rel = worst_rel.max(err / want.abs());
        }
    }
    eprintln!(
        "{column}: {} pairs, worst |prism − colour| = {:.3e} (#{} {}), worst relative {:.3e}",
        cases().len(),
        worst.0,
        worst.1,
        worst.2,
        worst_rel
    );
    assert!(
        failures.is_empty(),
        "{column}: {} failures:\n{}",
        failures.len(),
        failures.join("\n")
    );
}

// ---------------------------------------------------------------------------
// colour-science 0.4.7
// ---------------------------------------------------------------------------

/// The reference file is what the tests assume: colour 0.4.7, ≥ 1000 pairs
/// for each of the 8 formula columns, every group of the generator present.
#[test]
fn reference_file_is_complete() {
    let doc = document();
    assert_eq!(doc["colour_version"], "0.4.7");
    let names = formulas();
    assert_eq!(names.len(), 8);
    assert!(cases().len() >= 1000, "{} cases", cases().len());
    for group in [
        "uniform",
        "near",
        "identical",
        "grey",
        "hue_wrap",
        "hue_opposite",
        "antipodal",
        "conjugate",
        "large_chroma",
        "l_outside",
        "tiny_chroma",
        "cmc_boundary",
        "sharma",
    ] {
        assert!(
            cases().iter().any(|c| c.group == group),
            "group {group} missing"
        );
    }
    for case in cases() {
        assert_eq!(case.colour.len(), names.len());
    }
}

/// CIE 1976 ΔE*ab vs `delta_E_CIE1976`: 1e-9 absolute on every pair.
#[test]
fn cie1976_matches_colour() {
    check_column("cie1976");
}

/// CIE 1994 graphic arts vs `delta_E_CIE1994(textiles=False)`: 1e-9 absolute
/// on every pair.
#[test]
fn cie1994_graphic_arts_matches_colour() {
    check_column("cie1994_graphic_arts");
}

/// CIE 1994 textiles vs `delta_E_CIE1994(textiles=True)`: 1e-9 absolute on
/// every pair.
#[test]
fn cie1994_textiles_matches_colour() {
    check_column("cie1994_textiles");
}

/// CMC 2:1 vs `delta_E_CMC(l=2, c=1)`: 1e-9 absolute on every pair.
#[test]
fn cmc_2_1_matches_colour() {
    check_column("cmc_2_1");
}

/// CMC 1:1 vs `delta_E_CMC(l=1, c=1)`: 1e-9 absolute on every pair.
#[test]
fn cmc_1_1_matches_colour() {
    check_column("cmc_1_1");
}

/// CIEDE2000 (k = 1) vs `delta_E_CIE2000`: 1e-9 absolute on every pair (on
/// the exact branch at hue ties; see [`cie2000_hue_ties`]).
#[test]
fn cie2000_matches_colour() {
    check_column("cie2000");
}

/// CIEDE2000 textiles (k_L = 2) vs `delta_E_CIE2000(textiles=True)`: 1e-9
/// absolute on every pair (exact branch at hue ties).
#[test]
fn cie2000_textiles_matches_colour() {
    check_column("cie2000_textiles");
}

/// CIEDE2000 with k_L, k_C, k_H = 1.5, 0.8, 1.3 vs colour's
/// `intermediate_attributes_CIE2000` and `delta_E_CIE2000`'s final
/// expression: 1e-9 absolute on every pair (exact branch at hue ties).
#[test]
fn cie2000_general_factors_match_colour() {
    check_column("cie2000_k_1.5_0.8_1.3");
}

/// Hue ties (|Δh′| = 180° or h′₁ + h′₂ = 360° in exact arithmetic).  Where
/// colour's rounded angles fall on the exact branch prism agrees with
/// colour to 1e-9 (checked above).  Where they do not, prism must (a) differ
/// from colour's own number by more than 1e-9 — the tie is real, not a
/// rounding artefact — and (b) agree to 1e-9 with colour on the pair
/// nudged 1e-13 rad onto the exact side, and with prism on that pair.
#[test]
fn cie2000_hue_ties() {
    let ties: Vec<&Case> = cases().iter().filter(|c| c.tie.is_some()).collect();
    assert!(ties.len() >= 50, "only {} tie pairs", ties.len());
    let off: Vec<&&Case> = ties
        .iter()
        .filter(|c| {
            !c.tie.as_ref().unwrap()["colour_takes_exact_branch"]
                .as_bool()
                .unwrap()
        })
        .collect();
    assert!(
        !off.is_empty(),
        "the reference has no pair where colour's branch is off"
    );
    for case in &off {
        let tie = case.tie.as_ref().unwrap();
        let nudged = lab(&tie["exact_branch"]["nudged_lab_2"]);
        for column in ["cie2000", "cie2000_textiles", "cie2000_k_1.5_0.8_1.3"] {
            let m = method(column);
            let got = m.delta_e(case.lab_1, case.lab_2);
            let colour_raw = case.colour[column];
            assert!(
                (got - colour_raw).abs() > COLOUR_TOL,
                "#{} {column}: prism {got} equals colour's off-branch {colour_raw}",
                case.id
            );
            let colour_exact = tie["exact_branch"][column].as_f64().unwrap();
            assert!(
                (got - colour_exact).abs() <= COLOUR_TOL,
                "#{} {column}",
                case.id
            );
            let prism_nudged = m.delta_e(case.lab_1, nudged);
            assert!(
                (got - prism_nudged).abs() <= COLOUR_TOL,
                "#{} {column}",
                case.id
            );
        }
    }
    eprintln!(
        "hue ties: {} pairs, colour on the exact branch for {}, off it for {} (ids {:?})",
        ties.len(),
        ties.len() - off.len(),
        off.len(),
        off.iter().map(|c| c.id).collect::<Vec<_>>()
    );
}

/// The batch functions give bit-identical results to the per-pair
/// functions, for all formulas, on the reference pairs and on a batch large
/// enough to be split across rayon tasks.
#[test]
fn batch_equals_per_pair() {
    let mut lab_1: Vec<[f64; 3]> = cases().iter().map(|c| c.lab_1).collect();
    let mut lab_2: Vec<[f64; 3]> = cases().iter().map(|c| c.lab_2).collect();
    for column in formulas() {
        let m = method(&column);
        let batch = delta_e_batch(&lab_1, &lab_2, m).unwrap();
        for ((p, q), d) in lab_1.iter().zip(&lab_2).zip(&batch) {
            assert_eq!(d.to_bits(), delta_e(*p, *q, m).to_bits());
        }
    }
    while lab_1.len() < 20_000 {
        lab_1.extend_from_within(..);
        lab_2.extend_from_within(..);
    }
    let k = ParametricFactors::default();
    let batch = delta_e_cie2000_batch(&lab_1, &lab_2, k).unwrap();
    assert_eq!(batch.len(), lab_1.len());
    for ((p, q), d) in lab_1.iter().zip(&lab_2).zip(&batch) {
        assert_eq!(d.to_bits(), delta_e_cie2000(*p, *q, k).to_bits());
    }
    assert!(delta_e_cie2000_batch(&lab_1, &lab_2[1..], k).is_err());
}

// ---------------------------------------------------------------------------
// Sharma, Wu & Dalal (2005)
// ---------------------------------------------------------------------------

/// The 34 CIEDE2000 test pairs of Sharma, Wu & Dalal (2005) Table 1, all
/// within 1e-4 of the published 4-decimal ΔE00, in both argument orders.
#[test]
fn sharma_2005_all_34_pairs() {
    let text = include_str!("reference/sharma2005_ciede2000.csv");
    let mut lines = text
        .lines()
        .filter(|l| !l.starts_with('#') && !l.trim().is_empty());
    assert_eq!(lines.next().unwrap(), "pair,L1,a1,b1,L2,a2,b2,delta_e_00");
    let k = ParametricFactors::REFERENCE;
    let mut worst = (0.0_f64, 0);
    let mut n = 0;
    for line in lines {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(v.len(), 8, "{line}");
        let (p, q, want) = ([v[1], v[2], v[3]], [v[4], v[5], v[6]], v[7]);
        for got in [delta_e_cie2000(p, q, k), delta_e_cie2000(q, p, k)] {
            let err = (got - want).abs();
            assert!(err <= 1e-4, "pair {}: {got} vs {want}", v[0]);
            if err > worst.0 {
                worst = (err, v[0] as i32);
            }
        }
        n += 1;
    }
    assert_eq!(n, 34);
    eprintln!(
        "Sharma (2005): 34/34 within 1e-4, worst {:.2e} (pair {})",
        worst.0, worst.1
    );
}

// ---------------------------------------------------------------------------
// Properties
// ---------------------------------------------------------------------------

fn config(cases: u32) -> ProptestConfig {
    ProptestConfig {
        cases,
        failure_persistence: None,
        ..ProptestConfig::default()
    }
}

/// Everyday CIELAB: L* in [-50, 150], a*, b* in [-200, 200].
fn lab_typical() -> impl Strategy<Value = [f64; 3]> {
    (-50.0..150.0_f64, -200.0..200.0_f64, -200.0..200.0_f64).prop_map(|(l, a, b)| [l, a, b])
}

/// Any finite double, weighted towards the awkward ones: zeros of both
/// signs, subnormals, huge values up to `f64::MAX`, and ordinary values.
fn finite() -> impl Strategy<Value = f64> {
    prop_oneof![
        3 => -300.0..300.0_f64,
        1 => prop::num::f64::POSITIVE | prop::num::f64::NEGATIVE | prop::num::f64::ZERO
            | prop::num::f64::SUBNORMAL | prop::num::f64::NORMAL,
        1 => prop_oneof![
            Just(0.0), Just(-0.0), Just(f64::MAX), Just(-f64::MAX), Just(f64::MIN_POSITIVE),
            Just(5e-324), Just(1e154), Just(-1e200), Just(1e-170), Just(16.0), Just(180.0)
        ],
    ]
}

fn lab_finite() -> impl Strategy<Value = [f64; 3]> {
    prop_oneof![[finite(), finite(), finite()], lab_typical(),]
}

/// Any double at all, NaN and ±∞ included.
fn lab_any() -> impl Strategy<Value = [f64; 3]> {
    let any = prop_oneof![
        2 => finite(),
        1 => prop_oneof![Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY)],
        1 => prop::num::f64::ANY,
    ];
    [any.clone(), any.clone(), any]
}

/// A formula with parameters: the standard sets and random valid ones
/// (weights / factors in [0.1, 10]).
fn any_method() -> impl Strategy<Value = DeltaE> {
    prop_oneof![
        Just(DeltaE::Cie1976),
        Just(DeltaE::Cie1994(Cie1994Application::GraphicArts)),
        Just(DeltaE::Cie1994(Cie1994Application::Textiles)),
        Just(DeltaE::Cmc(CmcLc::ACCEPTABILITY)),
        Just(DeltaE::Cmc(CmcLc::PERCEPTIBILITY)),
        Just(DeltaE::Ciede2000(ParametricFactors::REFERENCE)),
        Just(DeltaE::Ciede2000(ParametricFactors::TEXTILES)),
        (0.1..10.0_f64, 0.1..10.0_f64).prop_map(|(l, c)| DeltaE::Cmc(CmcLc::new(l, c).unwrap())),
        (0.1..10.0_f64, 0.1..10.0_f64, 0.1..10.0_f64)
            .prop_map(|(l, c, h)| DeltaE::Ciede2000(ParametricFactors::new(l, c, h).unwrap())),
    ]
}

proptest! {
    #![proptest_config(config(4000))]

    /// ΔE(a, a) = 0 exactly, for every formula and any finite colour.
    #[test]
    fn identical_colours_have_zero_difference(a in lab_finite(), m in any_method()) {
        prop_assert_eq!(m.delta_e(a, a), 0.0);
    }

    /// CIE 1976 and CIEDE2000 are symmetric bit for bit: ΔE(a, b) = ΔE(b, a)
    /// exactly, for any finite colours.  (CIE 1994 and CMC are not symmetric;
    /// see `cie1994_and_cmc_are_not_symmetric`.)
    #[test]
    fn cie1976_and_cie2000_are_symmetric(a in lab_finite(), b in lab_finite(),
                                         l in 0.1..10.0_f64, c in 0.1..10.0_f64, h in 0.1..10.0_f64) {
        prop_assert_eq!(delta_e_cie1976(a, b).to_bits(), delta_e_cie1976(b, a).to_bits());
        for k in [ParametricFactors::REFERENCE, ParametricFactors::new(l, c, h).unwrap()] {
            let (ab, ba) = (delta_e_cie2000(a, b, k), delta_e_cie2000(b, a, k));
            prop_assert_eq!(ab.to_bits(), ba.to_bits(), "{:?} {:?}: {} vs {}", a, b, ab, ba);
        }
    }

    /// Symmetry in the everyday range too (where most of the hue branches
    /// are exercised), to the bit.
    #[test]
    fn cie2000_is_symmetric_in_the_everyday_range(a in lab_typical(), b in lab_typical()) {
        let k = ParametricFactors::REFERENCE;
        prop_assert_eq!(delta_e_cie2000(a, b, k).to_bits(), delta_e_cie2000(b, a, k).to_bits());
    }

    /// Finite input never gives NaN (nor a negative number), for every
    /// formula and parameter set, anywhere in the finite range of f64.
    #[test]
    fn finite_input_gives_a_number(a in lab_finite(), b in lab_finite(), m in any_method()) {
        let d = m.delta_e(a, b);
        prop_assert!(d >= 0.0, "{:?}: {:?} {:?} → {}", m, a, b, d);
    }

    /// Everyday input gives a finite number, for every formula.
    #[test]
    fn everyday_input_gives_a_finite_number(a in lab_typical(), b in lab_typical(), m in any_method()) {
        let d = m.delta_e(a, b);
        prop_assert!(d.is_finite() && d >= 0.0, "{:?}: {:?} {:?} → {}", m, a, b, d);
    }

    /// No input panics (NaN and ±∞ included), per pair or in a batch; a NaN
    /// component gives NaN, and all-finite input a number ≥ 0.
    #[test]
    fn any_input_is_handled(a in lab_any(), b in lab_any(), m in any_method()) {
        let d = m.delta_e(a, b);
        let batch = delta_e_batch(&[a, b], &[b, a], m).unwrap();
        prop_assert_eq!(batch[0].to_bits(), d.to_bits());
        let finite = a.iter().chain(&b).all(|v| v.is_finite());
        let nan = a.iter().chain(&b).any(|v| v.is_nan());
        if finite {
            prop_assert!(d >= 0.0, "{:?}: {:?} {:?} → {}", m, a, b, d);
        }
        if nan {
            prop_assert!(d.is_nan(), "{:?}: {:?} {:?} → {} (NaN in, number out)", m, a, b, d);
        }
    }
}

/// CIE 1994 and CMC weight by the first (reference) colour, so swapping the
/// arguments changes the result; e.g. a saturated reference against a grey
/// sample.  (Exact inequality; not a tolerance test.)
#[test]
fn cie1994_and_cmc_are_not_symmetric() {
    let (reference, sample) = ([50.0, 60.0, 20.0], [55.0, 0.0, 0.0]);
    for app in [
        Cie1994Application::GraphicArts,
        Cie1994Application::Textiles,
    ] {
        let (ab, ba) = (
            delta_e_cie1994(reference, sample, app),
            delta_e_cie1994(sample, reference, app),
        );
        assert!((ab - ba).abs() > 1.0, "{app:?}: {ab} {ba}");
    }
    for lc in [CmcLc::ACCEPTABILITY, CmcLc::PERCEPTIBILITY] {
        let (ab, ba) = (
            delta_e_cmc(reference, sample, lc),
            delta_e_cmc(sample, reference, lc),
        );
        assert!((ab - ba).abs() > 1.0, "{lc:?}: {ab} {ba}");
    }
}

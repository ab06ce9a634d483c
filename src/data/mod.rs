//! Built-in spectral data, embedded in the binary (no files needed at run time).
//!
//! The CSV files under `data/` were exported once from colour-science 0.4.7's
//! datasets by `data/export_colour_data.py`; `data/README.md` names the source
//! publication of each.  Each file is parsed the first time it is needed.

use std::sync::OnceLock;

use crate::error::{Error, Result};
use crate::spectra::{Interpolation, NamedSpectrum, SampledSpectrum, read_csv_str};

/// Embedded CSV text, by file.
mod files {
    pub const CIE_1931_2: &str = include_str!("../../data/cmfs/cie_1931_2.csv");
    pub const CIE_1964_10: &str = include_str!("../../data/cmfs/cie_1964_10.csv");
    pub const ILLUMINANTS: [&str; 7] = [
        include_str!("../../data/illuminants/a_d.csv"),
        include_str!("../../data/illuminants/d60.csv"),
        include_str!("../../data/illuminants/e.csv"),
        include_str!("../../data/illuminants/fl.csv"),
        include_str!("../../data/illuminants/fl3.csv"),
        include_str!("../../data/illuminants/led.csv"),
        include_str!("../../data/illuminants/hp.csv"),
    ];
    pub const D_SERIES_BASIS: &str = include_str!("../../data/d_series_basis.csv");
    pub const COLORCHECKER_N_OHTA: &str = include_str!("../../data/colorchecker_n_ohta.csv");
}

/// Parse embedded text; the files are ours and tested, so failure is a build defect.
fn parse(text: &str) -> Vec<NamedSpectrum> {
    read_csv_str(text).expect("embedded data/ CSV is valid")
}

fn find<'a>(
    set: &'a [NamedSpectrum],
    kind: &'static str,
    name: &str,
) -> Result<&'a SampledSpectrum> {
    find_entry(set, kind, name).map(|s| &s.spectrum)
}

/// [`find`]'s entry, with the name as the data spell it.
fn find_entry<'a>(
    set: &'a [NamedSpectrum],
    kind: &'static str,
    name: &str,
) -> Result<&'a NamedSpectrum> {
    let key = crate::math::name_key;
    set.iter()
        .find(|s| key(&s.name) == key(name))
        .ok_or_else(|| Error::UnknownName {
            kind,
            name: name.to_owned(),
            known: set
                .iter()
                .map(|s| s.name.as_str())
                .collect::<Vec<_>>()
                .join(", "),
        })
}

/// The CIE 15:2018 illuminants: A, D50, D55, D60, D65, D75, E, FL1–FL12,
/// FL3.1–FL3.15, LED-B1…B5, LED-BH1, LED-RGB1, LED-V1, LED-V2, HP1–HP5.
///
/// They prefer **linear** interpolation, as colour-science's do: the
/// fluorescent and LED lines would overshoot under Sprague.
pub fn illuminants() -> &'static [NamedSpectrum] {
    static CELL: OnceLock<Vec<NamedSpectrum>> = OnceLock::new();
    CELL.get_or_init(|| {
        (0..files::ILLUMINANTS.len())
            .flat_map(|f| illuminant_file(f).iter().cloned())
            .collect()
    })
}

/// The spectra of illuminant file `f`, parsed the first time (linear
/// interpolation, as colour-science gives its illuminants).
fn illuminant_file(f: usize) -> &'static [NamedSpectrum] {
    static CELLS: [OnceLock<Vec<NamedSpectrum>>; files::ILLUMINANTS.len()] =
        [const { OnceLock::new() }; files::ILLUMINANTS.len()];
    CELLS[f].get_or_init(|| {
        parse(files::ILLUMINANTS[f])
            .into_iter()
            .map(|n| NamedSpectrum {
                name: n.name,
                spectrum: n.spectrum.with_interpolation(Interpolation::Linear),
            })
            .collect()
    })
}

/// A built-in illuminant by name, ignoring case and punctuation, e.g. `"D65"`,
/// `"d-65"`, `"FL3.15"`.
pub fn illuminant(name: &str) -> Result<&'static SampledSpectrum> {
    illuminant_entry(name).map(|n| &n.spectrum)
}

/// [`illuminant`] with its name as the data spell it (`"d-65"` → `D65`).
/// Only the file whose header names it is parsed (a command needing one
/// illuminant does not pay for all 48).
pub fn illuminant_entry(name: &str) -> Result<&'static NamedSpectrum> {
    let key = crate::math::name_key;
    let wanted = key(name);
    let holds = |text: &str| {
        text.lines().next().is_some_and(|header| {
            header
                .split(',')
                .skip(1)
                .any(|cell| key(cell.trim()) == wanted)
        })
    };
    match files::ILLUMINANTS.iter().position(|text| holds(text)) {
        Some(f) => find_entry(illuminant_file(f), "illuminant", name),
        None => find_entry(illuminants(), "illuminant", name),
    }
}

/// The 24 patches of the ColorChecker, N. Ohta's measurements (380–780 nm, 5 nm).
pub fn colorchecker() -> &'static [NamedSpectrum] {
    static CELL: OnceLock<Vec<NamedSpectrum>> = OnceLock::new();
    CELL.get_or_init(|| parse(files::COLORCHECKER_N_OHTA))
}

/// A ColorChecker patch by name (case-insensitive), e.g. `"dark skin"`.
pub fn colorchecker_patch(name: &str) -> Result<&'static SampledSpectrum> {
    find(colorchecker(), "ColorChecker patch", name)
}

/// The CIE D-series basis functions S0, S1, S2 (300–830 nm, 5 nm).
pub fn d_series_basis() -> &'static [NamedSpectrum] {
    static CELL: OnceLock<Vec<NamedSpectrum>> = OnceLock::new();
    CELL.get_or_init(|| parse(files::D_SERIES_BASIS))
}

/// x̄, ȳ, z̄ of the CIE 1931 2° observer (360–830 nm, 1 nm).
pub(crate) fn cie_1931_2() -> &'static [NamedSpectrum] {
    static CELL: OnceLock<Vec<NamedSpectrum>> = OnceLock::new();
    CELL.get_or_init(|| parse(files::CIE_1931_2))
}

/// x̄₁₀, ȳ₁₀, z̄₁₀ of the CIE 1964 10° observer (360–830 nm, 1 nm).
pub(crate) fn cie_1964_10() -> &'static [NamedSpectrum] {
    static CELL: OnceLock<Vec<NamedSpectrum>> = OnceLock::new();
    CELL.get_or_init(|| parse(files::CIE_1964_10))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_listed_illuminant_is_there() {
        let mut expected: Vec<String> = ["A", "D50", "D55", "D60", "D65", "D75", "E"]
            .iter()
            .map(|s| s.to_string())
            .collect();
        expected.extend((1..=12).map(|i| format!("FL{i}")));
        expected.extend((1..=15).map(|i| format!("FL3.{i}")));
        expected.extend((1..=5).map(|i| format!("LED-B{i}")));
        expected.extend(["LED-BH1", "LED-RGB1", "LED-V1", "LED-V2"].map(String::from));
        expected.extend((1..=5).map(|i| format!("HP{i}")));
        assert_eq!(expected.len(), 48);
        for name in &expected {
            let s = illuminant(name).unwrap();
            assert_eq!(s.interpolation(), Interpolation::Linear);
        }
        assert_eq!(illuminants().len(), expected.len());
        assert!(matches!(illuminant("D66"), Err(Error::UnknownName { .. })));
    }

    #[test]
    fn tables_have_their_documented_shapes() {
        assert_eq!(colorchecker().len(), 24);
        assert_eq!(d_series_basis().len(), 3);
        for set in [cie_1931_2(), cie_1964_10()] {
            assert_eq!(set.len(), 3);
            assert_eq!(set[0].spectrum.range(), (360.0, 830.0));
            assert_eq!(set[0].spectrum.len(), 471);
        }
        assert_eq!(colorchecker_patch("Dark Skin").unwrap().len(), 81);
    }
}

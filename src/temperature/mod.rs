//! Colour temperature: the Planckian and daylight loci, and correlated colour
//! temperature (CCT) with Duv, a module per method named after its paper as
//! colour-science names them (`colour.temperature`).
//!
//! | module | direction | domain (else `Err(OutOfDomain)`) |
//! |---|---|---|
//! | [`ohno2013`] | uv ⇄ (CCT, Duv), the reference method | 1000–100 000 K, \|Duv\| ≤ 0.05 |
//! | [`robertson1968`] | uv ⇄ (CCT, Duv), 31 isotemperature lines | 1666.67–100 000 K (→ uv: to ∞), \|Duv\| ≤ 0.05 |
//! | [`mccamy1992`] | xy → CCT, cubic in the inverse slope | 2000–12 500 K, \|Duv\| ≤ 0.02 |
//! | [`hernandez1999`] | xy → CCT, exponentials, two epicentres | 3000–800 000 K, \|Duv\| ≤ 0.02 |
//! | [`cie_d`] | daylight locus CCT ⇄ xy | 4000–25 000 K, ≤ 0.01 in uv from the locus |
//! | [`planck1900`] | CCT → uv of a blackbody (the Planckian locus) | T ≥ 100 K |
//!
//! **CCT and Duv.** The CCT of a chromaticity is the temperature of the
//! blackbody whose chromaticity is nearest to it in the CIE 1960 UCS (u, v);
//! Duv is that distance, positive above the Planckian locus (towards green)
//! and negative below (towards magenta) (CIE 15:2018; ANSI C78.377).
//! The CIE considers a CCT meaningful only for |Duv| ≤ 0.05; the closed-form
//! approximations (McCamy, Hernández-Andrés) are accurate only much closer.
//!
//! **Domains.** Every function says where it is defined and returns
//! [`Error::OutOfDomain`](crate::Error) elsewhere — NaN and ±∞
//! included — rather than a number that looks right and is not
//! (colour-science's daylight-locus inverse gives 1904 K for illuminant A, whose
//! CCT is 2856 K). For the closed forms, which give a CCT only, where the
//! chromaticity lies is judged by its distance from the Planckian locus
//! ([`planckian_locus_nearest`]), independent of the formula being checked.
//!
//! Coordinates are converted with [`crate::models::cie_ucs`].

pub mod cie_d;
pub mod hernandez1999;
mod locus;
pub mod mccamy1992;
pub mod ohno2013;
pub mod planck1900;
pub mod robertson1968;

use crate::error::{Error, Result};

pub use locus::planckian_locus_nearest;

/// A correlated colour temperature (K) and its Duv (signed distance from the
/// Planckian locus in CIE 1960 uv; > 0 above the locus).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CctDuv {
    /// Correlated colour temperature, K.
    pub cct: f64,
    /// Duv, CIE 1960 uv units (dimensionless).
    pub duv: f64,
}

/// `Ok(())` when both coordinates are finite; otherwise the first non-finite one.
pub(crate) fn check_finite2(what: &'static str, c: [f64; 2]) -> Result<()> {
    for value in c {
        if !value.is_finite() {
            return Err(Error::OutOfDomain {
                what,
                expected: "a finite number",
                value,
            });
        }
    }
    Ok(())
}

/// The domain of a closed-form xy → CCT method: `xy` finite, and its nearest
/// Planckian point within `cct_range` (K) and `|Duv| ≤ duv_max`.  The
/// messages name the method (`cct_what`, `duv_what`) and the range expected.
pub(crate) fn check_near_planckian(
    xy: [f64; 2],
    (cct_what, cct_expected, cct_min, cct_max): (&'static str, &'static str, f64, f64),
    (duv_what, duv_expected, duv_max): (&'static str, &'static str, f64),
) -> Result<()> {
    check_finite2("xy chromaticity coordinate", xy)?;
    let p = planckian_locus_nearest(crate::models::cie_ucs::xy_to_uv(xy))?;
    check_range(cct_what, cct_expected, p.cct, cct_min, cct_max)?;
    check_range(duv_what, duv_expected, p.duv, -duv_max, duv_max)
}

/// `Ok(())` when `lo <= value <= hi` (NaN fails).
pub(crate) fn check_range(
    what: &'static str,
    expected: &'static str,
    value: f64,
    lo: f64,
    hi: f64,
) -> Result<()> {
    Error::domain(value >= lo && value <= hi, what, expected, value)
}

//! Colour models: everything XYZ converts into, a module per model, named as
//! colour-science names them (`colour.models`).
//!
//! Division by zero in a closed-form conversion follows colour-science's
//! `sdiv` "Ignore Zero Conversion" mode: `a / 0` is taken as 0.  Where a zero
//! has a better-defined answer (the chromaticity of black) the function says so.
//!
//! **No NaN from finite input**, within f64's range: components that are 0
//! or of magnitude 1e-30..1e30, and reference whites with components of 0 or within 1e-30..1e30
//! (any real colour, by tens of orders of magnitude; the inverse CIE
//! lightness cubes its input) never give NaN;
//! beyond that an intermediate may overflow to ∞ and ∞ − ∞ is NaN.  The
//! property tests check exactly these bounds.

pub mod cie_lab;
pub mod cie_luv;
pub mod cie_ucs;
pub mod cie_xyy;
pub mod common;
pub mod convert;
pub mod rgb;

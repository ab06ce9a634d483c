//! Standard observers: the CIE 1931 2° and CIE 1964 10° colour-matching functions.

use std::sync::OnceLock;

use crate::data;
use crate::error::{Error, Result};
use crate::spectra::SpectralShape;

/// A CIE standard colorimetric observer.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Default)]
pub enum Observer {
    /// CIE 1931 2° standard observer (x̄, ȳ, z̄).
    #[default]
    Cie1931,
    /// CIE 1964 10° supplementary standard observer (x̄₁₀, ȳ₁₀, z̄₁₀).
    Cie1964,
}

impl Observer {
    /// Its colour-matching functions, 360–830 nm at 1 nm (CIE 15:2018 Table 1 / 2).
    pub fn cmfs(self) -> &'static ColourMatchingFunctions {
        static C1931: OnceLock<ColourMatchingFunctions> = OnceLock::new();
        static C1964: OnceLock<ColourMatchingFunctions> = OnceLock::new();
        match self {
            Observer::Cie1931 => {
                C1931.get_or_init(|| ColourMatchingFunctions::from_table(data::cie_1931_2()))
            }
            Observer::Cie1964 => {
                C1964.get_or_init(|| ColourMatchingFunctions::from_table(data::cie_1964_10()))
            }
        }
    }

    /// Parse `"1931"`, `"2"`, `"CIE 1931 2"`, `"1964"`, `"10"`, `"CIE 1964 10"`.
    pub fn from_name(name: &str) -> Result<Self> {
        let n = name.trim().to_ascii_lowercase();
        match n.as_str() {
            "1931" | "2" | "cie 1931 2" | "cie1931" => Ok(Observer::Cie1931),
            "1964" | "10" | "cie 1964 10" | "cie1964" => Ok(Observer::Cie1964),
            _ => Err(Error::UnknownName {
                kind: "observer",
                name: name.to_owned(),
                known: "1931, 1964".into(),
            }),
        }
    }
}

/// Colour-matching functions x̄, ȳ, z̄ sampled on a regular grid.
#[derive(Debug, Clone, PartialEq)]
pub struct ColourMatchingFunctions {
    shape: SpectralShape,
    xyz: [Vec<f64>; 3],
}

impl ColourMatchingFunctions {
    fn from_table(table: &[crate::spectra::NamedSpectrum]) -> Self {
        let shape = table[0]
            .spectrum
            .shape()
            .expect("embedded CMFs are on a regular grid");
        assert_eq!(
            shape,
            SpectralShape::CMFS,
            "embedded CMFs are 360–830 nm @ 1 nm"
        );
        ColourMatchingFunctions {
            shape,
            xyz: [0, 1, 2].map(|i| table[i].spectrum.values().to_vec()),
        }
    }

    /// The grid, 360–830 nm at 1 nm for the built-in observers.
    pub fn shape(&self) -> SpectralShape {
        self.shape
    }

    /// x̄ (index 0), ȳ (1) or z̄ (2); `None` for any other index.
    pub fn component(&self, i: usize) -> Option<&[f64]> {
        self.xyz.get(i).map(Vec::as_slice)
    }

    /// [x̄, ȳ, z̄].
    pub fn components(&self) -> [&[f64]; 3] {
        self.xyz.each_ref().map(Vec::as_slice)
    }

    /// x̄.
    pub fn x_bar(&self) -> &[f64] {
        &self.xyz[0]
    }

    /// ȳ, the CIE photopic luminous efficiency V(λ) for the 1931 observer.
    pub fn y_bar(&self) -> &[f64] {
        &self.xyz[1]
    }

    /// z̄.
    pub fn z_bar(&self) -> &[f64] {
        &self.xyz[2]
    }

    /// [x̄, ȳ, z̄] at `wavelength` nm, linearly interpolated between the
    /// table's samples; zero outside the table's range (and for NaN).
    pub fn linear_at(&self, wavelength: f64) -> [f64; 3] {
        let (start, end) = (self.shape.start(), self.shape.end());
        if !(wavelength >= start && wavelength <= end) {
            return [0.0; 3];
        }
        let x = (wavelength - start) / self.shape.interval();
        let i = x.floor();
        let f = x - i;
        let i = i as usize;
        self.components().map(|c| {
            if i + 1 >= c.len() {
                c[c.len() - 1]
            } else {
                c[i] * (1.0 - f) + c[i + 1] * f
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linear_at_interpolates_inside_and_is_zero_outside() {
        let c = Observer::Cie1931.cmfs();
        let (x, y) = (c.x_bar(), c.y_bar());
        // 555.25 nm: a quarter of the way from the 555 to the 556 nm sample.
        let k = 555 - 360;
        let v = c.linear_at(555.25);
        assert_eq!(v[0], x[k] * 0.75 + x[k + 1] * 0.25);
        assert_eq!(c.linear_at(360.0)[1], y[0]);
        assert_eq!(c.linear_at(830.0)[1], y[y.len() - 1]);
        assert_eq!(c.linear_at(359.9), [0.0; 3]);
        assert_eq!(c.linear_at(830.1), [0.0; 3]);
        assert_eq!(c.linear_at(f64::NAN), [0.0; 3]);
    }

    #[test]
    fn components_by_index_and_all_three() {
        let c = Observer::Cie1931.cmfs();
        assert_eq!(c.component(0), Some(c.x_bar()));
        assert_eq!(c.component(2), Some(c.z_bar()));
        assert_eq!(c.component(3), None);
        assert_eq!(c.component(usize::MAX), None);
        assert_eq!(c.components(), [c.x_bar(), c.y_bar(), c.z_bar()]);
    }
}

//! Hexadecimal notation of encoded RGB (`colour.notation.hexadecimal`):
//! `#rrggbb`, each channel one 8-bit code value, `round(255 · c)` of the
//! value clipped to [0, 1].

use super::colourspace::clip;
use crate::error::{Error, Result};

/// Encoded RGB → `#rrggbb` (lower case), clipped to [0, 1] first (NaN → 0).
pub fn rgb_to_hex(encoded: [f64; 3]) -> String {
    let [r, g, b] = clip(encoded).map(|c| (c * 255.0).round() as u8);
    format!("#{r:02x}{g:02x}{b:02x}")
}

/// `#rrggbb` or `#rgb` (the `#` optional, blanks around ignored; `#rgb`
/// stands for `#rrggbb`) → encoded RGB in [0, 1], each channel `code / 255`.
///
/// Anything else is [`Error::NotHex`].
pub fn hex_to_rgb(text: &str) -> Result<[f64; 3]> {
    let not_hex = || Error::NotHex {
        text: text.to_owned(),
    };
    let h = text.trim().trim_start_matches('#');
    let digits: Vec<u8> = match h.len() {
        6 => h.as_bytes().to_vec(),
        3 => h.bytes().flat_map(|b| [b, b]).collect(),
        _ => return Err(not_hex()),
    };
    let digits = std::str::from_utf8(&digits).map_err(|_| not_hex())?;
    let mut out = [0.0; 3];
    for (i, o) in out.iter_mut().enumerate() {
        let pair = digits.get(2 * i..2 * i + 2).ok_or_else(not_hex)?;
        *o = f64::from(u8::from_str_radix(pair, 16).map_err(|_| not_hex())?) / 255.0;
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_clipped_code_values() {
        assert_eq!(rgb_to_hex([1.0, 0.5, 0.0]), "#ff8000");
        assert_eq!(rgb_to_hex([2.0, -1.0, f64::NAN]), "#ff0000");
    }

    #[test]
    fn parses_long_and_short_forms() {
        assert_eq!(hex_to_rgb("#ff8000").unwrap(), [1.0, 128.0 / 255.0, 0.0]);
        assert_eq!(hex_to_rgb(" f80 ").unwrap(), [1.0, 136.0 / 255.0, 0.0]);
        assert_eq!(hex_to_rgb("#FFFFFF").unwrap(), [1.0; 3]);
    }

    #[test]
    fn round_trips_every_code_value() {
        for c in 0..=255u8 {
            let v = f64::from(c) / 255.0;
            assert_eq!(hex_to_rgb(&rgb_to_hex([v; 3])).unwrap(), [v; 3]);
        }
    }

    #[test]
    fn rejects_what_is_not_hex() {
        for bad in ["", "#", "#12345", "#1234567", "#gg0000", "#ééé"] {
            let e = hex_to_rgb(bad).unwrap_err();
            assert_eq!(e, Error::NotHex { text: bad.into() });
            assert!(e.to_string().contains("expected #rrggbb or #rgb"), "{e}");
        }
    }
}

//! Deserialisers for the scene values that take several forms (a colour,
//! an index of refraction, `"auto"` or a count), and the walk that refuses
//! a key given twice.

use serde::Deserialize;
use serde::de::{self, Deserializer};
use serde_json::Value;

use super::{ColourSpec, IorSpec, MAX_SAMPLES, MAX_WAVELENGTHS, Samples, Wavelengths};
use crate::render::dielectric::Ior;

/// A walk over JSON that fails on a key given twice in one object, naming
/// its path (`lights[0].diffuse`).
pub(super) struct UniqueKeys(pub(super) String);

impl<'de> de::DeserializeSeed<'de> for UniqueKeys {
    type Value = ();
    fn deserialize<D: Deserializer<'de>>(self, d: D) -> Result<(), D::Error> {
        d.deserialize_any(self)
    }
}

impl<'de> de::Visitor<'de> for UniqueKeys {
    type Value = ();
    fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str("JSON")
    }
    fn visit_bool<E>(self, _: bool) -> Result<(), E> {
        Ok(())
    }
    fn visit_i64<E>(self, _: i64) -> Result<(), E> {
        Ok(())
    }
    fn visit_u64<E>(self, _: u64) -> Result<(), E> {
        Ok(())
    }
    fn visit_f64<E>(self, _: f64) -> Result<(), E> {
        Ok(())
    }
    fn visit_str<E>(self, _: &str) -> Result<(), E> {
        Ok(())
    }
    fn visit_unit<E>(self) -> Result<(), E> {
        Ok(())
    }
    fn visit_seq<A: de::SeqAccess<'de>>(self, mut a: A) -> Result<(), A::Error> {
        let mut i = 0;
        while a
            .next_element_seed(UniqueKeys(format!("{}[{i}]", self.0)))?
            .is_some()
        {
            i += 1;
        }
        Ok(())
    }
    fn visit_map<A: de::MapAccess<'de>>(self, mut a: A) -> Result<(), A::Error> {
        let mut seen = std::collections::HashSet::new();
        while let Some(k) = a.next_key::<String>()? {
            let path = if self.0.is_empty() {
                k.clone()
            } else {
                format!("{}.{k}", self.0)
            };
            if !seen.insert(k) {
                return Err(de::Error::custom(format!("{path}: the key is given twice")));
            }
            a.next_value_seed(UniqueKeys(path))?;
        }
        Ok(())
    }
}

impl<'de> Deserialize<'de> for IorSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Value::deserialize(d)?;
        IorSpec::from_value(&v)
            .map(IorSpec)
            .map_err(de::Error::custom)
    }
}

impl IorSpec {
    fn from_value(v: &Value) -> Result<Ior, String> {
        let bad = || {
            format!(
                "expected an index of refraction: a number, \"BK7\", \"SF11\", \
                 {{\"cauchy\": [A, B, C]}} or {{\"sellmeier\": {{\"b\": [3 numbers], \"c\": [3 numbers]}}}}; got {v}"
            )
        };
        let numbers = |v: &Value, n: std::ops::RangeInclusive<usize>| -> Result<Vec<f64>, String> {
            let a = v.as_array().ok_or_else(bad)?;
            if !n.contains(&a.len()) {
                return Err(bad());
            }
            a.iter().map(|x| x.as_f64().ok_or_else(bad)).collect()
        };
        if let Some(n) = v.as_f64() {
            return Ok(Ior::Constant(n));
        }
        if let Some(name) = v.as_str() {
            return Ior::named(name).ok_or_else(|| {
                format!("unknown glass {name:?}; built-in: \"BK7\", \"SF11\", \"N-SF11\"")
            });
        }
        let obj = v.as_object().filter(|o| o.len() == 1).ok_or_else(bad)?;
        if let Some(c) = obj.get("cauchy") {
            let c = numbers(c, 2..=3)?;
            return Ok(Ior::Cauchy {
                a: c[0],
                b: c[1],
                c: c.get(2).copied().unwrap_or(0.0),
            });
        }
        let s = obj
            .get("sellmeier")
            .and_then(Value::as_object)
            .ok_or_else(bad)?;
        if s.len() != 2 {
            return Err(bad());
        }
        let get = |k: &str| -> Result<[f64; 3], String> {
            let v = numbers(s.get(k).ok_or_else(bad)?, 3..=3)?;
            Ok([v[0], v[1], v[2]])
        };
        Ok(Ior::Sellmeier {
            b: get("b")?,
            c: get("c")?,
        })
    }
}

impl<'de> Deserialize<'de> for Samples {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Value::deserialize(d)?;
        if v.as_str() == Some("auto") {
            return Ok(Samples::Auto);
        }
        match v.as_u64() {
            Some(n) => Ok(Samples::Count(n.min(usize::MAX as u64) as usize)),
            None => Err(de::Error::custom(format!(
                "expected \"auto\" or a whole number of samples (1–{MAX_SAMPLES}); got {v}"
            ))),
        }
    }
}

impl<'de> Deserialize<'de> for Wavelengths {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Value::deserialize(d)?;
        if v.as_str() == Some("auto") {
            return Ok(Wavelengths::Auto);
        }
        match v.as_u64() {
            Some(n) => Ok(Wavelengths::Count(n.min(usize::MAX as u64) as usize)),
            None => Err(de::Error::custom(format!(
                "expected \"auto\" or a whole number of wavelengths (1–{MAX_WAVELENGTHS}); got {v}"
            ))),
        }
    }
}

const COLOUR_FORMS: &str = "[r, g, b], {\"illuminant\": NAME, \"scale\": s}, \
     {\"blackbody\": KELVIN, \"scale\": s}, {\"csv\": PATH, \"column\": NAME}, \
     or {\"wavelengths\": [...], \"values\": [...]}";

impl<'de> Deserialize<'de> for ColourSpec {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        let v = Value::deserialize(d)?;
        ColourSpec::from_value(&v).map_err(de::Error::custom)
    }
}

impl ColourSpec {
    fn from_value(v: &Value) -> Result<Self, String> {
        let bad = || format!("expected a colour: {COLOUR_FORMS}; got {v}");
        let num = |v: &Value| v.as_f64().ok_or_else(bad);
        if let Some(a) = v.as_array() {
            if a.len() != 3 {
                return Err(bad());
            }
            return Ok(ColourSpec::Rgb([num(&a[0])?, num(&a[1])?, num(&a[2])?]));
        }
        let obj = v.as_object().ok_or_else(bad)?;
        let scale = match obj.get("scale") {
            Some(s) => num(s)?,
            None => 1.0,
        };
        let allowed: &[&str] = if obj.contains_key("illuminant") {
            &["illuminant", "scale"]
        } else if obj.contains_key("blackbody") {
            &["blackbody", "scale"]
        } else if obj.contains_key("csv") {
            &["csv", "column", "scale"]
        } else if obj.contains_key("wavelengths") {
            &["wavelengths", "values", "scale"]
        } else {
            return Err(bad());
        };
        if let Some(k) = obj.keys().find(|k| !allowed.contains(&k.as_str())) {
            return Err(format!(
                "unknown field `{k}` in a colour; expected one of {allowed:?}"
            ));
        }
        let text = |k: &str| {
            obj.get(k)
                .and_then(Value::as_str)
                .map(str::to_owned)
                .ok_or_else(|| format!("`{k}` must be a string"))
        };
        let list = |k: &str| -> Result<Vec<f64>, String> {
            obj.get(k)
                .and_then(Value::as_array)
                .ok_or_else(|| format!("`{k}` must be an array of numbers"))?
                .iter()
                .map(|x| {
                    x.as_f64()
                        .ok_or_else(|| format!("`{k}`: {x} is not a number"))
                })
                .collect()
        };
        Ok(match allowed[0] {
            "illuminant" => ColourSpec::Illuminant {
                name: text("illuminant")?,
                scale,
            },
            "blackbody" => ColourSpec::Blackbody {
                kelvin: num(&obj["blackbody"])?,
                scale,
            },
            "csv" => ColourSpec::Csv {
                path: text("csv")?,
                column: obj.get("column").map(|_| text("column")).transpose()?,
                scale,
            },
            _ => ColourSpec::Sampled {
                wavelengths: list("wavelengths")?,
                values: list("values")?,
                scale,
            },
        })
    }
}

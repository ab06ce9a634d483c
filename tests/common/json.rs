//! Numbers out of JSON: the CLI's output and the reference files.

use serde_json::Value;

/// `text` parsed as JSON; panics with the parse error and the text's start.
pub fn json(text: &str) -> Value {
    serde_json::from_str(text).unwrap_or_else(|e| {
        let start: String = text.chars().take(2000).collect();
        panic!("not JSON ({e}): {start}")
    })
}

/// A JSON array of numbers as `f64`s; panics naming the value otherwise.
pub fn floats(v: &Value) -> Vec<f64> {
    v.as_array()
        .unwrap_or_else(|| panic!("array: {v}"))
        .iter()
        .map(|x| x.as_f64().unwrap_or_else(|| panic!("number: {x}")))
        .collect()
}

//! Files the host reads and writes: operating points (trims) and linear models, as JSON with a
//! documented schema (`docs/file-formats.md`), linear models also as CSV matrices.

pub mod linear_model;
pub mod operating_point;

use std::path::Path;

/// Writes `value` as pretty JSON to `path`, creating parent folders.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<(), String> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create folder {}: {e}", dir.display()))?;
    }
    let text = serde_json::to_string_pretty(value).map_err(|e| format!("cannot encode {}: {e}", path.display()))?;
    std::fs::write(path, text + "\n").map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Reads a JSON file of the given `format` (its `"format"` field) into `T`, with errors that
/// name the file, and the line and column where the JSON itself is wrong.
pub fn read_json<T: serde::de::DeserializeOwned>(path: &Path, format: &str) -> Result<T, String> {
    let p = path.display();
    let text = std::fs::read_to_string(path).map_err(|e| format!("cannot read {p}: {e}"))?;
    let value: serde_json::Value =
        serde_json::from_str(&text).map_err(|e| format!("{p}:{}:{}: not valid JSON: {e}", e.line(), e.column()))?;
    match value.get("format").and_then(|f| f.as_str()) {
        Some(f) if f == format => {}
        Some(f) => {
            return Err(format!(
                "{p}: this is a `{f}` file, but a `{format}` file is needed here"
            ))
        }
        None => {
            return Err(format!(
                "{p}: no `format` field; expected a `{format}` file written by dasmat"
            ))
        }
    }
    serde_json::from_value(value).map_err(|e| format!("{p}: {e} (see docs/file-formats.md for the `{format}` schema)"))
}

/// Writes a CSV file: a header, then rows.
pub fn write_csv(path: &Path, header: &[String], rows: &[Vec<String>]) -> Result<(), String> {
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| format!("cannot create folder {}: {e}", dir.display()))?;
    }
    let mut text = header.join(",");
    text.push('\n');
    for r in rows {
        text.push_str(&r.join(","));
        text.push('\n');
    }
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// A float in full precision (round-trips exactly).
pub fn num(v: f64) -> String {
    format!("{v:?}")
}

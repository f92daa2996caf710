//! The fitted model as an aircraft definition file: the template's text with its `name`, its
//! description and its `polynomial` rows replaced (everything else — propulsion, mass,
//! controls, comments — kept as written), read back before it is written, so that a file the
//! fit writes always loads (`--aircraft fitted.toml`, `aircraft("fitted.toml")`).

use super::model::{Polynomial, Template};
use std::path::Path;

/// A number as TOML writes it so that it reads back to the same f64.
fn num(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains('.') || s.contains('e') || s.contains("inf") || s.contains("NaN") {
        s
    } else {
        format!("{s}.0")
    }
}

/// The file's text for `poly`, named `name`, with `note` (one or more comment lines) above the
/// polynomial.
pub fn fitted_text(t: &Template, poly: &Polynomial, name: &str, note: &str) -> Result<String, String> {
    let text = &t.text;
    let start = text
        .find("\npolynomial = [")
        .map(|i| i + 1)
        .ok_or_else(|| format!("{}: no `polynomial = [` line to replace", t.path.display()))?;
    let end = text[start..].find("\n]").map(|i| start + i + 2).ok_or_else(|| {
        format!(
            "{}: the polynomial's closing `]` is not on a line of its own",
            t.path.display()
        )
    })?;
    let mut rows = String::from("polynomial = [\n");
    for (m, k) in poly.terms.iter().zip(&poly.coef) {
        let cells: Vec<String> = k.iter().map(|v| num(*v)).collect();
        rows.push_str(&format!(
            "  [{:<18} {}],\n",
            format!("\"{}\",", m.name),
            cells.join(", ")
        ));
    }
    rows.push(']');
    let mut out = String::new();
    let mut named = false;
    for line in text[..start].lines() {
        if line.starts_with("name = ") && !named {
            out.push_str(&format!("name = \"{name}\"\n"));
            named = true;
        } else if line.starts_with("description = ") {
            out.push_str(&format!(
                "description = \"identified from flight data by dasmat fit ({})\"\n",
                t.path.display()
            ));
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    for l in note.lines() {
        out.push_str(&format!("# {l}\n"));
    }
    out.push_str(&rows);
    out.push_str(&text[end..]);
    // The α̇/β̇ derivatives are kept from the template (not fitted).
    Ok(out)
}

/// Writes the fitted file atomically after checking that it loads.
pub fn write_fitted(t: &Template, poly: &Polynomial, path: &Path, note: &str) -> Result<(), String> {
    let name = path
        .file_stem()
        .and_then(|s| s.to_str())
        .unwrap_or("fitted")
        .to_string();
    let text = fitted_text(t, poly, &name, note)?;
    // Checked in a private temporary folder (random name, mode 0700): no name in the shared
    // temporary folder that another user could plant a link under.
    let scratch = tempfile::Builder::new()
        .prefix("dasmat-fit-check-")
        .tempdir()
        .map_err(|e| format!("cannot make a temporary folder to check the fitted file: {e}"))?;
    let check = scratch.path().join(format!("{name}.toml"));
    crate::fileio::write_atomic(&check, text.as_bytes()).map_err(|e| format!("{}: {e}", check.display()))?;
    let loaded = Template::load(&check);
    drop(scratch);
    let loaded = loaded.map_err(|e| format!("the fitted file does not load (a bug): {e}"))?;
    if loaded.poly.coef != poly.coef {
        return Err("the fitted file does not read back to the fitted coefficients (a bug)".into());
    }
    crate::fileio::write_atomic(path, text.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))
}

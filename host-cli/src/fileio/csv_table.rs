//! CSV tables through the `csv` crate: reading the columns of a user's file (quoted headers
//! and fields as MATLAB's `writetable` and pandas' `to_csv` write them, a UTF-8 byte-order
//! mark, blank lines, spaces around fields) and writing header lines quoted where a name
//! needs it (a comma or a quote in it); `name [unit]` headers are written as they are.

use std::path::Path;

/// The header and numeric columns of a CSV file. Every row must have the header's number of
/// fields; every field must be a number (an empty field, as pandas writes a missing value, is
/// refused with its line and column name).
pub fn read_columns(path: &Path, shown: &str) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let bytes = bytes.strip_prefix(b"\xEF\xBB\xBF".as_slice()).unwrap_or(&bytes);
    let mut r = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .flexible(false)
        .from_reader(bytes);
    let header: Vec<String> = r
        .headers()
        .map_err(|e| format!("{shown}: {}", describe(&e)))?
        .iter()
        .map(str::to_string)
        .collect();
    if header.is_empty() || header.iter().all(String::is_empty) {
        return Err(format!(
            "{shown}: empty (a CSV table needs a header line of column names)"
        ));
    }
    let mut cols = vec![vec![]; header.len()];
    for rec in r.records() {
        let rec = rec.map_err(|e| format!("{shown}: {}", describe(&e)))?;
        let line = rec.position().map_or(0, |p| p.line());
        for (c, field) in rec.iter().enumerate() {
            let v = field
                .parse::<f64>()
                .map_err(|_| format!("{shown}:{line}: `{field}` in column `{}` is not a number", header[c]))?;
            cols[c].push(v);
        }
    }
    Ok((header, cols))
}

fn describe(e: &csv::Error) -> String {
    match e.kind() {
        csv::ErrorKind::UnequalLengths { pos, expected_len, len } => format!(
            "line {}: {len} fields, the header has {expected_len}",
            pos.as_ref().map_or(0, |p| p.line())
        ),
        csv::ErrorKind::Utf8 { pos, .. } => format!("line {}: not UTF-8 text", pos.as_ref().map_or(0, |p| p.line())),
        _ => e.to_string(),
    }
}

/// One CSV line of `fields` (no newline), each quoted only where it must be.
pub fn line<S: AsRef<str>>(fields: &[S]) -> String {
    let mut w = csv::WriterBuilder::new()
        .terminator(csv::Terminator::Any(b'\n'))
        .from_writer(vec![]);
    if w.write_record(fields.iter().map(|f| f.as_ref())).is_err() {
        return String::new();
    }
    let mut s = w
        .into_inner()
        .map(|b| String::from_utf8_lossy(&b).into_owned())
        .unwrap_or_default();
    if s.ends_with('\n') {
        s.pop();
    }
    s
}

//! Generic file input and output, below every file format of the project: atomic writes (a
//! reader or a killed run sees the old complete file or the new one, never a torn one), the
//! partial files of streamed results, JSON and CSV helpers, CSV tables, the MAT-file container
//! (levels 4 and 5) and path checks. The formats themselves (operating points, linear models,
//! FDC files, the MAT layout of runs) are in `files`.

pub mod csv_table;
pub mod mat;
pub mod paths;

use std::io::Write;
use std::path::Path;

/// Writes `bytes` to `path` atomically: into a temporary file in the same folder, flushed to
/// disk, then renamed over `path`, so a reader (or a run killed half-way) sees either the old
/// complete file or the new complete one, never a torn one. Creates parent folders.
pub fn write_atomic(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    write_atomic_with(path, |w| w.write_all(bytes))
}

/// Writes a file atomically as [`write_atomic`] does, its bytes given by `fill` through a
/// buffered writer as they are made: a large file (a long recording's CSV) is never held whole
/// in memory.
pub fn write_atomic_with(path: &Path, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> std::io::Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)
        .map_err(|e| std::io::Error::new(e.kind(), format!("cannot create the folder {}: {e}", dir.display())))?;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let result = (|| {
        let mut w = std::io::BufWriter::with_capacity(1 << 16, std::fs::File::create(&tmp)?);
        fill(&mut w)?;
        let f = w.into_inner().map_err(|e| e.into_error())?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// The name a file has while it is written: `NAME.partial` beside `NAME`.
pub fn partial_path(path: &Path) -> std::path::PathBuf {
    let mut name = path.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".partial");
    path.with_file_name(name)
}

/// Writes `text` atomically ([`write_atomic`]), with an error naming the file.
pub fn write_text(path: &Path, text: &str) -> Result<(), String> {
    write_atomic(path, text.as_bytes()).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// Writes `value` as pretty JSON to `path` ([`write_atomic`]), creating parent folders.
pub fn write_json<T: serde::Serialize>(path: &Path, value: &T) -> Result<(), String> {
    let text = serde_json::to_string_pretty(value).map_err(|e| format!("cannot encode {}: {e}", path.display()))?;
    write_atomic(path, (text + "\n").as_bytes()).map_err(|e| format!("cannot write {}: {e}", path.display()))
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
    let mut text = csv_table::line(header);
    text.push('\n');
    for r in rows {
        text.push_str(&csv_table::line(r));
        text.push('\n');
    }
    write_atomic(path, text.as_bytes()).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// A float in full precision (round-trips exactly).
pub fn num(v: f64) -> String {
    format!("{v:?}")
}

/// A path's extension in lower case (empty when none).
pub fn extension(path: &Path) -> String {
    path.extension()
        .map(|e| e.to_string_lossy().to_ascii_lowercase())
        .unwrap_or_default()
}

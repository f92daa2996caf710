//! Generic file input and output, below every file format of the project: atomic writes (a
//! reader or a killed run sees the old complete file or the new one, never a torn one), the
//! partial files of streamed results, JSON and CSV helpers, CSV tables, the MAT-file container
//! (levels 4 and 5) and path checks. The formats themselves (operating points, linear models,
//! FDC files, the MAT layout of runs) are in `files`.

pub mod csv_table;
pub mod mat;
pub mod partial;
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
///
/// The temporary file has an unpredictable name and is created exclusively (`O_EXCL`, the
/// `tempfile` crate): a link planted beside the target is never written through. A target that
/// is a FIFO or a character device (`--out /dev/null`, a pipe) is written into as it is, never
/// replaced; a folder, a block device or a socket is refused ([`place`]).
pub fn write_atomic_with(path: &Path, fill: impl FnOnce(&mut dyn Write) -> std::io::Result<()>) -> std::io::Result<()> {
    if let Some(mut special) = open_special(path)? {
        let mut w = std::io::BufWriter::with_capacity(1 << 16, &mut special);
        fill(&mut w)?;
        return w.flush();
    }
    let tmp = temp_beside(path, "")?;
    let mut w = std::io::BufWriter::with_capacity(1 << 16, tmp);
    fill(&mut w)?;
    let tmp = w.into_inner().map_err(|e| e.into_error())?;
    place(tmp, path)
}

/// A new temporary file in `path`'s folder (created), named `.NAME.XXXXXX.tmp` with random
/// letters and `suffix` after them (a plot's backend picks its format by the extension), created
/// exclusively. It is removed when dropped unless [`place`]d.
pub fn temp_beside(path: &Path, suffix: &str) -> std::io::Result<tempfile::NamedTempFile> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)
        .map_err(|e| std::io::Error::new(e.kind(), format!("cannot create the folder {}: {e}", dir.display())))?;
    let mut name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    // Room for the dots, the random letters and the suffix within a name's 255 bytes.
    if name.len() > 200 {
        let mut end = 200;
        while !name.is_char_boundary(end) {
            end -= 1;
        }
        name.truncate(end);
    }
    let (prefix, suffix) = (format!(".{name}."), format!(".tmp{suffix}"));
    let mut b = tempfile::Builder::new();
    b.prefix(&prefix).suffix(&suffix);
    // Created as `File::create` creates a file (0666 less the umask), not tempfile's private 0600:
    // the result keeps the permissions a user's files get.
    #[cfg(unix)]
    b.permissions(std::os::unix::fs::PermissionsExt::from_mode(0o666));
    b.tempfile_in(dir)
}

/// Puts a complete temporary file ([`temp_beside`]) at `path`: flushed to disk and renamed over
/// a regular file, a link or nothing; its bytes copied into a FIFO or a character device as it
/// is (no rename: `/dev/null` stays the device); refused for a folder, a block device or a
/// socket.
pub fn place(tmp: tempfile::NamedTempFile, path: &Path) -> std::io::Result<()> {
    if let Some(mut special) = open_special(path)? {
        let mut from = std::fs::File::open(tmp.path())?;
        std::io::copy(&mut from, &mut special)?;
        return Ok(());
    }
    tmp.as_file().sync_all()?;
    tmp.persist(path).map(|_| ()).map_err(|e| e.error)
}

/// Writes `path` through a temporary file that `write` fills by its path (a plot backend that
/// opens the file itself), then [`place`]s it; the temporary file ends in `.tmp.EXT` with
/// `path`'s extension, by which such a writer picks its format. On failure nothing is left.
pub fn write_by_path(path: &Path, write: impl FnOnce(&Path) -> Result<(), String>) -> Result<(), String> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    let tmp = temp_beside(path, &format!(".{ext}")).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    write(tmp.path())?;
    place(tmp, path).map_err(|e| format!("cannot write {}: {e}", path.display()))
}

/// The target `path` opened for writing in place when it is a FIFO or a character device, or a
/// link to one (`/dev/stdout`); None when it is a regular file, a link to anything else, or
/// absent (written by rename, which replaces a link and never writes through it); an error for
/// a folder, a block device or a socket. What was opened is checked again on the open file: a
/// name swapped for a link to a regular file between the look and the open is never written
/// into.
fn open_special(path: &Path) -> std::io::Result<Option<std::fs::File>> {
    let Ok(named) = std::fs::symlink_metadata(path) else {
        return Ok(None);
    };
    let link = named.file_type().is_symlink();
    let m = if link {
        match std::fs::metadata(path) {
            Ok(m) => m,
            Err(_) => return Ok(None), // a dangling link: replaced
        }
    } else {
        named
    };
    if m.is_file() || (link && m.is_dir()) {
        return Ok(None);
    }
    if is_stream(&m) {
        let f = std::fs::OpenOptions::new().write(true).open(path)?;
        if is_stream(&f.metadata()?) {
            return Ok(Some(f));
        }
        return Err(std::io::Error::other(format!(
            "{} changed from a FIFO or device to something else while it was opened; nothing was written",
            path.display()
        )));
    }
    Err(std::io::Error::other(format!(
        "{} is {}: name a regular file (or a FIFO or character device, written into as it is)",
        path.display(),
        kind_of(&m)
    )))
}

/// A FIFO or a character device: written into as it is.
fn is_stream(m: &std::fs::Metadata) -> bool {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        m.file_type().is_fifo() || m.file_type().is_char_device()
    }
    #[cfg(not(unix))]
    {
        let _ = m;
        false
    }
}

/// What kind of file `m` describes, for messages: `a folder`, `a FIFO`, …
pub(crate) fn kind_of(m: &std::fs::Metadata) -> &'static str {
    let t = m.file_type();
    if t.is_dir() {
        return "a folder";
    }
    if t.is_symlink() {
        return "a symbolic link";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    if t.is_file() {
        "a regular file"
    } else {
        "not a regular file"
    }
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

#[cfg(all(test, unix))]
mod tests {
    use super::*;

    /// A link planted under the name the temporary file used to have (`.NAME.tmp-PID`,
    /// predictable: PIDs are sequential) is never written through (issue 30, item 6): the
    /// temporary file's name is random and created exclusively. Nothing is left beside the file.
    #[test]
    fn a_planted_link_beside_the_target_is_never_written_through() {
        let dir = std::env::temp_dir().join(format!("dasmat-atomic-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        let victim = dir.join("victim.txt");
        std::fs::write(&victim, "keep me").unwrap();
        let target = dir.join("x.json");
        std::os::unix::fs::symlink(&victim, dir.join(format!(".x.json.tmp-{}", std::process::id()))).unwrap();
        write_atomic(&target, b"new").unwrap();
        write_by_path(&dir.join("p.svg"), |tmp| {
            assert!(tmp.to_string_lossy().ends_with(".tmp.svg"), "{}", tmp.display());
            std::fs::write(tmp, "<svg/>").map_err(|e| e.to_string())
        })
        .unwrap();
        assert_eq!(std::fs::read_to_string(&victim).unwrap(), "keep me");
        assert_eq!(std::fs::read_to_string(&target).unwrap(), "new");
        let mut names: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        names.sort();
        let planted = format!(".x.json.tmp-{}", std::process::id());
        assert_eq!(names, [planted.as_str(), "p.svg", "victim.txt", "x.json"]);
        let _ = std::fs::remove_dir_all(&dir);
    }

    /// A FIFO target is written into as it is and stays a FIFO (issue 30, item 9); a folder is
    /// refused with what it is.
    #[test]
    fn a_fifo_is_written_into_and_a_folder_refused() {
        use std::os::unix::fs::FileTypeExt;
        let dir = std::env::temp_dir().join(format!("dasmat-special-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(dir.join("sub")).unwrap();
        let fifo = dir.join("pipe");
        let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
        // SAFETY: a valid NUL-terminated path.
        assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
        let reader = {
            let fifo = fifo.clone();
            std::thread::spawn(move || std::fs::read(fifo).unwrap())
        };
        write_atomic(&fifo, b"through the pipe").unwrap();
        assert_eq!(reader.join().unwrap(), b"through the pipe");
        assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
        let err = write_atomic(&dir.join("sub"), b"x").unwrap_err().to_string();
        assert!(err.contains("is a folder"), "{err}");
        let _ = std::fs::remove_dir_all(&dir);
    }
}

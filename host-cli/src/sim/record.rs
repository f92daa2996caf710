//! Recorded time histories: named, unit-carrying columns; CSV and JSON files.

use serde::Serialize;
use std::path::Path;

/// A recording: time and one column per signal.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct Recording {
    /// Column names (catalogue names, control names, engine-state names).
    pub names: Vec<String>,
    /// Units, per column.
    pub units: Vec<String>,
    /// Time (s).
    pub time: Vec<f64>,
    /// Samples: `data[c][k]` is column c at time k.
    pub data: Vec<Vec<f64>>,
    /// Why the run ended: `"end"` or the stop condition that fired.
    pub ended: String,
    /// Where the run streamed its samples (`sim.record_to`): then only the last sample is kept
    /// here, and the file holds them all.
    pub streamed: Option<std::path::PathBuf>,
    /// When and how far the run left the aircraft's data envelope (sampled at the recorded
    /// times).
    #[serde(skip)]
    pub envelope: crate::envelope::EnvelopeLog,
}

/// Most bytes of samples a recording may hold in memory (2 GiB); a longer run streams its
/// samples to a file instead (`sim.record_to`).
pub const MEMORY_LIMIT: u64 = 2 << 30;

/// Most integration steps one run may take (10⁹: a quarter of an hour or more of computing;
/// 10⁷ s of flight at 0.01 s).
pub const MAX_STEPS: u64 = 1_000_000_000;

/// Rows kept in memory before a streamed CSV is written out (and at least once a second).
const STREAM_CHUNK: usize = 64 * 1024;

/// Checks, before any work, that a run of `steps` integration steps recording `rows` samples
/// of `columns` columns (time excluded) is possible: in memory (`to_file` None) within
/// [`MEMORY_LIMIT`], in a file within the free space of its disk.
pub fn check_size(steps: u64, rows: u64, columns: usize, to_file: Option<&Path>) -> Result<(), String> {
    if steps > MAX_STEPS {
        return Err(format!(
            "the run would take {steps} integration steps, more than the {MAX_STEPS} a run may take: use a larger step or a shorter run"
        ));
    }
    let cols = columns as u64 + 1;
    match to_file {
        None => {
            let bytes = rows.saturating_mul(cols).saturating_mul(8);
            if bytes > MEMORY_LIMIT {
                return Err(format!(
                    "the run would keep {rows} samples of {cols} columns in memory ({:.1} GB, more than the {:.1} GB a recording may hold): record less often (sim.record(names, interval)), fewer signals, or stream the samples to a file (sim.record_to(\"run.csv\"))",
                    bytes as f64 / 1e9,
                    MEMORY_LIMIT as f64 / 1e9
                ));
            }
        }
        Some(path) => {
            // A full-precision number takes up to 24 characters and its separator.
            let bytes = rows.saturating_mul(cols).saturating_mul(25);
            if let Some(free) = free_space(path) {
                if bytes > free {
                    return Err(format!(
                        "{}: the run would write {rows} samples of {cols} columns (up to {:.1} GB), more than the {:.1} GB free on its disk: record less often (sim.record(names, interval)), fewer signals, or a shorter run",
                        path.display(),
                        bytes as f64 / 1e9,
                        free as f64 / 1e9
                    ));
                }
            }
        }
    }
    Ok(())
}

/// Bytes free for an unprivileged user on the disk of `path`'s folder, where the system says.
fn free_space(path: &Path) -> Option<u64> {
    #[cfg(unix)]
    {
        use std::os::unix::ffi::OsStrExt;
        let dir = path
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let c = std::ffi::CString::new(dir.as_os_str().as_bytes()).ok()?;
        // SAFETY: statvfs writes into the zeroed struct; `c` is a valid NUL-terminated path.
        let mut st: libc::statvfs = unsafe { std::mem::zeroed() };
        if unsafe { libc::statvfs(c.as_ptr(), &mut st) } != 0 {
            return None;
        }
        Some((st.f_bavail as u64).saturating_mul(st.f_frsize as u64))
    }
    #[cfg(not(unix))]
    {
        let _ = path;
        None
    }
}

/// A recording streamed to a CSV file as the run goes, with memory that does not grow with
/// the run: the samples go to `NAME.partial` in whole rows (at least once a second), and the
/// file is renamed to `NAME` when the run ends. A run that is killed or fails leaves
/// `NAME.partial`, readable up to its last whole row (`docs/file-formats.md`).
pub struct CsvStream {
    file: crate::fileio::partial::PartialFile,
    buf: String,
    rows: usize,
    last_write: std::time::Instant,
}

impl CsvStream {
    /// Creates `NAME.partial` with the header `t [s],name [unit],…`, held by this run until it
    /// ends ([`crate::fileio::partial`]: a second run streaming to the same name is refused).
    pub fn create(path: &Path, names: &[String], units: &[String]) -> Result<Self, String> {
        let file = crate::fileio::partial::PartialFile::create(path)?;
        let mut buf = csv_header(names, units);
        buf.push('\n');
        let mut s = Self {
            file,
            buf,
            rows: 0,
            last_write: std::time::Instant::now(),
        };
        s.write_out()?;
        Ok(s)
    }
    fn write_out(&mut self) -> Result<(), String> {
        use std::io::Write;
        self.file
            .write_all(self.buf.as_bytes())
            .map_err(|e| format!("cannot write {}: {e}", self.file.partial().display()))?;
        self.buf.clear();
        self.last_write = std::time::Instant::now();
        Ok(())
    }
    /// One sample.
    pub fn row(&mut self, t: f64, values: &[f64]) -> Result<(), String> {
        use std::fmt::Write;
        let _ = write!(self.buf, "{t:?}");
        for v in values {
            let _ = write!(self.buf, ",{v:?}");
        }
        self.buf.push('\n');
        self.rows += 1;
        if self.buf.len() >= STREAM_CHUNK || self.last_write.elapsed() >= std::time::Duration::from_secs(1) {
            self.write_out()?;
        }
        Ok(())
    }
    /// Ends the file: written out, flushed to disk, renamed to its name. Returns the path.
    pub fn finish(&mut self) -> Result<std::path::PathBuf, String> {
        self.write_out()?;
        self.file.place()?;
        Ok(self.file.path().to_path_buf())
    }
}

impl Recording {
    /// Index of a column by name.
    pub fn column(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }
    /// The column, or an error naming the recorded columns and the nearest.
    pub fn get(&self, name: &str) -> Result<&[f64], String> {
        if let Some(f) = &self.streamed {
            return Err(format!(
                "this run streamed its samples to {} (sim.record_to) and keeps none in memory but the last: read the file (table_csv), or record in memory (no record_to) when the run is short",
                f.display()
            ));
        }
        self.last_sample(name)
    }
    /// The column as kept: all samples, or only the last one of a streamed run.
    pub fn last_sample(&self, name: &str) -> Result<&[f64], String> {
        if name == "t" {
            return Ok(&self.time);
        }
        let names: Vec<&str> = self.names.iter().map(String::as_str).collect();
        self.column(name).map(|c| self.data[c].as_slice()).ok_or_else(|| {
            format!(
                "`{name}` was not recorded{}; recorded: t, {}",
                crate::names::suggest(name, &names),
                names.join(", ")
            )
        })
    }
    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }
    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }
    /// Writes the CSV into `w`, row by row: header `t [s],name [unit],…`, full-precision
    /// numbers.
    pub fn csv_to(&self, w: &mut dyn std::io::Write) -> std::io::Result<()> {
        writeln!(w, "{}", csv_header(&self.names, &self.units))?;
        for k in 0..self.time.len() {
            write!(w, "{:?}", self.time[k])?;
            for col in &self.data {
                write!(w, ",{:?}", col[k])?;
            }
            w.write_all(b"\n")?;
        }
        Ok(())
    }
    /// Writes the CSV file atomically, row by row (the text is never held whole in memory).
    pub fn write_csv(&self, path: &Path) -> Result<(), String> {
        self.in_memory()?;
        crate::fileio::write_atomic_with(path, |w| self.csv_to(w))
            .map_err(|e| format!("cannot write {}: {e}", path.display()))
    }
    /// An error when the samples were streamed to a file instead of kept.
    pub fn in_memory(&self) -> Result<(), String> {
        match &self.streamed {
            Some(f) => Err(format!(
                "this run's samples were streamed to {} (sim.record_to) and are not kept in memory: that file is the CSV",
                f.display()
            )),
            None => Ok(()),
        }
    }
    /// Writes the recording as JSON (`"format": "dasmat-recording"`).
    pub fn write_json(&self, path: &Path) -> Result<(), String> {
        self.in_memory()?;
        /// The file's fields, borrowed: serialised straight into the file.
        #[derive(Serialize)]
        struct File<'a> {
            format: &'a str,
            version: u32,
            ended: &'a str,
            names: &'a [String],
            units: &'a [String],
            time: &'a [f64],
            data: &'a [Vec<f64>],
        }
        let f = File {
            format: "dasmat-recording",
            version: 1,
            ended: &self.ended,
            names: &self.names,
            units: &self.units,
            time: &self.time,
            data: &self.data,
        };
        crate::fileio::write_atomic_with(path, |w| {
            serde_json::to_writer(&mut *w, &f).map_err(std::io::Error::other)?;
            w.write_all(b"\n")
        })
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
    }
}

/// Writes text atomically, creating parent folders (see [`crate::fileio::write_atomic`]).
pub fn write_text(path: &Path, text: &str) -> Result<(), String> {
    crate::fileio::write_text(path, text)
}

impl Drop for CsvStream {
    /// A run that failed (an error return) still writes out the rows it recorded: the
    /// `.partial` file holds them.
    fn drop(&mut self) {
        use std::io::Write;
        if !self.buf.is_empty() {
            let _ = self.file.write_all(self.buf.as_bytes());
        }
    }
}

/// The header line of a recording's CSV: `t [s],name [unit],…`, a name quoted only where it
/// must be (a comma or a quote in it).
pub fn csv_header(names: &[String], units: &[String]) -> String {
    let fields: Vec<String> = std::iter::once("t [s]".to_string())
        .chain(names.iter().zip(units).map(|(n, u)| format!("{n} [{u}]")))
        .collect();
    crate::fileio::csv_table::line(&fields)
}

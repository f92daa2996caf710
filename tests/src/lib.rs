//! Shared helpers of the integration tests: paths to the reference data and small parsers.

use std::path::PathBuf;

/// The folder `shared/reference/` beside the checkout (or `$DASMAT_REFERENCE`).
pub fn reference_dir() -> PathBuf {
    if let Ok(p) = std::env::var("DASMAT_REFERENCE") {
        return PathBuf::from(p);
    }
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..");
    for cand in [root.join("../shared/reference"), root.join("shared/reference")] {
        if cand.is_dir() {
            return cand;
        }
    }
    panic!("reference data not found: expected ../shared/reference beside the checkout, or set DASMAT_REFERENCE");
}

/// A CSV file as a header and rows of fields.
pub struct Csv {
    /// Column names.
    pub header: Vec<String>,
    /// Rows of fields.
    pub rows: Vec<Vec<String>>,
}

impl Csv {
    /// Reads a comma-separated file with a header line.
    pub fn read(path: &std::path::Path) -> Csv {
        let text = std::fs::read_to_string(path).unwrap_or_else(|e| panic!("cannot read {}: {e}", path.display()));
        let mut lines = text.lines().filter(|l| !l.trim().is_empty());
        let header = lines
            .next()
            .expect("empty CSV")
            .split(',')
            .map(|s| s.trim().to_string())
            .collect();
        let rows = lines
            .map(|l| l.split(',').map(|s| s.trim().to_string()).collect())
            .collect();
        Csv { header, rows }
    }
    /// Index of a column, panicking with its name if absent.
    pub fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("column {name} missing"))
    }
    /// A numeric field.
    pub fn num(&self, row: usize, name: &str) -> f64 {
        let s = &self.rows[row][self.col(name)];
        s.parse()
            .unwrap_or_else(|_| panic!("row {row} column {name}: not a number: {s}"))
    }
}

/// The workspace root (the checkout).
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .canonicalize()
        .expect("workspace root")
}

/// True when the tests must not skip for a missing external program: under CI (`CI=true`) or
/// with `DASMAT_REQUIRE_EXTERNAL=1` (the README's test command sets it after installing them).
pub fn external_required() -> bool {
    std::env::var("CI").is_ok_and(|v| v == "true" || v == "1")
        || std::env::var("DASMAT_REQUIRE_EXTERNAL").is_ok_and(|v| v == "1")
}

/// Skips the calling test with a printed reason, or fails it when externals are required.
/// Returns normally only when skipping (the caller then returns).
pub fn skip_or_fail(reason: &str) {
    if external_required() {
        panic!("required external program missing: {reason} (CI or DASMAT_REQUIRE_EXTERNAL=1 makes this an error; run the README's test command, which installs it)");
    }
    eprintln!("SKIPPED: {reason}");
    println!("SKIPPED: {reason}");
}

/// True when `program` runs (`program --version` exits 0).
pub fn have_program(program: &str) -> bool {
    std::process::Command::new(program)
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

//! Shared helpers of the integration tests: paths to the reference data and small parsers.

use std::path::PathBuf;

pub mod hil;
pub mod hostile;
pub mod interop;
pub mod qemu;

/// The tests' reference data: `tests/data/` in the repository (copied from the project's
/// reference folder, see `tests/data/README.md`), or `$DASMAT_REFERENCE` when set.
pub fn reference_dir() -> PathBuf {
    if let Ok(p) = std::env::var("DASMAT_REFERENCE") {
        return PathBuf::from(p);
    }
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("data")
}

/// The repository root (the workspace folder).
pub fn repo_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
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
    /// Index of a column, by its name alone or as a recording header `name [unit]`; panics
    /// with the header if absent.
    pub fn col(&self, name: &str) -> usize {
        self.header
            .iter()
            .position(|h| h == name || h.split(" [").next() == Some(name))
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header))
    }
    /// A whole numeric column (see [`Csv::col`]).
    pub fn column(&self, name: &str) -> Vec<f64> {
        (0..self.rows.len()).map(|r| self.num(r, name)).collect()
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
    program_answers(program, "--version")
}

/// True when `program ARG` exits 0 (for programs that ask for their version differently).
pub fn program_answers(program: &str, arg: &str) -> bool {
    std::process::Command::new(program)
        .arg(arg)
        .output()
        .is_ok_and(|o| o.status.success())
}

/// The `dasmat` binary, built once per test process (debug profile, the workspace's target
/// folder). Tests run it as a user would.
pub fn dasmat_bin() -> PathBuf {
    static BIN: std::sync::OnceLock<PathBuf> = std::sync::OnceLock::new();
    BIN.get_or_init(|| {
        let root = workspace_root();
        let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
        let out = std::process::Command::new(cargo)
            .current_dir(&root)
            .args([
                "build",
                "--quiet",
                "-p",
                "dasmat",
                "--bin",
                "dasmat",
                "--message-format",
                "short",
            ])
            .output()
            .expect("run cargo build for dasmat");
        assert!(
            out.status.success(),
            "building dasmat failed:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        let target = std::env::var_os("CARGO_TARGET_DIR")
            .map(PathBuf::from)
            .unwrap_or_else(|| root.join("target"));
        let bin = target
            .join("debug")
            .join(if cfg!(windows) { "dasmat.exe" } else { "dasmat" });
        assert!(bin.is_file(), "dasmat binary not found at {}", bin.display());
        bin
    })
    .clone()
}

/// Runs `dasmat ARGS` in `dir`; returns (exit success, stdout, stderr).
pub fn run_dasmat(dir: &std::path::Path, args: &[&str]) -> (bool, String, String) {
    let out = std::process::Command::new(dasmat_bin())
        .current_dir(dir)
        .args(args)
        .output()
        .expect("run dasmat");
    outcome(&out)
}

/// Runs the script `script` with `dasmat run SCRIPT --quiet --out DIR` in `dir` (its files go
/// to `dir`); returns (exit success, stdout, stderr).
pub fn run_script(dir: &std::path::Path, script: &std::path::Path) -> (bool, String, String) {
    let (s, o) = (script.display().to_string(), dir.display().to_string());
    run_dasmat(dir, &["run", &s, "--quiet", "--out", &o])
}

/// Flies NESC check cases with `dasmat nesc` (no plots; every case of `scripts/nesc` when
/// `cases` is empty) into `dir`, and returns its `summary.json`.
pub fn fly_nesc(dir: &std::path::Path, cases: &[&str]) -> serde_json::Value {
    let mut args = vec![
        "nesc".to_string(),
        "--no-plots".into(),
        "--cases".into(),
        repo_root().join("scripts/nesc").display().to_string(),
        "--data".into(),
        reference_dir().join("nesc").display().to_string(),
        "--out".into(),
        dir.display().to_string(),
    ];
    for c in cases {
        args.push("--case".into());
        args.push(c.to_string());
    }
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    let (ok, out, err) = run_dasmat(dir, &args);
    assert!(ok, "dasmat nesc failed:\n{out}\n{err}");
    println!("{out}");
    serde_json::from_str(&std::fs::read_to_string(dir.join("summary.json")).unwrap()).unwrap()
}

/// A finished process as (exit success, stdout, stderr).
pub fn outcome(out: &std::process::Output) -> (bool, String, String) {
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh, empty folder for one test's files, under the target folder.
pub fn scratch_dir(name: &str) -> PathBuf {
    let dir = workspace_root().join("target").join("test-scratch").join(name);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create scratch folder");
    dir
}

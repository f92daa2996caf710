//! Real protocol clients for the interop tests: the Python virtual environment that the test
//! command makes (`target/interop-venv`, with pymavlink, pyserial and flightgear-python) and
//! the stand-in clients in `tests/python/`.

use crate::{skip_or_fail, workspace_root};
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};

/// The Python that has `modules` importable: `$DASMAT_PYTHON`, else the test command's
/// `target/interop-venv`; None (after skipping, or failing under CI) when there is none.
pub fn python_with(modules: &[&str]) -> Option<PathBuf> {
    let py = std::env::var_os("DASMAT_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target/interop-venv/bin/python"));
    let import = format!("import {}", modules.join(", "));
    let ok = Command::new(&py)
        .args(["-c", &import])
        .output()
        .is_ok_and(|o| o.status.success());
    if ok {
        Some(py)
    } else {
        skip_or_fail(&format!(
            "no Python with {} at {} (the README's test command makes target/interop-venv; or set DASMAT_PYTHON)",
            modules.join(", "),
            py.display()
        ));
        None
    }
}

/// Starts `tests/python/SCRIPT ARGS` with `python`, its stdout piped.
pub fn start_client(python: &PathBuf, script: &str, args: &[&str]) -> Child {
    Command::new(python)
        .arg(workspace_root().join("tests/python").join(script))
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start the Python client")
}

/// Waits for a client and returns (exit success, stdout, stderr).
pub fn finish_client(child: Child) -> (bool, String, String) {
    crate::outcome(&child.wait_with_output().expect("wait for the Python client"))
}

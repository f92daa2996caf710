//! `dasmat run SCRIPT.rhai [-- ARGS]`: runs a script with the dasmat API.

use crate::script::{self, Context};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// Flags of `dasmat run`.
#[derive(clap::Args)]
pub struct Args {
    /// The script (see docs/scripting.md and the examples in scripts/).
    script: PathBuf,
    /// Output folder for everything the script writes (default: out/<script name>/ next to
    /// the script).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Run only shard K of N of the script's batches (1 ≤ K ≤ N), for cluster array jobs; merge
    /// the shards' tables with `dasmat merge`.
    #[arg(long, value_name = "K/N")]
    shard: Option<String>,
    /// No progress bars.
    #[arg(long, short)]
    quiet: bool,
    /// Most script operations before the run is stopped (the sandbox's budget; native
    /// simulation steps do not count).
    #[arg(long, value_name = "N", default_value_t = script::limits::OPERATIONS)]
    max_operations: u64,
    /// Arguments for the script, available as the array ARGS.
    #[arg(last = true)]
    args: Vec<String>,
}

/// Parses K/N.
pub fn parse_shard(s: &str) -> Result<(usize, usize), String> {
    let bad = || format!("--shard {s}: expected K/N with 1 ≤ K ≤ N, e.g. --shard 2/8");
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    Ok((k, n))
}

/// Runs the script.
pub fn run(a: &Args) -> Result<(), String> {
    if !a.script.is_file() {
        return Err(format!("script not found: {}", a.script.display()));
    }
    let script_dir = a
        .script
        .parent()
        .map(|p| {
            if p.as_os_str().is_empty() {
                PathBuf::from(".")
            } else {
                p.to_path_buf()
            }
        })
        .unwrap_or_else(|| ".".into());
    let stem = a.script.file_stem().and_then(|s| s.to_str()).unwrap_or("script");
    let out_dir = a.out.clone().unwrap_or_else(|| script_dir.join("out").join(stem));
    std::fs::create_dir_all(&out_dir)
        .map_err(|e| format!("--out {}: cannot create the folder: {e}", out_dir.display()))?;
    let shard = a.shard.as_deref().map(parse_shard).transpose()?;
    let ctx = Arc::new(Context {
        script_dir,
        out_dir: out_dir.clone(),
        shard,
        progress: !a.quiet && std::io::stderr().is_terminal(),
        max_operations: a.max_operations,
        written: Mutex::new(vec![]),
    });
    script::run(&a.script, ctx.clone(), &a.args)?;
    let written = ctx.written.lock().map(|w| w.clone()).unwrap_or_default();
    if !written.is_empty() {
        eprintln!("wrote {} file(s) to {}", written.len(), out_dir.display());
    }
    Ok(())
}

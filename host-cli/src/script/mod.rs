//! Rhai scripting: the dasmat API as scripts see it, in a sandboxed engine.
//!
//! Scripts read like the domain: `aircraft("beaver")`, `ac.trim(#{ tas: 45.0, altitude: 1828.8 })`,
//! `simulation(ac, trim)`, `sim.input("deltae", block(1.0, 2.0, deg(3.0)))`, `sim.run(120.0)`,
//! `plot(res, #{ file: "x.png", panels: [["alpha", "theta"]] })`. The reference is
//! `docs/scripting.md`.
//!
//! Sandbox: limits on operations, call depth, expression depth and memory (all values together,
//! and the calls that allocate by a length: `sizes`); no `import` of files; file access only through the API, inside the output folder
//! (writes) or the script's folder and the output folder (reads), by relative paths.

mod api_aircraft;
mod api_ardupilot;
mod api_batch;
mod api_files;
mod api_fit;
mod api_flightgear;
mod api_link;
mod api_mat;
mod api_mavlink;
mod api_nav;
mod api_plot_xy;
mod api_signals;
mod api_sim;
mod closer;
mod sim_handle;
mod sizes;

mod convert;

use rhai::{Dynamic, Engine, EvalAltResult, Position, Scope};
use std::path::{Component, Path, PathBuf};
use std::sync::Arc;

/// Where a script runs and what it may touch.
#[derive(Debug)]
pub struct Context {
    /// Folder of the script (readable).
    pub script_dir: PathBuf,
    /// Output folder (writable, readable).
    pub out_dir: PathBuf,
    /// The shard of batch jobs this process runs (K, N), 1-based K.
    pub shard: Option<(usize, usize)>,
    /// Show progress bars (stderr is a terminal and not quiet).
    pub progress: bool,
    /// Operation budget of the script.
    pub max_operations: u64,
    /// Wind every new simulation starts with (`dasmat run --wind`).
    pub default_wind: dasmat_core::wind::AnyWind<f64>,
    /// Turbulence every new simulation starts with (`dasmat run --turbulence`).
    pub default_turbulence: Option<crate::sim::TurbulenceSpec>,
    /// Radio-navigation stations every aircraft starts with (`dasmat run --runway`, `--vor`,
    /// `--dme`); `None`: the aircraft's own (the default runway).
    pub default_nav: Option<dasmat_core::nav::NavAids<f64>>,
    /// Files the script wrote (each once its write succeeded), in order.
    pub written: std::sync::Mutex<Vec<PathBuf>>,
    /// Every simulation's results, in order, when `dasmat run --mat` keeps them for its
    /// MAT-file (None: not kept).
    pub runs: std::sync::Mutex<Option<Vec<Arc<crate::sim::record::Recording>>>>,
}

impl Context {
    /// A path for a file the script writes: relative, no `..`, inside the output folder.
    pub fn output_path(&self, name: &str) -> Result<PathBuf, String> {
        let p = relative(name, "write")?;
        crate::fileio::paths::no_links(&self.out_dir, &p, name)?;
        Ok(self.out_dir.join(p))
    }
    /// Notes a file as written (after its write succeeded: `dasmat run` reports the count).
    pub fn wrote(&self, path: PathBuf) {
        if let Ok(mut w) = self.written.lock() {
            if !w.contains(&path) {
                w.push(path);
            }
        }
    }
    /// Writes the file `name` of the output folder with `write`, noting it as written only
    /// when `write` succeeds.
    pub fn write_file<T>(&self, name: &str, write: impl FnOnce(&Path) -> Result<T, String>) -> Result<T, String> {
        let path = self.output_path(name)?;
        let r = write(&path)?;
        self.wrote(path);
        Ok(r)
    }
    /// A path for a file the script reads: relative, no `..`; looked up in the output folder,
    /// then the script's folder.
    pub fn input_path(&self, name: &str) -> Result<PathBuf, String> {
        let p = relative(name, "read")?;
        for base in [&self.out_dir, &self.script_dir] {
            let full = base.join(&p);
            if std::fs::symlink_metadata(&full).is_ok() {
                crate::fileio::paths::readable(base, &p, name)?;
            }
            if full.is_file() {
                return Ok(full);
            }
        }
        Err(format!(
            "file `{name}` not found in the output folder ({}) or the script's folder ({})",
            self.out_dir.display(),
            self.script_dir.display()
        ))
    }
}

fn relative(name: &str, what: &str) -> Result<PathBuf, String> {
    let p = Path::new(name);
    if name.is_empty()
        || p.is_absolute()
        || p.components()
            .any(|c| !matches!(c, Component::Normal(_) | Component::CurDir))
    {
        return Err(format!(
            "scripts may only {what} files by relative paths inside their folders, without `..`: `{name}` is not allowed"
        ));
    }
    Ok(p.to_path_buf())
}

/// Resource limits of the sandbox.
pub mod limits {
    /// Operations per script run (default budget).
    pub const OPERATIONS: u64 = 500_000_000;
    /// Function-call depth.
    pub const CALL_LEVELS: usize = 64;
    /// Expression nesting depth (global, in functions).
    pub const EXPR_DEPTH: (usize, usize) = (128, 64);
    /// Longest string (bytes) one call may make at once (`pad`).
    pub const STRING: usize = 10_000_000;
    /// Longest array or BLOB one call may make at once (`pad`, `blob(len)`).
    pub const ARRAY: usize = 10_000_000;
    /// Memory budget of a script's run, all values together (MB).
    pub const MEMORY_MB: usize = 2048;
}

/// The batch identity's script part: CRC-32C of the script's text and its arguments (8 hex
/// digits), written in shard tables and checked by `dasmat merge`.
pub fn script_hash(source: &str, args: &[String]) -> String {
    let mut crc = dasmat_core::link::crc32c_update(0xFFFF_FFFF, source.as_bytes());
    for a in args {
        crc = dasmat_core::link::crc32c_update(crc, &[0]);
        crc = dasmat_core::link::crc32c_update(crc, a.as_bytes());
    }
    format!("{:08x}", crc ^ 0xFFFF_FFFF)
}

/// A sandboxed engine with the dasmat API registered, for the script whose batch identity
/// ([`script_hash`]) is `hash`.
pub fn engine(ctx: Arc<Context>, hash: String) -> Engine {
    let mut e = Engine::new();
    e.set_max_operations(ctx.max_operations.max(1));
    e.set_max_call_levels(limits::CALL_LEVELS);
    e.set_max_expr_depths(limits::EXPR_DEPTH.0, limits::EXPR_DEPTH.1);
    // No Rhai size limits: they walk a whole value after each change (`sizes`: a push cost
    // the array's length). The memory budget below bounds all values together; the calls
    // that allocate by a length are checked against `limits` in `sizes`.
    sizes::register(&mut e);
    e.set_module_resolver(rhai::module_resolvers::DummyModuleResolver::new());
    // The total memory of the script's values, checked as it runs (each value's size alone is
    // bounded above).
    e.on_progress(|_| crate::memory::over_budget().map(Dynamic::from));
    e.disable_symbol("eval");
    // Rhai's own `print` and `debug` would panic on a closed stdout: the crate's macros do not.
    e.on_print(|s| println!("{s}"));
    e.on_debug(|s, src, pos| match src {
        Some(src) => eprintln!("{src} @ {pos:?} | {s}"),
        None => eprintln!("{pos:?} | {s}"),
    });
    api_signals::register(&mut e);
    api_aircraft::register(&mut e, ctx.clone());
    api_sim::register(&mut e, ctx.clone());
    api_link::register(&mut e);
    api_nav::register(&mut e);
    api_plot_xy::register(&mut e, ctx.clone());
    api_mavlink::register(&mut e);
    api_ardupilot::register(&mut e);
    api_flightgear::register(&mut e);
    api_batch::register(&mut e, ctx.clone(), hash);
    api_mat::register(&mut e, ctx.clone());
    api_fit::register(&mut e, ctx.clone());
    api_files::register(&mut e, ctx);
    e
}

/// Runs the script at `path` with `args` (the `ARGS` array). Errors name the file, line and
/// column.
pub fn run(path: &Path, ctx: Arc<Context>, args: &[String]) -> Result<(), String> {
    let source = std::fs::read_to_string(path).map_err(|e| format!("cannot read script {}: {e}", path.display()))?;
    run_source(&source, &path.display().to_string(), ctx, args)
}

/// Runs script text; `shown` names it in error messages.
pub fn run_source(source: &str, shown: &str, ctx: Arc<Context>, args: &[String]) -> Result<(), String> {
    run_source_with(source, shown, ctx, args, None)
}

/// Runs a script as [`run_source`] does, with `options` (a command's typed flags, for a
/// built-in script) as the constant map `OPTIONS` when given.
pub fn run_source_with(
    source: &str,
    shown: &str,
    ctx: Arc<Context>,
    args: &[String],
    options: Option<rhai::Map>,
) -> Result<(), String> {
    // The batch identity covers what changes the jobs: the script, its arguments and options,
    // and the wind and turbulence of `dasmat run --wind/--turbulence`.
    let mut identity = args.to_vec();
    if let Some(o) = &options {
        let mut keys: Vec<_> = o.iter().map(|(k, v)| format!("{k}={v:?}")).collect();
        keys.sort();
        identity.extend(keys);
    }
    identity.push(format!("{:?} {:?}", ctx.default_wind, ctx.default_turbulence));
    if let Some(n) = &ctx.default_nav {
        identity.push(format!("{n:?}"));
    }
    let engine = engine(ctx, script_hash(source, &identity));
    let ast = engine
        .compile(source)
        .map_err(|e| format!("{shown}:{}: {}", position(e.position()), e.err_type()))?;
    let mut scope = Scope::new();
    let argv: rhai::Array = args.iter().map(|a| Dynamic::from(a.clone())).collect();
    scope.push_constant("ARGS", argv);
    if let Some(o) = options {
        scope.push_constant("OPTIONS", o);
    }
    engine.run_ast_with_scope(&mut scope, &ast).map_err(|e| {
        let mut msg = describe(shown, &e);
        if let EvalAltResult::ErrorFunctionNotFound(sig, _) = e.unwrap_inner() {
            let name = sig.split([' ', '(']).next().unwrap_or("");
            let mut names: Vec<String> = engine
                .gen_fn_signatures(false)
                .iter()
                .filter_map(|s| s.split('(').next().map(|n| n.trim().to_string()))
                .collect();
            names.sort();
            names.dedup();
            let refs: Vec<&str> = names
                .iter()
                .map(String::as_str)
                .filter(|n| !n.starts_with("get$") && !n.starts_with("set$"))
                .collect();
            msg.push_str(&crate::names::suggest(name, &refs));
        }
        msg
    })
}

fn position(p: Position) -> String {
    match (p.line(), p.position()) {
        (Some(l), Some(c)) => format!("{l}:{c}"),
        (Some(l), None) => format!("{l}:1"),
        _ => "?:?".into(),
    }
}

/// `file:line:col: message`, with the message of the innermost error and the position of the
/// outermost call in the script.
pub fn describe(file: &str, e: &EvalAltResult) -> String {
    let mut pos = e.position();
    let mut inner = e;
    let mut chain = vec![];
    while let EvalAltResult::ErrorInFunctionCall(name, _, next, p) = inner {
        if pos.is_none() {
            pos = *p;
        }
        chain.push(name.clone());
        inner = next;
    }
    let msg = match inner {
        EvalAltResult::ErrorRuntime(v, _) => v.to_string(),
        EvalAltResult::ErrorTerminated(v, _) => v.to_string(),
                EvalAltResult::ErrorTooManyOperations(_) => {
            "the script ran out of its operation budget (a sandbox limit against endless loops); raise it with --max-operations if the work is real".into()
        }
        EvalAltResult::ErrorFunctionNotFound(sig, _) => format!(
            "no function `{sig}`: check the name and the argument types (numbers may be written 1.0 or 1; strings in quotes); see docs/scripting.md"
        ),
        other => {
            let s = other.to_string();
            // Drop Rhai's own " (line x, position y)" suffix: the position leads the message.
            match s.rfind(" (line ") {
                Some(i) => s[..i].to_string(),
                None => s,
            }
        }
    };
    let inside = if chain.is_empty() {
        String::new()
    } else {
        format!(" (in {})", chain.join(" → "))
    };
    format!("{file}:{}: {msg}{inside}", position(pos))
}

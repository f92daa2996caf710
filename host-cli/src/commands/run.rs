//! `dasmat run SCRIPT.rhai [-- ARGS]`: runs a script with the dasmat API.

use crate::script::{self, Context};
use crate::sim::TurbulenceSpec;
use dasmat_core::turbulence::{AirspeedMode, Intensity, Severity};
use dasmat_core::wind::{AnyWind, ConstantWind};
use std::io::IsTerminal;
use std::path::PathBuf;
use std::sync::{Arc, Mutex};

/// Flags of `dasmat run`.
#[derive(clap::Args)]
pub struct Args {
    /// The script (see docs/scripting.md and the examples in scripts/).
    script: PathBuf,
    /// Output folder for everything the script writes (default: `out/<script name>/` next to
    /// the script).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Run only shard K of N of the script's batches (1 ≤ K ≤ N), for cluster array jobs; merge
    /// the shards' tables with `dasmat merge`. `slurm`: K and N from the Slurm job array task
    /// (SLURM_ARRAY_TASK_ID, _COUNT, _MIN, _STEP); `kubernetes/N`: K from the indexed Job's
    /// JOB_COMPLETION_INDEX, N its completions (or DASMAT_SHARD_COUNT).
    #[arg(long, value_name = "K/N|slurm|kubernetes/N")]
    shard: Option<String>,
    /// No progress bars.
    #[arg(long, short)]
    quiet: bool,
    /// Most script operations before the run is stopped (the sandbox's budget; native
    /// simulation steps do not count).
    #[arg(long, value_name = "N", default_value_t = script::limits::OPERATIONS)]
    max_operations: u64,
    /// Most memory the script's values may take together (MB): a run over it is stopped with
    /// a clear error (each single value is also bounded).
    #[arg(long, value_name = "MB", default_value_t = script::limits::MEMORY_MB)]
    max_memory_mb: usize,
    /// Wind for every simulation the script builds (it may still set its own): SPEED@FROM,
    /// speed in m/s, direction it blows from in degrees, e.g. --wind 8@270.
    #[arg(long, value_name = "SPEED@FROM_DEG")]
    wind: Option<String>,
    /// Dryden turbulence for every simulation the script builds: light, moderate or severe,
    /// optionally with a seed, e.g. --turbulence moderate:7.
    #[arg(long, value_name = "SEVERITY[:SEED]")]
    turbulence: Option<String>,
    /// Also write every simulation's results to this MATLAB MAT-file: `run1`, `run2`, … (one
    /// row per sample, time first), with `run1_names` and `run1_units`.
    #[command(flatten)]
    mat: super::mat_out::MatOut,
    /// Radio navigation: a runway with its ILS that every aircraft of the script starts with
    /// (instead of the default one; the first given is tuned); repeat for several:
    /// `N,E,ELEVATION_M,HEADING_DEG[,GLIDE_PATH_DEG[,LENGTH_M]]` (threshold north and east, m),
    /// e.g. --runway 2000,-1000,10,240,3,1600.
    #[arg(long, value_name = "N,E,ELEV,HDG[,GP[,LEN]]")]
    runway: Vec<String>,
    /// A VOR-DME station every aircraft starts with (the first given is tuned):
    /// `N,E,ELEVATION_M[,DECLINATION_DEG[,COURSE_DEG]]` (course: the selected magnetic course).
    #[arg(long, value_name = "N,E,ELEV[,DECL[,CRS]]")]
    vor: Vec<String>,
    /// A DME station every aircraft starts with (the first given is tuned): N,E,ELEVATION_M.
    #[arg(long, value_name = "N,E,ELEV")]
    dme: Vec<String>,
    /// Arguments for the script, available as the array ARGS.
    #[arg(last = true)]
    args: Vec<String>,
}

/// Parses SPEED@FROM_DEG.
pub fn parse_wind(s: &str) -> Result<AnyWind<f64>, String> {
    let bad = || format!("--wind {s}: expected SPEED@FROM_DEG (m/s, degrees the wind blows from), e.g. --wind 8@270");
    let (v, d) = s.split_once('@').ok_or_else(bad)?;
    let (v, d): (f64, f64) = (
        v.trim().parse().map_err(|_| bad())?,
        d.trim().parse().map_err(|_| bad())?,
    );
    if !(v.is_finite() && d.is_finite() && v >= 0.0) {
        return Err(bad());
    }
    Ok(AnyWind::Constant(ConstantWind::from_direction(v, d.to_radians())))
}

/// Parses `SEVERITY[:SEED]`.
pub fn parse_turbulence(s: &str) -> Result<TurbulenceSpec, String> {
    let (sev, seed) = match s.split_once(':') {
        Some((a, b)) => (
            a,
            b.trim()
                .parse::<u64>()
                .map_err(|_| format!("--turbulence {s}: the seed must be a whole number"))?,
        ),
        None => (s, 1),
    };
    let severity = match sev.trim() {
        "light" => Severity::Light,
        "moderate" => Severity::Moderate,
        "severe" => Severity::Severe,
        o => return Err(format!("--turbulence {s}: `{o}` is not light, moderate or severe")),
    };
    Ok(TurbulenceSpec {
        intensity: Intensity::Severity(severity),
        airspeed: AirspeedMode::Actual,
        seed,
        ground_altitude: 0.0,
    })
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
    let shard = match a.shard.as_deref() {
        Some(flag) => {
            let s = super::shard::resolve(flag, &|name| std::env::var(name).ok())?;
            if let Some(from) = &s.from {
                eprintln!("shard {} of {} ({from})", s.k, s.n);
            }
            Some((s.k, s.n))
        }
        None => None,
    };
    if a.max_memory_mb == 0 || a.max_memory_mb > 1 << 24 {
        return Err(format!(
            "--max-memory-mb {}: give the budget in MB, from 1 to {}",
            a.max_memory_mb,
            1u64 << 24
        ));
    }
    // The budget counts what the script builds on top of what the program holds already.
    crate::memory::set_budget(crate::memory::in_use().saturating_add(a.max_memory_mb << 20))?;
    let ctx = context(
        script_dir,
        out_dir.clone(),
        shard,
        a.quiet,
        a.max_operations,
        a.wind.as_deref(),
        a.turbulence.as_deref(),
    )?;
    let nav = crate::nav_flags::parse(&a.runway, &a.vor, &a.dme)?;
    let ctx = match nav {
        Some(n) => {
            let mut c = Arc::try_unwrap(ctx).map_err(|_| "internal: context shared early".to_string())?;
            c.default_nav = Some(n);
            Arc::new(c)
        }
        None => ctx,
    };
    a.mat.validate("")?;
    if a.mat.mat.is_some() {
        if let Ok(mut runs) = ctx.runs.lock() {
            *runs = Some(vec![]);
        }
    }
    let mut result = script::run(&a.script, ctx.clone(), &a.args);
    if result.is_ok() {
        result = write_runs(a, &ctx);
    }
    // Also after a failure: what was written (and only that) is there.
    report_written(&ctx);
    result
}

/// The scripts' context: folders, shard, progress bars, budget, and the wind and turbulence
/// every simulation starts with (`--wind`, `--turbulence`).
pub fn context(
    script_dir: PathBuf,
    out_dir: PathBuf,
    shard: Option<(usize, usize)>,
    quiet: bool,
    max_operations: u64,
    wind: Option<&str>,
    turbulence: Option<&str>,
) -> Result<Arc<Context>, String> {
    std::fs::create_dir_all(&out_dir)
        .map_err(|e| format!("--out {}: cannot create the folder: {e}", out_dir.display()))?;
    Ok(Arc::new(Context {
        script_dir,
        out_dir,
        shard,
        progress: !quiet && std::io::stderr().is_terminal(),
        max_operations,
        default_wind: wind.map(parse_wind).transpose()?.unwrap_or(AnyWind::Zero),
        default_turbulence: turbulence.map(parse_turbulence).transpose()?,
        default_nav: None,
        written: Mutex::new(vec![]),
        runs: Mutex::new(None),
    }))
}

/// `--mat`: the script's runs as `run1`, `run2`, … (those that streamed their samples to a
/// file are left out, and said so).
fn write_runs(a: &Args, ctx: &Context) -> Result<(), String> {
    let runs = ctx
        .runs
        .lock()
        .map(|r| r.clone().unwrap_or_default())
        .unwrap_or_default();
    if a.mat.mat.is_none() {
        return Ok(());
    }
    if runs.is_empty() {
        return Err("--mat: the script ran no simulation, so there is nothing to write".into());
    }
    let (mut vars, mut kept) = (vec![], 0);
    for (k, r) in runs.iter().enumerate() {
        let name = format!("run{}", k + 1);
        match crate::files::mat_layout::recording_vars(r, &name) {
            Ok(v) => {
                vars.extend(v);
                kept += 1;
            }
            Err(e) => eprintln!("--mat: {name} is left out: {e}"),
        }
    }
    if kept == 0 {
        return Err(
            "--mat: every run of the script streamed its samples to a file (sim.record_to): there is nothing to write"
                .into(),
        );
    }
    if let Some(path) = a.mat.write_vars(&vars)? {
        eprintln!(
            "wrote {kept} run(s) to {} (MATLAB: {}; run1(:, 1) is the time)",
            path.display(),
            super::mat_out::matlab_load(&path)
        );
    }
    Ok(())
}

/// Says where the files went.
pub fn report_written(ctx: &Context) {
    let written = ctx.written.lock().map(|w| w.clone()).unwrap_or_default();
    if !written.is_empty() {
        eprintln!("wrote {} file(s) to {}", written.len(), ctx.out_dir.display());
    }
}

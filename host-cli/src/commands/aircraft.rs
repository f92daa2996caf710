//! `dasmat aircraft`: check a definition file (every problem at once, its DAVE-ML static shots,
//! a summary), list the built-in aircraft, and compile a file into constant data for a
//! flight computer.

use crate::definition::build;
use crate::definition::native::{Definition, ShotCheck};
use clap::{Args as ClapArgs, Subcommand};
use std::path::PathBuf;
use std::time::Instant;

/// `dasmat aircraft …`.
#[derive(ClapArgs)]
pub struct Args {
    #[command(subcommand)]
    command: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Check an aircraft definition file: report every problem with file:line:column, evaluate
    /// each DAVE-ML static shot of its imported files, and print a summary.
    Check {
        /// The definition file (`*.toml`), or the name of a built-in aircraft.
        file: String,
    },
    /// List the built-in aircraft (the definition files in the project's `aircraft/` folder).
    List,
    /// Evaluate the model once at a state and control setting: the state derivatives, and
    /// optionally one RK4 step; in f64, or in f32 as a flight computer computes it.
    #[command(allow_negative_numbers = true)]
    Eval {
        /// The definition file, or the name of a built-in aircraft.
        file: String,
        /// A state, `NAME=VALUE` in SI units (rad for angles); repeat. Unset states are 0.
        #[arg(long = "state", value_name = "NAME=VALUE")]
        states: Vec<String>,
        /// A control, `NAME=VALUE` in its own unit; repeat. Unset controls take their default.
        #[arg(long = "control", value_name = "NAME=VALUE")]
        controls: Vec<String>,
        /// Compute in f32 (the flight computer's arithmetic) instead of f64.
        #[arg(long)]
        f32: bool,
        /// Also take one RK4 step of this size (s) in calm air.
        #[arg(long, value_name = "S")]
        rk4_step: Option<f64>,
        /// Print the results as the hexadecimal bit patterns of their values (f32 or f64), one
        /// line each (`xdot …`, `x1 …`), for bit-for-bit comparisons.
        #[arg(long)]
        bits: bool,
    },
    /// Write a definition as one native file, its DAVE-ML imports flattened into it: reading
    /// it back computes the same bits.
    Export {
        /// The definition file, or the name of a built-in aircraft.
        file: String,
        /// Write the native file (TOML) here.
        #[arg(long)]
        toml: PathBuf,
    },
    /// Compile a definition file into Rust constant data for a flight computer (no heap):
    /// a module with `aircraft()` returning the core's generic model in f32.
    Compile {
        /// The definition file, or the name of a built-in aircraft.
        file: String,
        /// Write the Rust module here.
        #[arg(long)]
        rust: PathBuf,
    },
}

/// The largest difference of each shot, relative to its tolerance: (shot, worst |Δ|, worst
/// |Δ|/tol, signal of the worst).
pub struct ShotResult {
    /// Import and shot name.
    pub name: String,
    /// Largest |computed − expected| over the shot's outputs.
    pub worst: f64,
    /// Largest |Δ| / tolerance (≤ 1 passes).
    pub ratio: f64,
    /// Output with the largest ratio.
    pub signal: String,
}

/// Evaluates every static shot of `check` through its compiled program.
pub fn run_shots(check: &ShotCheck) -> Result<Vec<ShotResult>, String> {
    let mut out = vec![];
    for shot in &check.shots {
        let mut x = vec![0.0; check.inputs.len()];
        // Inputs not in the shot keep their initial values.
        for (i, id) in check.inputs.iter().enumerate() {
            x[i] = check.initial.get(id).copied().unwrap_or(0.0);
        }
        for s in &shot.inputs {
            let id = check.names.get(&s.name).unwrap_or(&s.var_id);
            let Some(i) = check.inputs.iter().position(|v| v == id) else {
                return Err(format!(
                    "{}: shot `{}`: `{}` is not an input of the file",
                    s.loc, shot.name, s.name
                ));
            };
            x[i] = s.value;
        }
        let mut regs = vec![];
        for s in &shot.outputs {
            let id = check.names.get(&s.name).unwrap_or(&s.var_id);
            let r = check
                .registers
                .get(id)
                .ok_or_else(|| format!("{}: shot `{}`: no variable `{}`", s.loc, shot.name, s.name))?;
            regs.push(*r);
        }
        let (vals, _) = check.program.eval(&x, &regs);
        let mut res = ShotResult {
            name: format!("{}: {}", check.import, shot.name),
            worst: 0.0,
            ratio: 0.0,
            signal: String::new(),
        };
        for (s, v) in shot.outputs.iter().zip(vals) {
            let d = (v - s.value).abs();
            let tol = s.tol.unwrap_or(1e-6 * s.value.abs().max(1.0));
            let r = if d.is_nan() { f64::INFINITY } else { d / tol };
            res.worst = res.worst.max(if d.is_nan() { f64::INFINITY } else { d });
            if r >= res.ratio {
                res.ratio = r;
                res.signal = s.name.clone();
            }
        }
        out.push(res);
    }
    Ok(out)
}

fn summary(d: &Definition, load_ms: f64) {
    let [c, b, s] = d.geometry;
    // The file's texts with unprintable characters escaped: a name cannot send terminal
    // escape sequences.
    let shown = crate::definition::codegen::one_line;
    println!("{} — {}", shown(&d.name), shown(&d.description));
    println!("  file: {}", d.path.display());
    println!("  geometry: c̄ {c} m, b {b} m, S {s} m²");
    let (m, cg, i) = d.mass;
    println!(
        "  mass: {m} kg, c.g. ({}, {}, {}) m; Ix {} Iy {} Iz {} Jxy {} Jxz {} Jyz {} kg m²",
        cg[0], cg[1], cg[2], i[0], i[1], i[2], i[3], i[4], i[5]
    );
    let mut names: Vec<String> = [
        "V", "alpha", "beta", "p", "q", "r", "psi", "theta", "phi", "xe", "ye", "H",
    ]
    .iter()
    .map(|s| s.to_string())
    .collect();
    names.extend(d.states.iter().map(|s| format!("{} [{}]", s.name, s.unit)));
    println!("  states ({}): {}", names.len(), names.join(", "));
    if let Some(f) = &d.fuel {
        let burners = d
            .engines
            .iter()
            .filter(|e| e.fuel_flow != dasmat_core::calc::NONE)
            .count();
        println!(
            "  fuel: state `{}`, capacity {} kg, initial {} kg, burnt by {burners} engine(s); held by trims",
            f.name, f.capacity, f.initial
        );
    }
    println!("  controls ({}):", d.controls.len());
    for c in &d.controls {
        println!(
            "    {:<10} {:<6} {:<12} [{}, {}] default {}  {}",
            shown(&c.name),
            shown(&c.unit),
            c.role.name(),
            c.min,
            c.max,
            c.default,
            shown(&c.description)
        );
    }
    let (v, a, bm, h) = d.envelope;
    let deg = 180.0 / std::f64::consts::PI;
    println!(
        "  data envelope: V {}..{} m/s, α {:.1}..{:.1}°, |β| ≤ {:.1}°, H {}..{} m",
        v[0],
        v[1],
        a[0] * deg,
        a[1] * deg,
        bm * deg,
        h[0],
        h[1]
    );
    println!(
        "  calculations: {} variables, {} tables; aerodynamics {} operations ({} registers), propulsion {} operations ({} registers), {} engine(s)",
        d.source.calcs.variables.len(),
        d.source.calcs.tables.len(),
        d.aero.0.ops.len(),
        d.aero.0.registers,
        d.prop.ops.len(),
        d.prop.registers,
        d.engines.len()
    );
    println!("  loaded and checked in {load_ms:.1} ms");
}

fn setting(s: &str, names: &[String], what: &str) -> Result<(usize, f64), String> {
    let (n, v) = s
        .split_once('=')
        .ok_or_else(|| format!("--{what} {s}: expected NAME=VALUE"))?;
    let i = names.iter().position(|x| x == n.trim()).ok_or_else(|| {
        let all: Vec<&str> = names.iter().map(String::as_str).collect();
        format!(
            "--{what} {s}: unknown {what} `{n}`{}; the {what}s are: {}",
            crate::names::suggest(n, &all),
            all.join(", ")
        )
    })?;
    let v: f64 = v
        .trim()
        .parse()
        .ok()
        .filter(|v: &f64| v.is_finite())
        .ok_or_else(|| format!("--{what} {s}: `{v}` is not a finite number"))?;
    Ok((i, v))
}

fn eval_as<S: dasmat_core::Scalar, const K: usize, const N: usize>(
    d: &Definition,
    x: &[f64],
    u: &[f64],
    dt: Option<f64>,
    bits: impl Fn(S) -> String,
) -> Result<(), String> {
    use crate::definition::data_aircraft::MAX_CONTROLS;
    use dasmat_core::wind::WindInput;
    let ac = build::build_as::<S, K, N>(d)?;
    let x0: [S; N] = core::array::from_fn(|i| S::c(x.get(i).copied().unwrap_or(0.0)));
    let u0: [S; MAX_CONTROLS] = core::array::from_fn(|i| S::c(u.get(i).copied().unwrap_or(0.0)));
    let mut f = |_t: S, x: &[S; N]| ac.derivatives(x, &u0, &WindInput::CALM);
    let xdot = f(S::ZERO, &x0).map_err(|e| format!("the model cannot be evaluated here: {e}"))?;
    let line = |name: &str, v: &[S; N]| {
        let cells: Vec<String> = v.iter().map(|&e| bits(e)).collect();
        println!("{name} {}", cells.join(" "));
    };
    line("xdot", &xdot);
    if let Some(dt) = dt {
        let x1 = dasmat_core::integrators::rk4_step(&mut f, S::ZERO, &x0, S::c(dt))
            .map_err(|e| format!("the RK4 step failed: {e}"))?;
        line("x1", &x1);
    }
    Ok(())
}

/// Runs the subcommand.
pub fn run(a: &Args) -> Result<(), String> {
    match &a.command {
        Cmd::List => {
            let files = crate::aircraft::builtin_files();
            println!("built-in aircraft ({}):", crate::aircraft::builtin_dir().display());
            println!(
                "  {:<14} the FDC Beaver, hand-written in the core (reference model)",
                "beaver"
            );
            println!("  {:<14} the same with a manifold-pressure lag", "beaver-lagged");
            for (n, p) in files {
                match crate::definition::native::load(&p) {
                    Ok(d) => println!("  {n:<14} {}", crate::definition::codegen::one_line(&d.description)),
                    Err(e) => println!("  {n:<14} (does not load: {} problem(s))", e.0.len()),
                }
            }
            Ok(())
        }
        Cmd::Check { file } => {
            let path = crate::aircraft::definition_path(file)?;
            let t0 = Instant::now();
            let def = crate::definition::native::load(&path).map_err(|p| p.to_string().trim_end().to_string())?;
            let ms = t0.elapsed().as_secs_f64() * 1e3;
            crate::model::AnyAircraft::from_definition(&def)?;
            summary(&def, ms);
            let mut failed = 0;
            for check in &def.shots {
                let res = run_shots(check)?;
                let worst = res.iter().map(|r| r.worst).fold(0.0, f64::max);
                println!(
                    "  static shots of `{}`: {} shot(s), largest difference {worst:.3e}",
                    check.import,
                    res.len()
                );
                for r in &res {
                    let ok = r.ratio <= 1.0;
                    failed += usize::from(!ok);
                    println!(
                        "    {} {:<60} |Δ| {:.3e} ({:.2} of its tolerance, {})",
                        if ok { "ok  " } else { "FAIL" },
                        r.name,
                        r.worst,
                        r.ratio,
                        r.signal
                    );
                }
            }
            if failed > 0 {
                return Err(format!("{failed} static shot(s) outside their tolerance"));
            }
            println!("no problems");
            Ok(())
        }
        Cmd::Eval {
            file,
            states,
            controls,
            f32,
            rk4_step,
            bits,
        } => {
            let path = crate::aircraft::definition_path(file)?;
            let def = crate::definition::native::load(&path).map_err(|p| p.to_string().trim_end().to_string())?;
            let mut snames: Vec<String> = [
                "V", "alpha", "beta", "p", "q", "r", "psi", "theta", "phi", "xe", "ye", "H",
            ]
            .iter()
            .map(|s| s.to_string())
            .collect();
            snames.extend(def.states.iter().map(|s| s.name.clone()));
            let cnames: Vec<String> = def.controls.iter().map(|c| c.name.clone()).collect();
            let mut x = vec![0.0; snames.len()];
            let mut u: Vec<f64> = def.controls.iter().map(|c| c.default).collect();
            for s in states {
                let (i, v) = setting(s, &snames, "state")?;
                x[i] = v;
            }
            for s in controls {
                let (i, v) = setting(s, &cnames, "control")?;
                u[i] = v;
            }
            if let Some(dt) = rk4_step {
                if !(dt.is_finite() && *dt > 0.0) {
                    return Err(format!(
                        "--rk4-step {dt}: the step must be a positive number of seconds"
                    ));
                }
            }
            println!(
                "# {} at {}",
                def.name,
                snames
                    .iter()
                    .zip(&x)
                    .map(|(n, v)| format!("{n}={v}"))
                    .collect::<Vec<_>>()
                    .join(" ")
            );
            let hex32 = |v: f32| {
                if *bits {
                    format!("{:08x}", v.to_bits())
                } else {
                    format!("{v:e}")
                }
            };
            let hex64 = |v: f64| {
                if *bits {
                    format!("{:016x}", v.to_bits())
                } else {
                    format!("{v:e}")
                }
            };
            match (def.states.len(), *f32) {
                (0, true) => eval_as::<f32, 0, 12>(&def, &x, &u, *rk4_step, hex32),
                (1, true) => eval_as::<f32, 1, 13>(&def, &x, &u, *rk4_step, hex32),
                (2, true) => eval_as::<f32, 2, 14>(&def, &x, &u, *rk4_step, hex32),
                (3, true) => eval_as::<f32, 3, 15>(&def, &x, &u, *rk4_step, hex32),
                (0, false) => eval_as::<f64, 0, 12>(&def, &x, &u, *rk4_step, hex64),
                (1, false) => eval_as::<f64, 1, 13>(&def, &x, &u, *rk4_step, hex64),
                (2, false) => eval_as::<f64, 2, 14>(&def, &x, &u, *rk4_step, hex64),
                (3, false) => eval_as::<f64, 3, 15>(&def, &x, &u, *rk4_step, hex64),
                (n, _) => Err(format!("{n} engine and fuel states; 0 to 3 are supported")),
            }
        }
        Cmd::Export { file, toml } => {
            let path = crate::aircraft::definition_path(file)?;
            let def = crate::definition::native::load(&path).map_err(|p| p.to_string().trim_end().to_string())?;
            let text = crate::definition::export::native_toml(&def)?;
            crate::fileio::write_atomic(toml, text.as_bytes())
                .map_err(|e| format!("--toml {}: {e}", toml.display()))?;
            println!("wrote {} ({} bytes) for `{}`", toml.display(), text.len(), def.name);
            Ok(())
        }
        Cmd::Compile { file, rust } => {
            let path = crate::aircraft::definition_path(file)?;
            let def = crate::definition::native::load(&path).map_err(|p| p.to_string().trim_end().to_string())?;
            let text = crate::definition::codegen::rust_module(&def)?;
            crate::fileio::write_atomic(rust, text.as_bytes())
                .map_err(|e| format!("--rust {}: {e}", rust.display()))?;
            println!("wrote {} ({} bytes) for `{}`", rust.display(), text.len(), def.name);
            Ok(())
        }
    }
}

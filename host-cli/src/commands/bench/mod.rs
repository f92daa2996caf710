//! `dasmat bench`: figures for the speed of the core, measured on one thread unless a figure
//! says otherwise (the link: two threads; the batch: one thread and every CPU).
//!
//! Each figure is the best of several timed repetitions (the least disturbed by the machine's
//! other work), of a loop long enough (≥ 0.05 s) for the clock to be exact, printed with the
//! median and the range of the repetitions ([`Spread`]).

pub mod batch;
pub mod firmware;
pub mod fit;
pub mod link;
pub mod spread;
pub mod workload;

use dasmat_core::aircraft::beaver::{beaver, cruise_request, fdc_cruise_trim, Beaver, NU, NX};
use dasmat_core::integrators::rk4_step;
use dasmat_core::wind::WindInput;
use dasmat_core::Scalar;
use spread::{Spread, Value};
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Flags of `dasmat bench`.
#[derive(clap::Args)]
pub struct Args {
    /// Print the figures as JSON (one object) instead of a table.
    #[arg(long)]
    json: bool,
    /// Seconds to spend on each figure (more: steadier figures), more than 0 and at most 600.
    #[arg(long, default_value_t = 1.0, allow_negative_numbers = true)]
    seconds: f64,
    /// Only these groups of figures, comma-separated: model (derivatives, RK4, trim,
    /// linearization), script, sim, fit, link, batch, files (aircraft from files).
    #[arg(long, value_name = "GROUPS", value_delimiter = ',')]
    only: Vec<String>,
    /// Also measure the example firmware under qemu-system-arm: the folder with its release
    /// ELF files (`flight_computer`, `step_check`), normally
    /// firmware-example/target/thumbv7em-none-eabihf/release.
    #[arg(long)]
    firmware: Option<std::path::PathBuf>,
}

/// One measured figure.
struct Figure {
    key: &'static str,
    label: &'static str,
    value: f64,
    /// The repetitions' spread, when repeated.
    spread: Option<Spread>,
    unit: &'static str,
    target: Option<Target>,
}

/// A figure: machine key, label, value (a number, or a [`Spread`] whose best is the value),
/// unit, target.
fn fig(
    key: &'static str,
    label: &'static str,
    value: impl Into<Value>,
    unit: &'static str,
    target: Option<Target>,
) -> Figure {
    let v = value.into();
    Figure {
        key,
        label,
        value: v.value,
        spread: v.spread,
        unit,
        target,
    }
}

/// A target a figure should meet.
#[derive(Clone, Copy)]
enum Target {
    /// At least this.
    AtLeast(f64),
    /// At most this.
    AtMost(f64),
}

/// The number of operations `work` does in about `target` (at least 1000, doubled until it
/// takes longer).
fn calibrated(work: &mut impl FnMut(u64), target: Duration) -> u64 {
    let mut n = 1000u64;
    loop {
        let t = Instant::now();
        work(n);
        if t.elapsed() > target {
            return n;
        }
        n *= 2;
    }
}

/// Runs `work(n)` (which does n operations) for about `seconds`, in repetitions (at least
/// three), and returns their rates in operations per second.
fn rate(seconds: f64, mut work: impl FnMut(u64)) -> Spread {
    // Calibrate the batch size to about 0.05 s.
    let n = calibrated(&mut work, Duration::from_millis(50));
    let deadline = Instant::now() + Duration::from_secs_f64(seconds.max(0.1));
    let mut rates = vec![];
    while Instant::now() < deadline || rates.len() < 3 {
        let t = Instant::now();
        work(n);
        rates.push(n as f64 / t.elapsed().as_secs_f64());
    }
    repeated(&rates)
}

/// The ratio of the rates of two workloads, rate(b)/rate(a), measured in alternation for
/// about `seconds`: each pair of repetitions runs `a` and then `b` for about 0.02 s each, so
/// both see the same machine (a shared machine's speed can change twofold within seconds,
/// which makes a ratio of two separately measured best rates meaningless). The spread is the
/// pairs' ratios; the figure made of it is their median.
fn paired_ratio(seconds: f64, mut a: impl FnMut(u64), mut b: impl FnMut(u64)) -> Spread {
    let burst = Duration::from_millis(20);
    let (na, nb) = (calibrated(&mut a, burst), calibrated(&mut b, burst));
    let deadline = Instant::now() + Duration::from_secs_f64(seconds.max(0.1));
    let mut ratios = vec![];
    while Instant::now() < deadline || ratios.len() < 5 {
        let t = Instant::now();
        a(na);
        let ra = na as f64 / t.elapsed().as_secs_f64();
        let t = Instant::now();
        b(nb);
        let rb = nb as f64 / t.elapsed().as_secs_f64();
        ratios.push(rb / ra);
    }
    repeated(&ratios)
}

/// A figure of a [`paired_ratio`]: its median, with the spread.
fn median_of(s: Spread) -> Value {
    Value {
        value: s.median,
        spread: Some(s),
    }
}

/// The spread of repeated rates (never empty: the loops above measure at least once).
fn repeated(rates: &[f64]) -> Spread {
    Spread::of_rates(rates).unwrap_or(Spread {
        best: f64::NAN,
        median: f64::NAN,
        worst: f64::NAN,
        n: 0,
    })
}

fn derivative_rate<S: Scalar>(ac: &Beaver<S>, seconds: f64) -> Spread {
    let (x, u) = fdc_cruise_trim::<S>();
    eval_rate(x, seconds, |x| ac.derivatives(x, &u, &WindInput::CALM))
}

fn rk4_rate<S: Scalar>(ac: &Beaver<S>, seconds: f64) -> Spread {
    let (x0, u) = fdc_cruise_trim::<S>();
    step_rate(x0, seconds, |_t, x: &[S; NX]| ac.derivatives(x, &u, &WindInput::CALM))
}

/// Derivative evaluations per second of any model `f` about the point `x` (its pitch rate
/// varied so nothing is hoisted out of the loop).
fn eval_rate<S: Scalar, const N: usize, E>(
    x: [S; N],
    seconds: f64,
    f: impl Fn(&[S; N]) -> Result<[S; N], E>,
) -> Spread {
    rate(seconds, eval_work(x, f))
}

/// The work of [`eval_rate`]: `n` evaluations of `f` about `x`.
fn eval_work<S: Scalar, const N: usize, E>(x: [S; N], f: impl Fn(&[S; N]) -> Result<[S; N], E>) -> impl FnMut(u64) {
    move |n| {
        let mut acc = S::ZERO;
        for i in 0..n {
            let mut xi = black_box(x);
            xi[4] = S::c((i & 7) as f64 * 1e-4);
            if let Ok(d) = f(&xi) {
                acc += d[0];
            }
        }
        black_box(acc);
    }
}

/// RK4 steps (0.01 s) per second of any model `f` from `x0` (restarted every 100 s of flight
/// so the state stays in the envelope).
fn step_rate<S: Scalar, const N: usize, E>(
    x0: [S; N],
    seconds: f64,
    f: impl FnMut(S, &[S; N]) -> Result<[S; N], E>,
) -> Spread {
    rate(seconds, step_work(x0, f))
}

/// The work of [`step_rate`]: `n` RK4 steps of `f` from `x0`.
fn step_work<S: Scalar, const N: usize, E>(
    x0: [S; N],
    mut f: impl FnMut(S, &[S; N]) -> Result<[S; N], E>,
) -> impl FnMut(u64) {
    let h = S::c(0.01);
    move |n| {
        let mut x = black_box(x0);
        for k in 0..n {
            if k % 10_000 == 0 {
                x = black_box(x0);
            }
            match rk4_step(&mut f, S::ZERO, &x, h) {
                Ok(next) => x = next,
                Err(_) => x = x0,
            }
        }
        black_box(x);
    }
}

/// Figures of the aircraft loaded from definition files: the Beaver's file against the
/// hand-written Beaver, the F-16 from DAVE-ML, and the time to load and check a file.
fn file_aircraft_figures(seconds: f64) -> Result<Vec<Figure>, String> {
    use crate::definition::data_aircraft::MAX_CONTROLS;
    use crate::definition::native;
    use crate::model::AnyAircraft;
    let dir = crate::aircraft::builtin_dir();
    let (_, beaver_file) = crate::aircraft::load(&dir.join("beaver-file.toml"))?;
    let AnyAircraft::Data0(bf) = beaver_file else {
        return Err("aircraft/beaver-file.toml: expected no engine states".into());
    };
    let (x, u6) = fdc_cruise_trim::<f64>();
    let mut u = [0.0; MAX_CONTROLS];
    u[..NU].copy_from_slice(&u6);
    let beaver_rate = eval_rate(x, seconds, |x| bf.derivatives(x, &u, &WindInput::CALM));
    // The file against the hand-written Beaver, in alternation (the target is a ratio).
    let rust = beaver::<f64>();
    let beaver_ratio = paired_ratio(
        seconds,
        eval_work(x, |x| rust.derivatives(x, &u6, &WindInput::CALM)),
        eval_work(x, |x| bf.derivatives(x, &u, &WindInput::CALM)),
    );
    // The same file with the core's interpreter instead of the machine code made at load.
    let interpreted = crate::definition::jit::interpreted(&bf);
    let interpreted_rate = eval_rate(x, seconds, |x| interpreted.derivatives(x, &u, &WindInput::CALM));
    let (_, f16) = crate::aircraft::load(&dir.join("f16.toml"))?;
    let AnyAircraft::Data0(f16) = f16 else {
        return Err("aircraft/f16.toml: expected no engine states".into());
    };
    // The check cases' level flight (case 11), trimmed.
    let t = crate::nesc::aircraft_loads::case_11_trim(&f16)?;
    let f16_rate = eval_rate(t.x, seconds, |x| f16.derivatives(x, &t.u, &WindInput::CALM));
    let f16_rk4 = step_rate(t.x, seconds, |_, x| f16.derivatives(x, &t.u, &WindInput::CALM));
    let f16_wgs84_rk4 =
        crate::nesc::aircraft_loads::rotating_rk4_rate(&f16, &t.x, &t.u, |x0, f| step_rate(x0, seconds, f))?;
    // The cost of a rotating-Earth step over a flat one, in alternation (the target is a ratio):
    // rate(flat)/rate(rotating).
    let wgs84_cost = crate::nesc::aircraft_loads::rotating_rk4_rate(&f16, &t.x, &t.u, |x0, f| {
        paired_ratio(
            seconds,
            step_work(x0, f),
            step_work(t.x, |_, x| f16.derivatives(x, &t.u, &WindInput::CALM)),
        )
    })?;
    // Loading: read, parse (TOML and three DAVE-ML files), check, compile; best of several.
    let path = dir.join("f16.toml");
    let mut loads = vec![];
    let deadline = Instant::now() + Duration::from_secs_f64(seconds.min(2.0));
    while Instant::now() < deadline || loads.len() < 3 {
        let t0 = Instant::now();
        black_box(native::load(&path).map_err(|p| p.to_string())?);
        loads.push(1.0 / t0.elapsed().as_secs_f64());
    }
    let load_ms = repeated(&loads).per(1e3);
    Ok(vec![
        fig(
            "beaver_file_derivatives_per_s_f64",
            "Beaver from its file (aircraft/beaver-file.toml), f64",
            beaver_rate,
            "1/s",
            None,
        ),
        fig(
            "beaver_file_over_hand_written",
            "Beaver from its file ÷ hand-written, evaluations, median of alternated pairs",
            median_of(beaver_ratio),
            "",
            Some(Target::AtLeast(0.8)),
        ),
        fig(
            "beaver_file_interpreted_derivatives_per_s_f64",
            "Beaver from its file, interpreted (as DASMAT_JIT=0, and on board)",
            interpreted_rate,
            "1/s",
            None,
        ),
        fig(
            "f16_derivatives_per_s_f64",
            "F-16 from DAVE-ML (aircraft/f16.toml), f64",
            f16_rate,
            "1/s",
            Some(Target::AtLeast(2e6)),
        ),
        fig("f16_rk4_steps_per_s_f64", "F-16 RK4 steps, f64", f16_rk4, "1/s", None),
        fig(
            "f16_wgs84_rk4_steps_per_s_f64",
            "F-16 RK4 steps on the WGS-84 rotating Earth (J2, quaternion), f64",
            f16_wgs84_rk4,
            "1/s",
            None,
        ),
        fig(
            "f16_wgs84_over_flat_step_cost",
            "F-16 RK4 step on WGS-84 ÷ on the flat Earth, cost, median of alternated pairs",
            median_of(wgs84_cost),
            "",
            Some(Target::AtMost(1.3)),
        ),
        fig(
            "f16_load_check_ms",
            "Load and check aircraft/f16.toml (+ 3 DAVE-ML)",
            load_ms,
            "ms",
            Some(Target::AtMost(50.0)),
        ),
    ])
}

/// Microseconds per trim of the cruise condition (from the default initial guess).
fn trim_us(ac: &Beaver<f64>, seconds: f64) -> Spread {
    let req = cruise_request();
    rate(seconds, |n| {
        for _ in 0..n {
            black_box(ac.trim(black_box(&req)).ok());
        }
    })
    .per(1e6)
}

/// Microseconds per linearization (A 12×12, B 12×6 and the 12×6 wind-input matrix) about the
/// cruise trim.
fn linearize_us(ac: &Beaver<f64>, seconds: f64) -> Spread {
    let (x, u) = fdc_cruise_trim::<f64>();
    rate(seconds, |n| {
        for _ in 0..n {
            black_box(ac.linearize(black_box(&x), &u, []).ok());
        }
    })
    .per(1e6)
}

/// Steps per second of a Beaver open-loop run made by a Rhai script (RK4, 0.01 s, block inputs
/// on three controls, recording once a second), with or without a per-step script closure as
/// the controller. Each repetition is one whole `dasmat run` of a script that flies its 100 s
/// run (10,000 steps: the aircraft stays in its envelope) as many times as fill about 0.2 s,
/// timed from start to end with nothing subtracted: the script's own set-up (engine, trim,
/// each run's set-up) counts, so the figure cannot exceed the core's RK4 rate, whose work is a
/// part of it.
fn script_steps_per_s(seconds: f64, closure: bool) -> Result<Spread, String> {
    // A private temporary folder (random name, mode 0700), removed when dropped.
    let scratch = tempfile::Builder::new()
        .prefix("dasmat-bench-")
        .tempdir()
        .map_err(|e| format!("cannot make a temporary folder for the script bench: {e}"))?;
    let dir = scratch.path().to_path_buf();
    let run = |runs: u64| -> Result<f64, String> {
        let ctl = if closure {
            "let th0 = trim.get(\"theta\");\nsim.controller(0.01, |t, y| #{ deltae: 0.5 * (y.theta - th0) });"
        } else {
            ""
        };
        let src = format!(
            "let ac = aircraft(\"beaver\");\nlet trim = ac.trim(#{{ tas: 45.0, altitude: 1828.8 }});\nlet sim = simulation(ac, trim);\n\
             sim.input(\"deltae\", block(1.0, 2.0, deg(3.0)));\nsim.input(\"deltaa\", block(1.0, 2.0, deg(3.0)));\n\
             sim.input(\"deltar\", block(1.0, 2.0, deg(3.0)));\n{ctl}\nsim.integrator(\"rk4\", 0.01);\nsim.record([\"V\", \"H\"], 1.0);\n\
             for i in 0..{runs} {{ let r = sim.run(100.0); }}\n"
        );
        let path = dir.join("bench.rhai");
        std::fs::write(&path, src).map_err(|e| e.to_string())?;
        let ctx = std::sync::Arc::new(crate::script::Context {
            script_dir: dir.clone(),
            out_dir: dir.clone(),
            shard: None,
            progress: false,
            max_operations: crate::script::limits::OPERATIONS,
            default_wind: dasmat_core::wind::AnyWind::Zero,
            default_turbulence: None,
            default_nav: None,
            written: std::sync::Mutex::new(vec![]),
            runs: std::sync::Mutex::new(None),
        });
        let t = Instant::now();
        crate::script::run(&path, ctx, &[])?;
        Ok(t.elapsed().as_secs_f64())
    };
    let runs = ((0.2 / run(1)?).ceil() as u64).clamp(1, 1000);
    let deadline = Instant::now() + Duration::from_secs_f64(seconds);
    let mut rates = vec![];
    while Instant::now() < deadline || rates.len() < 3 {
        rates.push(runs as f64 * 10_000.0 / run(runs)?);
    }
    drop(scratch);
    Ok(repeated(&rates))
}

/// Steps per second of the native simulation loop (Beaver cruise, RK4 0.01 s, 30 s runs,
/// recording once a second), with or without moderate Dryden turbulence following the
/// airspeed.
fn sim_steps_per_s(seconds: f64, turbulence: bool) -> Result<Spread, String> {
    // 30 s runs: unflown, the Beaver's lightly damped phugoid grows in moderate turbulence.
    use crate::sim::{simulate, Column, SimSpec, TurbulenceSpec};
    use dasmat_core::turbulence::{AirspeedMode, Intensity, Severity};
    let ac = beaver::<f64>();
    let t = workload::cruise_trim(&ac)?;
    let mut spec = SimSpec::new(t.x.to_vec(), t.u.to_vec());
    spec.t_end = 30.0;
    spec.record = vec![Column::Output(dasmat_core::outputs::SignalId::H)];
    spec.record_every = 100;
    if turbulence {
        spec.turbulence = Some(TurbulenceSpec {
            intensity: Intensity::Severity(Severity::Moderate),
            airspeed: if std::env::var("DASMAT_BENCH_FIXED").is_ok() {
                AirspeedMode::Fixed(45.0)
            } else {
                AirspeedMode::Actual
            },
            seed: 1,
            ground_altitude: 0.0,
        });
    }
    let deadline = Instant::now() + Duration::from_secs_f64(seconds);
    let mut rates = vec![];
    while Instant::now() < deadline || rates.len() < 3 {
        let t0 = Instant::now();
        black_box(simulate(&ac, black_box(&spec), None, &|_| {})?);
        rates.push(3_000.0 / t0.elapsed().as_secs_f64());
    }
    Ok(repeated(&rates))
}

/// The firmware's figures under QEMU (see [`firmware`]).
fn firmware_figures(dir: &std::path::Path) -> Result<Vec<Figure>, String> {
    use firmware as fw;
    let elf = |name: &str| {
        let p = dir.join(name);
        if p.is_file() {
            Ok(p)
        } else {
            Err(format!(
                "--firmware: no {} (build it: cd firmware-example && cargo build --release)",
                p.display()
            ))
        }
    };
    let (fc, check) = (elf("flight_computer")?, elf("step_check")?);
    let (tcp, tcp_p50, fc_stack) = fw::uart_tcp(&fc, 1000)?;
    let (pty, pty_p50) = fw::uart_pty(&fc, 1000)?;
    let (instructions, per_s, check_stack) = fw::rk4(&check)?;
    let (f16_instructions, _, f16_stack) = fw::rk4(&elf("step_check_f16")?)?;
    Ok(vec![
        fig(
            "hil_uart_tcp_round_trips_per_s",
            "Lockstep round trips/s, emulated UART (TCP)",
            tcp,
            "1/s",
            None,
        ),
        fig(
            "hil_uart_tcp_latency_p50_us",
            "  round trip p50",
            tcp_p50 * 1e6,
            "us",
            None,
        ),
        fig(
            "hil_uart_pty_round_trips_per_s",
            "Lockstep round trips/s, emulated UART (pty)",
            pty,
            "1/s",
            None,
        ),
        fig(
            "hil_uart_pty_latency_p50_us",
            "  round trip p50",
            pty_p50 * 1e6,
            "us",
            None,
        ),
        fig(
            "firmware_rk4_instructions",
            "Firmware Beaver f32 RK4 step (QEMU -icount)",
            instructions,
            "instr",
            None,
        ),
        fig(
            "firmware_rk4_steps_per_s_qemu",
            "Firmware RK4 steps/s under QEMU (proxy)",
            per_s,
            "1/s",
            None,
        ),
        fig(
            "firmware_stack_peak_flight_computer",
            "Firmware stack peak, flight_computer",
            fc_stack,
            "bytes",
            None,
        ),
        fig(
            "firmware_stack_peak_step_check",
            "Firmware stack peak, step_check (RK4)",
            check_stack,
            "bytes",
            None,
        ),
        fig(
            "firmware_f16_rk4_instructions",
            "Firmware F-16 (from its file) f32 RK4 step",
            f16_instructions,
            "instr",
            None,
        ),
        fig(
            "firmware_stack_peak_step_check_f16",
            "Firmware stack peak, step_check_f16 (RK4)",
            f16_stack,
            "bytes",
            None,
        ),
    ])
}

/// The groups of figures `--only` picks from.
const GROUPS: [&str; 8] = ["model", "script", "sim", "fit", "link", "batch", "files", "nesc"];

/// Runs the benchmark and prints its figures.
pub fn run(a: &Args) -> Result<(), String> {
    if !(a.seconds.is_finite() && a.seconds > 0.0 && a.seconds <= 600.0) {
        return Err(format!(
            "--seconds {}: give the time to spend on each figure, more than 0 and at most 600 seconds, e.g. --seconds 1",
            a.seconds
        ));
    }
    for g in &a.only {
        if !GROUPS.contains(&g.as_str()) {
            return Err(format!(
                "--only {g}: no such group of figures{}; the groups are {}",
                crate::names::suggest(g, &GROUPS),
                GROUPS.join(", ")
            ));
        }
    }
    let want = |g: &str| a.only.is_empty() || a.only.iter().any(|x| x == g);
    let s = a.seconds;
    let (b64, b32) = (beaver::<f64>(), beaver::<f32>());
    let mut figures = vec![];
    // The core's rates: the model group's, or measured anyway for the ratios that need them.
    let rust_beaver = derivative_rate(&b64, s);
    let rk4_64 = if want("model") || want("script") {
        rk4_rate(&b64, s)
    } else {
        repeated(&[])
    };
    if want("model") {
        figures.extend([
            fig(
                "derivatives_per_s_f64",
                "Beaver derivative evaluations, f64",
                rust_beaver,
                "1/s",
                // Issue 15's goal (the first issue's was 2 M/s).
                Some(Target::AtLeast(8e6)),
            ),
            fig(
                "derivatives_per_s_f32",
                "Beaver derivative evaluations, f32",
                derivative_rate(&b32, s),
                "1/s",
                None,
            ),
            fig(
                "rk4_steps_per_s_f64",
                "Beaver RK4 steps, f64",
                rk4_64,
                "1/s",
                // Issue 15's goal (the first issue's was 0.5 M/s).
                Some(Target::AtLeast(2e6)),
            ),
            fig(
                "rk4_steps_per_s_f32",
                "Beaver RK4 steps, f32",
                rk4_rate(&b32, s),
                "1/s",
                None,
            ),
        ]);
    }
    if want("script") {
        let open = script_steps_per_s(s, false)?;
        figures.push(fig(
            "script_open_loop_steps_per_s",
            "Script open-loop runs (native signals), RK4, whole script",
            open,
            "1/s",
            None,
        ));
        figures.push(fig(
            "script_closure_steps_per_s",
            "Script runs, closure controller every step",
            script_steps_per_s(s, true)?,
            "1/s",
            None,
        ));
        figures.push(fig(
            "script_vs_core_rk4",
            "Script open-loop steps / core RK4 steps (medians)",
            open.median / rk4_64.median,
            "-",
            Some(Target::AtLeast(0.8)),
        ));
    }
    if want("model") {
        figures.extend([
            fig(
                "trim_us_f64",
                "Beaver cruise trim, f64",
                trim_us(&b64, s),
                "us",
                Some(Target::AtMost(100.0)),
            ),
            fig(
                "linearize_us_f64",
                "Beaver linearization 12x6 (+ wind), f64",
                linearize_us(&b64, s),
                "us",
                Some(Target::AtMost(100.0)),
            ),
            fig(
                "beaver_model_bytes_f64",
                "Beaver model size, f64",
                std::mem::size_of::<Beaver<f64>>() as f64,
                "bytes",
                None,
            ),
            fig(
                "beaver_model_bytes_f32",
                "Beaver model size, f32",
                std::mem::size_of::<Beaver<f32>>() as f64,
                "bytes",
                None,
            ),
        ]);
    }
    if want("sim") {
        let (calm, turb) = (sim_steps_per_s(s, false)?, sim_steps_per_s(s, true)?);
        figures.push(fig("sim_steps_per_s", "Simulation loop, calm air", calm, "1/s", None));
        figures.push(fig(
            "sim_turbulence_steps_per_s",
            "Simulation loop, moderate Dryden turbulence",
            turb,
            "1/s",
            None,
        ));
        figures.push(fig(
            "turbulence_extra_cost",
            "Extra cost of turbulence per step (medians)",
            calm.median / turb.median - 1.0,
            "-",
            Some(Target::AtMost(0.25)),
        ));
    }
    if want("fit") {
        figures.push(fig(
            "fit_equation_error_s",
            "Stepwise regression, 1e5 samples x 30 candidates",
            fit::equation_error_seconds()?,
            "s",
            Some(Target::AtMost(0.5)),
        ));
        figures.push(fig(
            "fit_output_error_s",
            "Output error, longitudinal Beaver, 8 parameters, 60 s at 50 Hz, one core",
            fit::output_error_seconds()?,
            "s",
            Some(Target::AtMost(5.0)),
        ));
        figures.push(fig(
            "fit_filter_error_s",
            "Filter error, the same case in light turbulence (process and measurement noise estimated), one core",
            fit::filter_error_seconds()?,
            "s",
            None,
        ));
    }
    if want("link") {
        figures.extend(link_figures(s)?);
    }
    if want("batch") {
        let b = batch::measure(s)?;
        figures.push(fig(
            "batch_runs_per_s_1_thread",
            "Monte Carlo batch (monte_carlo.rhai, 60 s runs), 1 thread",
            b.one,
            "1/s",
            None,
        ));
        figures.push(fig(
            "batch_runs_per_s_all_cpus",
            "  the same on every CPU (threads: batch_threads)",
            b.all,
            "1/s",
            None,
        ));
        figures.push(fig("batch_threads", "  threads", b.threads as f64, "-", None));
        figures.push(fig(
            "batch_parallel_efficiency",
            "  parallel efficiency, rate / (threads x 1-thread rate), medians",
            b.all.median / (b.threads as f64 * b.one.median),
            "-",
            None,
        ));
    }
    if want("files") {
        figures.extend(file_aircraft_figures(s)?);
    }
    if want("nesc") {
        figures.extend(nesc_figures()?);
    }
    if let Some(dir) = &a.firmware {
        figures.extend(firmware_figures(dir)?);
    }
    if a.json {
        let mut obj = serde_json::Map::new();
        for f in &figures {
            obj.insert(f.key.into(), serde_json::json!(f.value));
            if let Some(sp) = f.spread {
                let (lo, hi) = sp.min_max();
                obj.insert(
                    format!("{}_spread", f.key),
                    serde_json::json!({ "median": sp.median, "min": lo, "max": hi, "repetitions": sp.n }),
                );
            }
        }
        obj.insert("threads".into(), serde_json::json!(1));
        obj.insert("link_threads".into(), serde_json::json!(2));
        println!("{}", serde_json::Value::Object(obj));
        return Ok(());
    }
    println!(
        "dasmat bench — one thread per figure unless it says (link: 2 threads, simulator and flight computer; batch: 1 thread and every CPU); \
         the best of repeated runs over {s} s per figure, with the median and range of the repetitions; operating point: Beaver 45 m/s, 1828.8 m\n"
    );
    let digits = |v: f64| {
        if v.abs() < 10.0 {
            3
        } else if v.abs() < 1000.0 {
            2
        } else {
            0
        }
    };
    for f in &figures {
        let verdict = |ok: bool| if ok { "met" } else { "NOT met" };
        let target = match f.target {
            Some(Target::AtLeast(t)) => format!("(target >= {t}: {})", verdict(f.value >= t)),
            Some(Target::AtMost(t)) => format!("(target <= {t}: {})", verdict(f.value <= t)),
            None => String::new(),
        };
        let spread = match f.spread {
            Some(sp) => {
                let (lo, hi) = sp.min_max();
                format!(
                    "median {:.*}, min {:.*}, max {:.*} of {}",
                    digits(sp.median),
                    sp.median,
                    digits(lo),
                    lo,
                    digits(hi),
                    hi,
                    sp.n
                )
            }
            None => String::new(),
        };
        println!(
            "  {:<50} {:>14.*} {:<6} {:<46} {}",
            f.label,
            digits(f.value),
            f.value,
            f.unit,
            spread,
            target
        );
    }
    Ok(())
}

/// The NESC check-case suite (in the repository: scripts/nesc, tests/data/nesc), flown once:
/// its wall time and RK4 steps per second (outputs included); nothing when the folders are
/// absent (an installed binary without the repository).
fn nesc_figures() -> Result<Vec<Figure>, String> {
    let repo = crate::aircraft::builtin_dir().join("..");
    let (cases, data) = (repo.join("scripts/nesc"), repo.join("tests/data/nesc"));
    if !(cases.is_dir() && data.is_dir()) {
        return Ok(vec![]);
    }
    let (n, steps, wall) = super::nesc::fly_suite(&cases, &data)?;
    Ok(vec![
        fig(
            "nesc_suite_wall_s",
            if n == 18 {
                "NESC check cases 1-13.4, 15, 16 (18 cases), wall time"
            } else {
                "NESC check cases (scripts/nesc), wall time"
            },
            wall,
            "s",
            None,
        ),
        fig(
            "nesc_suite_rk4_steps_per_s",
            "NESC check cases, RK4 steps (outputs included)",
            steps as f64 / wall,
            "1/s",
            None,
        ),
    ])
}

/// The link's figures ([`super::bench_link`]): with every CPU and with both ends on one.
fn link_figures(s: f64) -> Result<Vec<Figure>, String> {
    let mut figures = vec![];
    for (one_cpu, keys) in [
        (
            false,
            [
                "hil_udp_ping_pong_per_s",
                "hil_udp_round_trips_per_s",
                "hil_udp_latency_p50_us",
                "hil_udp_vs_ping_pong",
            ],
        ),
        (
            true,
            [
                "hil_udp_ping_pong_per_s_one_cpu",
                "hil_udp_round_trips_per_s_one_cpu",
                "hil_udp_latency_p50_us_one_cpu",
                "hil_udp_vs_ping_pong_one_cpu",
            ],
        ),
    ] {
        let Some(l) = link::measure(s, one_cpu)? else {
            continue;
        };
        let (a, b, c, d) = if one_cpu {
            (
                "Plain UDP ping-pong, 2 threads pinned to 1 CPU",
                "Lockstep round trips/s, stand-in FC, 1 CPU",
                "  round trip p50, 1 CPU",
                "  lockstep / ping-pong (medians), 1 CPU",
            )
        } else {
            (
                "Plain UDP ping-pong, 2 threads (baseline)",
                "Lockstep round trips/s, UDP, stand-in FC, 2 threads",
                "  round trip p50",
                "  lockstep / ping-pong (medians)",
            )
        };
        figures.push(fig(keys[0], a, l.ping_pong, "1/s", None));
        figures.push(fig(keys[1], b, l.lockstep, "1/s", Some(Target::AtLeast(20_000.0))));
        figures.push(fig(keys[2], c, l.latency_p50 * 1e6, "us", None));
        figures.push(fig(
            keys[3],
            d,
            l.lockstep.median / l.ping_pong.median,
            "-",
            Some(Target::AtLeast(0.7)),
        ));
    }
    let mut frame = [0u8; dasmat_core::link::MAX_WIRE];
    let bytes = dasmat_core::link::encode(
        &dasmat_core::link::Header::default(),
        &dasmat_core::link::Message::Sensor(Default::default()),
        &mut frame,
    )
    .map_err(|e| e.to_string())? as f64;
    figures.push(fig(
        "sensor_frame_bytes",
        "Sensor frame on the wire",
        bytes,
        "bytes",
        None,
    ));
    figures.push(fig(
        "sensor_rate_921600_hz",
        "Highest sensor rate at 921600 baud (8N1)",
        921_600.0 / 10.0 / bytes,
        "Hz",
        None,
    ));
    Ok(figures)
}

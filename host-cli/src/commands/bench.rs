//! `dasmat bench`: figures for the speed of the core, measured on one core.
//!
//! Each figure is the best of several timed repetitions (the least disturbed by the machine's
//! other work), of a loop long enough (≥ 0.2 s) for the clock to be exact.

use dasmat_core::aircraft::beaver::{beaver, cruise_request, fdc_cruise_trim, Beaver, NU, NX};
use dasmat_core::integrators::rk4_step;
use dasmat_core::wind::WindInput;
use dasmat_core::Scalar;
use std::hint::black_box;
use std::time::{Duration, Instant};

/// Flags of `dasmat bench`.
#[derive(clap::Args)]
pub struct Args {
    /// Print the figures as JSON (one object) instead of a table.
    #[arg(long)]
    json: bool,
    /// Seconds to spend on each figure (more: steadier figures).
    #[arg(long, default_value_t = 1.0)]
    seconds: f64,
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
    unit: &'static str,
    target: Option<Target>,
}

/// A figure: machine key, label, value, unit, target.
fn fig(key: &'static str, label: &'static str, value: f64, unit: &'static str, target: Option<Target>) -> Figure {
    Figure {
        key,
        label,
        value,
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

/// Runs `work(n)` (which does n operations) for about `seconds`, in repetitions, and returns
/// the best rate in operations per second.
fn rate(seconds: f64, mut work: impl FnMut(u64)) -> f64 {
    // Calibrate the batch size to about 0.05 s.
    let mut n = 1000u64;
    loop {
        let t = Instant::now();
        work(n);
        let dt = t.elapsed();
        if dt > Duration::from_millis(50) {
            break;
        }
        n *= 2;
    }
    let deadline = Instant::now() + Duration::from_secs_f64(seconds.max(0.1));
    let mut best = 0.0f64;
    while Instant::now() < deadline || best == 0.0 {
        let t = Instant::now();
        work(n);
        best = best.max(n as f64 / t.elapsed().as_secs_f64());
    }
    best
}

fn derivative_rate<S: Scalar>(ac: &Beaver<S>, seconds: f64) -> f64 {
    let (x, u) = fdc_cruise_trim::<S>();
    eval_rate(x, seconds, |x| ac.derivatives(x, &u, &WindInput::CALM))
}

fn rk4_rate<S: Scalar>(ac: &Beaver<S>, seconds: f64) -> f64 {
    let (x0, u) = fdc_cruise_trim::<S>();
    step_rate(x0, seconds, |_t, x: &[S; NX]| ac.derivatives(x, &u, &WindInput::CALM))
}

/// Derivative evaluations per second of any model `f` about the point `x` (its pitch rate
/// varied so nothing is hoisted out of the loop).
fn eval_rate<S: Scalar, const N: usize, E>(x: [S; N], seconds: f64, f: impl Fn(&[S; N]) -> Result<[S; N], E>) -> f64 {
    rate(seconds, |n| {
        let mut acc = S::ZERO;
        for i in 0..n {
            let mut xi = black_box(x);
            xi[4] = S::c((i & 7) as f64 * 1e-4);
            if let Ok(d) = f(&xi) {
                acc += d[0];
            }
        }
        black_box(acc);
    })
}

/// RK4 steps (0.01 s) per second of any model `f` from `x0` (restarted every 100 s of flight
/// so the state stays in the envelope).
fn step_rate<S: Scalar, const N: usize>(
    x0: [S; N],
    seconds: f64,
    mut f: impl FnMut(S, &[S; N]) -> Result<[S; N], dasmat_core::model::ModelError>,
) -> f64 {
    let h = S::c(0.01);
    rate(seconds, |n| {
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
    })
}

/// Figures of the aircraft loaded from definition files: the Beaver's file against the
/// hand-written Beaver, the F-16 from DAVE-ML, and the time to load and check a file.
fn file_aircraft_figures(seconds: f64, rust_beaver_rate: f64) -> Result<Vec<Figure>, String> {
    use crate::definition::{build, native};
    use crate::model::{AnyAircraft, MAX_CONTROLS};
    let dir = crate::aircraft::builtin_dir();
    let (_, beaver_file) = build::load(&dir.join("beaver-file.toml"))?;
    let AnyAircraft::Data0(bf) = beaver_file else {
        return Err("aircraft/beaver-file.toml: expected no engine states".into());
    };
    let (x, u6) = fdc_cruise_trim::<f64>();
    let mut u = [0.0; MAX_CONTROLS];
    u[..NU].copy_from_slice(&u6);
    let beaver_rate = eval_rate(x, seconds, |x| bf.derivatives(x, &u, &WindInput::CALM));
    let (_, f16) = build::load(&dir.join("f16.toml"))?;
    let AnyAircraft::Data0(f16) = f16 else {
        return Err("aircraft/f16.toml: expected no engine states".into());
    };
    // The check cases' level flight (case 11), trimmed.
    let req = dasmat_core::trim::TrimRequest::level(172.4165, 3052.0, 0.0, {
        let mut u = [0.0; MAX_CONTROLS];
        u[3] = 0.2;
        u
    });
    let t = f16.trim(&req).map_err(|e| format!("F-16 trim: {e}"))?;
    let f16_rate = eval_rate(t.x, seconds, |x| f16.derivatives(x, &t.u, &WindInput::CALM));
    let f16_rk4 = step_rate(t.x, seconds, |_, x| f16.derivatives(x, &t.u, &WindInput::CALM));
    // Loading: read, parse (TOML and three DAVE-ML files), check, compile; best of several.
    let path = dir.join("f16.toml");
    let mut load_ms = f64::INFINITY;
    let deadline = Instant::now() + Duration::from_secs_f64(seconds.min(2.0));
    while Instant::now() < deadline || load_ms.is_infinite() {
        let t0 = Instant::now();
        black_box(native::load(&path).map_err(|p| p.to_string())?);
        load_ms = load_ms.min(t0.elapsed().as_secs_f64() * 1e3);
    }
    Ok(vec![
        fig(
            "beaver_file_derivatives_per_s_f64",
            "Beaver from its file (aircraft/beaver-file.toml), f64",
            beaver_rate,
            "1/s",
            Some(Target::AtLeast(0.8 * rust_beaver_rate)),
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
            "f16_load_check_ms",
            "Load and check aircraft/f16.toml (+ 3 DAVE-ML)",
            load_ms,
            "ms",
            Some(Target::AtMost(50.0)),
        ),
    ])
}

/// The Beaver trimmed at FDC's cruise ([`cruise_request`]).
pub fn cruise_trim(ac: &Beaver<f64>) -> Result<dasmat_core::trim::TrimResult<f64, NX, NU>, String> {
    ac.trim(&cruise_request()).map_err(|e| e.to_string())
}

/// Microseconds per trim of the cruise condition (from the default initial guess).
fn trim_us(ac: &Beaver<f64>, seconds: f64) -> f64 {
    let req = cruise_request();
    1e6 / rate(seconds, |n| {
        for _ in 0..n {
            black_box(ac.trim(black_box(&req)).ok());
        }
    })
}

/// Microseconds per linearization (A 12×12, B 12×6 and the 12×6 wind-input matrix) about the
/// cruise trim.
fn linearize_us(ac: &Beaver<f64>, seconds: f64) -> f64 {
    let (x, u) = fdc_cruise_trim::<f64>();
    1e6 / rate(seconds, |n| {
        for _ in 0..n {
            black_box(ac.linearize(black_box(&x), &u, []).ok());
        }
    })
}

/// Steps per second of a Beaver open-loop run made by a Rhai script (RK4, 0.01 s, block inputs
/// on three controls, recording once a second), with or without a per-step script closure as
/// the controller. The script's set-up (trim) is timed separately and subtracted.
fn script_steps_per_s(seconds: f64, closure: bool) -> Result<f64, String> {
    let dir = std::env::temp_dir().join(format!("dasmat-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).map_err(|e| e.to_string())?;
    let run = |t_end: f64| -> Result<f64, String> {
        let ctl = if closure {
            "let th0 = trim.get(\"theta\");\nsim.controller(0.01, |t, y| #{ deltae: 0.5 * (y.theta - th0) });"
        } else {
            ""
        };
        let src = format!(
            "let ac = aircraft(\"beaver\");\nlet trim = ac.trim(#{{ tas: 45.0, altitude: 1828.8 }});\nlet sim = simulation(ac, trim);\n\
             sim.input(\"deltae\", block(1.0, 2.0, deg(3.0)));\nsim.input(\"deltaa\", block(1.0, 2.0, deg(3.0)));\n\
             sim.input(\"deltar\", block(1.0, 2.0, deg(3.0)));\n{ctl}\nsim.integrator(\"rk4\", 0.01);\nsim.record([\"V\", \"H\"], 1.0);\nlet r = sim.run({t_end:.1});\n"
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
    // Runs of 100 s (10,000 steps: the aircraft stays in its envelope), repeated for the time
    // given; the set-up time of a zero-length run is subtracted from each.
    let setup = (0..3)
        .map(|_| run(0.0))
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .fold(f64::INFINITY, f64::min);
    let deadline = Instant::now() + Duration::from_secs_f64(seconds);
    let mut best = 0.0f64;
    while Instant::now() < deadline || best == 0.0 {
        let total = run(100.0)?;
        best = best.max(10_000.0 / (total - setup).max(1e-9));
    }
    let _ = std::fs::remove_dir_all(&dir);
    Ok(best)
}

/// Steps per second of the native simulation loop (Beaver cruise, RK4 0.01 s, 30 s runs,
/// recording once a second), with or without moderate Dryden turbulence following the
/// airspeed.
fn sim_steps_per_s(seconds: f64, turbulence: bool) -> Result<f64, String> {
    // 30 s runs: unflown, the Beaver's lightly damped phugoid grows in moderate turbulence.
    use crate::sim::{simulate, Column, SimSpec, TurbulenceSpec};
    use dasmat_core::turbulence::{AirspeedMode, Intensity, Severity};
    let ac = beaver::<f64>();
    let t = cruise_trim(&ac)?;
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
    let mut best = 0.0f64;
    while Instant::now() < deadline || best == 0.0 {
        let t0 = Instant::now();
        black_box(simulate(&ac, black_box(&spec), None, &|_| {})?);
        best = best.max(3_000.0 / t0.elapsed().as_secs_f64());
    }
    Ok(best)
}

/// Lockstep round trips per second over UDP loopback with the stand-in flight computer (in a
/// thread of this process), one sensor/actuator exchange every simulation step.
fn hil_round_trips_per_s(seconds: f64) -> Result<(f64, f64), String> {
    use crate::hil::transport::Udp;
    use crate::hil::{LinkController, LinkOptions, RestartPolicy, TimeoutPolicy};
    use crate::sim::{simulate, SimSpec};
    let sock = std::net::UdpSocket::bind("127.0.0.1:0").map_err(|e| e.to_string())?;
    let addr = sock.local_addr().map_err(|e| e.to_string())?.to_string();
    let args = crate::commands::fc_sil::Args {
        bind: addr.clone(),
        period: 0.01,
        drop_every: 0,
        corrupt_every: 0,
        restart_after: 0,
        delay_every: 0,
        delay_ms: 0.0,
        announce: false,
        serial_pty: false,
        tcp: false,
    };
    let server = std::thread::spawn(move || crate::commands::fc_sil::serve(&sock, &args));
    let ac = beaver::<f64>();
    let t = cruise_trim(&ac)?;
    let udp = Udp::new("127.0.0.1:0", &addr)?;
    let opt = LinkOptions {
        on_timeout: TimeoutPolicy::Abort,
        on_restart: RestartPolicy::Stop,
        ..LinkOptions::lockstep(0.01)
    };
    let mut lc = LinkController::new(udp, opt, t.u.to_vec(), t.x[7], vec![], None);
    lc.connect(Duration::from_secs(5))?;
    let mut spec = SimSpec::new(t.x.to_vec(), t.u.to_vec());
    spec.t_end = 20.0;
    let deadline = Instant::now() + Duration::from_secs_f64(seconds);
    let (mut best, mut p50) = (0.0f64, f64::NAN);
    while Instant::now() < deadline || best == 0.0 {
        lc.stats = crate::hil::LinkStats::default();
        let t0 = Instant::now();
        simulate(&ac, &spec, Some(&mut lc), &|_| {})?;
        let rate = 2000.0 / t0.elapsed().as_secs_f64();
        if rate > best {
            best = rate;
            p50 = lc.stats.latency(0.5);
        }
    }
    lc.shutdown()?;
    server
        .join()
        .map_err(|_| "the stand-in flight computer thread failed".to_string())??;
    Ok((best, p50))
}

/// The firmware's figures under QEMU (see [`super::bench_firmware`]).
fn firmware_figures(dir: &std::path::Path) -> Result<Vec<Figure>, String> {
    use super::bench_firmware as fw;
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

/// Runs the benchmark and prints its figures.
pub fn run(a: &Args) -> Result<(), String> {
    if !(a.seconds.is_finite() && a.seconds > 0.0 && a.seconds <= 600.0) {
        return Err(format!("--seconds must be between 0 and 600, got {}", a.seconds));
    }
    let s = a.seconds;
    let (b64, b32) = (beaver::<f64>(), beaver::<f32>());
    let rust_beaver = derivative_rate(&b64, s);
    let mut figures = vec![
        fig(
            "derivatives_per_s_f64",
            "Beaver derivative evaluations, f64",
            rust_beaver,
            "1/s",
            Some(Target::AtLeast(2e6)),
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
            rk4_rate(&b64, s),
            "1/s",
            Some(Target::AtLeast(5e5)),
        ),
        fig(
            "rk4_steps_per_s_f32",
            "Beaver RK4 steps, f32",
            rk4_rate(&b32, s),
            "1/s",
            None,
        ),
        fig(
            "script_open_loop_steps_per_s",
            "Script open-loop run (native signals), RK4",
            script_steps_per_s(s, false)?,
            "1/s",
            None,
        ),
        fig(
            "script_closure_steps_per_s",
            "Script run, closure controller every step",
            script_steps_per_s(s, true)?,
            "1/s",
            None,
        ),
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
    ];
    let (calm, turb) = (sim_steps_per_s(s, false)?, sim_steps_per_s(s, true)?);
    figures.push(fig("sim_steps_per_s", "Simulation loop, calm air", calm, "1/s", None));
    figures.push(fig(
        "fit_equation_error_s",
        "Stepwise regression, 1e5 samples x 30 candidates",
        super::bench_fit::equation_error_seconds()?,
        "s",
        Some(Target::AtMost(0.5)),
    ));
    figures.push(fig(
        "fit_output_error_s",
        "Output error, longitudinal Beaver, 8 parameters, 60 s at 50 Hz, one core",
        super::bench_fit::output_error_seconds()?,
        "s",
        Some(Target::AtMost(5.0)),
    ));
    figures.push(fig(
        "sim_turbulence_steps_per_s",
        "Simulation loop, moderate Dryden turbulence",
        turb,
        "1/s",
        None,
    ));
    figures.push(fig(
        "turbulence_extra_cost",
        "Extra cost of turbulence per step",
        calm / turb - 1.0,
        "-",
        Some(Target::AtMost(0.25)),
    ));
    let (rt, p50) = hil_round_trips_per_s(s)?;
    figures.push(fig(
        "hil_udp_round_trips_per_s",
        "Lockstep round trips/s, UDP loopback, stand-in FC",
        rt,
        "1/s",
        Some(Target::AtLeast(20_000.0)),
    ));
    figures.push(fig("hil_udp_latency_p50_us", "  round trip p50", p50 * 1e6, "us", None));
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
    figures.extend(file_aircraft_figures(s, rust_beaver)?);
    if let Some(dir) = &a.firmware {
        figures.extend(firmware_figures(dir)?);
    }
    let value = |k: &str| figures.iter().find(|f| f.key == k).map(|f| f.value).unwrap_or(f64::NAN);
    let ratio = value("script_open_loop_steps_per_s") / value("rk4_steps_per_s_f64");
    figures.push(fig(
        "script_vs_core_rk4",
        "Script open-loop steps / core RK4 steps",
        ratio,
        "-",
        Some(Target::AtLeast(0.8)),
    ));
    if a.json {
        let mut obj = serde_json::Map::new();
        for f in &figures {
            obj.insert(f.key.into(), serde_json::json!(f.value));
        }
        obj.insert("threads".into(), serde_json::json!(1));
        println!("{}", serde_json::Value::Object(obj));
        return Ok(());
    }
    println!("dasmat bench — one core, best of repeated runs over {s} s per figure, operating point: Beaver 45 m/s, 1828.8 m\n");
    for f in &figures {
        let verdict = |ok: bool| if ok { "met" } else { "NOT met" };
        let target = match f.target {
            Some(Target::AtLeast(t)) => format!("(target >= {t}: {})", verdict(f.value >= t)),
            Some(Target::AtMost(t)) => format!("(target <= {t}: {})", verdict(f.value <= t)),
            None => String::new(),
        };
        let digits = if f.value < 10.0 {
            3
        } else if f.value < 1000.0 {
            2
        } else {
            0
        };
        println!("  {:<44} {:>14.*} {:<6} {}", f.label, digits, f.value, f.unit, target);
    }
    Ok(())
}

//! `dasmat trim`: steady flight conditions, one or a sweep.

use crate::aircraft;
use crate::dispatch;
use crate::fileio::{num, write_csv, write_json};
use crate::files::operating_point::{describe, OperatingPoint};
use crate::model::{control_index, default_controls, Model};
use dasmat_core::outputs::SignalId;
use dasmat_core::trim::{Airspeed, FlightPath, RollAxis, TrimKind, TrimRequest, TrimResult, Turn};
use dasmat_core::wind::WindInput;
use std::path::PathBuf;

/// The flags that define a trim condition (shared by `trim` and `linearize`).
#[derive(clap::Args, Clone, Debug)]
pub struct Condition {
    /// Aircraft to trim.
    #[arg(long, default_value = "beaver")]
    pub aircraft: String,
    /// True airspeed (m/s). Give exactly one of --tas-m-s, --eas-m-s, --cas-m-s, --mach.
    #[arg(long, value_name = "M/S")]
    pub tas_m_s: Option<f64>,
    /// Equivalent airspeed (m/s).
    #[arg(long, value_name = "M/S")]
    pub eas_m_s: Option<f64>,
    /// Calibrated airspeed (m/s).
    #[arg(long, value_name = "M/S")]
    pub cas_m_s: Option<f64>,
    /// Mach number.
    #[arg(long)]
    pub mach: Option<f64>,
    /// Altitude (m).
    #[arg(long, default_value_t = 1828.8, value_name = "M")]
    pub altitude_m: f64,
    /// Heading (deg).
    #[arg(long, default_value_t = 0.0, value_name = "DEG")]
    pub heading_deg: f64,
    /// Flight-path angle (deg); the power control is trimmed. Default 0 unless --power is given.
    #[arg(long, value_name = "DEG", conflicts_with = "power")]
    pub gamma_deg: Option<f64>,
    /// Fix the power control at this value (its own unit, e.g. inHg for the Beaver); the
    /// flight-path angle is trimmed.
    #[arg(long)]
    pub power: Option<f64>,
    /// Steady turn at this rate (deg/s, positive right).
    #[arg(long, value_name = "DEG/S", conflicts_with_all = ["turn_radius_m", "pitch_rate_deg_s", "roll_rate_deg_s"])]
    pub turn_rate_deg_s: Option<f64>,
    /// Steady turn with this radius (m, positive right).
    #[arg(long, value_name = "M", conflicts_with_all = ["pitch_rate_deg_s", "roll_rate_deg_s"])]
    pub turn_radius_m: Option<f64>,
    /// Steady turn at this bank angle (deg, positive right wing down): the turn rate is
    /// solved for, so the turn flies at exactly this bank.
    #[arg(long, value_name = "DEG", conflicts_with_all = ["turn_rate_deg_s", "turn_radius_m", "pitch_rate_deg_s", "roll_rate_deg_s"])]
    pub bank_deg: Option<f64>,
    /// In a turn: fly at this sideslip (deg) instead of coordinated.
    #[arg(long, value_name = "DEG")]
    pub sideslip_deg: Option<f64>,
    /// Steady pull-up at this pitch rate (deg/s).
    #[arg(long, value_name = "DEG/S", conflicts_with = "roll_rate_deg_s")]
    pub pitch_rate_deg_s: Option<f64>,
    /// Steady roll at this roll rate (deg/s).
    #[arg(long, value_name = "DEG/S")]
    pub roll_rate_deg_s: Option<f64>,
    /// Axis of the steady roll.
    #[arg(long, value_enum, default_value = "stability")]
    pub roll_axis: RollAxisArg,
    /// Set a control input, NAME=VALUE in its own unit (rad, RPM, inHg); a `deg` suffix converts
    /// degrees to rad, e.g. --set deltaf=10deg --set n=1800. Fixed controls keep the value;
    /// trimmed ones start from it.
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,
    /// Trim even outside the aircraft's data envelope (the result is flagged).
    #[arg(long)]
    pub allow_outside_envelope: bool,
    /// The fuel on board (kg) of an aircraft with a fuel state, held during the trim (default:
    /// the definition's `initial_kg`).
    #[arg(long, value_name = "KG")]
    pub fuel_kg: Option<f64>,
}

/// Roll axis flag.
#[derive(clap::ValueEnum, Clone, Copy, Debug)]
pub enum RollAxisArg {
    /// About the stability x axis.
    Stability,
    /// About the body x axis.
    Body,
}

/// Flags of `dasmat trim`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    condition: Condition,
    /// Save the operating point to this JSON file (schema: docs/file-formats.md).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Trim over a range: VAR=START:STOP:STEP, VAR one of tas, eas, cas, mach, altitude,
    /// gamma-deg, or a control name (in its unit). Writes one CSV row per point.
    #[arg(long, value_name = "VAR=START:STOP:STEP")]
    sweep: Option<String>,
    /// CSV file for --sweep (default: print the CSV).
    #[arg(long, value_name = "FILE", requires = "sweep")]
    csv: Option<PathBuf>,
    #[command(flatten)]
    mat: super::mat_out::MatOut,
}

/// Parses a control setting `NAME=VALUE[deg]` against the aircraft's controls.
fn parse_set<A: Model<N, M>, const N: usize, const M: usize>(ac: &A, s: &str) -> Result<(usize, f64), String> {
    let (name, value) = s
        .split_once('=')
        .ok_or_else(|| format!("--set {s}: expected NAME=VALUE, e.g. --set deltaf=10deg"))?;
    let i = control_index(ac.controls(), name.trim()).map_err(|m| format!("--set {s}: {m}"))?;
    let v = value.trim();
    let (v, deg) = match v.strip_suffix("deg") {
        Some(x) => (x.trim(), true),
        None => (v, false),
    };
    let mut x: f64 = v.parse().map_err(|_| format!("--set {s}: `{v}` is not a number"))?;
    if deg {
        if ac.controls()[i].unit != "rad" {
            return Err(format!(
                "--set {s}: `deg` only applies to controls in rad; {name} is in {}",
                ac.controls()[i].unit
            ));
        }
        x = x.to_radians();
    }
    if !x.is_finite() {
        return Err(format!("--set {s}: the value must be finite"));
    }
    Ok((i, x))
}

impl Condition {
    /// The trim request these flags describe, for aircraft `ac`.
    pub fn request<A: Model<N, M>, const N: usize, const M: usize>(
        &self,
        ac: &A,
    ) -> Result<TrimRequest<f64, M>, String> {
        let speeds = [
            self.tas_m_s.map(Airspeed::Tas),
            self.eas_m_s.map(Airspeed::Eas),
            self.cas_m_s.map(Airspeed::Cas),
            self.mach.map(Airspeed::Mach),
        ];
        let given: Vec<Airspeed<f64>> = speeds.into_iter().flatten().collect();
        let airspeed = match given.as_slice() {
            [a] => *a,
            [] => {
                return Err(
                    "give the airspeed: one of --tas-m-s, --eas-m-s, --cas-m-s, --mach (e.g. --tas-m-s 45)".into(),
                )
            }
            _ => return Err("give only one of --tas-m-s, --eas-m-s, --cas-m-s, --mach".into()),
        };
        let mut u = default_controls(ac.controls());
        for s in &self.set {
            let (i, v) = parse_set(ac, s)?;
            u[i] = v;
        }
        let mut req = TrimRequest::level(0.0, self.altitude_m, 0.0, u);
        req.airspeed = airspeed;
        req.heading = self.heading_deg.to_radians();
        req.allow_outside_envelope = self.allow_outside_envelope;
        if let Some(f) = self.fuel_kg {
            if !f.is_finite() {
                return Err(format!(
                    "--fuel-kg {f}: the fuel on board must be a finite number of kg"
                ));
            }
            req.fuel = Some(f);
        }
        let glider = ac.trim_controls().is_some_and(|t| t.power.is_none());
        req.flight_path = match (self.power, self.gamma_deg) {
            (Some(p), _) => FlightPath::Power(p),
            // No power control: the glide angle is solved.
            (None, None) if glider => FlightPath::Power(0.0),
            (None, g) => FlightPath::Gamma(g.unwrap_or(0.0).to_radians()),
        };
        let sideslip = self.sideslip_deg.map(f64::to_radians);
        req.kind = if let Some(b) = self.bank_deg {
            TrimKind::Turn {
                turn: Turn::Bank(b.to_radians()),
                sideslip,
            }
        } else if let Some(w) = self.turn_rate_deg_s {
            TrimKind::Turn {
                turn: Turn::Rate(w.to_radians()),
                sideslip,
            }
        } else if let Some(r) = self.turn_radius_m {
            TrimKind::Turn {
                turn: Turn::Radius(r),
                sideslip,
            }
        } else if let Some(q) = self.pitch_rate_deg_s {
            TrimKind::PullUp { q: q.to_radians() }
        } else if let Some(p) = self.roll_rate_deg_s {
            let axis = match self.roll_axis {
                RollAxisArg::Stability => RollAxis::Stability,
                RollAxisArg::Body => RollAxis::Body,
            };
            TrimKind::Roll {
                p: p.to_radians(),
                axis,
            }
        } else {
            TrimKind::WingsLevel
        };
        if sideslip.is_some() && !matches!(req.kind, TrimKind::Turn { .. }) {
            return Err(
                "--sideslip-deg applies to turns only (with --bank-deg, --turn-rate-deg-s or --turn-radius-m)".into(),
            );
        }
        Ok(req)
    }
}

/// Prints the trim report.
pub fn report<A: Model<N, M>, const N: usize, const M: usize>(
    ac: &A,
    req: &TrimRequest<f64, M>,
    t: &TrimResult<f64, N, M>,
) {
    println!("Trim of the {}: {}", ac.name(), describe(req));
    println!(
        "  converged in {} iterations ({} model evaluations), largest residual {:.2e}\n",
        t.iterations, t.evaluations, t.max_residual
    );
    println!("  states");
    for i in 0..N {
        let name = ac.state_name(i);
        let v = t.x[i];
        let shown = match i {
            1 | 2 | 6..=8 => format!("{:>14.8} rad  ({:>10.5} deg)", v, v.to_degrees()),
            3..=5 => format!("{:>14.8} rad/s ({:>9.5} deg/s)", v, v.to_degrees()),
            0 => format!("{v:>14.8} m/s"),
            9..=11 => format!("{v:>14.6} m"),
            _ => format!("{v:>14.6} {}", ac.state_unit(i)),
        };
        println!("    {name:<6} {shown}");
    }
    println!("  controls");
    for (c, v) in ac.controls().iter().zip(&t.u) {
        let extra = if c.unit == "rad" {
            format!("  ({:>9.5} deg)", v.to_degrees())
        } else {
            String::new()
        };
        println!("    {:<7} {:>14.8} {}{extra}", c.name, v, c.unit);
    }
    if let Ok(e) = ac.evaluate(&t.x, &t.u, &WindInput::CALM) {
        let o = ac.observe(&t.x, &e);
        println!("  flight condition");
        for id in [
            SignalId::GammaA,
            SignalId::Vcas,
            SignalId::Veas,
            SignalId::Mach,
            SignalId::Nz,
            SignalId::Power,
            SignalId::HDot,
            SignalId::PsiDot,
        ] {
            let info = id.info();
            println!(
                "    {:<8} {:>14.6} {:<6} {}",
                info.name,
                o.get(id),
                info.unit,
                info.description
            );
        }
        // The fuel state is held, not trimmed: its rate is the fuel flow.
        let flow = o.get(SignalId::FuelFlow);
        if flow != 0.0 {
            let info = SignalId::FuelFlow.info();
            println!(
                "    {:<8} {:>14.6} {:<6} {} (the fuel state is held, not trimmed)",
                info.name, flow, info.unit, info.description
            );
        }
    }
    println!(
        "  dynamic residuals (Vdot alphadot betadot pdot qdot rdot): {}",
        t.xdot[..6]
            .iter()
            .map(|v| format!("{v:.1e}"))
            .collect::<Vec<_>>()
            .join(" ")
    );
    if t.envelope != 0 {
        println!(
            "  warning: outside the aircraft's data envelope ({})",
            crate::envelope::describe(t.envelope)
        );
    }
}

/// Runs `dasmat trim`.
pub fn run(a: &Args) -> Result<(), String> {
    let any = aircraft::lookup(&a.condition.aircraft)?;
    dispatch!(&any, ac => run_with(ac.as_ref(), a))
}

fn run_with<A: Model<N, M>, const N: usize, const M: usize>(ac: &A, a: &Args) -> Result<(), String> {
    let req = a.condition.request(ac)?;
    a.mat.validate("tri")?;
    if a.sweep.is_some() && a.mat.mat.is_some() {
        return Err("--mat writes one operating point: use it without --sweep (the sweep's table is --csv)".into());
    }
    if let Some(spec) = &a.sweep {
        return sweep(ac, &req, spec, a.csv.as_deref());
    }
    let t = ac.trim(&req).map_err(|e| format!("trim failed: {e}"))?;
    // The file first: a reader of stdout that goes away (`| head -1`) must not cost it.
    let op = OperatingPoint::from_trim(ac, &t, describe(&req));
    if let Some(path) = &a.out {
        write_json(path, &op)?;
    }
    let mat = a.mat.write_operating_point(&op)?;
    report(ac, &req, &t);
    if let Some(path) = &a.out {
        println!("\nsaved the operating point to {}", path.display());
    }
    if let Some(path) = mat {
        println!(
            "saved the operating point to {} (MATLAB: {})",
            path.display(),
            super::mat_out::matlab_load(&path)
        );
    }
    Ok(())
}

/// The most points one sweep may have.
const MAX_SWEEP_POINTS: usize = 100_000;

/// Parses VAR=START:STOP:STEP.
fn parse_sweep(spec: &str) -> Result<(String, Vec<f64>), String> {
    let bad = || format!("--sweep {spec}: expected VAR=START:STOP:STEP, e.g. --sweep tas=35:55:1");
    let (var, range) = spec.split_once('=').ok_or_else(bad)?;
    let parts: Vec<f64> = range
        .split(':')
        .map(|p| p.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| bad())?;
    let [start, stop, step] = parts[..] else {
        return Err(bad());
    };
    if !(start.is_finite() && stop.is_finite() && step.is_finite()) || step == 0.0 || (stop - start) / step < 0.0 {
        return Err(format!(
            "--sweep {spec}: STEP must be non-zero and lead from START to STOP"
        ));
    }
    // Counted in f64 first: a tiny STEP gives more points than a usize holds.
    let n = ((stop - start) / step + 1e-9).floor() + 1.0;
    if n > MAX_SWEEP_POINTS as f64 {
        return Err(format!(
            "--sweep {spec}: {n:.0} points is too many (at most {MAX_SWEEP_POINTS}): give a larger STEP"
        ));
    }
    let n = n as usize;
    Ok((
        var.trim().to_string(),
        (0..n).map(|k| start + k as f64 * step).collect(),
    ))
}

fn sweep<A: Model<N, M>, const N: usize, const M: usize>(
    ac: &A,
    base: &TrimRequest<f64, M>,
    spec: &str,
    csv: Option<&std::path::Path>,
) -> Result<(), String> {
    let (var, values) = parse_sweep(spec)?;
    let controls: Vec<&str> = ac.controls().iter().map(|c| c.name).collect();
    let mut vars = vec!["tas", "eas", "cas", "mach", "altitude", "gamma-deg"];
    vars.extend(controls.iter());
    if !vars.contains(&var.as_str()) {
        return Err(format!(
            "--sweep: unknown variable `{var}`{}; choose one of {}",
            crate::names::suggest(&var, &vars),
            vars.join(", ")
        ));
    }
    let mut header: Vec<String> = vec![var.clone()];
    header.extend((0..9).map(|i| ac.state_name(i).to_string()));
    header.extend(controls.iter().map(|s| s.to_string()));
    header.extend(["gamma", "max_residual", "iterations", "status"].map(String::from));
    let mut rows = vec![];
    let mut failures = 0;
    for v in values {
        let mut req = *base;
        match var.as_str() {
            "tas" => req.airspeed = Airspeed::Tas(v),
            "eas" => req.airspeed = Airspeed::Eas(v),
            "cas" => req.airspeed = Airspeed::Cas(v),
            "mach" => req.airspeed = Airspeed::Mach(v),
            "altitude" => req.altitude = v,
            "gamma-deg" => req.flight_path = FlightPath::Gamma(v.to_radians()),
            name => {
                if let Some(i) = controls.iter().position(|c| *c == name) {
                    req.controls[i] = v;
                }
            }
        }
        let mut row = vec![num(v)];
        match ac.trim(&req) {
            Ok(t) => {
                row.extend(t.x[..9].iter().map(|x| num(*x)));
                row.extend(t.u.iter().map(|x| num(*x)));
                row.extend([num(t.gamma), num(t.max_residual), t.iterations.to_string(), "ok".into()]);
            }
            Err(e) => {
                failures += 1;
                row.extend(std::iter::repeat_n(String::new(), 9 + M + 3));
                row.push(format!("\"{}\"", e.to_string().replace('"', "'")));
            }
        }
        rows.push(row);
    }
    match csv {
        Some(path) => {
            write_csv(path, &header, &rows)?;
            println!(
                "trim sweep over {var}: {} points ({} failed), written to {}",
                rows.len(),
                failures,
                path.display()
            );
        }
        None => {
            println!("{}", header.join(","));
            for r in &rows {
                println!("{}", r.join(","));
            }
        }
    }
    Ok(())
}

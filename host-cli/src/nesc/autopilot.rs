//! The closed-loop check cases (13.1–13.4, 15, 16): the F-16 flown on the rotating Earth by a
//! control law of a DAVE-ML file (`F16_control.dml`, the circling navigator `F16_gnc.dml`), run
//! by [`FileLaw`], the closed-loop controller's own runner of such files.
//!
//! A case file's `[autopilot]` section names the law, binds its inputs to the signals of the
//! rotating-Earth flight ([`SOURCES`]: the flight condition and the commands), gives values to
//! the rest, trims the law's stick and throttle inputs so that its outputs equal the trimmed
//! controls (the loop starts in equilibrium), and maps its outputs onto the aircraft's controls.
//! Commands are steps: `[[autopilot.step]]` with `signal`, `at_s` and `by` (in the cases' units:
//! ft, kt equivalent airspeed, deg).
//!
//! At each control sample (every `period_s`, a whole number of integration steps): the state is
//! evaluated, the law runs on the sources' values, its outputs are held on the controls through
//! the RK4 steps to the next sample (zero-order hold, as a flight computer).
//!
//! The lateral deviation from the course line (`lateral_offset`, NESC's `latOffset`, + right of
//! course) is the integral of the cross-track speed relative to the commanded course,
//! y = ∫ |v_g| sin(χ − χ_cmd) dt = ∫ (v_E cos χ_cmd − v_N sin χ_cmd) dt (a rhumb line: the course is
//! held relative to true north), by the trapezoidal rule over the control samples; a step on it
//! moves the course line (case 13.4: `by = -2000` puts the aircraft 2000 ft left of a line 2000
//! ft right of the original one).

use super::aircraft_loads::FlatModelLoads;
use super::case::Case;
use super::run::Trajectory;
use crate::model::{DataAircraft, MAX_CONTROLS};
use crate::sim::file_law::{FileLaw, FileLawSpec};
use dasmat_core::atmosphere::{Isa1976, RHO0};
use dasmat_core::earth::eom::{InertialEvaluation, InertialState, RotatingEarthEom, STATES};
use dasmat_core::frames::airspeed_angles;
use dasmat_core::integrators::rk4_step;
use dasmat_core::mass::MassProperties;
use dasmat_core::outputs::nesc::nesc_values;
use serde::Deserialize;
use std::collections::BTreeMap;
use std::path::Path;

const FT: f64 = 0.3048;
const KT: f64 = 1852.0 / 3600.0;

/// A command step.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Step {
    /// The command: `altitude_cmd` (ft), `keas_cmd` (kt), `course_cmd` (deg) or
    /// `lateral_offset` (ft).
    pub signal: String,
    /// When (s).
    pub at_s: f64,
    /// By how much, in the command's unit.
    pub by: f64,
}

/// The `[autopilot]` section of a case file.
#[derive(Clone, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AutopilotFile {
    /// The DAVE-ML law, in the data folder's `models/`.
    pub law: String,
    /// Control sample interval (s), a whole number of integration steps.
    pub period_s: f64,
    /// The law's inputs bound to signals of the flight ([`SOURCES`]): varID → signal.
    #[serde(default)]
    pub bind: BTreeMap<String, String>,
    /// The law's inputs and constants given a value, in the variable's unit: varID → value.
    #[serde(default)]
    pub set: BTreeMap<String, f64>,
    /// Inputs solved at the start so that an output equals its control's trim value: input
    /// varID → output varID.
    #[serde(default)]
    pub trim: BTreeMap<String, String>,
    /// The law's outputs driving the aircraft's controls: output varID → control name.
    pub controls: BTreeMap<String, String>,
    /// Command steps.
    #[serde(default)]
    pub step: Vec<Step>,
}

/// A signal of the rotating-Earth flight a law can read: name, SI unit, what it is.
pub const SOURCES: [(&str, &str, &str); 17] = [
    ("H", "m", "height above the ellipsoid"),
    ("V", "m/s", "true airspeed"),
    ("Ve", "m/s", "equivalent airspeed V √(ρ/ρ0)"),
    ("alpha", "rad", "angle of attack"),
    ("beta", "rad", "sideslip angle"),
    ("phi", "rad", "roll angle relative to north-east-down"),
    ("theta", "rad", "pitch angle relative to north-east-down"),
    ("psi", "rad", "yaw angle relative to north-east-down (true heading)"),
    ("p", "rad/s", "roll rate relative to the inertial frame"),
    ("q", "rad/s", "pitch rate relative to the inertial frame"),
    ("r", "rad/s", "yaw rate relative to the inertial frame"),
    ("latitude", "rad", "geodetic latitude"),
    ("longitude", "rad", "longitude, east positive"),
    (
        "altitude_cmd",
        "m",
        "altitude command: the initial height, plus its steps (ft)",
    ),
    (
        "keas_cmd",
        "m/s",
        "equivalent airspeed command: the trim's, plus its steps (kt)",
    ),
    (
        "course_cmd",
        "rad",
        "true course command: the trim's, plus its steps (deg)",
    ),
    (
        "lateral_offset",
        "m",
        "deviation right of the course line (integrated), plus its steps (ft)",
    ),
];

/// The unit factor of a command step (case unit → SI).
fn step_unit(signal: &str) -> Option<f64> {
    match signal {
        "altitude_cmd" | "lateral_offset" => Some(FT),
        "keas_cmd" => Some(KT),
        "course_cmd" => Some(1f64.to_radians()),
        _ => None,
    }
}

impl AutopilotFile {
    /// Checks what can be checked without the law file.
    pub fn check(&self, step_s: f64, output_every_s: f64) -> Result<(), String> {
        let p = self.period_s;
        if !(p.is_finite() && p > 0.0) {
            return Err(format!("[autopilot] period_s = {p}: give a positive number of seconds"));
        }
        let whole = |a: f64, b: f64| {
            let r = a / b;
            (r - r.round()).abs() <= 1e-9 && r.round() >= 1.0
        };
        if !whole(p, step_s) {
            return Err(format!(
                "[autopilot] period_s = {p} is not a whole number of integration steps of {step_s} s"
            ));
        } else if !whole(output_every_s, p) {
            return Err(format!(
                "[autopilot] output_every_s = {output_every_s} is not a whole number of control samples of {p} s"
            ));
        }
        let names: Vec<&str> = SOURCES.iter().map(|s| s.0).collect();
        for (id, src) in &self.bind {
            if !names.contains(&src.as_str()) {
                return Err(format!(
                    "[autopilot] bind: `{id}` = \"{src}\": no such signal{}; the signals are: {}",
                    crate::aircraft::suggest(src, &names),
                    names.join(", ")
                ));
            }
        }
        for s in &self.step {
            if step_unit(&s.signal).is_none() {
                return Err(format!(
                    "[autopilot] step: `{}` is not a command; the commands are altitude_cmd (ft), keas_cmd (kt), course_cmd (deg), lateral_offset (ft)",
                    s.signal
                ));
            }
            if !(s.at_s.is_finite() && s.by.is_finite()) {
                return Err(format!("[autopilot] step `{}`: at_s and by must be finite", s.signal));
            }
        }
        if self.controls.is_empty() {
            return Err("[autopilot] controls: map at least one output of the law onto a control".into());
        }
        Ok(())
    }
}

/// The commands' values at time t (SI), in [`SOURCES`] order from `altitude_cmd` on (the
/// lateral offset's steps only: its integral is added by the caller).
fn commands(a: &AutopilotFile, base: [f64; 4], t: f64) -> [f64; 4] {
    let mut c = base;
    for s in a.step.iter().filter(|s| t >= s.at_s - 1e-9) {
        let k = ["altitude_cmd", "keas_cmd", "course_cmd", "lateral_offset"]
            .iter()
            .position(|n| *n == s.signal)
            .unwrap_or(0);
        c[k] += s.by * step_unit(&s.signal).unwrap_or(0.0);
    }
    c
}

/// The values of [`SOURCES`] at an evaluation (the commands from `cmd`).
fn sources(e: &InertialEvaluation<f64>, cmd: [f64; 4], lateral: f64) -> [f64; 17] {
    let c = &e.condition;
    let (v, alpha, beta) = airspeed_angles(c.air_velocity);
    let w = c.rates_wrt_inertial;
    [
        c.position.height,
        v,
        v * (c.atmosphere.density / RHO0).sqrt(),
        alpha,
        beta,
        e.euler.phi,
        e.euler.theta,
        e.euler.psi,
        w.x,
        w.y,
        w.z,
        c.position.latitude,
        c.position.longitude,
        cmd[0],
        cmd[1],
        cmd[2],
        cmd[3] + lateral,
    ]
}

/// The cross-track speed (m/s, + to the right) relative to course `chi` (rad).
fn cross_track_rate(e: &InertialEvaluation<f64>, chi: f64) -> f64 {
    e.velocity_ned.y * chi.cos() - e.velocity_ned.x * chi.sin()
}

/// Flies `case` from the trimmed `state` and controls `u_trim`, the controls driven by the
/// `[autopilot]` law (read from `models`). Returns the trajectory and the number of samples at
/// which the law looked a table up outside its breakpoints.
pub fn fly_closed_loop(
    case: &Case,
    a: &AutopilotFile,
    models: &Path,
    aircraft: &DataAircraft<0, 12>,
    state: &InertialState<f64>,
    mass: MassProperties<f64>,
    u_trim: &[f64; MAX_CONTROLS],
) -> Result<(Trajectory, u64), String> {
    let spec = FileLawSpec {
        name: "law".into(),
        path: models.join(&a.law),
        bind: a.bind.iter().map(|(k, v)| (k.clone(), v.clone())).collect(),
        set: a.set.iter().map(|(k, v)| (k.clone(), *v)).collect(),
        trim: a.trim.iter().map(|(k, v)| (k.clone(), v.clone())).collect(),
    };
    let unit_of = |n: &str| SOURCES.iter().find(|s| s.0 == n).map(|s| s.1);
    let mut law = FileLaw::load(&spec, &unit_of).map_err(|e| format!("[autopilot]: {e}"))?;
    let index: Vec<usize> = law
        .sources()
        .map(|n| SOURCES.iter().position(|s| s.0 == n).unwrap_or(0))
        .collect();
    // Output k of the law → control index.
    let controls = aircraft.used_controls();
    let out_id = |o: &str| o.strip_prefix("law.").unwrap_or(o).to_string();
    let ids: Vec<String> = law.outputs.iter().map(|o| out_id(&o.name)).collect();
    let mut drive: Vec<(usize, usize)> = vec![];
    for (id, control) in &a.controls {
        let k = ids.iter().position(|o| o == id).ok_or_else(|| {
            format!(
                "[autopilot] controls: `{id}` is not an output of {}; its outputs are: {}",
                a.law,
                ids.join(", ")
            )
        })?;
        let c = crate::model::control_index(controls, control).map_err(|e| format!("[autopilot] controls: {e}"))?;
        drive.push((k, c));
    }
    let eom = RotatingEarthEom {
        earth: case.earth,
        mass,
    };
    let atm = Isa1976::new();
    let h = case.file.step_s;
    let per_sample = (a.period_s / h).round() as usize;
    let per_output = case.steps_per_output;
    let total = case.outputs * per_output;
    let mut x: [f64; STATES] = state.to_array();
    let mut u = *u_trim;
    let eval = |t: f64, x: &[f64; STATES], u: &[f64; MAX_CONTROLS]| {
        eom.evaluate(t, x, &atm, &case.wind, &FlatModelLoads { aircraft, u: *u })
            .map_err(|e| format!("case {} at t = {t:.2} s: {e}", case.number))
    };
    // Commands at the start: the initial height, the trim's equivalent airspeed and course.
    let e0 = eval(0.0, &x, &u)?;
    let s0 = sources(&e0, [0.0; 4], 0.0);
    let base = [case.position.height, s0[2], s0[7], 0.0];
    // Trim through the law: its trimmed inputs solved for the trimmed controls.
    let mut targets = vec![];
    for (o, id) in law.trim_pairs() {
        let c = drive.iter().find(|(k, _)| *k == o).map(|(_, c)| *c).ok_or_else(|| {
            format!(
                "[autopilot] trim `{id}` → `{}`: that output drives no control (map it in [autopilot] controls)",
                ids[o]
            )
        })?;
        targets.push(u_trim[c]);
    }
    let values = |e: &InertialEvaluation<f64>, t: f64, lateral: f64| -> Vec<f64> {
        let s = sources(e, commands(a, base, t), lateral);
        index.iter().map(|&i| s[i]).collect()
    };
    law.trim_to(&values(&e0, 0.0, 0.0), &targets)
        .map_err(|e| format!("[autopilot]: {e}"))?;
    let mut out = vec![0.0; law.outputs.len()];
    let mut extrapolated = 0u64;
    let mut lateral = 0.0;
    let mut last_rate = cross_track_rate(&e0, commands(a, base, 0.0)[2]);
    let mut traj = Trajectory::default();
    for j in 0..=total {
        let t = j as f64 * h;
        if j % per_sample == 0 {
            let e = eval(t, &x, &u)?;
            let chi = commands(a, base, t)[2];
            let rate = cross_track_rate(&e, chi);
            if j > 0 {
                lateral += 0.5 * (last_rate + rate) * a.period_s;
            }
            last_rate = rate;
            if law.step(&values(&e, t, lateral), &mut out) {
                extrapolated += 1;
            }
            for &(k, c) in &drive {
                u[c] = out[k];
            }
            if out.iter().any(|v| !v.is_finite()) {
                return Err(format!(
                    "case {} at t = {t:.2} s: the law's outputs are not finite ({out:?})",
                    case.number
                ));
            }
        }
        if j % per_output == 0 {
            let e = eval(t, &x, &u)?;
            traj.time.push(t);
            traj.rows.push(nesc_values(&e));
        }
        if j == total {
            break;
        }
        let loads = FlatModelLoads { aircraft, u };
        let mut f = |t: f64, x: &[f64; STATES]| eom.derivatives(t, x, &atm, &case.wind, &loads);
        let stepped = rk4_step(&mut f, t, &x, h);
        x = stepped.map_err(|e| format!("case {} at t = {t:.2} s: {e}", case.number))?;
        traj.steps += 1;
    }
    Ok((traj, extrapolated))
}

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
use super::autopilot_file::{step_unit, AutopilotFile, SOURCES};
use super::case::Case;
use super::run::Trajectory;
use crate::definition::data_aircraft::{DataAircraft, MAX_CONTROLS};
use crate::sim::file_law::{FileLaw, FileLawSpec};
use dasmat_core::atmosphere::{Isa1976, RHO0};
use dasmat_core::earth::eom::{InertialEvaluation, InertialState, RotatingEarthEom, STATES};
use dasmat_core::frames::airspeed_angles;
use dasmat_core::integrators::rk4_step;
use dasmat_core::mass::MassProperties;
use dasmat_core::outputs::nesc::nesc_values;
use std::path::Path;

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

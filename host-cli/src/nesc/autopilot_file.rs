//! The `[autopilot]` section of a closed-loop check case's file: the DAVE-ML law, its inputs
//! bound to the flight's signals ([`SOURCES`]) or given values, the inputs trimmed, its outputs
//! on the controls, and the command steps; checked as far as it can be without the law file.
//! `autopilot` flies it.

use serde::Deserialize;
use std::collections::BTreeMap;

/// One foot (m).
pub const FT: f64 = 0.3048;
/// One knot (m/s).
pub const KT: f64 = 1852.0 / 3600.0;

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
pub fn step_unit(signal: &str) -> Option<f64> {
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
                    crate::names::suggest(src, &names),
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

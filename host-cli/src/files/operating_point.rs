//! The operating-point file (`"format": "dasmat-operating-point"`, version 1).

use crate::model::Model;
use dasmat_core::trim::{Airspeed, FlightPath, TrimKind, TrimRequest, TrimResult, Turn};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// Format name written in every operating-point file.
pub const FORMAT: &str = "dasmat-operating-point";
/// Current version.
pub const VERSION: u32 = 1;

/// Named values with units.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct Named {
    /// Names, in vector order.
    pub names: Vec<String>,
    /// Units.
    pub units: Vec<String>,
    /// Values.
    pub values: Vec<f64>,
}

/// An operating point: a state and inputs, with how they were obtained.
#[derive(Serialize, Deserialize, Clone, Debug, PartialEq)]
pub struct OperatingPoint {
    /// Always `dasmat-operating-point`.
    pub format: String,
    /// Schema version.
    pub version: u32,
    /// Aircraft name.
    pub aircraft: String,
    /// The definition file the aircraft was loaded from (absolute path), for aircraft that are
    /// not built in by name; absent for the built-in ones.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub aircraft_file: Option<String>,
    /// A readable description of the trim request.
    pub condition: String,
    /// State vector.
    pub states: Named,
    /// Control inputs.
    pub inputs: Named,
    /// State derivatives at the point.
    pub derivatives: Vec<f64>,
    /// Largest residual of the trim equations.
    pub max_residual: f64,
    /// Trim iterations.
    pub iterations: usize,
    /// Flight-path angle (rad).
    pub gamma: f64,
    /// Turn rate (rad/s).
    pub turn_rate: f64,
}

impl OperatingPoint {
    /// The file contents for a trim of `ac`.
    pub fn from_trim<A: Model<N, M>, const N: usize, const M: usize>(
        ac: &A,
        t: &TrimResult<f64, N, M>,
        condition: String,
    ) -> Self {
        Self {
            format: FORMAT.into(),
            version: VERSION,
            aircraft: ac.name().into(),
            aircraft_file: crate::aircraft::file_of(ac.name()),
            condition,
            states: Named {
                names: (0..N).map(|i| ac.state_name(i).to_string()).collect(),
                units: (0..N).map(|i| ac.state_unit(i).to_string()).collect(),
                values: t.x.to_vec(),
            },
            inputs: Named {
                names: ac.controls().iter().map(|c| c.name.to_string()).collect(),
                units: ac.controls().iter().map(|c| c.unit.to_string()).collect(),
                values: t.u.get(..ac.controls().len()).unwrap_or(&t.u).to_vec(),
            },
            derivatives: t.xdot.to_vec(),
            max_residual: t.max_residual,
            iterations: t.iterations,
            gamma: t.gamma,
            turn_rate: t.turn_rate,
        }
    }

    /// Checks a read operating point against `ac` (see [`OperatingPoint::load`]) and
    /// recomputes its derivatives.
    pub fn verify<A: Model<N, M>, const N: usize, const M: usize>(self, path: &Path, ac: &A) -> Result<Self, String> {
        let mut op = self;
        let p = path.display();
        // Units a MATLAB user left out are the aircraft's.
        if op.states.units.is_empty() {
            op.states.units = (0..N).map(|i| ac.state_unit(i).to_string()).collect();
        }
        if op.inputs.units.is_empty() {
            op.inputs.units = ac.controls().iter().map(|c| c.unit.to_string()).collect();
        }
        if op.version != VERSION {
            return Err(format!(
                "{p}: version {} is not supported (this dasmat reads version {VERSION})",
                op.version
            ));
        }
        if op.aircraft != ac.name() {
            return Err(format!(
                "{p}: the operating point is for `{}`, not `{}`",
                op.aircraft,
                ac.name()
            ));
        }
        let states: Vec<&str> = (0..N).map(|i| ac.state_name(i)).collect();
        check(&op.states, &states, &p.to_string(), "states")?;
        let controls: Vec<&str> = ac.controls().iter().map(|c| c.name).collect();
        check(&op.inputs, &controls, &p.to_string(), "inputs")?;
        // Derived data is recomputed from its source, the states and inputs: an edited state
        // shows its true derivatives and residual, not the stored ones.
        let x: [f64; N] = op.x();
        let u: [f64; M] = op.u();
        let e = ac
            .evaluate(&x, &u, &dasmat_core::wind::WindInput::CALM)
            .map_err(|e| format!("{p}: the model cannot be evaluated at the stored states and inputs: {e}"))?;
        op.derivatives = e.xdot.to_vec();
        let dynamic = e.xdot[..6].iter().fold(0.0f64, |m, v| m.max(v.abs()));
        op.max_residual = op.max_residual.max(dynamic);
        Ok(op)
    }

    /// The state vector (its length was checked by [`OperatingPoint::load`]).
    pub fn x<const N: usize>(&self) -> [f64; N] {
        core::array::from_fn(|i| self.states.values.get(i).copied().unwrap_or(0.0))
    }
    /// The input vector.
    pub fn u<const M: usize>(&self) -> [f64; M] {
        core::array::from_fn(|i| self.inputs.values.get(i).copied().unwrap_or(0.0))
    }
}

fn check(n: &Named, names: &[&str], path: &str, field: &str) -> Result<(), String> {
    if n.values.len() != names.len() || n.names.len() != names.len() {
        return Err(format!(
            "{path}: `{field}` must have {} names and values, found {} and {}",
            names.len(),
            n.names.len(),
            n.values.len()
        ));
    }
    for (i, (got, want)) in n.names.iter().zip(names).enumerate() {
        if got != want {
            return Err(format!("{path}: `{field}.names[{i}]` is `{got}`, expected `{want}`"));
        }
    }
    if let Some(i) = n.values.iter().position(|v| !v.is_finite()) {
        return Err(format!(
            "{path}: `{field}.values[{i}]` ({}) is not a finite number",
            n.names[i]
        ));
    }
    Ok(())
}

/// A readable one-line description of a request.
pub fn describe<const M: usize>(req: &TrimRequest<f64, M>) -> String {
    let speed = match req.airspeed {
        Airspeed::Tas(v) => format!("TAS {v} m/s"),
        Airspeed::Eas(v) => format!("EAS {v} m/s"),
        Airspeed::Cas(v) => format!("CAS {v} m/s"),
        Airspeed::Mach(m) => format!("Mach {m}"),
    };
    let path = match req.flight_path {
        FlightPath::Gamma(g) => format!("gamma {:.3} deg", g.to_degrees()),
        FlightPath::Power(p) => format!("power {p}"),
    };
    let kind = match req.kind {
        TrimKind::WingsLevel => "wings level".to_string(),
        TrimKind::Turn { turn, sideslip } => format!(
            "turn {}, {}",
            match turn {
                Turn::Rate(w) => format!("rate {:.3} deg/s", w.to_degrees()),
                Turn::Radius(r) => format!("radius {r} m"),
                Turn::Bank(b) => format!("bank {:.3} deg", b.to_degrees()),
            },
            sideslip
                .map(|b| format!("sideslip {:.3} deg", b.to_degrees()))
                .unwrap_or_else(|| "coordinated".into())
        ),
        TrimKind::PullUp { q } => format!("pull-up {:.3} deg/s", q.to_degrees()),
        TrimKind::Roll { p, axis } => format!("roll {:.3} deg/s about the {axis:?} axis", p.to_degrees()),
    };
    format!(
        "{speed}, H {} m, heading {:.3} deg, {path}, {kind}",
        req.altitude,
        req.heading.to_degrees()
    )
}

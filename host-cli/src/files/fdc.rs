//! FDC 1.3's own files: `.tri` operating points and `.lin` linear models of the Beaver, both
//! level-4 MAT-files (`docs/file-formats.md`, *FDC 1.3 files*).
//!
//! - `.tri`: `xinco` (the state, FDC's order [`FDC_STATES`]), `uaero0` (δe, δa, δr, δf, rad),
//!   `uprop0` (n RPM, pz inHg), `xdot0` (the state derivatives), and the flight-condition
//!   variables `gamma` (flight-path angle, rad) and `psidot` (turn rate, rad/s), each optional
//!   (derived from `xdot0` when absent).
//! - `.lin`: `Aac` (12 × 12), `Bac` (12 × 6 for [uaero; uprop], or 12 × 12 with the wind
//!   inputs uw, vw, ww, u̇w, v̇w, ẇw after them), `Cac`, `Dac` (outputs; named by `output_names`
//!   when the file has it, else y1, y2, …), the reduced `Aac_s`, `Bac_s` (the 8 states
//!   [`FDC_REDUCED`]: without ψ, xe, ye, H), and optionally the point `xinco`, `uaero0`,
//!   `uprop0`, `xdot0`.
//!
//! FDC's states are mapped to the aircraft's by name, so the mapping holds whatever the
//! project's order; today FDC's order and the project's are the same.

use super::linear_model::LinearModelFile;
use super::mat_layout::{matrix, scalar_or, strings, vector};
use super::operating_point::{Named, OperatingPoint};
use crate::fileio::mat::{self, Level, MatValue, MatVar};
use crate::model::Model;
use dasmat_core::linearize::{WIND_INPUT_NAMES, WIND_INPUT_UNITS};
use std::path::Path;

/// FDC 1.3's state vector, in its order (`xinco`, the rows of `Aac`).
pub const FDC_STATES: [&str; 12] = [
    "V", "alpha", "beta", "p", "q", "r", "psi", "theta", "phi", "xe", "ye", "H",
];
/// FDC's units of [`FDC_STATES`].
pub const FDC_STATE_UNITS: [&str; 12] = [
    "m/s", "rad", "rad", "rad/s", "rad/s", "rad/s", "rad", "rad", "rad", "m", "m", "m",
];
/// The states of FDC's reduced model (`Aac_s`, `Bac_s`): the 12 without ψ, xe, ye and H.
pub const FDC_REDUCED: [&str; 8] = ["V", "alpha", "beta", "p", "q", "r", "theta", "phi"];
/// FDC's aerodynamic inputs `uaero` (rad).
pub const FDC_UAERO: [&str; 4] = ["deltae", "deltaa", "deltar", "deltaf"];
/// FDC's propulsion inputs `uprop` (RPM, inHg).
pub const FDC_UPROP: [&str; 2] = ["n", "pz"];
/// FDC's inputs `[uaero; uprop]` and their units.
const FDC_INPUT_UNITS: [&str; 6] = ["rad", "rad", "rad", "rad", "RPM", "inHg"];

fn fdc_inputs() -> Vec<&'static str> {
    FDC_UAERO.iter().chain(FDC_UPROP.iter()).copied().collect()
}

/// Where each of FDC's names lies in `names` (an error naming the missing one).
fn positions(fdc: &[&str], names: &[&str], what: &str, who: &str) -> Result<Vec<usize>, String> {
    fdc.iter()
        .map(|f| {
            names.iter().position(|n| n == f).ok_or_else(|| {
                format!(
                    "FDC's {what} `{f}` is not one of {who}'s ({}): FDC's files hold the Beaver",
                    names.join(", ")
                )
            })
        })
        .collect()
}

fn sized(v: Vec<f64>, n: usize, name: &str, file: &str) -> Result<Vec<f64>, String> {
    if v.len() != n {
        return Err(format!(
            "{file}: `{name}` must have {n} values (FDC's layout), it has {}",
            v.len()
        ));
    }
    if let Some(i) = v.iter().position(|x| !x.is_finite()) {
        return Err(format!("{file}: `{name}`({}) is not a finite number", i + 1));
    }
    Ok(v)
}

/// Reads an FDC `.tri` file as an operating point of `ac` (FDC's Beaver: 12 states and the
/// controls δe, δa, δr, δf, n, pz). The caller verifies it (`OperatingPoint::verify`).
pub fn read_tri<A: Model<N, M>, const N: usize, const M: usize>(path: &Path, ac: &A) -> Result<OperatingPoint, String> {
    let file = path.display().to_string();
    let vars = mat::read(path)?;
    let states: Vec<&str> = (0..N).map(|i| ac.state_name(i)).collect();
    if N != FDC_STATES.len() {
        return Err(format!(
            "{file}: an FDC operating point holds the Beaver's 12 states; `{}` has {N}",
            ac.name()
        ));
    }
    let controls: Vec<&str> = ac.controls().iter().map(|c| c.name).collect();
    let si = positions(&FDC_STATES, &states, "state", ac.name()).map_err(|e| format!("{file}: {e}"))?;
    let ci = positions(&fdc_inputs(), &controls, "input", ac.name()).map_err(|e| format!("{file}: {e}"))?;
    let xinco = sized(vector(&vars, "xinco", &file)?, 12, "xinco", &file)?;
    let uaero = sized(vector(&vars, "uaero0", &file)?, 4, "uaero0", &file)?;
    let uprop = sized(vector(&vars, "uprop0", &file)?, 2, "uprop0", &file)?;
    let mut x = vec![0.0; N];
    for (k, i) in si.iter().enumerate() {
        x[*i] = xinco[k];
    }
    let mut u: Vec<f64> = ac.controls().iter().map(|c| c.default).collect();
    for (k, i) in ci.iter().enumerate() {
        u[*i] = if k < 4 { uaero[k] } else { uprop[k - 4] };
    }
    // Flight condition: as stored, else from the stored derivatives (ẋe, ẏe, Ḣ; ψ̇).
    let xdot = if vars.iter().any(|v| v.name == "xdot0") {
        sized(vector(&vars, "xdot0", &file)?, 12, "xdot0", &file)?
    } else {
        vec![0.0; 12]
    };
    let ground = (xdot[9].powi(2) + xdot[10].powi(2) + xdot[11].powi(2)).sqrt();
    let gamma_derived = if ground > 0.0 { (xdot[11] / ground).asin() } else { 0.0 };
    let gamma = scalar_or(&vars, "gamma", gamma_derived, &file)?;
    let turn_rate = scalar_or(&vars, "psidot", xdot[6], &file)?;
    Ok(OperatingPoint {
        format: super::operating_point::FORMAT.into(),
        version: super::operating_point::VERSION,
        aircraft: ac.name().into(),
        aircraft_file: crate::aircraft::file_of(ac.name()),
        condition: format!("FDC operating point {file}"),
        states: Named {
            names: states.iter().map(|s| s.to_string()).collect(),
            units: (0..N).map(|i| ac.state_unit(i).to_string()).collect(),
            values: x,
        },
        inputs: Named {
            names: controls.iter().map(|s| s.to_string()).collect(),
            units: ac.controls().iter().map(|c| c.unit.to_string()).collect(),
            values: u,
        },
        derivatives: vec![0.0; N],
        max_residual: 0.0,
        iterations: 0,
        gamma,
        turn_rate,
    })
}

/// The point's variables in FDC's layout (`xinco`, `uaero0`, `uprop0`, `xdot0`).
fn point_vars(states: &Named, inputs: &Named, xdot: &[f64], file: &str) -> Result<Vec<MatVar>, String> {
    let s: Vec<&str> = states.names.iter().map(String::as_str).collect();
    let c: Vec<&str> = inputs.names.iter().map(String::as_str).collect();
    let si = positions(&FDC_STATES, &s, "state", "the model").map_err(|e| format!("{file}: {e}"))?;
    let ci = positions(&fdc_inputs(), &c, "input", "the model").map_err(|e| format!("{file}: {e}"))?;
    let pick = |v: &[f64], idx: &[usize]| {
        idx.iter()
            .map(|i| v.get(*i).copied().unwrap_or(0.0))
            .collect::<Vec<f64>>()
    };
    let u = pick(&inputs.values, &ci);
    Ok(vec![
        MatVar::new("xinco", MatValue::column(&pick(&states.values, &si))),
        MatVar::new("uaero0", MatValue::column(&u[..4])),
        MatVar::new("uprop0", MatValue::column(&u[4..])),
        MatVar::new("xdot0", MatValue::column(&pick(xdot, &si))),
    ])
}

/// Writes an operating point as an FDC `.tri` file (level 4).
pub fn write_tri(op: &OperatingPoint, path: &Path) -> Result<(), String> {
    let file = path.display().to_string();
    let mut vars = point_vars(&op.states, &op.inputs, &op.derivatives, &file)?;
    vars.push(MatVar::new("gamma", MatValue::scalar(op.gamma)));
    vars.push(MatVar::new("psidot", MatValue::scalar(op.turn_rate)));
    mat::write(path, &vars, Level::V4)
}

/// Writes a linear model as an FDC `.lin` file (level 4): the 12 states in FDC's order, the
/// inputs [uaero; uprop] and, when the model has them, the six wind inputs.
pub fn write_lin(l: &LinearModelFile, path: &Path) -> Result<(), String> {
    let file = path.display().to_string();
    let s: Vec<&str> = l.states.names.iter().map(String::as_str).collect();
    let c: Vec<&str> = l.inputs.names.iter().map(String::as_str).collect();
    let si = positions(&FDC_STATES, &s, "state", "the model").map_err(|e| format!("{file}: {e}"))?;
    let mut ui = positions(&fdc_inputs(), &c, "input", "the model").map_err(|e| format!("{file}: {e}"))?;
    if let Ok(w) = positions(&WIND_INPUT_NAMES, &c, "input", "the model") {
        ui.extend(w);
    }
    let ri = positions(&FDC_REDUCED, &s, "state", "the model").map_err(|e| format!("{file}: {e}"))?;
    let sub = |m: &[Vec<f64>], rows: &[usize], cols: &[usize]| -> Vec<Vec<f64>> {
        rows.iter().map(|i| cols.iter().map(|j| m[*i][*j]).collect()).collect()
    };
    let outputs: Vec<usize> = (0..l.outputs.names.len()).collect();
    let mut vars = vec![
        MatVar::new("Aac", MatValue::from_rows(&sub(&l.a, &si, &si), 12)),
        MatVar::new("Bac", MatValue::from_rows(&sub(&l.b, &si, &ui), ui.len())),
        MatVar::new("Cac", MatValue::from_rows(&sub(&l.c, &outputs, &si), 12)),
        MatVar::new("Dac", MatValue::from_rows(&sub(&l.d, &outputs, &ui), ui.len())),
        MatVar::new("Aac_s", MatValue::from_rows(&sub(&l.a, &ri, &ri), ri.len())),
        MatVar::new("Bac_s", MatValue::from_rows(&sub(&l.b, &ri, &ui), ui.len())),
    ];
    if !l.outputs.names.is_empty() {
        vars.push(MatVar::new("output_names", MatValue::Text(l.outputs.names.clone())));
    }
    vars.extend(point_vars(&l.states, &l.inputs, &l.xdot0, &file)?);
    mat::write(path, &vars, Level::V4)
}

/// Reads an FDC `.lin` file as a linear model of the Beaver, in the project's state order.
/// The caller verifies it (`LinearModelFile::verify`).
pub fn read_lin(path: &Path) -> Result<LinearModelFile, String> {
    let file = path.display().to_string();
    let vars = mat::read(path)?;
    let a = matrix(&vars, "Aac", &file)?;
    let b = matrix(&vars, "Bac", &file)?;
    if a.len() != 12 || a.iter().any(|r| r.len() != 12) {
        return Err(format!("{file}: `Aac` must be 12×12 (FDC's Beaver states)"));
    }
    let k = b.first().map(Vec::len).unwrap_or(0);
    if b.len() != 12 || !(k == 6 || k == 12) {
        return Err(format!(
            "{file}: `Bac` must be 12×6 ([uaero; uprop]) or 12×12 (with the six wind inputs), it is {}×{k}",
            b.len()
        ));
    }
    let (c, d) = if vars.iter().any(|v| v.name == "Cac") {
        (matrix(&vars, "Cac", &file)?, matrix(&vars, "Dac", &file)?)
    } else {
        (vec![], vec![])
    };
    let q = c.len();
    if c.iter().any(|r| r.len() != 12) || d.len() != q || d.iter().any(|r| r.len() != k) {
        return Err(format!("{file}: `Cac` must be q×12 and `Dac` q×{k}, with the same q"));
    }
    let output_names = if vars.iter().any(|v| v.name == "output_names") {
        strings(&vars, "output_names", &file)?
    } else {
        (1..=q).map(|i| format!("y{i}")).collect()
    };
    if output_names.len() != q {
        return Err(format!(
            "{file}: `output_names` has {} names for {q} outputs",
            output_names.len()
        ));
    }
    let output_units: Vec<String> = output_names
        .iter()
        .map(|n| dasmat_core::outputs::find(n).map_or("-", |s| s.unit).to_string())
        .collect();
    // The project's state order, from FDC's by name (the identity today).
    let project: Vec<&str> = FDC_STATES.to_vec();
    let order = positions(&project, &FDC_STATES, "state", "FDC")?;
    let opt = |name: &str, n: usize| -> Result<Vec<f64>, String> {
        if vars.iter().any(|v| v.name == name) {
            sized(vector(&vars, name, &file)?, n, name, &file)
        } else {
            Ok(vec![0.0; n])
        }
    };
    let (xinco, uaero, uprop, xdot) = (
        opt("xinco", 12)?,
        opt("uaero0", 4)?,
        opt("uprop0", 2)?,
        opt("xdot0", 12)?,
    );
    let mut input_names: Vec<String> = fdc_inputs().iter().map(|s| s.to_string()).collect();
    let mut input_units: Vec<String> = FDC_INPUT_UNITS.iter().map(|s| s.to_string()).collect();
    let mut u0: Vec<f64> = uaero.iter().chain(&uprop).copied().collect();
    if k == 12 {
        input_names.extend(WIND_INPUT_NAMES.iter().map(|s| s.to_string()));
        input_units.extend(WIND_INPUT_UNITS.iter().map(|s| s.to_string()));
        u0.extend([0.0; 6]);
    }
    let perm = |v: &[f64]| order.iter().map(|i| v[*i]).collect::<Vec<f64>>();
    Ok(LinearModelFile {
        format: super::linear_model::FORMAT.into(),
        version: super::linear_model::VERSION,
        aircraft: "beaver".into(),
        states: Named {
            names: project.iter().map(|s| s.to_string()).collect(),
            units: FDC_STATE_UNITS.iter().map(|s| s.to_string()).collect(),
            values: perm(&xinco),
        },
        inputs: Named {
            names: input_names,
            units: input_units,
            values: u0,
        },
        outputs: Named {
            names: output_names,
            units: output_units,
            values: vec![0.0; q],
        },
        xdot0: perm(&xdot),
        a: order.iter().map(|i| perm(&a[*i])).collect(),
        b: order.iter().map(|i| b[*i].clone()).collect(),
        c: c.iter().map(|r| perm(r)).collect(),
        d,
        modes: vec![],
        envelope: None,
    })
}

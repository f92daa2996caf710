//! The project's files as MAT-file variables, so that MATLAB's `load` gives a user the names
//! they expect (`docs/file-formats.md`, *MAT-files*):
//!
//! - an operating point: `x0`, `u0`, `xdot0` (columns), `state_names`, `state_units`,
//!   `input_names`, `input_units`, `aircraft`, `condition`, `gamma` (rad), `turn_rate` (rad/s),
//!   `max_residual`, `iterations`;
//! - a linear model: `A`, `B`, `C`, `D`, `x0`, `u0`, `y0`, `xdot0`, `state_names`,
//!   `state_units`, `input_names`, `input_units`, `output_names`, `output_units`, `aircraft`;
//! - a simulation result NAME: the matrix `NAME` (one row per sample, time first, then the
//!   recorded signals), `NAME_names` and `NAME_units` (`t` and `s` first).
//!
//! Every file also holds `dasmat_format` (the JSON format's name) and `dasmat_version`. Names
//! are cell arrays of strings in level 5 and character matrices in level 4. A prefix (`cruise_`)
//! puts several of them in one file (a script's `save_mat`).

use crate::fileio::mat::{find, MatValue, MatVar};
use crate::files::linear_model::LinearModelFile;
use crate::files::operating_point::{Named, OperatingPoint};
use crate::sim::record::Recording;

fn named(prefix: &str, what: &str, n: &Named, values: &str) -> Vec<MatVar> {
    vec![
        MatVar::new(&format!("{prefix}{values}"), MatValue::column(&n.values)),
        MatVar::new(&format!("{prefix}{what}_names"), MatValue::strings(&n.names)),
        MatVar::new(&format!("{prefix}{what}_units"), MatValue::strings(&n.units)),
    ]
}

fn marker(prefix: &str, format: &str, version: u32) -> Vec<MatVar> {
    vec![
        MatVar::new(&format!("{prefix}dasmat_format"), MatValue::text(format)),
        MatVar::new(&format!("{prefix}dasmat_version"), MatValue::scalar(f64::from(version))),
    ]
}

/// The variables of an operating point, their names led by `prefix`.
pub fn operating_point_vars(op: &OperatingPoint, prefix: &str) -> Vec<MatVar> {
    let mut v = marker(prefix, &op.format, op.version);
    v.push(MatVar::new(&format!("{prefix}aircraft"), MatValue::text(&op.aircraft)));
    v.push(MatVar::new(
        &format!("{prefix}condition"),
        MatValue::text(&op.condition),
    ));
    v.extend(named(prefix, "state", &op.states, "x0"));
    v.extend(named(prefix, "input", &op.inputs, "u0"));
    v.push(MatVar::new(
        &format!("{prefix}xdot0"),
        MatValue::column(&op.derivatives),
    ));
    for (name, x) in [
        ("gamma", op.gamma),
        ("turn_rate", op.turn_rate),
        ("max_residual", op.max_residual),
        ("iterations", op.iterations as f64),
    ] {
        v.push(MatVar::new(&format!("{prefix}{name}"), MatValue::scalar(x)));
    }
    v
}

/// The variables of a linear model, their names led by `prefix`.
pub fn linear_model_vars(l: &LinearModelFile, prefix: &str) -> Vec<MatVar> {
    let mut v = marker(prefix, &l.format, l.version);
    v.push(MatVar::new(&format!("{prefix}aircraft"), MatValue::text(&l.aircraft)));
    let (n, m) = (l.states.names.len(), l.inputs.names.len());
    for (name, mat, cols) in [("A", &l.a, n), ("B", &l.b, m), ("C", &l.c, n), ("D", &l.d, m)] {
        v.push(MatVar::new(&format!("{prefix}{name}"), MatValue::from_rows(mat, cols)));
    }
    v.extend(named(prefix, "state", &l.states, "x0"));
    v.extend(named(prefix, "input", &l.inputs, "u0"));
    v.extend(named(prefix, "output", &l.outputs, "y0"));
    v.push(MatVar::new(&format!("{prefix}xdot0"), MatValue::column(&l.xdot0)));
    v
}

/// The variables of a simulation result called `name`: the matrix (time first), its column
/// names and units.
pub fn recording_vars(r: &Recording, name: &str) -> Result<Vec<MatVar>, String> {
    r.in_memory()?;
    let cols = r.data.len() + 1;
    let rows = r.time.len();
    let mut data = Vec::with_capacity(rows * cols);
    data.extend_from_slice(&r.time);
    for c in &r.data {
        data.extend_from_slice(c);
    }
    let names: Vec<String> = std::iter::once("t".to_string())
        .chain(r.names.iter().cloned())
        .collect();
    let units: Vec<String> = std::iter::once("s".to_string())
        .chain(r.units.iter().cloned())
        .collect();
    Ok(vec![
        MatVar::new(name, MatValue::Numeric { rows, cols, data }),
        MatVar::new(&format!("{name}_names"), MatValue::strings(&names)),
        MatVar::new(&format!("{name}_units"), MatValue::strings(&units)),
    ])
}

/// A vector variable.
pub fn vector(vars: &[MatVar], name: &str, file: &str) -> Result<Vec<f64>, String> {
    let v = find(vars, name, file)?;
    v.vector()
        .map(<[f64]>::to_vec)
        .ok_or_else(|| format!("{file}: `{name}` must be a vector, it is a {}", v.describe()))
}

/// A scalar variable, or `default` when absent.
pub fn scalar_or(vars: &[MatVar], name: &str, default: f64, file: &str) -> Result<f64, String> {
    if !vars.iter().any(|v| v.name == name) {
        return Ok(default);
    }
    match vector(vars, name, file)?.as_slice() {
        [x] => Ok(*x),
        other => Err(format!("{file}: `{name}` must be one number, it has {}", other.len())),
    }
}

/// A list of strings (cell array or character matrix).
pub fn strings(vars: &[MatVar], name: &str, file: &str) -> Result<Vec<String>, String> {
    let v = find(vars, name, file)?;
    v.string_list().ok_or_else(|| {
        format!(
            "{file}: `{name}` must be a cell array of strings or a char matrix, it is a {}",
            v.describe()
        )
    })
}

/// A string variable, or `default` when absent.
pub fn text_or(vars: &[MatVar], name: &str, default: &str, file: &str) -> Result<String, String> {
    if !vars.iter().any(|v| v.name == name) {
        return Ok(default.to_string());
    }
    Ok(strings(vars, name, file)?.join(" "))
}

/// A matrix variable as rows.
pub fn matrix(vars: &[MatVar], name: &str, file: &str) -> Result<Vec<Vec<f64>>, String> {
    let v = find(vars, name, file)?;
    v.rows()
        .ok_or_else(|| format!("{file}: `{name}` must be a numeric matrix, it is a {}", v.describe()))
}

/// Values, names and units; the units may be left out (empty: the reader fills them in where
/// it knows them, an operating point from its aircraft).
fn read_named(vars: &[MatVar], prefix: &str, what: &str, values: &str, file: &str) -> Result<Named, String> {
    let units = format!("{prefix}{what}_units");
    Ok(Named {
        values: vector(vars, &format!("{prefix}{values}"), file)?,
        names: strings(vars, &format!("{prefix}{what}_names"), file)?,
        units: if vars.iter().any(|v| v.name == units) {
            strings(vars, &units, file)?
        } else {
            vec![]
        },
    })
}

fn check_marker(vars: &[MatVar], prefix: &str, format: &str, file: &str) -> Result<(), String> {
    let f = text_or(vars, &format!("{prefix}dasmat_format"), format, file)?;
    if f != format {
        return Err(format!(
            "{file}: this MAT-file holds a `{f}`, but a `{format}` is needed here"
        ));
    }
    Ok(())
}

/// An operating point from a MAT-file's variables (as [`operating_point_vars`] writes them;
/// without `dasmat_format`, as a MATLAB user may write them). The caller checks it against the
/// aircraft (`OperatingPoint::verify`).
pub fn operating_point_from(vars: &[MatVar], file: &str) -> Result<OperatingPoint, String> {
    use crate::files::operating_point::{FORMAT, VERSION};
    check_marker(vars, "", FORMAT, file)?;
    let states = read_named(vars, "", "state", "x0", file)?;
    let n = states.values.len();
    Ok(OperatingPoint {
        format: FORMAT.into(),
        version: VERSION,
        aircraft: text_or(vars, "aircraft", "beaver", file)?,
        aircraft_file: None,
        condition: text_or(vars, "condition", &format!("read from {file}"), file)?,
        inputs: read_named(vars, "", "input", "u0", file)?,
        derivatives: vec![0.0; n],
        max_residual: scalar_or(vars, "max_residual", 0.0, file)?,
        iterations: scalar_or(vars, "iterations", 0.0, file)?.max(0.0) as usize,
        gamma: scalar_or(vars, "gamma", 0.0, file)?,
        turn_rate: scalar_or(vars, "turn_rate", 0.0, file)?,
        states,
    })
}

/// A linear model from a MAT-file's variables (as [`linear_model_vars`] writes them). The
/// caller checks the shapes (`LinearModelFile::verify`).
pub fn linear_model_from(vars: &[MatVar], file: &str) -> Result<LinearModelFile, String> {
    use crate::files::linear_model::{FORMAT, VERSION};
    check_marker(vars, "", FORMAT, file)?;
    // Units left out: the catalogue's for catalogue names (outputs, and the states, which are
    // catalogue signals too), else "-".
    let units = |mut n: Named| {
        if n.units.is_empty() {
            n.units = n
                .names
                .iter()
                .map(|s| dasmat_core::outputs::find(s).map_or("-", |i| i.unit).to_string())
                .collect();
        }
        n
    };
    Ok(LinearModelFile {
        format: FORMAT.into(),
        version: VERSION,
        aircraft: text_or(vars, "aircraft", "beaver", file)?,
        states: units(read_named(vars, "", "state", "x0", file)?),
        inputs: units(read_named(vars, "", "input", "u0", file)?),
        outputs: units(read_named(vars, "", "output", "y0", file)?),
        xdot0: vector(vars, "xdot0", file)?,
        a: matrix(vars, "A", file)?,
        b: matrix(vars, "B", file)?,
        c: matrix(vars, "C", file)?,
        d: matrix(vars, "D", file)?,
        modes: vec![],
        envelope: None,
    })
}

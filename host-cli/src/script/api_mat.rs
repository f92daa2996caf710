//! MAT-files in scripts: `save_mat(file, value[, #{ level }])`, `load_mat(file)`. Operating
//! points and linear models saved with `save_mat` are read back by `load_operating_point` and
//! `load_linear_model` (which also read FDC's `.tri` and `.lin` files).

use super::api_aircraft::{LinModel, OpPoint};
use super::convert::{fail, lift, only_keys, R};
use super::sim_handle::ResultsH;
use super::Context;
use crate::fileio::mat::{self, Level, MatValue, MatVar};
use crate::files::mat_layout as layout;
use crate::files::operating_point::OperatingPoint;
use rhai::{Array, Dynamic, Engine, Map};
use std::sync::Arc;

/// The file form of a script's operating point, with its current values (`op.set` included).
fn op_file(op: &OpPoint) -> OperatingPoint {
    let mut f = op.file.clone();
    f.states.values = op.x.clone();
    f.inputs.values = op.u.clone();
    f
}

/// A plain value as a MAT value: a number, an array of numbers (a column), an array of
/// arrays of numbers (a matrix, one array per row), a string, an array of strings (a cell).
fn plain(v: &Dynamic, what: &str) -> R<MatValue> {
    if let Ok(x) = v.as_float() {
        return Ok(MatValue::scalar(x));
    }
    if let Ok(x) = v.as_int() {
        return Ok(MatValue::scalar(x as f64));
    }
    if let Some(s) = v.read_lock::<rhai::ImmutableString>() {
        return Ok(MatValue::text(s.as_str()));
    }
    if let Some(a) = v.read_lock::<Array>() {
        if a.iter().all(|e| e.is_string()) && !a.is_empty() {
            let s: Vec<String> = a.iter().map(|e| e.to_string()).collect();
            return Ok(MatValue::strings(&s));
        }
        if a.iter().all(|e| e.is_array()) && !a.is_empty() {
            let rows = a
                .iter()
                .enumerate()
                .map(|(i, r)| super::convert::numbers(r, &format!("{what}[{i}]")))
                .collect::<R<Vec<Vec<f64>>>>()?;
            let cols = rows[0].len();
            if rows.iter().any(|r| r.len() != cols) {
                return fail(format!(
                    "save_mat: {what}: every row of a matrix must have {cols} numbers"
                ));
            }
            return Ok(MatValue::from_rows(&rows, cols));
        }
        return Ok(MatValue::column(&super::convert::numbers(v, what)?));
    }
    fail(format!(
        "save_mat: {what} is a {}: give an operating point, a linear model, results, a number, an array of numbers (or of rows), a string or an array of strings",
        v.type_name()
    ))
}

/// The variables of one value saved under `name` (`""` for a whole file of its own).
fn vars_of(name: &str, v: &Dynamic) -> R<Vec<MatVar>> {
    let prefix = if name.is_empty() {
        String::new()
    } else {
        format!("{name}_")
    };
    if let Some(op) = v.read_lock::<OpPoint>() {
        return Ok(layout::operating_point_vars(&op_file(&op), &prefix));
    }
    if let Some(l) = v.read_lock::<LinModel>() {
        return Ok(layout::linear_model_vars(&l.0, &prefix));
    }
    if let Some(r) = v.read_lock::<ResultsH>() {
        return lift(layout::recording_vars(&r.0, if name.is_empty() { "run" } else { name }));
    }
    if name.is_empty() {
        return fail("save_mat: give an operating point, a linear model, results, or a map of named values, e.g. save_mat(\"f.mat\", #{ cruise: op, k: 1.5 })");
    }
    Ok(vec![MatVar::new(name, plain(v, name)?)])
}

fn save(ctx: &Context, file: &str, value: &Dynamic, level: Level) -> R<()> {
    if crate::fileio::extension(std::path::Path::new(file)) != "mat" {
        return fail(format!("save_mat: the file must end in .mat, got `{file}`"));
    }
    let vars = if let Some(m) = value.read_lock::<Map>() {
        let mut all = vec![];
        for (k, v) in m.iter() {
            lift(mat::check_name(k).map_err(|e| format!("save_mat: {e}")))?;
            all.extend(vars_of(k, v)?);
        }
        all
    } else {
        vars_of("", value)?
    };
    lift(ctx.write_file(file, |p| mat::write(p, &vars, level)))
}

/// A MAT value as a script value: a scalar as a number, a vector as an array, a matrix as an
/// array of rows, a one-row char as a string, strings as an array of strings.
/// About what a value takes as script values ([`to_dynamic`]): 16 bytes a `Dynamic`, an array's
/// header and allocation for each row, a string's for each line.
fn script_bytes(v: &MatValue) -> usize {
    match v {
        MatValue::Numeric { rows, cols, .. } => (rows * cols) * 16 + (rows + 1) * 48,
        MatValue::Text(t) => t.iter().map(|s| s.len() + 64).sum(),
        MatValue::Cell { items, .. } => items.iter().map(|i| script_bytes(i) + 16).sum(),
    }
}

fn to_dynamic(v: &MatValue) -> Dynamic {
    match v {
        MatValue::Numeric { rows, cols, data } if *rows == 1 && *cols == 1 => Dynamic::from(data[0]),
        MatValue::Numeric { rows, cols, data } if *rows == 1 || *cols == 1 => {
            Dynamic::from_array(data.iter().map(|x| Dynamic::from(*x)).collect())
        }
        n @ MatValue::Numeric { .. } => Dynamic::from_array(
            n.rows()
                .unwrap_or_default()
                .iter()
                .map(|r| Dynamic::from_array(r.iter().map(|x| Dynamic::from(*x)).collect()))
                .collect(),
        ),
        MatValue::Text(t) if t.len() == 1 => Dynamic::from(t[0].clone()),
        MatValue::Text(t) => Dynamic::from_array(t.iter().map(|s| Dynamic::from(s.clone())).collect()),
        MatValue::Cell { items, .. } => Dynamic::from_array(items.iter().map(to_dynamic).collect()),
    }
}

/// Registers `save_mat` and `load_mat`.
pub fn register(e: &mut Engine, ctx: Arc<Context>) {
    let c = ctx.clone();
    e.register_fn("save_mat", move |file: &str, value: Dynamic| -> R<()> {
        save(&c, file, &value, Level::V5Compressed)
    });
    let c = ctx.clone();
    e.register_fn("save_mat", move |file: &str, value: Dynamic, options: Map| -> R<()> {
        only_keys(&options, &["level"], "save_mat options")?;
        let level = match options.get("level") {
            None => Level::V5Compressed,
            Some(l) => lift(Level::parse(&l.to_string()).map_err(|e| format!("save_mat: {e}")))?,
        };
        save(&c, file, &value, level)
    });
    let c = ctx;
    e.register_fn("load_mat", move |file: &str| -> R<Map> {
        let path = lift(c.input_path(file))?;
        let vars = lift(mat::read(&path))?;
        // Checked before the values are made: one call could otherwise take far more than
        // the budget, which is checked between operations.
        let need: usize = vars.iter().map(|v| script_bytes(&v.value) + v.name.len() + 64).sum();
        if let Some(left) = crate::memory::left().filter(|l| need > *l) {
            return fail(format!(
                "load_mat: the variables of {file} would take about {} MB as script values, more than the {} MB left of the script's memory budget (--max-memory-mb)",
                need >> 20,
                left >> 20
            ));
        }
        Ok(vars
            .iter()
            .map(|v| (v.name.as_str().into(), to_dynamic(&v.value)))
            .collect())
    });
}

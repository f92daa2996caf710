//! Files and plots in scripts: `plot`, `write_csv`, `write_json`, `load_operating_point`,
//! `load_linear_model`, `table_csv`, `out_dir`.

use super::api_aircraft::{AircraftH, LinModel, OpPoint};
use super::convert::{fail, field, lift, num_or, only_keys, str_opt, strings, R};
use super::sim_handle::ResultsH;
use super::Context;
use crate::dispatch;
use crate::files::linear_model::LinearModelFile;
use crate::files::operating_point::OperatingPoint;
use crate::model::Model;
use crate::plot::{plot, DisplayUnit, Panel, PlotSpec};
use crate::sim::record::write_text;
use crate::sim::signal::HostSignal;
use rhai::{Array, Dynamic, Engine, Map};
use std::sync::Arc;

fn panels(v: &Dynamic) -> R<Vec<Panel>> {
    let a = v
        .read_lock::<Array>()
        .ok_or("plot: panels must be an array, e.g. [[\"alpha\", \"theta\"], [\"H\"]]")?;
    a.iter()
        .enumerate()
        .map(|(i, p)| {
            if let Some(m) = p.read_lock::<Map>() {
                only_keys(&m, &["signals", "label", "unit"], "plot panel")?;
                let signals = strings(
                    field(&m, "signals").ok_or("plot: a panel map needs `signals`")?,
                    &format!("panels[{i}].signals"),
                )?;
                return Ok(Panel {
                    signals,
                    label: str_opt(&m, "label", "plot panel")?,
                    unit: str_opt(&m, "unit", "plot panel")?
                        .map(|u| DisplayUnit::parse(&u))
                        .transpose()?,
                });
            }
            Ok(Panel {
                signals: strings(p, &format!("panels[{i}]"))?,
                label: None,
                unit: None,
            })
        })
        .collect()
}

/// Registers the file API.
pub fn register(e: &mut Engine, ctx: Arc<Context>) {
    let c = ctx.clone();
    e.register_fn("plot", move |r: ResultsH, m: Map| -> R<()> {
        only_keys(&m, &["file", "title", "panels", "width", "height", "unit"], "plot")?;
        let file = str_opt(&m, "file", "plot")?.ok_or("plot: give the file, e.g. file: \"response.png\" (or .svg)")?;
        let spec = PlotSpec {
            title: str_opt(&m, "title", "plot")?.unwrap_or_default(),
            panels: panels(field(&m, "panels").ok_or("plot: give the panels, e.g. panels: [[\"alpha\"], [\"H\"]]")?)?,
            size: (
                num_or(&m, "width", 1000.0, "plot")? as u32,
                num_or(&m, "height", 260.0 * 3.0, "plot")? as u32,
            ),
            unit: match str_opt(&m, "unit", "plot")? {
                Some(u) => DisplayUnit::parse(&u)?,
                None => DisplayUnit::Native,
            },
        };
        lift(c.write_file(&file, |p| plot(&r.0, &spec, p)))
    });
    let c = ctx.clone();
    e.register_fn("write_csv", move |file: &str, columns: Map| -> R<()> {
        let names: Vec<String> = columns.keys().map(|k| k.to_string()).collect();
        let cols = names
            .iter()
            .map(|n| super::convert::numbers(&columns[n.as_str()], &format!("write_csv: column {n}")))
            .collect::<R<Vec<_>>>()?;
        let len = cols.first().map(|c| c.len()).unwrap_or(0);
        if cols.iter().any(|c| c.len() != len) {
            return fail("write_csv: all columns must have the same length");
        }
        let mut s = crate::fileio::csv_table::line(&names) + "\n";
        for k in 0..len {
            s.push_str(&cols.iter().map(|c| format!("{:?}", c[k])).collect::<Vec<_>>().join(","));
            s.push('\n');
        }
        lift(c.write_file(file, |p| write_text(p, &s)))
    });
    let c = ctx.clone();
    e.register_fn("write_json", move |file: &str, value: Dynamic| -> R<()> {
        let text = serde_json::to_string_pretty(&value).map_err(|e| format!("write_json: {e}"))?;
        lift(c.write_file(file, |p| write_text(p, &(text + "\n"))))
    });
    let c = ctx.clone();
    e.register_fn("load_operating_point", move |a: AircraftH, file: &str| -> R<OpPoint> {
        let path = lift(c.input_path(file))?;
        dispatch!(&a.0, ac => {
            let ac = ac.as_ref();
            let op = lift(OperatingPoint::load(&path, ac))?;
            Ok(OpPoint {
                aircraft: ac.name().into(),
                states: op.states.names.clone(),
                controls: op.inputs.names.clone(),
                x: op.states.values.clone(),
                u: op.inputs.values.clone(),
                file: op,
            })
        })
    });
    let c = ctx.clone();
    e.register_fn("load_linear_model", move |file: &str| -> R<LinModel> {
        Ok(LinModel(Arc::new(lift(LinearModelFile::load(&lift(
            c.input_path(file),
        )?))?)))
    });
    let c = ctx.clone();
    e.register_fn(
        "table_csv",
        move |file: &str, tcol: &str, ucol: &str| -> R<HostSignal> {
            let path = lift(c.input_path(file))?;
            let (header, cols) = lift(crate::fileio::csv_table::read_columns(&path, file))?;
            let find = |n: &str| {
                header
                    .iter()
                    .position(|h| h == n || h.split(" [").next() == Some(n))
                    .ok_or_else(|| {
                        let all: Vec<&str> = header.iter().map(String::as_str).collect();
                        format!(
                            "{file}: no column `{n}`{}; the columns are: {}",
                            crate::names::suggest(n, &all),
                            all.join(", ")
                        )
                    })
            };
            let (it, iu) = (lift(find(tcol))?, lift(find(ucol))?);
            lift(HostSignal::table(cols[it].clone(), cols[iu].clone()).map_err(|m| format!("{file}: {m}")))
        },
    );
    let c = ctx;
    e.register_fn("out_dir", move || c.out_dir.display().to_string());
}

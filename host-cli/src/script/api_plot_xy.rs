//! `plot_xy(#{ file, title, x_label, y_label, equal, width, height, curves })`: curves of one
//! quantity against another (`crate::plot_xy`), e.g. a ground track with the beam.

use super::convert::{fail, field, lift, num_or, numbers, only_keys, str_opt, R};
use super::Context;
use crate::plot_xy::{plot_xy, Curve, XyPlot};
use rhai::{Array, Engine, Map};
use std::sync::Arc;

fn curves(m: &Map) -> R<Vec<Curve>> {
    let a = field(m, "curves")
        .and_then(|v| v.read_lock::<Array>().map(|a| a.clone()))
        .ok_or("plot_xy: give curves: [#{ x: [...], y: [...], label, dashed }]")?;
    a.iter()
        .enumerate()
        .map(|(i, c)| {
            let cm = c
                .read_lock::<Map>()
                .ok_or(format!("plot_xy: curves[{i}] must be a map"))?
                .clone();
            only_keys(&cm, &["x", "y", "label", "dashed"], "plot_xy curve")?;
            let get = |k: &str| -> R<Vec<f64>> {
                numbers(
                    field(&cm, k).ok_or(format!("plot_xy: curves[{i}] needs {k}"))?,
                    &format!("plot_xy: curves[{i}].{k}"),
                )
            };
            let dashed = match field(&cm, "dashed") {
                None => false,
                Some(d) => d
                    .as_bool()
                    .map_err(|_| format!("plot_xy: curves[{i}].dashed must be true or false"))?,
            };
            Ok(Curve {
                label: str_opt(&cm, "label", "plot_xy curve")?.unwrap_or_default(),
                x: get("x")?,
                y: get("y")?,
                dashed,
            })
        })
        .collect()
}

/// Registers `plot_xy`.
pub fn register(e: &mut Engine, ctx: Arc<Context>) {
    e.register_fn("plot_xy", move |m: Map| -> R<()> {
        let w = "plot_xy";
        only_keys(
            &m,
            &[
                "file", "title", "x_label", "y_label", "equal", "width", "height", "curves",
            ],
            w,
        )?;
        let file = str_opt(&m, "file", w)?.ok_or("plot_xy: give the file, e.g. file: \"track.png\" (or .svg)")?;
        let equal = match field(&m, "equal") {
            None => false,
            Some(d) => d
                .as_bool()
                .map_err(|_| "plot_xy: equal must be true or false".to_string())?,
        };
        let p = XyPlot {
            title: str_opt(&m, "title", w)?.unwrap_or_default(),
            x_label: str_opt(&m, "x_label", w)?.unwrap_or_default(),
            y_label: str_opt(&m, "y_label", w)?.unwrap_or_default(),
            curves: curves(&m)?,
            equal,
            size: (
                num_or(&m, "width", 1000.0, w)? as u32,
                num_or(&m, "height", 800.0, w)? as u32,
            ),
        };
        if p.curves.is_empty() {
            return fail("plot_xy: give at least one curve");
        }
        lift(ctx.write_file(&file, |path| plot_xy(&p, path)))
    });
}

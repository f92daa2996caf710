//! The page: the template (`page/template.html`, `page/style.css`, `page/app.js`, this
//! project's own code), the embedded libraries ([`super::libs`]), and the runs as JSON with
//! their samples in base64 ([`super::encode`]). One file, nothing fetched when it is opened.

use super::encode;
use super::input::Run;
use super::libs;
use crate::plot::decimate;
use dasmat_core::model::NavigationAids;
use serde_json::{json, Value};

const TEMPLATE: &str = include_str!("page/template.html");
const STYLE: &str = include_str!("page/style.css");
const APP: &str = include_str!("page/app.js");

/// Columns that mark an instrument-landing approach (the runway is then drawn).
pub const ILS_COLUMNS: [&str; 8] = [
    "loc_dev",
    "gs_dev",
    "loc_dev_dots",
    "gs_dev_dots",
    "loc_offset",
    "gs_offset",
    "gs_distance",
    "height_runway",
];

/// The signals plotted by default, where recorded.
const DEFAULT_SIGNALS: [&str; 8] = ["V", "alpha", "theta", "phi", "H", "deltae", "deltaa", "deltar"];

/// What the page shows.
#[derive(Clone, Debug)]
pub struct Options {
    /// The page's title.
    pub title: String,
    /// The plotted signals (empty: the default set).
    pub signals: Vec<String>,
    /// Draw the runway: `Some(true)` always, `Some(false)` never, `None` when a run has ILS
    /// columns.
    pub runway: Option<bool>,
    /// Buckets of the min–max decimation (about the drawn width in pixels).
    pub buckets: usize,
}

/// The plotted signals: the chosen ones, each checked against the first run's columns, or
/// the default set.
pub fn signals(first: &Run, chosen: &[String]) -> Result<Vec<String>, String> {
    if chosen.is_empty() {
        let mut s: Vec<String> = DEFAULT_SIGNALS
            .iter()
            .filter(|n| first.column(n).is_some())
            .map(|n| n.to_string())
            .collect();
        if s.is_empty() {
            s = first.names.iter().take(6).cloned().collect();
        }
        return Ok(s);
    }
    let names: Vec<&str> = first.names.iter().map(String::as_str).collect();
    for c in chosen {
        if first.column(c).is_none() {
            return Err(format!(
                "--signals: `{c}` is not a column of {}{}; its columns: {}",
                first.source,
                crate::names::suggest(c, &names),
                names.join(", ")
            ));
        }
    }
    Ok(chosen.to_vec())
}

/// The runway of the navigation aids (the core's defaults, as every run flies them, tuned):
/// from its threshold to the localizer at the far end, 45 m wide; null when none is tuned.
fn runway() -> Value {
    let nav = NavigationAids::<f64>::default();
    let Some(rw) = nav.tuned_ils.and_then(|i| nav.runways.get(i).copied().flatten()) else {
        return Value::Null;
    };
    let (t, l, g) = (rw.threshold, rw.localizer, rw.glideslope);
    let length = ((l.x - t.x).powi(2) + (l.y - t.y).powi(2)).sqrt();
    json!({
        "threshold": [t.x, t.y, t.z],
        "heading": rw.heading,
        "length": length,
        "width": 45.0,
        "glidepath": rw.glide_path,
        "localizer": [l.x, l.y, l.z],
        "glideslope": [g.x, g.y, g.z],
    })
}

fn run_json(r: &Run, signals: &[String], buckets: usize) -> Value {
    let traj: Vec<&[f64]> = ["xe", "ye", "H"].iter().filter_map(|n| r.column(n)).collect();
    let mut plots = serde_json::Map::new();
    for s in signals {
        if let Some(c) = r.column(s) {
            plots.insert(
                s.clone(),
                json!(encode::u32s(&decimate::indices(r.time.len(), &[c], buckets))),
            );
        }
    }
    json!({
        "label": r.label,
        "source": r.source,
        "info": r.info,
        "n": r.time.len(),
        "t": encode::f64s(&r.time),
        "names": r.names,
        "units": r.units,
        "data": r.data.iter().map(|c| encode::f64s(c)).collect::<Vec<_>>(),
        "draw": {
            "trajectory": encode::u32s(&decimate::indices(r.time.len(), &traj, buckets)),
            "plots": plots,
        },
    })
}

/// JSON safe inside a `<script>` element: every `<` (only ever inside a string) as `\u003c`.
fn script_json(v: &Value) -> String {
    v.to_string().replace('<', "\\u003c")
}

/// The page's HTML.
pub fn html(runs: &[Run], o: &Options) -> Result<String, String> {
    libs::require()?;
    let first = runs.first().ok_or("no run to view")?;
    let signals = signals(first, &o.signals)?;
    let ils = runs.iter().any(|r| ILS_COLUMNS.iter().any(|c| r.column(c).is_some()));
    let data = json!({
        "title": o.title,
        "generator": format!("dasmat {} view", env!("CARGO_PKG_VERSION")),
        "libraries": libs::versions(),
        "signals": signals,
        "runway": if o.runway.unwrap_or(ils) { runway() } else { Value::Null },
        "buckets": o.buckets,
        "runs": runs.iter().map(|r| run_json(r, &signals, o.buckets)).collect::<Vec<_>>(),
    });
    let lib_json = json!({
        "three_core": libs::THREE_CORE,
        "three_module": libs::THREE_MODULE,
        "uplot": libs::UPLOT,
    });
    let mut out = String::with_capacity(TEMPLATE.len() + lib_json.to_string().len() + 64);
    // The template is cut at its markers, so nothing inserted is searched for markers again.
    let mut rest = TEMPLATE;
    for (marker, insert) in [
        ("{{TITLE}}", html_text(&o.title)),
        ("{{UPLOT_CSS}}", libs::UPLOT_CSS.replace("</", "<\\/")),
        ("{{STYLE}}", STYLE.to_string()),
        ("{{LIBS}}", script_json(&lib_json)),
        ("{{DATA}}", script_json(&data)),
        ("{{APP}}", APP.replace("</script", "<\\/script")),
    ] {
        let (before, after) = rest
            .split_once(marker)
            .ok_or_else(|| format!("internal: the page template lacks {marker}"))?;
        out.push_str(before);
        out.push_str(&insert);
        rest = after;
    }
    out.push_str(rest);
    Ok(out)
}

fn html_text(s: &str) -> String {
    s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
}

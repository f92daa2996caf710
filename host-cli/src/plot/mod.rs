//! Time-response plots: several panels over time, labelled axes with units, legends; PNG or
//! SVG. The font (DejaVu Sans) is compiled in, so plots render on a machine without fonts.

pub mod decimate;

use crate::sim::record::Recording;
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::Path;
use std::sync::Once;

/// One panel: the signals drawn in it and an optional y-axis label.
#[derive(Clone, Debug, PartialEq)]
pub struct Panel {
    /// Recorded column names.
    pub signals: Vec<String>,
    /// Label of the y axis (default: the names and units).
    pub label: Option<String>,
    /// Display unit (`unit: "deg"` in a script): angles in rad, rates in rad/s and rad/s² are
    /// drawn in deg, deg/s, deg/s²; other signals in their own unit. None: the plot's unit.
    pub unit: Option<DisplayUnit>,
}

/// The unit a panel draws its angles in.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DisplayUnit {
    /// The signals' own units (SI, rad).
    Native,
    /// Angles and angular rates in degrees.
    Degrees,
}

impl DisplayUnit {
    /// Parses `"deg"` or `"rad"` (the signals' own units).
    pub fn parse(s: &str) -> Result<Self, String> {
        match s {
            "deg" => Ok(Self::Degrees),
            "rad" | "si" => Ok(Self::Native),
            o => Err(format!(
                "plot: unit `{o}`: give \"deg\" (angles in degrees) or \"rad\" (the signals' own units)"
            )),
        }
    }
    /// The scale factor and the unit shown for a signal of unit `unit`: deg for rad, deg/s for
    /// rad/s, deg/s^2 for rad/s^2; 1 and the unit itself otherwise.
    pub fn convert(self, unit: &str) -> (f64, String) {
        match (self, unit.strip_prefix("rad")) {
            (Self::Degrees, Some(rest)) if rest.is_empty() || rest.starts_with('/') => {
                (180.0 / std::f64::consts::PI, format!("deg{rest}"))
            }
            _ => (1.0, unit.to_string()),
        }
    }
}

/// A figure.
#[derive(Clone, Debug, PartialEq)]
pub struct PlotSpec {
    /// Title above the first panel.
    pub title: String,
    /// Panels, top to bottom.
    pub panels: Vec<Panel>,
    /// Size in pixels.
    pub size: (u32, u32),
    /// The display unit of panels that give none.
    pub unit: DisplayUnit,
}

static FONT: Once = Once::new();

/// Registers the bundled font (once per process), for the other plot kinds too.
pub fn register_font_once() {
    register_font();
}

fn register_font() {
    FONT.call_once(|| {
        // The bundled font is valid; a failure would only leave text unrendered.
        let _ = plotters::style::register_font("sans-serif", FontStyle::Normal, dejavu::sans::regular());
    });
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
];

/// Draws `spec` from `rec` into `path` (`.png` or `.svg`).
pub fn plot(rec: &Recording, spec: &PlotSpec, path: &Path) -> Result<(), String> {
    register_font();
    if spec.panels.is_empty() {
        return Err("plot: give at least one panel".into());
    }
    for p in &spec.panels {
        if p.signals.is_empty() {
            return Err("plot: a panel needs at least one signal".into());
        }
        for s in &p.signals {
            rec.get(s).map_err(|e| format!("plot: {e}"))?;
        }
    }
    if rec.len() < 2 {
        return Err("plot: the results hold fewer than two samples".into());
    }
    let (w, h) = spec.size;
    if !(200..=10_000).contains(&w) || !(200..=10_000).contains(&h) {
        return Err(format!(
            "plot: the size must be 200 to 10000 pixels each way, got {w}×{h}"
        ));
    }
    if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        std::fs::create_dir_all(dir).map_err(|e| {
            format!(
                "cannot write {}: cannot create the folder {}: {e}",
                path.display(),
                dir.display()
            )
        })?;
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    // Drawn into a temporary file beside the plot (same extension: the backend picks the
    // format by it), flushed, then renamed over it: an older plot stays whole until the new one
    // is complete.
    if !matches!(ext.as_str(), "png" | "svg") {
        return Err(format!("plot: the file must end in .png or .svg: {}", path.display()));
    }
    // Drawn into a temporary file beside the plot (same extension: the backend picks the
    // format by it), then put in place: an older plot stays whole until the new one is complete.
    crate::fileio::write_by_path(path, |tmp| {
        match ext.as_str() {
            "png" => draw(BitMapBackend::new(tmp, (w, h)).into_drawing_area(), rec, spec),
            _ => draw(SVGBackend::new(tmp, (w, h)).into_drawing_area(), rec, spec),
        }
        .map_err(|e| format!("plot {}: {e}", path.display()))
    })
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, Shift>, rec: &Recording, spec: &PlotSpec) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    root.fill(&WHITE).map_err(err)?;
    let (t0, t1) = (rec.time[0], *rec.time.last().unwrap_or(&1.0));
    let t1 = if t1 > t0 { t1 } else { t0 + 1.0 };
    let areas = root.split_evenly((spec.panels.len(), 1));
    for (k, (area, panel)) in areas.iter().zip(&spec.panels).enumerate() {
        let shown = panel.unit.unwrap_or(spec.unit);
        // Each series: its recorded column (borrowed, not copied), its display scale and unit.
        let series: Vec<(&str, &[f64], f64, String)> = panel
            .signals
            .iter()
            .map(|s| {
                let unit = if s == "t" {
                    "s"
                } else {
                    rec.column(s).map(|c| rec.units[c].as_str()).unwrap_or("")
                };
                let (k, unit) = shown.convert(unit);
                (s.as_str(), rec.get(s).unwrap_or(&[]), k, unit)
            })
            .collect();
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for (_, v, k, _) in &series {
            for x in v.iter().map(|x| x * k).filter(|x| x.is_finite()) {
                lo = lo.min(x);
                hi = hi.max(x);
            }
        }
        if !lo.is_finite() {
            (lo, hi) = (-1.0, 1.0);
        }
        let pad = if hi > lo {
            0.08 * (hi - lo)
        } else {
            0.5 * lo.abs().max(1e-3)
        };
        let (lo, hi) = (lo - pad, hi + pad);
        let units: Vec<&str> = series.iter().map(|s| s.3.as_str()).collect();
        let label = panel.label.clone().unwrap_or_else(|| {
            if units.iter().all(|u| *u == units[0]) {
                format!("{} [{}]", panel.signals.join(", "), units[0])
            } else {
                series
                    .iter()
                    .map(|(n, _, _, u)| format!("{n} [{u}]"))
                    .collect::<Vec<_>>()
                    .join(", ")
            }
        });
        let mut builder = ChartBuilder::on(area);
        builder
            .margin(8)
            .margin_right(24)
            .x_label_area_size(34)
            .y_label_area_size(70);
        if k == 0 && !spec.title.is_empty() {
            builder.caption(&spec.title, ("sans-serif", 20));
        }
        let mut chart = builder.build_cartesian_2d(t0..t1, lo..hi).map_err(err)?;
        chart
            .configure_mesh()
            .x_desc("t [s]")
            .y_desc(label)
            .label_style(("sans-serif", 13))
            .axis_desc_style(("sans-serif", 14))
            .light_line_style(RGBColor(235, 235, 235))
            .draw()
            .map_err(err)?;
        // The samples drawn: per pixel column its first, last, smallest and largest (a long
        // run draws what a short one does, every peak kept), not a copy of the column.
        let width = area.dim_in_pixel().0 as usize;
        for (i, (name, v, k, _)) in series.iter().enumerate() {
            let color = COLORS[i % COLORS.len()];
            let n = v.len().min(rec.time.len());
            let drawn = decimate::indices(n, &[&v[..n]], width.max(1));
            chart
                .draw_series(LineSeries::new(
                    drawn
                        .iter()
                        .map(|&j| (rec.time[j as usize], v[j as usize] * k))
                        .filter(|p| p.1.is_finite()),
                    color.stroke_width(2),
                ))
                .map_err(err)?
                .label(*name)
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 18, y)], color.stroke_width(2)));
        }
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font(("sans-serif", 13))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(err)?;
    }
    root.present().map_err(err)?;
    Ok(())
}

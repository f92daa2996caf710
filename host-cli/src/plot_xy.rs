//! X–Y plots: curves of one quantity against another (a ground track, north against east; a
//! vertical profile, height against distance), with equal scales on request. Written as every
//! plot is: into a temporary file beside it, flushed, renamed over it.

use plotters::prelude::*;
use std::path::Path;

/// One curve.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    /// Legend text.
    pub label: String,
    /// Abscissae.
    pub x: Vec<f64>,
    /// Ordinates.
    pub y: Vec<f64>,
    /// Drawn dashed (a reference: a beam's centre line or edge).
    pub dashed: bool,
}

/// An x–y plot.
#[derive(Clone, Debug, PartialEq)]
pub struct XyPlot {
    /// Title.
    pub title: String,
    /// Axis labels (with units).
    pub x_label: String,
    /// Axis labels (with units).
    pub y_label: String,
    /// The curves.
    pub curves: Vec<Curve>,
    /// Same scale on both axes (a map).
    pub equal: bool,
    /// Size in pixels.
    pub size: (u32, u32),
}

const COLORS: [RGBColor; 6] = [
    RGBColor(31, 119, 180),
    RGBColor(214, 39, 40),
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(90, 90, 90),
];

fn range(curves: &[Curve], f: impl Fn(&Curve) -> &[f64]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in curves.iter().flat_map(|c| f(c).iter()).filter(|v| v.is_finite()) {
        lo = lo.min(*v);
        hi = hi.max(*v);
    }
    if !lo.is_finite() {
        return (-1.0, 1.0);
    }
    let pad = if hi > lo { 0.05 * (hi - lo) } else { 1.0 };
    (lo - pad, hi + pad)
}

/// Draws `p` into `path` (`.png` or `.svg`).
pub fn plot_xy(p: &XyPlot, path: &Path) -> Result<(), String> {
    if p.curves.is_empty() || p.curves.iter().any(|c| c.x.len() != c.y.len() || c.x.len() < 2) {
        return Err("plot_xy: give curves with x and y of the same length, two points at least".into());
    }
    let (w, h) = p.size;
    if !(200..=10_000).contains(&w) || !(200..=10_000).contains(&h) {
        return Err(format!(
            "plot_xy: the size must be 200 to 10000 pixels each way, got {w}×{h}"
        ));
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .unwrap_or("")
        .to_ascii_lowercase();
    if !matches!(ext.as_str(), "png" | "svg") {
        return Err(format!(
            "plot_xy: the file must end in .png or .svg: {}",
            path.display()
        ));
    }
    crate::fileio::write_by_path(path, |tmp| {
        match ext.as_str() {
            "png" => draw(BitMapBackend::new(tmp, (w, h)).into_drawing_area(), p),
            _ => draw(SVGBackend::new(tmp, (w, h)).into_drawing_area(), p),
        }
        .map_err(|e| format!("plot_xy {}: {e}", path.display()))
    })
}

fn draw<DB: DrawingBackend>(root: DrawingArea<DB, plotters::coord::Shift>, p: &XyPlot) -> Result<(), String>
where
    DB::ErrorType: 'static,
{
    let err = |e: DrawingAreaErrorKind<DB::ErrorType>| e.to_string();
    crate::plot::register_font_once();
    root.fill(&WHITE).map_err(err)?;
    let (mut x0, mut x1) = range(&p.curves, |c| &c.x);
    let (mut y0, mut y1) = range(&p.curves, |c| &c.y);
    if p.equal {
        // Metres per pixel the same both ways (the plotting area is about the image less margins).
        let (w, h) = (p.size.0 as f64 - 110.0, p.size.1 as f64 - 90.0);
        let s = ((x1 - x0) / w).max((y1 - y0) / h);
        let (cx, cy) = (0.5 * (x0 + x1), 0.5 * (y0 + y1));
        (x0, x1, y0, y1) = (cx - 0.5 * s * w, cx + 0.5 * s * w, cy - 0.5 * s * h, cy + 0.5 * s * h);
    }
    let mut chart = ChartBuilder::on(&root)
        .caption(&p.title, ("sans-serif", 20))
        .margin(10)
        .margin_right(24)
        .x_label_area_size(40)
        .y_label_area_size(70)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(err)?;
    chart
        .configure_mesh()
        .x_desc(p.x_label.as_str())
        .y_desc(p.y_label.as_str())
        .label_style(("sans-serif", 13))
        .axis_desc_style(("sans-serif", 14))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(err)?;
    for (i, c) in p.curves.iter().enumerate() {
        let color = COLORS[i % COLORS.len()];
        let pts: Vec<(f64, f64)> =
            c.x.iter()
                .copied()
                .zip(c.y.iter().copied())
                .filter(|q| q.0.is_finite() && q.1.is_finite())
                .collect();
        let style = color.stroke_width(if c.dashed { 1 } else { 2 });
        let drawn = if c.dashed {
            chart
                .draw_series(DashedLineSeries::new(pts, 8, 6, style))
                .map_err(err)?
        } else {
            chart.draw_series(LineSeries::new(pts, style)).map_err(err)?
        };
        drawn
            .label(c.label.as_str())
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
    root.present().map_err(err)?;
    Ok(())
}

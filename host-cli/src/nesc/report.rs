//! A flown case's files: the CSV in the NESC names and units, one overlay plot per output (this
//! project against each participant) and one of the differences (participant − this project),
//! and the distances as JSON.

use super::run::Trajectory;
use super::spread::{Distance, Participant};
use crate::fileio::write_atomic;
use crate::plot_xy::{plot_xy, Curve, XyPlot};
use dasmat_core::outputs::nesc::NESC_OUTPUTS;
use std::fmt::Write as _;
use std::path::Path;

/// Writes the run's CSV: `time` then every NESC output.
pub fn write_csv(path: &Path, traj: &Trajectory) -> Result<(), String> {
    let mut s = String::from("time");
    for o in NESC_OUTPUTS {
        s.push(',');
        s.push_str(o.name);
    }
    s.push('\n');
    for (t, row) in traj.time.iter().zip(&traj.rows) {
        let _ = write!(s, "{t}");
        for v in row {
            let _ = write!(s, ",{v:e}");
        }
        s.push('\n');
    }
    write_atomic(path, s.as_bytes()).map_err(|e| format!("{}: {e}", path.display()))
}

/// Writes `OUTPUT.svg` (overlay) and `OUTPUT_diff.svg` (participant − ours) into `dir` for
/// every output the participants publish (every output, ours alone, when none do).
pub fn write_plots(
    dir: &Path,
    case_title: &str,
    traj: &Trajectory,
    participants: &[Participant],
) -> Result<usize, String> {
    let mut n = 0;
    for (k, o) in NESC_OUTPUTS.iter().enumerate() {
        let ours: Vec<f64> = traj.rows.iter().map(|r| r[k]).collect();
        let with: Vec<&Participant> = participants.iter().filter(|p| p.columns.contains_key(o.name)).collect();
        if with.is_empty() && !participants.is_empty() {
            continue;
        }
        let mut curves = vec![Curve {
            label: "dasmat".into(),
            x: traj.time.clone(),
            y: ours.clone(),
            dashed: false,
        }];
        let mut diffs = vec![];
        for p in &with {
            curves.push(Curve {
                label: format!("participant {}", p.id),
                x: p.time.clone(),
                y: p.columns[o.name].clone(),
                dashed: true,
            });
            let (x, y): (Vec<f64>, Vec<f64>) = traj
                .time
                .iter()
                .zip(&ours)
                .filter_map(|(&t, &v)| Some((t, p.at(o.name, t)? - v)))
                .unzip();
            diffs.push(Curve {
                label: format!("participant {} − dasmat", p.id),
                x,
                y,
                dashed: false,
            });
        }
        let plot = XyPlot {
            title: format!("{case_title}: {}", o.name),
            x_label: "time (s)".into(),
            y_label: format!("{} ({})", o.name, o.unit),
            curves,
            equal: false,
            size: (900, 500),
        };
        plot_xy(&plot, &dir.join(format!("{}.svg", o.name)))?;
        n += 1;
        if !diffs.is_empty() {
            let plot = XyPlot {
                title: format!("{case_title}: {} difference", o.name),
                x_label: "time (s)".into(),
                y_label: format!("Δ {} ({})", o.name, o.unit),
                curves: diffs,
                equal: false,
                size: (900, 500),
            };
            plot_xy(&plot, &dir.join(format!("{}_diff.svg", o.name)))?;
            n += 1;
        }
    }
    Ok(n)
}

/// The distances as JSON.
pub fn distances_json(case: &str, distances: &[Distance]) -> serde_json::Value {
    serde_json::json!({
        "case": case,
        "outputs": distances.iter().map(|d| serde_json::json!({
            "name": d.name,
            "participants": d.participants,
            "largest_distance": d.largest,
            "at_s": d.at,
            "spread_width": d.width,
            "scale": d.scale,
        })).collect::<Vec<_>>(),
    })
}

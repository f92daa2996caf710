//! The participants' trajectories of a case and how far a run lies outside their spread.
//!
//! At each output time t of the run, each participant's value is interpolated linearly in time
//! (their outputs are at the same 0.1 s instants, so this reads their samples); the spread is
//! [min, max] over the participants that publish the output, and the distance is
//! max(0, y − max, min − y). Angles that wrap (yaw, roll, longitude) are compared modulo 360°.
//! An output is reported by its largest distance over the run, with the time and the spread's
//! width there.

use std::collections::BTreeMap;
use std::path::Path;

/// One participant's trajectory.
#[derive(Clone, Debug)]
pub struct Participant {
    /// Its number (`01` … `06`).
    pub id: String,
    /// Time (s).
    pub time: Vec<f64>,
    /// Its columns by name.
    pub columns: BTreeMap<String, Vec<f64>>,
}

impl Participant {
    /// The value of `column` at time `t` (linear interpolation), `None` outside its time span or
    /// where it does not publish the output.
    pub fn at(&self, column: &str, t: f64) -> Option<f64> {
        let y = self.columns.get(column)?;
        let ts = &self.time;
        let (first, last) = (*ts.first()?, *ts.last()?);
        if t < first - 1e-6 || t > last + 1e-6 {
            return None;
        }
        let k = ts.partition_point(|&x| x < t);
        if k == 0 {
            return y.first().copied();
        }
        if k >= ts.len() {
            return y.last().copied();
        }
        let (t0, t1) = (ts[k - 1], ts[k]);
        let w = if t1 > t0 { (t - t0) / (t1 - t0) } else { 1.0 };
        Some(y[k - 1] + w * (y[k] - y[k - 1]))
    }
}

/// Reads every `Atmos_NN_sim_KK.csv` of `dir` (sorted by participant).
pub fn read_participants(dir: &Path) -> Result<Vec<Participant>, String> {
    let mut files: Vec<_> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: cannot read the participants' folder: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.file_name()
                .and_then(|n| n.to_str())
                .is_some_and(|n| n.contains("_sim_") && n.ends_with(".csv"))
        })
        .collect();
    files.sort();
    let mut out = vec![];
    for path in files {
        let label = path.display().to_string();
        let id = path
            .file_stem()
            .and_then(|s| s.to_str())
            .and_then(|s| s.rsplit('_').next())
            .unwrap_or("?")
            .to_string();
        let mut r = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .from_path(&path)
            .map_err(|e| format!("{label}: {e}"))?;
        let header: Vec<String> = r
            .headers()
            .map_err(|e| format!("{label}: {e}"))?
            .iter()
            .map(str::to_string)
            .collect();
        let ti = header
            .iter()
            .position(|h| h == "time")
            .ok_or_else(|| format!("{label}: no `time` column"))?;
        let mut cols: Vec<Vec<f64>> = vec![vec![]; header.len()];
        for (line, rec) in r.records().enumerate() {
            let rec = rec.map_err(|e| format!("{label}: {e}"))?;
            for (j, field) in rec.iter().enumerate().take(header.len()) {
                let v: f64 = field
                    .parse()
                    .map_err(|_| format!("{label}:{}: `{field}` is not a number", line + 2))?;
                cols[j].push(v);
            }
        }
        let time = cols[ti].clone();
        let columns = header.into_iter().zip(cols).filter(|(h, _)| h != "time").collect();
        out.push(Participant { id, time, columns });
    }
    Ok(out)
}

/// How far one output lies outside the participants' spread.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Distance {
    /// The output's name.
    pub name: String,
    /// Participants that publish it.
    pub participants: usize,
    /// Largest distance outside the spread over the run (0: inside throughout), its unit.
    pub largest: f64,
    /// The time of the largest distance (s).
    pub at: f64,
    /// The spread's width (max − min) there.
    pub width: f64,
    /// The largest |value| of the run (for scale).
    pub scale: f64,
}

fn wraps(name: &str) -> bool {
    name == "eulerAngle_deg_Yaw" || name == "eulerAngle_deg_Roll" || name == "longitude_deg"
}

/// The distance of output `name` (values `ours` at `time`) from the spread of `participants`.
pub fn distance(name: &str, time: &[f64], ours: &[f64], participants: &[Participant]) -> Option<Distance> {
    let with: Vec<&Participant> = participants.iter().filter(|p| p.columns.contains_key(name)).collect();
    if with.is_empty() {
        return None;
    }
    let mut d = Distance {
        name: name.to_string(),
        participants: with.len(),
        ..Distance::default()
    };
    for (&t, &y) in time.iter().zip(ours) {
        d.scale = d.scale.max(y.abs());
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for p in &with {
            if let Some(mut v) = p.at(name, t) {
                if wraps(name) {
                    v = y + (v - y + 180.0).rem_euclid(360.0) - 180.0;
                }
                lo = lo.min(v);
                hi = hi.max(v);
            }
        }
        if !lo.is_finite() {
            continue;
        }
        let dist = if y.is_nan() {
            f64::INFINITY
        } else {
            (y - hi).max(lo - y).max(0.0)
        };
        if dist > d.largest {
            d.largest = dist;
            d.at = t;
            d.width = hi - lo;
        }
    }
    Some(d)
}

//! Flight data for identification: one manoeuvre's time and its measured channels by their
//! standard names, read from a simulation's recording or a CSV file through a column map, and
//! checked before any fit (length, NaN, gaps, absent channels).
//!
//! Standard channels (SI units, radians): `V` (m/s), `alpha`, `beta` (rad), `p`, `q`, `r`
//! (rad/s), `phi`, `theta`, `psi` (rad), `H` (m), `Ax`, `Ay`, `Az` (specific force, body axes,
//! m/s²) and the aircraft's controls by name. Without a map, a channel is taken from the
//! sensor output if the data have it (`alpha_vane`, `beta_vane`, `V_vane`, `H_sensor`, `Ax_s`,
//! `Ay_s`, `Az_s`), else from the column of the channel's own name.

use std::collections::BTreeMap;

/// The standard channels and the columns they are taken from without a map, first found wins.
pub const DEFAULT_SOURCES: [(&str, &[&str]); 13] = [
    ("V", &["V_vane", "V"]),
    ("alpha", &["alpha_vane", "alpha"]),
    ("beta", &["beta_vane", "beta"]),
    ("p", &["p"]),
    ("q", &["q"]),
    ("r", &["r"]),
    ("phi", &["phi"]),
    ("theta", &["theta"]),
    ("psi", &["psi"]),
    ("H", &["H_sensor", "H"]),
    ("Ax", &["Ax_s", "Ax"]),
    ("Ay", &["Ay_s", "Ay"]),
    ("Az", &["Az_s", "Az"]),
];

/// One entry of a column map: channel ← k · column.
#[derive(Clone, Debug, PartialEq)]
pub struct MapEntry {
    /// The standard channel (or control name).
    pub channel: String,
    /// The data's column.
    pub column: String,
    /// Scale to SI (e.g. 0.0174533 for a column in degrees).
    pub scale: f64,
}

/// Parses `channel=column` or `channel=column*scale`, comma separated.
pub fn parse_map(text: &str) -> Result<Vec<MapEntry>, String> {
    text.split(',')
        .filter(|s| !s.trim().is_empty())
        .map(|item| {
            let (ch, rest) = item.split_once('=').ok_or_else(|| {
                format!(
                    "column map `{item}`: write CHANNEL=COLUMN or CHANNEL=COLUMN*SCALE, e.g. alpha=AOA_deg*0.0174533"
                )
            })?;
            let (col, scale) = match rest.rsplit_once('*') {
                Some((c, k)) => (
                    c,
                    k.trim()
                        .parse::<f64>()
                        .ok()
                        .filter(|k| k.is_finite() && *k != 0.0)
                        .ok_or_else(|| format!("column map `{item}`: the scale `{k}` is not a non-zero number"))?,
                ),
                None => (rest, 1.0),
            };
            Ok(MapEntry {
                channel: ch.trim().to_string(),
                column: col.trim().to_string(),
                scale,
            })
        })
        .collect()
}

/// One manoeuvre's measurements.
#[derive(Clone, Debug, PartialEq)]
pub struct FlightData {
    /// Name (file or manoeuvre) for messages.
    pub name: String,
    /// Time (s), increasing.
    pub time: Vec<f64>,
    /// Channels by standard name (SI).
    pub channels: BTreeMap<String, Vec<f64>>,
    /// Which column each channel came from.
    pub sources: BTreeMap<String, String>,
}

impl FlightData {
    /// The channels of `columns` (name, samples) through `map` (explicit entries first, then the
    /// defaults for every standard channel not mapped, then every other column by its name).
    /// A map entry naming an absent column is an error.
    pub fn from_columns(
        name: &str,
        time: Vec<f64>,
        columns: Vec<(String, Vec<f64>)>,
        map: &[MapEntry],
    ) -> Result<Self, String> {
        let names: Vec<&str> = columns.iter().map(|c| c.0.as_str()).collect();
        let find = |c: &str| columns.iter().find(|x| x.0 == c).map(|x| &x.1);
        let mut channels = BTreeMap::new();
        let mut sources = BTreeMap::new();
        for e in map {
            let v = find(&e.column).ok_or_else(|| {
                format!(
                    "{name}: the column map names `{}` for `{}`, but the data have no such column; the columns are: {}",
                    e.column,
                    e.channel,
                    names.join(", ")
                )
            })?;
            channels.insert(e.channel.clone(), v.iter().map(|x| x * e.scale).collect::<Vec<f64>>());
            sources.insert(e.channel.clone(), e.column.clone());
        }
        for (ch, from) in DEFAULT_SOURCES {
            if channels.contains_key(ch) {
                continue;
            }
            if let Some(c) = from.iter().find(|c| find(c).is_some()) {
                channels.insert(ch.to_string(), find(c).cloned().unwrap_or_default());
                sources.insert(ch.to_string(), c.to_string());
            }
        }
        for (c, v) in &columns {
            if !channels.contains_key(c) && !c.ends_with("_true") {
                channels.insert(c.clone(), v.clone());
                sources.insert(c.clone(), c.clone());
            }
        }
        if let Some((c, v)) = columns.iter().find(|c| c.1.len() != time.len()) {
            return Err(format!(
                "{name}: column `{c}` has {} samples, the time {}",
                v.len(),
                time.len()
            ));
        }
        Ok(Self {
            name: name.to_string(),
            time,
            channels,
            sources,
        })
    }

    /// Reads a CSV file's text: a header row of names (the project's `name [unit]` or plain),
    /// a time column (`t`, `time`, or mapped as `t=COLUMN*SCALE`), then numbers.
    pub fn from_csv(text: &str, file: &str, map: &[MapEntry]) -> Result<Self, String> {
        let mut lines = text
            .lines()
            .enumerate()
            .filter(|(_, l)| !l.trim().is_empty() && !l.starts_with('#'));
        let (_, head) = lines.next().ok_or_else(|| format!("{file}: empty file"))?;
        let header: Vec<String> = head
            .split(',')
            .map(|s| s.trim().split(" [").next().unwrap_or("").trim_matches('"').to_string())
            .collect();
        let mut cols = vec![Vec::new(); header.len()];
        for (n, l) in lines {
            let f: Vec<&str> = l.split(',').collect();
            if f.len() != header.len() {
                return Err(format!(
                    "{file}:{}: {} fields, the header has {}",
                    n + 1,
                    f.len(),
                    header.len()
                ));
            }
            for (c, s) in cols.iter_mut().zip(&f) {
                let s = s.trim();
                // Empty fields and NaN are kept as NaN; the checks say where they are.
                let v = if s.is_empty() || s.eq_ignore_ascii_case("nan") {
                    f64::NAN
                } else {
                    s.parse::<f64>()
                        .map_err(|_| format!("{file}:{}: `{s}` is not a number", n + 1))?
                };
                c.push(v);
            }
        }
        let tmap = map.iter().find(|e| e.channel == "t");
        let (tcol, tscale) = match tmap {
            Some(e) => (e.column.as_str(), e.scale),
            None => (
                header
                    .iter()
                    .find(|h| matches!(h.as_str(), "t" | "time" | "Time" | "TIME"))
                    .map(|s| s.as_str())
                    .ok_or_else(|| {
                        format!(
                            "{file}: no time column (`t` or `time`); name it in the column map as t=COLUMN (columns: {})",
                            header.join(", ")
                        )
                    })?,
                1.0,
            ),
        };
        let ti = header.iter().position(|h| h == tcol).ok_or_else(|| {
            format!(
                "{file}: the column map names `{tcol}` as the time, but there is no such column (columns: {})",
                header.join(", ")
            )
        })?;
        let time: Vec<f64> = cols[ti].iter().map(|t| t * tscale).collect();
        let columns: Vec<(String, Vec<f64>)> = header
            .iter()
            .zip(cols)
            .enumerate()
            .filter(|(i, _)| *i != ti)
            .map(|(_, (h, c))| (h.clone(), c))
            .collect();
        let rest: Vec<MapEntry> = map.iter().filter(|e| e.channel != "t").cloned().collect();
        Self::from_columns(file, time, columns, &rest)
    }

    /// The samples of a channel, or an error naming the channels there are and the map to use.
    pub fn get(&self, ch: &str) -> Result<&[f64], String> {
        self.channels.get(ch).map(|v| v.as_slice()).ok_or_else(|| {
            format!(
                "{}: no `{ch}` channel; the data have {}; map a column to it (`--map {ch}=COLUMN*SCALE`, or `map` in the script)",
                self.name,
                self.channels.keys().cloned().collect::<Vec<_>>().join(", ")
            )
        })
    }

    /// Number of samples.
    pub fn len(&self) -> usize {
        self.time.len()
    }

    /// True without samples.
    pub fn is_empty(&self) -> bool {
        self.time.is_empty()
    }

    /// The sample interval (s): the median step.
    pub fn dt(&self) -> f64 {
        let mut d: Vec<f64> = self.time.windows(2).map(|w| w[1] - w[0]).collect();
        d.sort_by(|a, b| a.total_cmp(b));
        d.get(d.len() / 2).copied().unwrap_or(f64::NAN)
    }

    /// The samples from `t0` to `t1` (s), both included.
    pub fn window(&self, t0: f64, t1: f64) -> Self {
        let keep: Vec<usize> = (0..self.len())
            .filter(|&k| self.time[k] >= t0 && self.time[k] <= t1)
            .collect();
        Self {
            name: format!("{} [{t0}, {t1}] s", self.name),
            time: keep.iter().map(|&k| self.time[k]).collect(),
            channels: self
                .channels
                .iter()
                .map(|(c, v)| (c.clone(), keep.iter().map(|&k| v[k]).collect()))
                .collect(),
            sources: self.sources.clone(),
        }
    }

    /// Checks the record before a fit of `params` parameters using the channels `needed`: at
    /// least 2 s and 20 samples and more samples than 10 × parameters; time increasing without
    /// gaps (a step over 1.5 × the median); every needed channel present and finite.
    pub fn check(&self, needed: &[&str], params: usize) -> Result<(), String> {
        let n = self.len();
        let span = if n > 1 { self.time[n - 1] - self.time[0] } else { 0.0 };
        if self.is_empty() || n < 20 || span < 2.0 {
            return Err(format!(
                "{}: too short a record ({n} samples, {span:.2} s); a manoeuvre needs at least 2 s and 20 samples (a 3211 or doublet with the response after it: 10 s or more)",
                self.name
            ));
        }
        if n < 10 * params.max(1) {
            return Err(format!(
                "{}: {n} samples for {params} parameters; identification needs at least 10 samples per parameter: fit fewer parameters or give more data",
                self.name
            ));
        }
        if let Some(k) = self.time.iter().position(|t| !t.is_finite()) {
            return Err(format!("{}: the time at sample {k} is not a number", self.name));
        }
        if let Some(k) = self.time.windows(2).position(|w| w[1] <= w[0]) {
            return Err(format!(
                "{}: the time does not increase at sample {} (t = {} s)",
                self.name,
                k + 1,
                self.time[k + 1]
            ));
        }
        let dt = self.dt();
        if let Some(k) = self.time.windows(2).position(|w| w[1] - w[0] > 1.5 * dt) {
            return Err(format!(
                "{}: a gap of {:.3} s in the data after t = {} s (the sample interval is {dt} s); split the record there into two manoeuvres and fit them together",
                self.name,
                self.time[k + 1] - self.time[k],
                self.time[k]
            ));
        }
        for ch in needed {
            let v = self.get(ch)?;
            if let Some(k) = v.iter().position(|x| !x.is_finite()) {
                let bad = v.iter().filter(|x| !x.is_finite()).count();
                return Err(format!(
                    "{}: `{ch}` is not a number at sample {k} (t = {} s; {bad} such samples); fill them (interpolate) or cut the record around them",
                    self.name, self.time[k]
                ));
            }
        }
        Ok(())
    }
}

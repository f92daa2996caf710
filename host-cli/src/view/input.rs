//! The runs a page replays, read from their files with every sample kept: a results CSV (the
//! header `t [s],name [unit],…` of `r.write_csv`, `sim.record_to` and `dasmat replay`; quoted
//! cells as MATLAB and pandas write them are accepted), a `.hil` recording (re-run against
//! its recorded commands, as `dasmat replay` does), or a batch: several run CSVs, or a folder
//! of them, with the batch table (`job,PARAMS…,METRICS…,status`) when there is one.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// One run: time and named, unit-carrying columns.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Run {
    /// Label (the file name, or `job N`).
    pub label: String,
    /// The file it was read from.
    pub source: String,
    /// Column names, time excluded.
    pub names: Vec<String>,
    /// Units, per column (empty when the header gave none).
    pub units: Vec<String>,
    /// Time (s).
    pub time: Vec<f64>,
    /// `data[c][k]`: column c at sample k.
    pub data: Vec<Vec<f64>>,
    /// What a batch table says of this run (parameters, metrics, status), in table order.
    pub info: Vec<(String, String)>,
}

impl Run {
    /// The column by name.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|c| self.data[c].as_slice())
    }
}

/// A batch table: per job, its cells by column name.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct BatchTable {
    /// Column names after `job`.
    pub columns: Vec<String>,
    /// Job number → cells (in `columns` order).
    pub rows: BTreeMap<usize, Vec<String>>,
}

/// How `.hil` recordings are read (`dasmat replay`'s flags).
#[derive(Clone, Copy, Debug, Default)]
pub struct HilOptions {
    /// Replay a recording that stops early or is damaged, up to its last intact command.
    pub partial: bool,
    /// Read a version-1 recording (no checksums).
    pub unverified: bool,
}

/// Everything the arguments name: the runs, in order, and the batch table if one was given.
pub fn read_all(paths: &[PathBuf], hil: HilOptions) -> Result<(Vec<Run>, Option<BatchTable>), String> {
    let mut runs = vec![];
    let mut table: Option<BatchTable> = None;
    let mut files = vec![];
    for p in paths {
        if p.is_dir() {
            let mut inside: Vec<PathBuf> = std::fs::read_dir(p)
                .map_err(|e| format!("cannot read the folder {}: {e}", p.display()))?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|f| f.is_file() && f.extension().is_some_and(|x| x == "csv" || x == "hil"))
                .collect();
            inside.sort();
            if inside.is_empty() {
                return Err(format!(
                    "{}: the folder holds no run (.csv or .hil file) to view",
                    p.display()
                ));
            }
            files.extend(inside);
        } else {
            files.push(p.clone());
        }
    }
    for f in &files {
        match read_file(f, hil)? {
            Item::Run(r) => runs.push(*r),
            Item::Table(t) => {
                if table.is_some() {
                    return Err(format!(
                        "{}: a second batch table; view one batch at a time (merge shards with `dasmat merge` first)",
                        f.display()
                    ));
                }
                table = Some(t);
            }
        }
    }
    if runs.is_empty() {
        return Err(match table {
            Some(_) => "a batch table holds each job's parameters and metrics but no trajectory: give the runs' CSV files too (a batch writes them with `b.record_runs(\"runs\")`), e.g. `dasmat view monte_carlo.csv runs/`".into(),
            None => "no run to view".into(),
        });
    }
    if let Some(t) = &table {
        for r in runs.iter_mut() {
            if let Some(job) = job_number(&r.source) {
                if let Some(cells) = t.rows.get(&job) {
                    r.info = t.columns.iter().cloned().zip(cells.iter().cloned()).collect();
                    r.label = format!("job {job}");
                }
            }
        }
    }
    Ok((runs, table))
}

enum Item {
    Run(Box<Run>),
    Table(BatchTable),
}

fn read_file(path: &Path, hil: HilOptions) -> Result<Item, String> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    if name.ends_with(".hil") || name.ends_with(".hil.partial") {
        return read_hil(path, hil).map(|r| Item::Run(Box::new(r)));
    }
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    let text = String::from_utf8(bytes).map_err(|_| {
        format!(
            "{}: not a text file (a results CSV, a .hil recording or a batch table is expected)",
            path.display()
        )
    })?;
    parse_text(&text, path)
}

/// The job number in a run file's name (the last digits of the stem: `job-0007.csv` → 7).
fn job_number(source: &str) -> Option<usize> {
    let stem = Path::new(source).file_stem()?.to_string_lossy().into_owned();
    let digits: String = stem
        .chars()
        .rev()
        .take_while(|c| c.is_ascii_digit())
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    digits.parse().ok()
}

fn read_hil(path: &Path, o: HilOptions) -> Result<Run, String> {
    let rec = crate::hil::record::read(
        path,
        crate::hil::record::ReadOptions {
            partial: o.partial,
            unverified: o.unverified,
        },
    )?;
    if let Some(d) = &rec.damage {
        eprintln!(
            "warning: {d}; viewing the {} control samples before it",
            rec.applied.len()
        );
    }
    if rec.applied.is_empty() {
        return Err(format!(
            "{}: the recording holds no applied command to replay",
            path.display()
        ));
    }
    let r = crate::hil::replay::replay_recording(&rec, None)?;
    Ok(Run {
        label: file_label(path),
        source: path.display().to_string(),
        names: r.names,
        units: r.units,
        time: r.time,
        data: r.data,
        info: vec![("aircraft".into(), rec.run.aircraft.clone())],
    })
}

fn file_label(path: &Path) -> String {
    path.file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default()
}

/// Splits one CSV line into cells (RFC 4180 quotes: `"a,b"`, `""` for a quote).
fn cells(line: &str) -> Vec<String> {
    let mut out = vec![];
    let mut cur = String::new();
    let mut quoted = false;
    let mut chars = line.chars().peekable();
    while let Some(c) = chars.next() {
        match (c, quoted) {
            ('"', true) if chars.peek() == Some(&'"') => {
                cur.push('"');
                chars.next();
            }
            ('"', _) => quoted = !quoted,
            (',', false) => out.push(std::mem::take(&mut cur)),
            _ => cur.push(c),
        }
    }
    out.push(cur);
    out
}

/// `name [unit]` → (name, unit); a header without a unit gives an empty unit.
fn name_unit(cell: &str) -> (String, String) {
    let c = cell.trim();
    match c.strip_suffix(']').and_then(|s| s.rsplit_once('[')) {
        Some((n, u)) => (n.trim().to_string(), u.trim().to_string()),
        None => (c.to_string(), String::new()),
    }
}

/// A results CSV or a batch table from its text (`path` names it in errors).
fn parse_text(text: &str, path: &Path) -> Result<Item, String> {
    let whole = text.ends_with('\n');
    let mut lines: Vec<(usize, &str)> = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.trim_end_matches('\r')))
        .filter(|(_, l)| !l.trim().is_empty())
        .collect();
    let Some(&(_, first)) = lines.first() else {
        return Err(format!("{}: the file is empty", path.display()));
    };
    if first.starts_with(crate::sim::batch::SHARD_MAGIC) || cells(first).first().is_some_and(|c| c.trim() == "job") {
        return parse_table(&lines, path).map(Item::Table);
    }
    let header = cells(first);
    let (t_name, _) = name_unit(&header[0]);
    if t_name != "t" && t_name != "time" {
        return Err(format!(
            "{}:1: the first column is `{}`, not the time `t [s]`: a results CSV (written by r.write_csv, sim.record_to or dasmat replay) starts with `t [s]`",
            path.display(),
            header[0]
        ));
    }
    if header.len() < 2 {
        return Err(format!(
            "{}:1: the file has a time column and nothing else to view",
            path.display()
        ));
    }
    let (names, units): (Vec<String>, Vec<String>) = header[1..].iter().map(|c| name_unit(c)).unzip();
    // A last line without its newline is a cut row of a run killed while writing (a streamed
    // CSV): it is left out when it is not whole.
    if !whole && lines.len() > 1 {
        let (_, last) = lines[lines.len() - 1];
        if parse_row(last, header.len()).is_err() {
            eprintln!(
                "warning: {}: the last line is cut (a run killed while writing); viewing the {} whole rows before it",
                path.display(),
                lines.len() - 2
            );
            lines.pop();
        }
    }
    let mut time = Vec::with_capacity(lines.len());
    let mut data = vec![Vec::with_capacity(lines.len()); names.len()];
    for &(no, line) in &lines[1..] {
        let row = parse_row(line, header.len()).map_err(|e| format!("{}:{no}: {e}", path.display()))?;
        if !row[0].is_finite() {
            return Err(format!(
                "{}:{no}: the time `{}` is not a finite number",
                path.display(),
                row[0]
            ));
        }
        if let Some(&prev) = time.last() {
            if row[0] < prev {
                return Err(format!(
                    "{}:{no}: the time goes back ({} s after {prev} s): the rows must be in time order",
                    path.display(),
                    row[0]
                ));
            }
        }
        time.push(row[0]);
        for (c, v) in data.iter_mut().zip(&row[1..]) {
            c.push(*v);
        }
    }
    if time.is_empty() {
        return Err(format!("{}: the file has a header but no samples", path.display()));
    }
    Ok(Item::Run(Box::new(Run {
        label: file_label(path),
        source: path.display().to_string(),
        names,
        units,
        time,
        data,
        info: vec![],
    })))
}

fn parse_row(line: &str, width: usize) -> Result<Vec<f64>, String> {
    let c = cells(line);
    if c.len() != width {
        return Err(format!("{} fields where the header has {width}", c.len()));
    }
    c.iter()
        .enumerate()
        .map(|(i, s)| {
            s.trim()
                .parse::<f64>()
                .map_err(|_| format!("field {} `{}` is not a number", i + 1, s.trim()))
        })
        .collect()
}

fn parse_table(lines: &[(usize, &str)], path: &Path) -> Result<BatchTable, String> {
    let body: Vec<&(usize, &str)> = lines.iter().filter(|(_, l)| !l.starts_with('#')).collect();
    let Some((_, head)) = body.first() else {
        return Err(format!("{}: a batch table without its header", path.display()));
    };
    let header = cells(head);
    let mut t = BatchTable {
        columns: header[1..].iter().map(|c| c.trim().to_string()).collect(),
        rows: BTreeMap::new(),
    };
    for (no, line) in &body[1..] {
        let c = cells(line);
        if c.len() != header.len() {
            return Err(format!(
                "{}:{no}: {} fields where the header has {}",
                path.display(),
                c.len(),
                header.len()
            ));
        }
        let job: usize = c[0]
            .trim()
            .parse()
            .map_err(|_| format!("{}:{no}: the job `{}` is not a whole number", path.display(), c[0]))?;
        t.rows.insert(job, c[1..].to_vec());
    }
    Ok(t)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn run(text: &str) -> Result<Run, String> {
        match parse_text(text, Path::new("r.csv"))? {
            Item::Run(r) => Ok(*r),
            Item::Table(_) => Err("a table".into()),
        }
    }

    #[test]
    fn results_csv_with_units_and_quotes() {
        let r = run("\"t [s]\",\"theta [rad]\",H [m]\n0.0,0.1,1000\n0.1,0.2,1001\n").unwrap();
        assert_eq!(r.names, ["theta", "H"]);
        assert_eq!(r.units, ["rad", "m"]);
        assert_eq!(r.time, [0.0, 0.1]);
        assert_eq!(r.column("H").unwrap(), [1000.0, 1001.0]);
    }

    #[test]
    fn cut_last_row_is_left_out() {
        let r = run("t [s],a [m]\n0,1\n1,2\n2,").unwrap();
        assert_eq!(r.time, [0.0, 1.0]);
    }

    #[test]
    fn bad_input_says_where() {
        let e = run("t [s],a [m]\n0,1\n1,x\n").unwrap_err();
        assert!(e.contains("r.csv:3") && e.contains("`x` is not a number"), "{e}");
        let e = run("t [s],a [m]\n1,1\n0,2\n").unwrap_err();
        assert!(e.contains("time goes back"), "{e}");
        let e = run("V [m/s],a\n1,1\n").unwrap_err();
        assert!(e.contains("not the time"), "{e}");
        let e = run("t [s],a\n0,1,2\n").unwrap_err();
        assert!(e.contains("3 fields where the header has 2"), "{e}");
        assert!(run("").unwrap_err().contains("empty"));
    }

    #[test]
    fn batch_table() {
        let Item::Table(t) = parse_text(
            "job,x0.phi,max:H,status\n0,0.1,1000,\"ok\"\n3,0.2,990,\"ok\"\n",
            Path::new("b.csv"),
        )
        .unwrap() else {
            panic!("not a table")
        };
        assert_eq!(t.columns, ["x0.phi", "max:H", "status"]);
        assert_eq!(t.rows[&3], ["0.2", "990", "ok"]);
        assert_eq!(job_number("runs/job-0003.csv"), Some(3));
    }
}

//! Session recordings: every frame in both directions and every applied command, with the run
//! they belong to; `dasmat replay` re-runs the simulation against the applied commands.
//!
//! File: the line `dasmat-hil-recording 1`, one line of JSON (the run), then records
//! `[kind u8][time f64][len u16][bytes]` (little-endian): kind 0 a frame sent, 1 bytes
//! received, 2 applied command deviations (f64 each), 3 end.

use serde::{Deserialize, Serialize};
use std::io::{BufWriter, Read, Write};
use std::path::Path;

/// The run a recording belongs to.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct RunHeader {
    /// Aircraft name.
    pub aircraft: String,
    /// Initial state.
    pub x0: Vec<f64>,
    /// Trim controls.
    pub u0: Vec<f64>,
    /// Integration step (s).
    pub dt: f64,
    /// Control period (s).
    pub period: f64,
    /// Constant wind (speed m/s, from rad), if any (recordings before `wind_field`).
    pub wind: Option<(f64, f64)>,
    /// The wind field of the run.
    #[serde(default)]
    pub wind_field: Option<dasmat_core::wind::AnyWind<f64>>,
    /// The run's turbulence (seeded: the replay draws the same gusts).
    #[serde(default)]
    pub turbulence: Option<crate::sim::TurbulenceSpec>,
    /// Recorded columns.
    pub record: Vec<String>,
    /// Recording interval (s).
    pub record_dt: f64,
}

/// Writes a recording.
pub struct Recorder {
    out: BufWriter<std::fs::File>,
    path: String,
}

impl Recorder {
    /// Creates the file and writes the header.
    pub fn create(path: &Path, run: &RunHeader) -> Result<Self, String> {
        let f =
            std::fs::File::create(path).map_err(|e| format!("cannot create the recording {}: {e}", path.display()))?;
        let mut out = BufWriter::new(f);
        let head = serde_json::to_string(run).map_err(|e| e.to_string())?;
        writeln!(out, "dasmat-hil-recording 1\n{head}").map_err(|e| e.to_string())?;
        Ok(Self {
            out,
            path: path.display().to_string(),
        })
    }
    fn put(&mut self, kind: u8, time: f64, bytes: &[u8]) -> Result<(), String> {
        let e = |e: std::io::Error| format!("writing the recording {}: {e}", self.path);
        self.out
            .write_all(&[kind])
            .and_then(|_| self.out.write_all(&time.to_le_bytes()))
            .map_err(e)?;
        let len = u16::try_from(bytes.len()).map_err(|_| "a record is too long".to_string())?;
        self.out
            .write_all(&len.to_le_bytes())
            .and_then(|_| self.out.write_all(bytes))
            .map_err(|e| format!("writing the recording: {e}"))
    }
    /// A frame sent (0) or bytes received (1).
    pub fn frame(&mut self, dir: u8, time: f64, bytes: &[u8]) -> Result<(), String> {
        self.put(dir, time, bytes)
    }
    /// The command deviations applied at control step `step`.
    pub fn applied(&mut self, step: u64, dev: &[f64]) -> Result<(), String> {
        let bytes: Vec<u8> = dev.iter().flat_map(|v| v.to_le_bytes()).collect();
        self.put(2, step as f64, &bytes)
    }
    /// Ends and flushes the file.
    pub fn finish(&mut self) -> Result<(), String> {
        self.put(3, 0.0, &[])?;
        self.out
            .flush()
            .map_err(|e| format!("writing the recording {}: {e}", self.path))
    }
}

/// A recording read back.
pub struct Recording {
    /// The run.
    pub run: RunHeader,
    /// Applied deviations, in order.
    pub applied: Vec<Vec<f64>>,
    /// Frames sent and byte chunks received.
    pub frames: (usize, usize),
    /// Whether the recording has its end mark (the run finished).
    pub complete: bool,
}

/// Reads a recording, checking its structure. With `partial`, a recording that stops early (the
/// run failed, the process was killed) gives what it holds up to its last whole record.
pub fn read(path: &Path, partial: bool) -> Result<Recording, String> {
    let p = path.display();
    let mut data = vec![];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_to_end(&mut data))
        .map_err(|e| format!("cannot read {p}: {e}"))?;
    let first = data
        .iter()
        .position(|b| *b == b'\n')
        .ok_or(format!("{p}: not a dasmat recording"))?;
    if &data[..first] != b"dasmat-hil-recording 1" {
        return Err(format!("{p}: not a dasmat recording (version 1)"));
    }
    let second = first
        + 1
        + data[first + 1..]
            .iter()
            .position(|b| *b == b'\n')
            .ok_or(format!("{p}: no run header"))?;
    let run: RunHeader =
        serde_json::from_slice(&data[first + 1..second]).map_err(|e| format!("{p}: run header: {e}"))?;
    let mut at = second + 1;
    let mut rec = Recording {
        run,
        applied: vec![],
        frames: (0, 0),
        complete: false,
    };
    while at < data.len() {
        let Some(body) = (at + 11 <= data.len())
            .then(|| u16::from_le_bytes([data[at + 9], data[at + 10]]) as usize)
            .and_then(|len| data.get(at + 11..at + 11 + len))
        else {
            if partial {
                break;
            }
            return Err(format!("{p}: truncated record at byte {at}"));
        };
        let (kind, len) = (data[at], body.len());
        match kind {
            0 => rec.frames.0 += 1,
            1 => rec.frames.1 += 1,
            2 => rec.applied.push(
                body.chunks_exact(8)
                    .map(|c| f64::from_le_bytes(c.try_into().unwrap_or([0; 8])))
                    .collect(),
            ),
            3 => rec.complete = true,
            k => return Err(format!("{p}: unknown record kind {k} at byte {at}")),
        }
        at += 11 + len;
    }
    if !rec.complete && !partial {
        return Err(format!(
            "{p}: the recording has no end mark (the run did not finish); `dasmat replay --partial` replays what it holds"
        ));
    }
    Ok(rec)
}

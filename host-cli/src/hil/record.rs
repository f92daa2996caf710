//! Session recordings: every frame in both directions and every applied command, with the run
//! they belong to; `dasmat replay` re-runs the simulation against the applied commands.
//!
//! File (version 2, `docs/file-formats.md`): the line `dasmat-hil-recording 2 crc32c=XXXXXXXX`
//! (the CRC-32C of the next line, 8 hex digits), one line of JSON (the run), then records
//! `[kind u8][seq u32][time f64][len u16][bytes][crc u32]` (little-endian), `seq` counting the
//! records from 0 and `crc` the CRC-32C of the record's bytes before it: kind 0 a frame sent,
//! 1 bytes received, 2 applied command deviations (f64 each; `time` holds the control step),
//! 3 the end (its bytes: the CRC-32C of every byte of the file before this record). A damaged,
//! shortened, reordered or extended file is refused with the position of the damage.

use dasmat_core::link::{crc32c, crc32c_update};
use serde::{Deserialize, Serialize};
use std::io::{BufWriter, Read, Write};
use std::path::Path;

/// The first word of a recording's first line.
const MAGIC: &str = "dasmat-hil-recording";
/// The format version written.
pub const VERSION: u32 = 2;
/// Bytes of a record before its payload: kind, sequence number, time, length.
const RECORD_HEAD: usize = 1 + 4 + 8 + 2;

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

impl RunHeader {
    /// Checks the values a replay depends on; the error says which is wrong.
    pub fn check(&self) -> Result<(), String> {
        let pos = |v: f64| v.is_finite() && v > 0.0;
        if !pos(self.dt) {
            return Err(format!("the step dt must be a positive number, got {}", self.dt));
        }
        if !pos(self.period) || self.period < self.dt {
            return Err(format!(
                "the control period must be a positive number of at least the step {} s, got {}",
                self.dt, self.period
            ));
        }
        let k = self.period / self.dt;
        if (k - k.round()).abs() > 1e-6 * k.max(1.0) {
            return Err(format!(
                "the control period {} s is not a whole number of steps of {} s",
                self.period, self.dt
            ));
        }
        if !(self.record_dt.is_finite() && self.record_dt >= 0.0) {
            return Err(format!(
                "the recording interval must be a number ≥ 0, got {}",
                self.record_dt
            ));
        }
        if let Some(i) = self.x0.iter().position(|v| !v.is_finite()) {
            return Err(format!("initial state element {i} is {}", self.x0[i]));
        }
        if let Some(i) = self.u0.iter().position(|v| !v.is_finite()) {
            return Err(format!("trim control {i} is {}", self.u0[i]));
        }
        Ok(())
    }
}

/// Writes a recording.
pub struct Recorder {
    /// `NAME.partial` while it is written, held by this run ([`crate::fileio::partial`]).
    out: BufWriter<crate::fileio::partial::PartialFile>,
    path: String,
    placed: bool,
    seq: u32,
    /// CRC-32C state over every byte written so far.
    file_crc: u32,
    finished: bool,
}

impl Recorder {
    /// Creates the file and writes the header. The recording is written as `NAME.partial` and
    /// renamed to `NAME` when it ends ([`Recorder::finish`]) or is flushed after a failed run
    /// ([`Recorder::flush`]): an older recording of that name stays whole until then, and a
    /// killed run leaves `NAME.partial` (`dasmat replay --partial` reads it).
    pub fn create(path: &Path, run: &RunHeader) -> Result<Self, String> {
        let f = crate::fileio::partial::PartialFile::create(path).map_err(|e| format!("the recording: {e}"))?;
        let head = serde_json::to_string(run).map_err(|e| e.to_string())?;
        let lines = format!("{MAGIC} {VERSION} crc32c={:08x}\n{head}\n", crc32c(head.as_bytes()));
        let mut r = Self {
            out: BufWriter::new(f),
            path: path.display().to_string(),
            placed: false,
            seq: 0,
            file_crc: 0xFFFF_FFFF,
            finished: false,
        };
        r.write(lines.as_bytes())?;
        Ok(r)
    }
    fn write(&mut self, b: &[u8]) -> Result<(), String> {
        self.file_crc = crc32c_update(self.file_crc, b);
        self.out
            .write_all(b)
            .map_err(|e| format!("writing the recording {}: {e}", self.path))
    }
    fn put(&mut self, kind: u8, time: f64, bytes: &[u8]) -> Result<(), String> {
        let len = u16::try_from(bytes.len()).map_err(|_| format!("{}: a record is too long", self.path))?;
        let mut rec = Vec::with_capacity(RECORD_HEAD + bytes.len() + 4);
        rec.push(kind);
        rec.extend_from_slice(&self.seq.to_le_bytes());
        rec.extend_from_slice(&time.to_le_bytes());
        rec.extend_from_slice(&len.to_le_bytes());
        rec.extend_from_slice(bytes);
        let crc = crc32c(&rec);
        rec.extend_from_slice(&crc.to_le_bytes());
        self.seq = self.seq.wrapping_add(1);
        self.write(&rec)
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
    /// Flushes what was written without ending the file (a run that failed: `dasmat replay
    /// --partial` replays it).
    pub fn flush(&mut self) -> Result<(), String> {
        self.out
            .flush()
            .map_err(|e| format!("writing the recording {}: {e}", self.path))?;
        self.out.get_mut().place().map_err(|e| format!("the recording: {e}"))?;
        self.placed = true;
        Ok(())
    }
    /// After a failed run, for every protocol: flushes the recording (without its end mark) and
    /// says where the flight so far is (`dasmat replay --partial`), or why it is not; a line
    /// to append to the run's error.
    pub fn keep_partial(&mut self) -> String {
        match self.flush() {
            Ok(()) => format!(
                "\nthe recording {} holds the flight up to here: `dasmat replay --partial {} -o FILE.csv` gives its trajectory",
                self.path, self.path
            ),
            Err(e) => format!("\n{e}"),
        }
    }
    /// Ends (with the file's checksum) and flushes the file; a second call does nothing.
    pub fn finish(&mut self) -> Result<(), String> {
        if self.finished {
            return Ok(());
        }
        let crc = self.file_crc ^ 0xFFFF_FFFF;
        self.put(3, 0.0, &crc.to_le_bytes())?;
        self.finished = true;
        self.flush()
    }
}

impl Drop for Recorder {
    /// A run that ended by an error anywhere (a failed handshake too) puts what it recorded in
    /// place, without the end record (`dasmat replay --partial` reads it); only a killed
    /// process leaves `NAME.partial`.
    fn drop(&mut self) {
        if !self.placed {
            let _ = self.flush();
        }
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
    /// With `partial`: where and how the recording is damaged (what was read stops there).
    pub damage: Option<String>,
}

/// How to read a recording.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ReadOptions {
    /// Give what a recording holds up to its end or its first damage instead of refusing it.
    pub partial: bool,
    /// Read a version-1 recording (no checksums: its damage cannot be seen).
    pub unverified: bool,
}

/// Reads a recording, checking its header, every record's checksum and sequence number, the
/// order of the applied commands and the file's checksum. With `partial`, a recording that stops
/// early (the run failed, the process was killed) or is damaged gives what it holds up to its
/// last whole, intact record.
pub fn read(path: &Path, opt: ReadOptions) -> Result<Recording, String> {
    let p = path.display();
    let mut data = vec![];
    std::fs::File::open(path)
        .and_then(|mut f| f.read_to_end(&mut data))
        .map_err(|e| format!("cannot read {p}: {e}"))?;
    let first = data
        .iter()
        .take(200)
        .position(|b| *b == b'\n')
        .ok_or(format!("{p}: not a dasmat recording (no `{MAGIC}` line)"))?;
    let line = String::from_utf8_lossy(&data[..first]).into_owned();
    let mut words = line.split(' ');
    if words.next() != Some(MAGIC) {
        return Err(format!("{p}: not a dasmat recording (no `{MAGIC}` line)"));
    }
    let version = words.next().unwrap_or("");
    let second = first
        + 1
        + data[first + 1..]
            .iter()
            .position(|b| *b == b'\n')
            .ok_or(format!("{p}: no run header (the file ends in its first lines)"))?;
    let json = &data[first + 1..second];
    match version {
        "2" => {
            let want = words.next().and_then(|w| w.strip_prefix("crc32c="));
            let want = want.and_then(|h| u32::from_str_radix(h, 16).ok()).ok_or(format!(
                "{p}: the first line `{line}` lacks the header checksum `crc32c=XXXXXXXX`"
            ))?;
            if crc32c(json) != want {
                return Err(format!(
                    "{p}: the run header (line 2, bytes {}–{}) is damaged: its checksum does not match; the recording cannot be replayed",
                    first + 1,
                    second
                ));
            }
        }
        "1" if opt.unverified => return read_v1(path, &data, second, opt.partial),
        "1" => {
            return Err(format!(
                "{p}: a version-1 recording carries no checksums, so damage in it cannot be seen; record the session again, or replay it as it is with --unverified"
            ))
        }
        v => {
            return Err(format!(
                "{p}: recording version {v}; this dasmat reads versions 1 and {VERSION}"
            ))
        }
    }
    let run: RunHeader = serde_json::from_slice(json).map_err(|e| format!("{p}: run header: {e}"))?;
    run.check().map_err(|e| format!("{p}: run header: {e}"))?;
    let mut rec = Recording {
        run,
        applied: vec![],
        frames: (0, 0),
        complete: false,
        damage: None,
    };
    let mut at = second + 1;
    let mut seq = 0u32;
    let mut last_t = 0.0;
    let controls = rec.run.u0.len();
    while at < data.len() {
        let damage = match record_at(&data, at, seq) {
            Err(what) => Some(what),
            Ok((kind, time, body)) => {
                let bad = check_record(&mut rec, &data, at, kind, time, body, controls);
                if bad.is_none() {
                    last_t = rec.applied.len().saturating_sub(1) as f64 * rec.run.period;
                    at += RECORD_HEAD + body.len() + 4;
                }
                bad
            }
        };
        if let Some(what) = damage {
            let here = format!(
                "{p}: damaged at byte {at} (record {seq}, after {} control samples, t = {last_t} s): {what}",
                rec.applied.len()
            );
            if opt.partial {
                rec.damage = Some(here);
                break;
            }
            return Err(format!(
                "{here}; `dasmat replay --partial` replays the {} control samples before the damage",
                rec.applied.len()
            ));
        }
        if rec.complete {
            break;
        }
        seq = seq.wrapping_add(1);
    }
    if !rec.complete && !opt.partial {
        return Err(format!(
            "{p}: the recording has no end mark (the run did not finish; it ends at byte {}, after {} control samples); `dasmat replay --partial` replays what it holds",
            data.len(),
            rec.applied.len()
        ));
    }
    Ok(rec)
}

/// Takes one intact record into `rec`; what is wrong with it, if anything.
fn check_record(
    rec: &mut Recording,
    data: &[u8],
    at: usize,
    kind: u8,
    time: f64,
    body: &[u8],
    controls: usize,
) -> Option<String> {
    match kind {
        0 => rec.frames.0 += 1,
        1 => rec.frames.1 += 1,
        2 => {
            let step = rec.applied.len();
            let values: Vec<f64> = body
                .chunks_exact(8)
                .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
                .collect();
            if body.len() != 8 * controls {
                return Some(format!(
                    "an applied command of {} bytes, not {} ({controls} controls)",
                    body.len(),
                    8 * controls
                ));
            }
            if time != step as f64 {
                return Some(format!("the applied command of step {time}, where step {step} was due"));
            }
            if let Some(i) = values.iter().position(|v| !v.is_finite()) {
                return Some(format!("control {i} of step {step} is {}", values[i]));
            }
            rec.applied.push(values);
        }
        3 => {
            let end = at + RECORD_HEAD + body.len() + 4;
            if body != crc32c(&data[..at]).to_le_bytes() {
                return Some("the end mark's file checksum does not match (bytes were changed)".into());
            }
            if end != data.len() {
                return Some(format!("{} bytes follow the end mark", data.len() - end));
            }
            rec.complete = true;
        }
        k => return Some(format!("unknown record kind {k}")),
    }
    None
}

/// The record at byte `at`, which must be record number `seq`: (kind, time, payload), or what is
/// wrong with it.
fn record_at(data: &[u8], at: usize, seq: u32) -> Result<(u8, f64, &[u8]), String> {
    let head = data.get(at..at + RECORD_HEAD).ok_or(format!(
        "the file ends inside a record header ({} bytes left)",
        data.len() - at
    ))?;
    let len = u16::from_le_bytes([head[13], head[14]]) as usize;
    let whole = data.get(at..at + RECORD_HEAD + len + 4).ok_or(format!(
        "the file ends inside a record (it claims {len} bytes, {} are left)",
        data.len() - at - RECORD_HEAD
    ))?;
    let (body, crc) = whole.split_at(RECORD_HEAD + len);
    if crc32c(body) != u32::from_le_bytes([crc[0], crc[1], crc[2], crc[3]]) {
        return Err("checksum mismatch (bytes were changed, lost or inserted)".into());
    }
    let got = u32::from_le_bytes([head[1], head[2], head[3], head[4]]);
    if got != seq {
        return Err(format!(
            "record number {got} where {seq} was due (records were dropped, duplicated or reordered)"
        ));
    }
    let time = f64::from_le_bytes([
        head[5], head[6], head[7], head[8], head[9], head[10], head[11], head[12],
    ]);
    Ok((head[0], time, &body[RECORD_HEAD..]))
}

/// Reads a version-1 recording (no checksums, no sequence numbers), checking its structure only.
fn read_v1(path: &Path, data: &[u8], second: usize, partial: bool) -> Result<Recording, String> {
    let p = path.display();
    let first = data.iter().position(|b| *b == b'\n').unwrap_or(0);
    let run: RunHeader =
        serde_json::from_slice(&data[first + 1..second]).map_err(|e| format!("{p}: run header: {e}"))?;
    run.check().map_err(|e| format!("{p}: run header: {e}"))?;
    let mut at = second + 1;
    let mut rec = Recording {
        run,
        applied: vec![],
        frames: (0, 0),
        complete: false,
        damage: None,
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
                    .map(|c| f64::from_le_bytes([c[0], c[1], c[2], c[3], c[4], c[5], c[6], c[7]]))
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

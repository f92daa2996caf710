//! The flight-computer link protocol, shared by the simulator and the firmware: no heap, no
//! panics, fixed buffers.
//!
//! A frame on the wire is COBS-encoded and ends with a 0x00 byte. Decoded, it is
//!
//! | bytes | field |
//! |---|---|
//! | 1 | protocol version ([`PROTOCOL_VERSION`]) |
//! | 1 | message type (1 handshake, 2 sensor, 3 actuator, 4 status, 5 time sync, 6 command) |
//! | 4 | session id (changes when either side restarts) |
//! | 4 | sequence number |
//! | 8 | simulation step index |
//! | 8 | simulation time (s, f64) |
//! | n | payload ([`messages`]) |
//! | 4 | CRC-32C of everything before it |
//!
//! Every multi-byte field is little-endian. The simulator sends a status frame (its counters)
//! about once a second of simulated time, and the flight computer answers with its own, so
//! faults seen on either side reach the run's report. The [`Decoder`] takes any byte stream — truncated,
//! corrupted, garbage, oversized — and yields frames or counts errors ([`Counters`]).

mod cobs;
mod crc32c;
pub mod messages;

pub use cobs::{decode as cobs_decode, encode as cobs_encode, max_encoded_len, CobsError};
pub use crc32c::{crc32c, update as crc32c_update};
pub use messages::{
    nav_flags, ActuatorFrame, Command, Counters, Handshake, Message, NavSample, SensorFrame, TimeSync, MAX_ACTUATORS,
};

use messages::{read_payload, write_payload, Writer};

/// Protocol version.
pub const PROTOCOL_VERSION: u8 = 4;
/// Header length (bytes).
pub const HEADER_LEN: usize = 26;
/// Largest payload (bytes).
pub const MAX_PAYLOAD: usize = 112;
/// Largest decoded frame: header, payload, CRC.
pub const MAX_FRAME: usize = HEADER_LEN + MAX_PAYLOAD + 4;
/// Largest frame on the wire, delimiter included.
pub const MAX_WIRE: usize = max_encoded_len(MAX_FRAME) + 1;

/// The schema the message layouts follow; its CRC-32C is exchanged in the handshake so two
/// sides built from different layouts refuse each other.
pub const SCHEMA: &str = "v4 hdr:u8,u8,u32,u32,u64,f64 crc32c|1:u8,u32,u8,f32|2:f32x3,f32x3,f32x7,f32x3,f32x3,f32x3,f32x4,u8|3:u64,u8,f32xN<=8|4:u32x9|5:f64,f64|6:u8,f32,u8,f32xN<=8";

/// CRC-32C of [`SCHEMA`].
pub fn schema_hash() -> u32 {
    crc32c(SCHEMA.as_bytes())
}

/// The header of a frame.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Header {
    /// Session id of the sender.
    pub session: u32,
    /// Sequence number of the sender.
    pub seq: u32,
    /// Simulation step index.
    pub step: u64,
    /// Simulation time (s).
    pub time: f64,
}

/// Why a frame could not be made or read.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FrameError {
    /// The output buffer is too small.
    Overflow,
    /// COBS coding broken.
    Cobs,
    /// CRC mismatch.
    Crc,
    /// Too short for a header and CRC, wrong version, unknown type or bad payload.
    Malformed,
    /// More bytes than a frame can have before a delimiter.
    Oversize,
}

impl core::fmt::Display for FrameError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.write_str(match self {
            Self::Overflow => "the frame does not fit the buffer",
            Self::Cobs => "broken COBS coding",
            Self::Crc => "CRC mismatch",
            Self::Malformed => "malformed frame (length, version, type or payload)",
            Self::Oversize => "oversized frame",
        })
    }
}

/// Encodes a message into `out` as a wire frame (COBS, with the trailing 0x00); returns its
/// length.
pub fn encode(header: &Header, msg: &Message, out: &mut [u8]) -> Result<usize, FrameError> {
    let mut raw = [0u8; MAX_FRAME];
    let mut w = Writer {
        buf: &mut raw,
        at: 0,
        ok: true,
    };
    w.u8(PROTOCOL_VERSION);
    w.u8(msg.kind());
    w.u32(header.session);
    w.u32(header.seq);
    w.u64(header.step);
    w.f64(header.time);
    write_payload(&mut w, msg);
    let (n, ok) = (w.at, w.ok);
    if !ok || n + 4 > MAX_FRAME {
        return Err(FrameError::Overflow);
    }
    let crc = crc32c(&raw[..n]);
    raw[n..n + 4].copy_from_slice(&crc.to_le_bytes());
    let len = cobs::encode(&raw[..n + 4], out).map_err(|_| FrameError::Overflow)?;
    *out.get_mut(len).ok_or(FrameError::Overflow)? = 0;
    Ok(len + 1)
}

/// Reads a decoded (un-COBSed) frame.
pub fn parse(raw: &[u8]) -> Result<(Header, Message), FrameError> {
    if raw.len() < HEADER_LEN + 4 {
        return Err(FrameError::Malformed);
    }
    let (body, crc) = raw.split_at(raw.len() - 4);
    let crc = u32::from_le_bytes([crc[0], crc[1], crc[2], crc[3]]);
    if crc32c(body) != crc {
        return Err(FrameError::Crc);
    }
    let mut r = messages::Reader {
        buf: body,
        at: 0,
        ok: true,
    };
    let (version, kind) = (r.u8(), r.u8());
    let header = Header {
        session: r.u32(),
        seq: r.u32(),
        step: r.u64(),
        time: r.f64(),
    };
    if !r.ok {
        return Err(FrameError::Malformed);
    }
    let payload = body.get(HEADER_LEN..).unwrap_or(&[]);
    if version != PROTOCOL_VERSION {
        // A peer of another protocol version: only its handshake is understood (its first
        // fields are the same in every version), so that the mismatch can be reported.
        return match messages::read_handshake_any_version(kind, payload) {
            Some(m) => Ok((header, m)),
            None => Err(FrameError::Malformed),
        };
    }
    let msg = read_payload(kind, payload).ok_or(FrameError::Malformed)?;
    Ok((header, msg))
}

/// A streaming decoder: feed it bytes, one at a time or in slices; it never allocates and never
/// panics, and counts every kind of error.
#[derive(Clone, Debug)]
pub struct Decoder {
    buf: heapless::Vec<u8, MAX_WIRE>,
    overflow: bool,
    bad_since_good: bool,
    /// The counters.
    pub counters: Counters,
}

impl Default for Decoder {
    fn default() -> Self {
        Self {
            buf: heapless::Vec::new(),
            overflow: false,
            bad_since_good: false,
            counters: Counters::default(),
        }
    }
}

impl Decoder {
    /// A fresh decoder.
    pub fn new() -> Self {
        Self::default()
    }

    /// Takes one byte; at a frame's end returns the frame or the error (already counted).
    pub fn push(&mut self, byte: u8) -> Option<Result<(Header, Message), FrameError>> {
        if byte != 0 {
            self.take_run(&[byte]);
            return None;
        }
        self.end_frame()
    }

    /// Takes bytes of a frame, none of them a delimiter: as many as the frame buffer holds,
    /// the frame marked oversize if there are more.
    #[inline]
    fn take_run(&mut self, run: &[u8]) {
        let room = self.buf.capacity().saturating_sub(self.buf.len());
        let fits = run.get(..room).unwrap_or(run);
        // Cannot fail: `fits` is at most the room left.
        let _ = self.buf.extend_from_slice(fits);
        if fits.len() < run.len() {
            self.overflow = true;
        }
    }

    /// A delimiter: the end of a frame (or of an empty one between delimiters).
    fn end_frame(&mut self) -> Option<Result<(Header, Message), FrameError>> {
        let overflow = self.overflow;
        self.overflow = false;
        if self.buf.is_empty() && !overflow {
            return None;
        }
        let result = if overflow {
            Err(FrameError::Oversize)
        } else {
            let mut raw = [0u8; MAX_WIRE];
            match cobs::decode(&self.buf, &mut raw) {
                Ok(n) => parse(raw.get(..n).unwrap_or(&[])),
                Err(_) => Err(FrameError::Cobs),
            }
        };
        self.buf.clear();
        let c = &mut self.counters;
        match &result {
            Ok(_) => {
                c.frames = c.frames.wrapping_add(1);
                if self.bad_since_good {
                    c.resyncs = c.resyncs.wrapping_add(1);
                    self.bad_since_good = false;
                }
            }
            Err(e) => {
                self.bad_since_good = true;
                let slot = match e {
                    FrameError::Crc => &mut c.crc_errors,
                    FrameError::Cobs => &mut c.cobs_errors,
                    FrameError::Oversize => &mut c.oversize,
                    FrameError::Malformed | FrameError::Overflow => &mut c.malformed,
                };
                *slot = slot.wrapping_add(1);
            }
        }
        Some(result)
    }

    /// Ends a unit of the transport (a UDP datagram, which holds whole frames): a frame left
    /// without its delimiter is counted as a COBS error and dropped, so that the next unit
    /// starts clean. Returns whether there was one.
    pub fn end_unit(&mut self) -> bool {
        let cut = !self.buf.is_empty() || self.overflow;
        if cut {
            self.buf.clear();
            self.overflow = false;
            self.bad_since_good = true;
            self.counters.cobs_errors = self.counters.cobs_errors.wrapping_add(1);
        }
        cut
    }

    /// Counts a unit of the transport dropped whole because it is longer than any the link sends
    /// (an oversized datagram), and starts clean.
    pub fn count_oversize_unit(&mut self) {
        self.buf.clear();
        self.overflow = false;
        self.bad_since_good = true;
        self.counters.oversize = self.counters.oversize.wrapping_add(1);
    }

    /// Takes a slice of bytes, calling `on_frame` for each complete good frame; returns how many
    /// frames (good or bad) ended in it.
    pub fn feed(&mut self, bytes: &[u8], mut on_frame: impl FnMut(Header, Message)) -> usize {
        // Run by run between delimiters, as `push` byte by byte would (one copy per run, not a
        // call per byte).
        let mut ended = 0;
        let mut rest = bytes;
        while !rest.is_empty() {
            let end = rest.iter().position(|&b| b == 0);
            self.take_run(rest.get(..end.unwrap_or(rest.len())).unwrap_or(&[]));
            let Some(end) = end else { break };
            rest = rest.get(end + 1..).unwrap_or(&[]);
            if let Some(r) = self.end_frame() {
                ended += 1;
                if let Ok((h, m)) = r {
                    on_frame(h, m);
                }
            }
        }
        ended
    }
}

//! MAVLink 2 framing: the packet layout, CRC-16/MCRF4XX (X.25) with each message's CRC_EXTRA,
//! payload truncation, and a stream parser that never panics on any byte stream.
//!
//! Packet: `0xFD len incompat compat seq sysid compid msgid[3 LE] payload[len] crc[2 LE]`, plus a
//! 13-byte signature when `incompat & 1`. The CRC runs over every byte after the 0xFD and then
//! the message's CRC_EXTRA (a hash of its definition, so a definition mismatch reads as a bad
//! CRC). Trailing zero bytes of the payload are not sent (the first byte always is).

/// MAVLink 2 start byte.
pub const STX_V2: u8 = 0xFD;
/// MAVLink 1 start byte (not spoken here; such packets are skipped and counted).
pub const STX_V1: u8 = 0xFE;
/// Header bytes after the start byte.
const HEADER: usize = 9;
/// Signature length when the packet is signed.
const SIGNATURE: usize = 13;
/// Largest packet: 10 header + 255 payload + 2 CRC + 13 signature.
pub const MAX_PACKET: usize = 280;

/// CRC-16/MCRF4XX: one byte accumulated into `crc`.
pub fn crc_accumulate(crc: u16, b: u8) -> u16 {
    let mut t = b ^ (crc & 0xFF) as u8;
    t ^= t << 4;
    (crc >> 8) ^ ((t as u16) << 8) ^ ((t as u16) << 3) ^ ((t as u16) >> 4)
}

/// CRC-16/MCRF4XX of `bytes` (initial value 0xFFFF).
pub fn crc16(bytes: &[u8]) -> u16 {
    bytes.iter().fold(0xFFFF, |c, &b| crc_accumulate(c, b))
}

/// Who sends a packet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Source {
    /// System id.
    pub system: u8,
    /// Component id.
    pub component: u8,
}

/// A received packet.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Packet {
    /// Sender's sequence number.
    pub seq: u8,
    /// Sender.
    pub source: Source,
    /// Message id.
    pub msgid: u32,
    /// Payload as sent (maybe truncated; readers extend it with zeros).
    pub payload: Vec<u8>,
}

/// Appends one MAVLink 2 packet to `out`.
pub fn encode(out: &mut Vec<u8>, seq: u8, source: Source, msgid: u32, crc_extra: u8, payload: &[u8]) {
    let mut len = payload.len().min(255);
    while len > 1 && payload[len - 1] == 0 {
        len -= 1;
    }
    let start = out.len();
    out.extend_from_slice(&[
        STX_V2,
        len as u8,
        0,
        0,
        seq,
        source.system,
        source.component,
        msgid as u8,
        (msgid >> 8) as u8,
        (msgid >> 16) as u8,
    ]);
    out.extend_from_slice(&payload[..len]);
    let crc = crc_accumulate(crc16(&out[start + 1..]), crc_extra);
    out.extend_from_slice(&crc.to_le_bytes());
}

/// What the parser counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ParseCounters {
    /// Packets accepted.
    pub packets: u64,
    /// MAVLink 2 packets whose CRC did not match (corrupt, or another definition).
    pub crc_errors: u64,
    /// Packets of messages this side does not know (their CRC cannot be checked).
    pub unknown: u64,
    /// MAVLink 1 packets skipped.
    pub v1: u64,
    /// Bytes skipped while looking for a start byte.
    pub skipped_bytes: u64,
    /// Gaps in a sender's sequence numbers (packets lost on the way).
    pub seq_gaps: u64,
}

/// A byte-stream parser. `crc_extra(msgid)` gives the CRC_EXTRA of the messages it knows.
pub struct Parser {
    buf: Vec<u8>,
    last_seq: Option<u8>,
    /// The counters.
    pub counters: ParseCounters,
    crc_extra: fn(u32) -> Option<u8>,
}

impl Parser {
    /// A parser knowing the messages of `crc_extra`.
    pub fn new(crc_extra: fn(u32) -> Option<u8>) -> Self {
        Self {
            buf: Vec::with_capacity(2 * MAX_PACKET),
            last_seq: None,
            counters: ParseCounters::default(),
            crc_extra,
        }
    }

    /// Feeds bytes; `f` gets every valid packet of a known message, in order.
    pub fn feed(&mut self, bytes: &[u8], mut f: impl FnMut(Packet)) {
        self.buf.extend_from_slice(bytes);
        let mut at = 0;
        loop {
            // Look for a start byte.
            let Some(off) = self.buf[at..].iter().position(|&b| b == STX_V2 || b == STX_V1) else {
                self.counters.skipped_bytes += (self.buf.len() - at) as u64;
                at = self.buf.len();
                break;
            };
            self.counters.skipped_bytes += off as u64;
            at += off;
            let rest = &self.buf[at..];
            if rest.len() < 2 {
                break;
            }
            let len = rest[1] as usize;
            // A packet this side cannot check (a message it does not know) is skipped by its
            // length only when another packet starts right after it (so it waits for that
            // byte); otherwise its start byte was noise, and a claimed length could hide real
            // packets.
            let framed = |total: usize| matches!(rest[total], STX_V2 | STX_V1);
            if rest[0] == STX_V1 {
                // v1: STX len seq sys comp msgid payload crc[2]; the same CRC_EXTRA.
                let total = 6 + len + 2;
                if rest.len() <= total {
                    break;
                }
                let ok = match (self.crc_extra)(rest[5] as u32) {
                    Some(extra) => {
                        let crc = crc_accumulate(crc16(&rest[1..6 + len]), extra);
                        crc == u16::from_le_bytes([rest[6 + len], rest[7 + len]])
                    }
                    None => framed(total),
                };
                if ok {
                    self.counters.v1 += 1;
                    at += total;
                } else {
                    self.counters.skipped_bytes += 1;
                    at += 1;
                }
                continue;
            }
            if rest.len() < 1 + HEADER {
                break;
            }
            if rest[2] & !1 != 0 {
                // Only the signing flag is defined: this start byte begins no packet.
                self.counters.skipped_bytes += 1;
                at += 1;
                continue;
            }
            let signed = rest[2] & 1 != 0;
            let total = 1 + HEADER + len + 2 + if signed { SIGNATURE } else { 0 };
            if rest.len() < total {
                break;
            }
            let known = (self.crc_extra)(rest[7] as u32 | (rest[8] as u32) << 8 | (rest[9] as u32) << 16);
            if known.is_none() && rest.len() == total {
                break;
            }
            let msgid = rest[7] as u32 | (rest[8] as u32) << 8 | (rest[9] as u32) << 16;
            let Some(extra) = (self.crc_extra)(msgid) else {
                if framed(total) {
                    self.counters.unknown += 1;
                    at += total;
                } else {
                    self.counters.skipped_bytes += 1;
                    at += 1;
                }
                continue;
            };
            let body_end = 1 + HEADER + len;
            let crc = crc_accumulate(crc16(&rest[1..body_end]), extra);
            let got = u16::from_le_bytes([rest[body_end], rest[body_end + 1]]);
            if crc != got {
                // Not a packet after all, or a damaged one: look again from the next byte.
                self.counters.crc_errors += 1;
                at += 1;
                continue;
            }
            let seq = rest[4];
            if let Some(last) = self.last_seq {
                let gap = seq.wrapping_sub(last).wrapping_sub(1);
                if gap != 0 && gap < 128 {
                    self.counters.seq_gaps += gap as u64;
                }
            }
            self.last_seq = Some(seq);
            self.counters.packets += 1;
            let p = Packet {
                seq,
                source: Source {
                    system: rest[5],
                    component: rest[6],
                },
                msgid,
                payload: rest[1 + HEADER..body_end].to_vec(),
            };
            at += total;
            f(p);
        }
        self.buf.drain(..at);
        // A stream of garbage never grows the buffer past one packet.
        if self.buf.len() > MAX_PACKET {
            let cut = self.buf.len() - MAX_PACKET;
            self.counters.skipped_bytes += cut as u64;
            self.buf.drain(..cut);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crc_matches_the_mcrf4xx_check_value() {
        // CRC-16/MCRF4XX check value over "123456789".
        assert_eq!(crc16(b"123456789"), 0x6F91);
    }

    #[test]
    fn round_trip_truncation_and_garbage() {
        let src = Source {
            system: 1,
            component: 51,
        };
        let mut payload = vec![7u8, 0, 3, 0, 0, 0];
        let mut wire = vec![0x55, 0xFD, 0x00];
        encode(&mut wire, 9, src, 0, 50, &payload);
        assert_eq!(wire[3 + 1], 3, "trailing zeros are not sent");
        encode(&mut wire, 10, src, 0, 50, &payload);
        let mut p = Parser::new(|id| (id == 0).then_some(50));
        let mut got = vec![];
        for chunk in wire.chunks(3) {
            p.feed(chunk, |pk| got.push(pk));
        }
        assert_eq!(got.len(), 2);
        payload.truncate(3);
        assert_eq!(got[0].payload, payload);
        assert_eq!((got[0].seq, got[1].seq), (9, 10));
        assert_eq!(p.counters.seq_gaps, 0);
        // A flipped bit is a CRC error, and the next packet is still found.
        let mut bad = vec![];
        encode(&mut bad, 11, src, 0, 50, &[1, 2, 3]);
        bad[11] ^= 4;
        encode(&mut bad, 12, src, 0, 50, &[1, 2, 3]);
        let mut n = 0;
        p.feed(&bad, |_| n += 1);
        assert_eq!((n, p.counters.crc_errors), (1, 1));
        // Sequence 11 never arrived intact: one gap.
        assert_eq!(p.counters.seq_gaps, 1);
    }

    #[test]
    fn random_garbage_between_packets_never_panics_and_loses_little() {
        // 2000 packets, each after 0–400 random bytes, fed in random-sized chunks.
        let mut x = 0x2545_F491_4F6C_DD1Du64;
        let mut rnd = move || {
            x ^= x << 13;
            x ^= x >> 7;
            x ^= x << 17;
            x
        };
        let src = Source {
            system: 1,
            component: 1,
        };
        let mut wire = vec![];
        for k in 0..2000u32 {
            for _ in 0..rnd() % 400 {
                wire.push(rnd() as u8);
            }
            let payload: Vec<u8> = (0..1 + rnd() % 60).map(|_| rnd() as u8).collect();
            encode(&mut wire, k as u8, src, 93, 47, &payload);
        }
        let mut p = Parser::new(|id| (id == 93).then_some(47));
        let mut got = 0u32;
        let mut at = 0;
        while at < wire.len() {
            let n = (1 + rnd() % 300) as usize;
            let end = (at + n).min(wire.len());
            p.feed(&wire[at..end], |pk| {
                if pk.source == src && pk.msgid == 93 {
                    got += 1;
                }
            });
            at = end;
        }
        // Noise that happens to frame as an unchecked packet followed by a start byte can
        // still hide the packet after it, rarely.
        assert!(got >= 1990, "{got} of 2000 found; {:?}", p.counters);
        assert!(p.counters.skipped_bytes > 300_000, "{:?}", p.counters);
    }
}

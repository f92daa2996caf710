//! The link protocol: CRC-32C and COBS against their published examples, every message round
//! trip, and the decoder on millions of random, corrupted and mixed streams: it never panics,
//! never accepts a damaged frame, and counts what it rejects.

use dasmat_core::link::{
    cobs_decode, cobs_encode, crc32c, encode, schema_hash, ActuatorFrame, Counters, Decoder, FrameError, Handshake,
    Header, Message, SensorFrame, TimeSync, MAX_WIRE, PROTOCOL_VERSION,
};
use dasmat_core::random::Rng;

#[test]
fn crc32c_check_value() {
    // The standard check value of CRC-32C (iSCSI).
    assert_eq!(crc32c(b"123456789"), 0xE306_9283);
    assert_eq!(crc32c(b""), 0);
    assert_ne!(schema_hash(), 0);
}

#[test]
fn cobs_examples() {
    let cases: Vec<(Vec<u8>, Vec<u8>)> = vec![
        (vec![0x00], vec![0x01, 0x01]),
        (vec![0x00, 0x00], vec![0x01, 0x01, 0x01]),
        (vec![0x11, 0x22, 0x00, 0x33], vec![0x03, 0x11, 0x22, 0x02, 0x33]),
        (vec![0x11, 0x00, 0x00, 0x00], vec![0x02, 0x11, 0x01, 0x01, 0x01]),
        ((1..=254).collect(), std::iter::once(0xFF).chain(1..=254).collect()),
        ((0..=254).collect(), [0x01, 0xFF].into_iter().chain(1..=254).collect()),
        (
            (1..=255).collect(),
            std::iter::once(0xFF).chain(1..=254).chain([0x02, 0xFF]).collect(),
        ),
    ];
    for (raw, coded) in cases {
        let mut buf = [0u8; 600];
        let n = cobs_encode(&raw, &mut buf).unwrap();
        assert_eq!(&buf[..n], &coded[..], "encode {raw:02x?}");
        let mut back = [0u8; 600];
        let m = cobs_decode(&coded, &mut back).unwrap();
        assert_eq!(&back[..m], &raw[..]);
    }
    assert!(
        cobs_decode(&[0x05, 0x11], &mut [0u8; 10]).is_err(),
        "a code past the end"
    );
    assert!(cobs_encode(&[1, 2, 3], &mut [0u8; 2]).is_err(), "too small a buffer");
}

fn samples(rng: &mut Rng) -> Vec<Message> {
    let f = |rng: &mut Rng| (rng.uniform() * 200.0 - 100.0) as f32;
    vec![
        Message::Handshake(Handshake {
            version: PROTOCOL_VERSION,
            schema: schema_hash(),
            role: 1,
            period: 0.02,
        }),
        Message::Sensor(SensorFrame {
            specific_force: [f(rng), f(rng), f(rng)],
            rates: [f(rng), f(rng), f(rng)],
            static_pressure: 81_200.5,
            impact_pressure: 1_050.25,
            baro_altitude: 1828.8,
            ias: 41.1,
            tas: 45.0,
            alpha: 0.144,
            beta: -0.0147,
            attitude: [f(rng), f(rng), f(rng)],
            position: [f(rng), f(rng), f(rng)],
            velocity: [f(rng), f(rng), f(rng)],
            nav: dasmat_core::link::NavSample {
                loc_dots: f(rng) / 50.0,
                gs_dots: f(rng) / 50.0,
                vor_radial: 3.9,
                dme: 12_345.5,
                flags: dasmat_core::link::nav_flags::LOC | dasmat_core::link::nav_flags::DME,
            },
        }),
        Message::Actuator(ActuatorFrame {
            echo_step: rng.next_u64(),
            count: 6,
            commands: [f(rng), f(rng), f(rng), 0.0, 1800.0, 21.07, 0.0, 0.0],
        }),
        Message::Status(Counters {
            frames: 10,
            sent: 11,
            crc_errors: 1,
            cobs_errors: 2,
            oversize: 3,
            malformed: 4,
            resyncs: 5,
            rejected: 6,
            modes: 0x0001_0355,
        }),
        Message::TimeSync(TimeSync {
            sent: 12.5,
            echo: 12.25,
        }),
    ]
}

fn header(rng: &mut Rng, k: u32) -> Header {
    Header {
        session: 0xDA5_0001,
        seq: k,
        step: k as u64 * 3,
        time: k as f64 * 0.01 + rng.uniform() * 0.0,
    }
}

#[test]
fn every_message_round_trips() {
    let mut rng = Rng::new(1);
    let mut dec = Decoder::new();
    for (k, m) in samples(&mut rng).iter().enumerate() {
        let h = header(&mut rng, k as u32);
        let mut buf = [0u8; MAX_WIRE];
        let n = encode(&h, m, &mut buf).unwrap();
        assert_eq!(buf[n - 1], 0, "ends with the delimiter");
        assert!(!buf[..n - 1].contains(&0), "no zero inside");
        let mut got = vec![];
        dec.feed(&buf[..n], |hh, mm| got.push((hh, mm)));
        assert_eq!(got, vec![(h, *m)]);
    }
    assert_eq!(dec.counters.frames, 5);
    // A sensor frame's size on the wire.
    let mut buf = [0u8; MAX_WIRE];
    let n = encode(&Header::default(), &samples(&mut rng)[1], &mut buf).unwrap();
    println!("sensor frame: {n} bytes on the wire (max {MAX_WIRE})");
    assert!(n <= MAX_WIRE);
}

#[test]
fn random_and_corrupted_streams() {
    let mut rng = Rng::new(2026);
    let mut dec = Decoder::new();
    let mut inputs = 0u64;
    // 1. Pure garbage: 8 million random bytes, zeros included.
    let mut garbage = vec![0u8; 8_000_000];
    for b in garbage.iter_mut() {
        *b = (rng.next_u64() >> 56) as u8;
    }
    let mut accepted = 0;
    dec.feed(&garbage, |_, _| accepted += 1);
    inputs += garbage.len() as u64;
    assert_eq!(accepted, 0, "random bytes never pass the CRC");
    let c = dec.counters;
    assert!(
        c.cobs_errors + c.crc_errors + c.malformed + c.oversize > 10_000,
        "{c:?}"
    );

    // 2. Valid frames with garbage between them (each garbage run ends with a delimiter): every
    //    valid frame comes through, in order.
    let msgs = samples(&mut rng);
    let mut dec = Decoder::new();
    let mut stream = vec![];
    let mut sent = vec![];
    for k in 0..50_000u32 {
        let h = header(&mut rng, k);
        let m = msgs[k as usize % msgs.len()];
        let mut buf = [0u8; MAX_WIRE];
        let n = encode(&h, &m, &mut buf).unwrap();
        stream.extend_from_slice(&buf[..n]);
        sent.push((h, m));
        if rng.uniform() < 0.3 {
            for _ in 0..(rng.uniform() * 300.0) as usize {
                stream.push((rng.next_u64() >> 56) as u8);
            }
            stream.push(0);
        }
    }
    let mut got = vec![];
    dec.feed(&stream, |h, m| got.push((h, m)));
    inputs += 50_000;
    assert_eq!(got, sent, "all valid frames decoded, none invented");
    assert!(dec.counters.resyncs > 1000, "{:?}", dec.counters);

    // 3. Mutated frames: flipped bits, replaced, inserted and deleted bytes, truncation. None
    //    may decode to anything but the original.
    let mut false_accepts = 0;
    let mut intact = 0;
    let mut dec = Decoder::new();
    let trials = 2_000_000;
    for k in 0..trials {
        let h = header(&mut rng, k);
        let m = msgs[k as usize % msgs.len()];
        let mut buf = [0u8; MAX_WIRE];
        let n = encode(&h, &m, &mut buf).unwrap();
        let mut f = buf[..n - 1].to_vec();
        let edits = 1 + (rng.uniform() * 4.0) as usize;
        for _ in 0..edits {
            let at = (rng.uniform() * f.len() as f64) as usize;
            match (rng.uniform() * 5.0) as usize {
                0 => f[at] ^= 1 << (rng.next_u64() % 8),
                1 => f[at] = (rng.next_u64() >> 56) as u8,
                2 => f.insert(at, (rng.next_u64() >> 56) as u8),
                3 => {
                    f.remove(at);
                }
                _ => f.truncate(at),
            }
            if f.is_empty() {
                break;
            }
        }
        f.push(0);
        dec.feed(&f, |hh, mm| {
            if (hh, mm) == (h, m) {
                intact += 1;
            } else {
                false_accepts += 1;
            }
        });
        inputs += 1;
    }
    println!("decoder inputs: {inputs} (8 M random bytes, 50 k framed with garbage, {trials} mutated frames); mutated frames that still decoded intact: {intact}; false accepts: {false_accepts}");
    assert_eq!(false_accepts, 0);
    assert!(intact < trials as usize / 100, "mutations change frames");
}

#[test]
fn feeding_runs_decodes_what_pushing_bytes_decodes() {
    // `feed` takes the bytes between delimiters as runs; `push` one by one. On a stream of valid
    // frames, garbage, stray delimiters and runs longer than any frame, fed in chunks of random
    // length (a delimiter, a run or an oversize run cut anywhere), both must give the same
    // frames, errors and counters.
    let mut rng = Rng::new(17);
    let msgs = samples(&mut rng);
    let mut stream = vec![];
    for k in 0..20_000u32 {
        match (rng.uniform() * 4.0) as usize {
            0 | 1 => {
                let mut buf = [0u8; MAX_WIRE];
                let n = encode(&header(&mut rng, k), &msgs[k as usize % msgs.len()], &mut buf).unwrap();
                stream.extend_from_slice(&buf[..n]);
            }
            2 => stream.extend((0..(rng.uniform() * 40.0) as usize).map(|_| (rng.next_u64() >> 56) as u8)),
            _ => stream.extend(std::iter::repeat_n(
                0x5Au8,
                MAX_WIRE - 3 + (rng.uniform() * 6.0) as usize,
            )),
        }
    }
    let mut by_byte = Decoder::new();
    let mut want = vec![];
    for &b in &stream {
        if let Some(r) = by_byte.push(b) {
            want.push(r);
        }
    }
    let mut by_run = Decoder::new();
    let (mut got, mut ended, mut rest) = (vec![], 0, &stream[..]);
    while !rest.is_empty() {
        let n = ((rng.uniform() * 3000.0) as usize).clamp(1, rest.len());
        ended += by_run.feed(&rest[..n], |h, m| got.push(Ok((h, m))));
        rest = &rest[n..];
    }
    let good: Vec<_> = want.iter().filter(|r| r.is_ok()).cloned().collect();
    assert!(
        good.len() > 5_000 && want.len() > good.len() + 5_000,
        "{} of {}",
        good.len(),
        want.len()
    );
    assert_eq!(got, good, "the same frames");
    assert_eq!(ended, want.len(), "the same frame ends");
    assert_eq!(by_run.counters, by_byte.counters, "the same counts");
}

#[test]
fn oversized_input_is_counted_and_the_decoder_recovers() {
    let mut dec = Decoder::new();
    let long = vec![0x55u8; 5000];
    assert_eq!(dec.feed(&long, |_, _| {}), 0);
    assert!(matches!(dec.push(0), Some(Err(FrameError::Oversize))));
    let mut buf = [0u8; MAX_WIRE];
    let m = Message::TimeSync(TimeSync { sent: 1.0, echo: 0.5 });
    let n = encode(&Header::default(), &m, &mut buf).unwrap();
    let mut got = vec![];
    dec.feed(&buf[..n], |_, mm| got.push(mm));
    assert_eq!(got, vec![m]);
    assert_eq!(
        (dec.counters.oversize, dec.counters.resyncs, dec.counters.frames),
        (1, 1, 1)
    );
    // A frame with a bad version: intact CRC but refused.
    let mut raw = [0u8; 64];
    raw[0] = 9;
    raw[1] = 5;
    let crc = crc32c(&raw[..26 + 16]);
    raw[42..46].copy_from_slice(&crc.to_le_bytes());
    let mut wire = [0u8; 80];
    let k = cobs_encode(&raw[..46], &mut wire).unwrap();
    wire[k] = 0;
    assert!(matches!(dec.feed(&wire[..=k], |_, _| {}), 1));
    assert_eq!(dec.counters.malformed, 1);
}

#[test]
fn a_peer_of_another_protocol_version_is_understood_enough_to_be_refused() {
    // A handshake of protocol 1 (6-byte payload: version, schema, role; no period), framed by
    // hand: its mismatch must reach the simulator as a handshake, not as a malformed frame.
    let mut body = vec![1u8, 1];
    body.extend_from_slice(&7u32.to_le_bytes()); // session
    body.extend_from_slice(&1u32.to_le_bytes()); // seq
    body.extend_from_slice(&0u64.to_le_bytes()); // step
    body.extend_from_slice(&0f64.to_le_bytes()); // time
    body.push(1);
    body.extend_from_slice(&0x1234_5678u32.to_le_bytes());
    body.push(1);
    let crc = crc32c(&body);
    body.extend_from_slice(&crc.to_le_bytes());
    let mut wire = [0u8; MAX_WIRE];
    let n = cobs_encode(&body, &mut wire).unwrap();
    let mut d = Decoder::new();
    let mut got = vec![];
    d.feed(&wire[..n], |_, m| got.push(m));
    d.feed(&[0], |_, m| got.push(m));
    assert_eq!(
        got,
        vec![Message::Handshake(Handshake {
            version: 1,
            schema: 0x1234_5678,
            role: 1,
            period: 0.0,
        })]
    );
    // Its other messages are not understood: malformed.
    body[1] = 2;
    let crc = crc32c(&body[..body.len() - 4]);
    let l = body.len();
    body[l - 4..].copy_from_slice(&crc.to_le_bytes());
    let n = cobs_encode(&body, &mut wire).unwrap();
    let before = d.counters.malformed;
    d.feed(&wire[..n], |_, _| panic!("accepted"));
    d.feed(&[0], |_, _| panic!("accepted"));
    assert_eq!(d.counters.malformed, before + 1);
}

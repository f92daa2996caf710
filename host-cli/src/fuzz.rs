//! Bounded fuzzing of every reader of outside data, run by `cargo test` (seconds, not minutes):
//! seeded mutations (bit flips, byte changes, insertions, deletions, duplications, splices,
//! truncations) of a corpus of valid inputs, each mutant fed to the reader, which must return
//! (an error or a value) and never panic. The corpora are the project's own files (aircraft
//! definitions, DAVE-ML models, frames and recordings made here) and `tests/fuzz/<target>/` (inputs that
//! once broke a reader, kept as regression seeds). A panicking input is written to
//! `target/fuzz-failures/` and named in the failure.
//!
//! `DASMAT_FUZZ_SECONDS` sets the time per target (default 1.5 s), `DASMAT_FUZZ_SEED` the
//! generator's seed (default fixed, so a run is repeatable).

#![cfg(test)]

use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// A small deterministic generator (xorshift64*).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
}

fn root() -> PathBuf {
    let crate_dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    crate_dir.parent().unwrap_or(crate_dir).to_path_buf()
}

/// Bytes that parsers single out.
const SPECIAL: &[&[u8]] = &[
    b"\0", b"\"", b"[", b"]", b"=", b"\n", b"<", b">", b"/", b"nan", b"inf", b"-1e308", b"1e999", b"(", b")", b"::",
    b".", b"\xff", b"\xc3", b"0",
];

fn mutate(rng: &mut Rng, input: &[u8], corpus: &[Vec<u8>]) -> Vec<u8> {
    let mut v = input.to_vec();
    for _ in 0..1 + rng.below(4) {
        let n = v.len();
        match rng.below(8) {
            0 if n > 0 => {
                let i = rng.below(n);
                v[i] ^= 1 << rng.below(8);
            }
            1 if n > 0 => {
                let i = rng.below(n);
                v[i] = rng.next() as u8;
            }
            2 => {
                let i = rng.below(n + 1);
                let s = SPECIAL[rng.below(SPECIAL.len())];
                v.splice(i..i, s.iter().copied());
            }
            3 if n > 0 => {
                let a = rng.below(n);
                let b = (a + 1 + rng.below(16)).min(n);
                v.drain(a..b);
            }
            4 if n > 0 => {
                let a = rng.below(n);
                let b = (a + 1 + rng.below(64)).min(n);
                let piece = v[a..b].to_vec();
                let i = rng.below(n + 1);
                v.splice(i..i, piece);
            }
            5 if !corpus.is_empty() => {
                let other = &corpus[rng.below(corpus.len())];
                if !other.is_empty() && n > 0 {
                    let cut = rng.below(n);
                    let from = rng.below(other.len());
                    v.truncate(cut);
                    v.extend_from_slice(&other[from..]);
                }
            }
            6 if n > 0 => {
                v.truncate(rng.below(n));
            }
            _ => {
                let i = rng.below(n + 1);
                let digits = format!("{}", rng.next() as i64);
                v.splice(i..i, digits.bytes());
            }
        }
    }
    v
}

/// Runs `reader` over mutants of `corpus` (and the files of `tests/fuzz/<name>/`) for the
/// time budget; returns the number of inputs tried.
fn fuzz(name: &str, mut corpus: Vec<Vec<u8>>, max_len: usize, reader: impl Fn(&[u8])) -> usize {
    let extra = root().join("tests/fuzz").join(name);
    if let Ok(dir) = std::fs::read_dir(&extra) {
        for e in dir.flatten() {
            if e.path().extension().is_some_and(|x| x == "md") {
                continue;
            }
            if let Ok(b) = std::fs::read(e.path()) {
                corpus.push(b);
            }
        }
    }
    assert!(!corpus.is_empty(), "{name}: no corpus");
    let seconds: f64 = std::env::var("DASMAT_FUZZ_SECONDS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1.5);
    let seed: u64 = std::env::var("DASMAT_FUZZ_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0x00da_5a77);
    let mut rng = Rng(seed
        ^ name.bytes().fold(0xcbf2_9ce4_8422_2325u64, |h, b| {
            (h ^ b as u64).wrapping_mul(0x100_0000_01b3)
        }));
    let deadline = Instant::now() + Duration::from_secs_f64(seconds);
    let mut tried = 0;
    // The corpus itself first, then mutants.
    let mut inputs: Vec<Vec<u8>> = corpus.clone();
    while Instant::now() < deadline || !inputs.is_empty() {
        let input = match inputs.pop() {
            Some(i) => i,
            None => {
                let base = &corpus[rng.below(corpus.len())];
                let mut m = mutate(&mut rng, base, &corpus);
                m.truncate(max_len);
                m
            }
        };
        let ok = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| reader(&input)));
        if ok.is_err() {
            let dir = root().join("target/fuzz-failures");
            let _ = std::fs::create_dir_all(&dir);
            let file = dir.join(format!("{name}-{tried}.bin"));
            let _ = std::fs::write(&file, &input);
            panic!(
                "fuzz target `{name}`: the reader panicked on an input, written to {} (copy it into tests/fuzz/{name}/ once fixed)",
                file.display()
            );
        }
        tried += 1;
    }
    println!("fuzz {name}: {tried} inputs, no panic");
    tried
}

fn files(dir: &Path, ext: &str) -> Vec<Vec<u8>> {
    let mut v: Vec<(PathBuf, Vec<u8>)> = std::fs::read_dir(dir)
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.path())
        .filter(|p| p.extension().is_some_and(|x| x == ext))
        .filter_map(|p| Some((p.clone(), std::fs::read(&p).ok()?)))
        .collect();
    v.sort();
    v.into_iter().map(|x| x.1).collect()
}

#[test]
fn fuzz_aircraft_definition_reader() {
    // The native files, read as if beside the aircraft folder (so their imports resolve).
    let dir = root().join("aircraft");
    let corpus = files(&dir, "toml");
    let path = dir.join("fuzzed.toml");
    let label: std::sync::Arc<str> = std::sync::Arc::from("fuzzed.toml");
    let n = fuzz("aircraft", corpus, 1 << 16, |b| {
        let text = String::from_utf8_lossy(b);
        if let Ok(d) = crate::definition::native::parse(&path, &label, &text) {
            // Whatever loads builds an aircraft and evaluates without panicking.
            if let Ok(ac) = crate::model::AnyAircraft::from_definition(&d) {
                let _ = ac.nx();
            }
        }
    });
    assert!(n > 10);
}

/// The code generator's and the exporter's corpus: the native files of `aircraft/` and two
/// hostile gliders (texts that try to end a comment or a string; names the native format
/// cannot read, of DAVE-ML and its own), read as if in a folder `name` beside the F-16's
/// DAVE-ML files and the hostile one (so that their imports resolve): the corpus and the
/// path to read mutants as.
fn generator_corpus(name: &str) -> (Vec<Vec<u8>>, PathBuf) {
    use crate::definition::hostile;
    let dir = hostile::scratch(name);
    let _ = std::fs::create_dir_all(dir.join("f16"));
    for f in std::fs::read_dir(root().join("aircraft/f16"))
        .into_iter()
        .flatten()
        .flatten()
    {
        let _ = std::fs::copy(f.path(), dir.join("f16").join(f.file_name()));
    }
    let _ = std::fs::write(dir.join("hostile.dml"), hostile::HOSTILE_DAVEML);
    let mut corpus = files(&root().join("aircraft"), "toml");
    corpus.push(hostile::hostile_glider().into_bytes());
    corpus.push(hostile::hostile_importer().into_bytes());
    (corpus, dir.join("fuzzed.toml"))
}

#[test]
fn fuzz_code_generator() {
    // Whatever loads is generated as a module whose code no text of the file changes (each
    // text in a comment or a string literal) and holds no character that ends a comment or
    // hides text.
    let (corpus, path) = generator_corpus("fuzz-codegen");
    let label: std::sync::Arc<str> = std::sync::Arc::from("fuzzed.toml");
    let loaded = std::cell::Cell::new(0usize);
    let n = fuzz("codegen", corpus, 1 << 16, |b| {
        let text = String::from_utf8_lossy(b);
        if let Ok(d) = crate::definition::native::parse(&path, &label, &text) {
            loaded.set(loaded.get() + 1);
            crate::definition::hostile::check_module(&d);
        }
    });
    println!("fuzz codegen: {} of them loaded and were generated", loaded.get());
    let _ = std::fs::remove_dir_all(path.parent().unwrap_or(&path));
    assert!(n > 10 && loaded.get() > 0);
}

#[test]
fn fuzz_export_round_trip() {
    // Whatever loads is written to a file that loads, computes the same bits and is written
    // again as itself.
    let (corpus, path) = generator_corpus("fuzz-export");
    let label: std::sync::Arc<str> = std::sync::Arc::from("fuzzed.toml");
    let exported: std::sync::Arc<str> = std::sync::Arc::from("exported.toml");
    let loaded = std::cell::Cell::new(0usize);
    let n = fuzz("export", corpus, 1 << 16, |b| {
        let text = String::from_utf8_lossy(b);
        if let Ok(d) = crate::definition::native::parse(&path, &label, &text) {
            loaded.set(loaded.get() + 1);
            let out = crate::definition::export::native_toml(&d).unwrap_or_else(|e| panic!("export: {e}"));
            let back = crate::definition::native::parse(Path::new("exported.toml"), &exported, &out)
                .unwrap_or_else(|p| panic!("the exported file does not load:\n{p}\n{out}"));
            let (a, b) = (
                crate::definition::hostile::fingerprint(&d, 2, 3),
                crate::definition::hostile::fingerprint(&back, 2, 3),
            );
            assert!(a == b, "the exported file computes other bits:\n{out}");
            let again = crate::definition::export::native_toml(&back).unwrap_or_else(|e| panic!("export: {e}"));
            let body = |t: &str| t.lines().skip(1).collect::<Vec<_>>().join("\n");
            assert!(
                body(&out) == body(&again),
                "the exported file is written as another:\n{out}"
            );
        }
    });
    println!(
        "fuzz export: {} of them loaded and were written and read back",
        loaded.get()
    );
    let _ = std::fs::remove_dir_all(path.parent().unwrap_or(&path));
    assert!(n > 10 && loaded.get() > 0);
}

#[test]
fn fuzz_daveml_reader() {
    let dir = root().join("tests/data/nesc/models");
    // The small models (the F-16's aerodynamics is too big to mutate often here).
    let corpus: Vec<Vec<u8>> = files(&dir, "dml").into_iter().filter(|f| f.len() < 50_000).collect();
    let n = fuzz("daveml", corpus, 1 << 17, |b| {
        let text = String::from_utf8_lossy(b);
        let _ = crate::definition::daveml::read("fuzzed.dml", &text);
    });
    assert!(n > 10);
}

#[test]
fn fuzz_expression_parser() {
    let corpus: Vec<Vec<u8>> = [
        "0.7355*(-326.5 + 0.00412*(pz + 7.4)*(n + 2010) + (408 - 0.0965*n)*(1 - rho/1.225))",
        "if(alpha > 0.2, min(a, b)^2, -x^-3) + t(alpha, beta) && !c || d % 2 <= 1e-3",
        "atan2(sin(x), cos(y)) - abs(-(((1))))",
    ]
    .iter()
    .map(|s| s.as_bytes().to_vec())
    .collect();
    let file: std::sync::Arc<str> = std::sync::Arc::from("e");
    let n = fuzz("expression", corpus, 4096, |b| {
        let _ = crate::definition::expr::parse(&String::from_utf8_lossy(b), &file, (1, 1));
    });
    assert!(n > 10);
}

#[test]
fn fuzz_link_decoder() {
    use dasmat_core::link::{encode, Decoder, Header, Message};
    // Valid frames of each kind the simulator and the flight computer exchange.
    let mut corpus = vec![];
    let h = Header {
        session: 0x1234_5678,
        seq: 7,
        step: 42,
        time: 0.42,
    };
    for msg in [
        Message::Handshake(Default::default()),
        Message::Sensor(Default::default()),
        Message::Actuator(Default::default()),
        Message::Status(Default::default()),
        Message::TimeSync(Default::default()),
        Message::Command(Default::default()),
    ] {
        let mut buf = [0u8; 512];
        if let Ok(n) = encode(&h, &msg, &mut buf) {
            corpus.push(buf[..n].to_vec());
        }
    }
    let n = fuzz("link", corpus, 4096, |b| {
        let mut d = Decoder::new();
        d.feed(b, |_, _| {});
        d.end_unit();
        let _ = dasmat_core::link::parse(b);
    });
    assert!(n > 10);
}

#[test]
fn fuzz_mavlink_parser() {
    use crate::mavlink::frame::{encode, Parser, Source};
    let mut corpus = vec![];
    for (id, len) in [(0u32, 9usize), (93, 81), (107, 65), (113, 36)] {
        let mut out = vec![];
        let payload: Vec<u8> = (0..len as u8).collect();
        if let Some(extra) = crate::mavlink::messages::crc_extra(id) {
            encode(
                &mut out,
                1,
                Source {
                    system: 1,
                    component: 1,
                },
                id,
                extra,
                &payload,
            );
            corpus.push(out);
        }
    }
    let n = fuzz("mavlink", corpus, 4096, |b| {
        let mut p = Parser::new(crate::mavlink::messages::crc_extra);
        p.feed(b, |_| {});
        p.end_unit();
    });
    assert!(n > 10);
}

#[test]
fn fuzz_ardupilot_servo_packets() {
    use crate::ardupilot::{encode_packet, parse, PwmChannel, ServoPacket};
    let corpus = [16, 32]
        .map(|channels| {
            encode_packet(&ServoPacket {
                frame_rate: 400,
                frame_count: 12,
                channels,
                pwm: [1500; 32],
            })
        })
        .to_vec();
    let n = fuzz("ardupilot", corpus, 256, |b| {
        if let Ok(p) = parse(b) {
            assert!(p.channels == 16 || p.channels == 32);
            let c = PwmChannel {
                control: 0,
                channel: 0,
                at_1000: -1.0,
                at_2000: 1.0,
            };
            for w in p.pwm {
                assert!(c.value(w).abs() <= 1.0);
            }
        }
    });
    assert!(n > 10);
}

#[test]
fn fuzz_json_readers() {
    use crate::files::linear_model::LinearModelFile;
    use crate::files::operating_point::OperatingPoint;
    let dir = std::env::temp_dir().join(format!("dasmat-fuzz-json-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    let seed = br#"{"format":"dasmat-operating-point","version":1,"aircraft":"beaver","condition":"c","states":{"names":["V"],"units":["m/s"],"values":[45.0]},"inputs":{"names":[],"units":[],"values":[]},"derivatives":[0.0],"max_residual":0.0,"iterations":1,"gamma":0.0,"turn_rate":0.0}"#;
    let path = dir.join("f.json");
    let n = fuzz("json", vec![seed.to_vec()], 1 << 14, |b| {
        if std::fs::write(&path, b).is_ok() {
            let _ = crate::fileio::read_json::<OperatingPoint>(&path, crate::files::operating_point::FORMAT);
            let _ = crate::fileio::read_json::<LinearModelFile>(&path, crate::files::linear_model::FORMAT);
        }
    });
    let _ = std::fs::remove_dir_all(&dir);
    assert!(n > 10);
}

#[test]
fn fuzz_hil_recording_reader() {
    use crate::hil::record::{read, ReadOptions, Recorder, RunHeader};
    let dir = std::env::temp_dir().join(format!("dasmat-fuzz-hil-{}", std::process::id()));
    let _ = std::fs::create_dir_all(&dir);
    // A small recording made by the recorder itself: header, frames both ways, applied
    // commands, end.
    let seed_path = dir.join("seed.hil");
    let run = RunHeader {
        aircraft: "beaver".into(),
        x0: vec![45.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1, 0.0, 0.0, 0.0, 1828.8],
        u0: vec![-0.04, 0.0, 0.0, 0.0, 1800.0, 21.0],
        dt: 0.01,
        period: 0.01,
        wind: None,
        wind_field: None,
        turbulence: None,
        record: vec!["V".into(), "H".into()],
        record_dt: 0.1,
    };
    let mut corpus = vec![];
    if let Ok(mut r) = Recorder::create(&seed_path, &run) {
        for k in 0..5u64 {
            let _ = r.frame(0, k as f64 * 0.01, &[1, 2, 3, 0]);
            let _ = r.frame(1, k as f64 * 0.01 + 0.001, &[4, 5, 0]);
            let _ = r.applied(k, &[0.001 * k as f64, 0.0, 0.0, 0.0, 0.0, 0.1]);
        }
        let _ = r.finish();
    }
    if let Ok(b) = std::fs::read(&seed_path) {
        corpus.push(b);
    }
    let path = dir.join("f.hil");
    let n = fuzz("hil", corpus, 1 << 16, |b| {
        if std::fs::write(&path, b).is_ok() {
            for partial in [false, true] {
                let _ = read(
                    &path,
                    ReadOptions {
                        partial,
                        unverified: false,
                    },
                );
            }
        }
    });
    let _ = std::fs::remove_dir_all(&dir);
    assert!(n > 10);
}

/// Variables of every kind the MAT readers take: matrices, strings, a cell array of strings.
fn mat_sample() -> Vec<crate::fileio::mat::MatVar> {
    use crate::fileio::mat::{MatValue, MatVar};
    vec![
        MatVar::new(
            "A",
            MatValue::from_rows(&[vec![1.0, -2.5, 3e300], vec![0.0, 1e-310, 7.0]], 3),
        ),
        MatVar::new("x", MatValue::column(&[45.0, 0.1, -0.0])),
        MatVar::new("names", MatValue::strings(&["V".into(), "alpha".into()])),
        MatVar::new("label", MatValue::text("Beaver 45 m/s")),
    ]
}

#[test]
fn fuzz_mat_reader() {
    use crate::fileio::mat::{decode, encode, Level};
    // Files of every level, and FDC's level-4 `.tri` and `.lin` files.
    let mut corpus: Vec<Vec<u8>> = [Level::V4, Level::V5, Level::V5Compressed]
        .iter()
        .map(|l| encode(&mat_sample(), *l).expect("encode"))
        .collect();
    let fdc = root().join("tests/data/fdc");
    corpus.extend(files(&fdc, "tri"));
    corpus.extend(files(&fdc, "lin"));
    let n = fuzz("mat", corpus, 1 << 16, |b| {
        let _ = decode(b);
    });
    assert!(n > 10);
}

/// The compressed path's parser behind a valid zlib stream: each input is the inner element
/// of a compressed variable (mutated before it is deflated, so the mutants reach the parser
/// instead of failing the stream's checksum), put in a level-5 file.
#[test]
fn fuzz_mat_compressed_variables() {
    use crate::fileio::mat::{decode, encode, Level, MatVar};
    use std::io::{Read, Write};
    // The inner elements of the sample's compressed variables, inflated.
    let file = encode(&mat_sample(), Level::V5Compressed).expect("encode");
    let mut corpus = vec![];
    let mut at = 128;
    while at + 8 <= file.len() {
        let n = u32::from_le_bytes([file[at + 4], file[at + 5], file[at + 6], file[at + 7]]) as usize;
        let mut inner = vec![];
        flate2::read::ZlibDecoder::new(&file[at + 8..at + 8 + n])
            .read_to_end(&mut inner)
            .expect("inflate");
        corpus.push(inner);
        at += 8 + n;
    }
    let header = encode(&Vec::<MatVar>::new(), Level::V5).expect("header");
    let n = fuzz("mat-compressed", corpus, 1 << 16, |inner| {
        let mut z = flate2::write::ZlibEncoder::new(Vec::new(), flate2::Compression::fast());
        let _ = z.write_all(inner);
        let Ok(z) = z.finish() else { return };
        let mut b = header.clone();
        b.extend_from_slice(&15u32.to_le_bytes());
        b.extend_from_slice(&(z.len() as u32).to_le_bytes());
        b.extend_from_slice(&z);
        let _ = decode(&b);
    });
    assert!(n > 10);
}

//! Hostile and unlucky flight computers on real UDP sockets: unusable actuator commands, a
//! closed port, a restart with the old session's frames still on the way, stray frames of an
//! unknown session, a restart seen only in a command's echo, datagrams that are cut or too
//! long, MAVLink answers behind false headers. Each is counted and handled, never a
//! crash, a spin or silent loss.

use dasmat_core::fc::session::command;
use dasmat_core::link::{encode, Decoder, Handshake, Header, Message, MAX_WIRE, PROTOCOL_VERSION};
use dasmat_tests::hil::{link_stat as stat, records, short_linked_flight, start_sil};
use dasmat_tests::hostile::{hostile_fc, mavlink_fc, mavlink_packet, Out};
use dasmat_tests::{run_dasmat, scratch_dir, Csv};
use std::net::UdpSocket;
use std::path::Path;
use std::time::{Duration, Instant};

/// Every value of every column of `dir/flight.csv` is finite; returns the rows.
fn finite_flight(dir: &Path) -> Csv {
    let csv = Csv::read(&dir.join("flight.csv"));
    for (r, row) in csv.rows.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            let x: f64 = v.parse().unwrap();
            assert!(x.is_finite(), "row {r} column {}: {v}", csv.header[c]);
        }
    }
    csv
}

/// `dasmat replay` of `dir/flight.hil` (with `--partial` if asked): (ok, stdout, stderr).
fn replay(dir: &Path, partial: bool) -> (bool, String, String) {
    let (hil, csv) = (dir.join("flight.hil"), dir.join("replay.csv"));
    let mut args = vec!["replay", hil.to_str().unwrap(), "-o", csv.to_str().unwrap()];
    if partial {
        args.push("--partial");
    }
    run_dasmat(dir, &args)
}

#[test]
fn unusable_actuator_commands_are_rejected_counted_and_held() {
    // Every 25th answer of a 6 s flight (300 samples) poisoned, in each way and channel.
    let cases: [(&str, usize, f32); 9] = [
        ("nan", 0, f32::NAN),
        ("inf", 1, f32::INFINITY),
        ("-inf", 2, f32::NEG_INFINITY),
        ("1e30", 4, 1e30),
        ("-1e30", 5, -1e30),
        ("max", 3, f32::MAX),
        ("beyond the elevator's limit", 0, 1.0),
        ("beyond the manifold pressure's limit", 5, 1e6),
        ("three channels of six", 9, 0.0),
    ];
    for (name, channel, value) in cases {
        let fc = hostile_fc(move |st, h, m| match m {
            Message::Actuator(mut a) if st.sensors % 25 == 0 => {
                if channel < 8 {
                    a.commands[channel] = value;
                } else {
                    a.count = 3;
                }
                vec![Out::Frame(h, Message::Actuator(a))]
            }
            m => vec![Out::Frame(h, m)],
        });
        let dir = scratch_dir(&format!("link_faults_reject_{}", name.replace(' ', "_")));
        let (ok, out, err) = short_linked_flight(&dir, &fc.addr, 6.0, "");
        let st = fc.thread.join().unwrap();
        assert!(ok, "{name}: {err}");
        assert_eq!(
            (stat(&out, "sent"), stat(&out, "answered"), stat(&out, "rejected")),
            (300, 288, 12),
            "{name}: {out}"
        );
        assert!(out.contains("first rejected command at step 24"), "{name}: {out}");
        assert!(st.shut_down, "{name}: the flight computer got no shutdown");
        let csv = finite_flight(&dir);
        let h = csv.column("H");
        assert!(h.iter().all(|h| (h - 1828.8).abs() < 2.0), "{name}: the hold was lost");
        let (ok, _, err) = replay(&dir, false);
        assert!(ok, "{name}: {err}");
        assert_eq!(
            std::fs::read(dir.join("replay.csv")).unwrap(),
            std::fs::read(dir.join("flight.csv")).unwrap(),
            "{name}"
        );
    }
}

#[test]
fn an_unusable_command_under_the_abort_policy_ends_the_run_with_everything_written() {
    for value in [f32::NAN, f32::INFINITY, -1e30] {
        let fc = hostile_fc(move |st, h, m| match m {
            Message::Actuator(mut a) if st.sensors == 101 => {
                a.commands[0] = value;
                vec![Out::Frame(h, Message::Actuator(a))]
            }
            m => vec![Out::Frame(h, m)],
        });
        let dir = scratch_dir("link_faults_abort");
        let (ok, _, err) = short_linked_flight(&dir, &fc.addr, 6.0, "on_timeout: \"abort\"");
        let st = fc.thread.join().unwrap();
        assert!(!ok, "{value}: the run must stop");
        assert!(
            err.contains("command for step 100 is unusable") && err.contains("abort") && err.contains("1 rejected"),
            "{value}: {err}"
        );
        assert!(err.contains("dasmat replay --partial"), "{value}: {err}");
        assert!(st.shut_down, "{value}: the flight computer got no shutdown");
        // The flight so far is kept: the recording replays up to the rejected sample.
        let (ok, out, err) = replay(&dir, true);
        assert!(ok, "{value}: {err}");
        assert!(out.contains("replayed 100 control samples"), "{value}: {out}");
    }
}

#[test]
fn a_flight_computer_that_answers_nothing_usable_is_an_error() {
    let fc = hostile_fc(|_, h, m| match m {
        Message::Actuator(mut a) => {
            a.commands[0] = f32::NAN;
            vec![Out::Frame(h, Message::Actuator(a))]
        }
        m => vec![Out::Frame(h, m)],
    });
    let dir = scratch_dir("link_faults_nothing");
    let (ok, out, err) = short_linked_flight(&dir, &fc.addr, 1.0, "");
    let _ = fc.thread.join();
    assert!(!ok, "{out}");
    assert!(err.contains("answered none of the 50 sensor frames"), "{err}");
    assert_eq!(stat(&err, "rejected"), 50, "{err}");
}

#[test]
fn a_refused_trim_is_reported_by_the_simulator() {
    let fc = hostile_fc(|_, h, m| match m {
        Message::Command(mut c) if c.kind == command::TRIM => {
            c.kind |= command::REFUSED;
            vec![Out::Frame(h, Message::Command(c))]
        }
        m => vec![Out::Frame(h, m)],
    });
    let dir = scratch_dir("link_faults_refused_trim");
    let (ok, _, err) = short_linked_flight(&dir, &fc.addr, 1.0, "");
    let _ = fc.thread.join();
    assert!(!ok && err.contains("refused the trim command"), "{err}");
    // A handshake announcing an impossible control period is refused too.
    for period in [f32::NAN, f32::INFINITY, -0.02] {
        let fc = hostile_fc(move |_, h, m| match m {
            Message::Handshake(mut hs) => {
                hs.period = period;
                vec![Out::Frame(h, Message::Handshake(hs))]
            }
            m => vec![Out::Frame(h, m)],
        });
        let (ok, _, err) = short_linked_flight(&dir, &fc.addr, 1.0, "");
        drop(fc.thread);
        assert!(!ok && err.contains("announces a control period"), "{period}: {err}");
    }
}

#[test]
fn handshakes_to_a_closed_udp_port_are_paced_by_the_clock() {
    // A port nobody listens on: every handshake draws an ICMP "port unreachable".
    let port = UdpSocket::bind("127.0.0.1:0").unwrap().local_addr().unwrap().port();
    let dir = scratch_dir("link_faults_closed_port");
    let start = Instant::now();
    let script = format!(
        "let ac = aircraft(\"beaver\");\nlet s = simulation(ac, ac.trim(#{{ tas: 45.0, altitude: 1828.8 }}));\ns.link(#{{ peer: \"127.0.0.1:{port}\", handshake_timeout: 2.0, record: \"flight.hil\" }});\ns.run(1.0);\n"
    );
    std::fs::write(dir.join("closed.rhai"), script).unwrap();
    let (ok, _, err) = run_dasmat(&dir, &["run", "closed.rhai", "--quiet", "--out", dir.to_str().unwrap()]);
    let wall = start.elapsed();
    assert!(!ok && err.contains("no handshake answer"), "{err}");
    assert!(wall >= Duration::from_millis(1900), "gave up after {wall:?}");
    let data = std::fs::read(dir.join("flight.hil")).unwrap();
    let sent = records(&data).1.iter().filter(|r| data[r.0] == 0).count();
    // One handshake every 300 ms for 2 s.
    assert!((6..=9).contains(&sent), "{sent} handshakes in {wall:?}");
    // The same for MAVLink's heartbeats.
    let script = format!(
        "let ac = aircraft(\"beaver\");\nlet s = simulation(ac, ac.trim(#{{ tas: 45.0, altitude: 1828.8 }}));\ns.mavlink(#{{ transport: \"udp\", peer: \"127.0.0.1:{port}\", heartbeat_timeout: 2.0, record: \"mav.hil\" }});\ns.run(1.0);\n"
    );
    std::fs::write(dir.join("closed_mav.rhai"), script).unwrap();
    let (ok, _, err) = run_dasmat(
        &dir,
        &["run", "closed_mav.rhai", "--quiet", "--out", dir.to_str().unwrap()],
    );
    assert!(!ok && err.contains("no HEARTBEAT"), "{err}");
    let data = std::fs::read(dir.join("mav.hil")).unwrap();
    let sent = records(&data).1.iter().filter(|r| data[r.0] == 0).count();
    assert!((6..=9).contains(&sent), "{sent} heartbeats");
}

/// A hook that restarts the flight computer after its `at`th answer (each of `restarts`
/// times, 100 answers apart) and then sends `stale(k)` frames of its old sessions.
#[derive(Clone, Copy)]
enum Stale {
    /// A copy of each answer from the first old session, after the answer.
    ActuatorAfter,
    /// A copy of each answer from the newest old session, before the answer.
    ActuatorBefore,
    /// The old session's handshake before each answer.
    Handshake,
    /// The old session's status after each answer.
    Status,
}

fn restarting(restarts: usize, stale: Stale) -> dasmat_tests::hostile::Hostile {
    let mut sent_stale = 0;
    hostile_fc(move |st, h, m| {
        let mut out = vec![Out::Frame(h, m)];
        // During the resynchronisation, each new handshake comes behind one of the old session.
        if let (Message::Handshake(hs), Some(&old)) = (m, st.old_sessions.first()) {
            out.insert(0, Out::Frame(Header { session: old, ..h }, Message::Handshake(hs)));
        }
        if let Message::Actuator(a) = m {
            if st.old_sessions.len() < restarts && st.fc.answered == 100 {
                st.restart();
            } else if !st.old_sessions.is_empty() && sent_stale < 20 {
                sent_stale += 1;
                let mut old = h;
                old.session = match stale {
                    Stale::ActuatorBefore => *st.old_sessions.last().unwrap(),
                    _ => st.old_sessions[0],
                };
                let extra = match stale {
                    Stale::ActuatorAfter | Stale::ActuatorBefore => Message::Actuator(a),
                    Stale::Handshake => Message::Handshake(Handshake {
                        version: PROTOCOL_VERSION,
                        schema: dasmat_core::link::schema_hash(),
                        role: 1,
                        period: 0.02,
                    }),
                    Stale::Status => Message::Status(Default::default()),
                };
                match stale {
                    Stale::ActuatorBefore | Stale::Handshake => out.insert(0, Out::Frame(old, extra)),
                    _ => out.push(Out::Frame(old, extra)),
                }
            }
        }
        out
    })
}

#[test]
fn frames_of_a_restarted_flight_computers_old_session_are_counted_stale_and_dropped() {
    for (restarts, stale) in [
        (1, Stale::ActuatorAfter),
        (1, Stale::ActuatorBefore),
        (1, Stale::Handshake),
        (1, Stale::Status),
        (2, Stale::ActuatorAfter),
        (2, Stale::ActuatorBefore),
    ] {
        let fc = restarting(restarts, stale);
        let dir = scratch_dir("link_faults_stale");
        let (ok, out, err) = short_linked_flight(&dir, &fc.addr, 6.0, "on_restart: \"resync\"");
        let st = fc.thread.join().unwrap();
        let what = format!("{restarts} restarts, {:?}", stale as u8);
        assert!(ok, "{what}: {err}");
        assert!(!err.contains("restart:"), "{what}: {err}");
        assert_eq!(st.old_sessions.len(), restarts, "{what}");
        assert_eq!(stat(&out, "restarts"), restarts as u64, "{what}: {out}");
        assert!(stat(&out, "stale") >= 20, "{what}: {out}");
        assert!(stat(&out, "lost") <= restarts as u64, "{what}: {out}");
        finite_flight(&dir);
    }
}

/// Where a stray frame of an unknown session goes among a live flight computer's answers.
#[derive(Clone, Copy, Debug)]
enum Stray {
    /// An actuator frame after the answer.
    ActuatorAfter,
    /// An actuator frame before the answer.
    ActuatorBefore,
    /// A status frame after the answer.
    Status,
    /// A command echo after the answer.
    CommandEcho,
}

/// A session id no flight computer of these tests has.
const UNKNOWN_SESSION: u32 = 0x5EED_0BAD;

#[test]
fn a_stray_frame_of_an_unknown_session_is_counted_and_the_live_session_kept() {
    // (where, how many answers in a row from the 100th get one)
    for (stray, count) in [
        (Stray::ActuatorAfter, 1),
        (Stray::ActuatorBefore, 1),
        (Stray::Status, 1),
        (Stray::CommandEcho, 1),
        (Stray::ActuatorAfter, 20),
    ] {
        let fc = hostile_fc(move |st, h, m| {
            let mut out = vec![Out::Frame(h, m)];
            if let Message::Actuator(a) = m {
                if (100..100 + count).contains(&st.fc.answered) {
                    let h = Header {
                        session: UNKNOWN_SESSION,
                        ..h
                    };
                    let extra = match stray {
                        Stray::ActuatorAfter | Stray::ActuatorBefore => Message::Actuator(a),
                        Stray::Status => Message::Status(Default::default()),
                        Stray::CommandEcho => Message::Command(dasmat_core::link::Command {
                            kind: command::ALTITUDE_HOLD,
                            ..Default::default()
                        }),
                    };
                    match stray {
                        Stray::ActuatorBefore => out.insert(0, Out::Frame(h, extra)),
                        _ => out.push(Out::Frame(h, extra)),
                    }
                }
            }
            out
        });
        let dir = scratch_dir("link_faults_stray");
        let started = Instant::now();
        let (ok, out, err) = short_linked_flight(&dir, &fc.addr, 6.0, "on_restart: \"resync\"");
        let st = fc.thread.join().unwrap();
        let what = format!("{stray:?} ×{count}");
        assert!(ok, "{what}: {err}");
        assert!(st.shut_down, "{what}: the flight computer was not shut down");
        assert!(st.old_sessions.is_empty(), "{what}");
        assert_eq!(
            (stat(&out, "foreign"), stat(&out, "restarts"), stat(&out, "stale")),
            (count as u64, 0, 0),
            "{what}: {out}"
        );
        assert_eq!((stat(&out, "answered"), stat(&out, "lost")), (300, 0), "{what}: {out}");
        assert!(!out.contains("flight computer sessions"), "{what}: {out}");
        // No handshake to a retired session waited out.
        assert!(
            started.elapsed() < Duration::from_secs(8),
            "{what}: {:?}",
            started.elapsed()
        );
        finite_flight(&dir);
    }
}

/// A flight computer that restarts just as a scheduled command reaches it answers only that
/// command (refused, under its new session: it has no trim): the handshake the simulator sends
/// after the unanswered attempt finds the restart, and the run resynchronises and flies on.
#[test]
fn a_restart_seen_only_in_a_command_echo_is_found_by_the_handshake_after_it() {
    let fc = hostile_fc(|st, h, m| match m {
        Message::Command(mut c) if c.kind == command::ALTITUDE_SELECT && st.old_sessions.is_empty() => {
            st.restart();
            c.kind |= command::REFUSED;
            let h = Header {
                session: st.fc.session,
                ..h
            };
            vec![Out::Frame(h, Message::Command(c))]
        }
        m => vec![Out::Frame(h, m)],
    });
    let dir = scratch_dir("link_faults_restart_in_command");
    let (ok, out, err) = short_linked_flight(
        &dir,
        &fc.addr,
        6.0,
        "on_restart: \"resync\", commands: [#{ t: 2.0, kind: \"altitude\", value: 1850.0 }]",
    );
    let st = fc.thread.join().unwrap();
    assert!(ok, "{err}");
    assert_eq!(st.old_sessions.len(), 1);
    assert_eq!(
        (stat(&out, "restarts"), stat(&out, "foreign"), stat(&out, "lost")),
        (1, 1, 0),
        "{out}"
    );
    assert!(out.contains("flight computer sessions"), "{out}");
    finite_flight(&dir);
}

#[test]
fn each_udp_datagram_is_a_unit_and_oversized_ones_are_counted() {
    // (name, bytes sent in their own datagram before every 10th answer, corrupt, oversize)
    let mut half = [0u8; MAX_WIRE];
    let n = encode(&Header::default(), &Message::Status(Default::default()), &mut half).unwrap();
    let cases: Vec<(&str, Vec<u8>, u64, u64)> = vec![
        ("three bytes without a delimiter", vec![0x11, 0x22, 0x33], 30, 0),
        ("half a frame", half[..n / 2].to_vec(), 30, 0),
        ("3000 bytes", vec![0x55; 3000], 30, 30),
        (
            "3000 bytes ending in a frame",
            {
                let mut v = vec![0x55; 3000 - n];
                v.extend_from_slice(&half[..n]);
                v
            },
            30,
            30,
        ),
        ("60000 bytes", vec![0x42; 60000], 30, 30),
    ];
    for (name, junk, corrupt, oversize) in cases {
        let j = junk.clone();
        let fc = hostile_fc(move |st, h, m| match m {
            Message::Actuator(_) if st.sensors % 10 == 0 => vec![Out::Raw(j.clone()), Out::Frame(h, m)],
            m => vec![Out::Frame(h, m)],
        });
        let dir = scratch_dir("link_faults_datagrams");
        let (ok, out, err) = short_linked_flight(&dir, &fc.addr, 6.0, "");
        let _ = fc.thread.join();
        assert!(ok, "{name}: {err}");
        assert_eq!(
            (
                stat(&out, "answered"),
                stat(&out, "lost"),
                stat(&out, "corrupt"),
                stat(&out, "oversize")
            ),
            (300, 0, corrupt, oversize),
            "{name}: {out}"
        );
    }
}

#[test]
fn the_stand_in_flight_computer_takes_each_datagram_as_a_unit() {
    let (mut sil, addr) = start_sil(&[]);
    let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
    sock.connect(&addr).unwrap();
    sock.set_read_timeout(Some(Duration::from_secs(2))).unwrap();
    let frame = |m: Message| {
        let mut w = [0u8; MAX_WIRE];
        let n = encode(&Header::default(), &m, &mut w).unwrap();
        w[..n].to_vec()
    };
    let hs = frame(Message::Handshake(Handshake {
        version: PROTOCOL_VERSION,
        schema: dasmat_core::link::schema_hash(),
        role: 0,
        period: 0.02,
    }));
    let answer = |what: &str| -> Message {
        let mut buf = [0u8; 4096];
        let n = sock.recv(&mut buf).unwrap_or_else(|e| panic!("{what}: no answer: {e}"));
        let mut got = vec![];
        Decoder::new().feed(&buf[..n], |_, m| got.push(m));
        got.pop().unwrap_or_else(|| panic!("{what}: no frame"))
    };
    // A cut frame in one datagram must not swallow the handshake in the next.
    sock.send(&[0x11, 0x22, 0x33]).unwrap();
    sock.send(&hs).unwrap();
    assert!(matches!(answer("after 3 bytes"), Message::Handshake(_)));
    sock.send(&hs[..hs.len() / 2]).unwrap();
    sock.send(&hs).unwrap();
    assert!(matches!(answer("after half a frame"), Message::Handshake(_)));
    // An oversized datagram is dropped whole, even with a frame at its end, and counted.
    let mut big = vec![0x55u8; 5000];
    big.extend_from_slice(&hs);
    sock.send(&big).unwrap();
    sock.send(&frame(Message::Status(Default::default()))).unwrap();
    match answer("status") {
        Message::Status(c) => assert_eq!((c.cobs_errors, c.oversize), (2, 1), "{c:?}"),
        m => panic!("{m:?}"),
    }
    sock.send(&frame(Message::Command(dasmat_core::link::Command {
        kind: command::SHUTDOWN,
        ..Default::default()
    })))
    .unwrap();
    let _ = answer("shutdown");
    let _ = sil.wait();
}

/// A MAVLink flight run of `seconds` at 50 Hz over UDP against `addr`: (ok, stdout, stderr).
fn mavlink_flight(dir: &Path, addr: &str, seconds: f64, extra: &str) -> (bool, String, String) {
    let script = format!(
        "let ac = aircraft(\"beaver\");\nlet s = simulation(ac, ac.trim(#{{ tas: 45.0, altitude: 1828.8 }}));\ns.mavlink(#{{ transport: \"udp\", peer: \"{addr}\", period: 0.02, timeout: 0.2, heartbeat_timeout: 3.0, record: \"mav.hil\", {extra} }});\nlet r = s.run({seconds:?});\nprint(r.link_report());\n"
    );
    std::fs::write(dir.join("mav.rhai"), script).unwrap();
    run_dasmat(dir, &["run", "mav.rhai", "--quiet", "--out", dir.to_str().unwrap()])
}

#[test]
fn mavlink_answers_behind_false_headers_are_all_found() {
    // Ten bytes like a header (an unknown message, or a known one whose CRC cannot match)
    // claiming every kind of length, in front of each of 30 answers.
    for (msgid, len) in [
        (0x55AAu32, 0u8),
        (0x55AA, 5),
        (0x55AA, 40),
        (0x55AA, 81),
        (0x55AA, 91),
        (0x55AA, 255),
        (93, 81),
        (93, 91),
        (93, 255),
        (0, 9),
    ] {
        let (addr, fc) = mavlink_fc(
            |_| [0.05, 0.0, 0.0, 0.0],
            move |k| {
                vec![
                    0xFD,
                    len,
                    0,
                    0,
                    k as u8,
                    1,
                    1,
                    msgid as u8,
                    (msgid >> 8) as u8,
                    (msgid >> 16) as u8,
                ]
            },
        );
        let dir = scratch_dir("link_faults_mavlink_false_header");
        let (ok, out, err) = mavlink_flight(&dir, &addr, 0.6, "");
        let answers = fc.join().unwrap();
        assert!(ok, "msgid {msgid} len {len}: {err}");
        assert_eq!(answers, 30, "msgid {msgid} len {len}");
        assert_eq!(
            (stat(&out, "answered"), stat(&out, "lost")),
            (30, 0),
            "msgid {msgid} len {len}: {out}"
        );
    }
}

#[test]
fn mavlink_unusable_answers_are_counted_and_a_silent_flight_computer_is_an_error() {
    // Every answer carries a NaN channel: all rejected, held, and the run is an error.
    for bad in [f32::NAN, f32::INFINITY, 7.0] {
        let (addr, fc) = mavlink_fc(move |_| [bad, 0.0, 0.0, 0.0], |_| vec![]);
        let dir = scratch_dir("link_faults_mavlink_nan");
        let (ok, _, err) = mavlink_flight(&dir, &addr, 0.6, "");
        let _ = fc.join();
        assert!(!ok && err.contains("answered none of the 30"), "{bad}: {err}");
        assert_eq!(stat(&err, "rejected"), 30, "{bad}: {err}");
    }
    // Every 5th answer unusable: counted and held; under the abort policy the run stops at the
    // first, and the recording replays up to it.
    for bad in [f32::NAN, f32::NEG_INFINITY, -1.5, 1e30] {
        let (addr, fc) = mavlink_fc(
            move |k| [0.0, if k % 5 == 4 { bad } else { 0.05 }, 0.0, 0.0],
            |_| vec![],
        );
        let dir = scratch_dir("link_faults_mavlink_every_5th");
        let (ok, out, err) = mavlink_flight(&dir, &addr, 0.6, "");
        let _ = fc.join();
        assert!(ok, "{bad}: {err}");
        assert_eq!(
            (stat(&out, "answered"), stat(&out, "rejected")),
            (24, 6),
            "{bad}: {out}"
        );
        let (addr, fc) = mavlink_fc(move |k| [0.0, if k == 10 { bad } else { 0.05 }, 0.0, 0.0], |_| vec![]);
        let (ok, _, err) = mavlink_flight(&dir, &addr, 0.6, "on_timeout: \"abort\"");
        let _ = fc.join();
        assert!(!ok && err.contains("unusable HIL_ACTUATOR_CONTROLS"), "{bad}: {err}");
        assert!(err.contains("dasmat replay --partial"), "{bad}: {err}");
        let (hil, csv) = (dir.join("mav.hil"), dir.join("replay.csv"));
        let (ok, out, err) = run_dasmat(
            &dir,
            &[
                "replay",
                hil.to_str().unwrap(),
                "-o",
                csv.to_str().unwrap(),
                "--partial",
            ],
        );
        assert!(ok && out.contains("replayed 10 control samples"), "{bad}: {out}{err}");
    }
    // A false header plus a valid answer with a second, garbage packet: one good answer each.
    let (addr, fc) = mavlink_fc(
        |_| [0.05, 0.0, 0.0, 0.0],
        |k| {
            if k % 3 == 0 {
                mavlink_packet(0, 0x55AA, 0, &[1, 2, 3])
            } else {
                vec![]
            }
        },
    );
    let dir = scratch_dir("link_faults_mavlink_unknown");
    let (ok, out, err) = mavlink_flight(&dir, &addr, 0.6, "");
    let _ = fc.join();
    assert!(ok, "{err}");
    assert_eq!((stat(&out, "answered"), stat(&out, "rejected")), (30, 0), "{out}");
}

#[test]
fn the_stand_in_flight_computer_refuses_bad_trims_and_samples_and_says_so() {
    let (mut sil, addr) = start_sil(&[]);
    let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
    sock.connect(&addr).unwrap();
    sock.set_read_timeout(Some(Duration::from_secs(2))).unwrap();
    let ask = |m: Message| -> Message {
        let mut w = [0u8; MAX_WIRE];
        let n = encode(&Header::default(), &m, &mut w).unwrap();
        sock.send(&w[..n]).unwrap();
        let mut buf = [0u8; 4096];
        let n = sock.recv(&mut buf).expect("an answer");
        let mut got = vec![];
        Decoder::new().feed(&buf[..n], |_, m| got.push(m));
        got.pop().expect("a frame")
    };
    let trim = [-0.05f32, 0.0, 0.0, 0.0, 1800.0, 20.0];
    let mut values = [0.0; 8];
    values[..6].copy_from_slice(&trim);
    let good = dasmat_core::link::Command {
        kind: command::TRIM,
        value: 0.05,
        count: 6,
        values,
    };
    let mut refused = 0;
    for (ch, v) in [(0, f32::NAN), (4, f32::INFINITY), (5, 1e30), (5, 40.0)] {
        let mut c = good;
        c.values[ch] = v;
        match ask(Message::Command(c)) {
            Message::Command(e) => assert_eq!(e.kind, command::TRIM | command::REFUSED, "channel {ch} = {v}"),
            m => panic!("{m:?}"),
        }
        refused += 1;
    }
    assert!(matches!(ask(Message::Command(good)), Message::Command(e) if e.kind == command::TRIM));
    // A sample with a NaN altitude, an infinite airspeed: answered with the held (trim)
    // commands, counted.
    let mut s = dasmat_core::link::SensorFrame {
        static_pressure: 80_000.0,
        impact_pressure: 1200.0,
        baro_altitude: 1828.8,
        ias: 40.0,
        tas: 45.0,
        ..Default::default()
    };
    for (alt, tas) in [(f32::NAN, 45.0), (1828.8, f32::INFINITY)] {
        s.baro_altitude = alt;
        s.tas = tas;
        match ask(Message::Sensor(s)) {
            Message::Actuator(a) => assert_eq!(&a.commands[..6], &trim[..], "{alt} {tas}"),
            m => panic!("{m:?}"),
        }
        refused += 1;
    }
    match ask(Message::Status(Default::default())) {
        Message::Status(c) => assert_eq!(c.rejected, refused),
        m => panic!("{m:?}"),
    }
    let _ = ask(Message::Command(dasmat_core::link::Command {
        kind: command::SHUTDOWN,
        ..Default::default()
    }));
    let _ = sil.wait();
}

//! ArduPilot's JSON SITL interface against `tests/python/ardupilot_json_fc.py`, a stand-in
//! written from ArduPilot's published description (standard-library Python): a 60 s lockstep
//! flight at ArduPilot's 400 Hz with no frame lost, the stand-in's decoded state equal to the
//! model's, its loop seen in the trajectory, the replay exact; hostile input refused and
//! counted; a wrong frame rate and an absent ArduPilot are clear errors; real time; 32 channels;
//! `dasmat hil --protocol ardupilot-json`; and, against a stand-in in Rust, a hijacker's restart
//! claim refused while ArduPilot answers and a real restart on a new port taken after the old
//! one fell silent (`--restart-silence`, `restart_silence`).

use dasmat_tests::hil::{assert_replay_is_exact, link_stat as stat};
use dasmat_tests::interop::{finish_client, start_client};
use dasmat_tests::qemu::free_port;
use dasmat_tests::{dasmat_bin, have_program, run_dasmat, scratch_dir, skip_or_fail, workspace_root, Csv};
use serde_json::Value;
use std::path::PathBuf;

/// A Python 3 (the stand-in needs its standard library only): `$DASMAT_PYTHON`, else `python3`.
fn python() -> Option<PathBuf> {
    // The simulator built before any stand-in starts: a stand-in gives up waiting for it.
    dasmat_bin();
    let py = std::env::var_os("DASMAT_PYTHON")
        .map(PathBuf::from)
        .unwrap_or_else(|| "python3".into());
    if have_program(py.to_str().unwrap_or("python3")) {
        Some(py)
    } else {
        skip_or_fail(&format!("no Python 3 at {} (set DASMAT_PYTHON)", py.display()));
        None
    }
}

fn fly(dir: &std::path::Path, args: &[&str]) -> (bool, String, String) {
    let script = workspace_root().join("scripts/hil_ardupilot.rhai");
    let mut all = vec![
        "run",
        script.to_str().unwrap(),
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
        "--",
    ];
    all.extend_from_slice(args);
    run_dasmat(dir, &all)
}

/// The stand-in's summary line and its decoded states.
fn client_output(out: &str) -> (Value, Vec<Value>) {
    let summary = out
        .lines()
        .rev()
        .find(|l| l.starts_with('{'))
        .unwrap_or_else(|| panic!("no summary in {out}"));
    let states = out
        .lines()
        .filter_map(|l| l.strip_prefix("STATE "))
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    (serde_json::from_str(summary).unwrap(), states)
}

/// The ArduPilot report line's counter `what` ("ardupilot: … 3 bad magic, …").
fn ap_stat(out: &str, what: &str) -> u64 {
    let line = out
        .lines()
        .find(|l| l.starts_with("ardupilot:"))
        .unwrap_or_else(|| panic!("no ardupilot report in\n{out}"));
    line.split([',', ';', ':'])
        .find(|p| p.trim_end().ends_with(what))
        .and_then(|p| p.split_whitespace().next())
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{what} in {line}"))
}

#[test]
fn the_stand_in_flies_60_s_lockstep_at_400_hz() {
    let Some(py) = python() else { return };
    let port = free_port();
    let dir = scratch_dir("ardupilot_lockstep");
    let fc = start_client(&py, "ardupilot_json_fc.py", &["--sim", &format!("127.0.0.1:{port}")]);
    let (ok, out, err) = fly(&dir, &[&format!("127.0.0.1:{port}"), "60", "400", "timeout=2"]);
    let (fc_ok, fc_out, fc_err) = finish_client(fc);
    assert!(ok, "{err}");
    assert!(fc_ok, "{fc_out}\n{fc_err}");
    println!("{out}");
    // 24000 frames: the first drives the first step, each of the 23999 states after a step
    // brings the next; none lost (a 2 s timeout: a loaded machine may stall the stand-in),
    // none refused.
    assert_eq!(
        (
            stat(&out, "sent"),
            stat(&out, "answered"),
            stat(&out, "lost"),
            stat(&out, "rejected")
        ),
        (23_999, 24_000, 0, 0),
        "{out}"
    );
    assert!(out.contains("last frame 24000"), "{out}");
    let (s, states) = client_output(&fc_out);
    assert_eq!(
        (s["frames"].as_u64(), s["states"].as_u64(), s["duplicates"].as_u64()),
        (Some(24_000), Some(23_999), Some(0)),
        "{s}"
    );
    assert_eq!(s["missing"], serde_json::json!([]), "{s}");
    for k in ["airspeed", "windvane", "rng_1", "quaternion", "attitude"] {
        assert!(s["fields"].as_array().unwrap().iter().any(|f| f == k), "{k}: {s}");
    }
    // The decoded state is the model's, to the last printed digit: every 0.1 s sample the
    // stand-in printed against the recorded trajectory.
    let csv = Csv::read(&dir.join("hil_ardupilot.csv"));
    let t = csv.column("t");
    assert!(states.len() >= 590, "{} states printed", states.len());
    for st in &states {
        let ts = st["timestamp"].as_f64().unwrap();
        let k = t
            .iter()
            .position(|x| (x - ts).abs() < 1e-9)
            .unwrap_or_else(|| panic!("no recorded sample at {ts}"));
        let v = |a: &Value, i: usize| a[i].as_f64().unwrap();
        let want = [
            ("phi", v(&st["attitude"], 0)),
            ("theta", v(&st["attitude"], 1)),
            ("psi", v(&st["attitude"], 2)),
            ("p", v(&st["imu"]["gyro"], 0)),
            ("q", v(&st["imu"]["gyro"], 1)),
            ("r", v(&st["imu"]["gyro"], 2)),
            ("xe", v(&st["position"], 0)),
            ("ye", v(&st["position"], 1)),
            ("H", -v(&st["position"], 2)),
            ("xedot", v(&st["velocity"], 0)),
            ("yedot", v(&st["velocity"], 1)),
            ("Hdot", -v(&st["velocity"], 2)),
            ("V", st["airspeed"].as_f64().unwrap()),
        ];
        for (name, got) in want {
            assert_eq!(got, csv.num(k, name), "{name} at {ts} s");
        }
    }
    // The first state, one step after the trim: the accelerometer feels about −g along z tilted
    // by θ (less what the stand-in's first throttle, 1500 µs = 20 inHg, changed of the thrust).
    let a = &s["first"]["imu"]["accel_body"];
    let (ax, az) = (a[0].as_f64().unwrap(), a[2].as_f64().unwrap());
    assert!(((ax * ax + az * az).sqrt() - 9.80665).abs() < 0.15, "{a}");
    assert!(ax > 0.0 && az < -9.0, "{a}");
    // The loop: θ held, then the 2° step at 5 s tracked within 0.3° from 15 s on, wings within 6°.
    let theta0 = s["theta_ref_deg"].as_f64().unwrap();
    let (theta, phi) = (csv.column("theta"), csv.column("phi"));
    for k in 0..t.len() {
        let th = theta[k].to_degrees();
        if t[k] <= 5.0 {
            assert!((th - theta0).abs() < 0.1, "theta {th} at {}", t[k]);
        }
        if t[k] >= 15.0 {
            assert!((th - theta0 - 2.0).abs() < 0.3, "theta {th} at {}", t[k]);
        }
        assert!(
            phi[k].to_degrees().abs() < 6.0,
            "phi {} at {}",
            phi[k].to_degrees(),
            t[k]
        );
    }
    // Every datagram both ways and every applied command were recorded: the replay is exact.
    assert_replay_is_exact(&dir, "hil_ardupilot");
}

#[test]
fn hostile_packets_are_refused_and_counted() {
    let Some(py) = python() else { return };
    let port = free_port();
    let dir = scratch_dir("ardupilot_hostile");
    let fc = start_client(
        &py,
        "ardupilot_json_fc.py",
        &["--sim", &format!("127.0.0.1:{port}"), "--hostile"],
    );
    let (ok, out, err) = fly(&dir, &[&format!("127.0.0.1:{port}"), "2", "400", "timeout=2"]);
    let (fc_ok, fc_out, fc_err) = finish_client(fc);
    assert!(ok, "{err}");
    assert!(fc_ok, "{fc_out}\n{fc_err}");
    println!("{out}");
    assert!(!err.contains("panicked") && !out.contains("panicked"));
    let (s, _) = client_output(&fc_out);
    assert_eq!(s["hostile_sent"].as_u64(), Some(10), "{s}");
    // Each refused, the good frame after them taken: nothing lost.
    assert_eq!((stat(&out, "answered"), stat(&out, "lost")), (800, 0), "{out}");
    assert_eq!(ap_stat(&out, "bad magic"), 1, "{out}");
    // Cut short, too long, shorter than the header, empty, 16 channels under the 32-channel magic.
    assert_eq!(ap_stat(&out, "wrong size"), 5, "{out}");
    assert_eq!(ap_stat(&out, "zero rate"), 1, "{out}");
    // An undriven (0 µs) and an absurd (65535 µs) channel.
    assert_eq!(stat(&out, "rejected"), 2, "{out}");
    assert_eq!(stat(&out, "oversize"), 1, "{out}");
    assert!(out.contains("first rejected command at t = "), "{out}");
}

/// ArduPilot restarted mid-run (the stand-in at frame 300: a new socket, its frame counter from
/// 1 again, as ArduPilot's description says a restart does): the shared restart policy decides.
/// "resync" (the default) flies on with the new ArduPilot, answering it at its new address;
/// "stop" ends the run with what happened and keeps the recording for `dasmat replay --partial`.
#[test]
fn a_restarted_ardupilot_is_resynchronised_or_stops_the_run_as_its_policy_says() {
    let Some(py) = python() else { return };
    let dir = scratch_dir("ardupilot_restart");
    let port = free_port();
    let sim = format!("127.0.0.1:{port}");
    let fc = start_client(&py, "ardupilot_json_fc.py", &["--sim", &sim, "--restart-at", "300"]);
    let (ok, out, err) = fly(&dir, &[&sim, "2", "400", "timeout=2"]);
    let (fc_ok, fc_out, fc_err) = finish_client(fc);
    assert!(ok, "{err}");
    assert!(fc_ok, "{fc_out}\n{fc_err}");
    println!("{out}");
    // 800 frames answered, none lost: 299 before the restart, 501 after it (frames 1 to 501).
    assert_eq!(
        (stat(&out, "answered"), stat(&out, "lost"), stat(&out, "restarts")),
        (800, 0, 1),
        "{out}"
    );
    assert!(out.contains("last frame 501"), "{out}");
    assert_eq!(ap_stat(&out, "from another address"), 0, "{out}");
    let (s, _) = client_output(&fc_out);
    assert_eq!(s["restarted"].as_bool(), Some(true), "{s}");

    let port = free_port();
    let sim = format!("127.0.0.1:{port}");
    let fc = start_client(&py, "ardupilot_json_fc.py", &["--sim", &sim, "--restart-at", "300"]);
    let (ok, _, err) = fly(&dir, &[&sim, "2", "400", "timeout=2", "on_restart=stop"]);
    let _ = finish_client(fc);
    assert!(!ok);
    assert!(
        err.contains("ardupilot: ArduPilot restarted at t = ")
            && err.contains("(frame 1 after frame 299, from 127.0.0.1:")
            && err.contains("holds the flight up to here"),
        "{err}"
    );
}

#[test]
fn an_ardupilot_that_stops_aborts_the_run_and_the_recording_replays_partially() {
    let Some(py) = python() else { return };
    let port = free_port();
    let dir = scratch_dir("ardupilot_stops");
    let fc = start_client(
        &py,
        "ardupilot_json_fc.py",
        &["--sim", &format!("127.0.0.1:{port}"), "--stop-after", "400"],
    );
    let src = format!(
        "let ac = aircraft(\"beaver\");\nlet sim = simulation(ac, ac.trim(#{{ tas: 45.0, altitude: 1828.8 }}));\nsim.integrator(\"rk4\", 0.0025);\nsim.ardupilot(#{{ bind: \"127.0.0.1:{port}\", timeout: 0.3, on_timeout: \"abort\", record: \"a.hil\" }});\nsim.run(60.0);\n"
    );
    std::fs::write(dir.join("a.rhai"), src).unwrap();
    let (ok, _, err) = run_dasmat(&dir, &["run", "a.rhai", "--quiet", "--out", dir.to_str().unwrap()]);
    let _ = finish_client(fc);
    assert!(!ok);
    assert!(
        err.contains("ardupilot: no servo packet for t = 1 s within 300 ms (timeout policy: abort)")
            && err.contains("holds the flight up to here"),
        "{err}"
    );
    let (ok, _, err) = run_dasmat(
        &dir,
        &[
            "replay",
            "--partial",
            "a.hil",
            "-o",
            dir.join("p.csv").to_str().unwrap(),
        ],
    );
    assert!(ok, "{err}");
    // The 400 applied frames, and the held controls of the sample that timed out.
    let rows = Csv::read(&dir.join("p.csv")).column("t").len();
    assert!((400..=402).contains(&rows), "{rows} rows");
}

#[test]
fn a_wrong_frame_rate_and_an_absent_ardupilot_are_clear_errors() {
    let Some(py) = python() else { return };
    let port = free_port();
    let dir = scratch_dir("ardupilot_rate");
    let fc = start_client(
        &py,
        "ardupilot_json_fc.py",
        &[
            "--sim",
            &format!("127.0.0.1:{port}"),
            "--rate",
            "50",
            "--connect-timeout",
            "3",
        ],
    );
    let (ok, _, err) = fly(&dir, &[&format!("127.0.0.1:{port}"), "2"]);
    let _ = finish_client(fc);
    assert!(!ok);
    assert!(
        err.contains("ArduPilot runs at 50 Hz (its SIM_RATE_HZ) but this simulation at 400 Hz"),
        "{err}"
    );
    let src = format!(
        "let ac = aircraft(\"beaver\");\nlet sim = simulation(ac, ac.trim(#{{ tas: 45.0, altitude: 1828.8 }}));\nsim.integrator(\"rk4\", 0.0025);\nsim.ardupilot(#{{ bind: \"127.0.0.1:{}\", connect_timeout: 0.3 }});\nsim.run(1.0);\n",
        free_port()
    );
    std::fs::write(dir.join("a.rhai"), src).unwrap();
    let (ok, _, err) = run_dasmat(&dir, &["run", "a.rhai", "--quiet"]);
    assert!(
        !ok && err.contains("no servo packet came to 127.0.0.1:") && err.contains("--model JSON:127.0.0.1"),
        "{err}"
    );
    let bad = |body: &str| -> String {
        std::fs::write(
            dir.join("b.rhai"),
            format!("let ac = aircraft(\"beaver\");\nlet sim = simulation(ac, ac.trim(#{{ tas: 45.0, altitude: 1828.8 }}));\n{body}\n"),
        )
        .unwrap();
        let (ok, _, err) = run_dasmat(&dir, &["run", "b.rhai", "--quiet"]);
        assert!(!ok);
        err
    };
    let e = bad("sim.ardupilot(#{ rate: 0.5 });");
    assert!(e.contains("rate is ArduPilot's SIM_RATE_HZ"), "{e}");
    let e = bad("sim.ardupilot(#{ channels: #{ elevator: #{ channel: 1, at_1000: 0.1, at_2000: -0.1 } } });");
    assert!(e.contains("unknown control `elevator`"), "{e}");
    let e = bad("sim.ardupilot(#{ channels: #{ deltae: #{ channel: 32, at_1000: 0.1, at_2000: -0.1 } } });");
    assert!(e.contains("channel must be 0..31"), "{e}");
    let e = bad("sim.ardupilot(#{ channels: #{ deltae: #{ channel: 1, at_1000: 3.0, at_2000: -0.1 } } });");
    assert!(e.contains("outside the control's limits"), "{e}");
}

#[test]
fn thirty_two_channels_real_time_and_the_hil_command() {
    let Some(py) = python() else { return };
    // 32 channels, lockstep.
    let port = free_port();
    let dir = scratch_dir("ardupilot_32");
    let fc = start_client(
        &py,
        "ardupilot_json_fc.py",
        &["--sim", &format!("127.0.0.1:{port}"), "--channels", "32"],
    );
    let (ok, out, err) = fly(&dir, &[&format!("127.0.0.1:{port}"), "2", "400", "timeout=2"]);
    let _ = finish_client(fc);
    assert!(ok, "{err}");
    assert!(out.contains("800 32-channel packets"), "{out}");
    assert_eq!(stat(&out, "lost"), 0, "{out}");
    // Real time at 100 Hz: paced by the wall clock.
    let port = free_port();
    let fc = start_client(
        &py,
        "ardupilot_json_fc.py",
        &["--sim", &format!("127.0.0.1:{port}"), "--rate", "100"],
    );
    let start = std::time::Instant::now();
    let (ok, out, err) = fly(&dir, &[&format!("127.0.0.1:{port}"), "2", "100", "mode=realtime"]);
    let wall = start.elapsed().as_secs_f64();
    let _ = finish_client(fc);
    assert!(ok, "{err}");
    println!("{out}");
    assert_eq!(stat(&out, "sent"), 199, "{out}");
    assert!(stat(&out, "answered") >= 150, "{out}");
    assert!(out.contains("real time: send jitter p50"), "{out}");
    assert!(wall >= 1.95, "{wall} s");
    // The same flight from the command line, no script.
    let port = free_port();
    let fc = start_client(&py, "ardupilot_json_fc.py", &["--sim", &format!("127.0.0.1:{port}")]);
    let out_dir = dir.join("cli");
    let (ok, out, err) = run_dasmat(
        &dir,
        &[
            "hil",
            "--protocol",
            "ardupilot-json",
            &format!("127.0.0.1:{port}"),
            "--seconds",
            "2",
            "--quiet",
            "--out",
            out_dir.to_str().unwrap(),
        ],
    );
    let _ = finish_client(fc);
    assert!(ok, "{err}");
    assert!(out.contains("last frame 800"), "{out}");
    assert!(out_dir.join("hil_ardupilot.csv").is_file() && out_dir.join("hil_ardupilot.hil").is_file());
    let (ok, _, err) = run_dasmat(&dir, &["hil", "--protocol", "ardupilot-json", "--drop-every", "3"]);
    assert!(!ok && err.contains("are the project link's"), "{err}");
}

/// A servo packet (16 channels at 1500 µs) of `rate` Hz and frame `frame`.
fn servo(rate: u16, frame: u32) -> Vec<u8> {
    let mut v = vec![];
    v.extend_from_slice(&18458u16.to_le_bytes());
    v.extend_from_slice(&rate.to_le_bytes());
    v.extend_from_slice(&frame.to_le_bytes());
    for _ in 0..16 {
        v.extend_from_slice(&1500u16.to_le_bytes());
    }
    v
}

/// A lockstep ArduPilot stand-in in Rust at 400 Hz sending to `sim`: frame 1 (again every
/// second until the first state comes), then each state answered with the next frame, until
/// 2 s pass without one. At frame 100 it plays `scene`: "hijack" (another socket sends frame 0,
/// then answers every state it gets) or "restart" (ArduPilot goes on from a new socket, its
/// frame counter from 1). Returns (states to ArduPilot, states to the other socket).
fn rust_ardupilot(sim: String, scene: &'static str) -> std::thread::JoinHandle<(u64, u64)> {
    use std::net::UdpSocket;
    use std::time::Duration;
    fn answer(sock: &UdpSocket, sim: &str, mut frame: u32, stop_at: u32) -> u64 {
        sock.set_read_timeout(Some(Duration::from_secs(2))).unwrap();
        let mut buf = [0u8; 4096];
        let mut states = 0;
        while let Ok(n) = sock.recv(&mut buf) {
            if n == 0 {
                continue;
            }
            states += 1;
            frame += 1;
            if frame == stop_at {
                break;
            }
            let _ = sock.send_to(&servo(400, frame), sim);
        }
        states
    }
    std::thread::spawn(move || {
        let sock = UdpSocket::bind("127.0.0.1:0").unwrap();
        sock.set_read_timeout(Some(Duration::from_secs(1))).unwrap();
        let mut buf = [0u8; 4096];
        let mut first = 0;
        // The simulator starts after this thread: frame 1 again every second until it answers
        // (seldom enough that a copy does not reach a simulator that answered the first).
        for _ in 0..30 {
            sock.send_to(&servo(400, 1), &sim).unwrap();
            if let Ok(n) = sock.recv(&mut buf) {
                first = n;
                break;
            }
        }
        if first == 0 {
            return (0, 0);
        }
        let mut states = 1;
        let _ = sock.send_to(&servo(400, 2), &sim);
        states += answer(&sock, &sim, 2, 100);
        // Frame 100 is due now.
        match scene {
            "hijack" => {
                let other = UdpSocket::bind("127.0.0.1:0").unwrap();
                other.send_to(&servo(400, 0), &sim).unwrap();
                let (o, s) = (other, sim.clone());
                let hijacker = std::thread::spawn(move || answer(&o, &s, 0, u32::MAX));
                let _ = sock.send_to(&servo(400, 100), &sim);
                states += answer(&sock, &sim, 100, u32::MAX);
                (states, hijacker.join().unwrap())
            }
            _ => {
                let fresh = UdpSocket::bind("127.0.0.1:0").unwrap();
                fresh.send_to(&servo(400, 1), &sim).unwrap();
                states += answer(&fresh, &sim, 1, u32::MAX);
                (states, 0)
            }
        }
    })
}

/// ArduPilot's link hijacked, and ArduPilot really restarted on a new port, through
/// `dasmat hil --protocol ardupilot-json` and the script's options: a restart claimed from a new
/// address while ArduPilot still answers is held and refused (the hijacker gets no state, the
/// run flies on with ArduPilot); a real one is taken once the old address has been silent for
/// `--restart-silence`, printed and reported. Bad settings are clear errors.
#[test]
fn a_restart_from_a_new_address_waits_for_the_old_one_to_fall_silent() {
    let dir = scratch_dir("ardupilot_restart_silence");
    dasmat_bin();
    // Hijacked, from the command line (default restart silence: 1 s).
    let port = free_port();
    let sim = format!("127.0.0.1:{port}");
    let fc = rust_ardupilot(sim.clone(), "hijack");
    let out_dir = dir.join("cli");
    let (ok, out, err) = run_dasmat(
        &dir,
        &[
            "hil",
            "--protocol",
            "ardupilot-json",
            &sim,
            "--seconds",
            "1",
            "--timeout",
            "2",
            "--quiet",
            "--out",
            out_dir.to_str().unwrap(),
        ],
    );
    let (to_ardupilot, to_hijacker) = fc.join().unwrap();
    assert!(ok, "{err}");
    println!("{out}\n{err}");
    assert_eq!((to_ardupilot, to_hijacker), (399, 0));
    assert_eq!(
        (stat(&out, "answered"), stat(&out, "lost"), stat(&out, "restarts")),
        (400, 0, 0),
        "{out}"
    );
    assert!(
        out.contains("1 restart claims from a new address, 0 taken (after 1.00 s of silence)"),
        "{out}"
    );
    assert!(out.contains("last frame 400"), "{out}");
    assert!(
        err.contains("claims that ArduPilot restarted (frame 0 after frame 99); held until ArduPilot's address"),
        "{err}"
    );
    // Really restarted on a new port, from the command line and from the script's options.
    for how in ["cli", "script"] {
        let port = free_port();
        let sim = format!("127.0.0.1:{port}");
        let fc = rust_ardupilot(sim.clone(), "restart");
        let start = std::time::Instant::now();
        let (ok, out, err) = if how == "cli" {
            run_dasmat(
                &dir,
                &[
                    "hil",
                    "--protocol",
                    "ardupilot-json",
                    &sim,
                    "--seconds",
                    "1",
                    "--timeout",
                    "2",
                    "--restart-silence",
                    "0.3",
                    "--quiet",
                    "--out",
                    out_dir.to_str().unwrap(),
                ],
            )
        } else {
            fly(&dir, &[&sim, "1", "400", "timeout=2", "restart_silence=0.3"])
        };
        let wall = start.elapsed().as_secs_f64();
        let (to_ardupilot, _) = fc.join().unwrap();
        assert!(ok, "{how}: {err}");
        assert_eq!(to_ardupilot, 399, "{how}");
        assert_eq!(
            (stat(&out, "answered"), stat(&out, "lost"), stat(&out, "restarts")),
            (400, 0, 1),
            "{how}: {out}"
        );
        assert!(
            out.contains("1 restart claims from a new address, 1 taken (after 0.30 s of silence)"),
            "{how}: {out}"
        );
        assert!(
            out.contains("ArduPilot moved from 127.0.0.1:") && out.contains("last frame 301"),
            "{how}: {out}"
        );
        assert!(
            err.contains("ArduPilot restarted from a new address: 127.0.0.1:")
                && err.contains("(frame 1 after frame 99; "),
            "{how}: {err}"
        );
        assert!(wall > 0.3, "{how}: {wall} s");
    }
    // Bad settings.
    let (ok, _, err) = run_dasmat(&dir, &["hil", "--protocol", "ardupilot-json", "--restart-silence=-1"]);
    assert!(!ok && err.contains("--restart-silence must be 0 to 3600 s"), "{err}");
    let (ok, _, err) = run_dasmat(&dir, &["hil", "127.0.0.1:9", "--restart-silence", "1"]);
    assert!(
        !ok && err.contains("--restart-silence is for --protocol ardupilot-json"),
        "{err}"
    );
    std::fs::write(
        dir.join("b.rhai"),
        "let ac = aircraft(\"beaver\");\nlet sim = simulation(ac, ac.trim(#{ tas: 45.0, altitude: 1828.8 }));\nsim.ardupilot(#{ restart_silence: -0.5 });\n",
    )
    .unwrap();
    let (ok, _, err) = run_dasmat(&dir, &["run", "b.rhai", "--quiet"]);
    assert!(
        !ok && err.contains("ardupilot: restart_silence (s) is how long"),
        "{err}"
    );
}

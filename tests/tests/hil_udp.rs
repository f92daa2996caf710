//! Flight computer in the loop over UDP, lockstep, with the stand-in flight computer
//! (`dasmat fc-sil`, the same f32 autopilot and link session as the firmware): it holds
//! altitude, captures an altitude and a heading change, the link counts zero lost and corrupt
//! frames, and the replay of the recorded session is bit for bit the same; then the same with
//! injected faults, and the timeout and restart policies.

use dasmat_tests::hil::{
    assert_clean_link, assert_holds_and_captures, assert_replay_is_exact, link_stat as stat, run_hil_script,
    run_hil_script_with, start_sil,
};
use dasmat_tests::{run_dasmat, scratch_dir, Csv};

#[test]
fn lockstep_flight_with_the_stand_in_flight_computer_and_exact_replay() {
    let (mut sil, addr) = start_sil(&[]);
    let dir = scratch_dir("hil_udp");
    let (ok, out, err) = run_hil_script(&dir, &[&addr]);
    let _ = sil.wait();
    assert!(ok, "{err}");
    assert_clean_link(&out);
    let csv = Csv::read(&dir.join("hil_udp.csv"));
    assert_holds_and_captures(&csv);
    assert_replay_is_exact(&dir, "hil_udp");
}

#[test]
fn injected_faults_are_counted_and_handled() {
    // Drop every 97th sensor frame, corrupt every 89th reply, restart after 3000 answers.
    let (mut sil, addr) = start_sil(&["--drop-every", "97", "--corrupt-every", "89", "--restart-after", "3000"]);
    let dir = scratch_dir("hil_udp_faults");
    let (ok, out, err) = run_hil_script(&dir, &[&addr, "0.02"]);
    let _ = sil.wait();
    assert!(ok, "{err}");
    assert!(stat(&out, "lost") > 50 && stat(&out, "corrupt") > 50, "{out}");
    assert_eq!(stat(&out, "restarts"), 1, "{out}");
    // Holding the last command through the faults, the flight computer still captures.
    let csv = Csv::read(&dir.join("hil_udp.csv"));
    let (t, h) = (csv.column("t"), csv.column("H"));
    let last = h.len() - 1;
    assert!(
        t[last] > 139.0 && (h[last] - 1878.8).abs() < 3.0,
        "H {} at the end",
        h[last]
    );
}

#[test]
fn timeout_abort_restart_stop_and_unreachable_peer() {
    let src = |policy: &str, peer: &str| {
        format!(
            "let ac = aircraft(\"beaver\");\nlet t = ac.trim(#{{ tas: 45.0, altitude: 1828.8 }});\nlet s = simulation(ac, t);\ns.link(#{{ peer: \"{peer}\", timeout: 0.05, handshake_timeout: 1.0, {policy} }});\nlet r = s.run(120.0);\n"
        )
    };
    let dir = scratch_dir("hil_udp_policies");
    let run = |name: &str, text: String| {
        let p = dir.join(format!("{name}.rhai"));
        std::fs::write(&p, text).unwrap();
        run_dasmat(&dir, &["run", p.to_str().unwrap(), "--quiet"])
    };
    let (mut sil, addr) = start_sil(&["--drop-every", "400"]);
    let (ok, _, err) = run("abort", src("on_timeout: \"abort\"", &addr));
    let _ = sil.kill();
    assert!(
        !ok && err.contains("no actuator frame for step") && err.contains("abort"),
        "{err}"
    );
    let (mut sil, addr) = start_sil(&["--restart-after", "500"]);
    let (ok, _, err) = run("stop", src("on_restart: \"stop\"", &addr));
    let _ = sil.kill();
    assert!(!ok && err.contains("restarted"), "{err}");
    let (ok, _, err) = run("nobody", src("on_timeout: \"hold\"", "127.0.0.1:9"));
    assert!(!ok && err.contains("no handshake answer"), "{err}");
    // Settings refused before anything is sent, each saying what to change.
    let settings = |name: &str, link: &str| {
        run(
            name,
            format!("let ac = aircraft(\"beaver\");\nlet s = simulation(ac, ac.trim(#{{ tas: 45.0, altitude: 1828.8 }}));\ns.link(#{{ {link} }});\n"),
        )
    };
    for (name, link, want) in [
        (
            "budget",
            r#"transport: "serial", device: "/dev/null", baud: 9600, period: 0.02"#,
            "at 9600 baud the line carries 960 B/s",
        ),
        (
            "mode",
            r#"peer: "127.0.0.1:9", mode: "asap""#,
            "mode must be \"lockstep\" or \"realtime\"",
        ),
        (
            "faults",
            r#"peer: "127.0.0.1:9", faults: #{ drop_every: -1 }"#,
            "drop_every must be a whole number",
        ),
        ("faults_key", r#"peer: "127.0.0.1:9", faults: #{ drop: 3 }"#, "drop"),
        (
            "transport",
            r#"transport: "can", peer: "x""#,
            "transport must be \"udp\", \"tcp\", \"serial\" or \"internal\"",
        ),
        (
            "timeout",
            r#"peer: "127.0.0.1:9", timeout: 0.0"#,
            "timeout between 0 and 60 s",
        ),
    ] {
        let (ok, _, err) = settings(name, link);
        assert!(!ok && err.contains(want), "{name}: {err}");
    }
    // A flight computer whose control laws run at another rate.
    let (mut sil, addr) = start_sil(&["--period", "0.01"]);
    let (ok, _, err) = run("period", src("on_timeout: \"hold\", period: 0.02", &addr));
    let _ = sil.kill();
    assert!(
        !ok && err.contains("runs its control laws every 0.01 s") && err.contains("set the link's period to 0.01"),
        "{err}"
    );
    // A TCP flight computer that is not there.
    let (ok, _, err) = run("tcp_nobody", src("transport: \"tcp\"", "127.0.0.1:9"));
    assert!(!ok && err.contains("cannot connect to 127.0.0.1:9"), "{err}");
}

#[test]
fn lockstep_over_a_serial_pseudo_terminal() {
    // The stand-in flight computer on a new pty (as QEMU's -serial pty), the simulator opening
    // its /dev/pts/N through the serialport crate.
    let (mut sil, device) = start_sil(&["--serial-pty"]);
    assert!(device.starts_with("/dev/"), "{device}");
    let dir = scratch_dir("hil_serial");
    // The user's script with the device as its peer argument: a path selects the serial link.
    let (ok, out, err) = run_hil_script(&dir, &[&device]);
    if !ok {
        let _ = sil.kill();
    }
    let _ = sil.wait();
    assert!(ok, "{err}");
    assert_clean_link(&out);
    let csv = Csv::read(&dir.join("hil_udp.csv"));
    let h = csv.column("H");
    assert!((h[h.len() - 1] - 1878.8).abs() < 2.0);
    // An absent device is a clear error, not a hang.
    let bad = dir.join("bad.rhai");
    std::fs::write(&bad, "let ac = aircraft(\"beaver\");\nlet t = ac.trim(#{ tas: 45.0, altitude: 1828.8 });\nlet s = simulation(ac, t);\ns.link(#{ transport: \"serial\", device: \"/dev/dasmat-no-such-port\" });\ns.run(1.0);\n").unwrap();
    let (ok, _, err) = run_dasmat(&dir, &["run", bad.to_str().unwrap(), "--quiet"]);
    assert!(!ok && err.contains("cannot open /dev/dasmat-no-such-port"), "{err}");
}

#[test]
fn lockstep_over_tcp() {
    let (mut sil, addr) = start_sil(&["--tcp"]);
    assert!(addr.starts_with("tcp:"), "{addr}");
    let dir = scratch_dir("hil_tcp");
    let (ok, out, err) = run_hil_script(&dir, &[&addr]);
    let _ = sil.wait();
    assert!(ok, "{err}");
    assert_clean_link(&out);
    assert_holds_and_captures(&Csv::read(&dir.join("hil_udp.csv")));
}

#[test]
fn real_time_pacing_with_late_answers() {
    // Every 25th answer comes 30 ms late: past the next 20 ms sample, so it is given up (the
    // last command held) and counted late when it arrives.
    let (mut sil, addr) = start_sil(&["--delay-every", "25", "--delay-ms", "30"]);
    let dir = scratch_dir("hil_realtime");
    std::fs::write(
        dir.join("rt.rhai"),
        r#"
let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8, controls: #{ n: 1800.0 } });
let sim = simulation(ac, trim);
sim.link(#{ peer: ARGS[0], period: 0.02, mode: "realtime", timeout: 0.2 });
let res = sim.run(3.0);
print(res.link_report());
print(`jitter_p99 ${res.link_stat("jitter_p99")}`);
"#,
    )
    .unwrap();
    let start = std::time::Instant::now();
    let (ok, out, err) = run_dasmat(&dir, &["run", "rt.rhai", "--quiet", "--", &addr]);
    let wall = start.elapsed().as_secs_f64();
    let _ = sil.wait();
    assert!(ok, "{err}");
    println!("{out}");
    // Paced by the wall clock: 150 samples 20 ms apart take at least 2.98 s (a lockstep run of
    // the same length takes a few tens of milliseconds).
    assert!(wall >= 2.95, "the run took {wall} s");
    assert_eq!(stat(&out, "sent"), 150, "{out}");
    // The six delayed answers are given up and come late; a loaded machine may miss a few more
    // samples (each overrun shows in the report), but every given-up answer still arrives.
    let (lost, late) = (stat(&out, "lost"), stat(&out, "late"));
    assert!(lost >= 6 && late == lost, "{out}");
    assert_eq!(stat(&out, "answered") + lost, 150, "{out}");
    assert!(out.contains("real time: send jitter p50"), "{out}");
    let p99: f64 = out
        .lines()
        .find_map(|l| l.strip_prefix("jitter_p99 "))
        .and_then(|v| v.parse().ok())
        .unwrap();
    // The jitter is measured (its size depends on the machine's load, so it is not bounded here).
    assert!(p99.is_finite() && p99 >= 0.0, "jitter p99 {p99} s");
}

#[test]
fn linked_run_in_turbulence_replays_bit_for_bit() {
    // Moderate Dryden turbulence (seed 7) over a 5 m/s wind: the recording carries both, and
    // the seeded gusts come out the same in the replay.
    let (mut sil, addr) = start_sil(&[]);
    let dir = scratch_dir("hil_turbulence");
    let (ok, out, err) = run_hil_script_with(
        &dir,
        &["--turbulence", "moderate:7", "--wind", "5@200"],
        &[&addr],
        false,
    );
    let _ = sil.wait();
    assert!(ok, "{err}");
    assert_eq!((stat(&out, "sent"), stat(&out, "lost")), (7000, 0), "{out}");
    let csv = Csv::read(&dir.join("hil_udp.csv"));
    // The gusts move the aircraft: before the commands at 40 s, calm air leaves the wings level
    // to 1e-6 degrees and the altitude to 1e-5 m; here the bank reaches degrees and the height
    // wanders by metres.
    let (t, h, phi) = (csv.column("t"), csv.column("H"), csv.column("phi"));
    let before: Vec<usize> = (0..t.len()).filter(|&k| t[k] < 40.0).collect();
    let max_phi = before.iter().map(|&k| phi[k].abs().to_degrees()).fold(0.0, f64::max);
    let (hmin, hmax) = before
        .iter()
        .fold((f64::MAX, f64::MIN), |(a, b), &k| (a.min(h[k]), b.max(h[k])));
    assert!(
        max_phi > 1.0 && hmax - hmin > 2.0,
        "bank {max_phi}°, height spread {} m",
        hmax - hmin
    );
    assert_replay_is_exact(&dir, "hil_udp");
}

#[test]
fn dasmat_hil_flies_the_standard_scenario_without_a_script() {
    let (mut sil, addr) = start_sil(&["--tcp"]);
    let dir = scratch_dir("dasmat_hil");
    let (ok, out, err) = run_dasmat(&dir, &["hil", &addr, "--out", dir.to_str().unwrap(), "--quiet"]);
    let _ = sil.wait();
    assert!(ok, "{err}");
    assert_clean_link(&out);
    assert_holds_and_captures(&Csv::read(&dir.join("hil_udp.csv")));
    assert_replay_is_exact(&dir, "hil_udp");
    // Bad flags are refused before anything starts.
    let (ok, _, err) = run_dasmat(&dir, &["hil", &addr, "--timeout", "-1"]);
    assert!(!ok && err.contains("--timeout must be positive"), "{err}");
    let (ok, _, err) = run_dasmat(
        &dir,
        &[
            "hil",
            "/dev/dasmat-no-such-port",
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
        ],
    );
    assert!(!ok && err.contains("cannot open /dev/dasmat-no-such-port"), "{err}");
}

//! Flight computer in the loop over UDP, lockstep, with the stand-in flight computer
//! (`dasmat fc-sil`, the same f32 autopilot and link session as the firmware): it holds
//! altitude, captures an altitude and a heading change, the link counts zero lost and corrupt
//! frames, and the replay of the recorded session is bit for bit the same; then the same with
//! injected faults, and the timeout and restart policies.

use dasmat_tests::{dasmat_bin, run_dasmat, scratch_dir, workspace_root, Csv};
use std::io::{BufRead, BufReader};
use std::process::{Child, Command, Stdio};

/// Starts `dasmat fc-sil` on a free port; returns the process and its address.
fn start_sil(extra: &[&str]) -> (Child, String) {
    let mut child = Command::new(dasmat_bin())
        .args(["fc-sil", "--bind", "127.0.0.1:0", "--announce"])
        .args(extra)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("start fc-sil");
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    let addr = line.trim().rsplit(' ').next().unwrap().to_string();
    (child, addr)
}

fn column(csv: &Csv, name: &str) -> Vec<f64> {
    let i = csv
        .header
        .iter()
        .position(|h| h.split(" [").next() == Some(name))
        .unwrap();
    csv.rows.iter().map(|r| r[i].parse().unwrap()).collect()
}

fn stat(out: &str, what: &str) -> u64 {
    // "link: 7000 sent, 7000 answered, 0 lost, …"
    let line = out
        .lines()
        .find(|l| l.starts_with("link:"))
        .unwrap_or_else(|| panic!("no link report in\n{out}"));
    line.split([',', ';'])
        .find(|p| p.trim_end().ends_with(what))
        .and_then(|p| p.split_whitespace().rev().nth(1))
        .and_then(|n| n.parse().ok())
        .unwrap_or_else(|| panic!("{what} in {line}"))
}

#[test]
fn lockstep_flight_with_the_stand_in_flight_computer_and_exact_replay() {
    let (mut sil, addr) = start_sil(&[]);
    let dir = scratch_dir("hil_udp");
    let script = workspace_root().join("scripts/hil_udp_sil.rhai");
    let (ok, out, err) = run_dasmat(
        &dir,
        &[
            "run",
            script.to_str().unwrap(),
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
            "--",
            &addr,
        ],
    );
    let _ = sil.wait();
    assert!(ok, "{err}");
    assert_eq!(
        (stat(&out, "sent"), stat(&out, "lost"), stat(&out, "corrupt")),
        (7000, 0, 0),
        "{out}"
    );
    let csv = Csv::read(&dir.join("hil_udp.csv"));
    let (t, h, psi) = (column(&csv, "t"), column(&csv, "H"), column(&csv, "psi"));
    for k in 0..t.len() {
        if t[k] < 40.0 {
            assert!((h[k] - 1828.8).abs() < 1.0, "hold: H {} at {}", h[k], t[k]);
        }
        if t[k] >= 110.0 {
            assert!((h[k] - 1878.8).abs() < 2.0, "altitude select: H {} at {}", h[k], t[k]);
            assert!(
                (psi[k].to_degrees() - 30.0).abs() < 2.0,
                "heading select: {} at {}",
                psi[k].to_degrees(),
                t[k]
            );
        }
    }
    let replay = dir.join("replay.csv");
    let (ok, _, err) = run_dasmat(
        &dir,
        &[
            "replay",
            dir.join("hil_udp.hil").to_str().unwrap(),
            "-o",
            replay.to_str().unwrap(),
        ],
    );
    assert!(ok, "{err}");
    assert_eq!(
        std::fs::read(&replay).unwrap(),
        std::fs::read(dir.join("hil_udp.csv")).unwrap(),
        "replay is bit for bit"
    );
}

#[test]
fn injected_faults_are_counted_and_handled() {
    // Drop every 97th sensor frame, corrupt every 89th reply, restart after 3000 answers.
    let (mut sil, addr) = start_sil(&["--drop-every", "97", "--corrupt-every", "89", "--restart-after", "3000"]);
    let dir = scratch_dir("hil_udp_faults");
    let script = workspace_root().join("scripts/hil_udp_sil.rhai");
    let (ok, out, err) = run_dasmat(
        &dir,
        &[
            "run",
            script.to_str().unwrap(),
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
            "--",
            &addr,
            "0.02",
        ],
    );
    let _ = sil.wait();
    assert!(ok, "{err}");
    assert!(stat(&out, "lost") > 50 && stat(&out, "corrupt") > 50, "{out}");
    assert_eq!(stat(&out, "restarts"), 1, "{out}");
    // Holding the last command through the faults, the flight computer still captures.
    let csv = Csv::read(&dir.join("hil_udp.csv"));
    let (t, h) = (column(&csv, "t"), column(&csv, "H"));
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
}

#[test]
fn lockstep_over_a_serial_pseudo_terminal() {
    // The stand-in flight computer on a new pty (as QEMU's -serial pty), the simulator opening
    // its /dev/pts/N through the serialport crate.
    let (mut sil, device) = start_sil(&["--serial-pty"]);
    assert!(device.starts_with("/dev/"), "{device}");
    let dir = scratch_dir("hil_serial");
    // The user's script with the device as its peer argument: a path selects the serial link.
    let script = workspace_root().join("scripts/hil_udp_sil.rhai");
    let (ok, out, err) = run_dasmat(
        &dir,
        &[
            "run",
            script.to_str().unwrap(),
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
            "--",
            &device,
        ],
    );
    if !ok {
        let _ = sil.kill();
    }
    let _ = sil.wait();
    assert!(ok, "{err}");
    assert_eq!(
        (stat(&out, "sent"), stat(&out, "lost"), stat(&out, "corrupt")),
        (7000, 0, 0),
        "{out}"
    );
    let csv = Csv::read(&dir.join("hil_udp.csv"));
    let h = column(&csv, "H");
    assert!((h[h.len() - 1] - 1878.8).abs() < 2.0);
    // An absent device is a clear error, not a hang.
    let bad = dir.join("bad.rhai");
    std::fs::write(&bad, "let ac = aircraft(\"beaver\");\nlet t = ac.trim(#{ tas: 45.0, altitude: 1828.8 });\nlet s = simulation(ac, t);\ns.link(#{ transport: \"serial\", device: \"/dev/dasmat-no-such-port\" });\ns.run(1.0);\n").unwrap();
    let (ok, _, err) = run_dasmat(&dir, &["run", bad.to_str().unwrap(), "--quiet"]);
    assert!(!ok && err.contains("cannot open /dev/dasmat-no-such-port"), "{err}");
}

//! FlightGear's native FDM output (net_fdm v24 and v25, big-endian) of
//! `scripts/flightgear_view.rhai`, decoded by the `flightgear-python` package's own structs (as
//! FlightGear reads them) and compared field by field with the simulated trajectory.

use dasmat_tests::interop::python_with;
use dasmat_tests::qemu::free_port;
use dasmat_tests::{run_dasmat, scratch_dir, workspace_root, Csv};
use serde_json::Value;
use std::io::{BufRead, BufReader, Read};
use std::process::{Command, Stdio};

/// Runs `scripts/flightgear_view.rhai -- 127.0.0.1:PORT VERSION ARGS` with its files in `dir`.
fn run_view(dir: &std::path::Path, port: u16, version: u32, args: &[&str]) -> (bool, String, String) {
    let script = workspace_root().join("scripts/flightgear_view.rhai");
    let (peer, version) = (format!("127.0.0.1:{port}"), version.to_string());
    let mut all = vec![
        "run",
        script.to_str().unwrap(),
        "--quiet",
        "--out",
        ".",
        "--",
        &peer,
        &version,
    ];
    all.extend_from_slice(args);
    run_dasmat(dir, &all)
}

fn check_version(version: u32, bytes: usize) {
    let Some(py) = python_with(&["flightgear_python"]) else {
        return;
    };
    let dir = scratch_dir(&format!("flightgear_v{version}"));
    let port = free_port();
    let mut listener = Command::new(&py)
        .arg(workspace_root().join("tests/python/fg_listen.py"))
        .args([port.to_string(), version.to_string(), "126".into()])
        .stdout(Stdio::piped())
        .spawn()
        .expect("start fg_listen.py");
    let mut out = BufReader::new(listener.stdout.take().unwrap());
    let mut ready = String::new();
    out.read_line(&mut ready).unwrap();
    assert_eq!(ready.trim(), "ready");
    let (ok, _, err) = run_view(&dir, port, version, &["5", "fast"]);
    assert!(ok, "{err}");
    let mut json = String::new();
    out.read_to_string(&mut json).unwrap();
    assert!(listener.wait().unwrap().success());
    let packets: Vec<Value> = serde_json::from_str(json.trim()).unwrap();
    let csv = Csv::read(&dir.join("flightgear_view.csv"));
    assert_eq!(
        packets.len(),
        csv.column("t").len(),
        "one packet per 0.04 s, as recorded"
    );
    let f = |p: &Value, k: &str| p[k].as_f64().unwrap_or_else(|| panic!("{k} in {p}"));
    let (lat0, lon0) = (52.0f64.to_radians(), 4.37f64.to_radians());
    let mut elevator_ratio = None;
    for (i, p) in packets.iter().enumerate() {
        assert_eq!(f(p, "version") as u32, version);
        assert_eq!(f(p, "bytes") as usize, bytes);
        for (k, col) in [
            ("theta_rad", "theta"),
            ("phi_rad", "phi"),
            ("psi_rad", "psi"),
            ("alpha_rad", "alpha"),
            ("beta_rad", "beta"),
        ] {
            assert!(
                (f(p, k) - csv.num(i, col)).abs() < 1e-6,
                "{k} at row {i}: {} vs {}",
                f(p, k),
                csv.num(i, col)
            );
        }
        assert!((f(p, "alt_m") - csv.num(i, "H")).abs() < 1e-9);
        // 1 kt = 0.514444 m/s, 1 ft = 0.3048 m.
        assert!((f(p, "vcas") * 0.514_444 - csv.num(i, "Vi")).abs() < 1e-4);
        assert!((f(p, "climb_rate_ft_per_s") * 0.3048 - csv.num(i, "Hdot")).abs() < 1e-4);
        // The position over the WGS-84 ellipsoid: a metre north is 1/(M + h) rad of latitude,
        // M = 6,373,000 m at 52° (to 0.1 %).
        let (xe, ye) = (csv.num(i, "xe"), csv.num(i, "ye"));
        assert!((f(p, "lat_rad") - lat0 - xe / 6.3747e6).abs() < 1e-3 * xe.abs() / 6.37e6 + 1e-12);
        assert!((f(p, "lon_rad") - lon0 - ye / (6.3927e6 * lat0.cos())).abs() < 1e-3 * ye.abs() / 3.9e6 + 1e-12);
        // Surfaces, normalised by the control's full deflection: a fixed ratio.
        let r = f(p, "elevator") / csv.num(i, "deltae");
        let r0 = *elevator_ratio.get_or_insert(r);
        assert!((r - r0).abs() < 1e-5 * r0.abs(), "elevator ratio {r} vs {r0}");
        assert_eq!(f(p, "left_aileron"), -f(p, "right_aileron"));
        assert_eq!(p["rpm"][0].as_f64(), Some(1800.0));
    }
    // The doublet and the step show: the aircraft rolls and pitches in the view.
    let phis: Vec<f64> = packets.iter().map(|p| f(p, "phi_rad").abs()).collect();
    assert!(phis.iter().cloned().fold(0.0, f64::max) > 0.01);
    let first = packets.first().unwrap();
    let last = packets.last().unwrap();
    assert!(f(last, "lat_rad") > f(first, "lat_rad"), "flying north");
}

#[test]
fn net_fdm_v24_decodes_in_flightgear_python() {
    check_version(24, 408);
}

#[test]
fn net_fdm_v25_decodes_in_flightgear_python() {
    check_version(25, 552);
}

#[test]
fn flightgear_bad_settings_are_clear_errors() {
    let dir = scratch_dir("flightgear_errors");
    for (body, want) in [
        (r#"sim.flightgear(#{ version: 23 });"#, "version must be 24"),
        (
            r#"sim.flightgear(#{ rate: 0.0 });"#,
            "rate must be between 0 and 1000 Hz",
        ),
        (r#"sim.flightgear(#{ peer: "nowhere" });"#, "bad address nowhere"),
        (
            r#"sim.flightgear(#{ realtime: "yes" });"#,
            "realtime must be true or false",
        ),
        (
            r#"sim.flightgear(#{ site: #{ lat: 95.0 } });"#,
            "lat must be within ±89°",
        ),
    ] {
        std::fs::write(
            dir.join("f.rhai"),
            format!("let ac = aircraft(\"beaver\");\nlet sim = simulation(ac, ac.trim(#{{ tas: 45.0, altitude: 1000.0 }}));\n{body}\n"),
        )
        .unwrap();
        let (ok, _, err) = run_dasmat(&dir, &["run", "f.rhai", "--quiet"]);
        assert!(!ok && err.contains(want), "{body}: {err}");
    }
}

#[test]
fn the_view_is_paced_by_the_wall_clock() {
    // Nothing needs to listen: FlightGear takes the latest datagram whenever it comes up.
    let dir = scratch_dir("flightgear_paced");
    let port = free_port();
    let start = std::time::Instant::now();
    let (ok, out, err) = run_view(&dir, port, 24, &["1"]);
    assert!(ok, "{err}");
    assert!(out.contains("sent 26 net_fdm v24 packets"), "{out}");
    // 1 s of simulated time shown in real time takes at least the second.
    assert!(start.elapsed().as_secs_f64() >= 0.98, "{:?}", start.elapsed());
}

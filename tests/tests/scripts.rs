//! Every script in `scripts/` runs through the `dasmat` binary, and its outputs are checked by
//! value. The FDC open-loop example is compared bit for bit with the same run made directly on
//! the core.

use dasmat_core::aircraft::beaver::{beaver, cruise_request, NX};
use dasmat_core::integrators::rk4_step;
use dasmat_core::signals::{InputSignal, Signal};
use dasmat_core::wind::WindInput;
use dasmat_tests::{run_dasmat, scratch_dir, workspace_root, Csv};
use std::path::{Path, PathBuf};

/// Scripts that have a check here; a new script without one fails `every_script_is_checked`.
const CHECKED: [&str; 20] = [
    // Checked in tests/tests/nav.rs (approach bands, fc-sil, VOR-NAV).
    "ils_approach",
    "vor_nav",
    // Checked in tests/tests/fit.rs (identification of the Beaver).
    "fit_beaver",
    // Checked in tests/tests/file_laws.rs (NESC case 13.1 against the participants).
    "f16_autopilot",
    // Checked in tests/tests/hil_udp.rs and firmware_qemu.rs, with a flight computer running.
    "hil_udp_sil",
    // Checked in tests/tests/mavlink_hil.rs, with the pymavlink flight computer.
    "hil_mavlink",
    // Checked in tests/tests/ardupilot_json.rs, with the ArduPilot JSON SITL stand-in.
    "hil_ardupilot",
    // Checked in tests/tests/flightgear.rs, with flightgear-python decoding the packets.
    "flightgear_view",
    // Checked in tests/tests/mat_files.rs, with scipy reading its MAT-files.
    "matlab_export",
    "turbulence_moderate",
    "downburst",
    "fdc_open_loop",
    "cruise_trim_modes",
    "elevator_3211",
    "trim_sweep",
    "apilot_altitude_hold",
    "monte_carlo",
    "engine_only",
    "closure_pitch_hold",
    "twin_engine_out",
];

fn script(name: &str) -> PathBuf {
    workspace_root().join("scripts").join(format!("{name}.rhai"))
}

/// Runs a script into a fresh folder; returns the folder and stdout.
fn run(name: &str, extra: &[&str]) -> (PathBuf, String) {
    let out = scratch_dir(&format!("script_{name}{}", extra.join("_").replace(['/', '-'], "_")));
    let s = script(name);
    let mut args = vec!["run", s.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()];
    args.extend_from_slice(extra);
    let (ok, stdout, stderr) = run_dasmat(&out, &args);
    assert!(ok, "{name} failed:\n{stderr}\n{stdout}");
    (out, stdout)
}

fn assert_png(p: &Path) {
    let bytes = std::fs::read(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    assert_eq!(&bytes[..8], b"\x89PNG\r\n\x1a\n", "{} is not a PNG", p.display());
    let (w, h) = (
        u32::from_be_bytes(bytes[16..20].try_into().unwrap()),
        u32::from_be_bytes(bytes[20..24].try_into().unwrap()),
    );
    assert!(w >= 800 && h >= 600, "{}: {w}×{h}", p.display());
    assert!(bytes.len() > 20_000, "{} looks empty", p.display());
}

#[test]
fn every_script_is_checked() {
    let dir = workspace_root().join("scripts");
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "rhai") {
            let stem = p.file_stem().unwrap().to_str().unwrap().to_string();
            assert!(
                CHECKED.contains(&stem.as_str()),
                "scripts/{stem}.rhai has no check in tests/tests/scripts.rs"
            );
        }
    }
}

#[test]
fn fdc_open_loop_matches_a_direct_core_run_bit_for_bit() {
    let (out, stdout) = run("fdc_open_loop", &[]);
    assert!(stdout.contains("after 120 s"));
    assert_png(&out.join("fdc_open_loop.png"));
    let svg = std::fs::read_to_string(out.join("fdc_open_loop.svg")).unwrap();
    assert!(svg.starts_with("<svg") && svg.contains("t [s]") && svg.contains("deltae") && svg.contains("H [m]"));
    let csv = Csv::read(&out.join("fdc_open_loop.csv"));
    assert_eq!(csv.rows.len(), 1201, "120 s at 0.1 s, both ends");
    assert_eq!(csv.header[1], "V [m/s]");

    // The same run on the core.
    let ac = beaver::<f64>();
    let t = ac.trim(&cruise_request()).unwrap();
    let blk = Signal::Block {
        t0: 1.0,
        width: 2.0,
        amplitude: 3.0f64.to_radians(),
    };
    let u_at = |ts: f64| {
        let mut u = t.u;
        for uc in u.iter_mut().take(3) {
            *uc += blk.value(ts);
        }
        u
    };
    // Inputs held over each step at their value at its start.
    let mut x = t.x;
    let names = [
        "V", "alpha", "beta", "p", "q", "r", "psi", "theta", "phi", "xe", "ye", "H",
    ];
    let cols: Vec<Vec<f64>> = names.iter().map(|n| csv.column(n)).collect();
    for k in 0..=12_000usize {
        if k % 10 == 0 {
            let row = k / 10;
            for (i, n) in names.iter().enumerate() {
                assert_eq!(
                    cols[i][row].to_bits(),
                    x[i].to_bits(),
                    "{n} at t = {}: script {} core {}",
                    k as f64 * 0.01,
                    cols[i][row],
                    x[i]
                );
            }
        }
        if k < 12_000 {
            let u = u_at(k as f64 * 0.01);
            let mut f = |_ts: f64, x: &[f64; NX]| ac.derivatives(x, &u, &WindInput::CALM);
            x = rk4_step(&mut f, k as f64 * 0.01, &x, 0.01).unwrap();
        }
    }
    // The inputs really acted: ψ swung by tens of degrees.
    assert!(x[6].to_degrees().abs() > 20.0);
}

#[test]
fn cruise_trim_modes_writes_trim_linear_model_and_modes() {
    let (out, stdout) = run("cruise_trim_modes", &[]);
    for m in ["short period", "phugoid", "Dutch roll", "roll subsidence", "spiral"] {
        assert!(stdout.contains(m), "{m}");
    }
    let op: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("cruise_trim.json")).unwrap()).unwrap();
    assert!((op["states"]["values"][1].as_f64().unwrap() - 0.14438876).abs() < 1e-5);
    let lin: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("cruise_linear.json")).unwrap()).unwrap();
    assert_eq!(lin["outputs"]["names"], serde_json::json!(["nz", "alpha", "Vc"]));
    let modes = lin["modes"].as_array().unwrap();
    let sp = modes.iter().find(|m| m["kind"] == "short period").unwrap();
    assert!((sp["natural_frequency_rad_s"].as_f64().unwrap() - 3.24).abs() < 0.05);
    assert!(out.join("matrices/A.csv").is_file() && out.join("cruise_modes.json").is_file());
}

#[test]
fn elevator_3211_records_the_input_and_the_sensors() {
    let (out, _) = run("elevator_3211", &[]);
    assert_png(&out.join("elevator_3211.png"));
    let csv = Csv::read(&out.join("elevator_3211.csv"));
    assert_eq!(csv.rows.len(), 1001);
    let de = csv.column("deltae");
    let t = csv.column("t");
    let trim = de[0];
    let a = 2f64.to_radians();
    // +a for 2.1 s, −a for 1.4 s, +a for 0.7 s, −a for 0.7 s from t = 1 s.
    for (tq, sign) in [(2.0, 1.0), (3.5, -1.0), (4.5, 1.0), (5.5, -1.0), (7.0, 0.0)] {
        let k = t.iter().position(|x| (*x - tq).abs() < 1e-9).unwrap();
        assert!((de[k] - trim - sign * a).abs() < 1e-12, "t = {tq}");
    }
    let (alpha, vane, q) = (csv.column("alpha"), csv.column("alpha_vane"), csv.column("q"));
    // A vane 2 m ahead of the c.g. sees α − q·2/V (plus the 0.3 m height's effect).
    let k = q
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.abs().total_cmp(&b.1.abs()))
        .unwrap()
        .0;
    assert!((vane[k] - alpha[k]).abs() > 1e-3 && (vane[k] - alpha[k]).signum() == -q[k].signum());
    let (az, az_s) = (csv.column("Az"), csv.column("Az_s"));
    assert!(
        az.iter().zip(&az_s).any(|(a, b)| (a - b).abs() > 1e-3),
        "the IMU off the c.g. sees q̇ terms"
    );
}

#[test]
fn trim_sweep_is_the_elevator_trim_curve() {
    let (out, _) = run("trim_sweep", &[]);
    let csv = Csv::read(&out.join("elevator_trim_curve.csv"));
    assert_eq!(csv.rows.len(), 21);
    let de = csv.column("deltae");
    assert!(de.windows(2).all(|w| w[1] > w[0]), "stable trim curve: δe rises with V");
    // The curve goes through FDC's cruise trim at 45 m/s.
    let v = csv.column("V");
    let k = v.iter().position(|x| *x == 45.0).unwrap();
    assert!((de[k] + 0.04252208).abs() < 1e-5);
}

#[test]
fn altitude_hold_captures_the_altitude_step() {
    let (out, _) = run("apilot_altitude_hold", &[]);
    assert_png(&out.join("apilot_altitude_hold.png"));
    let csv = Csv::read(&out.join("apilot_altitude_hold.csv"));
    let (h, t) = (csv.column("H"), csv.column("t"));
    let target = h[0] + 20.0;
    // Before the step the autopilot holds the trim altitude.
    for (k, tk) in t.iter().enumerate().filter(|(_, tk)| **tk <= 10.0) {
        assert!((h[k] - h[0]).abs() < 0.05, "t = {tk}: H {}", h[k]);
    }
    // Captured within 1 m by 30 s, held there, overshoot under 3 m.
    for (k, tk) in t.iter().enumerate().filter(|(_, tk)| **tk >= 30.0) {
        assert!((h[k] - target).abs() < 1.0, "t = {tk}: H {} vs {target}", h[k]);
    }
    assert!(h.iter().cloned().fold(f64::MIN, f64::max) - target < 3.0);
    let de = csv.column("deltae");
    assert!(
        de.iter()
            .all(|d| (-30f64.to_radians()..=20f64.to_radians()).contains(d)),
        "actuator limits hold"
    );
}

#[test]
fn monte_carlo_batch_is_deterministic_and_shards_merge_to_the_whole() {
    let (full, stdout) = run("monte_carlo", &["--", "24"]);
    assert!(stdout.contains("24 of 24 runs done here, 60.0 s each"), "{stdout}");
    let whole = std::fs::read_to_string(full.join("monte_carlo.csv")).unwrap();
    let csv = Csv::read(&full.join("monte_carlo.csv"));
    assert_eq!(csv.rows.len(), 24);
    assert!(csv.rows.iter().all(|r| r.last().unwrap() == "\"ok\""));
    let phi = csv.column("max_abs:phi");
    assert!(
        phi.iter().all(|p| *p > 0.0) && phi.windows(2).any(|w| w[0] != w[1]),
        "the runs differ"
    );
    // Each job flies the script's 60 s (not a default 10 s: 450 m): about 45 m/s north, give or
    // take a wind of up to 8 m/s and the disturbed heading.
    let xe = csv.column("final:xe");
    assert!(
        xe.iter().all(|x| (2000.0..3300.0).contains(x)),
        "final north positions {xe:?}"
    );
    let mean = xe.iter().sum::<f64>() / xe.len() as f64;
    let printed: f64 = stdout
        .split("mean distance north ")
        .nth(1)
        .and_then(|r| r.split_whitespace().next())
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no mean distance in {stdout}"));
    assert!(
        (printed - mean).abs() < 1e-9 * mean,
        "printed {printed}, the table's mean {mean}"
    );
    // Again: the same bits.
    let (again, _) = run("monte_carlo", &["--", "24", "x"]);
    assert_eq!(std::fs::read_to_string(again.join("monte_carlo.csv")).unwrap(), whole);
    // In three shards, merged.
    let mut files = vec![];
    for k in 1..=3 {
        let shard = format!("{k}/3");
        let (dir, out) = run("monte_carlo", &["--shard", &shard, "--", "24"]);
        assert!(out.contains("8 of 24 runs"), "{out}");
        files.push(dir.join(format!("monte_carlo.shard-{k}-of-3.csv")));
    }
    let merged = scratch_dir("mc_merged").join("merged.csv");
    let mut args = vec!["merge".to_string()];
    args.extend(files.iter().map(|f| f.display().to_string()));
    args.extend(["--out".into(), merged.display().to_string()]);
    let refs: Vec<&str> = args.iter().map(String::as_str).collect();
    let (ok, _, err) = run_dasmat(&full, &refs);
    assert!(ok, "{err}");
    assert_eq!(
        std::fs::read_to_string(&merged).unwrap(),
        whole,
        "merged shards equal the unsharded batch"
    );
    // A missing shard is an error.
    let refs2: Vec<&str> = vec![
        "merge",
        files[0].to_str().unwrap(),
        files[2].to_str().unwrap(),
        "--out",
        merged.to_str().unwrap(),
    ];
    let (ok, _, err) = run_dasmat(&full, &refs2);
    assert!(!ok && err.contains("shard 2 of 3 is missing"), "{err}");
}

#[test]
fn engine_only_shell_static_and_dynamic() {
    let (out, _) = run("engine_only", &[]);
    let (st, dy) = (
        Csv::read(&out.join("engine_static.csv")),
        Csv::read(&out.join("engine_dynamic.csv")),
    );
    let (ps, pd) = (st.column("P"), dy.column("P"));
    let t = st.column("t");
    let k2 = t.iter().position(|x| (*x - 2.0).abs() < 1e-9).unwrap();
    assert!(
        pd[k2] < ps[k2] - 1000.0,
        "the lagged engine trails during the ramp: {} vs {}",
        pd[k2],
        ps[k2]
    );
    assert!(
        (pd.last().unwrap() - ps.last().unwrap()).abs() < 100.0,
        "and catches up"
    );
    assert!(
        ps.last().unwrap() > &(ps[0] + 50_000.0),
        "more manifold pressure and rpm, more power"
    );
    let (pz_cmd, pz_eng) = (dy.column("pz"), dy.column("pz_engine"));
    assert!(
        pz_eng[k2] < pz_cmd[k2] - 0.5,
        "the engine's manifold pressure trails the command"
    );
}

#[test]
fn closure_controller_holds_pitch() {
    let (out, stdout) = run("closure_pitch_hold", &[]);
    assert!(stdout.contains("theta after 30 s"));
    let csv = Csv::read(&out.join("closure_pitch_hold.csv"));
    let th = csv.column("theta");
    let target = th[0] + 3f64.to_radians();
    assert!(
        (th.last().unwrap() - target).abs() < 0.3f64.to_radians(),
        "{} vs {target}",
        th.last().unwrap()
    );
}

#[test]
fn moderate_turbulence_run_is_seeded_and_has_the_specified_intensity() {
    let (out, stdout) = run("turbulence_moderate", &[]);
    assert!(stdout.contains("rms ww"));
    assert_png(&out.join("turbulence_moderate.png"));
    let text = std::fs::read_to_string(out.join("turbulence_moderate.csv")).unwrap();
    let csv = Csv::read(&out.join("turbulence_moderate.csv"));
    // MIL-F-8785C moderate at 6000 ft: σ = 10.3 ft/s = 3.14 m/s (medium-altitude table). Over
    // 120 s (about ten correlation times of L = 533 m) one realisation's rms lies well within
    // a factor of 1.6 of it.
    let sigma = dasmat_core::turbulence::DrydenParameters::at_altitude(
        1828.8,
        dasmat_core::turbulence::Severity::Moderate,
        None,
    )
    .sigma[2];
    assert!((sigma - 10.3 * 0.3048).abs() < 0.01);
    for c in ["uw", "vw", "ww"] {
        let v = csv.column(c);
        let rms = (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
        assert!(rms > sigma / 1.6 && rms < sigma * 1.6, "{c}: rms {rms}");
    }
    let alpha = csv.column("alpha");
    assert!(
        alpha.iter().all(|a| (0.0..0.3).contains(a)),
        "attitude hold keeps α in range"
    );
    let (again, _) = run("turbulence_moderate", &["--", "1", "x"]);
    assert_eq!(
        std::fs::read_to_string(again.join("turbulence_moderate.csv")).unwrap(),
        text,
        "same seed, same bits"
    );
    let (other, _) = run("turbulence_moderate", &["--", "2"]);
    assert_ne!(
        std::fs::read_to_string(other.join("turbulence_moderate.csv")).unwrap(),
        text,
        "another seed, other turbulence"
    );
}

#[test]
fn downburst_run_meets_headwind_downdraft_tailwind() {
    let (out, stdout) = run("downburst", &[]);
    assert!(stdout.contains("lowest altitude"));
    assert_png(&out.join("downburst.png"));
    let csv = Csv::read(&out.join("downburst.csv"));
    let (wn, wd, h, t) = (csv.column("Vw_n"), csv.column("Vw_d"), csv.column("H"), csv.column("t"));
    let k_head = wn.iter().enumerate().min_by(|a, b| a.1.total_cmp(b.1)).unwrap().0;
    let k_tail = wn.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap().0;
    let k_down = wd.iter().enumerate().max_by(|a, b| a.1.total_cmp(b.1)).unwrap().0;
    assert!(
        wn[k_head] < -8.0 && wn[k_tail] > 6.0 && wd[k_down] > 6.0,
        "{} {} {}",
        wn[k_head],
        wn[k_tail],
        wd[k_down]
    );
    assert!(
        t[k_head] < t[k_down] && t[k_down] < t[k_tail],
        "headwind, then downdraft, then tailwind"
    );
    let lowest = h.iter().cloned().fold(f64::MAX, f64::min);
    assert!(
        h[0] - lowest > 150.0,
        "the downdraft and tailwind cost altitude: lowest {lowest}"
    );
}

#[test]
fn twin_engine_out_flies_the_user_written_aircraft() {
    let (dir, out) = run("twin_engine_out", &[]);
    assert_png(&dir.join("twin_engine_out.png"));
    let csv = Csv::read(&dir.join("twin_engine_out.csv"));
    let t = csv.column("t");
    let (tl, tr) = (csv.column("thrust_left"), csv.column("thrust_right"));
    let (psi, fail) = (csv.column("psi"), csv.column("fail_left"));
    // Before the failure: trimmed, symmetric thrust, straight.
    let before = t.iter().position(|&x| x >= 2.9).unwrap();
    assert!(
        (tl[before] - tr[before]).abs() < 1e-6 && tl[before] > 500.0,
        "{} {}",
        tl[before],
        tr[before]
    );
    assert!(psi[before].abs() < 1e-9 && fail[before] == 0.0);
    // After it: the left engine's thrust decays with its lag (0.8 s), the right one holds, the
    // aircraft yaws toward the dead engine (left, ψ falls).
    let k = t.iter().position(|&x| x >= 3.0 + 0.8).unwrap();
    assert!(
        (tl[k] / tl[before] - (-1.0f64).exp()).abs() < 0.05,
        "after one time constant {}",
        tl[k] / tl[before]
    );
    let last = t.len() - 1;
    assert!(tl[last] < 1.0 && (tr[last] - tr[before]).abs() / tr[before] < 0.05);
    assert!(psi[last] < -0.3, "psi {}", psi[last]);
    // The engine-out trim holds it straight with right rudder (negative yaws right here).
    let rudder: f64 = out
        .lines()
        .find_map(|l| l.strip_prefix("engine-out trim: rudder = "))
        .and_then(|l| l.split_whitespace().next()?.parse().ok())
        .unwrap_or_else(|| panic!("no engine-out trim in {out}"));
    assert!((-15.0..-3.0).contains(&rudder), "rudder {rudder} deg");
    // Per engine: engine 1 (left) gives no thrust and burns no fuel from the failure on, engine
    // 2 goes on; the engines add up to the totals; the fuel falls by what they burn.
    let (t1, t2, total) = (csv.column("thrust_1"), csv.column("thrust_2"), csv.column("thrust"));
    let (f1, f2, ff) = (
        csv.column("fuel_flow_1"),
        csv.column("fuel_flow_2"),
        csv.column("fuel_flow"),
    );
    let fuel = csv.column("fuel_kg");
    for i in 0..t.len() {
        assert!(
            (t1[i] + t2[i] - total[i]).abs() <= 1e-9 * total[i].abs().max(1.0),
            "t = {}",
            t[i]
        );
        assert!((f1[i] + f2[i] - ff[i]).abs() <= 1e-15, "t = {}", t[i]);
        if fail[i] >= 0.5 {
            assert!(
                t1[i] == 0.0 && f1[i] == 0.0 && csv.num(i, "running_1") == 0.0,
                "t = {}",
                t[i]
            );
        } else {
            assert!(
                t1[i] > 500.0 && f1[i] > 0.0 && csv.num(i, "running_1") == 1.0,
                "t = {}",
                t[i]
            );
        }
        assert!(t2[i] > 500.0 && f2[i] > 0.0 && csv.num(i, "running_2") == 1.0);
        assert!((csv.num(i, "m") - (1900.0 + fuel[i])).abs() < 1e-9);
    }
    assert!(
        fuel[0] == 200.0 && fuel[last] < fuel[0] && fuel[0] - fuel[last] < 0.2,
        "{fuel:?}"
    );
    // The tank run dry: both engines stop, the fuel stays at zero (less at most one step's burn).
    let dry = Csv::read(&dir.join("twin_fuel_exhaustion.csv"));
    let (fuel, n) = (dry.column("fuel_kg"), dry.column("fuel_kg").len());
    assert!(
        fuel[0] == 0.1 && fuel[n - 1] <= 0.0 && fuel[n - 1] > -2.0 * 0.012 * 0.01,
        "{:?}",
        fuel[n - 1]
    );
    for k in ["thrust_1", "thrust_2", "fuel_flow", "running_1", "running_2"] {
        assert_eq!(dry.num(n - 1, k), 0.0, "{k} with the tanks empty");
        assert!(dry.num(0, k) > 0.0, "{k} at the start");
    }
    assert!((dry.num(n - 1, "m") - 1900.0).abs() < 1e-3);
}

/// A batch's metric on a control is named by the control (issue 38, item 5: it was
/// `max_abs:column1`, and `r.metric("max_abs:deltae")` then failed), and its value is the
/// control's: the trim elevator plus the 3° block.
#[test]
fn a_batch_metric_on_a_control_carries_the_controls_name() {
    let dir = scratch_dir("batch_control_metric");
    let path = dir.join("m.rhai");
    std::fs::write(
        &path,
        r#"let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8 });
let sim = simulation(ac, trim);
sim.input("deltae", block(1.0, 2.0, deg(3.0)));
sim.integrator("rk4", 0.05);
sim.record(["H", "deltae"], 0.05);
let b = batch(sim);
b.sweep("x0.theta", [trim.get("theta")]);
b.metric("max", "deltae");
let r = b.run(3.0);
print(`max ${r.metric("max:deltae")[0]} trim ${trim.get("deltae")}`);
"#,
    )
    .unwrap();
    let (ok, out, err) = run_dasmat(
        &dir,
        &["run", path.to_str().unwrap(), "--quiet", "--out", dir.to_str().unwrap()],
    );
    assert!(ok, "{err}");
    let num = |key: &str| -> f64 {
        out.split(key)
            .nth(1)
            .and_then(|s| s.split_whitespace().next())
            .unwrap()
            .parse()
            .unwrap()
    };
    let (max, trim) = (num("max "), num("trim "));
    assert!((max - trim - 3f64.to_radians()).abs() < 1e-12, "{out}");
}

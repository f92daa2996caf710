//! NASA's NESC six-degree-of-freedom check cases 1–10 (NASA/TM-2015-218675) flown by
//! `dasmat nesc` on the rotating-Earth equations, against the participants' trajectories
//! (`tests/data/nesc/cases/`, copied unchanged from the public NESC release).
//!
//! Every output of cases 1–7 and 9 is measured by its largest distance outside the
//! participants' spread over the run. Where it is not zero (to rounding), the distance is
//! bounded here by its measured size and the reason is written next to it; anything larger
//! fails. Cases 8 and 10 (trajectories held back) are checked against their published initial
//! conditions and for physics: the Coriolis drift against a hand estimate, the wind drift.

use dasmat_tests::{fly_nesc, reference_dir, repo_root, run_dasmat, scratch_dir, Csv};
use serde_json::Value;

const OMEGA: f64 = 7.292_115e-5;

/// The bound on an output's distance outside the spread, and why it is not zero.
fn allowed(case: &str, name: &str) -> (f64, &'static str) {
    // The 1976 standard's gas constant R*/M0 = 8.31432/0.0289644 = 287.05307 J/(kg K) is this
    // project's; participant 04, whose temperature is the standard's to 1e-9 K and whose
    // trajectories this project's meet to 2e-7 ft without drag, uses 287.05282: its density is
    // 8.6e-7 higher, its speed of sound 4.3e-7 lower, its pressure 1e-5 apart. Flying with
    // 04's constant (tried) takes the speed of sound inside and case 9's altitude from 3.6e-3
    // to 7e-4 ft outside.
    let gas_constant = "gas constant 287.05307 (the 1976 standard's) vs participants' 287.0524-287.0552";
    match (case, name) {
        (_, "speedOfSound_ft_s") => (1e-3, gas_constant),
        (_, "airDensity_slug_ft3") => (4e-9, gas_constant),
        (_, "ambientPressure_lbf_ft2") => (3e-2, gas_constant),
        (_, "mach") => (1e-6, gas_constant),
        (_, "dynamicPressure_lbf_ft2") => (4e-3, gas_constant),
        (_, "ambientTemperature_dgR") => (3e-5, gas_constant),
        // Drag ∝ density: the sphere's drag cases move with the gas constant (8.6e-7 of the
        // drag); the published TAS and climb rate come from participants 01, 02, 03, 06 only,
        // all with more drag than 04 (which does not publish them).
        ("04" | "05" | "06" | "07" | "09", "trueAirspeed_nmi_h") => (5e-2, gas_constant),
        ("04" | "05" | "06" | "07" | "09", "altitudeRateWrtMsl_ft_min") => (2.0, gas_constant),
        (
            "04" | "05" | "06" | "07" | "09",
            "aero_bodyForce_lbf_X" | "aero_bodyForce_lbf_Y" | "aero_bodyForce_lbf_Z",
        ) => (1e-5, gas_constant),
        ("09", "altitudeMsl_ft") => (1e-2, gas_constant),
        ("09", "feVelocity_ft_s_Y" | "feVelocity_ft_s_Z") => (5e-4, gas_constant),
        ("09", "longitude_deg") => (3e-8, gas_constant),
        ("09", "localGravity_ft_s2") => (3e-8, gas_constant),
        // Only 01, 03 and 06 publish case 9's ECEF position; all three fly 0.3 to 4.9 ft shorter
        // than this project and 04 (whose altitude this project meets to 3.6e-3 ft).
        ("09", "gePosition_ft_X" | "gePosition_ft_Y") => {
            (0.5, "participants 01, 03, 06 fly shorter; 04 publishes no position")
        }
        // One participant (06) publishes the ECEF position of cases 4 and 5: a spread of zero
        // width. It lies 0.011 ft from this project in x as in altitude, where three span 18 ft.
        ("04" | "05", "gePosition_ft_X") => (2e-2, "one participant: zero-width spread"),
        ("05", "gePosition_ft_Y") => (5e-5, "one participant: zero-width spread"),
        ("04" | "05", "feVelocity_ft_s_Z") => (5e-5, gas_constant),
        ("04" | "05", "altitudeMsl_ft") => (1e-4, gas_constant),
        ("05", "feVelocity_ft_s_Y") => (1e-7, gas_constant),
        ("07", "feVelocity_ft_s_Y") => (5e-8, gas_constant),
        ("06", "gePosition_ft_Y") => (5e-5, gas_constant),
        // The damped brick: this project meets participant 04 to 2e-9 deg/s at 0.1 s; the
        // participants then part by up to 0.3° in yaw; this project stays beside 04, 1.2e-3°
        // outside at 8 s (its own RK4 error at 0.01 s: 1e-9°).
        ("03", "eulerAngle_deg_Yaw") => (2.5e-3, "brick damping, beside participant 04"),
        ("03", "eulerAngle_deg_Roll") => (5e-5, "brick damping, beside participant 04"),
        ("03", "bodyAngularRateWrtEi_deg_s_Pitch" | "bodyAngularRateWrtEi_deg_s_Yaw") => {
            (6e-5, "brick damping, beside participant 04")
        }
        ("03", "aero_bodyMoment_ftlbf_M") => (3e-9, "brick damping, beside participant 04"),
        _ => (0.0, "inside"),
    }
}

#[test]
fn cases_1_to_7_and_9_lie_inside_the_participants_spread_or_as_far_as_explained() {
    let dir = scratch_dir("nesc_spread");
    let summary = fly_nesc(&dir, &["1", "2", "3", "4", "5", "6", "7", "9"]);
    let mut failures = vec![];
    let mut inside = 0;
    let mut total = 0;
    for case in summary["cases"].as_array().unwrap() {
        let number = case["case"].as_str().unwrap();
        let outputs = case["outputs"].as_array().unwrap();
        assert!(
            outputs.len() >= 25,
            "case {number}: only {} outputs compared",
            outputs.len()
        );
        for o in outputs {
            total += 1;
            let name = o["name"].as_str().unwrap();
            let d = o["largest_distance"].as_f64().unwrap();
            let scale = o["scale"].as_f64().unwrap();
            // Numerically inside: within 1e-9 of the output's largest size (+ 1e-9 of its unit,
            // for quantities that are exactly 0, a sphere's yaw, a falling ball's latitude).
            // The participants print 7 to 17 digits; their integrators and this project's RK4
            // at 0.01 s part at that level (e.g. 1.3e-9° of the tumbling brick's Euler angles
            // after 30 s, 3.5e-8 ft of 30,000 ft altitude).
            let rounding = 1e-9 * (scale + 1.0);
            let (bound, why) = allowed(number, name);
            if d <= rounding {
                inside += 1;
            } else if d > bound {
                failures.push(format!(
                    "case {number} {name}: {d:.3e} outside the spread (allowed {bound:.1e}: {why})"
                ));
            }
        }
    }
    println!("{inside} of {total} outputs inside the spread (to rounding) over the whole run");
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert!(inside * 10 > total * 6, "only {inside} of {total} inside");
}

/// Participant 04 flies the 1976 atmosphere's temperature exactly; with no drag (cases 1–3)
/// nothing but the Earth model, the gravitation and the rigid-body equations make the
/// trajectory, and this project meets it to a fraction of a millimetre.
#[test]
fn without_drag_the_trajectory_is_participant_04s_to_a_micrometre() {
    let dir = scratch_dir("nesc_p04");
    fly_nesc(&dir, &["1", "2"]);
    for (case, folder) in [
        ("01", "Atmos_01_DroppedSphere"),
        ("02", "Atmos_02_TumblingBrickNoDamping"),
    ] {
        let ours = Csv::read(&dir.join(format!("case{case}/case{case}.csv")));
        let theirs = Csv::read(&reference_dir().join(format!("nesc/cases/{folder}/Atmos_{case}_sim_04.csv")));
        assert_eq!(ours.rows.len(), theirs.rows.len());
        let mut worst = [0.0f64; 4];
        for k in 0..ours.rows.len() {
            let d = |c: &str| (ours.num(k, c) - theirs.num(k, c)).abs();
            worst[0] = worst[0].max(d("altitudeMsl_ft"));
            worst[1] = worst[1].max(d("feVelocity_ft_s_Z"));
            worst[2] = worst[2].max(d("longitude_deg"));
            worst[3] = worst[3].max(d("bodyAngularRateWrtEi_deg_s_Pitch"));
        }
        println!(
            "case {case} against participant 04: |Δh| {:.2e} ft, |Δv_D| {:.2e} ft/s, |Δlon| {:.2e}°, |Δq| {:.2e} deg/s",
            worst[0], worst[1], worst[2], worst[3]
        );
        assert!(worst[0] < 1e-6, "altitude {} ft", worst[0]);
        assert!(worst[1] < 1e-8, "v_D {} ft/s", worst[1]);
        assert!(worst[2] < 1e-13, "longitude {}°", worst[2]);
        assert!(worst[3] < 1e-9, "pitch rate {} deg/s", worst[3]);
    }
}

/// Cases 8 and 10 are held back: their first row (published) is met, and their physics is
/// checked by hand estimates.
#[test]
fn held_back_cases_8_and_10_start_as_published_and_drift_as_physics_says() {
    let dir = scratch_dir("nesc_held_back");
    fly_nesc(&dir, &["8", "10"]);
    for (case, folder) in [
        ("08", "Atmos_08_DroppedSphere2DWindShear"),
        ("10", "Atmos_10_NorthwardCannonball"),
    ] {
        let ours = Csv::read(&dir.join(format!("case{case}/case{case}.csv")));
        let ic = Csv::read(&reference_dir().join(format!("nesc/cases/{folder}/initial_conditions.csv")));
        let mut checked = 0;
        for name in &ic.header {
            if name == "time" {
                continue;
            }
            let (a, b) = (ours.num(0, name), ic.num(0, name));
            // Their atmosphere (participant 01's: a table) is 1e-3 apart in pressure; their
            // velocities carry a 1.7e-9 relative offset (999.999998322 ft/s), and case 8's
            // east velocity of 5.7e-5 ft/s is the side force 0.0429 lbf on 1 slug over their
            // first step (1.3 ms): their row 0 is written after it.
            let tol = 2e-3 * b.abs() + 1e-4;
            assert!((a - b).abs() <= tol, "case {case} {name}: ours {a}, published {b}");
            checked += 1;
        }
        assert!(checked >= 25, "case {case}: {checked} initial outputs checked");
    }
    // Case 10: launched north from the equator, 1000 ft/s north and 1000 ft/s up. The east
    // part of the Coriolis acceleration −2 Ω × v is 2 Ω (sin φ v_N − cos φ v_up); drag slows
    // the east velocity at the rate k = D/(m V) (1 slug: D in lbf is the deceleration in
    // ft/s²). Integrated from this run's own altitude rate, latitude and drag:
    // v̇_E = 2 Ω (sin φ v_N − cos φ v_up) − k v_E; the transport terms vanish at the equator.
    let c10 = Csv::read(&dir.join("case10/case10.csv"));
    let t = c10.column("time");
    let h = c10.column("altitudeMsl_ft");
    let ve = c10.column("feVelocity_ft_s_Y");
    let vn = c10.column("feVelocity_ft_s_X");
    let up = c10.column("altitudeRateWrtMsl_ft_min");
    let lat = c10.column("latitude_deg");
    let tas = c10.column("trueAirspeed_nmi_h");
    let f: Vec<f64> = (0..t.len())
        .map(|k| {
            let fx = c10.num(k, "aero_bodyForce_lbf_X");
            let fy = c10.num(k, "aero_bodyForce_lbf_Y");
            let fz = c10.num(k, "aero_bodyForce_lbf_Z");
            (fx * fx + fy * fy + fz * fz).sqrt()
        })
        .collect();
    let rate = |k: usize, v: f64| {
        let phi = lat[k].to_radians();
        let k_drag = f[k] / (tas[k] * 1852.0 / 3600.0 / 0.3048);
        2.0 * OMEGA * (phi.sin() * vn[k] - phi.cos() * up[k] / 60.0) - k_drag * v
    };
    let mut est = 0.0;
    let mut worst = 0.0f64;
    for k in 0..t.len() - 1 {
        // Trapezoidal (Heun) between the 0.1 s outputs.
        let dt = t[k + 1] - t[k];
        let a = rate(k, est);
        let b = rate(k + 1, est + dt * a);
        est += 0.5 * dt * (a + b);
        worst = worst.max((est - ve[k + 1]).abs());
    }
    let apex = (0..h.len()).max_by(|&a, &b| h[a].total_cmp(&h[b])).unwrap();
    println!(
        "case 10: v_E at the apex ({:.0} ft) {:.4} ft/s, at the end {:.4} ft/s; the hand integration ends at {est:.4} ft/s, at most {worst:.2e} ft/s apart",
        h[apex], ve[apex], ve.last().unwrap()
    );
    assert!(
        ve[apex] < -1.0,
        "the ball drifts west while above its launch height: v_E {}",
        ve[apex]
    );
    assert!(
        worst < 0.02 * ve.iter().fold(0.0f64, |m, v| m.max(v.abs())),
        "Coriolis drift {worst} ft/s from the estimate"
    );
    // It stays on the prime meridian to within the drift: lon = y/R, tiny and west.
    let lon = c10.column("longitude_deg");
    let lat = c10.column("latitude_deg");
    assert!(
        *lon.last().unwrap() < 0.0 && lon.last().unwrap().abs() < 1e-3,
        "longitude {}",
        lon.last().unwrap()
    );
    // Its latitude grows with the northward flight (≈ 1 arc-minute per 6076 ft).
    assert!(*lat.last().unwrap() > 0.05, "latitude {}", lat.last().unwrap());
    // Case 8: the wind blows east, 70 ft/s at 30,000 ft to −20 ft/s at 0 ft. Drag pulls the
    // ball's east velocity towards the wind at its height: v̇_E = k (W_E(h) − v_E) + Coriolis,
    // integrated by hand from this run's altitude, climb rate and drag as for case 10.
    let c8 = Csv::read(&dir.join("case08/case08.csv"));
    let t = c8.column("time");
    let h = c8.column("altitudeMsl_ft");
    let ve = c8.column("feVelocity_ft_s_Y");
    let up = c8.column("altitudeRateWrtMsl_ft_min");
    let tas = c8.column("trueAirspeed_nmi_h");
    let wind = |h: f64| -20.0 + 90.0 * (h / 30_000.0).clamp(0.0, 1.0);
    let drag: Vec<f64> = (0..t.len())
        .map(|k| {
            let fx = c8.num(k, "aero_bodyForce_lbf_X");
            let fy = c8.num(k, "aero_bodyForce_lbf_Y");
            let fz = c8.num(k, "aero_bodyForce_lbf_Z");
            (fx * fx + fy * fy + fz * fz).sqrt() / (tas[k] * 1852.0 / 3600.0 / 0.3048)
        })
        .collect();
    let rate = |k: usize, v: f64| drag[k] * (wind(h[k]) - v) - 2.0 * OMEGA * up[k] / 60.0;
    let (mut est, mut worst) = (0.0, 0.0f64);
    for k in 0..t.len() - 1 {
        let dt = t[k + 1] - t[k];
        let a = rate(k, est);
        let b = rate(k + 1, est + dt * a);
        est += 0.5 * dt * (a + b);
        worst = worst.max((est - ve[k + 1]).abs());
    }
    println!(
        "case 8: v_E at the end {:.4} ft/s at {:.0} ft (wind there {:.2} ft/s); the hand integration {est:.4} ft/s, at most {worst:.2e} ft/s apart",
        ve.last().unwrap(),
        h.last().unwrap(),
        wind(*h.last().unwrap())
    );
    for k in 1..t.len() {
        assert!(
            ve[k] > 0.0 && ve[k] < wind(h[k]),
            "t {}: v_E {} beside the wind {}",
            t[k],
            ve[k],
            wind(h[k])
        );
    }
    assert!(
        worst < 0.01 * ve.last().unwrap(),
        "wind drift {worst} ft/s from the estimate"
    );
}

#[test]
fn bad_case_files_are_refused_with_what_to_do() {
    let dir = scratch_dir("nesc_bad");
    let base = std::fs::read_to_string(repo_root().join("scripts/nesc/case06.toml")).unwrap();
    let cases = dir.join("cases");
    std::fs::create_dir_all(&cases).unwrap();
    let data = reference_dir().join("nesc").display().to_string();
    for (edit, expect) in [
        (("latitude_deg = 0.0", "latitude_deg = 91.0"), "beyond ±90°"),
        (("altitude_ft = 30000.0", "altitude_ft = -30000000.0"), "centre"),
        (("altitude_ft = 30000.0", "altitude_ft = 400000.0"), "atmosphere"),
        (("altitude_ft = 30000.0", "altitude_ft = nan"), "not a number"),
        (("earth = \"wgs84\"", "earth = \"wgs72\""), "unknown Earth model"),
        (("earth = \"wgs84\"", "earth = \"flat\""), "round Earth"),
        (("gravitation = \"j2\"", "gravitation = \"j4\""), "unknown gravitation"),
        (("vehicle = \"sphere\"", "vehicle = \"f22\""), "unknown vehicle"),
        (("step_s = 0.01", "step_s = 0.0"), "positive"),
        // 3·10¹³ steps: refused at once, as a script's run is, not run for days (issue 30, item 11).
        (
            ("step_s = 0.01", "step_s = 1e-12"),
            "3.000e13 integration steps, more than the 1e9",
        ),
        (("[initial]", "[set]\nCDX = 1.0\n[initial]"), "no such constant"),
    ] {
        let text = base.replacen(edit.0, edit.1, 1);
        assert_ne!(text, base, "edit {edit:?} did not apply");
        std::fs::write(cases.join("case06.toml"), text).unwrap();
        let (ok, out, err) = run_dasmat(
            &dir,
            &[
                "nesc",
                "--no-plots",
                "--cases",
                cases.to_str().unwrap(),
                "--data",
                &data,
                "--out",
                dir.join("out").to_str().unwrap(),
            ],
        );
        assert!(!ok, "{edit:?} was accepted:\n{out}");
        assert!(err.contains(expect), "{edit:?}: expected `{expect}` in:\n{err}");
        assert!(!err.contains("panicked"), "{err}");
        println!("{edit:?} → {}", err.trim());
    }
    let (ok, _, err) = run_dasmat(&dir, &["nesc", "--cases", cases.to_str().unwrap(), "--case", "42"]);
    assert!(!ok && err.contains("no case42.toml"), "{err}");
}

#[test]
fn plots_overlay_each_participant() {
    let dir = scratch_dir("nesc_plots");
    let root = repo_root();
    let (ok, out, err) = run_dasmat(
        &dir,
        &[
            "nesc",
            "--case",
            "1",
            "--cases",
            root.join("scripts/nesc").to_str().unwrap(),
            "--data",
            reference_dir().join("nesc").to_str().unwrap(),
            "--out",
            dir.to_str().unwrap(),
        ],
    );
    assert!(ok, "{out}\n{err}");
    let svg = std::fs::read_to_string(dir.join("case01/altitudeMsl_ft.svg")).unwrap();
    for p in ["01", "02", "03", "04", "06"] {
        assert!(
            svg.contains(&format!("participant {p}")),
            "no participant {p} in the plot"
        );
    }
    assert!(dir.join("case01/altitudeMsl_ft_diff.svg").is_file());
    // `dasmat signals --group nesc` lists every column the run wrote (time aside), with its unit.
    let (ok, out, err) = run_dasmat(&dir, &["signals", "--group", "nesc", "--json"]);
    assert!(ok, "{err}");
    let listed: Value = serde_json::from_str(&out).unwrap();
    let names: Vec<&str> = listed
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["name"].as_str().unwrap())
        .collect();
    let csv = Csv::read(&dir.join("case01/case01.csv"));
    for c in csv.header.iter().filter(|c| c.as_str() != "time") {
        assert!(
            names.contains(&c.as_str()),
            "column {c} of case01.csv not listed by dasmat signals --group nesc"
        );
    }
    let h = listed
        .as_array()
        .unwrap()
        .iter()
        .find(|s| s["name"] == "altitudeMsl_ft")
        .unwrap();
    assert_eq!((h["unit"].as_str(), h["alias_of"].as_str()), (Some("ft"), Some("H")));
}

/// Cases 11 and 12: the F-16 (aircraft/f16.toml) trimmed straight and level on the rotating
/// Earth and held for 180 s. Two participants: 04 holds its height to 0.09 ft (case 11), 02
/// climbs 50 ft (it starts without the Earth's rotation in its body rates). This project starts
/// as 04 does (Earth rate plus the horizontal transport rate) and stays beside it.
#[test]
fn cases_11_and_12_trim_the_f16_on_the_rotating_earth_and_hold_it_beside_participant_04() {
    let dir = scratch_dir("nesc_f16");
    let summary = fly_nesc(&dir, &["11", "12"]);
    for (case, folder, pitch_tol) in [
        ("11", "Atmos_11_TrimCheckSubsonicF16", 1e-3),
        ("12", "Atmos_12_TrimCheckSupersonicF16", 1e-2),
    ] {
        let ours = Csv::read(&dir.join(format!("case{case}/case{case}.csv")));
        let p04 = Csv::read(&reference_dir().join(format!("nesc/cases/{folder}/Atmos_{case}_sim_04.csv")));
        // The straight-flight body rates: Earth rate plus the horizontal transport rate.
        for axis in ["Roll", "Pitch", "Yaw"] {
            let c = format!("bodyAngularRateWrtEi_deg_s_{axis}");
            let (a, b) = (ours.num(0, &c), p04.num(0, &c));
            assert!(
                (a - b).abs() < 5e-5,
                "case {case} initial {c}: ours {a}, participant 04 {b}"
            );
        }
        let (a, b) = (ours.num(0, "eulerAngle_deg_Pitch"), p04.num(0, "eulerAngle_deg_Pitch"));
        println!("case {case}: trimmed pitch {a:.6}°, participant 04 {b:.6}°");
        assert!((a - b).abs() < pitch_tol, "case {case} trim pitch {a} vs {b}");
        // Held: the height after 180 s is participant 04's to a fraction of a foot.
        let last = ours.rows.len() - 1;
        let (h, h04) = (ours.num(last, "altitudeMsl_ft"), p04.num(last, "altitudeMsl_ft"));
        println!("case {case}: height after 180 s {h:.3} ft, participant 04 {h04:.3} ft");
        assert!((h - h04).abs() < 0.5, "case {case}: {h} vs {h04}");
    }
    for case in summary["cases"].as_array().unwrap() {
        for o in case["outputs"].as_array().unwrap() {
            let (name, d, w) = (
                o["name"].as_str().unwrap(),
                o["largest_distance"].as_f64().unwrap(),
                o["spread_width"].as_f64().unwrap(),
            );
            // Measured (see the report): every output lies within 0.2 % of its size or of
            // 5 units of the spread's width from the spread; the climb rate, dynamic pressure
            // and TAS have one participant only (02, the one that climbs).
            let scale = o["scale"].as_f64().unwrap();
            let one = o["participants"].as_u64() == Some(1);
            if !one {
                assert!(
                    d <= 2e-3 * scale + 5.0 * w + 1e-3,
                    "case {} {name}: {d:.3e} outside (width {w:.2e})",
                    case["case"]
                );
            }
        }
    }
}

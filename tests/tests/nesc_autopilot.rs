//! NASA's NESC check cases 13.1–13.4, 15 and 16 (NASA/TM-2015-218675): the F-16 on the rotating
//! WGS-84 Earth flown by the cases' own DAVE-ML control laws (`F16_control.dml`, the circling
//! navigator `F16_gnc.dml`) through `dasmat nesc` (`scripts/nesc/case13p1.toml` …).
//!
//! 13.1 and 13.2 are held against the two participants' trajectories (02 and 04, copied
//! unchanged into `tests/data/nesc/cases/`): every output's largest distance outside their
//! spread is bounded by its measured size and the reason is written next to it. 13.3, 13.4, 15
//! and 16 (trajectories held back) start as their published initial conditions and are checked
//! for what the law must do: turn 15°, side-step 2000 ft, circle the pole and the equator/date
//! line intersection at 3 nmi.

use dasmat_tests::{fly_nesc, reference_dir, repo_root, run_dasmat, scratch_dir, Csv};

const FT: f64 = 0.3048;

fn participant(folder: &str, file: &str) -> Csv {
    Csv::read(&reference_dir().join("nesc/cases").join(folder).join(file))
}

/// The bound on an output's distance outside the two participants' spread, and why it is not
/// zero (measured: the bounds are about 1.5 × the distances of this project's run).
fn allowed(case: &str, name: &str) -> (f64, &'static str) {
    // Neither participant holds its start: in the 5 s before the command, 04 sinks 0.17 ft and
    // slows by 0.13 ft/s (its longitudinal trim is not an equilibrium of its model), 02 climbs
    // 0.10 ft and turns 0.024° (from its −0.17° roll); this project holds its trim (height and
    // speed to 1e-4) and turns as 04 does (0.0088° against 04's 0.0087°; asserted below).
    // Their drifts are opposite, so the spread pinches where they cross (7.8e-3 ft wide at
    // 10.4 s in 13.1), this project 0.24 ft above the crossing, beside 04 shifted by 04's own
    // sink; the northward velocity follows the headings (0.11 ft/s at 5.1 s).
    let drift = "participants drift before the command (their trims are not equilibria); this project holds its trim";
    // The participants record the loads at t = 0 before their law's first output (L = 5e-7
    // ft·lbf); this project records after it: the law's answer to the Earth's rotation in the
    // body rates (aileron, rudder), which participant 04 then follows too (roll within 1e-4°
    // of this project's). 02 starts at −0.17° roll, without the Earth's rotation in its rates.
    let start =
        "the lateral loop's first second: loads recorded after the law's first output; 02 starts at -0.17 deg roll";
    // The first half second after the step: the participants part by 16,000 lbf in Z-force and
    // 250,000 ft·lbf in pitching moment at 5.2 s; this project lies within a tenth of that.
    let step = "the half second after the step, where the participants part widely";
    // Published by participant 02 only (a spread of zero width).
    let one = "one participant (02): a spread of zero width";
    let gas = "gas constant 287.05307 (the 1976 standard's) vs participants' (see tests/nesc.rs)";
    match (case, name) {
        ("13p1", "feVelocity_ft_s_X") => (0.17, drift),
        ("13p1", "feVelocity_ft_s_Z") => (0.07, drift),
        ("13p1", "altitudeMsl_ft") => (0.36, drift),
        ("13p1", "latitude_deg") => (6e-6, drift),
        ("13p1", "localGravity_ft_s2") => (1.5e-6, drift),
        ("13p1", "eulerAngle_deg_Yaw") => (7e-4, drift),
        ("13p1", "eulerAngle_deg_Pitch") => (7e-3, drift),
        ("13p1", "airDensity_slug_ft3") => (2.2e-8, drift),
        ("13p1", "ambientPressure_lbf_ft2") => (4e-2, drift),
        ("13p1", "ambientTemperature_dgR") => (1.3e-3, drift),
        ("13p1", "mach") => (6e-5, drift),
        ("13p1", "bodyAngularRateWrtEi_deg_s_Pitch" | "bodyAngularRateWrtEi_deg_s_Yaw") => (9e-3, step),
        ("13p1", "aero_bodyForce_lbf_X") => (34.0, step),
        ("13p1", "aero_bodyForce_lbf_Y") => (1.7, step),
        ("13p1", "aero_bodyForce_lbf_Z") => (1700.0, step),
        ("13p1", "aero_bodyMoment_ftlbf_L") => (330.0, step),
        ("13p1", "aero_bodyMoment_ftlbf_M") => (21_000.0, step),
        ("13p1", "altitudeRateWrtMsl_ft_min") => (62.0, one),
        ("13p1", "dynamicPressure_lbf_ft2") => (0.25, one),
        ("13p1", "trueAirspeed_nmi_h") => (0.23, one),
        ("13p2", "feVelocity_ft_s_X" | "feVelocity_ft_s_Y") => (0.13, drift),
        ("13p2", "feVelocity_ft_s_Z") => (7e-3, drift),
        ("13p2", "altitudeMsl_ft") => (0.25, drift),
        ("13p2", "longitude_deg" | "latitude_deg") => (7.5e-6, drift),
        ("13p2", "localGravity_ft_s2") => (1e-6, drift),
        ("13p2", "eulerAngle_deg_Pitch") => (4.5e-3, drift),
        ("13p2", "airDensity_slug_ft3") => (1.5e-8, drift),
        ("13p2", "ambientPressure_lbf_ft2") => (3.6e-2, drift),
        ("13p2", "ambientTemperature_dgR") => (9e-4, drift),
        ("13p2", "mach") => (1.6e-4, drift),
        ("13p2", "eulerAngle_deg_Yaw" | "bodyAngularRateWrtEi_deg_s_Yaw") => (7.5e-4, start),
        ("13p2", "bodyAngularRateWrtEi_deg_s_Pitch") => (0.15, step),
        ("13p2", "aero_bodyForce_lbf_X") => (57.0, step),
        ("13p2", "aero_bodyForce_lbf_Y") => (0.75, start),
        ("13p2", "aero_bodyForce_lbf_Z") => (340.0, step),
        ("13p2", "aero_bodyMoment_ftlbf_M") => (1050.0, start),
        ("13p2", "dynamicPressure_lbf_ft2") => (0.18, one),
        // 02 flies a larger speed step than the case's −5 kt: 10.96 KEAS slower by 20 s
        // (asserted below), its TAS 6.1 kt below this project's and 04's.
        ("13p2", "trueAirspeed_nmi_h") => (10.5, "02's speed step is -10.96 KEAS, the case's -5"),
        ("13p2", "altitudeRateWrtMsl_ft_min") => (135.0, "02's speed step is -10.96 KEAS, the case's -5"),
        (_, "eulerAngle_deg_Roll") => (1.6e-4, start),
        (_, "bodyAngularRateWrtEi_deg_s_Roll") => (3.5e-3, start),
        (_, "aero_bodyMoment_ftlbf_L") => (41.0, start),
        (_, "aero_bodyMoment_ftlbf_N") => (13.0, start),
        (_, "speedOfSound_ft_s") => (7e-4, gas),
        _ => (0.0, "inside"),
    }
}

/// The equivalent airspeed (kt) of row `k` of a trajectory (still air: the Earth-relative
/// velocity is the air's).
fn keas(c: &Csv, k: usize) -> f64 {
    let v: f64 = ["X", "Y", "Z"]
        .iter()
        .map(|a| c.num(k, &format!("feVelocity_ft_s_{a}")).powi(2))
        .sum::<f64>()
        .sqrt();
    // ρ0 = 1.225 kg/m³ in slug/ft³.
    let rho0 = 1.225 / 515.378_818;
    v * (c.num(k, "airDensity_slug_ft3") / rho0).sqrt() * FT * 3600.0 / 1852.0
}

#[test]
fn cases_13_1_and_13_2_fly_the_autopilot_within_the_participants_spread_or_as_far_as_explained() {
    let dir = scratch_dir("nesc_13");
    let summary = fly_nesc(&dir, &["13.1", "13p2"]);
    let mut failures = vec![];
    let mut checked = 0;
    for case in summary["cases"].as_array().unwrap() {
        let c = case["case"].as_str().unwrap();
        for o in case["outputs"].as_array().unwrap() {
            let name = o["name"].as_str().unwrap();
            let d = o["largest_distance"].as_f64().unwrap();
            let (bound, why) = allowed(c, name);
            checked += 1;
            if d > bound.max(1e-9) {
                failures.push(format!(
                    "case {c} {name}: {d:.3e} outside the spread (allowed {bound:.1e}: {why})"
                ));
            }
        }
    }
    assert_eq!(checked, 54, "27 outputs of each case compared");
    assert!(failures.is_empty(), "{}", failures.join("\n"));

    // The reasons, measured. Before the command at 5 s the participants drift, this project
    // holds its trim.
    let ours = Csv::read(&dir.join("case13p1/case13p1.csv"));
    let folder = "Atmos_13p1_SubsonicAltitudeChangeF16";
    let (p02, p04) = (
        participant(folder, "Atmos_13p1_sim_02.csv"),
        participant(folder, "Atmos_13p1_sim_04.csv"),
    );
    let at5 = 50;
    assert_eq!(ours.num(at5, "time"), 5.0);
    let dh = |c: &Csv| c.num(at5, "altitudeMsl_ft") - c.num(0, "altitudeMsl_ft");
    let speed = |c: &Csv, k: usize| {
        ["X", "Y", "Z"]
            .iter()
            .map(|a| c.num(k, &format!("feVelocity_ft_s_{a}")).powi(2))
            .sum::<f64>()
            .sqrt()
    };
    let dv = |c: &Csv| speed(c, at5) - speed(c, 0);
    let dpsi = |c: &Csv| c.num(at5, "eulerAngle_deg_Yaw") - c.num(0, "eulerAngle_deg_Yaw");
    for (who, c) in [("this project", &ours), ("02", &p02), ("04", &p04)] {
        println!(
            "before the command, {who}: {:+.4} ft, {:+.4} ft/s, {:+.4}°",
            dh(c),
            dv(c),
            dpsi(c)
        );
    }
    assert!(dh(&ours).abs() < 1e-3 && dv(&ours).abs() < 1e-3, "the trim holds");
    assert!(dh(&p04) < -0.15 && dv(&p04) < -0.1, "04 sinks and slows");
    assert!(dh(&p02) > 0.08 && dpsi(&p02) > 2.0 * dpsi(&ours), "02 climbs and turns");
    assert!((dpsi(&ours) - dpsi(&p04)).abs() < 5e-4, "this project turns as 04 does");
    // The climb: +100 ft commanded, Type 0 (no integrator): this project's gain at 20 s lies
    // between the participants' gains (99.44 ft for 04, 99.75 ft for 02).
    let last = ours.rows.len() - 1;
    let gain = |c: &Csv| c.num(last, "altitudeMsl_ft") - c.num(0, "altitudeMsl_ft");
    println!(
        "altitude gained at 20 s: this project {:.3} ft, 02 {:.3} ft, 04 {:.3} ft",
        gain(&ours),
        gain(&p02),
        gain(&p04)
    );
    let (lo, hi) = (gain(&p04).min(gain(&p02)), gain(&p04).max(gain(&p02)));
    assert!(gain(&ours) > lo - 0.05 && gain(&ours) < hi + 0.05, "{}", gain(&ours));

    // 13.2: −5 KEAS. This project and 04 end 5 kt slower; 02 flies a larger step.
    let ours = Csv::read(&dir.join("case13p2/case13p2.csv"));
    let folder = "Atmos_13p2_SubsonicAirspeedChangeF16";
    let (p02, p04) = (
        participant(folder, "Atmos_13p2_sim_02.csv"),
        participant(folder, "Atmos_13p2_sim_04.csv"),
    );
    let last = ours.rows.len() - 1;
    let step = |c: &Csv| keas(c, last) - keas(c, 0);
    println!(
        "KEAS change at 20 s: this project {:.3}, 04 {:.3}, 02 {:.3}",
        step(&ours),
        step(&p04),
        step(&p02)
    );
    assert!((step(&ours) + 5.0).abs() < 0.1, "{}", step(&ours));
    assert!((step(&ours) - step(&p04)).abs() < 0.15);
    assert!(step(&p02) < -10.5, "02's larger step: {}", step(&p02));
}

/// The deviation (ft, + right) of row `k` from the line through row 0 along `course` (deg), in
/// the local north-east plane of row 0 (radii of curvature of WGS-84 there).
fn cross_track(c: &Csv, k: usize, course: f64) -> f64 {
    let (a, f) = (6_378_137.0f64, 1.0 / 298.257_223_563);
    let e2 = f * (2.0 - f);
    let lat0 = c.num(0, "latitude_deg").to_radians();
    let w = (1.0 - e2 * lat0.sin().powi(2)).sqrt();
    let (m, n) = (a * (1.0 - e2) / w.powi(3), a / w);
    let dn = (c.num(k, "latitude_deg").to_radians() - lat0) * m;
    let de = (c.num(k, "longitude_deg") - c.num(0, "longitude_deg")).to_radians() * n * lat0.cos();
    let chi = course.to_radians();
    (de * chi.cos() - dn * chi.sin()) / FT
}

/// The first row of a held-back case against its published initial conditions (participant
/// 02's trim: 4.4e-3° more pitch, −0.17° roll in 13.x, −0.083° in 15).
fn starts_as_published(ours: &Csv, folder: &str, pitch_tol: f64, roll_tol: f64) {
    let ic = participant(folder, "initial_conditions.csv");
    for (name, tol) in [
        ("altitudeMsl_ft", 1e-6),
        ("latitude_deg", 1e-6),
        // 16: the participants' −179.9500896°, the case's −179.95°.
        ("longitude_deg", 1e-4),
        // 15, 16: the participants' 563.6365 ft/s, the case's 563.643 ft/s.
        ("feVelocity_ft_s_X", 7e-3),
        ("feVelocity_ft_s_Y", 7e-3),
        ("feVelocity_ft_s_Z", 1e-6),
        ("eulerAngle_deg_Yaw", 1e-9),
        ("eulerAngle_deg_Pitch", pitch_tol),
        ("eulerAngle_deg_Roll", roll_tol),
        ("speedOfSound_ft_s", 2e-3),
        ("ambientTemperature_dgR", 1e-4),
        ("mach", 1e-5),
        ("trueAirspeed_nmi_h", 5e-3),
    ] {
        let (a, b) = (ours.num(0, name), ic.num(0, name));
        assert!((a - b).abs() <= tol, "{folder} {name}: this project {a}, published {b}");
    }
}

#[test]
fn held_back_cases_13_3_and_13_4_turn_and_side_step_as_commanded() {
    let dir = scratch_dir("nesc_13_held");
    fly_nesc(&dir, &["13.3", "13.4"]);
    let turn = Csv::read(&dir.join("case13p3/case13p3.csv"));
    starts_as_published(&turn, "Atmos_13p3_SubsonicHeadingChangeF16", 5e-3, 0.18);
    let last = turn.rows.len() - 1;
    // 45° until 15 s, then 60°: at the 30° bank limit, settled within a few seconds; height
    // held by the autopilot to a few feet through the turn.
    let yaw = |k: usize| turn.num(k, "eulerAngle_deg_Yaw");
    let track = |k: usize| {
        turn.num(k, "feVelocity_ft_s_Y")
            .atan2(turn.num(k, "feVelocity_ft_s_X"))
            .to_degrees()
    };
    assert!((yaw(150) - 45.0).abs() < 0.05, "{}", yaw(150));
    assert!((track(last) - 60.0).abs() < 0.3, "track at 30 s {}", track(last));
    // The bank command is limited to 30°: the roll overshoots it once (37° at 15.4 s, the LQR
    // roll loop on a 30° step), then holds it until the track nears 60°.
    let roll = turn.column("eulerAngle_deg_Roll");
    let most = roll.iter().fold(0.0f64, |m, r| m.max(r.abs()));
    assert!(most < 40.0, "bank {most}");
    for (k, r) in roll.iter().enumerate().take(201).skip(160) {
        assert!((r - 30.0).abs() < 0.15, "t = {}: bank {r}", turn.num(k, "time"));
    }
    for h in turn.column("altitudeMsl_ft") {
        assert!((h - 10013.0).abs() < 10.0, "{h}");
    }
    println!("13.3: track at 30 s {:.3}°, largest bank {most:.3}°", track(last));

    let step = Csv::read(&dir.join("case13p4/case13p4.csv"));
    starts_as_published(&step, "Atmos_13p4_SubsonicLateralSideStepF16", 5e-3, 0.18);
    // On the line until 20 s; then 2000 ft to its right (the cross-track measured here from the
    // latitudes and longitudes, independently of the law's own integral), the course back to 45°.
    let at20 = 200;
    assert_eq!(step.num(at20, "time"), 20.0);
    assert!(
        cross_track(&step, at20, 45.0).abs() < 5.0,
        "{}",
        cross_track(&step, at20, 45.0)
    );
    let last = step.rows.len() - 1;
    let y = cross_track(&step, last, 45.0);
    println!("13.4: 2000 ft side step, {y:.1} ft right of the original line at 60 s");
    assert!((y - 2000.0).abs() < 15.0, "{y}");
    assert!((step.num(last, "eulerAngle_deg_Yaw") - 45.0).abs() < 0.5);
    let worst = (0..=last).map(|k| cross_track(&step, k, 45.0)).fold(f64::MIN, f64::max);
    assert!(worst < 2050.0, "overshoot {worst}");
}

#[test]
fn held_back_cases_15_and_16_circle_the_pole_and_the_date_line_at_3_nmi() {
    let dir = scratch_dir("nesc_15_16");
    fly_nesc(&dir, &["15", "16"]);
    // 15: around the North Pole, counter-clockwise (eastward: the longitude grows), 3 nmi
    // from it, at 10,000 ft and the trim's equivalent airspeed.
    let pole = Csv::read(&dir.join("case15/case15.csv"));
    starts_as_published(&pole, "Atmos_15_CircleNorthPole", 2.5e-3, 0.09);
    let n = pole.rows.len();
    let mut swept = 0.0;
    for k in 1..n {
        let mut d = pole.num(k, "longitude_deg") - pole.num(k - 1, "longitude_deg");
        if d < -180.0 {
            d += 360.0;
        }
        assert!(d > 0.0 && d < 5.0, "row {k}: longitude step {d}");
        swept += d;
    }
    for k in 0..n {
        let r = (90.0 - pole.num(k, "latitude_deg")) * 60.0;
        assert!((r - 3.0).abs() < 0.1, "row {k}: {r} nmi from the pole");
        assert!((pole.num(k, "altitudeMsl_ft") - 10000.0).abs() < 6.0);
        assert!((keas(&pole, k) - keas(&pole, 0)).abs() < 0.3);
    }
    // At 563.6 ft/s on a 3.07 nmi circle: 180 s sweep 563.6·180/(3.07·6076.1) rad ≈ 311°.
    let r_end = (90.0 - pole.num(n - 1, "latitude_deg")) * 60.0;
    let expect = (563.643 * 180.0 / (r_end * 6076.115)).to_degrees();
    println!("15: swept {swept:.1}° of longitude (expected ≈ {expect:.1}°), {r_end:.4} nmi from the pole at 180 s");
    assert!((swept - expect).abs() < 8.0);

    // 16: around the equator/date-line intersection: across both, both ways.
    let idl = Csv::read(&dir.join("case16/case16.csv"));
    starts_as_published(&idl, "Atmos_16_CircleEquatorDateLine", 2.5e-3, 1e-9);
    let (lat, lon) = (idl.column("latitude_deg"), idl.column("longitude_deg"));
    let east = |l: f64| if l < 0.0 { l + 180.0 } else { l - 180.0 };
    for k in 0..idl.rows.len() {
        let r = lat[k].hypot(east(lon[k])) * 60.0;
        assert!((r - 3.0).abs() < 0.12, "row {k}: {r} nmi from the intersection");
        assert!((idl.num(k, "altitudeMsl_ft") - 10000.0).abs() < 6.0);
    }
    let signs = |v: &[f64]| v.windows(2).filter(|w| w[0].signum() != w[1].signum()).count();
    println!(
        "16: crosses the equator {} times, the date line {} times",
        signs(&lat),
        lon.windows(2).filter(|w| (w[0] - w[1]).abs() > 180.0).count()
    );
    assert!(signs(&lat) >= 1 && lat.iter().any(|&l| l > 0.04) && lat.iter().any(|&l| l < -0.04));
    assert!(
        lon.windows(2).filter(|w| (w[0] - w[1]).abs() > 180.0).count() >= 2,
        "the date line both ways"
    );
}

#[test]
fn bad_autopilot_sections_are_refused_with_what_to_do() {
    let dir = scratch_dir("nesc_bad_autopilot");
    let good = std::fs::read_to_string(repo_root().join("scripts/nesc/case13p1.toml")).unwrap();
    let cases = dir.join("cases");
    std::fs::create_dir_all(&cases).unwrap();
    for (from, to, expect) in [
        (
            "period_s = 0.01",
            "period_s = 0.015",
            "not a whole number of integration steps",
        ),
        ("period_s = 0.01", "period_s = -1", "give a positive number of seconds"),
        ("altMsl = \"H\"", "altMsl = \"height\"", "no such signal"),
        ("signal = \"altitude_cmd\"", "signal = \"alpha\"", "is not a command"),
        (
            "el = \"elevator\"",
            "elevtor = \"elevator\"",
            "`elevtor` is not an output",
        ),
        ("el = \"elevator\"", "el = \"stick\"", "unknown control `stick`"),
        ("law = \"F16_control.dml\"", "law = \"nothere.dml\"", "nothere.dml"),
        (
            "longStkTrim = \"el\"",
            "longStkTrim = \"chiCmd\"",
            "not an output of the file",
        ),
        (
            "apOn = 1.0,",
            "apOn = 1.0, nosuch = 2.0,",
            "`nosuch` is not a variable of the file",
        ),
        (
            "true_airspeed_ft_s = 565.685424949238",
            "true_airspeed_ft_s = 565.6\ntrue_airspeed_kt = 335.0",
            "give one of",
        ),
    ] {
        assert!(good.contains(from), "{from}");
        std::fs::write(cases.join("case13p1.toml"), good.replacen(from, to, 1)).unwrap();
        let (ok, out, err) = run_dasmat(
            &dir,
            &[
                "nesc",
                "--no-plots",
                "--cases",
                cases.to_str().unwrap(),
                "--data",
                reference_dir().join("nesc").to_str().unwrap(),
                "--out",
                dir.join("out").to_str().unwrap(),
            ],
        );
        assert!(!ok, "{to:?} was accepted:\n{out}");
        assert!(err.contains(expect), "{to:?}: expected `{expect}` in:\n{err}");
        assert!(!err.contains("panicked"), "{err}");
        println!("{to:?} → {}", err.trim());
    }
    let scripts = repo_root().join("scripts/nesc");
    for (case, expect) in [("13.9", "no case13p9.toml"), ("thirteen", "give a case number")] {
        let (ok, _, err) = run_dasmat(&dir, &["nesc", "--cases", scripts.to_str().unwrap(), "--case", case]);
        assert!(!ok && err.contains(expect), "--case {case}: {err}");
    }
}

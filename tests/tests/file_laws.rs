//! Control laws from DAVE-ML files in the closed-loop controller (`c.law_file`): NASA's F-16
//! stability augmentation and autopilot (`F16_control.dml` of the NESC check cases) flying check
//! case 13.1's altitude change, held against the participants' published trajectories; and the
//! refusals of bad law descriptions.

use dasmat_tests::{repo_root, run_script, scratch_dir, Csv};

const FT: f64 = 0.3048;

/// A participant's trajectory: (time, altitude ft, pitch deg).
fn participant(file: &str) -> Vec<(f64, f64, f64)> {
    let path = repo_root()
        .join("tests/data/nesc/cases/Atmos_13p1_SubsonicAltitudeChangeF16")
        .join(file);
    let csv = Csv::read(&path);
    let (t, h, th) = (
        csv.col("time"),
        csv.col("altitudeMsl_ft"),
        csv.col("eulerAngle_deg_Pitch"),
    );
    csv.rows
        .iter()
        .map(|r| (r[t].parse().unwrap(), r[h].parse().unwrap(), r[th].parse().unwrap()))
        .collect()
}

/// Linear interpolation of column `k` of `rows` (time first) at `t`.
fn at(rows: &[(f64, f64, f64)], t: f64, k: usize) -> f64 {
    let v = |r: &(f64, f64, f64)| if k == 1 { r.1 } else { r.2 };
    let i = rows.partition_point(|r| r.0 < t).clamp(1, rows.len() - 1);
    let (a, b) = (&rows[i - 1], &rows[i]);
    let f = ((t - a.0) / (b.0 - a.0)).clamp(0.0, 1.0);
    v(a) + f * (v(b) - v(a))
}

#[test]
fn the_nesc_f16_autopilot_flies_case_13_1_with_the_participants() {
    let dir = scratch_dir("file_law_13p1");
    let (ok, out, err) = run_script(&dir, &repo_root().join("scripts/f16_autopilot.rhai"));
    assert!(ok, "{out}\n{err}");
    assert!(out.contains("altitude gained after 20 s"), "{out}");
    let csv = Csv::read(&dir.join("f16_autopilot.csv"));
    let (t, h, th) = (csv.col("t"), csv.col("H"), csv.col("theta"));
    let ours: Vec<(f64, f64, f64)> = csv
        .rows
        .iter()
        .map(|r| {
            let v = |k: usize| r[k].parse::<f64>().unwrap();
            (v(t), v(h) / FT, v(th).to_degrees())
        })
        .collect();
    let h0 = ours[0].1;
    // The trim through the law (longStkTrim for el, throttleTrim for PWR) starts the loop in
    // equilibrium: nothing moves before the command at 5 s.
    for r in ours.iter().filter(|r| r.0 < 5.0) {
        assert!(
            (r.1 - h0).abs() < 1e-6,
            "t = {}: H moved {} ft before the command",
            r.0,
            r.1 - h0
        );
    }
    let parts = [
        participant("Atmos_13p1_sim_02.csv"),
        participant("Atmos_13p1_sim_04.csv"),
    ];
    // Largest distance outside the participants' spread, sampled at their 10 Hz. They flew on
    // the rotating WGS-84 Earth, this run on the flat Earth: at 172 m/s the centripetal and
    // Coriolis accelerations (v²/R ≈ 0.005, 2Ωv sin φ ≈ 0.015 m/s²) are what the flat Earth
    // leaves out, worth a few tenths of a foot of altitude and a hundredth of a degree of
    // pitch over the 15 s after the command.
    let (mut worst_h, mut worst_th) = ((0.0f64, 0.0), (0.0f64, 0.0));
    for &(tp, ..) in parts[0].iter().filter(|r| r.0 <= 20.0) {
        for (k, worst) in [(1, &mut worst_h), (2, &mut worst_th)] {
            let (a, b) = (at(&parts[0], tp, k), at(&parts[1], tp, k));
            let v = at(&ours, tp, k);
            let d = (v - a.max(b)).max(a.min(b) - v).max(0.0);
            if d > worst.0 {
                *worst = (d, tp);
            }
        }
    }
    println!(
        "outside the participants' spread: altitude {:.3} ft (t = {} s), pitch {:.4} deg (t = {} s)",
        worst_h.0, worst_h.1, worst_th.0, worst_th.1
    );
    assert!(
        worst_h.0 < 0.5,
        "altitude {:.3} ft outside at t = {} s",
        worst_h.0,
        worst_h.1
    );
    assert!(
        worst_th.0 < 0.02,
        "pitch {:.4} deg outside at t = {} s",
        worst_th.0,
        worst_th.1
    );
    // And the manoeuvre itself: +100 ft captured, the overshoot as the participants'.
    let gained = ours.last().unwrap().1 - h0;
    assert!((gained - 100.0).abs() < 1.0, "gained {gained} ft");
}

/// Runs a one-off script in a scratch folder; returns (ok, stdout + stderr).
fn try_script(name: &str, body: &str) -> (bool, String) {
    let dir = scratch_dir(&format!("file_law_{name}"));
    let path = dir.join(format!("{name}.rhai"));
    std::fs::write(&path, body).unwrap();
    let (ok, out, err) = run_script(&dir, &path);
    (ok, format!("{out}\n{err}"))
}

fn law_script(law: &str, actuators: &str) -> String {
    format!(
        r#"
let ac = aircraft("f16");
let trim = ac.trim(#{{ tas: 172.4, altitude: 3052.0 }});
let c = controller(0.01);
c.reference("alt_cmd", 3052.0);
{law}
{actuators}
let sim = simulation(ac, trim);
sim.controller(c);
let res = sim.run(1.0);
print("ran");
"#
    )
}

#[test]
fn bad_law_descriptions_are_refused_with_what_to_do() {
    let binds = r#"bind: #{ altMsl: "H", Vequiv: "Ve", alpha: "alpha", beta: "beta", phi: "phi", theta: "theta", psi: "psi", pb: "p", qb: "q", rb: "r", altCmd: "alt_cmd" }"#;
    let sets = r#"set: #{ apOn: 0.0, sasOn: 1.0, latOffset: 0.0, baseChiCmd: 0.0, keasCmd: 287.8, throttle: 0.0, longStk: 0.0, latStk: 0.0, pedal: 0.0 }"#;
    let good_act = r#"c.actuator_absolute("elevator", "fcs.el");"#;
    let cases: Vec<(&str, String, &str, Vec<&str>)> = vec![
        (
            "unknown_input",
            format!(
                r#"c.law_file("fcs", "f16/F16_control.dml", #{{ {binds}, {sets}, trim: #{{ longStkTrim: "el" }} }}); c.law_file("x", "f16/F16_control.dml", #{{ bind: #{{ altitud: "H" }} }});"#
            ),
            good_act,
            vec![
                "`altitud` is not a variable of the file",
                "has no initial value in the file: bind it to a signal or set it",
            ],
        ),
        (
            "computed",
            format!(r#"c.law_file("fcs", "f16/F16_control.dml", #{{ {binds}, {sets}, trim: #{{ el: "el" }} }});"#),
            good_act,
            vec!["`el` is computed by the file"],
        ),
        (
            "unknown_key",
            r#"c.law_file("fcs", "f16/F16_control.dml", #{ bnd: #{} });"#.to_string(),
            good_act,
            vec!["unknown key `bnd`"],
        ),
        (
            "no_absolute_actuator",
            format!(
                r#"c.law_file("fcs", "f16/F16_control.dml", #{{ {binds}, {sets}, trim: #{{ longStkTrim: "el" }} }});"#
            ),
            r#"c.actuator("elevator", "fcs.el");"#,
            vec!["no absolute actuator follows `fcs.el`"],
        ),
        (
            "unknown_source",
            format!(
                r#"c.law_file("fcs", "f16/F16_control.dml", #{{ {}, {sets} }});"#,
                binds.replace("\"H\"", "\"Hh\"")
            ),
            good_act,
            vec!["unknown source `Hh`"],
        ),
        (
            "wrong_quantity",
            format!(
                r#"c.law_file("fcs", "f16/F16_control.dml", #{{ {}, {sets} }});"#,
                binds.replace("\"Ve\"", "\"alpha\"")
            ),
            good_act,
            vec!["`Vequiv` [nmi_h] cannot be bound to `alpha` [rad]"],
        ),
        (
            "missing_file",
            r#"c.law_file("fcs", "f16/F16_nothing.dml", #{});"#.to_string(),
            good_act,
            vec!["`f16/F16_nothing.dml` not found", "nor in the built-in aircraft folder"],
        ),
        (
            "not_daveml",
            r#"c.law_file("fcs", "f16.toml", #{});"#.to_string(),
            good_act,
            vec!["law_file `fcs`"],
        ),
        (
            "escape",
            r#"c.law_file("fcs", "../f16/F16_control.dml", #{});"#.to_string(),
            good_act,
            vec!["without `..`"],
        ),
    ];
    for (name, law, act, expected) in cases {
        let (ok, out) = try_script(name, &law_script(&law, act));
        assert!(!ok, "{name}: ran\n{out}");
        assert!(!out.contains("panicked"), "{name}: {out}");
        for e in expected {
            assert!(out.contains(e), "{name}: expected `{e}` in\n{out}");
        }
    }
    // The same law, well described, runs.
    let (ok, out) = try_script(
        "good",
        &law_script(
            &format!(
                r#"c.law_file("fcs", "f16/F16_control.dml", #{{ {binds}, {sets}, trim: #{{ longStkTrim: "el" }} }});"#
            ),
            good_act,
        ),
    );
    assert!(ok && out.contains("ran"), "{out}");
}

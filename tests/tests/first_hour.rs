//! The first hour of a user from FDC/MATLAB: each friction met there, shown gone (issue 17).

use dasmat_tests::{repo_root, run_dasmat, scratch_dir, Csv};
use serde_json::Value;
use std::path::Path;

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

fn dasmat_ok(dir: &Path, args: &[&str]) -> String {
    let (ok, out, err) = run_dasmat(dir, args);
    assert!(ok, "dasmat {args:?} failed:\n{out}\n{err}");
    out + &err
}

fn script(dir: &Path, text: &str) -> String {
    std::fs::write(dir.join("s.rhai"), text).unwrap();
    dasmat_ok(dir, &["run", "s.rhai", "--quiet", "--out", dir.to_str().unwrap()])
}

/// A 30° banked turn asked for is flown at exactly 30° (the turn rate is solved), from the
/// command line and from a script; g·tan φ / V is not the rate it needs.
#[test]
fn trim_by_bank_angle() {
    let dir = scratch_dir("first_hour_bank");
    dasmat_ok(
        &dir,
        &[
            "trim",
            "--tas-m-s",
            "45",
            "--set",
            "n=1800",
            "--bank-deg",
            "30",
            "--out",
            "bank.json",
        ],
    );
    let op = json(&dir.join("bank.json"));
    let phi = op["states"]["values"][8].as_f64().unwrap();
    assert!((phi.to_degrees() - 30.0).abs() < 1e-9, "phi {}", phi.to_degrees());
    let rate = op["turn_rate"].as_f64().unwrap();
    let naive = 9.80665 * 30f64.to_radians().tan() / 45.0;
    assert!(
        rate > 0.0 && (rate - naive).abs() > 1e-4,
        "turn rate {rate} against g tan(phi)/V {naive}"
    );
    assert!(op["max_residual"].as_f64().unwrap() < 1e-9);
    // The turn rate found, asked for as a rate, gives the same bank back.
    let deg_s = format!("{}", rate.to_degrees());
    dasmat_ok(
        &dir,
        &[
            "trim",
            "--tas-m-s",
            "45",
            "--set",
            "n=1800",
            "--turn-rate-deg-s",
            &deg_s,
            "--out",
            "rate.json",
        ],
    );
    let back = json(&dir.join("rate.json"))["states"]["values"][8].as_f64().unwrap();
    assert!((back - phi).abs() < 1e-8, "{back} against {phi}");
    let out = script(
        &dir,
        "let ac = aircraft(\"beaver\");\nlet op = ac.trim(#{ tas: 45.0, altitude: 1828.8, bank: deg(-20.0) });\nprint(`phi=${to_deg(op.get(\"phi\"))}`);\n",
    );
    let phi: f64 = out
        .split("phi=")
        .nth(1)
        .unwrap()
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap();
    assert!((phi + 20.0).abs() < 1e-9, "{out}");
    for (args, says) in [
        (
            vec!["trim", "--tas-m-s", "45", "--bank-deg", "89"],
            "bank and sideslip within",
        ),
        (
            vec!["trim", "--tas-m-s", "45", "--bank-deg", "30", "--turn-rate-deg-s", "5"],
            "cannot be used with",
        ),
    ] {
        let (ok, _, err) = run_dasmat(&dir, &args);
        assert!(!ok && err.contains(says), "{args:?}: {err}");
    }
}

/// `print(op)` shows units and degrees as `dasmat trim` does; plots draw angles in degrees on
/// request (`unit: "deg"` per plot or per panel), their labels saying so.
#[test]
fn degrees_in_print_and_plots() {
    let dir = scratch_dir("first_hour_degrees");
    let out = script(
        &dir,
        "let ac = aircraft(\"beaver\");\nlet op = ac.trim(#{ tas: 45.0, altitude: 1828.8 });\nprint(op);\nlet sim = simulation(ac, op);\nsim.record([\"theta\", \"q\", \"V\"], 0.1);\nlet r = sim.run(2.0);\nplot(r, #{ file: \"deg.svg\", unit: \"deg\", panels: [[\"theta\"], [\"q\"], [\"V\"]] });\nplot(r, #{ file: \"mixed.svg\", panels: [#{ signals: [\"theta\"], unit: \"deg\" }, [\"q\"]] });\n",
    );
    assert!(
        out.contains("alpha = 0.14")
            && out.contains(" rad (8.27")
            && out.contains("pz = 21.07")
            && out.contains(" inHg"),
        "{out}"
    );
    assert!(out.contains("V = 45.000000 m/s"), "{out}");
    let svg = std::fs::read_to_string(dir.join("deg.svg")).unwrap();
    assert!(
        svg.contains("theta [deg]") && svg.contains("q [deg/s]") && svg.contains("V [m/s]"),
        "labels"
    );
    assert!(!svg.contains("[rad"), "no rad label left");
    // The pitch axis now spans degrees: the trim θ of 8.27° lies within its tick labels.
    let ticks: Vec<f64> = svg
        .split("<text")
        .skip(1)
        .take(12)
        .filter_map(|t| {
            t.split('>')
                .nth(1)
                .and_then(|v| v.split('<').next())
                .and_then(|v| v.trim().parse().ok())
        })
        .collect();
    assert!(
        ticks.iter().any(|t| *t < 8.27) && ticks.iter().any(|t| *t > 8.28),
        "degree ticks {ticks:?}"
    );
    let mixed = std::fs::read_to_string(dir.join("mixed.svg")).unwrap();
    assert!(mixed.contains("theta [deg]") && mixed.contains("q [rad/s]"));
    std::fs::write(
        dir.join("bad.rhai"),
        "let ac = aircraft(\"beaver\");\nlet r = simulation(ac, ac.trim(#{ tas: 45.0, altitude: 1828.8 })).run(1.0);\nplot(r, #{ file: \"x.svg\", unit: \"grad\", panels: [[\"theta\"]] });\n",
    )
    .unwrap();
    let (ok, _, err) = run_dasmat(&dir, &["run", "bad.rhai", "--quiet", "--out", dir.to_str().unwrap()]);
    assert!(!ok && err.contains("unit `grad`"), "{err}");
}

fn phugoid_wn(out: &str, section: &str) -> f64 {
    let text = out
        .split(section)
        .nth(1)
        .unwrap_or_else(|| panic!("no `{section}` in\n{out}"));
    let line = text.lines().find(|l| l.contains("phugoid")).unwrap();
    line.split("wn ")
        .nth(1)
        .unwrap()
        .split_whitespace()
        .next()
        .unwrap()
        .parse()
        .unwrap()
}

/// Modes of a chosen state subset and of the decoupled models are printed; the default modes
/// keep H, and FDC's 8 states without H, ψ, xe, ye give a phugoid about half a percent slower,
/// as FDC's own figure.
#[test]
fn modes_of_a_state_subset_and_of_the_decoupled_models() {
    let dir = scratch_dir("first_hour_modes");
    let out = dasmat_ok(
        &dir,
        &["linearize", "--tas-m-s", "45", "--set", "n=1800", "--out", "lin.json"],
    );
    assert!(
        out.contains("modes (of all 12 states") && out.contains("H is kept"),
        "{out}"
    );
    let out = dasmat_ok(&dir, &["modes", "lin.json", "--states", "fdc8", "--decoupled"]);
    let full = phugoid_wn(&out, "all 12 states");
    let fdc8 = phugoid_wn(&out, "Modes of the states V, alpha, beta, p, q, r, theta, phi");
    let long = phugoid_wn(&out, "decoupled longitudinal");
    let d = (full - fdc8) / fdc8;
    assert!(
        (0.003..0.008).contains(&d),
        "the height's share of the phugoid: {:.3} %",
        100.0 * d
    );
    assert!((long - full).abs() / full < 0.01, "{long} {full}");
    assert!(out.contains("decoupled lateral") && out.contains("Dutch roll"));
    let l = out
        .split("Modes of the states")
        .nth(1)
        .unwrap()
        .split("Modes of the decoupled")
        .next()
        .unwrap();
    assert!(!l.contains("height"), "no height mode without H:\n{l}");
    // The same from a script, and a bad name.
    let lin = std::fs::read(dir.join("lin.json")).unwrap();
    std::fs::write(dir.join("l.json"), lin).unwrap();
    let out = script(&dir, "let l = load_linear_model(\"l.json\");\nfor m in l.modes([\"V\", \"alpha\", \"theta\", \"q\"]) { print(m.kind); }\n");
    assert!(out.contains("short period") && out.contains("phugoid"), "{out}");
    let (ok, _, err) = run_dasmat(&dir, &["modes", "lin.json", "--states", "V,alpah"]);
    assert!(
        !ok && err.contains("no state `alpah`") && err.contains("alpha"),
        "{err}"
    );
}

/// A pitch reference relative to the trim (`reference_from_trim`): its 5° step is 5° above
/// the trim's θ — the run is bit for bit the run with the absolute reference θ_trim + 5° —
/// where the absolute `reference` of a 5° step means θ = 5° and pitches the aircraft down.
#[test]
fn references_relative_to_trim() {
    let dir = scratch_dir("first_hour_references");
    let run = |reference: &str| {
        script(
            &dir,
            &format!(
                "let ac = aircraft(\"beaver\");\nlet op = ac.trim(#{{ tas: 45.0, altitude: 1828.8 }});\nlet theta0 = op.get(\"theta\");\nlet c = controller(0.02);\n{reference}\nc.law(\"de\", pid(-1.6, -0.6, 0.0), #{{ theta_ref: 1.0, theta: -1.0, q: -0.3 }});\nc.actuator(\"deltae\", \"de\", first_order(0.1));\nlet sim = simulation(ac, op);\nsim.controller(c);\nsim.record([\"theta\"], 0.1);\nlet r = sim.run(10.0);\nprint(`theta0=${{to_deg(theta0)}} end=${{to_deg(r.last(\"theta\"))}}`);\n"
            ),
        )
    };
    let num = |out: &str, key: &str| -> f64 {
        out.split(key)
            .nth(1)
            .unwrap()
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let relative = run("c.reference_from_trim(\"theta_ref\", \"theta\", step(2.0, deg(5.0)));");
    let absolute_above = run("c.reference(\"theta_ref\", constant(theta0) + step(2.0, deg(5.0)));");
    assert_eq!(relative, absolute_above);
    let (t0, end) = (num(&relative, "theta0="), num(&relative, "end="));
    assert!(end > t0 + 3.0, "relative: from {t0} toward {} reached {end}", t0 + 5.0);
    let absolute = run("c.reference(\"theta_ref\", step(2.0, deg(5.0)));");
    assert!(num(&absolute, "end=") < t0 - 1.0, "absolute: {absolute}");
    let (ok, _, err) = {
        std::fs::write(
            dir.join("bad.rhai"),
            "let c = controller(0.02);\nc.reference_from_trim(\"x\", \"thetta\", step(1.0, 1.0));\n",
        )
        .unwrap();
        run_dasmat(&dir, &["run", "bad.rhai", "--quiet", "--out", dir.to_str().unwrap()])
    };
    assert!(!ok && err.contains("thetta") && err.contains("theta"), "{err}");
}

/// `linearize --csv-dir` without `--outputs` says why C.csv and D.csv are empty.
#[test]
fn empty_c_matrix_is_explained() {
    let dir = scratch_dir("first_hour_c_csv");
    let out = dasmat_ok(&dir, &["linearize", "--tas-m-s", "45", "--csv-dir", "m"]);
    assert!(
        out.contains("C.csv and D.csv have no rows: no --outputs were given"),
        "{out}"
    );
    assert_eq!(Csv::read(&dir.join("m/C.csv")).rows.len(), 0);
}

/// The Beaver's `thrust` is its equivalent thrust (the propulsive force along body x, its
/// propulsion being coefficients), balancing aerodynamics and weight along body x in steady
/// flight; gust coefficients and
/// forces (DASMAT's y14, y15) are the gust terms' part of the aerodynamics: zero in calm air
/// and for an aircraft without gust terms, and consistent with each other in turbulence.
#[test]
fn thrust_and_gust_outputs() {
    let dir = scratch_dir("first_hour_outputs");
    let out = script(
        &dir,
        "let ac = aircraft(\"beaver\");\nlet op = ac.trim(#{ tas: 45.0, altitude: 1828.8 });\nlet o = ac.outputs(op, [\"thrust\", \"Xp\", \"Xa\", \"Xgr\"]);\nprint(`thrust=${o.thrust} Xp=${o.Xp} Xa=${o.Xa} Xgr=${o.Xgr}`);\n",
    );
    let num = |key: &str| -> f64 {
        out.split(key)
            .nth(1)
            .unwrap()
            .split_whitespace()
            .next()
            .unwrap()
            .parse()
            .unwrap()
    };
    let (thrust, xp, xa, xgr) = (num("thrust="), num("Xp="), num("Xa="), num("Xgr="));
    assert_eq!(thrust, xp);
    // Steady level flight: along body x the thrust balances aerodynamics and weight.
    assert!(
        thrust > 500.0 && (thrust + xa + xgr).abs() < 1e-6 * thrust,
        "thrust {thrust} N, Xa {xa}, Xgr {xgr}"
    );
    let glider = std::fs::read_to_string(repo_root().join("aircraft/glider.toml")).unwrap();
    assert!(glider.contains("CZ = \"-CL\""));
    std::fs::write(
        dir.join("gusty.toml"),
        glider
            .replace("CZ = \"-CL\"", "CZ = \"-CL - 4.0*alpha_gust\"")
            .replace("name = \"glider\"", "name = \"gusty\""),
    )
    .unwrap();
    std::fs::write(dir.join("glider.toml"), &glider).unwrap();
    let run = |file: &str, turbulence: bool| {
        script(
            &dir,
            &format!(
                "let ac = aircraft(\"{file}\");\nlet sim = simulation(ac, ac.trim(#{{ tas: 30.0, altitude: 1000.0 }}));\n{}\nsim.record([\"CZg\", \"Zg\", \"CXg\", \"Mg\", \"qdyn\"], 0.05);\nlet r = sim.run(4.0);\nr.write_csv(\"g.csv\");\n",
                if turbulence { "sim.turbulence(#{ severity: \"light\", seed: 3 });" } else { "" }
            ),
        );
        Csv::read(&dir.join("g.csv"))
    };
    let g = run("gusty.toml", true);
    let (czg, zg, q) = (g.column("CZg"), g.column("Zg"), g.column("qdyn"));
    assert!(czg.iter().any(|v| v.abs() > 1e-3), "turbulence gives a gust part");
    for k in 0..czg.len() {
        assert!(
            (zg[k] - czg[k] * q[k] * 10.5).abs() <= 1e-9 * zg[k].abs().max(1.0),
            "Zg = CZg qdyn S at {k}"
        );
    }
    for (file, turb) in [("gusty.toml", false), ("glider.toml", true)] {
        let g = run(file, turb);
        for name in ["CZg", "Zg", "CXg", "Mg"] {
            assert!(g.column(name).iter().all(|v| *v == 0.0), "{file} {name}");
        }
    }
}

//! Aircraft as data, end to end through the `dasmat` binary: definition files checked (DAVE-ML
//! static shots), trimmed, linearized and compiled for the firmware; every kind of bad file
//! refused with its location.

use dasmat_tests::{repo_root, run_dasmat, scratch_dir};

/// An angle of `dasmat trim`'s report, in degrees (the figure in parentheses on its line).
fn trim_state_deg(report: &str, name: &str) -> f64 {
    report
        .lines()
        .find(|l| l.trim_start().starts_with(name))
        .and_then(|l| l.split('(').nth(1)?.split_whitespace().next()?.parse().ok())
        .unwrap_or_else(|| panic!("no {name} in {report}"))
}

fn check(file: &str) -> (bool, String, String) {
    run_dasmat(&repo_root(), &["aircraft", "check", file])
}

#[test]
fn the_f16_checks_with_every_static_shot_within_tolerance() {
    let (ok, out, err) = check("f16");
    assert!(ok, "{out}\n{err}");
    assert!(out.contains("static shots of `aero`: 16 shot(s)"), "{out}");
    assert!(out.contains("static shots of `prop`: 9 shot(s)"), "{out}");
    assert_eq!(out.matches("    ok   ").count(), 25, "{out}");
    assert!(!out.contains("FAIL"), "{out}");
    assert!(out.contains("controls (4)") && out.contains("throttle"), "{out}");
}

#[test]
fn a_static_shot_that_disagrees_fails_the_check() {
    // The same F-16 with one number of its aerodynamic calculations changed (the elevator's
    // normalisation, del = el/25, now el/26): its static shots must catch it.
    let dir = scratch_dir("aircraft_bad_shot");
    let src = repo_root().join("aircraft");
    std::fs::create_dir_all(dir.join("f16")).unwrap();
    for f in ["F16_prop.dml", "F16_inertia.dml"] {
        std::fs::copy(src.join("f16").join(f), dir.join("f16").join(f)).unwrap();
    }
    let aero = std::fs::read_to_string(src.join("f16/F16_aero.dml")).unwrap();
    assert_eq!(aero.matches("<cn>25.0</cn>").count(), 1);
    let changed = aero.replace("<cn>25.0</cn>", "<cn>26.0</cn>");
    std::fs::write(dir.join("f16/F16_aero.dml"), changed).unwrap();
    std::fs::copy(src.join("f16.toml"), dir.join("f16.toml")).unwrap();
    let (ok, out, err) = run_dasmat(&dir, &["aircraft", "check", "./f16.toml"]);
    assert!(!ok, "{out}");
    assert!(out.contains("FAIL"), "{out}");
    assert!(err.contains("static shot(s) outside their tolerance"), "{err}");
}

#[test]
fn the_list_names_the_built_in_aircraft() {
    let (ok, out, err) = run_dasmat(&repo_root(), &["aircraft", "list"]);
    assert!(ok, "{err}");
    for name in ["beaver", "f16", "twin"] {
        assert!(out.lines().any(|l| l.trim_start().starts_with(name)), "{name}: {out}");
    }
}

#[test]
fn the_f16_trims_at_the_check_case_condition_and_has_its_classic_modes() {
    let dir = scratch_dir("aircraft_f16_trim");
    // NESC case 11: 10,013 ft, 335.15 KTAS, 45° true course; the participants' pitch is
    // 2.639–2.643° on the rotating WGS-84 Earth.
    let (ok, out, err) = run_dasmat(
        &dir,
        &[
            "trim",
            "--aircraft",
            "f16",
            "--tas-m-s",
            "172.4165",
            "--altitude-m",
            "3052.0",
            "--heading-deg",
            "45",
            "--out",
            "trim.json",
        ],
    );
    assert!(ok, "{err}");
    let theta_deg = trim_state_deg(&out, "theta");
    assert!((theta_deg - 2.64).abs() < 0.03, "theta {theta_deg} deg:\n{out}");
    let (ok, out, err) = run_dasmat(&dir, &["linearize", "--from", "trim.json", "--out", "lin.json"]);
    assert!(ok, "{err}");
    for mode in ["short period", "phugoid", "Dutch roll", "roll subsidence", "spiral"] {
        assert!(out.contains(mode), "{mode}:\n{out}");
    }
    let lin = std::fs::read_to_string(dir.join("lin.json")).unwrap();
    assert!(
        lin.contains("\"throttle\"") && !lin.contains("\"\""),
        "only the used controls: {lin}"
    );
}

#[test]
fn the_beaver_file_trims_as_the_rust_beaver() {
    let dir = scratch_dir("aircraft_beaver_file_trim");
    let args = |ac: &str| -> Vec<String> {
        [
            "trim",
            "--aircraft",
            ac,
            "--tas-m-s",
            "45",
            "--altitude-m",
            "1828.8",
            "--set",
            "n=1800",
            "--out",
        ]
        .iter()
        .map(|s| s.to_string())
        .chain([format!("{}.json", ac.replace(['/', '.'], "_"))])
        .collect()
    };
    let file = repo_root().join("aircraft/beaver-file.toml").display().to_string();
    for ac in ["beaver", file.as_str()] {
        let a = args(ac);
        let refs: Vec<&str> = a.iter().map(String::as_str).collect();
        let (ok, _, err) = run_dasmat(&dir, &refs);
        assert!(ok, "{ac}: {err}");
    }
    let read = |name: &str| -> serde_json::Value {
        serde_json::from_str(&std::fs::read_to_string(dir.join(name)).unwrap()).unwrap()
    };
    let a = read("beaver.json");
    let b = read(&format!("{}.json", file.replace(['/', '.'], "_")));
    for part in ["states", "inputs"] {
        let va = a[part]["values"].as_array().unwrap();
        let vb = b[part]["values"].as_array().unwrap();
        assert_eq!(va.len(), vb.len(), "{part}");
        for (x, y) in va.iter().zip(vb) {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            assert!((x - y).abs() <= 1e-9 * x.abs().max(1.0), "{part}: {x} vs {y}");
        }
    }
}

#[test]
fn the_firmware_module_is_the_compiled_f16_file() {
    let dir = scratch_dir("aircraft_compile");
    let (ok, _, err) = run_dasmat(&dir, &["aircraft", "compile", "f16", "--rust", "f16.rs"]);
    assert!(ok, "{err}");
    let fresh = std::fs::read_to_string(dir.join("f16.rs")).unwrap();
    let committed = std::fs::read_to_string(repo_root().join("firmware-example/src/aircraft/f16.rs")).unwrap();
    assert!(
        fresh == committed,
        "firmware-example/src/aircraft/f16.rs is not what `dasmat aircraft compile f16` writes now: regenerate it"
    );
}

/// Writes `text` as `name` in a fresh folder and checks it: the error (stderr).
fn refused(case: &str, name: &str, text: &str) -> String {
    let dir = scratch_dir(&format!("aircraft_bad_{case}"));
    std::fs::write(dir.join(name), text).unwrap();
    let (ok, out, err) = run_dasmat(&dir, &["aircraft", "check", &format!("./{name}")]);
    assert!(!ok, "{case}: accepted:\n{out}");
    assert!(!err.contains("panicked"), "{case}: {err}");
    err
}

const HEAD: &str = r#"format = "dasmat-aircraft 1"
name = "test"
[geometry]
chord_m = 1.0
span_m = 10.0
area_m2 = 10.0
[mass]
mass_kg = 500.0
ix_kg_m2 = 500.0
iy_kg_m2 = 600.0
iz_kg_m2 = 1000.0
[[controls]]
name = "de"
unit = "rad"
role = "pitch"
limits_deg = [-20, 20]
"#;

const AERO: &str = "[aerodynamics]\nCZ = \"-5.0*alpha\"\n";

#[test]
fn bad_definition_files_are_refused_with_their_location() {
    // Each case: the file, and what the error must say (including line:column).
    let cases: &[(&str, String, &[&str])] = &[
        ("malformed_toml", format!("{HEAD}[aerodynamics\nCX = 1"), &["bad.toml:17:14", "not valid TOML"]),
        ("not_an_aircraft", "[package]\nname = \"x\"\n".into(), &["bad.toml:1:1", "not an aircraft definition"]),
        (
            "unknown_unit",
            format!("{}{AERO}", HEAD.replace("unit = \"rad\"", "unit = \"furlong\"").replace("limits_deg", "limits")),
            &["bad.toml:14:8", "unknown unit `furlong`", "1 problem"],
        ),
        (
            "control_without_limits",
            format!("{}{AERO}", HEAD.replace("limits_deg = [-20, 20]\n", "")),
            &["bad.toml:12:1", "has no limits", "1 problem"],
        ),
        (
            "undefined_variable",
            format!("{HEAD}[aerodynamics]\nCZ = \"-5.0*alpah\"\n"),
            &["bad.toml:18:12", "unknown variable `alpah` (did you mean `alpha`?)"],
        ),
        (
            "circular",
            format!("{HEAD}[variables]\na = \"b + 1\"\nb = \"2*a\"\n[aerodynamics]\nCZ = \"a\"\n"),
            &["bad.toml:", "circular calculation: a → b → a"],
        ),
        (
            "table_size",
            format!("{HEAD}[tables.t]\nbreakpoints = [[0.0, 1.0, 2.0]]\nvalues = [1.0, 2.0]\n[aerodynamics]\nCZ = \"t(alpha)\"\n"),
            &["bad.toml:19:10", "has 2 values but its breakpoints (3) make 3"],
        ),
        (
            "non_monotonic",
            format!("{HEAD}[tables.t]\nbreakpoints = [[0.0, 2.0, 1.0]]\nvalues = [1.0, 2.0, 3.0]\n[aerodynamics]\nCZ = \"t(alpha)\"\n"),
            &["bad.toml:18:16", "not strictly increasing (2 then 1)"],
        ),
        (
            "nan_in_data",
            format!("{HEAD}[tables.t]\nbreakpoints = [[0.0, 1.0]]\nvalues = [1.0, nan]\n[aerodynamics]\nCZ = \"t(alpha)\"\n"),
            &["bad.toml:19:16", "must be a finite number"],
        ),
        (
            "wrong_arity",
            format!("{HEAD}[tables.t]\nbreakpoints = [[0.0, 1.0]]\nvalues = [1.0, 2.0]\n[aerodynamics]\nCZ = \"t(alpha, beta)\"\n"),
            &["bad.toml:21:7", "has 1 dimension(s) but is called with 2 argument(s)"],
        ),
        (
            "import_outside_the_folder",
            format!("{HEAD}[imports.a]\nfile = \"../elsewhere.dml\"\n{AERO}"),
            &["bad.toml:18:8", "must be a relative path below this file's folder"],
        ),
        (
            "import_by_absolute_path",
            format!("{HEAD}[imports.a]\nfile = \"/etc/model.dml\"\n{AERO}"),
            &["bad.toml:18:8", "must be a relative path below this file's folder"],
        ),
        (
            "missing_import",
            format!("{HEAD}[imports.aero]\nfile = \"nowhere.dml\"\n{AERO}"),
            &["nowhere.dml", "cannot open", "1 problem"],
        ),
        (
            "unknown_key",
            format!("{}{AERO}", HEAD.replace("[mass]", "[mass]\nmas_kg = 1.0")),
            &["bad.toml:8:1", "unknown key `mas_kg`", "did you mean `mass_kg`?"],
        ),
        (
            "default_outside_limits",
            format!("{}{AERO}", HEAD.replace("limits_deg = [-20, 20]", "limits_deg = [-20, 20]\ndefault = 1.0")),
            &["bad.toml:17:11", "the default 1 lies outside its limits"],
        ),
        (
            "mass_from_the_flight_condition",
            format!("{}{AERO}", HEAD.replace("mass_kg = 500.0", "mass_kg = \"500 + V\"")),
            &["bad.toml:8:18", "`V` cannot be used here", "the mass may depend on the fuel state and the controls"],
        ),
        (
            "aero_reads_an_engine_state",
            format!("{HEAD}[[states]]\nname = \"rpm\"\nderivative = \"-rpm\"\n[aerodynamics]\nCZ = \"-5*alpha + 0.001*rpm\"\n"),
            &["bad.toml:21:24", "`rpm` cannot be used here", "engine states"],
        ),
        (
            "propulsion_reads_a_rate",
            format!("{HEAD}{AERO}[propulsion]\nforce_n = [\"100*q_hat\", \"0\", \"0\"]\n"),
            &["bad.toml:20:17", "`q_hat` cannot be used here"],
        ),
        (
            "constant_named_like_an_input",
            format!("{HEAD}[constants]\nalpha = 1.0\n{AERO}"),
            &["bad.toml:18:1", "has the name of a flight-condition input"],
        ),
        (
            "bad_mass",
            format!("{}{AERO}", HEAD.replace("iz_kg_m2 = 1000.0", "iz_kg_m2 = 5000.0")),
            &["[mass]", "rigid body"],
        ),
    ];
    let mut failures = vec![];
    for (case, text, wants) in cases {
        let err = refused(case, "bad.toml", text);
        for w in *wants {
            if !err.contains(w) {
                failures.push(format!("{case}: expected `{w}` in:\n{err}"));
            }
        }
    }
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

#[test]
fn every_problem_is_reported_at_once() {
    let text = format!("{HEAD}[variables]\na = \"x1 + 1\"\nb = \"x2 + 1\"\n[aerodynamics]\nCZ = \"a + b + x3\"\n");
    let err = refused("several", "bad.toml", &text);
    for v in ["x1", "x2", "x3"] {
        assert!(err.contains(&format!("unknown variable `{v}`")), "{v}: {err}");
    }
    assert!(err.contains("3 problems"), "{err}");
}

#[test]
fn a_table_of_ten_million_points_is_refused_before_it_is_built() {
    let dir = scratch_dir("aircraft_bad_huge");
    let n = 3163; // 3163² > 10⁷
    let bp: Vec<String> = (0..n).map(|i| i.to_string()).collect();
    let bp = bp.join(",");
    // Values count deliberately small: the size check must come from the breakpoints.
    let text = format!(
        "{HEAD}[tables.t]\nbreakpoints = [[{bp}], [{bp}]]\nvalues = [1.0]\n[aerodynamics]\nCZ = \"t(alpha, beta)\"\n"
    );
    std::fs::write(dir.join("huge.toml"), text).unwrap();
    let t0 = std::time::Instant::now();
    let (ok, _, err) = run_dasmat(&dir, &["aircraft", "check", "./huge.toml"]);
    assert!(!ok && err.contains("huge.toml:"), "{err}");
    assert!(t0.elapsed().as_secs() < 20);
}

#[test]
fn bad_daveml_is_refused_with_its_location() {
    let dir = scratch_dir("aircraft_bad_daveml");
    std::fs::write(
        dir.join("m.dml"),
        "<?xml version=\"1.0\"?>\n<DAVEfunc>\n  <variableDef name=\"a\" varID=\"a\" units=\"nd\">\n    <calculation><math><apply><plus/><ci>b</ci></apply></math></calculation>\n  </variableDef>\n<oops>\n</DAVEfunc>\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("a.toml"),
        format!("{HEAD}[imports.m]\nfile = \"m.dml\"\n[aerodynamics]\nCZ = \"m.a\"\n"),
    )
    .unwrap();
    let (ok, _, err) = run_dasmat(&dir, &["aircraft", "check", "./a.toml"]);
    assert!(!ok);
    assert!(err.contains("m.dml:"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn a_glider_trims_its_glide_and_a_file_aircraft_linearizes_from_its_trim_file() {
    let dir = scratch_dir("aircraft_glider");
    // No power control: the trim solves the glide angle (about 1:40 for this sailplane).
    let (ok, out, err) = run_dasmat(
        &dir,
        &[
            "trim",
            "--aircraft",
            "glider",
            "--tas-m-s",
            "27",
            "--altitude-m",
            "1000",
            "--out",
            "glide.json",
        ],
    );
    assert!(ok, "{err}");
    let gamma: f64 = out
        .lines()
        .find_map(|l| l.trim_start().strip_prefix("gamma_a"))
        .and_then(|l| l.split_whitespace().next()?.parse().ok())
        .unwrap_or_else(|| panic!("no gamma in {out}"));
    assert!((-1.0 / gamma - 40.5).abs() < 1.0, "glide ratio {}", -1.0 / gamma);
    // A copy of the file outside the project's folder, trimmed and linearized from the trim
    // file alone (it records where its aircraft came from).
    std::fs::copy(repo_root().join("aircraft/glider.toml"), dir.join("my-glider.toml")).unwrap();
    let (ok, _, err) = run_dasmat(
        &dir,
        &[
            "trim",
            "--aircraft",
            "./my-glider.toml",
            "--tas-m-s",
            "30",
            "--altitude-m",
            "500",
            "--out",
            "mine.json",
        ],
    );
    assert!(ok, "{err}");
    let (ok, out, err) = run_dasmat(&dir, &["linearize", "--from", "mine.json", "--out", "lin.json"]);
    assert!(ok, "{err}");
    assert!(out.contains("short period") && out.contains("phugoid"), "{out}");
}

#[test]
fn the_beavers_data_envelope_is_the_airspeed_range_alone() {
    // FDC gives the Beaver's data a 35–55 m/s airspeed range and no α limit: a slow turn at
    // α 16.5° trims (it was refused by a 15° limit the data do not have), 30 m/s does not.
    let dir = scratch_dir("aircraft_beaver_envelope");
    for ac in ["beaver", "beaver-file"] {
        let (ok, out, err) = run_dasmat(
            &dir,
            &[
                "trim",
                "--aircraft",
                ac,
                "--tas-m-s",
                "35",
                "--turn-rate-deg-s",
                "12",
                "--altitude-m",
                "1000",
            ],
        );
        assert!(ok, "{ac}: {err}");
        assert!(out.contains("16.52"), "{ac}: {out}");
        let (ok, _, err) = run_dasmat(
            &dir,
            &["trim", "--aircraft", ac, "--tas-m-s", "30", "--altitude-m", "1000"],
        );
        assert!(
            !ok && err.contains("outside the aircraft's data envelope"),
            "{ac}: {err}"
        );
    }
}

#[test]
fn a_definition_written_out_and_read_back_computes_the_same_bits() {
    let dir = scratch_dir("aircraft_round_trip");
    // (aircraft, a point off trim with rates and sideslip: states, controls)
    let cases: [(&str, &[&str], &[&str]); 3] = [
        (
            "f16",
            &[
                "V=172.4",
                "alpha=0.05",
                "beta=0.03",
                "p=0.1",
                "q=0.05",
                "r=-0.04",
                "theta=0.05",
                "phi=0.2",
                "H=3052",
            ],
            &["elevator=-0.05", "aileron=0.01", "rudder=-0.02", "throttle=0.6"],
        ),
        (
            "twin",
            &[
                "V=60",
                "alpha=0.07",
                "beta=0.02",
                "p=0.05",
                "r=0.03",
                "H=1000",
                "thrust_left=700",
                "thrust_right=800",
            ],
            &["throttle=0.3", "elevator=-0.03", "fail_left=1"],
        ),
        (
            "beaver-file",
            &[
                "V=48",
                "alpha=0.12",
                "beta=0.03",
                "p=0.1",
                "q=-0.05",
                "r=0.08",
                "theta=0.1",
                "phi=0.2",
                "H=1500",
            ],
            &[
                "deltae=-0.05",
                "deltaa=0.02",
                "deltar=-0.03",
                "deltaf=0.1",
                "n=1900",
                "pz=22",
            ],
        ),
    ];
    for (ac, states, controls) in cases {
        let out = format!("{ac}-flat.toml");
        let (ok, _, err) = run_dasmat(&dir, &["aircraft", "export", ac, "--toml", &out]);
        assert!(ok, "{ac}: {err}");
        let (ok, check, err) = run_dasmat(&dir, &["aircraft", "check", &format!("./{out}")]);
        assert!(ok && check.contains("no problems"), "{ac}: {check}{err}");
        let eval = |file: &str, f32: bool| -> String {
            let mut args: Vec<String> = ["aircraft", "eval", file, "--bits", "--rk4-step", "0.01"]
                .iter()
                .map(|s| s.to_string())
                .collect();
            for s in states {
                args.extend(["--state".to_string(), s.to_string()]);
            }
            for c in controls {
                args.extend(["--control".to_string(), c.to_string()]);
            }
            if f32 {
                args.push("--f32".into());
            }
            let refs: Vec<&str> = args.iter().map(String::as_str).collect();
            let (ok, out, err) = run_dasmat(&dir, &refs);
            assert!(ok, "{file}: {err}");
            out.lines()
                .filter(|l| !l.starts_with('#'))
                .collect::<Vec<_>>()
                .join("\n")
        };
        for f32 in [false, true] {
            let (a, b) = (eval(ac, f32), eval(&format!("./{out}"), f32));
            assert!(a.lines().count() == 2, "{a}");
            assert_eq!(a, b, "{ac} (f32: {f32}): the file read back computes other bits");
        }
        // Writing the written file again gives the same file (after its header line).
        let again = format!("{ac}-again.toml");
        let (ok, _, err) = run_dasmat(&dir, &["aircraft", "export", &format!("./{out}"), "--toml", &again]);
        assert!(ok, "{err}");
        let body = |f: &str| {
            std::fs::read_to_string(dir.join(f))
                .unwrap()
                .lines()
                .skip(1)
                .collect::<Vec<_>>()
                .join("\n")
        };
        assert_eq!(body(&out), body(&again), "{ac}: export is not a fixed point");
    }
}

#[test]
fn the_twins_mass_follows_its_fuel() {
    // The twin's mass is 1900 kg + the fuel (a state, held by the trim): trimmed at 60 m/s with
    // 50 and 350 kg, the lift (linear below the stall: CL = 0.30 + 0.084/deg · α) follows the
    // weight.
    let dir = scratch_dir("aircraft_twin_fuel");
    let alpha = |fuel: &str| -> f64 {
        let (ok, out, err) = run_dasmat(
            &dir,
            &[
                "trim",
                "--aircraft",
                "twin",
                "--tas-m-s",
                "60",
                "--altitude-m",
                "1000",
                "--fuel-kg",
                fuel,
            ],
        );
        assert!(ok, "{err}");
        assert!(
            out.lines()
                .any(|l| l.split_whitespace().collect::<Vec<_>>() == ["fuel_kg", &format!("{fuel}.000000"), "kg"]),
            "the trim holds the fuel at {fuel} kg: {out}"
        );
        trim_state_deg(&out, "alpha")
    };
    let (light, heavy) = (alpha("50"), alpha("350"));
    let cl = |a: f64| 0.30 + 0.084 * a;
    let ratio = cl(heavy) / cl(light);
    assert!(
        (ratio / (2250.0 / 1950.0) - 1.0).abs() < 0.02,
        "lift ratio {ratio}, alpha {light} -> {heavy}"
    );
}

#[test]
fn runs_and_linearizations_say_when_and_how_far_they_left_the_data_envelope() {
    let dir = scratch_dir("aircraft_envelope_reports");
    // A run that takes the engine to 5800 RPM (its limit is 2300): the run says so, and the
    // results carry when and how far.
    let script = dir.join("rpm.rhai");
    std::fs::write(
        &script,
        "let ac = aircraft(\"beaver\");\nlet t = ac.trim(#{ tas: 45.0, altitude: 1828.8 });\nlet s = simulation(ac, t);\n\
         s.input(\"n\", step(2.0, 4000.0));\ns.record([\"V\", \"n\"], 0.1);\nlet r = s.run(5.0);\nlet e = r.envelope();\n\
         print(`left ${e.left} at ${e.first_time_s}: ${e.furthest[0].name} ${e.furthest[0].value}`);\n",
    )
    .unwrap();
    let (ok, out, err) = run_dasmat(
        &dir,
        &[
            "run",
            script.to_str().unwrap(),
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
        ],
    );
    assert!(ok, "{err}");
    assert!(
        err.contains("outside the aircraft's data envelope from t = 2.000 s (controls)"),
        "{err}"
    );
    assert!(err.contains("n 5800.0000 RPM (limit 2300.0000)"), "{err}");
    assert!(out.contains("left true at 2.0: n 5800"), "{out}");
    // A trim inside, then the same point edited to α 60° (the F-16's data end at 45°).
    let (ok, _, err) = run_dasmat(
        &dir,
        &[
            "trim",
            "--aircraft",
            "f16",
            "--tas-m-s",
            "172.4165",
            "--altitude-m",
            "3052",
            "--out",
            "op.json",
        ],
    );
    assert!(ok, "{err}");
    let (ok, out, err) = run_dasmat(&dir, &["linearize", "--from", "op.json", "--out", "inside.json"]);
    assert!(ok && !out.contains("warning"), "{out}{err}");
    let mut op: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("op.json")).unwrap()).unwrap();
    op["states"]["values"][1] = serde_json::json!(60f64.to_radians());
    std::fs::write(dir.join("steep.json"), serde_json::to_string(&op).unwrap()).unwrap();
    let (ok, out, err) = run_dasmat(&dir, &["linearize", "--from", "steep.json", "--out", "steep-lin.json"]);
    assert!(ok, "{err}");
    assert!(
        out.contains("warning: the point is outside the aircraft's data envelope (angle of attack"),
        "{out}"
    );
    assert!(out.contains("alpha 60.0000 deg (limit 45.0000)"), "{out}");
    let lin = std::fs::read_to_string(dir.join("steep-lin.json")).unwrap();
    assert!(
        lin.contains("\"envelope\"") && lin.contains("\"samples_outside\": 1"),
        "{lin}"
    );
}

#[test]
fn a_script_reads_definition_files_only_from_its_folders() {
    let dir = scratch_dir("aircraft_script_sandbox");
    std::fs::copy(repo_root().join("aircraft/glider.toml"), dir.join("mine.toml")).unwrap();
    let run = |name: &str, ac: &str| -> (bool, String) {
        let script = dir.join(format!("{name}.rhai"));
        std::fs::write(&script, format!("let ac = aircraft(\"{ac}\");\nprint(ac.name);\n")).unwrap();
        let (ok, out, err) = run_dasmat(
            &dir,
            &[
                "run",
                script.to_str().unwrap(),
                "--quiet",
                "--out",
                dir.join("out").to_str().unwrap(),
            ],
        );
        (ok, format!("{out}{err}"))
    };
    // Its own folder and the built-in names.
    let (ok, out) = run("own", "mine.toml");
    assert!(ok && out.contains("glider"), "{out}");
    let (ok, out) = run("builtin", "f16");
    assert!(ok && out.contains("f16"), "{out}");
    // Not outside them.
    for (name, path) in [("absolute", "/etc/some.toml"), ("up", "../mine.toml")] {
        let (ok, out) = run(name, path);
        assert!(!ok && out.contains("relative"), "{path}: {out}");
    }
}

/// A file's texts reach the terminal escaped: a name or description holding an escape sequence
/// (ESC [ 2 J clears the screen) is shown as `\u{1b}[2J`, never sent raw.
#[test]
fn a_files_texts_cannot_send_terminal_escapes() {
    let dir = scratch_dir("aircraft_escapes");
    let text = std::fs::read_to_string(repo_root().join("aircraft/glider.toml")).unwrap();
    let text = text
        .replacen("name = \"glider\"", "name = \"gl\\u001b[2Jider\"", 1)
        .replacen(
            "description = \"standard",
            "description = \"\\u001b]0;title\\u0007standard",
            1,
        );
    std::fs::write(dir.join("esc.toml"), text).unwrap();
    let (ok, out, err) = run_dasmat(&dir, &["aircraft", "check", "./esc.toml"]);
    assert!(ok, "{err}");
    assert!(!out.contains('\u{1b}') && !out.contains('\u{7}'), "{out:?}");
    assert!(
        out.contains("gl\\u{1b}[2Jider") && out.contains("\\u{1b}]0;title\\u{7}standard"),
        "{out}"
    );
}

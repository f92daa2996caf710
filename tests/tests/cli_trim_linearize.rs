//! End-to-end: the `dasmat trim`, `linearize` and `modes` commands as a user runs them, their
//! files, and their errors.

use dasmat_tests::{run_dasmat, scratch_dir, Csv};

#[test]
fn trim_then_linearize_from_the_saved_point() {
    let dir = scratch_dir("trim_linearize");
    let (ok, out, err) = run_dasmat(
        &dir,
        &[
            "trim",
            "--tas-m-s",
            "45",
            "--altitude-m",
            "1828.8",
            "--set",
            "n=1800",
            "--out",
            "cruise.json",
        ],
    );
    assert!(ok, "{err}");
    assert!(out.contains("converged") && out.contains("deltae"), "{out}");
    let op: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("cruise.json")).unwrap()).unwrap();
    assert_eq!(op["format"], "dasmat-operating-point");
    let alpha = op["states"]["values"][1].as_f64().unwrap();
    assert!((alpha - 0.14438876).abs() < 1e-5, "alpha {alpha}");
    let pz = op["inputs"]["values"][5].as_f64().unwrap();
    assert!((pz - 21.071626).abs() < 1e-4);
    assert!(op["max_residual"].as_f64().unwrap() < 1e-10);

    let (ok, out, err) = run_dasmat(
        &dir,
        &[
            "linearize",
            "--from",
            "cruise.json",
            "--outputs",
            "nz,alpha",
            "--out",
            "lin.json",
            "--csv-dir",
            "csv",
        ],
    );
    assert!(ok, "{err}");
    for mode in ["short period", "phugoid", "Dutch roll", "roll subsidence", "spiral"] {
        assert!(out.contains(mode), "{mode} missing from\n{out}");
    }
    let lin: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join("lin.json")).unwrap()).unwrap();
    assert_eq!(lin["A"].as_array().unwrap().len(), 12);
    assert_eq!(lin["B"][0].as_array().unwrap().len(), 12, "6 controls + 6 wind inputs");
    assert_eq!(lin["C"].as_array().unwrap().len(), 2);
    // C row of the output alpha is the unit row of the state alpha.
    assert!((lin["C"][1][1].as_f64().unwrap() - 1.0).abs() < 1e-9);
    let a = Csv::read(&dir.join("csv/A.csv"));
    assert_eq!(
        a.header[1..],
        ["V", "alpha", "beta", "p", "q", "r", "psi", "theta", "phi", "xe", "ye", "H"]
    );
    // θ̇ row: ∂θ̇/∂q = 1 at wings level.
    assert!((a.num(7, "q") - 1.0).abs() < 1e-9);
    assert_eq!(
        a.num(1, "alpha"),
        lin["A"][1][1].as_f64().unwrap(),
        "CSV and JSON hold the same numbers"
    );
    for f in [
        "B.csv",
        "C.csv",
        "D.csv",
        "A_long.csv",
        "B_long.csv",
        "A_lat.csv",
        "B_lat.csv",
    ] {
        assert!(dir.join("csv").join(f).is_file(), "{f}");
    }
    let (ok, out, err) = run_dasmat(&dir, &["modes", "lin.json"]);
    assert!(ok && out.contains("short period"), "{err}");
}

#[test]
fn trim_sweep_writes_the_elevator_trim_curve() {
    let dir = scratch_dir("sweep");
    let (ok, out, err) = run_dasmat(
        &dir,
        &[
            "trim",
            "--tas-m-s",
            "45",
            "--sweep",
            "tas=35:55:5",
            "--csv",
            "curve.csv",
        ],
    );
    assert!(ok, "{err}");
    assert!(out.contains("5 points (0 failed)"), "{out}");
    let csv = Csv::read(&dir.join("curve.csv"));
    assert_eq!(csv.rows.len(), 5);
    // Faster needs less up-elevator: δe rises with speed; α falls.
    let de: Vec<f64> = (0..5).map(|r| csv.num(r, "deltae")).collect();
    let alpha: Vec<f64> = (0..5).map(|r| csv.num(r, "alpha")).collect();
    assert!(de.windows(2).all(|w| w[1] > w[0]), "{de:?}");
    assert!(alpha.windows(2).all(|w| w[1] < w[0]), "{alpha:?}");
    assert!((0..5).all(|r| csv.rows[r][csv.col("status")] == "ok"));
}

#[test]
fn turn_pull_up_and_roll_from_the_command_line() {
    let dir = scratch_dir("trim_kinds");
    for args in [
        vec!["trim", "--tas-m-s", "45", "--turn-rate-deg-s", "6"],
        vec![
            "trim",
            "--tas-m-s",
            "45",
            "--turn-radius-m",
            "-500",
            "--sideslip-deg",
            "1",
        ],
        vec!["trim", "--tas-m-s", "45", "--pitch-rate-deg-s", "3"],
        vec![
            "trim",
            "--tas-m-s",
            "45",
            "--roll-rate-deg-s",
            "5",
            "--roll-axis",
            "body",
        ],
        vec!["trim", "--cas-m-s", "40", "--gamma-deg", "2"],
        vec!["trim", "--eas-m-s", "40", "--power", "22"],
    ] {
        let (ok, out, err) = run_dasmat(&dir, &args);
        assert!(ok && out.contains("converged"), "{args:?}: {err}");
    }
}

#[test]
fn bad_input_gets_a_clear_error() {
    let dir = scratch_dir("trim_errors");
    std::fs::write(dir.join("broken.json"), "{ \"format\": ").unwrap();
    std::fs::write(
        dir.join("other.json"),
        "{ \"format\": \"something-else\", \"version\": 1 }",
    )
    .unwrap();
    let cases: [(&[&str], &str); 11] = [
        (&["trim"], "give the airspeed"),
        (&["trim", "--tas-m-s", "20"], "outside the aircraft's data envelope"),
        (&["trim", "--tas-m-s", "45", "--gamma-deg", "18"], "outside its limits"),
        (
            &["trim", "--tas-m-s", "45", "--aircraft", "bever"],
            "did you mean `beaver`",
        ),
        (
            &["trim", "--tas-m-s", "45", "--set", "deltaff=1"],
            "did you mean `deltaf`",
        ),
        (
            &["trim", "--tas-m-s", "45", "--set", "n=1800deg"],
            "only applies to controls in rad",
        ),
        (&["trim", "--tas-m-s", "45", "--sweep", "tas=55:35:1"], "STEP must"),
        // More points than a usize counts: refused, not wrapped to 0 points (issue 30, item 10).
        (
            &["trim", "--tas-m-s", "45", "--sweep", "tas=35:55:1e-19"],
            "200000000000000000000 points is too many (at most 100000)",
        ),
        (
            &["trim", "--tas-m-s", "45", "--sweep", "tas=35:55:1e-300"],
            "points is too many",
        ),
        (&["linearize", "--from", "broken.json"], "broken.json:1:"),
        (
            &["linearize", "--from", "other.json"],
            "a `dasmat-operating-point` file is needed",
        ),
    ];
    for (args, want) in cases {
        let (ok, _, err) = run_dasmat(&dir, args);
        assert!(!ok, "{args:?} should fail");
        assert!(err.contains(want), "{args:?}: expected `{want}` in: {err}");
        assert!(!err.contains("panicked"), "{args:?} panicked: {err}");
    }
    let (ok, _, err) = run_dasmat(&dir, &["linearize", "--tas-m-s", "45", "--outputs", "nzz"]);
    assert!(!ok && err.contains("did you mean `nz`"), "{err}");
}

/// Linearizing about a point that is not a trim says so, with the state and its rate (issue
/// 38, item 14); a trimmed point gives no warning.
#[test]
fn linearizing_about_a_point_that_is_not_steady_says_so() {
    let dir = scratch_dir("linearize_unsteady");
    let (ok, _, err) = run_dasmat(&dir, &["trim", "--tas-m-s", "45", "--out", "op.json"]);
    assert!(ok, "{err}");
    let (ok, _, err) = run_dasmat(&dir, &["linearize", "--from", "op.json"]);
    assert!(ok && !err.contains("warning"), "{err}");
    let mut op: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("op.json")).unwrap()).unwrap();
    let names: Vec<String> = serde_json::from_value(op["states"]["names"].clone()).unwrap();
    let q = names.iter().position(|n| n == "q").unwrap();
    op["states"]["values"][q] = serde_json::json!(0.1);
    std::fs::write(dir.join("pitching.json"), op.to_string()).unwrap();
    let (ok, _, err) = run_dasmat(&dir, &["linearize", "--from", "pitching.json"]);
    assert!(ok, "{err}");
    assert!(err.contains("warning: this point is not a steady flight: d"), "{err}");
}

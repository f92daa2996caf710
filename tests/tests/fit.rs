//! System identification: the Beaver identified from simulated flight tests in light
//! turbulence (scripts/fit_beaver.rhai: equation error with stepwise regression, filter error
//! with Cramér–Rao bounds, prediction of a held-out manoeuvre) and `dasmat fit` on good and bad
//! flight data. The true values are the Beaver definition file's own coefficients, which the
//! script prints beside every estimate.

use dasmat_tests::{run_dasmat, scratch_dir, workspace_root};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

/// The script's run at its own defaults (30 s manoeuvres, light turbulence σ = 0.3 m/s) on
/// seed 2, shared by the tests: its folder and stdout. Over seeds 1–40, 39 put every
/// coefficient within 3 bounds (seed 21 leaves Cm_α 3.53 bounds off), which is what exact
/// bounds would give (0.9973¹⁸ = 95 %); docs/fitting.md has the figures, and those of 15 s
/// records, whose α-group bounds are too small.
fn beaver_run() -> &'static (PathBuf, String) {
    static RUN: OnceLock<(PathBuf, String)> = OnceLock::new();
    RUN.get_or_init(|| {
        let out = scratch_dir("fit_beaver");
        let script = workspace_root().join("scripts").join("fit_beaver.rhai");
        let (ok, stdout, stderr) = run_dasmat(
            &out,
            &[
                "run",
                script.to_str().unwrap(),
                "--quiet",
                "--out",
                out.to_str().unwrap(),
                "--",
                "30",
                "0.3",
                "2",
            ],
        );
        assert!(ok, "fit_beaver failed:\n{stderr}\n{stdout}");
        (out, stdout)
    })
}

/// Lines `KIND NAME VALUE SE TRUE` of the script's output.
fn estimates(stdout: &str, kind: &str) -> Vec<(String, f64, f64, f64)> {
    stdout
        .lines()
        .filter_map(|l| {
            let f: Vec<&str> = l.split_whitespace().collect();
            if f.len() == 5 && f[0] == kind {
                let n = |i: usize| f[i].parse::<f64>().unwrap_or_else(|_| panic!("not a number in `{l}`"));
                Some((f[1].to_string(), n(2), n(3), n(4)))
            } else {
                None
            }
        })
        .collect()
}

#[test]
fn filter_error_recovers_the_beaver_in_turbulence_within_three_cramer_rao_bounds() {
    let (_, stdout) = beaver_run();
    let params = estimates(stdout, "param");
    let coefficients: Vec<_> = params.iter().filter(|p| !p.0.starts_with("bias")).collect();
    assert!(coefficients.len() >= 18, "too few estimates:\n{stdout}");
    for (name, value, crb, truth) in &coefficients {
        assert!(*crb > 0.0 && crb.is_finite(), "{name}: bound {crb}");
        // A bound that is not small against the value would make the check empty.
        assert!(
            *crb < 0.1 * truth.abs(),
            "{name}: bound {crb} is not small against {truth}"
        );
        let z = (value - truth) / crb;
        assert!(
            z.abs() < 3.0,
            "{name} = {value} ± {crb}, true {truth}: {z:.2} bounds off"
        );
    }
    // The instrumentation's biases (script: α vane 0.4°, q −0.15°/s, θ −0.2°, Az 0.08 m/s²) are
    // found as output biases (in turbulence too).
    let bias = |n: &str| params.iter().find(|p| p.0 == n).unwrap_or_else(|| panic!("no {n}"));
    for (name, truth) in [
        ("bias:alpha", 0.4f64.to_radians()),
        ("bias:q", -0.15f64.to_radians()),
        ("bias:theta", -0.2f64.to_radians()),
        ("bias:Az", 0.08),
    ] {
        let b = bias(name);
        assert!(
            ((b.1 - truth) / b.2).abs() < 3.0,
            "{name} = {} ± {}, true {truth}",
            b.1,
            b.2
        );
    }
}

#[test]
fn the_identified_model_predicts_a_held_out_manoeuvre() {
    let (out, stdout) = beaver_run();
    for o in ["alpha", "q", "beta", "p", "r"] {
        let line = stdout
            .lines()
            .find(|l| l.starts_with(&format!("theil {o} ")))
            .unwrap_or_else(|| panic!("no Theil coefficient for {o}:\n{stdout}"));
        let tic: f64 = line.split_whitespace().nth(2).unwrap().parse().unwrap();
        assert!(tic > 0.0 && tic < 0.1, "Theil {o} = {tic}");
    }
    // The report, the plots and the fitted aircraft, which loads and trims like the true one.
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("fit_beaver.json")).unwrap()).unwrap();
    assert!(report["output_error"]["converged"].as_bool().unwrap(), "not converged");
    // Fitted by filter error: the process noise (the turbulence) was estimated, and the rotary
    // gusts' couplings to the α and β noise came out as the Dryden model has them
    // (q_g = (s/V)/(1 + τ s) w_g with α_g = −w_g/V: κ_q = −1; r_g likewise from v_g: κ_r = +1).
    assert_eq!(report["output_error"]["method"], "filter error");
    let mut couplings = 0;
    for (state, value) in report["output_error"]["process_noise"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| (p[0].as_str().unwrap(), p[1].as_f64().unwrap()))
    {
        assert!(value.is_finite(), "process noise on {state}: {value}");
        match state {
            "q_gust coupling" => assert!((value + 1.0).abs() < 0.3, "{state} {value}"),
            "r_gust coupling" => assert!((value - 1.0).abs() < 0.3, "{state} {value}"),
            _ => {
                assert!(value > 0.0, "process noise on {state}: {value}");
                continue;
            }
        }
        couplings += 1;
    }
    assert_eq!(couplings, 2, "{}", report["output_error"]["process_noise"]);
    assert_eq!(report["validation"][0]["outputs"].as_array().unwrap().len(), 8);
    for f in [
        "fit_beaver.txt",
        "fit_beaver_ee.txt",
        "fit_beaver_prediction_1.png",
        "fit_beaver_prediction_1_residuals.png",
    ] {
        assert!(out.join(f).is_file(), "{f} not written");
    }
    let fitted = std::fs::read_to_string(out.join("fitted_beaver.toml")).unwrap();
    assert!(fitted.contains("identified by") && fitted.contains("[propulsion]"));
    let trim = stdout.lines().find(|l| l.starts_with("trim alpha fitted")).unwrap();
    let f: Vec<f64> = trim.split_whitespace().filter_map(|w| w.parse().ok()).collect();
    assert!((f[0] - f[1]).abs() < 0.05, "{trim}");
}

#[test]
fn stepwise_regression_does_not_choose_terms_the_true_model_lacks() {
    let (_, stdout) = beaver_run();
    let ee = estimates(stdout, "ee");
    assert!(!ee.is_empty(), "no equation-error estimates:\n{stdout}");
    // Every chosen term the file's model lacks (true value 0) is insignificant; the
    // noise-only channel is never chosen.
    for (name, value, se, truth) in &ee {
        assert!(!name.contains("(channel)"), "the noise-only channel was chosen: {name}");
        if *truth == 0.0 && !name.ends_with(":1") {
            assert!(
                (value / se).abs() < 3.0,
                "{name} = {value} ± {se} chosen, but the true model lacks it"
            );
        }
    }
    // The main terms are found.
    for c in [
        "CZ:alpha",
        "Cm:q_hat",
        "Cm:deltae",
        "Cl:p_hat",
        "Cl:deltaa",
        "Cn:r_hat",
        "Cn:deltar",
        "CY:beta",
    ] {
        assert!(ee.iter().any(|e| e.0 == c), "{c} not chosen:\n{stdout}");
    }
}

// ---- dasmat fit on good and bad data ----

fn m3_csv() -> PathBuf {
    beaver_run().0.join("fit_beaver_m3.csv")
}

const SENSORS: [&str; 6] = [
    "--sensor",
    "alpha_vane=-2,0,0.3",
    "--sensor",
    "beta_vane=-2,0,0.3",
    "--sensor",
    "accelerometer=-0.5,0,0",
];

/// `dasmat fit CSV --method ee …` in `dir`; (success, stdout, stderr).
fn fit_ee(dir: &Path, csv: &Path, extra: &[&str]) -> (bool, String, String) {
    let out = dir.join("fit");
    let mut args = vec![
        "fit",
        csv.to_str().unwrap(),
        "--method",
        "ee",
        "--controls",
        "hold",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(&SENSORS);
    args.extend_from_slice(extra);
    run_dasmat(dir, &args)
}

/// The held-out CSV with its rows changed by `edit` (header, rows) written to `name`.
fn edited(dir: &Path, name: &str, edit: impl FnOnce(&[String], &mut Vec<Vec<String>>)) -> PathBuf {
    let text = std::fs::read_to_string(m3_csv()).unwrap();
    let mut lines = text.lines();
    let header: Vec<String> = lines.next().unwrap().split(',').map(String::from).collect();
    let mut rows: Vec<Vec<String>> = lines.map(|l| l.split(',').map(String::from).collect()).collect();
    edit(&header, &mut rows);
    let mut s = header.join(",");
    s.push('\n');
    for r in rows {
        s.push_str(&r.join(","));
        s.push('\n');
    }
    let p = dir.join(name);
    std::fs::write(&p, s).unwrap();
    p
}

fn col(header: &[String], name: &str) -> usize {
    header.iter().position(|h| h.split(" [").next() == Some(name)).unwrap()
}

#[test]
fn dasmat_fit_writes_a_loadable_model_and_a_report() {
    let dir = scratch_dir("fit_cli_good");
    let (ok, stdout, stderr) = fit_ee(&dir, &m3_csv(), &[]);
    assert!(ok, "{stderr}\n{stdout}");
    assert!(stdout.contains("equation error (stepwise regression)") && stdout.contains("Cm: R²"));
    let report: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("fit/report.json")).unwrap()).unwrap();
    assert_eq!(report["equation_error"]["axes"].as_array().unwrap().len(), 6);
    // The fitted file loads: `dasmat aircraft check` reads it.
    let fitted = dir.join("fit/fitted.toml");
    let (ok, out, err) = run_dasmat(&dir, &["aircraft", "check", fitted.to_str().unwrap()]);
    assert!(ok, "the fitted file does not load:\n{err}\n{out}");
}

#[test]
fn bad_flight_data_is_refused_with_what_to_do() {
    let dir = scratch_dir("fit_cli_bad");
    let refused = |csv: &Path, extra: &[&str], needle: &str| {
        let (ok, stdout, stderr) = fit_ee(&dir, csv, extra);
        assert!(!ok, "{} was fitted:\n{stdout}", csv.display());
        assert!(stderr.contains(needle), "expected `{needle}`, got:\n{stderr}");
        assert!(!stderr.contains("panicked"), "{stderr}");
    };
    // Too short a record.
    let short = edited(&dir, "short.csv", |_, rows| rows.truncate(10));
    refused(&short, &[], "too short a record");
    // More parameters than the data can carry (3.2 s: 80 samples for the candidates).
    let few = edited(&dir, "few.csv", |_, rows| rows.truncate(80));
    refused(&few, &[], "samples for");
    // A NaN sample.
    let nan = edited(&dir, "nan.csv", |h, rows| {
        rows[100][col(h, "alpha_vane")] = "NaN".into()
    });
    refused(&nan, &[], "is not a number at sample 100");
    // A gap in the time.
    let gap = edited(&dir, "gap.csv", |_, rows| {
        rows.drain(150..170);
    });
    refused(&gap, &[], "a gap of");
    // A column map naming a column the file lacks.
    refused(&m3_csv(), &["--map", "alpha=AOA_deg*0.0174533"], "no such column");
    // A manoeuvre that excites nothing: the steady flight before the inputs, repeated.
    let steady = edited(&dir, "steady.csv", |h, rows| {
        let first = rows[0].clone();
        let t = col(h, "t");
        for (k, r) in rows.iter_mut().enumerate() {
            *r = first.clone();
            r[t] = format!("{:?}", k as f64 * 0.04);
        }
    });
    refused(&steady, &[], "excites nothing");
    // Collinear inputs: the rudder moved as half the aileron is fitted with a warning.
    let collinear = edited(&dir, "collinear.csv", |h, rows| {
        let (a, r) = (col(h, "deltaa"), col(h, "deltar"));
        for row in rows.iter_mut() {
            let v: f64 = row[a].parse().unwrap();
            row[r] = format!("{:?}", 0.5 * v);
        }
    });
    let (ok, stdout, stderr) = fit_ee(&dir, &collinear, &[]);
    assert!(ok, "{stderr}\n{stdout}");
    assert!(
        stderr.contains("collinear inputs"),
        "no collinearity warning:\n{stderr}"
    );
}

#[test]
fn flight_path_reconstruction_finds_the_biases_scale_factors_and_wind() {
    let (_, stdout) = beaver_run();
    let estimates = estimates(stdout, "bias");
    assert_eq!(estimates.len(), 13, "{stdout}");
    // Every instrument bias, both vane scale factors (true: none) and the wind's two
    // components, each within 3 of its standard deviations; the non-zero ones resolved.
    for (name, value, sd, truth) in &estimates {
        assert!(*sd > 0.0 && sd.is_finite(), "{name}: sd {sd}");
        if *truth != 0.0 {
            assert!(*sd < truth.abs(), "{name}: sd {sd} does not resolve {truth}");
        }
        assert!(
            ((value - truth) / sd).abs() < 3.0,
            "{name} = {value} ± {sd}, true {truth}"
        );
    }
}

#[test]
fn dasmat_fit_fits_reconstructed_states_and_by_filter_error() {
    let dir = scratch_dir("fit_cli_reconstruct");
    // Equation error on the reconstructed states: the biases printed and written.
    let (ok, stdout, stderr) = fit_ee(&dir, &m3_csv(), &["--reconstruct"]);
    assert!(ok, "{stderr}\n{stdout}");
    assert!(stdout.contains("flight-path reconstruction of"), "{stdout}");
    let rec: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("fit/reconstruction.json")).unwrap()).unwrap();
    let names: Vec<&str> = rec[0]["estimates"]
        .as_array()
        .unwrap()
        .iter()
        .map(|e| e["channel"].as_str().unwrap())
        .collect();
    for n in ["Ax", "q", "alpha", "V", "alpha_scale", "wind_north"] {
        assert!(names.contains(&n), "{n} not estimated: {names:?}");
    }
    // Filter error from the command line, the pitching moment of the turbulent manoeuvre.
    let out = dir.join("fe");
    let m3 = m3_csv();
    let mut args = vec![
        "fit",
        m3.to_str().unwrap(),
        "--method",
        "fe",
        "--free",
        "Cm:alpha,Cm:q_hat,Cm:deltae",
        "--outputs",
        "alpha,q,theta",
        "--out",
        out.to_str().unwrap(),
    ];
    args.extend_from_slice(&SENSORS);
    let (ok, stdout, stderr) = run_dasmat(&dir, &args);
    assert!(ok, "{stderr}\n{stdout}");
    assert!(
        stdout.contains("filter error (maximum likelihood)") && stdout.contains("process noise"),
        "{stdout}"
    );
    // Too few samples for the filter's parameters (coefficients, biases and noise).
    let few = edited(&dir, "few_fe.csv", |_, rows| rows.truncate(100));
    let (ok, stdout, stderr) = run_dasmat(
        &dir,
        &[
            "fit",
            few.to_str().unwrap(),
            "--method",
            "fe",
            "--free",
            "Cm:alpha,Cm:q_hat,Cm:deltae",
            "--outputs",
            "alpha,q,theta",
        ],
    );
    assert!(!ok, "fitted:\n{stdout}");
    assert!(stderr.contains("samples for 12 parameters"), "{stderr}");
}

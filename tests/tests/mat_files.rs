//! MATLAB MAT-files and FDC 1.3's files, end to end: what `dasmat trim/linearize/run --mat`
//! and a script's `save_mat` write is read by a MATLAB-compatible reader (scipy.io.loadmat, in
//! the test command's venv) with the right names and values; what scipy.io.savemat writes
//! (level 4, level 5 plain and compressed) is read by dasmat; FDC-layout `.tri` and `.lin`
//! files (`tests/data/fdc/`, made by `tests/data/fdc/make_fdc_files.py`) become the project's
//! operating points and linear models of the same point.

use dasmat_tests::interop::python_with;
use dasmat_tests::{reference_dir, repo_root, run_dasmat, scratch_dir, Csv};
use serde_json::Value;
use std::path::Path;

const STATES: [&str; 12] = [
    "V", "alpha", "beta", "p", "q", "r", "psi", "theta", "phi", "xe", "ye", "H",
];

fn json(path: &Path) -> Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))).unwrap()
}

fn nums(v: &Value) -> Vec<f64> {
    v.as_array().unwrap().iter().map(|x| x.as_f64().unwrap()).collect()
}

fn fdc(name: &str) -> std::path::PathBuf {
    repo_root().join("tests/data/fdc").join(name)
}

fn dasmat_ok(dir: &Path, args: &[&str]) -> String {
    let (ok, out, err) = run_dasmat(dir, args);
    assert!(ok, "dasmat {args:?} failed:\n{out}\n{err}");
    out + &err
}

/// Runs Python code with scipy; its last stdout line is JSON.
fn python(py: &Path, dir: &Path, code: &str) -> Value {
    let out = std::process::Command::new(py)
        .current_dir(dir)
        .args(["-c", code])
        .output()
        .expect("run python");
    let (o, e) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(out.status.success(), "python failed:\n{o}\n{e}");
    serde_json::from_str(o.lines().last().unwrap_or("")).unwrap_or_else(|_| panic!("no JSON from python:\n{o}\n{e}"))
}

/// A Python helper that turns whatever loadmat gives into JSON: numbers as nested lists,
/// strings (char arrays, cells of strings) as lists of strings.
const LOADMAT_JSON: &str = r#"
import json, sys
import numpy as np, scipy.io as sio
def plain(v):
    if isinstance(v, np.ndarray):
        if v.dtype == object:
            return [plain(e) for e in v.ravel(order="F")]
        if v.dtype.kind == "U":
            return [str(s).rstrip() for s in v.ravel()]
        return v.tolist()
    return v
def load(f):
    d = sio.loadmat(f)
    return {k: plain(v) for k, v in d.items() if not k.startswith("__")}
"#;

fn flat_strings(v: &Value) -> Vec<String> {
    fn walk(v: &Value, out: &mut Vec<String>) {
        match v {
            Value::String(s) => out.push(s.clone()),
            Value::Array(a) => a.iter().for_each(|e| walk(e, out)),
            _ => {}
        }
    }
    let mut out = vec![];
    walk(v, &mut out);
    out
}

fn flat_nums(v: &Value) -> Vec<f64> {
    fn walk(v: &Value, out: &mut Vec<f64>) {
        match v {
            Value::Number(n) => out.push(n.as_f64().unwrap()),
            Value::Array(a) => a.iter().for_each(|e| walk(e, out)),
            _ => {}
        }
    }
    let mut out = vec![];
    walk(v, &mut out);
    out
}

/// FDC's golden trim files (their state, inputs and FDC's stored derivatives): read as
/// operating points, the project's Beaver gives FDC's derivatives to 1e-12, so the states
/// and inputs land where FDC means them.
#[test]
fn fdc_tri_files_give_fdcs_derivatives() {
    let dir = scratch_dir("mat_fdc_tri");
    let golden = Csv::read(&reference_dir().join("beaver/golden_derivatives.csv"));
    let mut checked = 0;
    for (row, name) in golden.rows.iter().map(|r| r[0].clone()).enumerate() {
        let tri = fdc(&name);
        if !tri.is_file() {
            continue;
        }
        dasmat_ok(
            &dir,
            &["linearize", "--from", tri.to_str().unwrap(), "--out", "lin.json"],
        );
        let lin = json(&dir.join("lin.json"));
        assert_eq!(flat_strings(&lin["states"]["names"]), STATES);
        let xdot = nums(&lin["xdot0"]);
        for (i, s) in STATES.iter().enumerate() {
            let want = golden.num(row, &format!("{s}dot"));
            assert!(
                (xdot[i] - want).abs() < 1e-12,
                "{name}: {s}dot {} against FDC's {want}",
                xdot[i]
            );
        }
        checked += 1;
    }
    assert_eq!(checked, 3, "cr3520, cr4540, cr4580");
}

/// FDC's cruise trim cr4560.tri against the project's trim of the same condition (within
/// the 2e-6 rad of FDC's Nelder–Mead), and cr4560.lin (level 4, written by dasmat's own writer
/// at cr4560.tri, FDC's state order) read back as the linear model of that point: the same A
/// and B as linearizing about cr4560.tri, and modes within FDC's precision of the project's
/// own trim's.
#[test]
fn fdc_cruise_trim_and_linear_model_round_trip() {
    let dir = scratch_dir("mat_fdc_cruise");
    dasmat_ok(
        &dir,
        &[
            "trim",
            "--tas-m-s",
            "45",
            "--altitude-m",
            "1828.8",
            "--set",
            "n=1800",
            "--mat",
            "mine.tri",
            "--out",
            "mine.json",
        ],
    );
    let mine = json(&dir.join("mine.json"));
    let x = nums(&mine["states"]["values"]);
    let u = nums(&mine["inputs"]["values"]);
    // The FDC file, read by the project.
    dasmat_ok(
        &dir,
        &[
            "linearize",
            "--from",
            fdc("cr4560.tri").to_str().unwrap(),
            "--out",
            "fdc_point.json",
            "--outputs",
            "nz,alpha",
        ],
    );
    let at_fdc = json(&dir.join("fdc_point.json"));
    let xf = nums(&at_fdc["states"]["values"]);
    let uf = nums(&at_fdc["inputs"]["values"]);
    for i in [1, 2, 7] {
        assert!(
            (x[i] - xf[i]).abs() < 2e-6,
            "{}: {} against FDC's {}",
            STATES[i],
            x[i],
            xf[i]
        );
    }
    for i in 0..3 {
        assert!(
            (u[i] - uf[i]).abs() < 2e-6,
            "control {i}: {} against FDC's {}",
            u[i],
            uf[i]
        );
    }
    assert!((u[5] - uf[5]).abs() < 1e-4, "pz {} against FDC's {}", u[5], uf[5]);
    // The .tri dasmat wrote reads back to its own trim exactly.
    dasmat_ok(&dir, &["linearize", "--from", "mine.tri", "--out", "mine_lin.json"]);
    assert_eq!(nums(&json(&dir.join("mine_lin.json"))["states"]["values"]), x);

    // cr4560.lin, through a script's load_linear_model.
    std::fs::copy(fdc("cr4560.lin"), dir.join("cr4560.lin")).unwrap();
    std::fs::write(
        dir.join("lin.rhai"),
        "let l = load_linear_model(\"cr4560.lin\");\nwrite_json(\"read.json\", #{ a: l.a, b: l.b, c: l.c, states: l.states, inputs: l.inputs, outputs: l.outputs, modes: l.modes() });\n",
    )
    .unwrap();
    dasmat_ok(&dir, &["run", "lin.rhai", "--quiet", "--out", dir.to_str().unwrap()]);
    let read = json(&dir.join("read.json"));
    assert_eq!(flat_strings(&read["states"]), STATES);
    assert_eq!(flat_strings(&read["outputs"]), ["nz", "alpha"]);
    assert_eq!(
        flat_strings(&read["inputs"])[..6],
        ["deltae", "deltaa", "deltar", "deltaf", "n", "pz"]
    );
    for (m, k) in [("a", "A"), ("b", "B"), ("c", "C")] {
        let (got, want) = (flat_nums(&read[m]), flat_nums(&at_fdc[k]));
        assert_eq!(got.len(), want.len(), "{k}");
        for (g, w) in got.iter().zip(&want) {
            assert!((g - w).abs() <= 1e-12 * w.abs().max(1.0), "{k}: {g} against {w}");
        }
    }
    // Modes: FDC's point against the project's own trim, within FDC's trim precision.
    dasmat_ok(&dir, &["linearize", "--from", "mine.json", "--out", "mine_lin.json"]);
    let own = json(&dir.join("mine_lin.json"));
    let phugoid = |modes: &Value, wn: &str| {
        modes
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["kind"] == "phugoid")
            .map(|m| m[wn].as_f64().unwrap())
            .unwrap()
    };
    let (a, b) = (
        phugoid(&read["modes"], "wn"),
        phugoid(&own["modes"], "natural_frequency_rad_s"),
    );
    assert!((a - b).abs() < 1e-4 * b, "phugoid {a} against {b}");
}

/// scipy.io.loadmat reads every MAT-file dasmat writes, with the right names and values:
/// trim (levels 7, 6 and 4), linearize, run (one matrix per run, time first) and a script's
/// save_mat of several values.
#[test]
fn scipy_reads_what_dasmat_writes() {
    let Some(py) = python_with(&["scipy", "numpy"]) else {
        return;
    };
    let dir = scratch_dir("mat_scipy_reads");
    let trim = ["trim", "--tas-m-s", "45", "--set", "n=1800", "--out", "op.json"];
    for level in ["7", "6", "4"] {
        let file = format!("op{level}.mat");
        let mut args = trim.to_vec();
        args.extend(["--mat", &file, "--mat-level", level]);
        dasmat_ok(&dir, &args);
    }
    dasmat_ok(
        &dir,
        &[
            "linearize",
            "--from",
            "op.json",
            "--outputs",
            "nz,alpha,Vc",
            "--out",
            "lin.json",
            "--mat",
            "lin.mat",
        ],
    );
    std::fs::write(
        dir.join("run.rhai"),
        "let ac = aircraft(\"beaver\");\nlet op = ac.trim(#{ tas: 45.0, altitude: 1828.8 });\nlet sim = simulation(ac, op);\nsim.input(\"deltae\", block(1.0, 1.0, deg(2.0)));\nsim.record([\"theta\", \"nz\", \"deltae\"], 0.1);\nlet r = sim.run(3.0);\nr.write_csv(\"r1.csv\");\nlet sim2 = simulation(ac, op);\nsim2.record([\"V\"], 0.5);\nlet r2 = sim2.run(2.0);\nsave_mat(\"script.mat\", #{ cruise: op, step: r, k: 1.5, v: [1.0, 2.0], m: [[1.0, 2.0], [3.0, 4.0]], label: \"cruise\" });\nsave_mat(\"op_only.mat\", op, #{ level: 4 });\n",
    )
    .unwrap();
    dasmat_ok(
        &dir,
        &[
            "run",
            "run.rhai",
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
            "--mat",
            "runs.mat",
        ],
    );

    let code = format!(
        "{LOADMAT_JSON}\nprint(json.dumps({{f: load(f) for f in ['op7.mat', 'op6.mat', 'op4.mat', 'lin.mat', 'runs.mat', 'script.mat', 'op_only.mat']}}))"
    );
    let got = python(&py, &dir, &code);
    let op = json(&dir.join("op.json"));
    for f in ["op7.mat", "op6.mat", "op4.mat", "op_only.mat"] {
        let m = &got[f];
        assert_eq!(flat_strings(&m["state_names"]), STATES, "{f}");
        assert_eq!(
            flat_strings(&m["input_names"]),
            flat_strings(&op["inputs"]["names"]),
            "{f}"
        );
        assert_eq!(
            flat_strings(&m["input_units"]),
            flat_strings(&op["inputs"]["units"]),
            "{f}"
        );
        assert_eq!(flat_nums(&m["u0"]), nums(&op["inputs"]["values"]), "{f}");
        assert_eq!(flat_strings(&m["aircraft"]), ["beaver"], "{f}");
        if f != "op_only.mat" {
            assert_eq!(flat_nums(&m["x0"]), nums(&op["states"]["values"]), "{f}");
        }
    }
    let lin = json(&dir.join("lin.json"));
    let m = &got["lin.mat"];
    for k in ["A", "B", "C", "D"] {
        let want: Vec<Vec<f64>> = lin[k].as_array().unwrap().iter().map(nums).collect();
        let rows: Vec<Vec<f64>> = m[k].as_array().unwrap().iter().map(nums).collect();
        assert_eq!(rows, want, "{k}: scipy's rows are the JSON's rows");
    }
    assert_eq!(flat_strings(&m["output_names"]), ["nz", "alpha", "Vc"]);
    assert_eq!(flat_strings(&m["output_units"]), flat_strings(&lin["outputs"]["units"]));
    // Runs: run1 is the recorded CSV, time first.
    let runs = &got["runs.mat"];
    assert_eq!(flat_strings(&runs["run1_names"]), ["t", "theta", "nz", "deltae"]);
    assert_eq!(flat_strings(&runs["run1_units"])[0], "s");
    let csv = Csv::read(&dir.join("r1.csv"));
    let run1: Vec<Vec<f64>> = runs["run1"].as_array().unwrap().iter().map(nums).collect();
    assert_eq!(run1.len(), csv.rows.len());
    for (k, row) in run1.iter().enumerate() {
        for (c, name) in ["t", "theta", "nz", "deltae"].iter().enumerate() {
            assert_eq!(row[c], csv.num(k, name), "run1 row {k} {name}");
        }
    }
    assert_eq!(flat_strings(&runs["run2_names"]), ["t", "V"]);
    assert_eq!(runs["run2"].as_array().unwrap().len(), 5);
    // A script's save_mat: several values, prefixed.
    let s = &got["script.mat"];
    assert_eq!(flat_nums(&s["k"]), [1.5]);
    assert_eq!(flat_nums(&s["v"]), [1.0, 2.0]);
    assert_eq!(s["m"], serde_json::json!([[1.0, 2.0], [3.0, 4.0]]));
    assert_eq!(flat_strings(&s["label"]), ["cruise"]);
    assert_eq!(flat_strings(&s["cruise_state_names"]), STATES);
    assert_eq!(flat_strings(&s["step_names"]), ["t", "theta", "nz", "deltae"]);
    assert_eq!(s["step"], runs["run1"]);
}

/// dasmat reads what scipy.io.savemat writes: an operating point and a linear model in the
/// project's layout as a MATLAB user saves them (level 5 compressed and plain, level 4), and
/// any variables through a script's load_mat.
#[test]
fn dasmat_reads_what_scipy_writes() {
    let Some(py) = python_with(&["scipy", "numpy"]) else {
        return;
    };
    let dir = scratch_dir("mat_scipy_writes");
    dasmat_ok(
        &dir,
        &["trim", "--tas-m-s", "40", "--set", "n=1800", "--out", "op.json"],
    );
    dasmat_ok(&dir, &["linearize", "--from", "op.json", "--out", "lin.json"]);
    let code = r#"
import json
import numpy as np, scipy.io as sio
op = json.load(open("op.json")); lin = json.load(open("lin.json"))
cell = lambda names: np.array(names, dtype=object).reshape(-1, 1)
opv = {"x0": np.array(op["states"]["values"]).reshape(-1, 1), "state_names": cell(op["states"]["names"]),
       "state_units": cell(op["states"]["units"]), "u0": np.array(op["inputs"]["values"]).reshape(-1, 1),
       "input_names": cell(op["inputs"]["names"]), "input_units": cell(op["inputs"]["units"]), "aircraft": "beaver"}
sio.savemat("op_z.mat", opv, do_compression=True)
sio.savemat("op_5.mat", opv)
op4 = dict(opv); op4.update({k: np.array(op[g]["names" if k.endswith("names") else "units"]) for k, g in
    [("state_names", "states"), ("state_units", "states"), ("input_names", "inputs"), ("input_units", "inputs")]})
sio.savemat("op_4.mat", op4, format="4")
# As a MATLAB user writes one by hand: no units, names as a char matrix, row vectors.
sio.savemat("op_min.mat", {"x0": np.array(op["states"]["values"]), "state_names": np.array(op["states"]["names"]),
    "u0": np.array(op["inputs"]["values"]), "input_names": np.array(op["inputs"]["names"])})
linv = {"A": np.array(lin["A"]), "B": np.array(lin["B"]), "C": np.zeros((0, 12)), "D": np.zeros((0, 12)),
        "x0": np.array(lin["states"]["values"]), "state_names": cell(lin["states"]["names"]),
        "state_units": cell(lin["states"]["units"]), "u0": np.array(lin["inputs"]["values"]),
        "input_names": cell(lin["inputs"]["names"]), "input_units": cell(lin["inputs"]["units"]),
        "y0": np.zeros((0, 1)), "output_names": np.zeros((0, 1), dtype=object), "output_units": np.zeros((0, 1), dtype=object),
        "xdot0": np.array(lin["xdot0"])}
sio.savemat("lin_z.mat", linv, do_compression=True)
sio.savemat("vars.mat", {"k": 2.5, "v": np.array([1.0, 2.0, 3.0]), "m": np.array([[1.0, 2.0], [3.0, 4.0]]),
    "i": np.array([7], dtype=np.int16), "name": "Beaver", "names": cell(["V", "alpha"])}, do_compression=True)
print(json.dumps({"ok": True}))
"#;
    python(&py, &dir, code);
    let op = json(&dir.join("op.json"));
    for f in ["op_z.mat", "op_5.mat", "op_4.mat", "op_min.mat"] {
        dasmat_ok(&dir, &["linearize", "--from", f, "--out", "l.json"]);
        let l = json(&dir.join("l.json"));
        assert_eq!(l["states"]["values"], op["states"]["values"], "{f}");
        assert_eq!(
            nums(&l["inputs"]["values"])[..6],
            nums(&op["inputs"]["values"])[..],
            "{f}"
        );
        assert_eq!(l["states"]["units"], op["states"]["units"], "{f}");
    }
    let out = dasmat_ok(&dir, &["modes", "lin_z.mat"]);
    let lin = json(&dir.join("lin.json"));
    let phugoid = lin["modes"]
        .as_array()
        .unwrap()
        .iter()
        .find(|m| m["kind"] == "phugoid")
        .unwrap();
    let wn = format!("wn {:.4}", phugoid["natural_frequency_rad_s"].as_f64().unwrap());
    assert!(out.contains(&wn), "{wn} not in\n{out}");
    std::fs::write(
        dir.join("load.rhai"),
        "let m = load_mat(\"vars.mat\");\nwrite_json(\"vars.json\", m);\nlet ac = aircraft(\"beaver\");\nlet op = load_operating_point(ac, \"op_z.mat\");\nprint(op);\n",
    )
    .unwrap();
    let out = dasmat_ok(&dir, &["run", "load.rhai", "--quiet", "--out", dir.to_str().unwrap()]);
    assert!(
        out.contains("alpha = ") && out.contains(" rad (") && out.contains(" deg)"),
        "print(op) with units:\n{out}"
    );
    let v = json(&dir.join("vars.json"));
    assert_eq!(v["k"], 2.5);
    assert_eq!(flat_nums(&v["v"]), [1.0, 2.0, 3.0]);
    assert_eq!(v["m"], serde_json::json!([[1.0, 2.0], [3.0, 4.0]]));
    assert_eq!(v["i"], 7.0);
    assert_eq!(v["name"], "Beaver");
    assert_eq!(flat_strings(&v["names"]), ["V", "alpha"]);
}

/// Bad files and bad requests: clear errors naming the file and what is wrong, no panic.
#[test]
fn bad_mat_files_and_flags_are_refused_clearly() {
    let dir = scratch_dir("mat_bad");
    std::fs::write(
        dir.join("junk.mat"),
        b"this is not a MAT-file at all, just text. ".repeat(4),
    )
    .unwrap();
    let mut cut = std::fs::read(fdc("cr4560.lin")).unwrap();
    cut.truncate(cut.len() / 2);
    std::fs::write(dir.join("cut.lin"), &cut).unwrap();
    std::fs::write(dir.join("empty.tri"), b"").unwrap();
    std::fs::write(dir.join("none.rhai"), "print(1);\n").unwrap();
    std::fs::write(
        dir.join("streamed.rhai"),
        "let ac = aircraft(\"beaver\");\nlet sim = simulation(ac, ac.trim(#{ tas: 45.0, altitude: 1828.8 }));\nsim.record_to(\"s.csv\");\nsim.run(1.0);\n",
    )
    .unwrap();
    let out_dir = dir.to_str().unwrap().to_string();
    for (args, says) in [
        (vec!["linearize", "--from", "junk.mat"], "junk.mat"),
        (vec!["modes", "cut.lin"], "cut short"),
        (vec!["linearize", "--from", "empty.tri"], "no variable `xinco`"),
        (vec!["trim", "--tas-m-s", "45", "--mat", "x.txt"], "ending in .mat"),
        (
            vec!["trim", "--tas-m-s", "45", "--mat", "x.mat", "--mat-level", "3"],
            "--mat-level",
        ),
        (vec!["linearize", "--tas-m-s", "45", "--mat", "x.tri"], ".lin"),
        (
            vec!["modes", fdc("cr4540.tri").to_str().unwrap()],
            "is an operating point",
        ),
        (
            vec!["run", "none.rhai", "--out", &out_dir, "--mat", "r.mat"],
            "ran no simulation",
        ),
        (
            vec!["run", "streamed.rhai", "--out", &out_dir, "--mat", "r.mat"],
            "streamed its samples",
        ),
        (
            vec!["trim", "--tas-m-s", "45", "--sweep", "tas=40:50:5", "--mat", "s.mat"],
            "without --sweep",
        ),
        (
            vec!["linearize", "--from", fdc("cr4560.lin").to_str().unwrap()],
            "is a linear model",
        ),
    ] {
        let (ok, out, err) = run_dasmat(&dir, &args);
        assert!(!ok, "{args:?} should fail:\n{out}");
        assert!(err.contains(says), "{args:?}: expected `{says}` in:\n{err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    // Every prefix of a valid level-5 file is refused or read, never a panic.
    dasmat_ok(
        &dir,
        &["trim", "--tas-m-s", "45", "--mat", "ok.mat", "--mat-level", "6"],
    );
    let bytes = std::fs::read(dir.join("ok.mat")).unwrap();
    for n in (0..bytes.len()).step_by(97) {
        std::fs::write(dir.join("prefix.mat"), &bytes[..n]).unwrap();
        let (_, _, err) = run_dasmat(&dir, &["linearize", "--from", "prefix.mat"]);
        assert!(!err.contains("panicked"), "prefix {n}: {err}");
    }
}

/// CSV tables as MATLAB (`writetable`, on Windows: CRLF, a byte-order mark) and pandas write
/// them, quoted headers with units: `table_csv` reads them (the `csv` crate); a run's CSV
/// keeps its `name [unit]` header; a ragged or non-numeric table is refused with its line.
#[test]
fn csv_tables_as_matlab_and_pandas_write_them() {
    let dir = scratch_dir("mat_csv_tables");
    std::fs::write(
        dir.join("elevator.csv"),
        "\u{feff}\"t [s]\",\"deltae [rad]\",\"note, free text\"\r\n0,0,1\r\n1,0.01,2\r\n\r\n2,0.02,3\r\n",
    )
    .unwrap();
    std::fs::write(dir.join("ragged.csv"), "t,u\n0,1\n1\n").unwrap();
    std::fs::write(dir.join("text.csv"), "t,u\n0,1\n1,abc\n").unwrap();
    std::fs::write(
        dir.join("t.rhai"),
        "let s = table_csv(\"elevator.csv\", \"t\", \"deltae\");\nprint(`v=${s.value(1.5)}`);\nlet ac = aircraft(\"beaver\");\nlet sim = simulation(ac, ac.trim(#{ tas: 45.0, altitude: 1828.8 }));\nsim.input(\"deltae\", s);\nsim.record([\"theta\"], 0.5);\nsim.run(1.0).write_csv(\"run.csv\");\nif ARGS.len() > 0 { table_csv(ARGS[0], \"t\", \"u\"); }\n",
    )
    .unwrap();
    let out = dasmat_ok(&dir, &["run", "t.rhai", "--quiet", "--out", dir.to_str().unwrap()]);
    assert!(out.contains("v=0.015"), "{out}");
    let text = std::fs::read_to_string(dir.join("run.csv")).unwrap();
    assert_eq!(text.lines().next(), Some("t [s],theta [rad]"));
    for (file, says) in [
        ("ragged.csv", "ragged.csv: line 3: 1 fields, the header has 2"),
        ("text.csv", "text.csv:3: `abc` in column `u` is not a number"),
    ] {
        let (ok, _, err) = run_dasmat(
            &dir,
            &["run", "t.rhai", "--quiet", "--out", dir.to_str().unwrap(), "--", file],
        );
        assert!(!ok && err.contains(says), "{file}: expected `{says}` in {err}");
    }
}

/// The MATLAB user's example script (`scripts/matlab_export.rhai`): its MAT-files load in
/// scipy with the trims (the turn at exactly 30° bank), the linear model and the response,
/// time first.
#[test]
fn matlab_export_script() {
    let Some(py) = python_with(&["scipy", "numpy"]) else {
        return;
    };
    let dir = scratch_dir("mat_export_script");
    let script = repo_root().join("scripts/matlab_export.rhai");
    let out = dasmat_ok(
        &dir,
        &[
            "run",
            script.to_str().unwrap(),
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
        ],
    );
    assert!(out.contains("phugoid: wn 0.265") && out.contains("0.264"), "{out}");
    let code = format!("{LOADMAT_JSON}\nprint(json.dumps({{f: load(f) for f in ['beaver.mat', 'cr4560_point.mat']}}))");
    let got = python(&py, &dir, &code);
    let b = &got["beaver.mat"];
    assert_eq!(flat_strings(&b["turn_state_names"]), STATES);
    let phi = flat_nums(&b["turn_x0"])[8];
    assert!((phi.to_degrees() - 30.0).abs() < 1e-9, "bank {}", phi.to_degrees());
    assert_eq!(b["cruise_lin_A"].as_array().unwrap().len(), 12);
    assert_eq!(flat_strings(&b["cruise_lin_output_names"]), ["nz", "alpha", "Vc"]);
    assert_eq!(flat_strings(&b["step_names"])[..3], ["t", "deltae", "theta"]);
    let step: Vec<Vec<f64>> = b["step"].as_array().unwrap().iter().map(nums).collect();
    assert_eq!(step.len(), 1001);
    assert!((step[1000][0] - 20.0).abs() < 1e-9, "time first");
    assert_eq!(flat_nums(&got["cr4560_point.mat"]["x0"]), flat_nums(&b["cruise_x0"]));
}

//! Script errors name the file, line and column and what was wrong, suggest the nearest name,
//! and the sandbox holds: no file access outside the API's folders, no imports, bounded work.

use dasmat_tests::{run_dasmat, scratch_dir};

/// Runs `source` as `name.rhai` in a fresh folder; returns (success, stderr).
fn run_source(name: &str, source: &str, extra: &[&str]) -> (bool, String) {
    let dir = scratch_dir(&format!("script_error_{name}"));
    let path = dir.join(format!("{name}.rhai"));
    std::fs::write(&path, source).unwrap();
    let mut args = vec!["run", path.to_str().unwrap(), "--quiet"];
    args.extend_from_slice(extra);
    let (ok, _, err) = run_dasmat(&dir, &args);
    (ok, err)
}

const TRIM: &str = "let ac = aircraft(\"beaver\");\nlet t = ac.trim(#{ tas: 45.0, altitude: 1828.8 });\n";

#[test]
fn errors_name_file_line_column_and_suggest() {
    let batch = |setup: &str| {
        format!("{TRIM}let s = simulation(ac, t);\n{setup}\nlet b = batch(s);\nb.sweep(\"x0.theta\", [0.1, 0.2]);\nb.metric(\"max\", \"H\");\nb.run(10.0);\n")
    };
    let cases: [(&str, String, &str); 12] = [
        (
            "batch_link",
            batch("s.link(#{ peer: \"127.0.0.1:9\" });"),
            "batch: a flight computer on a link flies one run at a time",
        ),
        (
            "batch_mavlink",
            batch("s.mavlink(#{ peer: \"127.0.0.1:9\" });"),
            "batch: a flight computer on a link flies one run at a time",
        ),
        (
            "batch_flightgear",
            batch("s.flightgear(#{ realtime: false });"),
            "batch: FlightGear shows one run at a time",
        ),
        (
            "unknown_signal",
            format!("{TRIM}let s = simulation(ac, t);\ns.record([\"alpa\"]);\n"),
            "unknown_signal.rhai:4:3: cannot record `alpa` (did you mean `alpha`?)",
        ),
        (
            "unknown_aircraft",
            "let ac = aircraft(\"bever\");\n".into(),
            "unknown_aircraft.rhai:1:10: unknown aircraft `bever` (did you mean `beaver`?)",
        ),
        (
            "unknown_key",
            "let ac = aircraft(\"beaver\");\nac.trim(#{ tas: 45.0, altitud: 1828.8 });\n".into(),
            "unknown_key.rhai:2:4: trim: unknown key `altitud` (did you mean `altitude`?)",
        ),
        (
            "wrong_type",
            "let s = step(1.0, \"x\");\n".into(),
            "wrong_type.rhai:1:9: step: amplitude must be a number, got string",
        ),
        (
            "unknown_function",
            "let s = stepp(1.0, 2.0);\n".into(),
            "(did you mean `step`?)",
        ),
        (
            "unknown_control",
            format!("{TRIM}let s = simulation(ac, t);\ns.input(\"elevator\", step(1.0, 0.1));\n"),
            "unknown control `elevator`",
        ),
        (
            "out_of_range",
            "let s = block(1.0, -2.0, 0.1);\n".into(),
            "out_of_range.rhai:1:9: a signal duration, width or period must be positive",
        ),
        ("syntax", "let x = 1 +;\n".into(), "syntax.rhai:1:12:"),
        (
            "bad_trim",
            "let ac = aircraft(\"beaver\");\nac.trim(#{ tas: 20.0, altitude: 1828.8 });\n".into(),
            "outside the aircraft's data envelope",
        ),
    ];
    for (name, src, want) in cases {
        let (ok, err) = run_source(name, &src, &[]);
        assert!(!ok, "{name} should fail");
        assert!(err.contains(want), "{name}: expected `{want}` in:\n{err}");
        assert!(!err.contains("panicked"), "{name}: {err}");
    }
}

#[test]
fn the_sandbox_holds() {
    let cases: [(&str, &str, &str); 5] = [
        (
            "absolute_path",
            "write_csv(\"/tmp/dasmat-escape.csv\", #{ a: [1.0] });\n",
            "relative paths",
        ),
        (
            "parent_path",
            "write_csv(\"../escape.csv\", #{ a: [1.0] });\n",
            "without `..`",
        ),
        (
            "read_outside",
            "let s = table_csv(\"/etc/passwd\", \"a\", \"b\");\n",
            "relative paths",
        ),
        ("import", "import \"other\" as o;\n", "Module not found"),
        ("endless_loop", "let x = 0;\nloop { x += 1; }\n", "operation budget"),
    ];
    for (name, src, want) in cases {
        let (ok, err) = run_source(name, src, &["--max-operations", "100000"]);
        assert!(!ok, "{name} should fail");
        assert!(err.contains(want), "{name}: expected `{want}` in:\n{err}");
    }
    assert!(!std::path::Path::new("/tmp/dasmat-escape.csv").exists());
    // Huge arrays are refused too.
    let (ok, err) = run_source("huge", "let a = [];\na.pad(20000000, 0);\n", &[]);
    assert!(!ok && err.contains("Size of array"), "{err}");
    let (ok, err) = run_source("huge_string", "let s = \"\";\ns.pad(4000000000, 'x');\n", &[]);
    assert!(!ok && err.contains("Length of string"), "{err}");
}

/// A push costs the same at any length of the array (issue 30, item 15: each push walked the
/// whole array, so 160,000 pushes took 22 s and the operation budget did not bound it). 16×
/// the pushes take about 16× the time when a push is constant, 256× when it grows with the
/// array: the test allows 64×. Each figure is the fastest of three runs.
#[test]
fn pushing_onto_an_array_is_linear() {
    let timed = |n: usize| {
        let src = format!("let a = [];\nfor i in 0..{n} {{ a.push(i); }}\nlet s = \"\";\nfor i in 0..{n} {{ s += \"x\"; }}\nprint(a.len() + s.len());\n");
        (0..3)
            .map(|_| {
                let t = std::time::Instant::now();
                let (ok, err) = run_source(&format!("push_{n}"), &src, &[]);
                assert!(ok, "{err}");
                t.elapsed().as_secs_f64()
            })
            .fold(f64::INFINITY, f64::min)
    };
    let (small, large) = (timed(25_000), timed(400_000));
    println!(
        "25,000 pushes {small:.3} s, 400,000 pushes {large:.3} s: ratio {:.1}",
        large / small
    );
    assert!(large < 64.0 * small, "25,000 pushes {small:.3} s, 400,000 {large:.3} s");
}

#[test]
fn a_script_writes_where_it_is_told() {
    let dir = scratch_dir("script_out_dir");
    let path = dir.join("w.rhai");
    std::fs::write(
        &path,
        "write_csv(\"sub/x.csv\", #{ a: [1.0, 2.0] });\nprint(out_dir());\n",
    )
    .unwrap();
    let out = dir.join("custom");
    let (ok, stdout, err) = run_dasmat(&dir, &["run", path.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert_eq!(std::fs::read_to_string(out.join("sub/x.csv")).unwrap(), "a\n1.0\n2.0\n");
    assert!(stdout.contains("custom"));
    // Default: out/<script name>/ next to the script.
    let (ok, _, err) = run_dasmat(&dir, &["run", path.to_str().unwrap()]);
    assert!(ok, "{err}");
    assert!(dir.join("out/w/sub/x.csv").is_file());
}

#[cfg(unix)]
#[test]
fn scripts_do_not_read_or_write_through_symbolic_links() {
    use std::os::unix::fs::symlink;
    let dir = scratch_dir("script_symlinks");
    let out = dir.join("out");
    let outside = dir.join("outside");
    std::fs::create_dir_all(&out).unwrap();
    std::fs::create_dir_all(&outside).unwrap();
    let victim = outside.join("victim.csv");
    std::fs::write(&victim, "precious\n").unwrap();
    // A link in the script's folder to a system file, one in the output folder to a file
    // outside, and a linked folder.
    symlink("/etc/passwd", dir.join("passwd.csv")).unwrap();
    symlink(&victim, out.join("result.csv")).unwrap();
    symlink(&outside, out.join("sub")).unwrap();
    let run = |name: &str, body: &str| -> (bool, String) {
        let path = dir.join(format!("{name}.rhai"));
        std::fs::write(&path, format!("{TRIM}{body}")).unwrap();
        let (ok, _, err) = run_dasmat(
            &dir,
            &["run", path.to_str().unwrap(), "--quiet", "--out", out.to_str().unwrap()],
        );
        (ok, err)
    };
    let (ok, err) = run("read", "let s = table_csv(\"passwd.csv\", \"t\", \"u\");\n");
    assert!(!ok && err.contains("symbolic link"), "{err}");
    assert!(!err.contains("root:"), "a line of the linked file came back: {err}");
    let sim = "let s = simulation(ac, t);\nlet r = s.run(1.0);\n";
    let (ok, err) = run("write", &format!("{sim}r.write_csv(\"result.csv\");\n"));
    assert!(!ok && err.contains("symbolic link"), "{err}");
    let (ok, err) = run("write_in_linked_folder", &format!("{sim}r.write_csv(\"sub/x.csv\");\n"));
    assert!(!ok && err.contains("symbolic link"), "{err}");
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious\n");
    assert!(!outside.join("x.csv").exists());
}

#[test]
fn a_script_is_held_to_a_total_memory_budget() {
    // Ten arrays of 4 M elements (about 64 MB each) are each within the per-value limit; all
    // together they pass a 200 MB budget, and the run stops with a clear error.
    let body: String = (0..10)
        .map(|i| format!("let a{i} = []; a{i}.pad(4000000, 0.0);\n"))
        .collect();
    let (ok, err) = run_source("memory_budget", &body, &["--max-memory-mb", "200"]);
    assert!(!ok, "the budget was not enforced");
    assert!(
        err.contains("over its memory budget of 200 MB") && err.contains("--max-memory-mb"),
        "{err}"
    );
    // Within a larger budget the same script runs.
    let (ok, err) = run_source("memory_budget_raised", &body, &["--max-memory-mb", "2000"]);
    assert!(ok, "{err}");
    let (ok, err) = run_source("memory_budget_zero", "print(1);\n", &["--max-memory-mb", "0"]);
    assert!(!ok && err.contains("--max-memory-mb 0"), "{err}");
}

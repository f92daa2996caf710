//! Files and data safety (issue 11, items 8–12 and 14): atomic writes and streamed results
//! that a `kill -9` cannot tear, sharded batches that carry and check their identity, derived
//! data recomputed from its source, a closed stdout that costs no file, honest counts of the
//! files written, and impossible runs refused before any work. Real processes, real files.

use dasmat_tests::hil::{short_linked_flight, start_sil};
use dasmat_tests::{dasmat_bin, run_dasmat, scratch_dir, Csv};
use std::io::{BufRead, BufReader};
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn script(dir: &Path, name: &str, text: &str) -> PathBuf {
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

fn run_script(dir: &Path, script: &Path, args: &[&str]) -> (bool, String, String) {
    let mut a = vec![
        "run",
        script.to_str().unwrap(),
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
        "--",
    ];
    a.extend(args);
    run_dasmat(dir, &a)
}

// ---- item 11: `| head -1` must neither kill the command nor cost its files ----------------

/// Runs `dasmat ARGS` with stdout piped, reads one line and closes the pipe, like `| head -1`.
fn head_1(dir: &Path, args: &[&str]) -> std::process::ExitStatus {
    let mut child = Command::new(dasmat_bin())
        .current_dir(dir)
        .args(args)
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let mut line = String::new();
    BufReader::new(child.stdout.take().unwrap())
        .read_line(&mut line)
        .unwrap();
    // The reader is dropped here: the pipe is closed after one line.
    child.wait().unwrap()
}

#[test]
fn a_closed_stdout_costs_no_file_and_is_a_normal_end() {
    let dir = scratch_dir("file_safety_head");
    for i in 0..20 {
        let f = format!("cruise{i}.json");
        let st = head_1(
            &dir,
            &["trim", "--tas-m-s", "45", "--altitude-m", "1828.8", "--out", &f],
        );
        assert!(st.success(), "trim | head -1, try {i}: {st:?}");
        let op: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join(&f)).unwrap()).unwrap();
        assert_eq!(op["format"], "dasmat-operating-point");
    }
    for i in 0..20 {
        let (f, csv) = (format!("lin{i}.json"), format!("csv{i}"));
        let st = head_1(
            &dir,
            &[
                "linearize",
                "--from",
                "cruise0.json",
                "--out",
                &f,
                "--csv-dir",
                &csv,
                "--decoupled",
            ],
        );
        assert!(st.success(), "linearize | head -1, try {i}: {st:?}");
        let lin: serde_json::Value = serde_json::from_str(&std::fs::read_to_string(dir.join(&f)).unwrap()).unwrap();
        assert_eq!(lin["A"].as_array().unwrap().len(), 12);
        for m in ["A", "B", "C", "D", "A_long", "B_long", "A_lat", "B_lat"] {
            assert!(dir.join(&csv).join(format!("{m}.csv")).is_file(), "{csv}/{m}.csv");
        }
    }
    // A sweep to stdout, a script's print, `dasmat signals` and `modes`: the same.
    for args in [
        vec!["trim", "--tas-m-s", "45", "--sweep", "tas=35:55:1"],
        vec!["signals"],
        vec!["modes", "lin0.json"],
    ] {
        let st = head_1(&dir, &args);
        assert!(st.success(), "{args:?} | head -1: {st:?}");
    }
    let s = script(
        &dir,
        "chatty.rhai",
        "for i in 0..20000 { print(`line ${i}`); }\nwrite_json(\"after.json\", #{ done: true });\n",
    );
    let st = head_1(&dir, &["run", s.to_str().unwrap(), "--out", dir.to_str().unwrap()]);
    assert!(st.success(), "run | head -1: {st:?}");
    assert!(dir.join("after.json").is_file(), "the script went on to its end");
}

// ---- item 12: only successful writes are counted; a failed one names its file --------------

#[test]
fn only_successful_writes_are_counted_and_a_failed_one_names_its_file() {
    let dir = scratch_dir("file_safety_count");
    // A regular file where a folder would have to be: writes below it fail.
    std::fs::write(dir.join("blocker"), "not a folder").unwrap();
    let s = script(
        &dir,
        "count.rhai",
        r#"let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8 });
let sim = simulation(ac, trim);
sim.record(["V", "H"]);
let r = sim.run(1.0);
write_json("ok.json", #{ a: 1 });
try { r.write_csv("blocker/results.csv"); } catch (e) { print(`failed: ${e}`); }
try { plot(r, #{ file: "blocker/plot.png", panels: [["V"]] }); } catch (e) { print(`failed: ${e}`); }
try { write_csv("blocker/table.csv", #{ x: [1.0] }); } catch (e) { print(`failed: ${e}`); }
try { trim.save("blocker/op.json"); } catch (e) { print(`failed: ${e}`); }
"#,
    );
    let (ok, out, err) = run_script(&dir, &s, &[]);
    assert!(ok, "{err}");
    assert!(err.contains("wrote 1 file(s)"), "{err}");
    for f in ["results.csv", "plot.png", "table.csv", "op.json"] {
        assert!(
            out.lines()
                .any(|l| l.starts_with("failed") && l.contains(&format!("blocker/{f}"))),
            "the error names blocker/{f}:\n{out}"
        );
    }
    // A script that fails after a write still says what it wrote, and only that.
    let s = script(
        &dir,
        "fails.rhai",
        "write_json(\"one.json\", #{ a: 1 });\nwrite_json(\"blocker/two.json\", #{ a: 2 });\n",
    );
    let (ok, _, err) = run_script(&dir, &s, &[]);
    assert!(!ok && err.contains("blocker/two.json"), "{err}");
    assert!(err.contains("wrote 1 file(s)"), "{err}");
}

// ---- item 10: derived data is recomputed from its source ----------------------------------

#[test]
fn modes_and_derivatives_are_recomputed_from_the_file_source() {
    let dir = scratch_dir("file_safety_derived");
    let (ok, _, err) = run_dasmat(
        &dir,
        &["trim", "--tas-m-s", "45", "--altitude-m", "1828.8", "--out", "op.json"],
    );
    assert!(ok, "{err}");
    let (ok, _, err) = run_dasmat(&dir, &["linearize", "--from", "op.json", "--out", "lin.json"]);
    assert!(ok, "{err}");
    // A with an eigenvalue of +50: V decoupled from the rest, its own rate +50 1/s.
    let mut lin: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("lin.json")).unwrap()).unwrap();
    let n = lin["A"].as_array().unwrap().len();
    for k in 0..n {
        lin["A"][0][k] = 0.0.into();
        lin["A"][k][0] = 0.0.into();
    }
    lin["A"][0][0] = 50.0.into();
    std::fs::write(dir.join("edited.json"), serde_json::to_string_pretty(&lin).unwrap()).unwrap();
    // The op point with theta raised by 0.2 rad: no longer trimmed.
    let mut op: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("op.json")).unwrap()).unwrap();
    let theta = op["states"]["values"][7].as_f64().unwrap();
    op["states"]["values"][7] = (theta + 0.2).into();
    std::fs::write(dir.join("op_edited.json"), serde_json::to_string_pretty(&op).unwrap()).unwrap();
    let s = script(
        &dir,
        "derived.rhai",
        r#"let ac = aircraft("beaver");
let worst = -1e9;
for m in load_linear_model("edited.json").modes() { if m.re > worst { worst = m.re; } }
print(`largest real part ${worst}`);
let good = -1e9;
for m in load_linear_model("lin.json").modes() { if m.re > good { good = m.re; } }
print(`original largest real part ${good}`);
print(`residual ${load_operating_point(ac, "op.json").residual}`);
print(`edited residual ${load_operating_point(ac, "op_edited.json").residual}`);
"#,
    );
    let (ok, out, err) = run_script(&dir, &s, &[]);
    assert!(ok, "{err}");
    let value = |key: &str| -> f64 {
        out.lines()
            .find_map(|l| l.strip_prefix(key))
            .unwrap_or_else(|| panic!("{key} in {out}"))
            .trim()
            .parse()
            .unwrap()
    };
    assert!((value("largest real part ") - 50.0).abs() < 1e-6, "{out}");
    assert!(value("original largest real part ") < 1.0, "{out}");
    assert!(value("residual ") < 1e-6, "{out}");
    assert!(value("edited residual ") > 1e-3, "{out}");
    let (ok, out, err) = run_dasmat(&dir, &["modes", "edited.json"]);
    assert!(ok && out.contains("50.00000"), "{out}{err}");
}

// ---- item 9: shards carry the batch identity, merge checks all of it ------------------------

const BATCH: &str = r#"let runs = parse_int(ARGS[0]);
let seed = parse_int(ARGS[1]);
let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8 });
let sim = simulation(ac, trim);
sim.integrator("rk4", 0.05);
sim.record(["phi", "H"], 0.5);
let b = batch(sim);
b.monte_carlo(runs, seed);
b.vary("x0.phi", "normal", 0.0, deg(5.0));
b.metric("max_abs", "phi");
b.metric("min", "H");
b.run(10.0).write_csv("mc.csv");
"#;

fn crc_line(body: &str) -> String {
    let rows = body.lines().skip(2).count();
    format!(
        "# end rows={rows} crc32c={:08x}\n",
        dasmat_core::link::crc32c(body.as_bytes())
    )
}

/// The table without its end line, and with a fresh one (a forged, self-consistent file).
fn reseal(text: &str) -> String {
    let body_end = text[..text.len() - 1].rfind('\n').unwrap() + 1;
    let body = &text[..body_end];
    format!("{body}{}", crc_line(body))
}

fn merge(dir: &Path, files: &[PathBuf]) -> (bool, String, String) {
    let out = dir.join("merged.csv");
    let _ = std::fs::remove_file(&out);
    let mut a: Vec<String> = vec!["merge".into()];
    a.extend(files.iter().map(|f| f.display().to_string()));
    a.extend(["--out".into(), out.display().to_string()]);
    let refs: Vec<&str> = a.iter().map(String::as_str).collect();
    let r = run_dasmat(dir, &refs);
    if !r.0 {
        assert!(!out.exists(), "a refused merge writes nothing");
    }
    r
}

#[test]
fn merge_checks_the_batch_identity_and_every_job() {
    let root = scratch_dir("file_safety_merge");
    let s = script(&root, "mc.rhai", BATCH);
    let shard = |k: usize, n: usize, runs: &str, seed: &str, tag: &str| -> PathBuf {
        let d = root.join(format!("{tag}{k}"));
        std::fs::create_dir_all(&d).unwrap();
        let sh = format!("{k}/{n}");
        let (ok, _, err) = run_dasmat(
            &d,
            &[
                "run",
                s.to_str().unwrap(),
                "--quiet",
                "--out",
                d.to_str().unwrap(),
                "--shard",
                &sh,
                "--",
                runs,
                seed,
            ],
        );
        assert!(ok, "{err}");
        d.join(format!("mc.shard-{k}-of-{n}.csv"))
    };
    let whole = {
        let d = root.join("whole");
        std::fs::create_dir_all(&d).unwrap();
        let (ok, _, err) = run_script(&d, &s, &["10", "7"]);
        assert!(ok, "{err}");
        std::fs::read_to_string(d.join("mc.csv")).unwrap()
    };
    let files: Vec<PathBuf> = (1..=3).map(|k| shard(k, 3, "10", "7", "a")).collect();
    let first = std::fs::read_to_string(&files[0]).unwrap();
    assert!(first.starts_with("# dasmat-batch-shard 1 script="), "{first}");
    assert!(first.contains(" seed=7 jobs=10 shard=1/3\n"), "{first}");
    assert!(
        first.lines().last().unwrap().starts_with("# end rows=4 crc32c="),
        "{first}"
    );
    let (ok, out, err) = merge(&root, &files);
    assert!(ok && out.contains("10 jobs"), "{err}");
    assert_eq!(
        std::fs::read_to_string(root.join("merged.csv")).unwrap(),
        whole,
        "merged = unsharded"
    );

    let refuse = |files: &[PathBuf], names: &Path, wants: &[&str]| {
        let (ok, out, err) = merge(&root, files);
        assert!(!ok, "merged: {out}");
        assert!(
            err.contains(&names.display().to_string()),
            "names {}: {err}",
            names.display()
        );
        for w in wants {
            assert!(err.contains(w), "`{w}` in: {err}");
        }
    };
    let forged = |name: &str, text: &str| -> PathBuf {
        let d = root.join("forged");
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join(name);
        std::fs::write(&p, text).unwrap();
        p
    };
    // A shard from another seed.
    let other_seed = shard(2, 3, "10", "8", "seed");
    refuse(
        &[files[0].clone(), other_seed.clone(), files[2].clone()],
        &other_seed,
        &["seed is 8"],
    );
    // A shard of a batch with another job count (the script's ARGS too).
    let other_jobs = shard(3, 3, "9", "7", "jobs");
    refuse(
        &[files[0].clone(), files[1].clone(), other_jobs.clone()],
        &other_jobs,
        &["job count"],
    );
    // The last job missing (row removed, end line forged to match).
    let t3 = std::fs::read_to_string(&files[2]).unwrap();
    let lines: Vec<&str> = t3.lines().collect();
    let body = lines[..lines.len() - 2].join("\n") + "\n";
    let dropped = forged("mc.shard-3-of-3.csv", &reseal(&format!("{body}# end\n")));
    refuse(
        &[files[0].clone(), files[1].clone(), dropped.clone()],
        &dropped,
        &["job 8 is missing"],
    );
    // The same removal without forging: the checksum says so.
    let unsealed = format!("{body}{}", lines[lines.len() - 1]) + "\n";
    let bad = forged("mc.shard-3-of-3.csv", &unsealed);
    refuse(&[files[0].clone(), files[1].clone(), bad.clone()], &bad, &["checksum"]);
    // The last row cut mid-number (the end line gone with it), and cut with the end line kept.
    let cut = forged(
        "mc.shard-3-of-3.csv",
        &t3[..t3.len() - t3.lines().last().unwrap().len() - 12],
    );
    refuse(
        &[files[0].clone(), files[1].clone(), cut.clone()],
        &cut,
        &["no end line"],
    );
    let end = lines[lines.len() - 1];
    let cut_row = &body[..body.len() - 10];
    let cut2 = forged("mc.shard-3-of-3.csv", &format!("{cut_row}\n{end}\n"));
    refuse(
        &[files[0].clone(), files[1].clone(), cut2.clone()],
        &cut2,
        &["checksum"],
    );
    // A job placed in the wrong shard: job 1 (shard 2's) moved into shard 1, both forged.
    let t1 = std::fs::read_to_string(&files[0]).unwrap();
    let t2 = std::fs::read_to_string(&files[1]).unwrap();
    let row1 = t2.lines().find(|l| l.starts_with("1,")).unwrap();
    let mut l1: Vec<&str> = t1.lines().collect();
    l1.insert(3, row1);
    let moved = forged("mc.shard-1-of-3.csv", &reseal(&(l1.join("\n") + "\n")));
    refuse(
        &[moved.clone(), files[1].clone(), files[2].clone()],
        &moved,
        &["job 1 belongs to shard 2"],
    );
    // A shard renamed to another shard's name.
    let renamed = forged("mc.shard-2-of-3.csv", &t1);
    refuse(
        &[files[0].clone(), renamed.clone(), files[2].clone()],
        &renamed,
        &["file name says shard 2"],
    );
    // A table without identity (an unsharded table renamed, or an older dasmat's shard).
    let plain = forged("mc.shard-1-of-3.csv", &whole);
    refuse(
        &[plain.clone(), files[1].clone(), files[2].clone()],
        &plain,
        &["no batch identity"],
    );
    // A shard given twice, one missing.
    let (ok, _, err) = merge(&root, &[files[0].clone(), files[0].clone(), files[2].clone()]);
    assert!(!ok && err.contains("shard 1 of 3 is given twice"), "{err}");
    let (ok, _, err) = merge(&root, &[files[0].clone(), files[2].clone()]);
    assert!(!ok && err.contains("shard 2 of 3 is missing"), "{err}");
}

// ---- item 8: atomic writes, streamed results, kill -9 ---------------------------------------

const LONG: &str = r#"let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8 });
let sim = simulation(ac, trim);
sim.integrator("rk4", 0.01);
sim.record(["V", "alpha", "H"]);
sim.record_to("long.csv");
let r = sim.run(parse_float(ARGS[0]));
print(`last H ${r.last("H")}`);
"#;

/// Starts `script` (LONG) for 10⁵ s simulated, streaming, and waits until its partial file
/// holds `bytes`; returns the process, the partial file and when it started.
fn start_long_stream(dir: &Path, script: &Path, bytes: u64) -> (std::process::Child, PathBuf, Instant) {
    let child = Command::new(dasmat_bin())
        .current_dir(dir)
        .args([
            "run",
            script.to_str().unwrap(),
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
            "--",
            "100000",
        ])
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .spawn()
        .unwrap();
    let partial = dir.join("long.csv.partial");
    let t0 = Instant::now();
    while std::fs::metadata(&partial).map(|m| m.len()).unwrap_or(0) < bytes {
        assert!(t0.elapsed() < Duration::from_secs(60), "no streamed rows after 60 s");
        std::thread::sleep(Duration::from_millis(50));
    }
    (child, partial, t0)
}

fn rss_kib(pid: u32) -> u64 {
    std::fs::read_to_string(format!("/proc/{pid}/status"))
        .ok()
        .and_then(|s| {
            s.lines()
                .find_map(|l| l.strip_prefix("VmRSS:"))
                .and_then(|v| v.trim().trim_end_matches("kB").trim().parse().ok())
        })
        .unwrap_or(0)
}

#[test]
fn a_killed_run_leaves_the_previous_results_whole_and_its_own_readable_and_marked() {
    let dir = scratch_dir("file_safety_kill");
    let s = script(&dir, "long.rhai", LONG);
    // A complete run: the file is whole, in place, no partial left; the results keep no samples.
    let (ok, out, err) = run_script(&dir, &s, &["20"]);
    assert!(ok && out.contains("last H"), "{out}{err}");
    let previous = std::fs::read(dir.join("long.csv")).unwrap();
    let csv = Csv::read(&dir.join("long.csv"));
    assert_eq!(csv.rows.len(), 2001);
    assert!(!dir.join("long.csv.partial").exists());
    assert!(err.contains("wrote 1 file(s)"), "{err}");
    let s2 = script(
        &dir,
        "get.rhai",
        &LONG
            .replace("print(`last H ${r.last(\"H\")}`);", "r.get(\"H\");")
            .replace("long.csv", "short.csv"),
    );
    let (ok, _, err) = run_script(&dir, &s2, &["1"]);
    assert!(!ok && err.contains("streamed its samples to"), "{err}");

    // A long run (10⁵ s simulated), killed with SIGKILL while it streams.
    let (mut child, partial, t0) = start_long_stream(&dir, &s, 200_000);
    // Memory does not grow with simulated time: the same after twice as many rows.
    let rss1 = rss_kib(child.id());
    let len1 = std::fs::metadata(&partial).unwrap().len();
    while std::fs::metadata(&partial).unwrap().len() < 3 * len1 {
        assert!(t0.elapsed() < Duration::from_secs(120), "the run stopped streaming");
        std::thread::sleep(Duration::from_millis(50));
    }
    let rss2 = rss_kib(child.id());
    assert!(rss2 < rss1 + 2048, "memory grew from {rss1} to {rss2} KiB");
    // SIGKILL: nothing the process can do about it.
    let st = Command::new("kill")
        .args(["-9", &child.id().to_string()])
        .status()
        .unwrap();
    assert!(st.success());
    let _ = child.wait();
    assert!(
        std::fs::read(dir.join("long.csv")).unwrap() == previous,
        "the previous results are whole"
    );
    let text = std::fs::read_to_string(&partial).unwrap();
    let whole_rows = match text.ends_with('\n') {
        true => &text[..],
        // A row cut by the kill in the middle of a write: the rows before it are whole.
        false => &text[..text.rfind('\n').unwrap() + 1],
    };
    let mut lines = whole_rows.lines();
    assert_eq!(lines.next().unwrap(), "t [s],V [m/s],alpha [rad],H [m]");
    let mut n = 0;
    for (k, l) in lines.enumerate() {
        let f: Vec<f64> = l.split(',').map(|x| x.parse().unwrap()).collect();
        assert_eq!(f.len(), 4, "row {k}: {l}");
        assert!((f[0] - k as f64 * 0.01).abs() < 1e-9, "row {k}: {l}");
        n += 1;
    }
    assert!(n > 5000, "{n} rows");
    // The next complete run replaces the file and the partial one.
    let (ok, _, err) = run_script(&dir, &s, &["20"]);
    assert!(ok, "{err}");
    assert!(std::fs::read(dir.join("long.csv")).unwrap() == previous);
    assert!(!partial.exists(), "a complete run leaves no partial file");
    let leftovers: Vec<_> = std::fs::read_dir(&dir)
        .unwrap()
        .filter_map(|e| e.ok())
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains(".tmp"))
        .collect();
    assert!(leftovers.is_empty(), "{leftovers:?}");
}

// ---- issue 30, items 6, 8, 9 and 16: streamed files, links beside the target, special files --

/// Two runs streaming to one file (issue 30, item 8): the second is refused at its start with
/// what is going on, the first goes on alone, and its file holds its rows only. A link planted
/// as the partial file (item 6) is refused and the file it points to left as it was.
#[cfg(unix)]
#[test]
fn two_runs_never_stream_into_one_file_and_a_planted_link_is_refused() {
    let dir = scratch_dir("file_safety_concurrent");
    let s = script(&dir, "long.rhai", LONG);
    let (mut first, partial, _) = start_long_stream(&dir, &s, 100_000);
    let (ok, _, err) = run_script(&dir, &s, &["20"]);
    let _ = first.kill();
    let _ = first.wait();
    assert!(!ok, "a second run streamed into the first one's file");
    assert!(
        err.contains("another run is streaming into") && err.contains("long.csv.partial"),
        "{err}"
    );
    assert!(!dir.join("long.csv").exists(), "the second run put a file in place");
    // The first run's rows are all its own: time rises by one step a row.
    let text = std::fs::read_to_string(&partial).unwrap();
    let whole = &text[..text.rfind('\n').unwrap()];
    for (k, l) in whole.lines().skip(1).enumerate() {
        let t: f64 = l.split(',').next().unwrap().parse().unwrap();
        assert!((t - k as f64 * 0.01).abs() < 1e-9, "row {k}: {l}");
    }
    // A killed run's partial file is taken over by the next run.
    let (ok, _, err) = run_script(&dir, &s, &["1"]);
    assert!(ok, "{err}");
    assert_eq!(Csv::read(&dir.join("long.csv")).rows.len(), 101);
    // A link as the partial file: refused, its target untouched.
    let victim = dir.join("victim.txt");
    std::fs::write(&victim, "precious\n").unwrap();
    std::os::unix::fs::symlink(&victim, &partial).unwrap();
    let (ok, _, err) = run_script(&dir, &s, &["1"]);
    assert!(!ok && err.contains("symbolic link"), "{err}");
    assert_eq!(std::fs::read_to_string(&victim).unwrap(), "precious\n");
}

/// `--out` onto a FIFO or a character device (issue 30, item 9): written into as it is, never
/// replaced by a regular file; a folder is refused. The device is a copy of /dev/null made with
/// mknod in the scratch folder (needs root; skipped with a reason otherwise), so a failure
/// cannot replace the system's.
#[cfg(unix)]
#[test]
fn out_onto_a_fifo_or_a_device_writes_into_it_and_keeps_it() {
    use std::os::unix::fs::FileTypeExt;
    let dir = scratch_dir("file_safety_special");
    let fifo = dir.join("pipe.json");
    let c = std::ffi::CString::new(fifo.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path.
    assert_eq!(unsafe { libc::mkfifo(c.as_ptr(), 0o600) }, 0);
    let reader = {
        let fifo = fifo.clone();
        std::thread::spawn(move || std::fs::read_to_string(fifo).unwrap())
    };
    let (ok, _, err) = run_dasmat(&dir, &["trim", "--tas-m-s", "45", "--out", fifo.to_str().unwrap()]);
    assert!(ok, "{err}");
    let text = reader.join().unwrap();
    assert!(text.contains("dasmat-operating-point"), "{text}");
    assert!(std::fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
    let (ok, _, err) = run_dasmat(&dir, &["trim", "--tas-m-s", "45", "--out", dir.to_str().unwrap()]);
    assert!(!ok && err.contains("is a folder"), "{err}");
    let null = dir.join("null");
    let c = std::ffi::CString::new(null.to_str().unwrap()).unwrap();
    // SAFETY: a valid NUL-terminated path; makedev(1, 3) is the null device.
    if unsafe { libc::mknod(c.as_ptr(), libc::S_IFCHR | 0o666, libc::makedev(1, 3)) } != 0 {
        println!(
            "skipped the device case: mknod needs root ({})",
            std::io::Error::last_os_error()
        );
        return;
    }
    let (ok, _, err) = run_dasmat(&dir, &["trim", "--tas-m-s", "45", "--out", null.to_str().unwrap()]);
    assert!(ok, "{err}");
    let m = std::fs::symlink_metadata(&null).unwrap();
    assert!(m.file_type().is_char_device(), "the device was replaced: {m:?}");
}

#[test]
fn every_file_is_replaced_atomically() {
    let dir = scratch_dir("file_safety_atomic");
    // Each output first exists as a read-only *folder-entry target*: a hard link to the old
    // file's inode outside shows whether the write replaced the file (rename: new inode, the
    // link keeps the old bytes) or wrote into it in place (the link would see the new bytes).
    let s = script(
        &dir,
        "outputs.rhai",
        r#"let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8 });
let sim = simulation(ac, trim);
sim.record(["V", "H"]);
let r = sim.run(2.0);
r.write_csv("r.csv");
r.write_json("r.json");
plot(r, #{ file: "p.png", panels: [["V"]] });
plot(r, #{ file: "p.svg", panels: [["V"]] });
write_csv("t.csv", #{ x: [1.0, 2.0] });
write_json("j.json", #{ a: 1 });
trim.save("op.json");
let lin = ac.linearize(trim);
lin.save("lin.json");
lin.save_csv("lin");
"#,
    );
    let files = [
        "r.csv",
        "r.json",
        "p.png",
        "p.svg",
        "t.csv",
        "j.json",
        "op.json",
        "lin.json",
        "lin/A.csv",
        "sweep.csv",
        "cli.json",
        "clicsv/A.csv",
        "clicsv/A_long.csv",
        "merged.csv",
    ];
    let old = dir.join("old");
    std::fs::create_dir_all(dir.join("lin")).unwrap();
    std::fs::create_dir_all(dir.join("clicsv")).unwrap();
    std::fs::create_dir_all(&old).unwrap();
    for (i, f) in files.iter().enumerate() {
        std::fs::write(dir.join(f), "old contents\n").unwrap();
        std::fs::hard_link(dir.join(f), old.join(format!("{i}"))).unwrap();
    }
    let (ok, _, err) = run_script(&dir, &s, &[]);
    assert!(ok, "{err}");
    let (ok, _, err) = run_dasmat(
        &dir,
        &[
            "trim",
            "--tas-m-s",
            "45",
            "--sweep",
            "tas=40:42:1",
            "--csv",
            "sweep.csv",
        ],
    );
    assert!(ok, "{err}");
    let (ok, _, err) = run_dasmat(
        &dir,
        &[
            "linearize",
            "--from",
            "op.json",
            "--out",
            "cli.json",
            "--csv-dir",
            "clicsv",
            "--decoupled",
        ],
    );
    assert!(ok, "{err}");
    // A merge (of a one-shard batch).
    let mc = script(&dir, "mc.rhai", BATCH);
    let (ok, _, err) = run_dasmat(
        &dir,
        &[
            "run",
            mc.to_str().unwrap(),
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
            "--shard",
            "1/1",
            "--",
            "2",
            "1",
        ],
    );
    assert!(ok, "{err}");
    let (ok, _, err) = run_dasmat(&dir, &["merge", "mc.shard-1-of-1.csv", "--out", "merged.csv"]);
    assert!(ok, "{err}");
    for (i, f) in files.iter().enumerate() {
        assert_eq!(
            std::fs::read_to_string(old.join(format!("{i}"))).unwrap(),
            "old contents\n",
            "{f} was written in place, not replaced"
        );
        assert_ne!(
            std::fs::read(dir.join(f)).unwrap(),
            b"old contents\n",
            "{f} was not written"
        );
    }
}

// ---- item 14: impossible requests are refused before any work --------------------------------

#[test]
fn impossible_runs_are_refused_at_once_with_what_to_do() {
    let dir = scratch_dir("file_safety_limits");
    let s = script(
        &dir,
        "huge.rhai",
        r#"let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8 });
let sim = simulation(ac, trim);
sim.integrator("rk4", parse_float(ARGS[1]));
if ARGS[2] == "file" { sim.record_to("huge.csv"); }
if ARGS.len() > 3 { sim.record(["V"], parse_float(ARGS[3])); }
let r = sim.run(parse_float(ARGS[0]));
"#,
    );
    for (args, want) in [
        (&["1e6", "1e-6", "mem"][..], "integration steps"),
        (&["1e6", "1e-6", "file"][..], "integration steps"),
        // 10⁶ s at 0.001 s, every step kept: 10⁹ samples of 19 columns.
        (&["1e6", "0.001", "mem"][..], "in memory"),
        (&["1e6", "0.001", "file"][..], "free on its disk"),
    ] {
        let t = Instant::now();
        let (ok, out, err) = run_script(&dir, &s, args);
        assert!(!ok && err.contains(want), "{args:?}: {out}{err}");
        assert!(err.contains("error: huge.rhai") || err.contains("huge.rhai:"), "{err}");
        assert!(t.elapsed() < Duration::from_secs(20), "{args:?} took {:?}", t.elapsed());
        assert!(!dir.join("huge.csv").exists() && !dir.join("huge.csv.partial").exists());
    }
    // The same length, recorded once a second: in memory it fits.
    let (ok, _, err) = run_script(&dir, &s, &["1000", "0.01", "mem", "1.0"]);
    assert!(ok, "{err}");
}

#[test]
fn a_recording_with_an_impossible_step_is_refused_at_once() {
    let (mut sil, addr) = start_sil(&[]);
    let dir = scratch_dir("file_safety_replay");
    let (ok, _, err) = short_linked_flight(&dir, &addr, 2.0, "");
    let _ = sil.wait();
    assert!(ok, "{err}");
    let good = std::fs::read(dir.join("flight.hil")).unwrap();
    let text_end = good.iter().enumerate().filter(|(_, b)| **b == b'\n').nth(1).unwrap().0;
    let first = good.iter().position(|b| *b == b'\n').unwrap();
    let json = String::from_utf8(good[first + 1..text_end].to_vec()).unwrap();
    for dt in ["1e-9", "1e-12"] {
        let edited = json.replace("\"dt\":0.01", &format!("\"dt\":{dt}"));
        assert_ne!(edited, json);
        let crc = dasmat_core::link::crc32c(edited.as_bytes());
        let mut d = format!("dasmat-hil-recording 2 crc32c={crc:08x}\n{edited}").into_bytes();
        d.extend_from_slice(&good[text_end..]);
        let bad = dir.join("bad.hil");
        std::fs::write(&bad, &d).unwrap();
        let t = Instant::now();
        let (ok, out, err) = run_dasmat(&dir, &["replay", "bad.hil", "--partial", "-o", "replay.csv"]);
        assert!(!ok && err.contains("integration steps"), "dt {dt}: {out}{err}");
        assert!(t.elapsed() < Duration::from_secs(20));
        assert!(!dir.join("replay.csv").exists());
    }
    // The recording as it is replays (streamed into its CSV), equal to the flight's.
    let (ok, _, err) = run_dasmat(&dir, &["replay", "flight.hil", "-o", "replay.csv"]);
    assert!(ok, "{err}");
    assert!(std::fs::read(dir.join("replay.csv")).unwrap() == std::fs::read(dir.join("flight.csv")).unwrap());
}

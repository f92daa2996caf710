//! Results that stream (issue 15): a run's memory does not grow with its simulated time beyond
//! what it is asked to keep. A run that streams its samples (`sim.record_to`) has the same peak
//! memory for a long run at 0.01 s as for 100 s; a run kept in memory grows by its samples
//! only, not by the text of its CSV or JSON file nor by copies for its plot. Peak memory is the
//! process's peak resident set (`wait4`'s `ru_maxrss`), of the real binary.
//!
//! The long run is 2,000 s (200,001 rows: the debug binary takes minutes for more);
//! `DASMAT_STREAM_SECONDS=10000` makes it the issue's 10,000 s (a million rows).

use dasmat_tests::{dasmat_bin, scratch_dir};
use std::path::Path;

/// Runs `dasmat run SCRIPT --quiet --out DIR -- ARGS`; returns its peak resident set in bytes
/// and its stderr.
#[cfg(unix)]
// The child is waited for with wait4 (for its rusage), which clippy does not see.
#[allow(clippy::zombie_processes)]
fn peak_rss(dir: &Path, script: &Path, args: &[&str]) -> (u64, String) {
    use std::process::{Command, Stdio};
    let mut child = Command::new(dasmat_bin())
        .current_dir(dir)
        .args([
            "run",
            script.to_str().unwrap(),
            "--quiet",
            "--out",
            dir.to_str().unwrap(),
            "--",
        ])
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run dasmat");
    let mut err = String::new();
    std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
    let mut status = 0;
    // SAFETY: a zeroed rusage is valid; wait4 waits for this very child (not yet waited for)
    // and fills `status` and `usage`.
    let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
    let pid = unsafe { libc::wait4(child.id() as libc::pid_t, &mut status, 0, &mut usage) };
    assert_eq!(pid, child.id() as libc::pid_t, "wait4");
    assert!(
        libc::WIFEXITED(status) && libc::WEXITSTATUS(status) == 0,
        "the run failed: {err}"
    );
    // Linux gives kilobytes.
    (usage.ru_maxrss as u64 * 1024, err)
}

const STREAMED: &str = r#"let seconds = parse_float(ARGS[0]);
let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8 });
let sim = simulation(ac, trim);
sim.integrator("rk4", 0.01);
sim.input("deltae", doublet(1.0, 1.0, deg(1.0)));
sim.record(["V", "alpha", "theta", "q", "H"], 0.01);
sim.record_to("long.csv");
let r = sim.run(seconds);
"#;

const KEPT: &str = r#"let seconds = parse_float(ARGS[0]);
let ac = aircraft("beaver");
let trim = ac.trim(#{ tas: 45.0, altitude: 1828.8 });
let sim = simulation(ac, trim);
sim.integrator("rk4", 0.01);
sim.input("deltae", doublet(1.0, 1.0, deg(1.0)));
sim.record(["V", "alpha", "theta", "q", "H"], 0.01);
let r = sim.run(seconds);
r.write_csv("long.csv");
r.write_json("long.json");
plot(r, #{ file: "long.png", panels: [["theta", "alpha"], ["H"], ["V", "q"]] });
"#;

/// The long run's length (s) and its rows.
fn long_run() -> (String, usize) {
    let s: u64 = std::env::var("DASMAT_STREAM_SECONDS")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2000);
    (s.to_string(), s as usize * 100 + 1)
}

fn rows_of(p: &Path) -> usize {
    let text = std::fs::read_to_string(p).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    assert!(
        lines[0].starts_with("t [s],V [m/s],alpha [rad],theta [rad],q [rad/s],H [m]"),
        "{}",
        lines[0]
    );
    let last: Vec<f64> = lines[lines.len() - 1].split(',').map(|v| v.parse().unwrap()).collect();
    assert_eq!(last.len(), 6);
    assert!(last[1] > 30.0 && last[5] > 0.0, "a flying aircraft: {last:?}");
    lines.len() - 1
}

#[cfg(unix)]
#[test]
fn a_streamed_long_run_takes_the_memory_of_one_of_100_s() {
    let dir = scratch_dir("streaming_record_to");
    let script = dir.join("streamed.rhai");
    std::fs::write(&script, STREAMED).unwrap();
    let (short, _) = peak_rss(&dir, &script, &["100"]);
    assert_eq!(rows_of(&dir.join("long.csv")), 10_001);
    let (seconds, rows) = long_run();
    let (long, _) = peak_rss(&dir, &script, &[&seconds]);
    assert_eq!(rows_of(&dir.join("long.csv")), rows);
    println!(
        "streamed, peak resident set: 100 s {:.1} MB, {seconds} s {:.1} MB ({rows} rows)",
        short as f64 / 1e6,
        long as f64 / 1e6
    );
    // The rows are 48 bytes each in memory and about 110 of text: a run that kept them, or
    // their text, would grow by 10 to 20 MB at 2,000 s.
    assert!(
        long <= short + (2 << 20),
        "streamed: {seconds} s peaks at {long} bytes, 100 s at {short}"
    );
}

#[cfg(unix)]
#[test]
fn a_run_kept_in_memory_grows_by_its_samples_not_by_its_files_or_plots() {
    let dir = scratch_dir("streaming_kept");
    let script = dir.join("kept.rhai");
    std::fs::write(&script, KEPT).unwrap();
    let (short, _) = peak_rss(&dir, &script, &["100"]);
    let (seconds, rows) = long_run();
    let (long, _) = peak_rss(&dir, &script, &[&seconds]);
    assert_eq!(rows_of(&dir.join("long.csv")), rows);
    let csv_bytes = std::fs::metadata(dir.join("long.csv")).unwrap().len();
    let json_bytes = std::fs::metadata(dir.join("long.json")).unwrap().len();
    // The samples kept: time and five columns, 8 bytes each.
    let samples = rows as u64 * 6 * 8;
    let grown = long.saturating_sub(short);
    println!(
        "kept, peak resident set: 100 s {:.1} MB, {seconds} s {:.1} MB (grown {:.1} MB; samples {:.1} MB, CSV {:.1} MB, JSON {:.1} MB)",
        short as f64 / 1e6,
        long as f64 / 1e6,
        grown as f64 / 1e6,
        samples as f64 / 1e6,
        csv_bytes as f64 / 1e6,
        json_bytes as f64 / 1e6
    );
    assert!(
        csv_bytes > 2 * samples,
        "the CSV text ({csv_bytes} bytes) is larger than the samples"
    );
    assert!(
        grown <= samples + samples / 4 + (3 << 20),
        "kept in memory: {seconds} s grows the peak by {grown} bytes, the samples are {samples}"
    );
}

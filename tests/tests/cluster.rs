//! Batches on a cluster scheduler (issue 15): the shards of `scripts/monte_carlo.rhai` take
//! their index and count from a Slurm job array (`dasmat run --shard slurm`) or a Kubernetes
//! indexed Job (`--shard kubernetes/N`), write into one shared folder, and `dasmat merge` joins
//! them into the table of the unsharded batch, bit for bit.
//!
//! The Slurm test starts a real single-node Slurm (Debian's `slurm-wlm`: slurmctld and slurmd
//! on this machine, `auth/none`, ports of its own) and submits a job array with `sbatch
//! --array`. It skips with a printed reason when Slurm is not installed or the test is not root
//! (slurmd starts jobs as their user), except under CI, where `tools/test.sh` installs it.

use dasmat_tests::{dasmat_bin, have_program, outcome, run_dasmat, scratch_dir, skip_or_fail, workspace_root};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

const RUNS: &str = "12";

fn mc_script() -> PathBuf {
    workspace_root().join("scripts").join("monte_carlo.rhai")
}

/// `dasmat run scripts/monte_carlo.rhai --quiet --out DIR [--shard FLAG] -- 12` with exactly
/// the scheduler variables `vars` (the test's own environment's are removed).
fn run_mc(dir: &Path, shard: Option<&str>, vars: &[(&str, &str)]) -> (bool, String, String) {
    let mut c = Command::new(dasmat_bin());
    c.current_dir(dir).args([
        "run",
        mc_script().to_str().unwrap(),
        "--quiet",
        "--out",
        dir.to_str().unwrap(),
    ]);
    if let Some(s) = shard {
        c.args(["--shard", s]);
    }
    c.args(["--", RUNS]);
    for (k, _) in std::env::vars() {
        if k.starts_with("SLURM_") || k == "JOB_COMPLETION_INDEX" || k == "DASMAT_SHARD_COUNT" {
            c.env_remove(k);
        }
    }
    c.envs(vars.iter().copied());
    outcome(&c.output().expect("run dasmat"))
}

/// The unsharded table of the batch (run in its own folder `cluster_whole_TAG`).
fn whole(tag: &str) -> String {
    let dir = scratch_dir(&format!("cluster_whole_{tag}"));
    let (ok, out, err) = run_mc(&dir, None, &[]);
    assert!(ok, "{err}");
    assert!(
        out.contains(&format!("{RUNS} of {RUNS} runs done here, 60.0 s each")),
        "{out}"
    );
    std::fs::read_to_string(dir.join("monte_carlo.csv")).unwrap()
}

/// `dasmat merge` of every `monte_carlo.shard-*-of-N.csv` in `dir`; returns the merged table.
fn merge(dir: &Path, n: usize) -> String {
    let files: Vec<String> = (1..=n)
        .map(|k| {
            dir.join(format!("monte_carlo.shard-{k}-of-{n}.csv"))
                .display()
                .to_string()
        })
        .collect();
    let mut args = vec!["merge"];
    args.extend(files.iter().map(String::as_str));
    let out = dir.join("merged.csv");
    args.extend(["--out", out.to_str().unwrap()]);
    let (ok, stdout, err) = run_dasmat(dir, &args);
    assert!(ok, "{err}");
    assert!(stdout.contains(&format!("merged {n} shards, {RUNS} jobs")), "{stdout}");
    std::fs::read_to_string(out).unwrap()
}

#[test]
fn slurm_and_kubernetes_environments_pick_the_shard_and_merge_to_the_whole() {
    let whole = whole("env");
    // Slurm, --array=1-3 (ids from 1): each task as slurmd would start it.
    let dir = scratch_dir("cluster_env_slurm");
    for id in ["1", "2", "3"] {
        let vars = [
            ("SLURM_ARRAY_TASK_ID", id),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "3"),
            ("SLURM_ARRAY_TASK_STEP", "1"),
        ];
        let (ok, out, err) = run_mc(&dir, Some("slurm"), &vars);
        assert!(ok, "{err}");
        assert!(out.contains(&format!("4 of {RUNS} runs done here")), "{out}");
        assert!(
            err.contains(&format!("shard {id} of 3 (Slurm array task {id} of 1-3)")),
            "{err}"
        );
    }
    assert_eq!(merge(&dir, 3), whole, "Slurm shards merged = the unsharded batch");
    // Kubernetes, an indexed Job of 4 completions: indexes 0 to 3; the count from the flag for
    // some pods, from DASMAT_SHARD_COUNT for the others.
    let dir = scratch_dir("cluster_env_kubernetes");
    for i in 0..4 {
        let index = i.to_string();
        let (ok, out, err) = if i % 2 == 0 {
            run_mc(&dir, Some("kubernetes/4"), &[("JOB_COMPLETION_INDEX", &index)])
        } else {
            run_mc(
                &dir,
                Some("kubernetes"),
                &[("JOB_COMPLETION_INDEX", &index), ("DASMAT_SHARD_COUNT", "4")],
            )
        };
        assert!(ok, "{err}");
        assert!(out.contains(&format!("3 of {RUNS} runs done here")), "{out}");
    }
    assert_eq!(merge(&dir, 4), whole, "Kubernetes shards merged = the unsharded batch");
}

/// A `--shard` flag, the scheduler variables it runs with, and the error it must give.
type BadShard<'a> = (&'a str, &'a [(&'a str, &'a str)], &'a str);

#[test]
fn bad_scheduler_environments_are_clear_errors() {
    let dir = scratch_dir("cluster_bad_env");
    let cases: [BadShard; 7] = [
        (
            "slurm",
            &[],
            "SLURM_ARRAY_TASK_ID is not set: this is not a task of a Slurm job array",
        ),
        (
            "slurm",
            &[("SLURM_ARRAY_TASK_ID", "x1"), ("SLURM_ARRAY_TASK_COUNT", "4")],
            "SLURM_ARRAY_TASK_ID=`x1` is not a whole number",
        ),
        (
            "slurm",
            &[
                ("SLURM_ARRAY_TASK_ID", "4"),
                ("SLURM_ARRAY_TASK_COUNT", "4"),
                ("SLURM_ARRAY_TASK_MIN", "0"),
            ],
            "SLURM_ARRAY_TASK_ID=4 is outside its array 0-3 of 4 task(s)",
        ),
        (
            "kubernetes/4",
            &[("JOB_COMPLETION_INDEX", "4")],
            "JOB_COMPLETION_INDEX=4 is outside its count: the indexes of a Job of 4 completions are 0 to 3",
        ),
        (
            "kubernetes/4",
            &[("JOB_COMPLETION_INDEX", "two")],
            "JOB_COMPLETION_INDEX=`two` is not a whole number",
        ),
        (
            "kubernetes",
            &[("JOB_COMPLETION_INDEX", "1")],
            "give them, --shard kubernetes/N",
        ),
        ("5/4", &[], "expected K/N with 1 ≤ K ≤ N"),
    ];
    for (flag, vars, want) in cases {
        let (ok, _, err) = run_mc(&dir, Some(flag), vars);
        assert!(!ok && err.contains(want), "--shard {flag} {vars:?}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
    assert!(
        std::fs::read_dir(&dir).unwrap().next().is_none(),
        "nothing is written after a bad shard"
    );
}

#[test]
fn batch_sizes_and_durations_outside_their_range_are_clear_errors() {
    let dir = scratch_dir("cluster_bad_batch");
    let text = |runs: &str, run: &str| {
        format!(
            "let ac = aircraft(\"beaver\");\nlet t = ac.trim(#{{ tas: 45.0, altitude: 1828.8 }});\nlet sim = simulation(ac, t);\n\
             let b = batch(sim);\nb.monte_carlo({runs}, 1);\nb.metric(\"max\", \"H\");\nlet r = b.{run};\n"
        )
    };
    let cases = [
        (
            text("0", "run(10.0)"),
            "the number of runs must be 1 to 10000000, got 0",
        ),
        (
            text("1000000000000", "run(10.0)"),
            "got 1000000000000; split a larger campaign",
        ),
        (text("1e12", "run(10.0)"), "got 1000000000000; split a larger campaign"),
        (text("2.5", "run(10.0)"), "must be a whole number, got 2.5"),
        (
            text("2", "run()"),
            "give each job's duration in seconds, as for sim.run: b.run(60.0)",
        ),
        (
            text("2", "run(0.0)"),
            "duration must be a positive number of seconds, got 0",
        ),
        (
            text("2", "run(-5)"),
            "duration must be a positive number of seconds, got -5",
        ),
        (
            text("2", "run(10.005)"),
            "each job's duration (10.005 s) must be a whole multiple of the step",
        ),
    ];
    for (i, (src, want)) in cases.iter().enumerate() {
        let p = dir.join(format!("bad{i}.rhai"));
        std::fs::write(&p, src).unwrap();
        let (ok, _, err) = run_dasmat(
            &dir,
            &["run", p.to_str().unwrap(), "--quiet", "--out", dir.to_str().unwrap()],
        );
        assert!(!ok && err.contains(want), "case {i}: {err}");
        assert!(!err.contains("panicked"), "{err}");
    }
}

/// A single-node Slurm of this test's own: slurmctld and slurmd in the foreground, killed
/// (by their process) when dropped.
struct Slurm {
    conf: PathBuf,
    daemons: Vec<Child>,
}

impl Drop for Slurm {
    fn drop(&mut self) {
        for d in &mut self.daemons {
            let _ = d.kill();
            let _ = d.wait();
        }
    }
}

/// Whether `program` is an executable file in a folder of PATH (Slurm's clients cannot say
/// their version without a configuration).
fn on_path(program: &str) -> bool {
    std::env::var_os("PATH").is_some_and(|path| std::env::split_paths(&path).any(|d| d.join(program).is_file()))
}

fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port")
}

impl Slurm {
    fn start(dir: &Path) -> Result<Slurm, String> {
        let host = String::from_utf8_lossy(
            &Command::new("hostname")
                .arg("-s")
                .output()
                .map_err(|e| format!("hostname: {e}"))?
                .stdout,
        )
        .trim()
        .to_string();
        for sub in ["state", "spool"] {
            std::fs::create_dir_all(dir.join(sub)).unwrap();
        }
        let d = dir.display();
        let conf = format!(
            "ClusterName=dasmattest\nSlurmctldHost={host}(127.0.0.1)\nSlurmctldPort={}\nSlurmdPort={}\n\
             AuthType=auth/none\nCredType=cred/none\nSlurmUser=root\nSlurmdUser=root\n\
             StateSaveLocation={d}/state\nSlurmdSpoolDir={d}/spool\n\
             SlurmctldPidFile={d}/slurmctld.pid\nSlurmdPidFile={d}/slurmd.pid\n\
             SlurmctldLogFile={d}/slurmctld.log\nSlurmdLogFile={d}/slurmd.log\n\
             ProctrackType=proctrack/pgid\nTaskPlugin=task/none\nJobAcctGatherType=jobacct_gather/none\n\
             AccountingStorageType=accounting_storage/none\nJobCompType=jobcomp/none\nMpiDefault=none\n\
             SchedulerType=sched/builtin\nSelectType=select/cons_tres\nSelectTypeParameters=CR_CPU\n\
             ReturnToService=2\nNodeName={host} NodeAddr=127.0.0.1 CPUs=2 State=UNKNOWN\n\
             PartitionName=test Nodes={host} Default=YES MaxTime=INFINITE State=UP OverSubscribe=YES\n",
            free_port(),
            free_port()
        );
        let path = dir.join("slurm.conf");
        std::fs::write(&path, conf).unwrap();
        let daemon = |program: &str, args: &[&str]| -> Result<Child, String> {
            Command::new(program)
                .args(args)
                .env("SLURM_CONF", &path)
                .stdout(Stdio::null())
                .stderr(std::fs::File::create(dir.join(format!("{program}.err"))).unwrap())
                .spawn()
                .map_err(|e| format!("{program}: {e}"))
        };
        let p = path.to_str().unwrap();
        let mut slurm = Slurm {
            conf: path.clone(),
            daemons: vec![],
        };
        slurm.daemons.push(daemon("slurmctld", &["-D", "-i", "-f", p])?);
        slurm.daemons.push(daemon("slurmd", &["-D", "-f", p, "-N", &host])?);
        // Up when the node is idle.
        let start = Instant::now();
        loop {
            let out = Command::new("sinfo")
                .args(["-h", "-o", "%T"])
                .env("SLURM_CONF", &path)
                .output()
                .map_err(|e| format!("sinfo: {e}"))?;
            if String::from_utf8_lossy(&out.stdout).trim() == "idle" {
                return Ok(slurm);
            }
            if start.elapsed() > Duration::from_secs(30) {
                let log = |f: &str| std::fs::read_to_string(dir.join(f)).unwrap_or_default();
                return Err(format!(
                    "the single-node Slurm did not come up in 30 s: sinfo says `{}`\nslurmctld: {}\nslurmd: {}",
                    String::from_utf8_lossy(&out.stdout).trim(),
                    log("slurmctld.err"),
                    log("slurmd.err")
                ));
            }
            std::thread::sleep(Duration::from_millis(200));
        }
    }
}

#[test]
fn a_real_slurm_job_array_runs_the_shards_and_merge_joins_them() {
    for p in ["slurmctld", "slurmd", "sbatch", "sinfo"] {
        if !on_path(p) {
            return skip_or_fail(&format!(
                "{p} not found: Slurm (Debian's slurm-wlm) is not installed; tools/test.sh installs it as root"
            ));
        }
    }
    let uid = Command::new("id")
        .arg("-u")
        .output()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    if uid.as_deref().ok() != Some("0") {
        return skip_or_fail("a single-node Slurm needs root (slurmd starts each job as its user)");
    }
    if !have_program("timeout") {
        return skip_or_fail("timeout (coreutils) not found");
    }
    let whole = whole("slurm");
    let dir = scratch_dir("cluster_slurm");
    let slurm = Slurm::start(&dir.join("slurm")).unwrap_or_else(|e| panic!("{e}"));
    let shared = dir.join("shared");
    std::fs::create_dir_all(&shared).unwrap();
    let job = dir.join("shard.sh");
    std::fs::write(
        &job,
        format!(
            "#!/bin/sh\nexec {} run {} --quiet --shard slurm --out {} -- {RUNS}\n",
            dasmat_bin().display(),
            mc_script().display(),
            shared.display()
        ),
    )
    .unwrap();
    // An array whose ids start at 1, as many sites number them.
    let out = Command::new("timeout")
        .arg("300")
        .args(["sbatch", "--wait", "--array=1-3", "--job-name=dasmat-mc", "--output"])
        .arg(dir.join("task-%a.log"))
        .arg(&job)
        .env("SLURM_CONF", &slurm.conf)
        .output()
        .expect("sbatch");
    let logs: String = (1..=3)
        .map(|a| std::fs::read_to_string(dir.join(format!("task-{a}.log"))).unwrap_or_default())
        .collect::<Vec<_>>()
        .join("\n");
    let (ok, stdout, stderr) = outcome(&out);
    assert!(ok, "sbatch --wait failed: {stdout}\n{stderr}\ntask logs:\n{logs}");
    for a in 1..=3 {
        assert!(
            logs.contains(&format!("shard {a} of 3 (Slurm array task {a} of 1-3)")),
            "{logs}"
        );
    }
    assert!(
        logs.matches(&format!("4 of {RUNS} runs done here, 60.0 s each"))
            .count()
            == 3,
        "{logs}"
    );
    assert_eq!(
        merge(&shared, 3),
        whole,
        "the job array's shards merged = the unsharded batch"
    );
    drop(slurm);
}

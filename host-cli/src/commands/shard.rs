//! Which shard of a batch this process runs (`dasmat run --shard …`): given as `K/N`, or read
//! from the environment of the cluster scheduler that started the process, so that a campaign
//! runs on an existing scheduler rather than a home-made one.
//!
//! - `--shard K/N`: shard K (1-based) of N.
//! - `--shard slurm`: a Slurm job array task (`sbatch --array=0-7`, `--array=1-8`,
//!   `--array=0-14:2`). Slurm sets `SLURM_ARRAY_TASK_ID`, `SLURM_ARRAY_TASK_COUNT`,
//!   `SLURM_ARRAY_TASK_MIN`, `SLURM_ARRAY_TASK_MAX` and `SLURM_ARRAY_TASK_STEP`; the task's
//!   place in the array is i = (ID − MIN) / STEP (MIN 0 and STEP 1 when not set), and the shard
//!   is K = i + 1 of N = COUNT.
//! - `--shard kubernetes/N` (or `--shard kubernetes` with `DASMAT_SHARD_COUNT=N`): a pod of a
//!   Kubernetes indexed Job (`completionMode: Indexed`, `completions: N`), which sets
//!   `JOB_COMPLETION_INDEX` = i, 0 ≤ i < N; K = i + 1. Kubernetes does not tell the pod the
//!   completion count, so it is given.
//!
//! Every shard writes its own table (`NAME.shard-K-of-N.csv`) into the `--out` folder, which
//! the tasks share; `dasmat merge` joins the tables and checks they are one batch.

/// The most shards a batch may be cut into (the most jobs a batch may have).
pub const MAX_SHARDS: usize = crate::sim::batch::MAX_JOBS;

/// A shard (K, N) and where it came from (for the message the run prints).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Shard {
    /// This shard, 1 ≤ K ≤ N.
    pub k: usize,
    /// The number of shards.
    pub n: usize,
    /// `None` for `--shard K/N`; else what the scheduler said, e.g. `Slurm array task 3 of 1-8`.
    pub from: Option<String>,
}

/// Resolves the `--shard` flag's value; `env` looks a variable up (the process environment in
/// `dasmat run`, a table in the tests).
pub fn resolve(flag: &str, env: &dyn Fn(&str) -> Option<String>) -> Result<Shard, String> {
    let flag = flag.trim();
    match flag.split_once('/') {
        _ if flag.eq_ignore_ascii_case("slurm") => slurm(env),
        Some((s, n)) if s.eq_ignore_ascii_case("kubernetes") || s.eq_ignore_ascii_case("k8s") => {
            let n = count(n.trim(), &format!("--shard {flag}: the shard count"))?;
            kubernetes(n, env)
        }
        None if flag.eq_ignore_ascii_case("kubernetes") || flag.eq_ignore_ascii_case("k8s") => {
            let n = env("DASMAT_SHARD_COUNT").ok_or_else(|| {
                "--shard kubernetes: the pod does not know how many completions its Job has: give them, --shard kubernetes/N (N = the Job's `completions`), or set DASMAT_SHARD_COUNT=N in the pod".to_string()
            })?;
            let n = count(n.trim(), "--shard kubernetes: DASMAT_SHARD_COUNT")?;
            kubernetes(n, env)
        }
        _ => {
            let (k, n) = parse_k_of_n(flag)?;
            Ok(Shard { k, n, from: None })
        }
    }
}

/// Parses `K/N` (1 ≤ K ≤ N ≤ [`MAX_SHARDS`]).
pub fn parse_k_of_n(s: &str) -> Result<(usize, usize), String> {
    let bad = || {
        format!("--shard {s}: expected K/N with 1 ≤ K ≤ N, e.g. --shard 2/8, or `slurm` (a Slurm job array task) or `kubernetes/N` (a pod of an indexed Job of N completions)")
    };
    let (k, n) = s.split_once('/').ok_or_else(bad)?;
    let (k, n): (usize, usize) = (
        k.trim().parse().map_err(|_| bad())?,
        n.trim().parse().map_err(|_| bad())?,
    );
    if k == 0 || n == 0 || k > n {
        return Err(bad());
    }
    if n > MAX_SHARDS {
        return Err(format!("--shard {s}: at most {MAX_SHARDS} shards"));
    }
    Ok((k, n))
}

/// A whole number ≥ 1 and ≤ [`MAX_SHARDS`], or an error naming `what`.
fn count(v: &str, what: &str) -> Result<usize, String> {
    match v.parse::<u64>() {
        Ok(n) if n >= 1 && n <= MAX_SHARDS as u64 => Ok(n as usize),
        Ok(n) => Err(format!("{what} is {n}; it must be 1 to {MAX_SHARDS}")),
        Err(_) => Err(format!("{what} is `{v}`, not a whole number")),
    }
}

/// A scheduler variable as a whole number ≥ 0: `None` when not set.
fn number(env: &dyn Fn(&str) -> Option<String>, name: &str, flag: &str) -> Result<Option<u64>, String> {
    match env(name) {
        None => Ok(None),
        Some(v) => v.trim().parse::<u64>().map(Some).map_err(|_| {
            format!("--shard {flag}: {name}=`{v}` is not a whole number ≥ 0; the scheduler sets it to one: is the variable overwritten in the job script?")
        }),
    }
}

fn slurm(env: &dyn Fn(&str) -> Option<String>) -> Result<Shard, String> {
    let need = |name: &str| -> Result<u64, String> {
        number(env, name, "slurm")?.ok_or_else(|| {
            format!("--shard slurm: {name} is not set: this is not a task of a Slurm job array; submit the script with `sbatch --array=0-7 …` (one task per shard), or give the shard as --shard K/N")
        })
    };
    let id = need("SLURM_ARRAY_TASK_ID")?;
    let n = need("SLURM_ARRAY_TASK_COUNT")?;
    let min = number(env, "SLURM_ARRAY_TASK_MIN", "slurm")?.unwrap_or(0);
    let step = number(env, "SLURM_ARRAY_TASK_STEP", "slurm")?.unwrap_or(1);
    let max = number(env, "SLURM_ARRAY_TASK_MAX", "slurm")?;
    if n == 0 || n > MAX_SHARDS as u64 {
        return Err(format!(
            "--shard slurm: SLURM_ARRAY_TASK_COUNT is {n}; it must be 1 to {MAX_SHARDS}"
        ));
    }
    if step == 0 {
        return Err("--shard slurm: SLURM_ARRAY_TASK_STEP is 0; Slurm's array steps are 1 or more".into());
    }
    // Without MAX (a hand-set environment; Slurm sets it), the range COUNT tasks from MIN span.
    let range = format!(
        "{min}-{}{}",
        max.unwrap_or_else(|| min.saturating_add((n - 1).saturating_mul(step))),
        if step > 1 { format!(":{step}") } else { String::new() }
    );
    // A range with a step gives COUNT = (MAX − MIN)/STEP + 1 tasks; a list (--array=1,3,7) does
    // not, and its ids cannot be numbered as shards.
    if let Some(max) = max {
        if max < min || (max - min) / step + 1 != n {
            return Err(format!(
                "--shard slurm: the array is not one range (SLURM_ARRAY_TASK_MIN={min}, MAX={max}, STEP={step}, COUNT={n}): submit the shards as one range, e.g. sbatch --array=0-{}",
                n - 1
            ));
        }
    }
    if id < min || (id - min) % step != 0 || (id - min) / step >= n {
        return Err(format!(
            "--shard slurm: SLURM_ARRAY_TASK_ID={id} is outside its array {range} of {n} task(s); the shard index must be one of the array's ids"
        ));
    }
    let i = ((id - min) / step) as usize;
    Ok(Shard {
        k: i + 1,
        n: n as usize,
        from: Some(format!("Slurm array task {id} of {range}")),
    })
}

fn kubernetes(n: usize, env: &dyn Fn(&str) -> Option<String>) -> Result<Shard, String> {
    let flag = format!("kubernetes/{n}");
    let i = number(env, "JOB_COMPLETION_INDEX", &flag)?.ok_or_else(|| {
        format!("--shard {flag}: JOB_COMPLETION_INDEX is not set: this is not a pod of a Kubernetes indexed Job (completionMode: Indexed); or give the shard as --shard K/N")
    })?;
    if i >= n as u64 {
        return Err(format!(
            "--shard {flag}: JOB_COMPLETION_INDEX={i} is outside its count: the indexes of a Job of {n} completions are 0 to {}; give the Job's `completions` as N",
            n - 1
        ));
    }
    Ok(Shard {
        k: i as usize + 1,
        n,
        from: Some(format!("Kubernetes completion index {i} of {n}")),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn with<'a>(vars: &'a [(&'a str, &'a str)]) -> impl Fn(&str) -> Option<String> + 'a {
        move |k| vars.iter().find(|(n, _)| *n == k).map(|(_, v)| v.to_string())
    }

    #[test]
    fn slurm_ranges_from_zero_from_one_and_with_a_step() {
        let r = resolve(
            "slurm",
            &with(&[("SLURM_ARRAY_TASK_ID", "0"), ("SLURM_ARRAY_TASK_COUNT", "8")]),
        )
        .unwrap();
        assert_eq!((r.k, r.n), (1, 8));
        let v = [
            ("SLURM_ARRAY_TASK_ID", "8"),
            ("SLURM_ARRAY_TASK_COUNT", "8"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "8"),
        ];
        let r = resolve("slurm", &with(&v)).unwrap();
        assert_eq!((r.k, r.n), (8, 8));
        let v = [
            ("SLURM_ARRAY_TASK_ID", "14"),
            ("SLURM_ARRAY_TASK_COUNT", "5"),
            ("SLURM_ARRAY_TASK_MIN", "6"),
            ("SLURM_ARRAY_TASK_MAX", "14"),
            ("SLURM_ARRAY_TASK_STEP", "2"),
        ];
        let r = resolve("slurm", &with(&v)).unwrap();
        assert_eq!((r.k, r.n), (5, 5));
        assert_eq!(r.from.as_deref(), Some("Slurm array task 14 of 6-14:2"));
    }

    #[test]
    fn slurm_bad_environments_say_what_is_wrong() {
        let err = |v: &[(&str, &str)]| resolve("slurm", &with(v)).unwrap_err();
        assert!(err(&[]).contains("SLURM_ARRAY_TASK_ID is not set"));
        let e = err(&[("SLURM_ARRAY_TASK_ID", "three"), ("SLURM_ARRAY_TASK_COUNT", "8")]);
        assert!(e.contains("SLURM_ARRAY_TASK_ID=`three` is not a whole number"), "{e}");
        let e = err(&[("SLURM_ARRAY_TASK_ID", "2"), ("SLURM_ARRAY_TASK_COUNT", "-4")]);
        assert!(e.contains("SLURM_ARRAY_TASK_COUNT=`-4`"), "{e}");
        let e = err(&[("SLURM_ARRAY_TASK_ID", "8"), ("SLURM_ARRAY_TASK_COUNT", "8")]);
        assert!(e.contains("outside its array 0-7 of 8"), "{e}");
        let e = err(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
            ("SLURM_ARRAY_TASK_STEP", "4"),
        ]);
        assert!(e.contains("outside its array 0-8:4 of 3"), "{e}");
        let e = err(&[
            ("SLURM_ARRAY_TASK_ID", "0"),
            ("SLURM_ARRAY_TASK_COUNT", "4"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
        ]);
        assert!(e.contains("SLURM_ARRAY_TASK_ID=0 is outside"), "{e}");
        // --array=1,3,7: three tasks that are not one range.
        let e = err(&[
            ("SLURM_ARRAY_TASK_ID", "3"),
            ("SLURM_ARRAY_TASK_COUNT", "3"),
            ("SLURM_ARRAY_TASK_MIN", "1"),
            ("SLURM_ARRAY_TASK_MAX", "7"),
        ]);
        assert!(e.contains("not one range"), "{e}");
        let e = err(&[("SLURM_ARRAY_TASK_ID", "0"), ("SLURM_ARRAY_TASK_COUNT", "0")]);
        assert!(e.contains("COUNT is 0"), "{e}");
    }

    #[test]
    fn kubernetes_index_and_count() {
        let env = with(&[("JOB_COMPLETION_INDEX", "3")]);
        let r = resolve("kubernetes/4", &env).unwrap();
        assert_eq!((r.k, r.n), (4, 4));
        let e = resolve("kubernetes/3", &env).unwrap_err();
        assert!(e.contains("JOB_COMPLETION_INDEX=3 is outside its count"), "{e}");
        let e = resolve("kubernetes", &env).unwrap_err();
        assert!(e.contains("kubernetes/N"), "{e}");
        let env = with(&[("JOB_COMPLETION_INDEX", "0"), ("DASMAT_SHARD_COUNT", "2")]);
        assert_eq!(resolve("k8s", &env).unwrap().k, 1);
        let e = resolve("kubernetes/x", &env).unwrap_err();
        assert!(e.contains("`x`, not a whole number"), "{e}");
        let e = resolve("kubernetes/0", &env).unwrap_err();
        assert!(e.contains("is 0"), "{e}");
        let e = resolve("kubernetes/2", &with(&[("JOB_COMPLETION_INDEX", "1.5")])).unwrap_err();
        assert!(e.contains("JOB_COMPLETION_INDEX=`1.5` is not a whole number"), "{e}");
        assert!(resolve("kubernetes/2", &with(&[])).unwrap_err().contains("not set"));
    }

    #[test]
    fn k_of_n() {
        assert_eq!(resolve("2/8", &with(&[])).unwrap(), Shard { k: 2, n: 8, from: None });
        for bad in ["0/8", "9/8", "2", "a/b", "1/0", "-1/4"] {
            assert!(resolve(bad, &with(&[])).unwrap_err().contains("expected K/N"), "{bad}");
        }
        assert!(resolve("1/100000000", &with(&[])).unwrap_err().contains("at most"));
    }
}

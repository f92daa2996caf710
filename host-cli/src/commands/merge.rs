//! `dasmat merge`: joins the tables of a sharded batch (`NAME.shard-K-of-N.csv`) into one.
//!
//! Each shard table carries the batch's identity (script, seed, job count, shard K of N) on its
//! first line and its row count and checksum on its last (`docs/file-formats.md`); merge checks
//! all of it, and that every job is in its own shard exactly once, before writing anything.

use crate::sim::batch::{SHARD_MAGIC, SHARD_VERSION};
use std::path::{Path, PathBuf};

/// Flags of `dasmat merge`.
#[derive(clap::Args)]
pub struct Args {
    /// The shard tables, all N of them.
    #[arg(required = true)]
    files: Vec<PathBuf>,
    /// The merged table.
    #[arg(long, short, value_name = "FILE")]
    out: PathBuf,
}

fn shard_of(p: &Path) -> Option<(usize, usize)> {
    let name = p.file_name()?.to_str()?;
    let rest = &name[name.find(".shard-")? + 7..];
    let (k, rest) = rest.split_once("-of-")?;
    let n = rest.split('.').next()?;
    Some((k.parse().ok()?, n.parse().ok()?))
}

/// A shard table's identity line.
#[derive(Clone, Debug, PartialEq, Eq)]
struct Identity {
    script: String,
    seed: String,
    jobs: usize,
    shard: (usize, usize),
}

/// One shard table, read and checked on its own.
struct Shard {
    file: PathBuf,
    id: Identity,
    header: String,
    rows: Vec<(usize, String)>,
}

fn identity(line: &str, f: &str) -> Result<Identity, String> {
    let bad = |what: &str| {
        format!("{f}:1: {what}; a shard table starts with `{SHARD_MAGIC} {SHARD_VERSION} script=… seed=… jobs=… shard=K/N` (written by `dasmat run --shard K/N`; see docs/file-formats.md)")
    };
    let rest = line
        .strip_prefix(SHARD_MAGIC)
        .ok_or_else(|| bad("no batch identity line"))?;
    let mut words = rest.split_whitespace();
    match words.next() {
        Some(v) if v == SHARD_VERSION.to_string() => {}
        Some(v) => return Err(bad(&format!("version {v} is not supported"))),
        None => return Err(bad("no version")),
    }
    let (mut script, mut seed, mut jobs, mut shard) = (None, None, None, None);
    for w in words {
        let (k, v) = w
            .split_once('=')
            .ok_or_else(|| bad(&format!("`{w}` is not KEY=VALUE")))?;
        match k {
            "script" => script = Some(v.to_string()),
            "seed" => seed = Some(v.to_string()),
            "jobs" => {
                jobs = Some(
                    v.parse::<usize>()
                        .map_err(|_| bad(&format!("jobs=`{v}` is not a count")))?,
                )
            }
            "shard" => {
                let (a, b) = v
                    .split_once('/')
                    .ok_or_else(|| bad(&format!("shard=`{v}` is not K/N")))?;
                let (a, b) = (
                    a.parse::<usize>()
                        .map_err(|_| bad(&format!("shard=`{v}` is not K/N")))?,
                    b.parse::<usize>()
                        .map_err(|_| bad(&format!("shard=`{v}` is not K/N")))?,
                );
                if a == 0 || a > b {
                    return Err(bad(&format!("shard={v} is not 1 ≤ K ≤ N")));
                }
                shard = Some((a, b));
            }
            _ => return Err(bad(&format!("unknown field `{k}`"))),
        }
    }
    Ok(Identity {
        script: script.ok_or_else(|| bad("no script="))?,
        seed: seed.ok_or_else(|| bad("no seed="))?,
        jobs: jobs.ok_or_else(|| bad("no jobs="))?,
        shard: shard.ok_or_else(|| bad("no shard="))?,
    })
}

fn read_shard(file: &Path) -> Result<Shard, String> {
    let f = file.display().to_string();
    let (k_name, n_name) =
        shard_of(file).ok_or_else(|| format!("{f}: not a shard table (expected NAME.shard-K-of-N.csv)"))?;
    let text = std::fs::read_to_string(file).map_err(|e| format!("cannot read {f}: {e}"))?;
    let id = identity(text.lines().next().unwrap_or(""), &f)?;
    let cut = || {
        format!("{f}: the table has no end line (`# end rows=… crc32c=…`): the shard's run did not finish or the file was cut; run the shard again")
    };
    if !text.ends_with('\n') {
        return Err(cut());
    }
    let body_end = text[..text.len() - 1].rfind('\n').map(|i| i + 1).ok_or_else(cut)?;
    let (body, end) = (&text[..body_end], text[body_end..].trim_end());
    let end = end.strip_prefix("# end ").ok_or_else(cut)?;
    let (mut rows_said, mut crc_said) = (None, None);
    for w in end.split_whitespace() {
        match w.split_once('=') {
            Some(("rows", v)) => rows_said = v.parse::<usize>().ok(),
            Some(("crc32c", v)) => crc_said = u32::from_str_radix(v, 16).ok(),
            _ => {}
        }
    }
    let (rows_said, crc_said) = (rows_said.ok_or_else(cut)?, crc_said.ok_or_else(cut)?);
    let crc = dasmat_core::link::crc32c(body.as_bytes());
    if crc != crc_said {
        return Err(format!(
            "{f}: the checksum does not match (crc32c {crc:08x}, the end line says {crc_said:08x}): the table was changed or damaged after its run; run the shard again"
        ));
    }
    let mut lines = body.lines();
    lines.next();
    if id.shard != (k_name, n_name) {
        return Err(format!(
            "{f}: the file name says shard {k_name} of {n_name}, its identity line says shard {} of {}",
            id.shard.0, id.shard.1
        ));
    }
    let header = lines
        .next()
        .ok_or_else(|| format!("{f}:2: no column header"))?
        .to_string();
    let width = header.split(',').count();
    let (k, n) = id.shard;
    let mut rows = vec![];
    for (i, l) in lines.enumerate() {
        let at = i + 3;
        let job = l
            .split(',')
            .next()
            .and_then(|j| j.parse::<usize>().ok())
            .ok_or_else(|| format!("{f}:{at}: no job number"))?;
        if job >= id.jobs {
            return Err(format!(
                "{f}:{at}: job {job}, but the batch has {} jobs (0 to {})",
                id.jobs,
                id.jobs.saturating_sub(1)
            ));
        }
        if job % n != k - 1 {
            return Err(format!(
                "{f}:{at}: job {job} belongs to shard {} of {n}, not to this shard {k} (shard K runs the jobs j with j mod N = K − 1)",
                job % n + 1
            ));
        }
        // The status is the last field, quoted; numbers before it hold no commas.
        let fields = l.rsplit_once(",\"").map(|(a, _)| a.split(',').count() + 1).unwrap_or(0);
        if fields != width {
            return Err(format!("{f}:{at}: {fields} fields, the header has {width}"));
        }
        rows.push((job, l.to_string()));
    }
    if rows.len() != rows_said {
        return Err(format!("{f}: {} rows, the end line says {rows_said}", rows.len()));
    }
    let mut jobs: Vec<usize> = rows.iter().map(|r| r.0).collect();
    jobs.sort_unstable();
    if let Some(w) = jobs.windows(2).find(|w| w[0] == w[1]) {
        return Err(format!("{f}: job {} appears twice", w[0]));
    }
    let expected: Vec<usize> = (k - 1..id.jobs).step_by(n).collect();
    if let Some(j) = expected.iter().find(|j| jobs.binary_search(j).is_err()) {
        return Err(format!(
            "{f}: job {j} is missing (shard {k} of {n} of a batch of {} jobs runs jobs {}); run the shard again",
            id.jobs,
            if expected.len() > 4 {
                format!("{}, {}, … {}", expected[0], expected[1], expected[expected.len() - 1])
            } else {
                expected.iter().map(|j| j.to_string()).collect::<Vec<_>>().join(", ")
            }
        ));
    }
    Ok(Shard {
        file: file.to_path_buf(),
        id,
        header,
        rows,
    })
}

/// Merges the shards, checking each shard's identity, end line and checksum, that all come
/// from the same batch, that every shard is there once, and that every job is in its own
/// shard exactly once. Nothing is written unless all of that holds.
pub fn run(a: &Args) -> Result<(), String> {
    let shards = a.files.iter().map(|f| read_shard(f)).collect::<Result<Vec<_>, _>>()?;
    let first = &shards[0];
    let f0 = first.file.display();
    for s in &shards[1..] {
        let f = s.file.display();
        let (x, y) = (&first.id, &s.id);
        let differ = |what: &str, a: &dyn std::fmt::Display, b: &dyn std::fmt::Display| {
            format!("{f}: from another batch than {f0}: its {what} is {b}, {f0}'s is {a}")
        };
        if x.seed != y.seed {
            return Err(differ("seed", &x.seed, &y.seed));
        }
        if x.jobs != y.jobs {
            return Err(differ("job count", &x.jobs, &y.jobs));
        }
        if x.shard.1 != y.shard.1 {
            return Err(differ("shard count", &x.shard.1, &y.shard.1));
        }
        if x.script != y.script {
            return Err(differ(
                "script (text, arguments, --wind, --turbulence; crc32c)",
                &x.script,
                &y.script,
            ));
        }
        if s.header != first.header {
            return Err(format!("{f}: its columns differ from those of {f0}"));
        }
    }
    let n = first.id.shard.1;
    for k in 1..=n {
        let these: Vec<&Shard> = shards.iter().filter(|s| s.id.shard.0 == k).collect();
        match these.len() {
            0 => return Err(format!("shard {k} of {n} is missing (give all {n} shard tables)")),
            1 => {}
            _ => {
                return Err(format!(
                    "shard {k} of {n} is given twice: {} and {}",
                    these[0].file.display(),
                    these[1].file.display()
                ))
            }
        }
    }
    let mut rows: Vec<&(usize, String)> = shards.iter().flat_map(|s| &s.rows).collect();
    rows.sort_by_key(|r| r.0);
    let mut text = first.header.clone();
    text.push('\n');
    for (_, r) in &rows {
        text.push_str(r);
        text.push('\n');
    }
    crate::fileio::write_text(&a.out, &text)?;
    println!("merged {} shards, {} jobs, into {}", n, rows.len(), a.out.display());
    Ok(())
}

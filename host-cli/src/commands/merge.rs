//! `dasmat merge`: joins the tables of a sharded batch (`NAME.shard-K-of-N.csv`) into one.

use std::path::PathBuf;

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

fn shard_of(p: &std::path::Path) -> Option<(usize, usize)> {
    let name = p.file_name()?.to_str()?;
    let rest = &name[name.find(".shard-")? + 7..];
    let (k, rest) = rest.split_once("-of-")?;
    let n = rest.split('.').next()?;
    Some((k.parse().ok()?, n.parse().ok()?))
}

/// Merges the shards, checking that every shard is there once, the headers agree, and every
/// job appears exactly once.
pub fn run(a: &Args) -> Result<(), String> {
    let mut header: Option<String> = None;
    let mut rows: Vec<(usize, String)> = vec![];
    let mut shards = vec![];
    for f in &a.files {
        let (k, n) = shard_of(f)
            .ok_or_else(|| format!("{}: not a shard table (expected NAME.shard-K-of-N.csv)", f.display()))?;
        shards.push((k, n, f.clone()));
        let text = std::fs::read_to_string(f).map_err(|e| format!("cannot read {}: {e}", f.display()))?;
        let mut lines = text.lines();
        let h = lines
            .next()
            .ok_or_else(|| format!("{}: empty", f.display()))?
            .to_string();
        match &header {
            None => header = Some(h),
            Some(h0) if *h0 != h => return Err(format!("{}: its columns differ from the other shards'", f.display())),
            _ => {}
        }
        for (i, l) in lines.enumerate().filter(|(_, l)| !l.trim().is_empty()) {
            let job = l
                .split(',')
                .next()
                .and_then(|j| j.parse::<usize>().ok())
                .ok_or_else(|| format!("{}:{}: no job number", f.display(), i + 2))?;
            rows.push((job, l.to_string()));
        }
    }
    let n = shards[0].1;
    if shards.iter().any(|s| s.1 != n) {
        return Err("the files come from batches split into different numbers of shards".into());
    }
    for k in 1..=n {
        match shards.iter().filter(|s| s.0 == k).count() {
            0 => return Err(format!("shard {k} of {n} is missing")),
            1 => {}
            _ => return Err(format!("shard {k} of {n} is given twice")),
        }
    }
    rows.sort_by_key(|r| r.0);
    if let Some(w) = rows.windows(2).find(|w| w[0].0 == w[1].0) {
        return Err(format!("job {} appears twice", w[0].0));
    }
    if let Some((i, r)) = rows.iter().enumerate().find(|(i, r)| r.0 != *i) {
        return Err(format!("job {i} is missing (the next is {})", r.0));
    }
    let mut text = header.unwrap_or_default();
    text.push('\n');
    for (_, r) in &rows {
        text.push_str(r);
        text.push('\n');
    }
    crate::sim::record::write_text(&a.out, &text)?;
    println!("merged {} shards, {} jobs, into {}", n, rows.len(), a.out.display());
    Ok(())
}

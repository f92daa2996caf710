//! `dasmat replay FILE`: re-runs a recorded flight-computer-in-the-loop session against its
//! recorded commands; the trajectory is the original's, bit for bit.

use crate::hil::record::{read, ReadOptions};
use crate::hil::replay::replay_recording;
use std::path::PathBuf;

/// Flags of `dasmat replay`.
#[derive(clap::Args)]
pub struct Args {
    /// A recording written by a run with `record` in its link settings.
    file: PathBuf,
    /// CSV file for the replayed trajectory.
    #[arg(long, short, value_name = "FILE")]
    out: PathBuf,
    /// Replay a recording that stops early (the run failed or was killed) or is damaged, up to
    /// its last intact recorded command.
    #[arg(long)]
    partial: bool,
    /// Replay a version-1 recording, which carries no checksums (its damage cannot be seen).
    #[arg(long)]
    unverified: bool,
}

/// Replays the recording.
pub fn run(a: &Args) -> Result<(), String> {
    let rec = read(
        &a.file,
        ReadOptions {
            partial: a.partial,
            unverified: a.unverified,
        },
    )?;
    if let Some(d) = &rec.damage {
        eprintln!(
            "warning: {d}; replaying the {} control samples before it",
            rec.applied.len()
        );
    }
    if rec.applied.is_empty() {
        return Err(format!(
            "{}: the recording holds no applied command to replay",
            a.file.display()
        ));
    }
    replay_recording(&rec, Some(a.out.clone()))?;
    println!(
        "replayed {} control samples{} ({} frames sent, {} received) from {} into {}",
        rec.applied.len(),
        match (rec.complete, &rec.damage) {
            (true, _) => "",
            (false, None) => " (partial recording)",
            (false, Some(_)) => " (partial recording, up to its damage)",
        },
        rec.frames.0,
        rec.frames.1,
        a.file.display(),
        a.out.display()
    );
    Ok(())
}

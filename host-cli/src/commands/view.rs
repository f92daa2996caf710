//! `dasmat view RUN…`: writes one self-contained HTML page that replays the flight (see
//! [`crate::view`]).

use crate::view::input::{read_all, HilOptions};
use crate::view::page::{html, Options};
use std::path::PathBuf;

/// Flags of `dasmat view`.
#[derive(clap::Args)]
pub struct Args {
    /// What to replay: a results CSV (`t [s],name [unit],…`), a `.hil` recording, or a batch:
    /// several run CSVs or a folder of them, with the batch table (`job,…,status`) for the
    /// jobs' parameters and metrics.
    #[arg(required = true, value_name = "RUN")]
    runs: Vec<PathBuf>,
    /// The HTML file to write (default: the first RUN with `.html`).
    #[arg(long, short, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Signals to plot, synchronised with the replay, comma-separated (default: V, alpha,
    /// theta, phi, H and the surface deflections, where recorded).
    #[arg(long, value_delimiter = ',', value_name = "A,B,C")]
    signals: Vec<String>,
    /// The page's title (default: the first run's file name).
    #[arg(long)]
    title: Option<String>,
    /// Draw the runway of the navigation aids even without ILS outputs in the data.
    #[arg(long, conflicts_with = "no_runway")]
    runway: bool,
    /// Never draw the runway.
    #[arg(long)]
    no_runway: bool,
    /// Resolution of the drawn lines: the samples are drawn through min–max decimation into
    /// this many spans (all samples stay in the page for the instruments and the cursor).
    #[arg(long, default_value_t = 1500, value_name = "N")]
    draw_points: usize,
    /// A `.hil` recording that stops early or is damaged: view it up to its last intact
    /// command (as `dasmat replay --partial`).
    #[arg(long)]
    partial: bool,
    /// A version-1 `.hil` recording, without checksums (as `dasmat replay --unverified`).
    #[arg(long)]
    unverified: bool,
}

/// Writes the page.
pub fn run(a: &Args) -> Result<(), String> {
    crate::view::libs::require()?;
    if !(10..=1_000_000).contains(&a.draw_points) {
        return Err(format!(
            "--draw-points {}: give between 10 and 1000000 (about the drawn width in pixels; 1500 by default)",
            a.draw_points
        ));
    }
    let (runs, _table) = read_all(
        &a.runs,
        HilOptions {
            partial: a.partial,
            unverified: a.unverified,
        },
    )?;
    let first = &a.runs[0];
    let out = a.out.clone().unwrap_or_else(|| {
        let mut p = first.clone();
        if p.is_dir() {
            p = p.join("view.html");
        } else {
            p.set_extension("html");
        }
        p
    });
    let title = a.title.clone().unwrap_or_else(|| {
        first
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_else(|| "dasmat view".into())
    });
    let page = html(
        &runs,
        &Options {
            title,
            signals: a.signals.clone(),
            runway: match (a.runway, a.no_runway) {
                (true, _) => Some(true),
                (_, true) => Some(false),
                _ => None,
            },
            buckets: a.draw_points,
        },
    )?;
    crate::fileio::write_text(&out, &page)?;
    let samples: usize = runs.iter().map(|r| r.time.len()).sum();
    if page.len() > 200_000_000 {
        eprintln!(
            "note: the page is {:.0} MB; a browser opens it slowly: record less often or fewer signals for viewing",
            page.len() as f64 / 1e6
        );
    }
    println!(
        "wrote {} ({:.1} MB): {} run{}, {} samples",
        out.display(),
        page.len() as f64 / 1e6,
        runs.len(),
        if runs.len() == 1 { "" } else { "s" },
        samples
    );
    Ok(())
}

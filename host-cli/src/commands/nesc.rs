//! `dasmat nesc`: NASA's NESC six-degree-of-freedom check cases 1–16 on the rotating Earth,
//! each output's largest distance outside the participants' spread, CSV and overlay plots.

use crate::fileio::write_atomic;
use crate::nesc::case::Case;
use crate::nesc::report::{distances_json, write_csv, write_plots};
use crate::nesc::run::fly;
use crate::nesc::spread::{distance, read_participants};
use crate::nesc::vehicle::NescVehicle;
use dasmat_core::outputs::nesc::NESC_OUTPUTS;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Flags of `dasmat nesc`.
#[derive(clap::Args)]
pub struct Args {
    /// Only this case (its number: 1, 01, 9, 13.1 or 13p1, …); repeat for several. Default: every
    /// case file.
    #[arg(long)]
    case: Vec<String>,
    /// Folder of the case files (caseNN.toml).
    #[arg(long, default_value = "scripts/nesc")]
    cases: PathBuf,
    /// Folder of the NESC data: `models/` (the DAVE-ML vehicles) and `cases/` (the
    /// participants' trajectories).
    #[arg(long, default_value = "tests/data/nesc")]
    data: PathBuf,
    /// Output folder: caseNN/ with the CSV, the plots and distances.json, and summary.json.
    #[arg(long, default_value = "scripts/out/nesc")]
    out: PathBuf,
    /// Skip the plots (CSV and distances only).
    #[arg(long)]
    no_plots: bool,
}

fn case_files(dir: &Path, wanted: &[String]) -> Result<Vec<(String, PathBuf)>, String> {
    if !dir.is_dir() {
        return Err(format!(
            "{}: no such folder; give the folder of the case files with --cases (scripts/nesc in the repository)",
            dir.display()
        ));
    }
    let mut all: Vec<(String, PathBuf)> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter_map(|p| {
            let n = p
                .file_name()?
                .to_str()?
                .strip_prefix("case")?
                .strip_suffix(".toml")?
                .to_string();
            Some((n, p))
        })
        .collect();
    all.sort();
    if wanted.is_empty() {
        return Ok(all);
    }
    let mut out = vec![];
    for w in wanted {
        let key = case_key(w).ok_or_else(|| format!("--case {w}: give a case number (1, 09, 13.1, 13p2, 15…)"))?;
        let hit = all.iter().find(|(n, _)| case_key(n).as_deref() == Some(key.as_str()));
        match hit {
            Some(c) => out.push(c.clone()),
            None => {
                let have: Vec<&str> = all.iter().map(|(n, _)| n.as_str()).collect();
                return Err(format!(
                    "--case {w}: no case{key}.toml in {}; the cases there are {}",
                    dir.display(),
                    have.join(", ")
                ));
            }
        }
    }
    Ok(out)
}

/// A case's number in one spelling: `1`, `01` → `01`; `13.1`, `13p1`, `13P1` → `13p1`. `None`
/// when it is not a number.
fn case_key(n: &str) -> Option<String> {
    let lower = n.trim().to_ascii_lowercase().replace('.', "p");
    let (major, minor) = match lower.split_once('p') {
        Some((a, b)) => (a.to_string(), Some(b.to_string())),
        None => (lower.clone(), None),
    };
    let major: u32 = major.parse().ok()?;
    match minor {
        None => Some(format!("{major:02}")),
        Some(m) => {
            let m: u32 = m.parse().ok()?;
            Some(format!("{major:02}p{m}"))
        }
    }
}

/// Flies a case of the built-in F-16 (`aircraft/f16.toml`), trimmed straight and level on the
/// rotating Earth.
fn fly_aircraft(case: &Case, models: &Path, quiet: bool) -> Result<crate::nesc::run::Trajectory, String> {
    use crate::model::AnyAircraft;
    use crate::nesc::aircraft_loads::FlatModelLoads;
    let trim = case
        .file
        .trim
        .as_ref()
        .ok_or("the F-16 cases are trimmed: give [trim] true_airspeed_kt (or _ft_s) and course_deg")?;
    let (_, ac) = crate::aircraft::load(&crate::aircraft::builtin_dir().join("f16.toml"))?;
    let AnyAircraft::Data0(ac) = ac else {
        return Err("aircraft/f16.toml: expected no engine states".into());
    };
    let v = trim
        .true_airspeed()
        .ok_or("[trim]: give one of true_airspeed_kt and true_airspeed_ft_s")?;
    let t = crate::nesc::trim::trim_level(&ac, &case.earth, &case.position, v, trim.course_deg.to_radians())?;
    if !quiet {
        println!("  trimmed on the rotating Earth: residual {:.2e}", t.residual);
    }
    let mass = ac
        .evaluate(
            &[
                v,
                0.05,
                0.0,
                0.0,
                0.0,
                0.0,
                0.0,
                0.05,
                0.0,
                0.0,
                0.0,
                case.position.height,
            ],
            &t.u,
            &dasmat_core::wind::WindInput::CALM,
        )
        .map_err(|e| e.to_string())?
        .mass;
    match &case.file.autopilot {
        None => fly(case, &t.state, mass, &FlatModelLoads { aircraft: &ac, u: t.u }),
        Some(a) => {
            let (traj, outside) = crate::nesc::autopilot::fly_closed_loop(case, a, models, &ac, &t.state, mass, &t.u)?;
            if outside > 0 && !quiet {
                println!("  the law looked a table up outside its breakpoints at {outside} samples (end values held)");
            }
            Ok(traj)
        }
    }
}

/// Flies one case (its file at `path`; the vehicles' DAVE-ML files in `models`).
fn fly_case(case: &Case, path: &Path, models: &Path, quiet: bool) -> Result<crate::nesc::run::Trajectory, String> {
    if case.file.vehicle == "f16" {
        fly_aircraft(case, models, quiet).map_err(|e| format!("{}: {e}", path.display()))
    } else {
        let vehicle = NescVehicle::load(models, &case.file.vehicle, &case.file.set, case.file.airspeed_floor)?;
        let state = case
            .state
            .ok_or_else(|| format!("{}: [trim] is for the F-16 (vehicle = \"f16\")", path.display()))?;
        fly(case, &state, vehicle.mass, &vehicle)
    }
}

/// Flies every case file of `cases` (the data folder as `--data`), writing nothing: (cases,
/// RK4 steps, wall time in s). For `dasmat bench`.
pub fn fly_suite(cases: &Path, data: &Path) -> Result<(usize, usize, f64), String> {
    let files = case_files(cases, &[])?;
    let models = data.join("models");
    let started = Instant::now();
    let mut steps = 0;
    for (number, path) in &files {
        let case = Case::load(path, number)?;
        steps += fly_case(&case, path, &models, true)?.steps;
    }
    Ok((files.len(), steps, started.elapsed().as_secs_f64()))
}

/// Runs the cases.
pub fn run(a: &Args) -> Result<(), String> {
    let cases = case_files(&a.cases, &a.case)?;
    if cases.is_empty() {
        return Err(format!("{}: no caseNN.toml files", a.cases.display()));
    }
    let models = a.data.join("models");
    let started = Instant::now();
    let mut summary = vec![];
    let mut steps = 0usize;
    for (number, path) in &cases {
        let case = Case::load(path, number)?;
        let t0 = Instant::now();
        let traj = fly_case(&case, path, &models, false)?;
        let flown = t0.elapsed().as_secs_f64();
        steps += traj.steps;
        let ref_dir = a.data.join("cases").join(&case.file.reference);
        let participants = if ref_dir.is_dir() {
            read_participants(&ref_dir)?
        } else {
            vec![]
        };
        let dir = a.out.join(format!("case{number}"));
        write_csv(&dir.join(format!("case{number}.csv")), &traj)?;
        let mut distances = vec![];
        for (k, o) in NESC_OUTPUTS.iter().enumerate() {
            let ours: Vec<f64> = traj.rows.iter().map(|r| r[k]).collect();
            if let Some(d) = distance(o.name, &traj.time, &ours, &participants) {
                distances.push(d);
            }
        }
        let plots = if a.no_plots {
            0
        } else {
            write_plots(&dir, &format!("case {number}"), &traj, &participants)?
        };
        let json = distances_json(number, &distances);
        write_atomic(
            &dir.join("distances.json"),
            serde_json::to_string_pretty(&json)
                .map_err(|e| e.to_string())?
                .as_bytes(),
        )
        .map_err(|e| format!("{}: {e}", dir.display()))?;
        summary.push(json);
        println!(
            "case {number}: {} ({} steps in {:.3} s; {} participants; {plots} plots in {})",
            case.file.title,
            traj.steps,
            flown,
            participants.len(),
            dir.display()
        );
        if participants.is_empty() {
            println!("  held back: no participants' trajectories to compare with");
            continue;
        }
        let outside = distances.iter().filter(|d| d.largest > 0.0).count();
        println!(
            "  {} outputs compared, {} inside the spread throughout, {outside} outside:",
            distances.len(),
            distances.len() - outside
        );
        println!(
            "  {:<34} {:>4} {:>13} {:>8} {:>13} {:>13}",
            "output", "n", "distance", "at (s)", "spread there", "|value| max"
        );
        for d in &distances {
            println!(
                "  {:<34} {:>4} {:>13.4e} {:>8.2} {:>13.4e} {:>13.4e}",
                d.name, d.participants, d.largest, d.at, d.width, d.scale
            );
        }
    }
    let wall = started.elapsed().as_secs_f64();
    println!(
        "{} cases, {steps} RK4 steps, wall time {wall:.2} s (plots and files included)",
        cases.len()
    );
    let all = serde_json::json!({"cases": summary, "wall_time_s": wall, "steps": steps});
    let path = a.out.join("summary.json");
    write_atomic(
        &path,
        serde_json::to_string_pretty(&all)
            .map_err(|e| e.to_string())?
            .as_bytes(),
    )
    .map_err(|e| format!("{}: {e}", path.display()))
}

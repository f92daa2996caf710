//! `dasmat linearize`: A, B, C, D about a trim or a saved operating point, and the modes.

use super::trim::Condition;
use crate::aircraft;
use crate::dispatch;
use crate::fileio::{num, write_csv, write_json};
use crate::files::linear_model::LinearModelFile;
use crate::files::operating_point::{describe, OperatingPoint};
use crate::model::Model;
use dasmat_core::linearize::{LATERAL_STATES, LONGITUDINAL_STATES};
use dasmat_core::modes::analyse;
use dasmat_core::outputs::{SignalId, SIGNALS};
use std::path::PathBuf;

/// Flags of `dasmat linearize`.
#[derive(clap::Args)]
pub struct Args {
    /// Linearize about this operating-point file (from `dasmat trim --out`) instead of trimming.
    #[arg(long, value_name = "FILE")]
    from: Option<PathBuf>,
    #[command(flatten)]
    condition: Condition,
    /// Observation outputs for C and D, comma-separated catalogue names (`dasmat signals`).
    #[arg(long, value_delimiter = ',', value_name = "NAMES")]
    outputs: Vec<String>,
    /// Save the linear model to this JSON file (schema: docs/file-formats.md).
    #[arg(long, value_name = "FILE")]
    out: Option<PathBuf>,
    /// Also write A.csv, B.csv, C.csv, D.csv (and the decoupled models) into this folder.
    #[arg(long, value_name = "DIR")]
    csv_dir: Option<PathBuf>,
    /// Print the decoupled longitudinal and lateral models too.
    #[arg(long)]
    decoupled: bool,
    #[command(flatten)]
    mat: super::mat_out::MatOut,
}

fn parse_outputs(names: &[String]) -> Result<Vec<SignalId>, String> {
    let all: Vec<&str> = SIGNALS.iter().map(|s| s.name).collect();
    names
        .iter()
        .filter(|n| !n.trim().is_empty())
        .map(|n| {
            dasmat_core::outputs::find(n.trim()).map(|s| s.id).ok_or_else(|| {
                format!(
                    "--outputs: unknown signal `{n}`{}; `dasmat signals` lists them",
                    crate::names::suggest(n, &all)
                )
            })
        })
        .collect()
}

fn print_matrix(name: &str, rows: &[String], cols: &[String], m: &[Vec<f64>]) {
    println!("\n  {name}");
    print!("    {:>8}", "");
    for c in cols {
        print!(" {:>11}", c);
    }
    println!();
    for (r, row) in rows.iter().zip(m) {
        print!("    {:>8}", r);
        for v in row {
            print!(" {:>11.4e}", v);
        }
        println!();
    }
}

/// Runs `dasmat linearize`.
pub fn run(a: &Args) -> Result<(), String> {
    let name = match &a.from {
        // The file names its aircraft (and the definition file of one loaded from a file).
        Some(path) => match crate::fileio::extension(path).as_str() {
            // FDC's files hold the Beaver (or the aircraft given with --aircraft).
            "tri" | "lin" => a.condition.aircraft.clone(),
            "mat" => crate::files::mat_layout::text_or(
                &crate::fileio::mat::read(path)?,
                "aircraft",
                &a.condition.aircraft,
                &path.display().to_string(),
            )?,
            _ => {
                let op = crate::fileio::read_json::<OperatingPoint>(path, crate::files::operating_point::FORMAT)?;
                match op.aircraft_file {
                    Some(f) if std::path::Path::new(&f).is_file() => f,
                    _ => op.aircraft,
                }
            }
        },
        None => a.condition.aircraft.clone(),
    };
    let any = aircraft::lookup(&name)?;
    dispatch!(&any, ac => run_with(ac.as_ref(), a))
}

/// Largest rate of a steady flight's steady states (V, α, β, p, q, r, θ, φ and the engine
/// states) that still counts as a trim: what the trim solver leaves is far below it.
const STEADY: f64 = 1e-6;

/// A warning when `xdot` is not a steady flight's (issue 38, item 14): the model is then
/// linearized about a point the aircraft moves away from. Heading, position and height may
/// change in a steady turn or climb and are not looked at.
fn unsteady<A: Model<N, M>, const N: usize, const M: usize>(ac: &A, xdot: &[f64; N]) -> Option<String> {
    let steady = (0..N).filter(|i| !matches!(i, 6 | 9 | 10 | 11));
    let (i, r) = steady
        .map(|i| (i, xdot[i].abs()))
        .fold((0, 0.0), |b, c| if c.1 > b.1 || c.1.is_nan() { c } else { b });
    (r.is_nan() || r > STEADY).then(|| {
        format!(
            "warning: this point is not a steady flight: d{}/dt = {:.3e} {}/s (more than {STEADY:e}); the linear model holds about a point the aircraft leaves. Trim first (dasmat trim … --out op.json, then --from op.json)",
            ac.state_name(i),
            xdot[i],
            ac.state_unit(i)
        )
    })
}

fn run_with<A: Model<N, M>, const N: usize, const M: usize>(ac: &A, a: &Args) -> Result<(), String> {
    a.mat.validate("lin")?;
    let (x, u, condition) = match &a.from {
        Some(path) => {
            let op = OperatingPoint::load(path, ac)?;
            (op.x(), op.u(), format!("{} (from {})", op.condition, path.display()))
        }
        None => {
            let req = a.condition.request(ac)?;
            let t = ac.trim(&req).map_err(|e| format!("trim failed: {e}"))?;
            (t.x, t.u, describe(&req))
        }
    };
    let outputs = parse_outputs(&a.outputs)?;
    let hl = ac
        .linearize_outputs(&x, &u, &outputs)
        .map_err(|e| format!("linearization failed: {e}"))?;
    let full = &hl.base;
    let modes = analyse(&full.a).map_err(|e| format!("eigenvalues failed: {e:?}"))?;
    let mut file = LinearModelFile::new(ac, &hl, &modes);
    // A point outside the aircraft's data envelope is linearized, and said so (here and in
    // the file).
    let mut envelope = crate::envelope::EnvelopeLog::default();
    if let Ok(e) = ac.evaluate(&x, &u, &dasmat_core::wind::WindInput::CALM) {
        envelope.observe(0.0, e.envelope, &x, &u, &ac.envelope(), ac.controls());
        if let Some(w) = unsteady(ac, &e.xdot) {
            eprintln!("{w}");
        }
    }
    if envelope.first.is_some() {
        file.envelope = Some(envelope.to_json());
    }
    let tc = ac.trim_controls().ok_or("this aircraft names no trim controls")?;
    let (along, blong) = full.longitudinal(&tc);
    let (alat, blat) = full.lateral(&tc);
    let names = |idx: &[usize]| idx.iter().map(|&i| ac.state_name(i).to_string()).collect::<Vec<_>>();
    let cname = |i: Option<usize>| {
        i.map(|i| ac.controls()[i].name.to_string())
            .unwrap_or_else(|| "-".into())
    };
    let long_in = vec![cname(Some(tc.elevator)), cname(tc.power)];
    let lat_in = vec![cname(Some(tc.aileron)), cname(Some(tc.rudder))];
    let rows6 = |m: &[[f64; 6]; 6]| m.iter().map(|r| r.to_vec()).collect::<Vec<_>>();
    let rows2 = |m: &[[f64; 2]; 6]| m.iter().map(|r| r.to_vec()).collect::<Vec<_>>();
    // Files first, then the report: a reader of stdout that goes away (`| head -1`) must not
    // cost a file.
    let mut saved = vec![];
    if let Some(path) = &a.out {
        write_json(path, &file)?;
        saved.push(format!("\nsaved the linear model to {}", path.display()));
    }
    if let Some(path) = a.mat.write_linear_model(&file)? {
        saved.push(format!(
            "saved the linear model to {} (MATLAB: {})",
            path.display(),
            super::mat_out::matlab_load(&path)
        ));
    }
    if let Some(dir) = &a.csv_dir {
        let mut written = file.write_csv_matrices(dir)?;
        for (name, a6, b2, st, inp) in [
            ("long", &along, &blong, &LONGITUDINAL_STATES, &long_in),
            ("lat", &alat, &blat, &LATERAL_STATES, &lat_in),
        ] {
            let sn = names(st);
            for (m, cols, tag) in [(rows6(a6), sn.clone(), "A"), (rows2(b2), inp.clone(), "B")] {
                let header: Vec<String> = std::iter::once(format!("{tag}_{name}\\col")).chain(cols).collect();
                let body: Vec<Vec<String>> = m
                    .iter()
                    .zip(&sn)
                    .map(|(r, rn)| std::iter::once(rn.clone()).chain(r.iter().map(|v| num(*v))).collect())
                    .collect();
                let path = dir.join(format!("{tag}_{name}.csv"));
                write_csv(&path, &header, &body)?;
                written.push(path);
            }
        }
        if outputs.is_empty() {
            saved.push(
                "C.csv and D.csv have no rows: no --outputs were given (e.g. --outputs nz,alpha; `dasmat signals` lists them)"
                    .into(),
            );
        }
        saved.push(format!(
            "wrote {}",
            written
                .iter()
                .map(|p| p.display().to_string())
                .collect::<Vec<_>>()
                .join(", ")
        ));
    }
    println!("Linear model of the {} about: {condition}", ac.name());
    if let Some(s) = envelope.summary() {
        println!("  warning: the point is {}", s.replace(" from t = 0.000 s", ""));
    }
    print_matrix("A", &file.states.names, &file.states.names, &file.a);
    print_matrix("B", &file.states.names, &file.inputs.names, &file.b);
    if !outputs.is_empty() {
        print_matrix("C", &file.outputs.names, &file.states.names, &file.c);
        print_matrix("D", &file.outputs.names, &file.inputs.names, &file.d);
    }
    if a.decoupled {
        print_matrix(
            "A longitudinal",
            &names(&LONGITUDINAL_STATES),
            &names(&LONGITUDINAL_STATES),
            &rows6(&along),
        );
        print_matrix("B longitudinal", &names(&LONGITUDINAL_STATES), &long_in, &rows2(&blong));
        print_matrix(
            "A lateral",
            &names(&LATERAL_STATES),
            &names(&LATERAL_STATES),
            &rows6(&alat),
        );
        print_matrix("B lateral", &names(&LATERAL_STATES), &lat_in, &rows2(&blat));
    }
    println!(
        "\n  modes (of all {N} states; xe, ye and psi in still air are pure integrators, H is kept: `dasmat modes FILE --states fdc8` gives FDC's 8-state modes)"
    );
    for m in &file.modes {
        println!("    {}", m.line());
    }
    for line in saved {
        println!("{line}");
    }
    Ok(())
}

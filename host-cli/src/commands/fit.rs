//! `dasmat fit`: identifies an aircraft's aerodynamic model from flight data (CSV files) and
//! writes it as an aircraft definition file, with a report (JSON and text) and plots.

use crate::fit::data::{parse_map, FlightData, MapEntry};
use crate::fit::equation_error::{default_candidates, EeOptions};
use crate::fit::model::{Monomial, Template};
use crate::fit::{self, model_file, parse_axes, parse_param, validate, FitRequest, Method};
use std::path::{Path, PathBuf};

/// Flags of `dasmat fit`.
#[derive(clap::Args)]
#[command(after_help = "Example (the Beaver identified from two manoeuvres, a third held out):
  dasmat fit m1.csv m2.csv --validate m3.csv --aircraft beaver-file --out fit
A CSV from another system, its columns mapped to the standard channels (SI units, radians):
  dasmat fit flight.csv --map 't=Time,alpha=AOA_deg*0.0174533,q=Q_dps*0.0174533,...'")]
pub struct Args {
    /// Flight data to fit: CSV files (the project's own, `t [s],alpha [rad],...`, or any with
    /// `--map`), one manoeuvre each, fitted together.
    #[arg(required = true, value_name = "CSV")]
    data: Vec<PathBuf>,
    /// Held-out manoeuvres to predict with the fitted model (Theil's inequality, residuals).
    #[arg(long, value_delimiter = ',', value_name = "CSV")]
    validate: Vec<PathBuf>,
    /// The template: a definition file (or built-in name) whose polynomial is fitted; its
    /// propulsion, mass and geometry are taken as known.
    #[arg(long, default_value = "beaver-file", value_name = "FILE|NAME")]
    aircraft: String,
    /// Column map `CHANNEL=COLUMN*SCALE,…` (the scale optional; channels: t, V, alpha, beta, p, q, r, phi, theta,
    /// psi, H, Ax, Ay, Az and the controls by name).
    #[arg(long, value_name = "MAP")]
    map: Option<String>,
    /// Use only the samples from this time (s) …
    #[arg(long, value_name = "S")]
    from: Option<f64>,
    /// … up to this time (s).
    #[arg(long, value_name = "S")]
    to: Option<f64>,
    /// ee (equation error), oe (output error), both (ee for structure and start, then oe) or fe
    /// (filter error: output error with process noise, for data flown in turbulence).
    #[arg(long, default_value = "both")]
    method: String,
    /// Coefficients to fit: CX,CY,CZ,Cl,Cm,Cn, or all, longitudinal, lateral.
    #[arg(long, default_value = "all")]
    coefficients: String,
    /// Candidate monomials for stepwise regression (default: the template's and all products
    /// of two of α, β, p̂, q̂, r̂ and the pitch, roll and yaw controls).
    #[arg(long, value_delimiter = ',', value_name = "MONOMIALS")]
    candidates: Vec<String>,
    /// Data channels added as raw candidate regressors (a check: they should not be chosen).
    #[arg(long, value_delimiter = ',', value_name = "CHANNELS")]
    extra_regressors: Vec<String>,
    /// Significance of stepwise regression's partial-F test.
    #[arg(long, default_value_t = 0.001)]
    significance: f64,
    /// Output error's free parameters COEFFICIENT:MONOMIAL,… (default: the terms equation
    /// error chose, or the template's non-zero terms).
    #[arg(long, value_delimiter = ',', value_name = "PARAMS")]
    free: Vec<String>,
    /// Output error's outputs.
    #[arg(long, value_delimiter = ',', default_value = "V,alpha,beta,p,q,r,phi,theta,Ax,Ay,Az")]
    outputs: Vec<String>,
    /// How the controls behaved between samples, for equation error's window means:
    /// `continuous` (sampled signals, flight data) or `hold` (held from sample to sample, as in
    /// a simulation).
    #[arg(long, default_value = "continuous", value_parser = ["continuous", "hold"])]
    controls: String,
    /// Do not estimate output biases.
    #[arg(long)]
    no_biases: bool,
    /// Output error's most iterations.
    #[arg(long, default_value_t = 20)]
    max_iter: usize,
    /// Where the instruments were: NAME=X,Y,Z (datum frame, m) for alpha_vane, beta_vane,
    /// accelerometer, static_port; repeat the flag for several.
    #[arg(long = "sensor", value_name = "NAME=X,Y,Z")]
    sensors: Vec<String>,
    /// Reconstruct the flight path first (data compatibility: an EKF and smoother on the
    /// kinematics estimate the accelerometer, gyro, vane and airspeed biases, the vanes' scale
    /// factors and a constant wind) and fit the reconstructed states; the estimates are printed
    /// and written to reconstruction.json.
    #[arg(long)]
    reconstruct: bool,
    /// Folder for fitted.toml, report.json, report.txt and the plots.
    #[arg(long, default_value = "fit", value_name = "DIR")]
    out: PathBuf,
}

/// The path of a template named by file or built-in name (as `dasmat aircraft` resolves it).
pub fn template_path(name: &str) -> Result<PathBuf, String> {
    crate::aircraft::definition_path(name).map_err(|e| format!("--aircraft: {e}"))
}

fn read(path: &Path, map: &[MapEntry], from: Option<f64>, to: Option<f64>) -> Result<FlightData, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let d = FlightData::from_csv(&text, &path.display().to_string(), map)?;
    Ok(match (from, to) {
        (None, None) => d,
        (a, b) => d.window(a.unwrap_or(f64::NEG_INFINITY), b.unwrap_or(f64::INFINITY)),
    })
}

/// Runs `dasmat fit`.
pub fn run(a: &Args) -> Result<(), String> {
    let mut template = Template::load(&template_path(&a.aircraft)?)?;
    for s in &a.sensors {
        let bad = || format!("--sensor `{s}`: write NAME=X,Y,Z, e.g. alpha_vane=-2,0,0.3");
        let (n, v) = s.split_once('=').ok_or_else(bad)?;
        let p: Vec<f64> = v
            .split(',')
            .map(|x| x.trim().parse::<f64>())
            .collect::<Result<_, _>>()
            .map_err(|_| bad())?;
        if p.len() != 3 {
            return Err(bad());
        }
        template
            .place_sensor(n.trim(), [p[0], p[1], p[2]])
            .map_err(|e| format!("--sensor: {e}"))?;
    }
    let map = parse_map(a.map.as_deref().unwrap_or(""))?;
    let mut data = a
        .data
        .iter()
        .map(|p| read(p, &map, a.from, a.to))
        .collect::<Result<Vec<_>, _>>()?;
    let mut reconstructions = Vec::new();
    if a.reconstruct {
        let ac = &template.aircraft;
        for d in data.iter_mut() {
            // The c.g. at the record's start, where the sensors' offsets are measured from.
            let first = |c: &str| d.channels.get(c).and_then(|v| v.first().copied()).unwrap_or(0.0);
            let mut x0 = [0.0; 12];
            x0[0] = first("V").max(1.0);
            x0[1] = first("alpha");
            x0[7] = first("theta");
            x0[11] = first("H");
            let mut u0 = [0.0; crate::definition::data_aircraft::MAX_CONTROLS];
            for (i, c) in template.controls.iter().enumerate() {
                u0[i] = d
                    .channels
                    .get(c)
                    .and_then(|v| v.first().copied())
                    .unwrap_or(template.defaults[i]);
            }
            let e = ac
                .evaluate(&x0, &u0, &dasmat_core::wind::WindInput::CALM)
                .map_err(|e| format!("--reconstruct: {}: the template at the first sample: {e}", d.name))?;
            let off = |p| {
                let v = dasmat_core::frames::datum_to_body_offset(p, e.mass.cg);
                [v.x, v.y, v.z]
            };
            let (av, bv, acc) = (
                off(ac.sensors.alpha_vane),
                off(ac.sensors.beta_vane),
                off(ac.sensors.accelerometer),
            );
            let r = fit::reconstruction::reconstruct(d, &fit::reconstruction::Noise::default(), av, bv, acc)?;
            println!("flight-path reconstruction of {}:", d.name);
            for b in &r.biases {
                println!("    {:<12} {:>13.6} ± {:.2e}", b.channel, b.value, b.sd);
            }
            reconstructions.push(serde_json::json!({ "data": d.name, "estimates": r.biases }));
            *d = r.data;
        }
    }
    let held = a
        .validate
        .iter()
        .map(|p| read(p, &map, None, None))
        .collect::<Result<Vec<_>, _>>()?;
    let method = match a.method.as_str() {
        "ee" => Method::EquationError,
        "oe" => Method::OutputError,
        "both" => Method::Both,
        "fe" => Method::FilterError,
        m => return Err(format!("--method `{m}`: use ee, oe, both or fe")),
    };
    let candidates = if a.candidates.is_empty() {
        default_candidates(&template)
    } else {
        a.candidates
            .iter()
            .map(|c| Monomial::parse(c, &template.controls))
            .collect::<Result<Vec<_>, _>>()
            .map_err(|e| format!("--candidates: {e}"))?
    };
    if !(a.significance > 0.0 && a.significance < 0.5) {
        return Err(format!(
            "--significance {}: give a probability between 0 and 0.5, e.g. 0.001",
            a.significance
        ));
    }
    let oe_free = if a.free.is_empty() {
        None
    } else {
        Some(
            a.free
                .iter()
                .map(|p| parse_param(p, &template))
                .collect::<Result<Vec<_>, _>>()
                .map_err(|e| format!("--free: {e}"))?,
        )
    };
    let req = FitRequest {
        ee: EeOptions {
            axes: parse_axes(&a.coefficients).map_err(|e| format!("--coefficients: {e}"))?,
            candidates,
            extra: a.extra_regressors.clone(),
            significance: a.significance,
            hold: a.controls == "hold",
        },
        template,
        data,
        validate: held,
        method,
        oe_free,
        outputs: a.outputs.clone(),
        biases: !a.no_biases,
        max_iter: a.max_iter,
        start: None,
    };
    let (report, poly) = fit::run(&req)?;
    std::fs::create_dir_all(&a.out).map_err(|e| format!("{}: {e}", a.out.display()))?;
    let fitted = a.out.join("fitted.toml");
    let note = format!(
        "The polynomial below was identified by `dasmat fit` from {} (report: report.json).",
        report.fitted.join(", ")
    );
    model_file::write_fitted(&req.template, &poly, &fitted, &note)?;
    let write = |name: &str, text: &str| {
        let p = a.out.join(name);
        crate::fileio::write_atomic(&p, text.as_bytes()).map_err(|e| format!("{}: {e}", p.display()))
    };
    write("report.json", &report.to_json())?;
    if a.reconstruct {
        write(
            "reconstruction.json",
            &serde_json::to_string_pretty(&reconstructions).map_err(|e| e.to_string())?,
        )?;
    }
    let text = report.to_text();
    write("report.txt", &text)?;
    for (k, v) in report.validation.iter().enumerate() {
        validate::plot_validation(v, &a.out.join(format!("prediction_{}", k + 1)))?;
    }
    println!("{text}");
    for w in &report.warnings {
        eprintln!("warning: {w}");
    }
    println!("wrote {} (report.json, report.txt, plots beside it)", fitted.display());
    Ok(())
}

//! The model structure identification works on: an aircraft definition file whose
//! aerodynamics are a body-axis polynomial about the c.g. (DASMAT's form, FDC's
//! `aircraft.dat`), C = Σᵢ θᵢ · mᵢ(α, β, p̂, q̂, r̂, δ…) for each of CX, CY, CZ, Cl, Cm, Cn,
//! with p̂ = p b/(2V), q̂ = q c̄/V, r̂ = r b/(2V) and the controls in the aircraft's units, plus
//! constant α̇ and β̇ derivatives. The file is the template: its propulsion, mass, geometry
//! and controls are kept, and the polynomial coefficients are what a fit changes.

use crate::definition::data_aircraft::{DataAircraft, MAX_CONTROLS, REGISTERS};
use dasmat_core::aero::{AeroCoefficients, AeroInput, Aerodynamics, CoefficientAxes, Coeffs6};
use dasmat_core::atmosphere::SelectableAtmosphere;
use dasmat_core::math::Vec3;
use dasmat_core::model::Aircraft;
use std::path::{Path, PathBuf};

/// The six coefficients, in the column order of a polynomial row.
pub const AXES: [&str; 6] = ["CX", "CY", "CZ", "Cl", "Cm", "Cn"];

/// A variable of a monomial.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum Var {
    /// α (rad).
    Alpha,
    /// β (rad).
    Beta,
    /// p b/(2V).
    PHat,
    /// q c̄/V.
    QHat,
    /// r b/(2V).
    RHat,
    /// Control k (its unit).
    Control(usize),
}

/// The values a monomial is evaluated at.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Point<'a> {
    /// α, β, p̂, q̂, r̂.
    pub states: [f64; 5],
    /// The controls.
    pub controls: &'a [f64],
}

/// A monomial ∏ varᵉ, e.g. `alpha*deltaf` or `deltae*beta^2`; empty is `1`.
#[derive(Clone, Debug, PartialEq)]
pub struct Monomial {
    /// As written (the file's spelling).
    pub name: String,
    /// (variable, exponent ≥ 1).
    pub factors: Vec<(Var, u8)>,
}

impl Monomial {
    /// Parses `1`, `alpha`, `alpha^2*deltae`, … with the control names of the aircraft.
    pub fn parse(text: &str, controls: &[String]) -> Result<Self, String> {
        let t = text.trim();
        let mut factors = Vec::new();
        if t != "1" {
            for f in t.split('*') {
                let (v, e) = match f.trim().split_once('^') {
                    Some((v, e)) => (
                        v.trim(),
                        e.trim()
                            .parse::<u8>()
                            .ok()
                            .filter(|e| (1..=9).contains(e))
                            .ok_or_else(|| format!("monomial `{t}`: the exponent `{e}` must be a whole number 1–9"))?,
                    ),
                    None => (f.trim(), 1),
                };
                let var = match v {
                    "alpha" => Var::Alpha,
                    "beta" => Var::Beta,
                    "p_hat" => Var::PHat,
                    "q_hat" => Var::QHat,
                    "r_hat" => Var::RHat,
                    c => Var::Control(controls.iter().position(|n| n == c).ok_or_else(|| {
                        format!(
                            "monomial `{t}`: unknown variable `{c}`; use alpha, beta, p_hat, q_hat, r_hat or a control ({})",
                            controls.join(", ")
                        )
                    })?),
                };
                factors.push((var, e));
            }
        }
        Ok(Self {
            name: t.to_string(),
            factors,
        })
    }

    /// The value at `x`.
    #[inline]
    pub fn value(&self, x: &Point) -> f64 {
        let mut v = 1.0;
        for &(var, e) in &self.factors {
            let b = match var {
                Var::Alpha => x.states[0],
                Var::Beta => x.states[1],
                Var::PHat => x.states[2],
                Var::QHat => x.states[3],
                Var::RHat => x.states[4],
                Var::Control(k) => x.controls.get(k).copied().unwrap_or(0.0),
            };
            for _ in 0..e {
                v *= b;
            }
        }
        v
    }

    /// The same monomial up to the order of its factors.
    pub fn same(&self, o: &Monomial) -> bool {
        let mut a = self.factors.clone();
        let mut b = o.factors.clone();
        a.sort();
        b.sort();
        a == b
    }
}

/// The polynomial aerodynamic model: rows of (monomial, six coefficients), constant α̇- and
/// β̇-derivatives (per α̇c̄/V and β̇b/(2V)).
#[derive(Clone, Debug, PartialEq)]
pub struct Polynomial {
    /// The rows.
    pub terms: Vec<Monomial>,
    /// θ: `coef[row][axis]`, axes as [`AXES`].
    pub coef: Vec<[f64; 6]>,
    /// α̇-derivatives.
    pub alpha_dot: [f64; 6],
    /// β̇-derivatives.
    pub beta_dot: [f64; 6],
}

impl Polynomial {
    /// The six coefficients at `x` (without the rate-derivative terms).
    pub fn eval(&self, x: &Point) -> [f64; 6] {
        let mut c = [0.0; 6];
        for (m, k) in self.terms.iter().zip(&self.coef) {
            let v = m.value(x);
            for a in 0..6 {
                c[a] += k[a] * v;
            }
        }
        c
    }
    /// The row of `m`, if the model has it.
    pub fn row(&self, m: &Monomial) -> Option<usize> {
        self.terms.iter().position(|t| t.same(m))
    }
    /// The row of `m`, added with zero coefficients if new.
    pub fn row_or_add(&mut self, m: &Monomial) -> usize {
        match self.row(m) {
            Some(r) => r,
            None => {
                self.terms.push(m.clone());
                self.coef.push([0.0; 6]);
                self.terms.len() - 1
            }
        }
    }
}

/// The polynomial as the core's aerodynamic sub-model.
#[derive(Clone, Debug, PartialEq)]
pub struct FitAero(pub Polynomial);

impl Aerodynamics<f64, MAX_CONTROLS> for FitAero {
    fn axes(&self) -> CoefficientAxes {
        CoefficientAxes::Body
    }
    fn reference_point(&self) -> Vec3<f64> {
        Vec3::ZERO
    }
    fn coefficients(&self, x: &AeroInput<f64>, u: &[f64; MAX_CONTROLS]) -> AeroCoefficients<f64> {
        let p = Point {
            states: [x.alpha, x.beta, x.p_hat, x.q_hat, x.r_hat],
            controls: u,
        };
        AeroCoefficients {
            base: Coeffs6::c(self.0.eval(&p)),
            alpha_dot: Coeffs6::c(self.0.alpha_dot),
            beta_dot: Coeffs6::c(self.0.beta_dot),
            outside_data: false,
        }
    }
}

/// The template's aircraft with the polynomial as its aerodynamics (no engine states).
pub type FitAircraft = Aircraft<
    f64,
    SelectableAtmosphere,
    FitAero,
    dasmat_core::propulsion::ProgramPropulsion<'static, f64, 0, REGISTERS>,
    dasmat_core::mass::ProgramMass<'static, f64, REGISTERS>,
    12,
    MAX_CONTROLS,
>;

/// A template: the file, its text, its polynomial and its aircraft.
#[derive(Clone, Debug)]
pub struct Template {
    /// The file.
    pub path: PathBuf,
    /// Its text (the fitted file is written from it).
    pub text: String,
    /// The polynomial as the file gives it.
    pub poly: Polynomial,
    /// The control names, in order.
    pub controls: Vec<String>,
    /// Control defaults (trim guesses and fixed settings).
    pub defaults: Vec<f64>,
    /// The aircraft with the file's own polynomial.
    pub aircraft: FitAircraft,
}

fn coeffs_of(v: Option<&toml::Value>, what: &str) -> Result<[f64; 6], String> {
    let mut c = [0.0; 6];
    if let Some(v) = v {
        let t = v
            .as_table()
            .ok_or(format!("{what} must be a table like {{ CY = -0.16 }}"))?;
        for (k, x) in t {
            let a = AXES
                .iter()
                .position(|a| a == k)
                .ok_or(format!("{what}: unknown coefficient `{k}`"))?;
            c[a] = x
                .as_float()
                .or(x.as_integer().map(|i| i as f64))
                .ok_or(format!("{what}.{k}: identification needs a number here"))?;
        }
    }
    Ok(c)
}

impl Template {
    /// Loads a definition file whose aerodynamics identification can work on, or says why not.
    pub fn load(path: &Path) -> Result<Self, String> {
        let (def, any) = crate::aircraft::load(path)?;
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let fail = |why: &str| {
            Err(format!(
                "{}: identification needs a native definition file with a body-axis polynomial about the c.g. (as aircraft/beaver-file.toml): {why}",
                path.display()
            ))
        };
        let root: toml::Table = toml::from_str(&text).map_err(|e| format!("{}: {e}", path.display()))?;
        let Some(aero) = root.get("aerodynamics").and_then(|a| a.as_table()) else {
            return fail("no [aerodynamics] section");
        };
        if let Some(k) = aero
            .keys()
            .find(|k| !["axes", "reference_point_m", "polynomial", "alpha_dot", "beta_dot"].contains(&k.as_str()))
        {
            return fail(&format!("its [aerodynamics] has `{k}`, which the fit cannot change"));
        }
        if aero.get("axes").and_then(|a| a.as_str()) != Some("body") {
            return fail("axes must be \"body\"");
        }
        let controls: Vec<String> = def.controls.iter().map(|c| c.name.clone()).collect();
        let defaults: Vec<f64> = def.controls.iter().map(|c| c.default).collect();
        let Some(rows) = aero.get("polynomial").and_then(|p| p.as_array()) else {
            return fail("no `polynomial` rows");
        };
        let mut poly = Polynomial {
            terms: vec![],
            coef: vec![],
            alpha_dot: coeffs_of(aero.get("alpha_dot"), "alpha_dot")?,
            beta_dot: coeffs_of(aero.get("beta_dot"), "beta_dot")?,
        };
        for (i, r) in rows.iter().enumerate() {
            let r = r.as_array().filter(|r| r.len() == 7);
            let Some(r) = r else {
                return fail(&format!("polynomial row {} is not [monomial, 6 numbers]", i + 1));
            };
            let m = Monomial::parse(r[0].as_str().unwrap_or(""), &controls)?;
            let mut k = [0.0; 6];
            for (a, x) in k.iter_mut().zip(&r[1..]) {
                *a = x.as_float().or(x.as_integer().map(|i| i as f64)).ok_or(format!(
                    "{}: polynomial row {}: identification needs numbers",
                    path.display(),
                    i + 1
                ))?;
            }
            poly.terms.push(m);
            poly.coef.push(k);
        }
        let base: DataAircraft<0, 12> = match any {
            crate::model::AnyAircraft::Data0(b) => *b,
            _ => return fail("aircraft with engine states are not supported by the fit yet"),
        };
        let aircraft = base.with_aerodynamics(FitAero(poly.clone()));
        Ok(Self {
            path: path.to_path_buf(),
            text,
            poly,
            controls,
            defaults,
            aircraft,
        })
    }

    /// Places a sensor (`alpha_vane`, `beta_vane`, `accelerometer`, `static_port`) at `p`
    /// (datum frame, m): where the flight test's instruments were, so that the model's vane,
    /// accelerometer and static-port outputs are computed there.
    pub fn place_sensor(&mut self, name: &str, p: [f64; 3]) -> Result<(), String> {
        let v = Vec3::new(p[0], p[1], p[2]);
        let s = &mut self.aircraft.sensors;
        match name {
            "alpha_vane" => s.alpha_vane = v,
            "beta_vane" => s.beta_vane = v,
            "accelerometer" => s.accelerometer = v,
            "static_port" => s.static_port = v,
            o => {
                return Err(format!(
                    "sensor `{o}`: the placed sensors are alpha_vane, beta_vane, accelerometer and static_port"
                ))
            }
        }
        Ok(())
    }

    /// The template's aircraft with another polynomial.
    pub fn with(&self, poly: &Polynomial) -> FitAircraft {
        let mut a = self.aircraft.clone();
        a.aerodynamics = FitAero(poly.clone());
        a
    }
}

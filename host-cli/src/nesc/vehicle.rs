//! The check cases' sphere and brick, built from their DAVE-ML files (`cannonball_*.dml`,
//! `brick_*.dml`): reference geometry, mass and inertia are the files' constants, the six
//! coefficients their calculations (compiled by the definition compiler), with the constants a
//! case overrides (`[set]`).
//!
//! Loads from the coefficients, body axes, about the c.g. (the files' c.g. offsets are zero):
//! F = q̄ S (−C_D v̂ + C_Y ŷ_b + C_L l̂) with v̂ the air velocity's direction and l̂ ⊥ v̂ in the
//! body x–z plane (lift up for positive α); M = q̄ S (b C_l, c̄ C_m, b C_n). The files' inputs
//! are the true airspeed `VRW` (ft/s, limited to its `minValue`) and the body rates `PB`, `QB`,
//! `RB` (rad/s): rates relative to the inertial frame (the participants' damped brick comes to
//! rest in the inertial frame, not with the Earth).
//!
//! The brick file limits `VRW` to at least 0.5 ft/s (`minValue`), which DAVE-ML asks a reader
//! to apply. The participants of case 3 do not: with the limit, this project's pitch rate sits
//! 9e-5 deg/s off participant 04's from the first 0.1 s on (the integral of the limit's effect
//! over the 15.5 ms the brick falls below 0.5 ft/s); without it, 2e-9 deg/s. A case file says
//! which it flies (`airspeed_floor`).

use crate::definition::compile::{Bindings, Compiler, OwnedProgram};
use crate::definition::daveml::{self, DaveModel};
use crate::definition::ir::Loc;
use dasmat_core::calc::Program;
use dasmat_core::earth::eom::{FlightCondition, Loads, VehicleLoads};
use dasmat_core::mass::MassProperties;
use dasmat_core::math::Vec3;
use std::cell::RefCell;
use std::collections::BTreeMap;
use std::path::Path;

const FT: f64 = 0.3048;
const SLUG: f64 = 14.593_902_937_206_364;
const SLUG_FT2: f64 = SLUG * FT * FT;

/// The coefficient outputs, in register order of the compiled program.
const COEFFICIENTS: [&str; 6] = ["CD", "CL", "CY", "Cl", "Cm", "Cn"];
/// The inputs the files read, in input-register order.
const INPUTS: [&str; 4] = ["VRW", "PB", "QB", "RB"];

/// A vehicle of the check cases: mass properties and a compiled coefficient program.
pub struct NescVehicle {
    /// Mass and inertia (SI).
    pub mass: MassProperties<f64>,
    area: f64,
    span: f64,
    chord: f64,
    min_airspeed_ft_s: f64,
    program: OwnedProgram,
    outputs: Vec<u16>,
    registers: RefCell<Vec<f64>>,
}

fn constant(model: &DaveModel, set: &BTreeMap<String, f64>, id: &str, file: &str) -> Result<f64, String> {
    if let Some(v) = set.get(id) {
        return Ok(*v);
    }
    model
        .vars
        .iter()
        .find(|v| v.var_id == id)
        .and_then(|v| v.initial)
        .ok_or_else(|| format!("{file}: no constant `{id}` with an initialValue; the check-case vehicles need it"))
}

impl NescVehicle {
    /// The vehicle `name` (`sphere` or `brick`) from the DAVE-ML files in `models`, with the
    /// constants of `set` overridden; `airspeed_floor` false leaves the airspeed input `VRW`
    /// without the file's `minValue` (the coefficients then divide by the true airspeed itself,
    /// floored at 1e-9 ft/s, as the participants of case 3 evidently do).
    pub fn load(models: &Path, name: &str, set: &BTreeMap<String, f64>, airspeed_floor: bool) -> Result<Self, String> {
        let stem = match name {
            "sphere" | "cannonball" => "cannonball",
            "brick" => "brick",
            o => {
                return Err(format!(
                    "unknown vehicle `{o}`; the check cases 1-10 fly `sphere` or `brick`"
                ))
            }
        };
        let read = |kind: &str| -> Result<(DaveModel, String), String> {
            let path = models.join(format!("{stem}_{kind}.dml"));
            let label = path.display().to_string();
            if !path.is_file() {
                return Err(format!(
                    "{label}: not found; give the folder of the NESC models with --models (tests/data/nesc/models in the repository)"
                ));
            }
            daveml::read_file(&path).map(|m| (m, label)).map_err(|p| p.to_string())
        };
        let (aero, aero_file) = read("aero")?;
        let (inertia, inertia_file) = read("inertia")?;
        for key in set.keys() {
            let var = aero.vars.iter().find(|v| &v.var_id == key);
            match var {
                None => {
                    let known: Vec<&str> = aero
                        .vars
                        .iter()
                        .filter(|v| !v.computed && v.initial.is_some())
                        .map(|v| v.var_id.as_str())
                        .collect();
                    return Err(format!(
                        "[set] {key}: {aero_file} has no such constant; its constants are {}",
                        known.join(", ")
                    ));
                }
                Some(v) if v.computed => {
                    return Err(format!(
                        "[set] {key}: computed by {aero_file}, not a constant; set the constants it is made of"
                    ))
                }
                Some(_) => {}
            }
        }
        let mut bind = Bindings::default();
        for (i, id) in INPUTS.iter().enumerate() {
            bind.inputs.insert(id.to_string(), i as u16);
        }
        for v in aero
            .vars
            .iter()
            .filter(|v| !v.computed && !INPUTS.contains(&v.var_id.as_str()))
        {
            if let Some(x) = set.get(&v.var_id).copied().or(v.initial) {
                bind.constants.insert(v.var_id.clone(), x);
            }
        }
        let mut c = Compiler::new(&aero.calcs, &bind, INPUTS.len() as u16);
        let regs: Vec<Option<u32>> = COEFFICIENTS.iter().map(|n| c.variable(n, &Loc::default())).collect();
        let (program, outputs) = c.finish(&regs).map_err(|p| format!("{aero_file}: {p}"))?;
        program
            .program()
            .validate::<{ crate::definition::compile::MAX_REGISTERS }>()
            .map_err(|e| format!("{aero_file}: the compiled coefficients are not valid ({e:?})"))?;
        let k = |id: &str| constant(&inertia, &BTreeMap::new(), id, &inertia_file);
        let mass = MassProperties::new(
            k("XMASS")? * SLUG,
            Vec3::ZERO,
            k("XIXX")? * SLUG_FT2,
            k("XIYY")? * SLUG_FT2,
            k("XIZZ")? * SLUG_FT2,
            k("XIXY")? * SLUG_FT2,
            k("XIZX")? * SLUG_FT2,
            k("XIYZ")? * SLUG_FT2,
        )
        .map_err(|e| format!("{inertia_file}: mass properties of no rigid body ({e:?})"))?;
        let a = |id: &str| constant(&aero, set, id, &aero_file);
        let area = a("SWING")? * FT * FT;
        let (span, chord) = if stem == "brick" {
            (a("BSPAN")? * FT, a("CBAR")? * FT)
        } else {
            (0.0, 0.0)
        };
        let min_airspeed_ft_s = aero
            .vars
            .iter()
            .find(|v| v.var_id == "VRW")
            .and_then(|v| v.min_value)
            .filter(|_| airspeed_floor)
            .unwrap_or(1e-9);
        let registers = RefCell::new(vec![0.0; program.registers as usize]);
        Ok(Self {
            mass,
            area,
            span,
            chord,
            min_airspeed_ft_s,
            program,
            outputs,
            registers,
        })
    }

    /// C_D, C_L, C_Y, C_l, C_m, C_n at an airspeed (m/s) and body rates (rad/s).
    pub fn coefficients(&self, airspeed: f64, rates: Vec3<f64>) -> [f64; 6] {
        let mut regs = self.registers.borrow_mut();
        let inputs = [(airspeed / FT).max(self.min_airspeed_ft_s), rates.x, rates.y, rates.z];
        for (r, v) in regs.iter_mut().zip(inputs) {
            *r = v;
        }
        self.program.program().run(&mut regs);
        core::array::from_fn(|i| Program::read(&regs, self.outputs[i]))
    }
}

impl VehicleLoads<f64> for NescVehicle {
    const READS_LATITUDE_LONGITUDE: bool = false;
    fn loads(&self, c: &FlightCondition<f64>) -> Loads<f64> {
        let [cd, cl, cy, cl_roll, cm, cn] = self.coefficients(c.airspeed, c.rates_wrt_inertial);
        let qs = c.dynamic_pressure * self.area;
        let v = c.air_velocity;
        let force = if c.airspeed > 0.0 {
            let d = v.scale(1.0 / c.airspeed);
            // Lift ⊥ the air velocity, in the body x–z plane: (sin α, 0, −cos α).
            let alpha = v.z.atan2(v.x);
            let lift = Vec3::new(alpha.sin(), 0.0, -alpha.cos());
            (d.scale(-cd) + Vec3::new(0.0, cy, 0.0) + lift.scale(cl)).scale(qs)
        } else {
            Vec3::ZERO
        };
        Loads::aerodynamic(
            force,
            Vec3::new(self.span * cl_roll, self.chord * cm, self.span * cn).scale(qs),
        )
    }
}

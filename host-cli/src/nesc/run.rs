//! Flying a check case: RK4 on the rotating-Earth equations, the NESC outputs recorded at the
//! case's output interval.

use super::case::Case;
use dasmat_core::atmosphere::Isa1976;
use dasmat_core::earth::eom::{InertialState, RotatingEarthEom, VehicleLoads, STATES};
use dasmat_core::integrators::rk4_step;
use dasmat_core::mass::MassProperties;
use dasmat_core::outputs::nesc::{nesc_values, NESC_COUNT};

/// A flown case: times and the NESC outputs at each.
#[derive(Clone, Debug, Default)]
pub struct Trajectory {
    /// Time (s).
    pub time: Vec<f64>,
    /// The outputs, [`dasmat_core::outputs::nesc::NESC_OUTPUTS`] order and units.
    pub rows: Vec<[f64; NESC_COUNT]>,
    /// Integration steps taken.
    pub steps: usize,
}

/// Flies `case` from `state` with the vehicle's `mass` and `vehicle` loads.
pub fn fly<L: VehicleLoads<f64>>(
    case: &Case,
    state: &InertialState<f64>,
    mass: MassProperties<f64>,
    vehicle: &L,
) -> Result<Trajectory, String> {
    let eom = RotatingEarthEom {
        earth: case.earth,
        mass,
    };
    let atm = Isa1976::new();
    let h = case.file.step_s;
    let mut x: [f64; STATES] = state.to_array();
    let mut out = Trajectory::default();
    let mut f = |t: f64, x: &[f64; STATES]| eom.derivatives(t, x, &atm, &case.wind, vehicle);
    for k in 0..=case.outputs {
        let t = (k * case.steps_per_output) as f64 * h;
        let e = eom
            .evaluate(t, &x, &atm, &case.wind, vehicle)
            .map_err(|e| format!("case {} at t = {t:.2} s: {e}", case.number))?;
        out.time.push(t);
        out.rows.push(nesc_values(&e));
        if k == case.outputs {
            break;
        }
        for j in 0..case.steps_per_output {
            let tj = t + j as f64 * h;
            x = rk4_step(&mut f, tj, &x, h).map_err(|e| format!("case {} at t = {tj:.2} s: {e}", case.number))?;
            out.steps += 1;
        }
    }
    Ok(out)
}

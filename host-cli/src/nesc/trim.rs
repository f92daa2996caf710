//! Straight and level flight on the rotating Earth (NESC cases 11 and 12): the flat-Earth trim
//! at the true airspeed, height and course, refined by Newton's method on the rotating-Earth
//! equations.
//!
//! Unknowns α (= θ, level, wings level, β = 0, heading = course), throttle and elevator;
//! residuals the rates of the along-track and the vertical velocity as seen in the local
//! north-east-down frame, d v_NED/dt = C_ne v̇_e − ω_en × v_NED, and the pitch acceleration q̇.
//! The body rates are those that keep the attitude level over the turning Earth (Earth rate
//! plus the horizontal transport rate, [`state_from_flat`]). Lateral Coriolis is left untrimmed, as the
//! participants leave it (their roll angle stays 0).

use super::aircraft_loads::{state_from_flat, FlatModelLoads};
use crate::definition::data_aircraft::{DataAircraft, MAX_CONTROLS};
use dasmat_core::atmosphere::Isa1976;
use dasmat_core::earth::eom::{InertialState, RotatingEarthEom, StillAir};
use dasmat_core::earth::{dcm_ecef_to_ned, EarthModel, Geodetic};
use dasmat_core::model::state::{ALPHA, H, PSI, THETA, V};
use dasmat_core::model::ControlRole;
use dasmat_core::trim::TrimRequest;
use dasmat_core::wind::WindInput;

/// A trimmed rotating-Earth flight.
pub struct RotatingTrim {
    /// The initial state.
    pub state: InertialState<f64>,
    /// The controls.
    pub u: [f64; MAX_CONTROLS],
    /// Largest residual (m/s², rad/s²).
    pub residual: f64,
}

/// Residuals, the state and the controls of one guess.
type Residual = ([f64; 3], InertialState<f64>, [f64; MAX_CONTROLS]);

/// Trims `aircraft` at true airspeed `v` (m/s) and course `course` (rad), at `at`.
pub fn trim_level(
    aircraft: &DataAircraft<0, 12>,
    earth: &EarthModel,
    at: &Geodetic<f64>,
    v: f64,
    course: f64,
) -> Result<RotatingTrim, String> {
    let mut u0 = [0.0; MAX_CONTROLS];
    let th = aircraft
        .control_with_role(ControlRole::Throttle)
        .ok_or("the aircraft has no throttle")?;
    let el = aircraft
        .control_with_role(ControlRole::Pitch)
        .ok_or("the aircraft has no pitch control")?;
    u0[th] = 0.2;
    let mut req = TrimRequest::level(v, at.height, 0.0, u0);
    req.heading = course;
    // Case 12 flies at Mach 2, beyond the F-16 tables' airspeed range: their end values hold
    // (the DAVE-ML tables clamp), as the participants fly them.
    req.allow_outside_envelope = true;
    let flat = aircraft.trim(&req).map_err(|e| format!("flat-Earth trim: {e}"))?;
    let mass = aircraft
        .evaluate(&flat.x, &flat.u, &WindInput::CALM)
        .map_err(|e| e.to_string())?
        .mass;
    let eom = RotatingEarthEom { earth: *earth, mass };
    let atm = Isa1976::new();
    let residual = |p: [f64; 3]| -> Result<Residual, String> {
        let mut x = flat.x;
        x[V] = v;
        x[ALPHA] = p[0];
        x[THETA] = p[0];
        x[PSI] = course;
        x[H] = at.height;
        let mut u = flat.u;
        u[th] = p[1];
        u[el] = p[2];
        let s = state_from_flat(earth, at, &x).map_err(|e| e.to_string())?;
        let loads = FlatModelLoads { aircraft, u };
        let e = eom
            .evaluate(0.0, &s.to_array(), &atm, &StillAir, &loads)
            .map_err(|e| e.to_string())?;
        let d = &e.derivatives;
        let g = e.condition.position;
        let c_ne = dcm_ecef_to_ned(g.latitude, g.longitude);
        let w_en = earth.transport_rate(&g, e.velocity_ned);
        let a_ned = c_ne.mul_vec(dasmat_core::math::Vec3::new(d[3], d[4], d[5])) - w_en.cross(e.velocity_ned);
        let vn = e.velocity_ned;
        let horiz = (vn.x * vn.x + vn.y * vn.y).sqrt().max(1e-9);
        let along = (a_ned.x * vn.x + a_ned.y * vn.y) / horiz;
        Ok(([along, a_ned.z, d[11]], s, u))
    };
    let mut p = [flat.x[ALPHA], flat.u[th], flat.u[el]];
    let steps = [1e-7, 1e-6, 1e-6];
    for _ in 0..20 {
        let (r0, _, _) = residual(p)?;
        if r0.iter().all(|v| v.abs() < 1e-10) {
            break;
        }
        let mut j = [[0.0; 3]; 3];
        for k in 0..3 {
            let mut q = p;
            q[k] += steps[k];
            let (r1, _, _) = residual(q)?;
            for i in 0..3 {
                j[i][k] = (r1[i] - r0[i]) / steps[k];
            }
        }
        let m = dasmat_core::math::Mat3::from_rows(j);
        let inv = m.inverse().ok_or("rotating-Earth trim: singular Jacobian")?;
        let dp = inv.mul_vec(dasmat_core::math::Vec3::new(r0[0], r0[1], r0[2]));
        p[0] -= dp.x;
        p[1] -= dp.y;
        p[2] -= dp.z;
    }
    let (r, state, u) = residual(p)?;
    let worst = r.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    if worst.is_nan() || worst >= 1e-6 {
        return Err(format!("rotating-Earth trim did not converge (residual {worst:.2e})"));
    }
    Ok(RotatingTrim {
        state,
        u,
        residual: worst,
    })
}

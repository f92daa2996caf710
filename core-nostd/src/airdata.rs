//! Air data: the quantities an air-data computer derives from the airspeed and the atmosphere.

use crate::atmosphere::{AtmosphereState, P0, RHO0};
use crate::Scalar;

/// Air data at one flight condition. Subsonic (compressible, isentropic) relations, γ = 1.4.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AirData<S> {
    /// True airspeed V (m/s).
    pub v_tas: S,
    /// Mach number M = V / a (-).
    pub mach: S,
    /// Dynamic pressure q̄ = ½ ρ V² (Pa).
    pub qdyn: S,
    /// Impact pressure qc = ps ((1 + 0.2 M²)^3.5 − 1) (Pa).
    pub qc: S,
    /// Total (pitot) pressure pt = ps + qc (Pa).
    pub pt: S,
    /// Total temperature Tt = T (1 + 0.2 M²) (K).
    pub tt: S,
    /// Equivalent airspeed Ve = √(2 q̄ / ρ0) (m/s).
    pub v_eas: S,
    /// Calibrated airspeed Vc = √(7 p0/ρ0 ((1 + qc/p0)^(1/3.5) − 1)) (m/s).
    pub v_cas: S,
    /// Reynolds number per metre Re = ρ V / μ (1/m).
    pub reynolds_per_m: S,
}

impl<S: Scalar> AirData<S> {
    /// Air data for true airspeed `v` (m/s) in air `atm`.
    #[inline]
    pub fn new(v: S, atm: &AtmosphereState<S>) -> Self {
        let mach = v / atm.speed_of_sound;
        let m2 = S::c(0.2) * mach * mach;
        let qdyn = S::c(0.5) * atm.density * v * v;
        let qc = atm.pressure * ((S::ONE + m2).powf(S::c(3.5)) - S::ONE);
        let p0 = S::c(P0);
        let vc2 = S::c(7.0 * P0 / RHO0) * ((S::ONE + qc / p0).powf(S::c(1.0 / 3.5)) - S::ONE);
        Self {
            v_tas: v,
            mach,
            qdyn,
            qc,
            pt: atm.pressure + qc,
            tt: atm.temperature * (S::ONE + m2),
            v_eas: (S::c(2.0 / RHO0) * qdyn).sqrt(),
            v_cas: vc2.max(S::ZERO).sqrt(),
            reynolds_per_m: atm.density * v / atm.viscosity,
        }
    }
}

/// True airspeed (m/s) from equivalent airspeed `v_eas` (m/s): V = Ve √(ρ0/ρ).
pub fn tas_from_eas<S: Scalar>(v_eas: S, atm: &AtmosphereState<S>) -> S {
    v_eas * (S::c(RHO0) / atm.density).sqrt()
}

/// True airspeed (m/s) from calibrated airspeed `v_cas` (m/s), inverting the subsonic pitot
/// relations: qc = p0((1 + ρ0 Vc²/(7 p0))^3.5 − 1), M² = 5((qc/ps + 1)^(1/3.5) − 1), V = M a.
pub fn tas_from_cas<S: Scalar>(v_cas: S, atm: &AtmosphereState<S>) -> S {
    let p0 = S::c(P0);
    let qc = p0 * ((S::ONE + S::c(RHO0 / (7.0 * P0)) * v_cas * v_cas).powf(S::c(3.5)) - S::ONE);
    let m2 = S::c(5.0) * ((qc / atm.pressure + S::ONE).powf(S::c(1.0 / 3.5)) - S::ONE);
    m2.max(S::ZERO).sqrt() * atm.speed_of_sound
}

/// True airspeed (m/s) from Mach number: V = M a.
pub fn tas_from_mach<S: Scalar>(mach: S, atm: &AtmosphereState<S>) -> S {
    mach * atm.speed_of_sound
}

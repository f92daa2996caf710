//! Atmosphere models: temperature, pressure, density, viscosity and gravity as functions of
//! altitude.
//!
//! Two models share one interface, [`Atmosphere`]:
//! - [`Isa1976`]: the U.S. Standard Atmosphere 1976 / ICAO ISA, geopotential layers up to
//!   84.852 km geopotential (86 km geometric), standard g0 in the hydrostatic equation;
//! - [`FdcAtmosphere`]: the troposphere model of FDC 1.3 (Rauw), with the *local* gravity in the
//!   pressure exponent, as the FDC Beaver uses it.
//!
//! An aircraft definition picks its model; engine-only and aerodynamics-only runs use the same one.

mod fdc;
mod fdc_pressure_table;
mod isa1976;

pub use fdc::{fdc_gravity, FdcAtmosphere, FDC_EARTH_RADIUS};
pub use isa1976::{Isa1976, ISA_EARTH_RADIUS, ISA_R};

use crate::Scalar;

/// Specific gas constant of dry air used by FDC and ISA, R = 287.053 J/(kg K).
pub const R_AIR: f64 = 287.053;
/// Ratio of specific heats of air, γ = 1.4.
pub const GAMMA_AIR: f64 = 1.4;
/// Standard gravity g0 = 9.80665 m/s².
pub const G0: f64 = 9.80665;
/// Sea-level standard pressure p0 = 101325 Pa.
pub const P0: f64 = 101_325.0;
/// Sea-level standard temperature T0 = 288.15 K.
pub const T0: f64 = 288.15;
/// Sea-level standard density ρ0 = 1.225 kg/m³.
pub const RHO0: f64 = 1.225;
/// Sutherland's law constants: μ = β_s T^1.5 / (T + S), β_s = 1.458e-6 kg/(m s K^½).
pub const SUTHERLAND_BETA: f64 = 1.458e-6;
/// Sutherland's constant S = 110.4 K.
pub const SUTHERLAND_S: f64 = 110.4;

/// The state of the air at one altitude.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AtmosphereState<S> {
    /// Static temperature T (K).
    pub temperature: S,
    /// Static pressure ps (Pa).
    pub pressure: S,
    /// Air density ρ (kg/m³).
    pub density: S,
    /// Dynamic viscosity μ (kg/(m s)), Sutherland's law.
    pub viscosity: S,
    /// Speed of sound a = √(γ R T) (m/s).
    pub speed_of_sound: S,
    /// Gravitational acceleration g at this altitude (m/s²).
    pub gravity: S,
}

/// Why an atmosphere could not be evaluated.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AtmosphereError {
    /// The altitude is NaN or infinite.
    NotFinite,
    /// The altitude lies outside the range the model covers.
    OutOfRange,
}

/// An atmosphere model: the air and gravity at a geometric altitude H (m, above sea level).
pub trait Atmosphere<S: Scalar> {
    /// The air state at altitude `h` (m), or an error outside the model's range.
    fn at(&self, h: S) -> Result<AtmosphereState<S>, AtmosphereError>;
    /// The range of geometric altitude (m) the model covers, [low, high].
    fn altitude_range(&self) -> (S, S);
}

/// Sutherland's law: μ = 1.458e-6 T^1.5 / (T + 110.4) (kg/(m s)), T in K.
#[inline]
pub fn sutherland_viscosity<S: Scalar>(t: S) -> S {
    S::c(SUTHERLAND_BETA) * t * t.sqrt() / (t + S::c(SUTHERLAND_S))
}

/// An atmosphere chosen at run time: ISA 1976 or the FDC variant. Aircraft definitions use this
/// so a script can switch the model without changing the aircraft's type.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SelectableAtmosphere {
    /// The U.S. Standard Atmosphere 1976 / ISA.
    Isa(Isa1976),
    /// FDC 1.3's troposphere.
    Fdc(FdcAtmosphere),
}

impl SelectableAtmosphere {
    /// The standard atmosphere.
    pub fn isa() -> Self {
        Self::Isa(Isa1976::new())
    }
    /// FDC's atmosphere.
    pub fn fdc() -> Self {
        Self::Fdc(FdcAtmosphere)
    }
    /// Short name: `isa` or `fdc`.
    pub fn name(&self) -> &'static str {
        match self {
            Self::Isa(_) => "isa",
            Self::Fdc(_) => "fdc",
        }
    }
}

impl<S: Scalar> Atmosphere<S> for SelectableAtmosphere {
    // In line, so that an evaluation computes only what it reads of the state (the Beaver's
    // derivatives read neither the viscosity nor the speed of sound).
    #[inline(always)]
    fn at(&self, h: S) -> Result<AtmosphereState<S>, AtmosphereError> {
        match self {
            Self::Isa(a) => a.at(h),
            Self::Fdc(a) => a.at(h),
        }
    }
    fn altitude_range(&self) -> (S, S) {
        match self {
            Self::Isa(a) => a.altitude_range(),
            Self::Fdc(a) => a.altitude_range(),
        }
    }
}

//! The de Havilland DHC-2 Beaver, exactly as FDC 1.3 defines it (Rauw; aerodynamic data from
//! Tjee & Mulder, Delft report LR-556). Data: `reference/beaver/README.md`.
//!
//! - State: the 12 rigid-body states, no engine states.
//! - Inputs `u` = [δe, δa, δr, δf (rad), n (RPM), pz (inches Hg)]; see [`inputs`].
//! - Atmosphere: FDC's (altitude-dependent g), selectable as ISA ([`SelectableAtmosphere`]).
//! - Aerodynamics: polynomial, body axes, about the c.g. ([`aero`]).
//! - Propulsion: the engine power and propeller slipstream model ([`BeaverPowerplant`]).
//! - α̇/β̇ terms: [`RateTermCoupling::FdcVdot`], as FDC computes them.
//! - Valid envelope: 35–55 m/s true airspeed.

pub mod aero;
mod powerplant;

pub use aero::BeaverAero;
pub use powerplant::{BeaverLaggedPowerplant, BeaverPowerplant};

use crate::atmosphere::SelectableAtmosphere;
use crate::mass::{ConstantMass, MassProperties};
use crate::math::Vec3;
use crate::model::{
    Aircraft, ControlRole, ControlSpec, Envelope, Geometry, NavigationAids, RateTermCoupling, SensorLocations,
    TrimControls,
};
use crate::Scalar;

/// Indices of the Beaver's control inputs.
pub mod inputs {
    /// Elevator deflection δe (rad), positive trailing edge down.
    pub const DELTA_E: usize = 0;
    /// Aileron deflection δa (rad), positive rolls left.
    pub const DELTA_A: usize = 1;
    /// Rudder deflection δr (rad), positive yaws left.
    pub const DELTA_R: usize = 2;
    /// Flap deflection δf (rad).
    pub const DELTA_F: usize = 3;
    /// Engine speed n (RPM).
    pub const N: usize = 4;
    /// Manifold pressure pz (inches Hg).
    pub const PZ: usize = 5;
}

/// Number of Beaver states.
pub const NX: usize = 12;
/// Number of Beaver control inputs.
pub const NU: usize = 6;

/// The Beaver as a generic aircraft.
pub type Beaver<S> = Aircraft<S, SelectableAtmosphere, BeaverAero, BeaverPowerplant, ConstantMass<S>, NX, NU>;

/// The Beaver with the manifold-pressure lag (13 states: the 12 and the engine's pz).
pub type BeaverLagged<S> =
    Aircraft<S, SelectableAtmosphere, BeaverAero, BeaverLaggedPowerplant<S>, ConstantMass<S>, 13, NU>;

/// The Beaver with a manifold-pressure lag of time constant `tau` (s) (see
/// [`BeaverLaggedPowerplant`]); everything else as [`beaver`]. The engine state is named
/// `pz_engine`.
pub fn beaver_lagged<S: Scalar>(tau: S) -> BeaverLagged<S> {
    let b = beaver::<S>();
    Aircraft {
        name: "beaver-lagged",
        geometry: b.geometry,
        atmosphere: b.atmosphere,
        aerodynamics: b.aerodynamics,
        propulsion: BeaverLaggedPowerplant { time_constant: tau },
        mass: b.mass,
        controls: b.controls,
        engine_states: &[("pz_engine", "inHg")],
        envelope: b.envelope,
        rate_term_coupling: b.rate_term_coupling,
        min_airspeed: b.min_airspeed,
        trim_controls: b.trim_controls,
        sensors: b.sensors,
        nav: b.nav,
    }
}

/// Mean aerodynamic chord c̄ (m).
pub const CHORD: f64 = 1.5875;
/// Wing span b (m).
pub const SPAN: f64 = 14.63;
/// Wing area S (m²).
pub const AREA: f64 = 23.23;
/// Mass m (kg).
pub const MASS: f64 = 2288.231;
/// Moments and product of inertia Ix, Iy, Iz, Jxz (kg m²); Jxy = Jyz = 0.
pub const INERTIA: [f64; 4] = [5368.39, 6928.93, 11158.75, 117.64];

/// FDC's reference cruise: level flight at 45 m/s true airspeed and 1828.8 m (6000 ft) at
/// 1800 RPM (the manifold pressure, 20 "Hg here, is the trim's first guess): the operating
/// point of the reference data, the examples and the benchmarks.
pub fn cruise_request<S: Scalar>() -> crate::trim::TrimRequest<S, NU> {
    crate::trim::TrimRequest::level(
        S::c(45.0),
        S::c(1828.8),
        S::ZERO,
        [0.0, 0.0, 0.0, 0.0, 1800.0, 20.0].map(S::c),
    )
}

/// FDC's published trim at [`cruise_request`] (reference README), state x and inputs u: the
/// starting point of runs that must not depend on this project's own trim (the firmware's
/// bit-for-bit check, the model benchmarks).
pub fn fdc_cruise_trim<S: Scalar>() -> ([S; NX], [S; NU]) {
    let (alpha, beta) = (0.144_388_76, -0.014_713_3);
    let x = [45.0, alpha, beta, 0.0, 0.0, 0.0, 0.0, alpha, 0.0, 0.0, 0.0, 1828.8].map(S::c);
    let u = [-0.042_522_08, 0.009_141_45, -0.045_971_38, 0.0, 1800.0, 21.071_626].map(S::c);
    (x, u)
}

/// The FDC Beaver in scalar type `S`.
///
/// Control limits are this project's nominal values (FDC imposes none in the model):
/// δe −30°…+20°, δa and δr ±20°, δf 0…40°, n 1600…2300 RPM, pz 10…30 "Hg.
pub fn beaver<S: Scalar>() -> Beaver<S> {
    let [ix, iy, iz, jxz] = INERTIA;
    let mass = MassProperties::new(
        S::c(MASS),
        Vec3::ZERO,
        S::c(ix),
        S::c(iy),
        S::c(iz),
        S::ZERO,
        S::c(jxz),
        S::ZERO,
    )
    // The constants are a valid rigid body; this branch is never taken.
    .unwrap_or_default();
    let deg = |d: f64| S::c(d.to_radians());
    let spec = |name, unit, description, min, max, role| ControlSpec {
        name,
        unit,
        description,
        min,
        max,
        default: S::ZERO,
        role,
    };
    Aircraft {
        name: "beaver",
        geometry: Geometry {
            chord: S::c(CHORD),
            span: S::c(SPAN),
            area: S::c(AREA),
        },
        atmosphere: SelectableAtmosphere::fdc(),
        aerodynamics: BeaverAero,
        propulsion: BeaverPowerplant,
        mass: ConstantMass(mass),
        controls: [
            spec(
                "deltae",
                "rad",
                "elevator deflection, positive trailing edge down",
                deg(-30.0),
                deg(20.0),
                ControlRole::Pitch,
            ),
            spec(
                "deltaa",
                "rad",
                "aileron deflection, positive rolls left",
                deg(-20.0),
                deg(20.0),
                ControlRole::Roll,
            ),
            spec(
                "deltar",
                "rad",
                "rudder deflection, positive yaws left",
                deg(-20.0),
                deg(20.0),
                ControlRole::Yaw,
            ),
            spec(
                "deltaf",
                "rad",
                "flap deflection",
                S::ZERO,
                deg(40.0),
                ControlRole::Flaps,
            ),
            ControlSpec {
                default: S::c(1800.0),
                ..spec(
                    "n",
                    "RPM",
                    "engine speed",
                    S::c(1600.0),
                    S::c(2300.0),
                    ControlRole::EngineSpeed,
                )
            },
            ControlSpec {
                default: S::c(20.0),
                ..spec(
                    "pz",
                    "inHg",
                    "manifold pressure",
                    S::c(10.0),
                    S::c(30.0),
                    ControlRole::Throttle,
                )
            },
        ],
        engine_states: &[],
        // FDC's valid envelope is the airspeed range of the data and nothing else: no α, β or
        // altitude limit is refused or flagged that the data do not have.
        envelope: Envelope {
            airspeed: (S::c(35.0), S::c(55.0)),
            ..Envelope::unlimited()
        },
        rate_term_coupling: RateTermCoupling::FdcVdot,
        min_airspeed: S::c(1.0),
        trim_controls: Some(TrimControls {
            elevator: inputs::DELTA_E,
            aileron: inputs::DELTA_A,
            rudder: inputs::DELTA_R,
            power: Some(inputs::PZ),
        }),
        sensors: SensorLocations::default(),
        nav: NavigationAids::default(),
    }
}

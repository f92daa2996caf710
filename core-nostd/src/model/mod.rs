//! The generic 6-DOF aircraft model (DASMAT's architecture).
//!
//! An [`Aircraft`] is configured by substituting sub-models through standard interfaces:
//! atmosphere ([`Atmosphere`]), aerodynamics ([`Aerodynamics`]), propulsion ([`Propulsion`]) and
//! mass ([`MassModel`]). Its state is `[S; N]`: the 12 rigid-body states of [`state`] followed by
//! `N − 12` engine states; its control inputs are `[S; M]`, with meaning and limits given by the
//! aircraft definition ([`ControlSpec`]). Wind enters as [`crate::wind::WindInput`].
//!
//! Equations (rigid body, constant mass per step, flat non-rotating earth): see
//! [`Aircraft::evaluate`].

mod equations;
mod error;
pub mod state;

pub use equations::{AirLoads, Evaluation};
pub use error::ModelError;

use crate::aero::Aerodynamics;
use crate::atmosphere::Atmosphere;
use crate::mass::MassModel;
use crate::math::Vec3;
use crate::propulsion::Propulsion;
use crate::Scalar;

/// Reference geometry for the aerodynamic coefficients.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Geometry<S> {
    /// Mean aerodynamic chord c̄ (m).
    pub chord: S,
    /// Wing span b (m).
    pub span: S,
    /// Wing area S (m²).
    pub area: S,
}

/// What a control is for: hosts (trim, autopilots, MAVLink, FlightGear) find an aircraft's
/// controls by role, never by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum ControlRole {
    /// Pitch (elevator).
    Pitch,
    /// Roll (ailerons).
    Roll,
    /// Yaw (rudder).
    Yaw,
    /// Thrust or power (throttle, manifold pressure): the trim's power control.
    Throttle,
    /// Flaps.
    Flaps,
    /// Engine or propeller speed (held).
    EngineSpeed,
    /// Engine failure (≥ 0.5 fails it).
    Failure,
    /// Anything else (held at its default).
    #[default]
    Other,
}

impl ControlRole {
    /// The name definition files use.
    pub const fn name(self) -> &'static str {
        match self {
            Self::Pitch => "pitch",
            Self::Roll => "roll",
            Self::Yaw => "yaw",
            Self::Throttle => "throttle",
            Self::Flaps => "flaps",
            Self::EngineSpeed => "engine-speed",
            Self::Failure => "failure",
            Self::Other => "other",
        }
    }
}

/// One control input of an aircraft: its name, unit and limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlSpec<S> {
    /// Short name used in scripts and files (e.g. `deltae`).
    pub name: &'static str,
    /// Unit (`rad`, `RPM`, `inHg`, …).
    pub unit: &'static str,
    /// What it is.
    pub description: &'static str,
    /// Lower limit.
    pub min: S,
    /// Upper limit.
    pub max: S,
    /// Default setting: the value a held control keeps and the trim's first guess.
    pub default: S,
    /// What it is for.
    pub role: ControlRole,
}

impl<S: Scalar> ControlSpec<S> {
    /// An unused control slot: aircraft with fewer controls than `M` (those loaded from
    /// definition files into a host's fixed-size model) fill the rest with it; hosts list only
    /// the used ones ([`Aircraft::used_controls`]).
    pub const UNUSED: Self = Self {
        name: "",
        unit: "",
        description: "",
        min: S::ZERO,
        max: S::ZERO,
        default: S::ZERO,
        role: ControlRole::Other,
    };
}

/// The flight envelope in which the model's data are valid. Leaving it is flagged in
/// [`Evaluation::envelope`], not an error: the physics still compute.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Envelope<S> {
    /// True airspeed range (m/s).
    pub airspeed: (S, S),
    /// Angle-of-attack range (rad).
    pub alpha: (S, S),
    /// Largest |β| (rad).
    pub beta_max: S,
    /// Altitude range (m).
    pub altitude: (S, S),
}

/// Bits of [`Evaluation::envelope`].
pub mod envelope_flags {
    /// Airspeed below the envelope.
    pub const AIRSPEED_LOW: u8 = 1;
    /// Airspeed above the envelope.
    pub const AIRSPEED_HIGH: u8 = 2;
    /// α outside the envelope.
    pub const ALPHA: u8 = 4;
    /// |β| outside the envelope.
    pub const BETA: u8 = 8;
    /// Altitude outside the envelope.
    pub const ALTITUDE: u8 = 16;
    /// A control input outside its limits.
    pub const CONTROL: u8 = 32;
    /// A table looked up outside its breakpoints (extrapolated or held, as the data say).
    pub const TABLE: u8 = 64;
    /// Each flag with what it says.
    pub const NAMES: [(u8, &str); 7] = [
        (AIRSPEED_LOW, "airspeed below range"),
        (AIRSPEED_HIGH, "airspeed above range"),
        (ALPHA, "angle of attack"),
        (BETA, "sideslip"),
        (ALTITUDE, "altitude"),
        (CONTROL, "controls"),
        (TABLE, "table lookups outside their breakpoints"),
    ];
}

impl<S: Scalar> Envelope<S> {
    /// An envelope that flags nothing but non-positive airspeed.
    pub fn unlimited() -> Self {
        let big = S::c(1e30);
        Self {
            airspeed: (S::ZERO, big),
            alpha: (-big, big),
            beta_max: big,
            altitude: (-big, big),
        }
    }
}

/// Positions of the sensors the observation outputs model, in the datum frame (m).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SensorLocations<S> {
    /// Accelerometer (IMU) location.
    pub accelerometer: Vec3<S>,
    /// Angle-of-attack vane location.
    pub alpha_vane: Vec3<S>,
    /// Sideslip vane location.
    pub beta_vane: Vec3<S>,
    /// Static port / altimeter location (for the altitude at the sensor).
    pub static_port: Vec3<S>,
}

/// Radio navigation aids for the navigation outputs: the stations and what the receivers are
/// tuned to ([`crate::nav::NavAids`]; the name is kept for the code written before `nav`).
pub type NavigationAids<S> = crate::nav::NavAids<S>;

/// How the α̇- and β̇-dependent aerodynamic forces enter the force equations.
///
/// Both variants solve the α̇ and β̇ equations exactly (a 2×2 linear system, no algebraic
/// loop) and use the solved α̇, β̇ in the moment equations.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum RateTermCoupling {
    /// The α̇ and β̇ force terms enter every force equation, V̇ included (physically exact).
    #[default]
    Exact,
    /// As FDC 1.3 computes the Beaver (its block XDOTCORR corrects β̇ only): V̇ is computed from
    /// the forces *without* the α̇ and β̇ terms. For the Beaver this changes V̇ by
    /// (q̄ S b/(2V)) CY_β̇ β̇ sin β / m, up to about 1e-4 m/s² in FDC's trim files, whose stored
    /// derivatives can only be reproduced this way.
    FdcVdot,
}

/// Which control inputs a trim solves for (indices into the control vector).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct TrimControls {
    /// The pitch control (elevator).
    pub elevator: usize,
    /// The roll control (aileron).
    pub aileron: usize,
    /// The yaw control (rudder).
    pub rudder: usize,
    /// The power control (throttle, manifold pressure), if the aircraft has one.
    pub power: Option<usize>,
}

/// A generic aircraft: `N` states (12 rigid-body + engine states), `M` control inputs.
#[derive(Clone, Copy, Debug)]
pub struct Aircraft<S, Atm, Aero, Prop, Mass, const N: usize, const M: usize> {
    /// Name of the aircraft definition.
    pub name: &'static str,
    /// Reference geometry.
    pub geometry: Geometry<S>,
    /// Atmosphere model.
    pub atmosphere: Atm,
    /// Aerodynamic model.
    pub aerodynamics: Aero,
    /// Propulsion system.
    pub propulsion: Prop,
    /// Mass model.
    pub mass: Mass,
    /// Control inputs: names, units, limits.
    pub controls: [ControlSpec<S>; M],
    /// Names of the engine states (index 12 on), with units.
    pub engine_states: &'static [(&'static str, &'static str)],
    /// Valid envelope (flagged when left).
    pub envelope: Envelope<S>,
    /// How the α̇ and β̇ aerodynamic terms enter the force equations.
    pub rate_term_coupling: RateTermCoupling,
    /// Smallest true airspeed at which the equations are evaluated at all (m/s); below it the
    /// evaluation is an error.
    pub min_airspeed: S,
    /// The controls a trim solves for; `None` for aircraft that cannot be trimmed.
    pub trim_controls: Option<TrimControls>,
    /// Sensor locations.
    pub sensors: SensorLocations<S>,
    /// Navigation aids.
    pub nav: NavigationAids<S>,
}

impl<S, Atm, Aero, Prop, Mass, const N: usize, const M: usize> Aircraft<S, Atm, Aero, Prop, Mass, N, M>
where
    S: Scalar,
    Atm: Atmosphere<S>,
    Aero: Aerodynamics<S, M>,
    Prop: Propulsion<S, M>,
    Mass: MassModel<S>,
{
    /// An aircraft from its sub-models, with no envelope limits, sensors at the datum origin,
    /// default navigation aids, exact α̇/β̇ coupling, a 1 m/s minimum airspeed and no engine-state
    /// names. Set the public fields to change any of these.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        name: &'static str,
        geometry: Geometry<S>,
        atmosphere: Atm,
        aerodynamics: Aero,
        propulsion: Prop,
        mass: Mass,
        controls: [ControlSpec<S>; M],
    ) -> Self {
        #[allow(clippy::let_unit_value)]
        let () = Self::STATE_SIZE_OK;
        Self {
            name,
            geometry,
            atmosphere,
            aerodynamics,
            propulsion,
            mass,
            controls,
            engine_states: &[],
            envelope: Envelope::unlimited(),
            rate_term_coupling: RateTermCoupling::Exact,
            min_airspeed: S::ONE,
            trim_controls: None,
            sensors: SensorLocations::default(),
            nav: NavigationAids::default(),
        }
    }

    /// This aircraft with the aerodynamic model `aerodynamics` in place of its own, all else
    /// kept (a fitted model on a template aircraft, a model against its reference).
    pub fn with_aerodynamics<A: Aerodynamics<S, M>>(self, aerodynamics: A) -> Aircraft<S, Atm, A, Prop, Mass, N, M> {
        Aircraft {
            name: self.name,
            geometry: self.geometry,
            atmosphere: self.atmosphere,
            aerodynamics,
            propulsion: self.propulsion,
            mass: self.mass,
            controls: self.controls,
            engine_states: self.engine_states,
            envelope: self.envelope,
            rate_term_coupling: self.rate_term_coupling,
            min_airspeed: self.min_airspeed,
            trim_controls: self.trim_controls,
            sensors: self.sensors,
            nav: self.nav,
        }
    }

    /// Compile-time check that the state size is 12 plus the propulsion system's states.
    pub const STATE_SIZE_OK: () = assert!(
        N == state::RIGID_BODY_STATES + Prop::STATES,
        "N must be 12 + engine states"
    );
    /// Number of states.
    pub const NX: usize = N;
    /// Number of control inputs.
    pub const NU: usize = M;

    /// The name of state `i` (rigid-body names, then the engine states'), or `"?"`.
    pub fn state_name(&self, i: usize) -> &'static str {
        state::STATE_NAMES
            .get(i)
            .copied()
            .or_else(|| i.checked_sub(12).and_then(|k| self.engine_states.get(k)).map(|s| s.0))
            .unwrap_or("?")
    }

    /// The used controls: all `M`, or those before the first [`ControlSpec::UNUSED`] slot.
    pub fn used_controls(&self) -> &[ControlSpec<S>] {
        let n = self.controls.iter().position(|c| c.name.is_empty()).unwrap_or(M);
        self.controls.get(..n).unwrap_or(&self.controls)
    }

    /// The index of the (first) control with role `role`.
    pub fn control_with_role(&self, role: ControlRole) -> Option<usize> {
        self.used_controls().iter().position(|c| c.role == role)
    }

    /// Control inputs limited to their ranges.
    pub fn clamp_controls(&self, u: &[S; M]) -> [S; M] {
        core::array::from_fn(|i| u[i].clamp_to(self.controls[i].min, self.controls[i].max))
    }
}

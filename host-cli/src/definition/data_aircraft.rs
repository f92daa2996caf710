//! The type of an aircraft built from a definition file: the core's generic six-degree-of-freedom
//! model with the program aerodynamics, propulsion and mass, and its capacities (controls,
//! registers).

use dasmat_core::aero::ProgramAero;
use dasmat_core::atmosphere::SelectableAtmosphere;
use dasmat_core::mass::ProgramMass;
use dasmat_core::model::Aircraft;
use dasmat_core::propulsion::ProgramPropulsion;

/// Largest number of controls of an aircraft loaded from a definition file.
pub const MAX_CONTROLS: usize = 10;
/// Register capacity of a loaded aircraft's programs (see [`super::compile`]).
pub const REGISTERS: usize = super::compile::MAX_REGISTERS;

/// An aircraft loaded from a definition file, in f64, with `K` engine states (`N` = 12 + `K`).
pub type DataAircraft<const K: usize, const N: usize> = DataAircraftOf<f64, K, N>;

/// A loaded aircraft in scalar type `S` (the host runs f64; f32 is the flight computer's, for
/// the bit-for-bit check of compiled firmware data).
pub type DataAircraftOf<S, const K: usize, const N: usize> = Aircraft<
    S,
    SelectableAtmosphere,
    ProgramAero<'static, S, REGISTERS>,
    ProgramPropulsion<'static, S, K, REGISTERS>,
    ProgramMass<'static, S, REGISTERS>,
    N,
    MAX_CONTROLS,
>;

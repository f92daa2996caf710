//! # dasmat-core
//!
//! The flight-dynamics models of dasmat-rs, for the host and for a flight computer alike:
//! `#![no_std]`, no allocator, fixed sizes, no panics on any input, generic over the scalar
//! ([`Scalar`]: `f64` on the host, `f32` on board).
//!
//! | module | contents |
//! |---|---|
//! | [`atmosphere`] | ISA 1976 and the FDC atmosphere |
//! | [`airdata`] | Mach, dynamic/impact pressure, EAS, CAS, Reynolds number |
//! | [`frames`] | earth, body, stability, air-path and datum frames; rotations |
//! | [`earth`] | WGS-84: geodetic ↔ ECEF positions, point-mass and J2 gravitation |
//! | [`model`] | the generic 6-DOF aircraft model and its equations of motion |
//! | [`aero`], [`propulsion`], [`mass`], [`wind`], [`turbulence`] | sub-model interfaces and library |
//! | [`aircraft`] | aircraft definitions: the DHC-2 Beaver |
//! | [`calc`] | compiled calculations and N-D tables: the evaluator of aircraft defined as data |
//! | [`nav`] | radio navigation (NAVLIB): runways with their ILS, VOR, DME, receivers with coverage and flags |
//! | [`outputs`] | observation outputs and their static signal catalogue |
//! | [`integrators`] | Euler, RK4, Dormand–Prince 5(4) |
//! | [`signals`] | input-signal generators |
//! | [`random`] | seeded xoshiro256** generator, uniform and normal samples |
//! | [`control`] | control blocks: gains, limits, PID, transfer functions, state space, actuators, delays, schedules |
//! | [`trim`] | steady flight: wings level, turns, pull-up, roll |
//! | [`linearize`] | A, B, C, D (and wind-input matrices) by central differences |
//! | [`modes`] | eigenvalues, eigenvectors and the classic modes |
//! | [`fc`] | the flight computer's portable logic: an APILOT1-style autopilot in f32 |
//! | [`link`] | the flight-computer link protocol: COBS frames with CRC-32C, messages, decoder |
//!
//! Units are SI with angles in radians throughout, except where an aircraft's own inputs say
//! otherwise (the Beaver's engine speed in RPM and manifold pressure in inches of mercury).
#![no_std]
#![deny(missing_docs)]
// `!(x > y)` is the deliberate NaN-catching form of every range check here: it is true for NaN,
// where `x <= y` would be false and let NaN through.
#![allow(clippy::neg_cmp_op_on_partial_ord)]
// Matrix code indexes rows and columns the way the equations are written.
#![allow(clippy::needless_range_loop)]

pub mod aero;
pub mod aircraft;
pub mod airdata;
pub mod atmosphere;
pub mod calc;
pub mod control;
pub mod earth;
pub mod fc;
pub mod frames;
pub mod integrators;
pub mod linearize;
pub mod link;
pub mod mass;
pub mod math;
pub mod model;
pub mod modes;
pub mod nav;
pub mod outputs;
pub mod propulsion;
pub mod random;
mod scalar;
pub mod signals;
pub mod trim;
pub mod turbulence;
pub mod wind;

pub use scalar::{all_finite, Scalar};

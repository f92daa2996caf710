//! Propulsion from a compiled calculation ([`crate::calc::Program`]): engines loaded from a
//! definition file, with their thrust, their states and their slipstream effects.

use super::{EngineMount, FuelTank, PerEngine, Propulsion, PropulsionInput, PropulsionOutput};
use crate::aero::Coeffs6;
use crate::calc::{ModelInput as I, Program, NONE};
use crate::frames::datum_to_body_offset;
use crate::math::Vec3;
use crate::Scalar;

/// One engine of a [`ProgramPropulsion`]: where it is mounted, and which registers hold its
/// thrust (N, along its axis), shaft power (W), fuel flow (kg/s) and whether it runs (≠ 0).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProgramEngine<S> {
    /// Position, toe, tilt (its failure input is applied by the program itself).
    pub mount: EngineMount<S>,
    /// Register of the thrust (N).
    pub thrust: u16,
    /// Register of the shaft power (W), or [`NONE`].
    pub power: u16,
    /// Register of the fuel flow (kg/s), or [`NONE`] (no fuel flow).
    pub fuel_flow: u16,
    /// Register that is 0 while the engine is failed or out of fuel, or [`NONE`] (always runs).
    pub running: u16,
}

/// A propulsion system computed by a program over at most `R` registers, with `K` engine states.
///
/// The program sees the [`crate::calc::ModelInput`] registers (no rates, no thrust
/// coefficient), the `M` controls (from register [`crate::calc::CONDITION_INPUTS`]) and the `K`
/// engine states (from register `first_state`). Its results:
/// - each engine's thrust along its axis, at its mount ([`ProgramEngine`]);
/// - optionally a force (N, body axes) and a moment (N m, body axes) acting at
///   `reference_point` (datum frame), for models that give body forces directly (DAVE-ML);
/// - optionally coefficient increments (body axes, about the c.g., dimensioned like the
///   aerodynamic ones), for slipstream models such as the FDC Beaver's;
/// - the thrust coefficient handed to the aerodynamics, and the `K` state derivatives;
/// - with a fuel tank ([`FuelTank`]), the last state is the fuel on board (kg), its derivative
///   −Σ fuel flows (the program computes it), each engine's thrust, power and fuel flow zero
///   while the fuel is not above zero.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProgramPropulsion<'a, S, const K: usize, const R: usize> {
    /// The calculation.
    pub program: Program<'a, S>,
    /// The engines.
    pub engines: &'a [ProgramEngine<S>],
    /// Registers of a body force X, Y, Z (N) at `reference_point`.
    pub force: [u16; 3],
    /// Registers of a body moment L, M, N (N m) about `reference_point`.
    pub moment: [u16; 3],
    /// Point where `force` acts, datum frame (m).
    pub reference_point: Vec3<S>,
    /// Registers of coefficient increments CX, CY, CZ, Cl, Cm, Cn.
    pub coefficients: [u16; 6],
    /// Register of the thrust coefficient.
    pub thrust_coefficient: u16,
    /// Register of a shaft power (W) not tied to an engine, or [`NONE`].
    pub power: u16,
    /// Registers of the engine-state derivatives.
    pub state_derivatives: [u16; K],
    /// Register of the first engine state (the states follow it).
    pub first_state: u16,
    /// The fuel tank, when the last state is the fuel on board.
    pub fuel: Option<FuelTank<S>>,
}

impl<S, const K: usize, const R: usize> ProgramPropulsion<'_, S, K, R> {
    /// Calls `f` with each register [`Propulsion::evaluate`] reads after a run: every
    /// one, as the machine code made for these registers ([`crate::calc::Native::for_outputs`])
    /// leaves no other. Its output fields are read as they were when that code was made.
    pub fn registers_read(&self, mut f: impl FnMut(u16)) {
        for e in self.engines {
            [e.thrust, e.power, e.fuel_flow, e.running].into_iter().for_each(&mut f);
        }
        self.force
            .iter()
            .chain(&self.moment)
            .chain(&self.coefficients)
            .for_each(|&r| f(r));
        [self.thrust_coefficient, self.power].into_iter().for_each(&mut f);
        self.state_derivatives.iter().for_each(|&r| f(r));
    }
}

impl<S: Scalar, const K: usize, const R: usize, const M: usize> Propulsion<S, M> for ProgramPropulsion<'_, S, K, R> {
    const STATES: usize = K;
    fn fuel(&self) -> Option<FuelTank<S>> {
        self.fuel
    }
    #[inline]
    fn evaluate(&self, input: &PropulsionInput<S>, u: &[S; M], x: &[S], dx: &mut [S]) -> PropulsionOutput<S> {
        let a = &input.atmosphere;
        let load = |r: &mut [S]| {
            let mach = if self.program.reads(I::Mach as usize) {
                input.v / a.speed_of_sound
            } else {
                S::ZERO
            };
            let vals = [
                (I::V, input.v),
                (I::Alpha, input.alpha),
                (I::Beta, input.beta),
                (I::Mach, mach),
                (I::Qdyn, input.qdyn),
                (I::Density, a.density),
                (I::Altitude, input.altitude),
                (I::Pressure, a.pressure),
                (I::Temperature, a.temperature),
                (I::SpeedOfSound, a.speed_of_sound),
            ];
            crate::calc::write_conditions(r, &vals, u);
            for (dst, &v) in r.iter_mut().skip(self.first_state as usize).zip(x.iter().take(K)) {
                *dst = v;
            }
        };
        // The result is built from values, not as a default filled in: the engines' table by
        // constant indexes and the sums in scalars, so that the compiler keeps it in registers
        // and writes it once (a default filled in through a loop's index lived on the stack
        // and was copied, 16 bytes at a time over 8-byte stores, on every call). An engine's
        // registers are read for the table and again for the sums: two loads each, cheaper
        // than the copy.
        let read = |r: &[S], outside: bool| {
            let g = |reg: u16| Program::read(r, reg);
            let running = |e: &ProgramEngine<S>| e.running == NONE || g(e.running) != S::ZERO;
            let engines = core::array::from_fn(|k| match self.engines.get(k) {
                Some(e) => PerEngine {
                    thrust: g(e.thrust),
                    power: g(e.power),
                    fuel_flow: g(e.fuel_flow),
                    running: running(e),
                },
                None => PerEngine::default(),
            });
            let (mut force, mut moment) = (Vec3::default(), Vec3::default());
            let (mut thrust, mut power, mut fuel_flow) = (S::ZERO, S::ZERO, S::ZERO);
            for e in self.engines {
                let t = g(e.thrust);
                fuel_flow += g(e.fuel_flow);
                let f = e.mount.direction().scale(t);
                let arm = datum_to_body_offset(e.mount.position, input.cg);
                force += f;
                moment += arm.cross(f);
                thrust += t;
                power += g(e.power);
            }
            let f = Vec3::new(g(self.force[0]), g(self.force[1]), g(self.force[2]));
            let m = Vec3::new(g(self.moment[0]), g(self.moment[1]), g(self.moment[2]));
            let arm = datum_to_body_offset(self.reference_point, input.cg);
            force += f;
            moment += m + arm.cross(f);
            if self.engines.is_empty() {
                thrust = f.x;
            }
            power += g(self.power);
            for (d, &reg) in dx.iter_mut().zip(&self.state_derivatives) {
                *d = g(reg);
            }
            let c = self.coefficients;
            PropulsionOutput {
                force,
                moment,
                coefficients: Coeffs6 {
                    cx: g(c[0]),
                    cy: g(c[1]),
                    cz: g(c[2]),
                    cl: g(c[3]),
                    cm: g(c[4]),
                    cn: g(c[5]),
                },
                power,
                thrust,
                thrust_coefficient: g(self.thrust_coefficient),
                outside_data: outside,
                fuel_flow,
                engines,
                engine_count: self.engines.len(),
            }
        };
        self.program.with_registers::<R, _>(load, read)
    }
}

/// The registers of a [`ProgramPropulsion`] that has none of a kind: all [`NONE`].
pub const NO_REGISTERS: [u16; 6] = [NONE; 6];

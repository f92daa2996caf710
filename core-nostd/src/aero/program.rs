//! Aerodynamics from a compiled calculation ([`crate::calc::Program`]): the form every aircraft
//! loaded from a definition file takes, polynomial, tabulated or both.

use super::{AeroCoefficients, AeroInput, Aerodynamics, CoefficientAxes, Coeffs6};
use crate::calc::{ModelInput as I, Program};
use crate::math::Vec3;
use crate::Scalar;

/// An aerodynamic model computed by a program over at most `R` registers.
///
/// The program sees the [`crate::calc::ModelInput`] registers (p, q, r recovered from the
/// dimensionless rates with the geometry given here) and the `M` controls; `outputs` names the
/// registers holding C₀ (CX, CY, CZ, Cl, Cm, Cn), then ∂C/∂(α̇ c̄/V), then ∂C/∂(β̇ b/(2V))
/// ([`crate::calc::NONE`] for a coefficient that is zero).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ProgramAero<'a, S, const R: usize> {
    /// The calculation.
    pub program: Program<'a, S>,
    /// Registers of the 18 outputs.
    pub outputs: [u16; 18],
    /// Axes the coefficients are given in.
    pub axes: CoefficientAxes,
    /// Moment reference point, datum frame (m).
    pub reference_point: Vec3<S>,
    /// Wing span b (m), to recover p and r from p̂ and r̂.
    pub span: S,
    /// Mean aerodynamic chord c̄ (m), to recover q from q̂.
    pub chord: S,
}

/// Writes the flight-condition and control registers of an aerodynamic program.
#[inline(always)]
pub(crate) fn load_aero_inputs<S: Scalar, const M: usize>(
    p: &Program<'_, S>,
    r: &mut [S],
    x: &AeroInput<S>,
    u: &[S; M],
    span: S,
    chord: S,
) {
    // The dimensional rates only where the program reads them (two divisions).
    let (mut pp, mut qq, mut rr) = (S::ZERO, S::ZERO, S::ZERO);
    if p.reads(I::P as usize) || p.reads(I::R as usize) {
        let two_v_b = S::c(2.0) * x.v / span;
        pp = x.p_hat * two_v_b;
        rr = x.r_hat * two_v_b;
    }
    if p.reads(I::Q as usize) {
        qq = x.q_hat * x.v / chord;
    }
    let vals = [
        (I::V, x.v),
        (I::Alpha, x.alpha),
        (I::Beta, x.beta),
        (I::P, pp),
        (I::Q, qq),
        (I::R, rr),
        (I::PHat, x.p_hat),
        (I::QHat, x.q_hat),
        (I::RHat, x.r_hat),
        (I::Mach, x.mach),
        (I::Qdyn, x.qdyn),
        (I::Density, x.density),
        (I::Altitude, x.altitude),
        (I::Pressure, x.pressure),
        (I::Temperature, x.temperature),
        (I::SpeedOfSound, x.speed_of_sound),
        (I::ThrustCoefficient, x.thrust_coefficient),
        (I::UGust, x.u_gust),
        (I::AlphaGust, x.alpha_gust),
        (I::BetaGust, x.beta_gust),
        (I::UGustAsym, x.u_gust_asym),
        (I::AlphaGustAsym, x.alpha_gust_asym),
    ];
    crate::calc::write_conditions(r, &vals, u);
}

impl<S, const R: usize> ProgramAero<'_, S, R> {
    /// Calls `f` with each register [`Aerodynamics::coefficients`] reads after a run: every
    /// one, as the machine code made for these registers ([`crate::calc::Native::for_outputs`])
    /// leaves no other. Its output fields are read as they were when that code was made.
    pub fn registers_read(&self, mut f: impl FnMut(u16)) {
        self.outputs.iter().for_each(|&r| f(r));
    }
}

fn coeffs<S: Scalar>(r: &[S], regs: &[u16]) -> Coeffs6<S> {
    let g = |k: usize| Program::read(r, regs.get(k).copied().unwrap_or(crate::calc::NONE));
    Coeffs6 {
        cx: g(0),
        cy: g(1),
        cz: g(2),
        cl: g(3),
        cm: g(4),
        cn: g(5),
    }
}

impl<S: Scalar, const R: usize, const M: usize> Aerodynamics<S, M> for ProgramAero<'_, S, R> {
    fn axes(&self) -> CoefficientAxes {
        self.axes
    }
    fn reference_point(&self) -> Vec3<S> {
        self.reference_point
    }
    /// A rate term is there when one of its six outputs is defined.
    #[inline]
    fn rate_terms(&self) -> (bool, bool) {
        let defined = |o: &[u16]| o.iter().any(|&r| r != crate::calc::NONE);
        (defined(&self.outputs[6..12]), defined(&self.outputs[12..18]))
    }
    #[inline]
    fn coefficients(&self, x: &AeroInput<S>, u: &[S; M]) -> AeroCoefficients<S> {
        self.program.with_registers::<R, _>(
            |r| load_aero_inputs(&self.program, r, x, u, self.span, self.chord),
            |r, outside| AeroCoefficients {
                base: coeffs(r, &self.outputs[0..6]),
                alpha_dot: coeffs(r, &self.outputs[6..12]),
                beta_dot: coeffs(r, &self.outputs[12..18]),
                outside_data: outside,
            },
        )
    }
}

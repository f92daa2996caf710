//! The Beaver's engine and propeller: power from engine speed and manifold pressure, and the
//! slipstream's effect on the coefficients through the pressure jump dpt.

use super::inputs::{N, PZ};
use crate::aero::Coeffs6;
use crate::propulsion::{Propulsion, PropulsionInput, PropulsionOutput};
use crate::Scalar;

/// The Pratt & Whitney R-985 and its propeller as FDC models them (a static engine, no states).
///
/// - P = 0.7355 (−326.5 + 0.00412 (pz + 7.4)(n + 2010) + (408.0 − 0.0965 n)(1 − ρ/1.225)) (kW)
/// - dpt = 0.08696 + 191.18 P / (½ ρ V³) (-)
/// - CXp = 0.1161 dpt + 0.1453 α dpt², CZp = −0.1563 dpt, Cmp = −0.07895 dpt,
///   Clp = −0.01406 α² dpt, Cnp = −0.003026 dpt³, CYp = 0,
///
/// dimensioned like the aerodynamic coefficients (body axes, about the c.g.).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BeaverPowerplant;

impl BeaverPowerplant {
    /// Engine power P (kW) at engine speed `n` (RPM), manifold pressure `pz` ("Hg), density `rho`.
    #[inline(always)]
    pub fn power_kw<S: Scalar>(n: S, pz: S, rho: S) -> S {
        S::c(0.7355)
            * (S::c(-326.5)
                + S::c(0.00412) * (pz + S::c(7.4)) * (n + S::c(2010.0))
                + (S::c(408.0) - S::c(0.0965) * n) * (S::ONE - rho * S::c(1.0 / 1.225)))
    }
    /// Pressure jump across the propeller dpt = 0.08696 + 191.18 P / (½ ρ V³) (P in kW).
    #[inline(always)]
    pub fn dpt<S: Scalar>(power_kw: S, rho: S, v: S) -> S {
        S::c(0.08696) + power_kw * (S::c(191.18) / (S::c(0.5) * rho * v * v * v))
    }
    /// The output at engine speed `n` (RPM) and manifold pressure `pz` ("Hg).
    #[inline(always)]
    pub fn output<S: Scalar>(input: &PropulsionInput<S>, n: S, pz: S) -> PropulsionOutput<S> {
        let rho = input.atmosphere.density;
        let p = Self::power_kw(n, pz, rho);
        let dpt = Self::dpt(p, rho, input.v);
        let a = input.alpha;
        let coefficients = Coeffs6 {
            cx: S::c(0.1161) * dpt + S::c(0.1453) * a * dpt * dpt,
            cy: S::ZERO,
            cz: S::c(-0.1563) * dpt,
            cl: S::c(-0.01406) * a * a * dpt,
            cm: S::c(-0.07895) * dpt,
            cn: S::c(-0.003026) * dpt * dpt * dpt,
        };
        PropulsionOutput {
            coefficients,
            power: p * S::c(1000.0),
            thrust_coefficient: dpt,
            ..Default::default()
        }
    }
}

impl<S: Scalar, const M: usize> Propulsion<S, M> for BeaverPowerplant {
    const STATES: usize = 0;
    #[inline(always)]
    fn evaluate(&self, input: &PropulsionInput<S>, u: &[S; M], _: &[S], _: &mut [S]) -> PropulsionOutput<S> {
        let n = u.get(N).copied().unwrap_or(S::ZERO);
        let pz = u.get(PZ).copied().unwrap_or(S::ZERO);
        Self::output(input, n, pz)
    }
}

/// The Beaver's powerplant with a manifold-pressure lag: one engine state, the manifold
/// pressure the engine actually has (in "Hg), following the commanded pz with
/// ṗz = (pz_cmd − pz)/τ. This is this project's extension for engine-dynamics studies (FDC's
/// Beaver has a static engine); in steady state it equals [`BeaverPowerplant`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BeaverLaggedPowerplant<S> {
    /// Time constant τ of the manifold pressure (s), > 0.
    pub time_constant: S,
}

impl<S: Scalar, const M: usize> Propulsion<S, M> for BeaverLaggedPowerplant<S> {
    const STATES: usize = 1;
    #[inline(always)]
    fn evaluate(&self, input: &PropulsionInput<S>, u: &[S; M], x: &[S], dx: &mut [S]) -> PropulsionOutput<S> {
        let n = u.get(N).copied().unwrap_or(S::ZERO);
        let cmd = u.get(PZ).copied().unwrap_or(S::ZERO);
        let pz = x.first().copied().unwrap_or(cmd);
        if let Some(d) = dx.first_mut() {
            *d = (cmd - pz) / self.time_constant;
        }
        BeaverPowerplant::output(input, n, pz)
    }
}

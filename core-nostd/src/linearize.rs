//! Linearization (FDC's ACLIN): A, B, C, D about an operating point by central differences.
//!
//! ẋ = f(x, u, w), y = g(x, u, w) with w the six wind inputs (uw, vw, ww, u̇w, v̇w, ẇw) gives
//! δẋ = A δx + B δu + E δw, δy = C δx + D δu + F δw. Each column j uses the step
//! hⱼ = s · max(|vⱼ|, 1) in the variable's own unit, s = ε^(1/3) by default (≈ 6e-6 in f64): the
//! truncation error O(h²) and the rounding error O(ε/h) balance there.

use crate::aero::Aerodynamics;
use crate::atmosphere::Atmosphere;
use crate::mass::MassModel;
use crate::math::Vec3;
use crate::model::state::{ALPHA, BETA, H, P, PHI, PSI, Q, R, THETA, V, XE, YE};
use crate::model::{Aircraft, ModelError, TrimControls};
use crate::outputs::SignalId;
use crate::propulsion::Propulsion;
use crate::wind::WindInput;
use crate::Scalar;

/// Number of wind inputs.
pub const WIND_INPUTS: usize = 6;
/// Names of the wind inputs, in order.
pub const WIND_INPUT_NAMES: [&str; WIND_INPUTS] = ["uw", "vw", "ww", "uwdot", "vwdot", "wwdot"];
/// Units of the wind inputs.
pub const WIND_INPUT_UNITS: [&str; WIND_INPUTS] = ["m/s", "m/s", "m/s", "m/s^2", "m/s^2", "m/s^2"];
/// The longitudinal states, FDC's order: V, α, θ, q, H, xe.
pub const LONGITUDINAL_STATES: [usize; 6] = [V, ALPHA, THETA, Q, H, XE];
/// The lateral states, FDC's order: β, φ, p, r, ψ, ye.
pub const LATERAL_STATES: [usize; 6] = [BETA, PHI, P, R, PSI, YE];

/// A linear model about (x0, u0, w0), with `P` chosen observation outputs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LinearModel<S, const N: usize, const M: usize, const P: usize> {
    /// Operating-point state.
    pub x0: [S; N],
    /// Operating-point controls.
    pub u0: [S; M],
    /// Operating-point wind inputs.
    pub w0: [S; WIND_INPUTS],
    /// State derivatives at the operating point.
    pub xdot0: [S; N],
    /// Output values at the operating point.
    pub y0: [S; P],
    /// The outputs, in row order of C, D, F.
    pub outputs: [SignalId; P],
    /// ∂f/∂x.
    pub a: [[S; N]; N],
    /// ∂f/∂u.
    pub b: [[S; M]; N],
    /// ∂f/∂w (wind inputs).
    pub e: [[S; WIND_INPUTS]; N],
    /// ∂g/∂x.
    pub c: [[S; N]; P],
    /// ∂g/∂u.
    pub d: [[S; M]; P],
    /// ∂g/∂w.
    pub f: [[S; WIND_INPUTS]; P],
}

fn wind_from<S: Scalar>(w: &[S; WIND_INPUTS]) -> WindInput<S> {
    WindInput {
        velocity: Vec3::new(w[0], w[1], w[2]),
        rate: Vec3::new(w[3], w[4], w[5]),
        rotary: Vec3::ZERO,
        gust: Vec3::ZERO,
    }
}

impl<S, Atm, Aero, Prop, Mass, const N: usize, const M: usize> Aircraft<S, Atm, Aero, Prop, Mass, N, M>
where
    S: Scalar,
    Atm: Atmosphere<S>,
    Aero: Aerodynamics<S, M>,
    Prop: Propulsion<S, M>,
    Mass: MassModel<S>,
{
    /// Derivatives and chosen outputs at (x, u, w).
    fn f_and_y<const P: usize>(
        &self,
        x: &[S; N],
        u: &[S; M],
        w: &[S; WIND_INPUTS],
        outputs: &[SignalId; P],
    ) -> Result<([S; N], [S; P]), ModelError> {
        let e = self.evaluate(x, u, &wind_from(w))?;
        let y = if P > 0 {
            let o = self.observe(x, &e);
            core::array::from_fn(|i| o.get(outputs[i]))
        } else {
            [S::ZERO; P]
        };
        Ok((e.xdot, y))
    }

    /// Linearizes about (x0, u0) in calm air, for the observation outputs `outputs`, with the
    /// default relative step ε^(1/3).
    pub fn linearize<const P: usize>(
        &self,
        x0: &[S; N],
        u0: &[S; M],
        outputs: [SignalId; P],
    ) -> Result<LinearModel<S, N, M, P>, ModelError> {
        self.linearize_with_step(
            x0,
            u0,
            &[S::ZERO; WIND_INPUTS],
            outputs,
            S::EPSILON.powf(S::c(1.0 / 3.0)),
        )
    }

    /// Linearizes about (x0, u0, w0) with relative step `step` (see the module docs).
    pub fn linearize_with_step<const P: usize>(
        &self,
        x0: &[S; N],
        u0: &[S; M],
        w0: &[S; WIND_INPUTS],
        outputs: [SignalId; P],
        step: S,
    ) -> Result<LinearModel<S, N, M, P>, ModelError> {
        let (xdot0, y0) = self.f_and_y(x0, u0, w0, &outputs)?;
        let mut lin = LinearModel {
            x0: *x0,
            u0: *u0,
            w0: *w0,
            xdot0,
            y0,
            outputs,
            a: [[S::ZERO; N]; N],
            b: [[S::ZERO; M]; N],
            e: [[S::ZERO; WIND_INPUTS]; N],
            c: [[S::ZERO; N]; P],
            d: [[S::ZERO; M]; P],
            f: [[S::ZERO; WIND_INPUTS]; P],
        };
        let h = |v: S| step * v.abs().max(S::ONE);
        for j in 0..N {
            let (mut xp, mut xm) = (*x0, *x0);
            let hj = h(x0[j]);
            xp[j] += hj;
            xm[j] -= hj;
            let ((fp, yp), (fm, ym)) = (
                self.f_and_y(&xp, u0, w0, &outputs)?,
                self.f_and_y(&xm, u0, w0, &outputs)?,
            );
            let inv = S::ONE / (xp[j] - xm[j]);
            for i in 0..N {
                lin.a[i][j] = (fp[i] - fm[i]) * inv;
            }
            for i in 0..P {
                lin.c[i][j] = (yp[i] - ym[i]) * inv;
            }
        }
        for j in 0..M {
            let (mut up, mut um) = (*u0, *u0);
            let hj = h(u0[j]);
            up[j] += hj;
            um[j] -= hj;
            let ((fp, yp), (fm, ym)) = (
                self.f_and_y(x0, &up, w0, &outputs)?,
                self.f_and_y(x0, &um, w0, &outputs)?,
            );
            let inv = S::ONE / (up[j] - um[j]);
            for i in 0..N {
                lin.b[i][j] = (fp[i] - fm[i]) * inv;
            }
            for i in 0..P {
                lin.d[i][j] = (yp[i] - ym[i]) * inv;
            }
        }
        for j in 0..WIND_INPUTS {
            let (mut wp, mut wm) = (*w0, *w0);
            let hj = h(w0[j]);
            wp[j] += hj;
            wm[j] -= hj;
            let ((fp, yp), (fm, ym)) = (
                self.f_and_y(x0, u0, &wp, &outputs)?,
                self.f_and_y(x0, u0, &wm, &outputs)?,
            );
            let inv = S::ONE / (wp[j] - wm[j]);
            for i in 0..N {
                lin.e[i][j] = (fp[i] - fm[i]) * inv;
            }
            for i in 0..P {
                lin.f[i][j] = (yp[i] - ym[i]) * inv;
            }
        }
        Ok(lin)
    }
}

impl<S: Scalar, const N: usize, const M: usize, const P: usize> LinearModel<S, N, M, P> {
    /// The sub-model of the chosen states and controls: (A[states, states], B[states, inputs]).
    /// Indices out of range give zero rows/columns.
    pub fn select<const R: usize, const Q: usize>(
        &self,
        states: [usize; R],
        inputs: [usize; Q],
    ) -> ([[S; R]; R], [[S; Q]; R]) {
        let at = |i: usize, j: usize| self.a.get(i).and_then(|r| r.get(j)).copied().unwrap_or(S::ZERO);
        let bt = |i: usize, j: usize| self.b.get(i).and_then(|r| r.get(j)).copied().unwrap_or(S::ZERO);
        (
            core::array::from_fn(|i| core::array::from_fn(|j| at(states[i], states[j]))),
            core::array::from_fn(|i| core::array::from_fn(|j| bt(states[i], inputs[j]))),
        )
    }

    /// The longitudinal model: states [`LONGITUDINAL_STATES`], inputs (elevator, power); the
    /// power column is zero for an aircraft without one.
    pub fn longitudinal(&self, tc: &TrimControls) -> ([[S; 6]; 6], [[S; 2]; 6]) {
        self.select(LONGITUDINAL_STATES, [tc.elevator, tc.power.unwrap_or(usize::MAX)])
    }

    /// The lateral model: states [`LATERAL_STATES`], inputs (aileron, rudder).
    pub fn lateral(&self, tc: &TrimControls) -> ([[S; 6]; 6], [[S; 2]; 6]) {
        self.select(LATERAL_STATES, [tc.aileron, tc.rudder])
    }
}

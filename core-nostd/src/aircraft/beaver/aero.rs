//! The Beaver's aerodynamic model: body-axis polynomial coefficients about the c.g. (FDC
//! `aircraft.dat`, Tjee & Mulder), written out as the equations they are.
//!
//! Terms use α, β (rad), the dimensionless rates p̂ = p b/(2V), q̂ = q c̄/V, r̂ = r b/(2V) and the
//! control deflections δe, δa, δr, δf (rad):
//!
//! - CX = CX₀ + CX_α α + CX_α² α² + CX_α³ α³ + CX_q q̂ + CX_δf δf + CX_δr δr + CX_αδf α δf
//! - CY = CY₀ + CY_β β + CY_p p̂ + CY_r r̂ + CY_δa δa + CY_δr δr + CY_αδr α δr
//! - CZ = CZ₀ + CZ_α α + CZ_α³ α³ + CZ_q q̂ + CZ_δe δe + CZ_δf δf + CZ_αδf α δf + CZ_δeβ² δe β²
//! - Cl = Cl₀ + Cl_β β + Cl_p p̂ + Cl_r r̂ + Cl_δa δa + Cl_δr δr + Cl_αδa α δa
//! - Cm = Cm₀ + Cm_α α + Cm_α² α² + Cm_β² β² + Cm_q q̂ + Cm_r r̂ + Cm_δe δe + Cm_δf δf
//! - Cn = Cn₀ + Cn_β β + Cn_β³ β³ + Cn_p p̂ + Cn_q q̂ + Cn_r r̂ + Cn_δa δa + Cn_δr δr
//!
//! The only β̇ term is CY_β̇ = −0.16 (per β̇ b/(2V)); there is no α̇ term.
//!
//! The model is evaluated as these equations, not as a table of terms: each coefficient is the
//! sum of its own non-zero terms, in the order of FDC's table, so the compiler sees straight-line
//! arithmetic on constants (46 terms, where a table of 18 monomials × 6 coefficients would
//! multiply 62 zeros as well). A general polynomial given as data is
//! [`crate::aero::PolynomialAero`]; an aircraft loaded from a file runs its model as a program
//! prepared at load.

use super::inputs::{DELTA_A, DELTA_E, DELTA_F, DELTA_R};
use crate::aero::{AeroCoefficients, AeroInput, Aerodynamics, CoefficientAxes, Coeffs6};
use crate::math::Vec3;
use crate::Scalar;

/// ∂C/∂(β̇ b/(2V)) in the order CX, CY, CZ, Cl, Cm, Cn: CY_β̇ = −0.16.
pub const BETA_DOT: [f64; 6] = [0.0, -0.1600, 0.0, 0.0, 0.0, 0.0];

/// The Beaver's aerodynamic model (FDC 1.3): body axes, moments about the centre of gravity.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BeaverAero;

impl BeaverAero {
    /// The base coefficients C₀ at angle of attack `a`, sideslip `b` (rad), dimensionless rates
    /// `ph`, `qh`, `rh` and deflections `de`, `da`, `dr`, `df` (rad).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    pub fn base<S: Scalar>(a: S, b: S, ph: S, qh: S, rh: S, de: S, da: S, dr: S, df: S) -> Coeffs6<S> {
        let c = S::c;
        // The powers as FDC's table forms them: α² = α·α, α³ = (α·α)·α, δe β² = δe·(β·β).
        let a2 = a * a;
        let a3 = a2 * a;
        let b2 = b * b;
        let b3 = b2 * b;
        Coeffs6 {
            cx: c(-0.03554)
                + c(0.002920) * a
                + c(5.459) * a2
                + c(-5.162) * a3
                + c(-0.6748) * qh
                + c(-0.09447) * df
                + c(0.03412) * dr
                + c(1.106) * (a * df),
            cy: c(-0.002226)
                + c(-0.7678) * b
                + c(-0.1240) * ph
                + c(0.3666) * rh
                + c(-0.02956) * da
                + c(0.1158) * dr
                + c(0.5238) * (a * dr),
            cz: c(-0.05504)
                + c(-5.578) * a
                + c(3.442) * a3
                + c(-2.988) * qh
                + c(-0.3980) * de
                + c(-1.377) * df
                + c(-1.261) * (a * df)
                + c(-15.93) * (de * b2),
            cl: c(0.0005910)
                + c(-0.06180) * b
                + c(-0.5045) * ph
                + c(0.1695) * rh
                + c(-0.09917) * da
                + c(0.006934) * dr
                + c(-0.08269) * (a * da),
            cm: c(0.09448)
                + c(-0.6028) * a
                + c(-2.140) * a2
                + c(0.6921) * b2
                + c(-15.56) * qh
                + c(-0.3118) * rh
                + c(-1.921) * de
                + c(0.4072) * df,
            cn: c(-0.003117)
                + c(0.006719) * b
                + c(0.1373) * b3
                + c(-0.1585) * ph
                + c(0.1595) * qh
                + c(-0.1112) * rh
                + c(-0.003872) * da
                + c(-0.08265) * dr,
        }
    }
}

impl<S: Scalar, const M: usize> Aerodynamics<S, M> for BeaverAero {
    const ALPHA_DOT_TERMS: bool = false;

    #[inline(always)]
    fn axes(&self) -> CoefficientAxes {
        CoefficientAxes::Body
    }
    #[inline(always)]
    fn reference_point(&self) -> Vec3<S> {
        Vec3::ZERO
    }
    #[inline(always)]
    fn coefficients(&self, x: &AeroInput<S>, u: &[S; M]) -> AeroCoefficients<S> {
        let input = |k: usize| u.get(k).copied().unwrap_or(S::ZERO);
        AeroCoefficients {
            base: Self::base(
                x.alpha,
                x.beta,
                x.p_hat,
                x.q_hat,
                x.r_hat,
                input(DELTA_E),
                input(DELTA_A),
                input(DELTA_R),
                input(DELTA_F),
            ),
            alpha_dot: Coeffs6::ZERO,
            beta_dot: Coeffs6::c(BETA_DOT),
            outside_data: false,
        }
    }
}

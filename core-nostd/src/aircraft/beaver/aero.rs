//! The Beaver's aerodynamic model: body-axis polynomial coefficients about the c.g.
//!
//! Terms use α, β (rad), the dimensionless rates p b/(2V), q c̄/V, r b/(2V) and the control
//! deflections (rad). The only β̇ term is CY_β̇ = −0.16 (per β̇ b/(2V)); there is no α̇ term.

use super::inputs::{DELTA_A, DELTA_E, DELTA_F, DELTA_R};
use crate::aero::{AeroVar, CoefficientAxes, Monomial, PolynomialAero};
use crate::math::Vec3;
use crate::Scalar;

/// Number of polynomial terms.
pub const TERMS: usize = 18;

const A: AeroVar = AeroVar::Alpha;
const B: AeroVar = AeroVar::Beta;
const DE: AeroVar = AeroVar::Input(DELTA_E);
const DA: AeroVar = AeroVar::Input(DELTA_A);
const DR: AeroVar = AeroVar::Input(DELTA_R);
const DF: AeroVar = AeroVar::Input(DELTA_F);

/// The coefficient table, columns CX, CY, CZ, Cl, Cm, Cn (FDC `aircraft.dat`).
#[rustfmt::skip]
pub const TABLE: [(Monomial, [f64; 6]); TERMS] = [
    (Monomial::ONE,                      [-0.03554, -0.002226, -0.05504, 0.0005910,  0.09448, -0.003117]),
    (Monomial::var(A),                   [ 0.002920, 0.0,      -5.578,   0.0,       -0.6028,   0.0]),
    (Monomial::pow(A, 2),                [ 5.459,    0.0,       0.0,     0.0,       -2.140,    0.0]),
    (Monomial::pow(A, 3),                [-5.162,    0.0,       3.442,   0.0,        0.0,      0.0]),
    (Monomial::var(B),                   [ 0.0,     -0.7678,    0.0,    -0.06180,    0.0,      0.006719]),
    (Monomial::pow(B, 2),                [ 0.0,      0.0,       0.0,     0.0,        0.6921,   0.0]),
    (Monomial::pow(B, 3),                [ 0.0,      0.0,       0.0,     0.0,        0.0,      0.1373]),
    (Monomial::var(AeroVar::PHat),       [ 0.0,     -0.1240,    0.0,    -0.5045,     0.0,     -0.1585]),
    (Monomial::var(AeroVar::QHat),       [-0.6748,   0.0,      -2.988,   0.0,      -15.56,     0.1595]),
    (Monomial::var(AeroVar::RHat),       [ 0.0,      0.3666,    0.0,     0.1695,    -0.3118,  -0.1112]),
    (Monomial::var(DE),                  [ 0.0,      0.0,      -0.3980,  0.0,       -1.921,    0.0]),
    (Monomial::var(DF),                  [-0.09447,  0.0,      -1.377,   0.0,        0.4072,   0.0]),
    (Monomial::var(DA),                  [ 0.0,     -0.02956,   0.0,    -0.09917,    0.0,     -0.003872]),
    (Monomial::var(DR),                  [ 0.03412,  0.1158,    0.0,     0.006934,   0.0,     -0.08265]),
    (Monomial::var(A).times(DF, 1),      [ 1.106,    0.0,      -1.261,   0.0,        0.0,      0.0]),
    (Monomial::var(A).times(DR, 1),      [ 0.0,      0.5238,    0.0,     0.0,        0.0,      0.0]),
    (Monomial::var(A).times(DA, 1),      [ 0.0,      0.0,       0.0,    -0.08269,    0.0,      0.0]),
    (Monomial::var(DE).times(B, 2),      [ 0.0,      0.0,     -15.93,    0.0,        0.0,      0.0]),
];

/// ∂C/∂(β̇ b/(2V)): CY_β̇ = −0.16.
pub const BETA_DOT: [f64; 6] = [0.0, -0.1600, 0.0, 0.0, 0.0, 0.0];

/// The Beaver's aerodynamic model in scalar type `S`.
pub fn model<S: Scalar>() -> PolynomialAero<S, TERMS> {
    PolynomialAero::from_table(CoefficientAxes::Body, Vec3::ZERO, &TABLE, [0.0; 6], BETA_DOT)
}

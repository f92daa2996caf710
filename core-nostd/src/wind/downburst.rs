//! A microburst: the analytic downburst of Oseguera & Bowles, "A Simple, Analytic 3-Dimensional
//! Downburst Model Based on Boundary Layer Stagnation Flow", NASA TM-100632, 1988.
//!
//! An axisymmetric, incompressible flow about a vertical axis at (x_c, y_c), with radius r from
//! the axis and height h above ground:
//!
//! - radial outflow u = (λ R²/(2 r)) (1 − e^(−(r/R)²)) (e^(−h/z*) − e^(−h/ε)),
//! - vertical wind (positive up) w = −λ e^(−(r/R)²) [z* (1 − e^(−h/z*)) − ε (1 − e^(−h/ε))],
//!
//! with R the radius of the downdraft column, z* the height scale of the outflow out of the
//! boundary layer, ε the depth scale of the boundary layer and λ a strength (1/s). The flow
//! satisfies continuity, (1/r) ∂(r u)/∂r + ∂w/∂h = 0, exactly; w vanishes at the ground. Its
//! spatial gradient is returned analytically.

use super::{WindField, WindSample};
use crate::math::{Mat3, Vec3};
use crate::Scalar;

/// The Oseguera–Bowles downburst.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct Downburst<S> {
    /// Centre, north (m).
    pub x_c: S,
    /// Centre, east (m).
    pub y_c: S,
    /// Altitude of the ground (m).
    pub ground_altitude: S,
    /// Radius of the downdraft column R (m).
    pub radius: S,
    /// Outflow height scale z* (m).
    pub z_star: S,
    /// Boundary-layer depth scale ε (m).
    pub epsilon: S,
    /// Strength λ (1/s).
    pub lambda: S,
}

impl<S: Scalar> Downburst<S> {
    /// A downburst whose largest radial outflow (at r ≈ 1.12 R and the height of the outflow
    /// maximum, h = z* ε ln(z*/ε)/(z* − ε)) is `u_max` (m/s).
    pub fn with_max_outflow(x_c: S, y_c: S, ground_altitude: S, radius: S, z_star: S, epsilon: S, u_max: S) -> Self {
        let mut d = Self {
            x_c,
            y_c,
            ground_altitude,
            radius,
            z_star,
            epsilon,
            lambda: S::ONE,
        };
        // max over r of (R²/2r)(1 − e^(−r²/R²)) is 0.3190863 R at r = 1.12091 R.
        let radial = S::c(0.319_086_34) * radius;
        let h = z_star * epsilon * (z_star / epsilon).ln() / (z_star - epsilon);
        let vertical = (-h / z_star).exp() - (-h / epsilon).exp();
        d.lambda = u_max / (radial * vertical);
        d
    }

    /// Radial outflow u (m/s, away from the axis) and vertical wind w (m/s, positive up) at
    /// radius r (m) and height h (m), with their derivatives (∂u/∂r, ∂u/∂h, ∂w/∂r, ∂w/∂h).
    pub fn flow(&self, r: S, h: S) -> (S, S, [S; 4]) {
        let (rr, zs, ep, lam) = (self.radius, self.z_star, self.epsilon, self.lambda);
        let h = h.max(S::ZERO);
        let q = (r / rr).sq();
        let e = (-q).exp();
        // g(r) = (R²/2r)(1 − e^(−r²/R²)); g/r → 1/2 and g' → 1/2 as r → 0.
        let (g, dg) = if q < S::c(1e-8) {
            (S::c(0.5) * r, S::c(0.5))
        } else {
            let g = rr * rr / (S::c(2.0) * r) * (S::ONE - e);
            (g, -g / r + e)
        };
        let (ez, ee) = ((-h / zs).exp(), (-h / ep).exp());
        let f = ez - ee;
        let df = -ez / zs + ee / ep;
        let big_f = zs * (S::ONE - ez) - ep * (S::ONE - ee);
        let u = lam * g * f;
        let w = -lam * e * big_f;
        (
            u,
            w,
            [
                lam * dg * f,
                lam * g * df,
                lam * S::c(2.0) * r / (rr * rr) * e * big_f,
                -lam * e * f,
            ],
        )
    }
}

impl<S: Scalar> WindField<S> for Downburst<S> {
    fn sample(&self, position: Vec3<S>, _t: S) -> WindSample<S> {
        let (dx, dy) = (position.x - self.x_c, position.y - self.y_c);
        let h = -position.z - self.ground_altitude;
        let r = (dx * dx + dy * dy).sqrt();
        let (u, w, [du_dr, du_dh, dw_dr, dw_dh]) = self.flow(r, h);
        // Unit radial vector (cos, sin); at the axis the outflow vanishes and u/r → λ f/2.
        let (cx, cy, u_over_r) = if r > S::c(1e-6) {
            (dx / r, dy / r, u / r)
        } else {
            (S::ONE, S::ZERO, du_dr)
        };
        let velocity = Vec3::new(u * cx, u * cy, -w);
        // ∂(u cᵢ)/∂xⱼ = du/dr cᵢ cⱼ + (u/r)(δᵢⱼ − cᵢ cⱼ); ∂/∂z_down = −∂/∂h.
        let c = [cx, cy];
        let mut gradient = Mat3::default();
        for i in 0..2 {
            for j in 0..2 {
                let delta = if i == j { S::ONE } else { S::ZERO };
                gradient.m[i][j] = du_dr * c[i] * c[j] + u_over_r * (delta - c[i] * c[j]);
            }
            gradient.m[i][2] = -du_dh * c[i];
            gradient.m[2][i] = -dw_dr * c[i];
        }
        gradient.m[2][2] = dw_dh;
        WindSample {
            velocity,
            time_rate: Vec3::ZERO,
            gradient,
        }
    }
}

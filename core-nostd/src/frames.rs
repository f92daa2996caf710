//! Reference frames and the rotations between them.
//!
//! - **Earth** (flat, non-rotating, north-east-down): origin on the ground, xe north, ye east,
//!   ze down. Altitude H = −ze (positive up) is the state the model carries.
//! - **Body**: origin at the c.g., xb forward along the fuselage reference line, yb right wing,
//!   zb down.
//! - **Stability**: body axes rotated by −α about yb, so xs lies along the projection of the
//!   air velocity on the aircraft's plane of symmetry.
//! - **Air-path** (wind axes): stability axes rotated by β about zs, so xa lies along the air
//!   velocity.
//! - **Datum** (DASMAT's geometry frame, the structural frame of JSBSim): a fixed point on the
//!   airframe, xd aft (fuselage station), yd right (buttline), zd up (waterline), in metres.
//!   Positions of sensors, engines and reference points are given in it.
//!
//! A direction-cosine matrix `C_ba` maps components in frame a to components in frame b:
//! v_b = C_ba v_a. For rotations C_ab = C_baᵀ.

use crate::math::{Mat3, Vec3};
use crate::Scalar;

/// Euler angles of the body relative to the earth frame, 3-2-1 sequence ψ, θ, φ (rad).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EulerAngles<S> {
    /// Yaw (heading) angle ψ (rad), about ze.
    pub psi: S,
    /// Pitch angle θ (rad), about the once-rotated y axis.
    pub theta: S,
    /// Roll (bank) angle φ (rad), about xb.
    pub phi: S,
}

/// Sines and cosines of the Euler angles, computed once per evaluation.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct EulerTrig<S> {
    /// sin ψ, cos ψ.
    pub spsi: S,
    /// cos ψ.
    pub cpsi: S,
    /// sin θ.
    pub sth: S,
    /// cos θ.
    pub cth: S,
    /// sin φ.
    pub sphi: S,
    /// cos φ.
    pub cphi: S,
}

impl<S: Scalar> EulerAngles<S> {
    /// Euler angles ψ, θ, φ (rad).
    pub fn new(psi: S, theta: S, phi: S) -> Self {
        Self { psi, theta, phi }
    }
    /// Sines and cosines of the three angles.
    #[inline]
    pub fn trig(&self) -> EulerTrig<S> {
        let (spsi, cpsi) = self.psi.sin_cos();
        let (sth, cth) = self.theta.sin_cos();
        let (sphi, cphi) = self.phi.sin_cos();
        EulerTrig {
            spsi,
            cpsi,
            sth,
            cth,
            sphi,
            cphi,
        }
    }
    /// The direction-cosine matrix earth → body, C_be = R_x(φ) R_y(θ) R_z(ψ):
    ///
    /// ```text
    /// | cθcψ             cθsψ             −sθ  |
    /// | sφsθcψ − cφsψ    sφsθsψ + cφcψ    sφcθ |
    /// | cφsθcψ + sφsψ    cφsθsψ − sφcψ    cφcθ |
    /// ```
    #[inline]
    pub fn dcm_earth_to_body(&self) -> Mat3<S> {
        self.trig().dcm_earth_to_body()
    }
    /// Euler angles from a direction-cosine matrix earth → body:
    /// θ = −asin c13, ψ = atan2(c12, c11), φ = atan2(c23, c33). Singular at θ = ±90°.
    pub fn from_dcm(c: &Mat3<S>) -> Self {
        let s = (-c.m[0][2]).clamp_to(-S::ONE, S::ONE);
        Self {
            psi: c.m[0][1].atan2(c.m[0][0]),
            theta: s.asin(),
            phi: c.m[1][2].atan2(c.m[2][2]),
        }
    }
}

impl<S: Scalar> EulerTrig<S> {
    /// C_be from precomputed sines and cosines (see [`EulerAngles::dcm_earth_to_body`]).
    #[inline(always)]
    pub fn dcm_earth_to_body(&self) -> Mat3<S> {
        let EulerTrig {
            spsi,
            cpsi,
            sth,
            cth,
            sphi,
            cphi,
        } = *self;
        Mat3::from_rows([
            [cth * cpsi, cth * spsi, -sth],
            [
                sphi * sth * cpsi - cphi * spsi,
                sphi * sth * spsi + cphi * cpsi,
                sphi * cth,
            ],
            [
                cphi * sth * cpsi + sphi * spsi,
                cphi * sth * spsi - sphi * cpsi,
                cphi * cth,
            ],
        ])
    }
}

/// C_sb, body → stability axes, a rotation by −α about yb:
/// v_s = (u cα + w sα, v, −u sα + w cα).
#[inline]
pub fn dcm_body_to_stability<S: Scalar>(alpha: S) -> Mat3<S> {
    let (sa, ca) = alpha.sin_cos();
    dcm_body_to_stability_of(sa, ca)
}

/// [`dcm_body_to_stability`] from sin α and cos α already computed.
#[inline(always)]
pub fn dcm_body_to_stability_of<S: Scalar>(sa: S, ca: S) -> Mat3<S> {
    let (o, z) = (S::ONE, S::ZERO);
    Mat3::from_rows([[ca, z, sa], [z, o, z], [-sa, z, ca]])
}

/// C_ab, body → air-path axes, C_ab = R_z(β) C_sb:
///
/// ```text
/// |  cα cβ   sβ   sα cβ |
/// | −cα sβ   cβ  −sα sβ |
/// | −sα      0    cα    |
/// ```
#[inline]
pub fn dcm_body_to_airpath<S: Scalar>(alpha: S, beta: S) -> Mat3<S> {
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    dcm_body_to_airpath_of(sa, ca, sb, cb)
}

/// [`dcm_body_to_airpath`] from sin α, cos α, sin β and cos β already computed.
#[inline(always)]
pub fn dcm_body_to_airpath_of<S: Scalar>(sa: S, ca: S, sb: S, cb: S) -> Mat3<S> {
    Mat3::from_rows([[ca * cb, sb, sa * cb], [-ca * sb, cb, -sa * sb], [-sa, S::ZERO, ca]])
}

/// Body-axis air velocity (u, v, w) (m/s) from V (m/s), α, β (rad):
/// u = V cα cβ, v = V sβ, w = V sα cβ.
#[inline]
pub fn body_velocity<S: Scalar>(v: S, alpha: S, beta: S) -> Vec3<S> {
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    Vec3::new(v * ca * cb, v * sb, v * sa * cb)
}

/// V (m/s), α, β (rad) from a body-axis air velocity: V = |v|, α = atan2(w, u), β = asin(v/V).
/// Returns zeros for angles when V = 0.
#[inline]
pub fn airspeed_angles<S: Scalar>(vb: Vec3<S>) -> (S, S, S) {
    let v = vb.norm();
    if v > S::ZERO {
        (v, vb.z.atan2(vb.x), (vb.y / v).clamp_to(-S::ONE, S::ONE).asin())
    } else {
        (S::ZERO, S::ZERO, S::ZERO)
    }
}

/// Euler-angle rates (ψ̇, θ̇, φ̇) (rad/s) from body rates p, q, r (rad/s):
/// ψ̇ = (q sφ + r cφ)/cθ, θ̇ = q cφ − r sφ, φ̇ = p + ψ̇ sθ. Singular at cθ = 0.
#[inline]
pub fn euler_rates<S: Scalar>(t: &EulerTrig<S>, p: S, q: S, r: S) -> (S, S, S) {
    let psid = (q * t.sphi + r * t.cphi) / t.cth;
    (psid, q * t.cphi - r * t.sphi, p + psid * t.sth)
}

/// Position of a point on the airframe relative to the c.g., in body axes (m), from datum-frame
/// coordinates of the point and of the c.g.: Δ = (−(xd − xcg), yd − ycg, −(zd − zcg)).
#[inline]
pub fn datum_to_body_offset<S: Scalar>(point: Vec3<S>, cg: Vec3<S>) -> Vec3<S> {
    Vec3::new(-(point.x - cg.x), point.y - cg.y, -(point.z - cg.z))
}

/// A unit quaternion q = (q0, q1, q2, q3) = (w, x, y, z) for the attitude earth → body.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Quaternion<S> {
    /// Scalar part.
    pub w: S,
    /// Vector part, x.
    pub x: S,
    /// Vector part, y.
    pub y: S,
    /// Vector part, z.
    pub z: S,
}

impl<S: Scalar> Quaternion<S> {
    /// The attitude quaternion of ψ-θ-φ Euler angles:
    /// q = (cφ/2 cθ/2 cψ/2 + sφ/2 sθ/2 sψ/2, sφ/2 cθ/2 cψ/2 − cφ/2 sθ/2 sψ/2,
    ///      cφ/2 sθ/2 cψ/2 + sφ/2 cθ/2 sψ/2, cφ/2 cθ/2 sψ/2 − sφ/2 sθ/2 cψ/2).
    pub fn from_euler(e: &EulerAngles<S>) -> Self {
        let h = S::c(0.5);
        let (sp, cp) = (e.phi * h).sin_cos();
        let (st, ct) = (e.theta * h).sin_cos();
        let (ss, cs) = (e.psi * h).sin_cos();
        Self {
            w: cp * ct * cs + sp * st * ss,
            x: sp * ct * cs - cp * st * ss,
            y: cp * st * cs + sp * ct * ss,
            z: cp * ct * ss - sp * st * cs,
        }
    }
    /// The direction-cosine matrix earth → body of this quaternion.
    pub fn dcm_earth_to_body(&self) -> Mat3<S> {
        let Self { w, x, y, z } = *self;
        let two = S::c(2.0);
        Mat3::from_rows([
            [
                w * w + x * x - y * y - z * z,
                two * (x * y + w * z),
                two * (x * z - w * y),
            ],
            [
                two * (x * y - w * z),
                w * w - x * x + y * y - z * z,
                two * (y * z + w * x),
            ],
            [
                two * (x * z + w * y),
                two * (y * z - w * x),
                w * w - x * x - y * y + z * z,
            ],
        ])
    }
}

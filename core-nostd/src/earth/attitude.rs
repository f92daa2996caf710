//! Frames of the round Earth: the local north-east-down frame at a geodetic position, and the
//! attitude quaternion's kinematics and normalisation.

use super::wgs84::GeodeticPoint;
use crate::frames::{EulerAngles, Quaternion};
use crate::math::{Mat3, Vec3};
use crate::Scalar;

/// The direction-cosine matrix ECEF → north-east-down at latitude φ and longitude λ (rad):
///
/// ```text
/// C_ne = | −sφ cλ   −sφ sλ    cφ |
///        |   −sλ      cλ      0  |
///        | −cφ cλ   −cφ sλ   −sφ |
/// ```
///
/// At the poles the north direction is the one of the longitude given (0 on the axis itself).
pub fn dcm_ecef_to_ned<S: Scalar>(latitude: S, longitude: S) -> Mat3<S> {
    let (sp, cp) = latitude.sin_cos();
    let (sl, cl) = longitude.sin_cos();
    ned_of(sp, cp, sl, cl)
}

/// [`dcm_ecef_to_ned`] at a geodetic point (of [`super::EarthModel::to_geodetic_point`]), from the sines and cosines it carries.
pub fn dcm_ecef_to_ned_of<S: Scalar>(at: &GeodeticPoint<S>) -> Mat3<S> {
    ned_of(at.sin_latitude, at.cos_latitude, at.sin_longitude, at.cos_longitude)
}

/// C_ne of sin φ, cos φ, sin λ, cos λ.
fn ned_of<S: Scalar>(sp: S, cp: S, sl: S, cl: S) -> Mat3<S> {
    Mat3::from_rows([[-sp * cl, -sp * sl, cp], [-sl, cl, S::ZERO], [-cp * cl, -cp * sl, -sp]])
}

/// The quaternion's rate for body rates ω = (p, q, r) (rad/s) of the body relative to the
/// quaternion's reference frame, with the attitude quaternion q = (w, x, y, z) of
/// [`Quaternion::dcm_earth_to_body`]: q̇ = ½ q ⊗ (0, ω), plus the normalising term k (1 − |q|²) q
/// (1/s) that pulls |q| back to 1 without changing the attitude it stands for.
///
/// ```text
/// ẇ = ½ (−p x − q y − r z),  ẋ = ½ ( p w + r y − q z),
/// ẏ = ½ ( q w − r x + p z),  ż = ½ ( r w + q x − p y)
/// ```
pub fn quaternion_rate<S: Scalar>(q: &Quaternion<S>, omega: Vec3<S>, k: S) -> Quaternion<S> {
    let h = S::c(0.5);
    let (p, qq, r) = (omega.x, omega.y, omega.z);
    let e = k * (S::ONE - (q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z));
    Quaternion {
        w: h * (-p * q.x - qq * q.y - r * q.z) + e * q.w,
        x: h * (p * q.w + r * q.y - qq * q.z) + e * q.x,
        y: h * (qq * q.w - r * q.x + p * q.z) + e * q.y,
        z: h * (r * q.w + qq * q.x - p * q.y) + e * q.z,
    }
}

/// The quaternion scaled to unit norm, or `None` for a non-finite one or one of norm below
/// 1e-6 (no attitude).
pub fn normalized<S: Scalar>(q: &Quaternion<S>) -> Option<Quaternion<S>> {
    let n = (q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z).sqrt();
    if !(n.is_finite() && n > S::c(1e-6)) {
        return None;
    }
    let k = S::ONE / n;
    Some(Quaternion {
        w: q.w * k,
        x: q.x * k,
        y: q.y * k,
        z: q.z * k,
    })
}

/// The unit quaternion of a direction-cosine matrix reference → body (Shepperd's method: the
/// largest of 1 + tr C, 1 + 2c₁₁ − tr C, … gives the component computed by square root, so the
/// result is accurate for every attitude). Its sign is chosen with w ≥ 0.
pub fn quaternion_from_dcm<S: Scalar>(c: &Mat3<S>) -> Quaternion<S> {
    let m = &c.m;
    let tr = m[0][0] + m[1][1] + m[2][2];
    let quarter = S::c(0.25);
    // 4w² = 1 + tr, 4x² = 1 + 2c₁₁ − tr, …: the largest is the one of the largest of
    // (tr, c₁₁, c₂₂, c₃₃).
    let (d0, d1, d2) = (m[0][0], m[1][1], m[2][2]);
    let best = if tr >= d0 && tr >= d1 && tr >= d2 {
        0
    } else if d0 >= d1 && d0 >= d2 {
        1
    } else if d1 >= d2 {
        2
    } else {
        3
    };
    // With C = C_be of Quaternion::dcm_earth_to_body: c12 − c21 = 4 w z, c31 − c13 = 4 w y,
    // c23 − c32 = 4 w x, c12 + c21 = 4 x y, c13 + c31 = 4 x z, c23 + c32 = 4 y z.
    let q = match best {
        0 => {
            let w = (S::ONE + tr).sqrt() * S::c(0.5);
            let f = quarter / w;
            Quaternion {
                w,
                x: (m[1][2] - m[2][1]) * f,
                y: (m[2][0] - m[0][2]) * f,
                z: (m[0][1] - m[1][0]) * f,
            }
        }
        1 => {
            let x = (S::ONE + S::c(2.0) * m[0][0] - tr).sqrt() * S::c(0.5);
            let f = quarter / x;
            Quaternion {
                w: (m[1][2] - m[2][1]) * f,
                x,
                y: (m[0][1] + m[1][0]) * f,
                z: (m[0][2] + m[2][0]) * f,
            }
        }
        2 => {
            let y = (S::ONE + S::c(2.0) * m[1][1] - tr).sqrt() * S::c(0.5);
            let f = quarter / y;
            Quaternion {
                w: (m[2][0] - m[0][2]) * f,
                x: (m[0][1] + m[1][0]) * f,
                y,
                z: (m[1][2] + m[2][1]) * f,
            }
        }
        _ => {
            let z = (S::ONE + S::c(2.0) * m[2][2] - tr).sqrt() * S::c(0.5);
            let f = quarter / z;
            Quaternion {
                w: (m[0][1] - m[1][0]) * f,
                x: (m[0][2] + m[2][0]) * f,
                y: (m[1][2] + m[2][1]) * f,
                z,
            }
        }
    };
    if q.w < S::ZERO {
        Quaternion {
            w: -q.w,
            x: -q.x,
            y: -q.y,
            z: -q.z,
        }
    } else {
        q
    }
}

/// The Euler angles ψ, θ, φ (rad) of the body relative to the north-east-down frame, from the
/// attitude C_be (ECEF → body) and C_ne (ECEF → NED): C_bn = C_be C_neᵀ.
pub fn euler_wrt_ned<S: Scalar>(c_be: &Mat3<S>, c_ne: &Mat3<S>) -> EulerAngles<S> {
    EulerAngles::from_dcm(&c_be.mul_mat(&c_ne.transpose()))
}

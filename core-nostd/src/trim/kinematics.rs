//! Kinematic constraints of steady flight.

use crate::Scalar;

/// Pitch angle θ (rad) that gives flight-path angle γ at α, β, φ (rad) in still air:
/// sin γ = a sin θ − b cos θ, a = cos α cos β, b = sin φ sin β + cos φ sin α cos β,
/// so θ = atan2(b, a) + asin(sin γ / √(a² + b²)). `None` when |sin γ| > √(a² + b²).
pub fn pitch_for_flight_path<S: Scalar>(alpha: S, beta: S, phi: S, gamma: S) -> Option<S> {
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    let (sp, cp) = phi.sin_cos();
    let a = ca * cb;
    let b = sp * sb + cp * sa * cb;
    let r = (a * a + b * b).sqrt();
    let s = gamma.sin() / r;
    if !(s.abs() <= S::ONE) {
        return None;
    }
    Some(b.atan2(a) + s.asin())
}

/// Body rates (p, q, r) (rad/s) of a steady turn at rate Ω (rad/s) about the vertical:
/// (−Ω sin θ, Ω sin φ cos θ, Ω cos φ cos θ).
pub fn body_rates<S: Scalar>(turn_rate: S, theta: S, phi: S) -> (S, S, S) {
    let (st, ct) = theta.sin_cos();
    let (sp, cp) = phi.sin_cos();
    (-turn_rate * st, turn_rate * sp * ct, turn_rate * cp * ct)
}

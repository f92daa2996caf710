//! Wind that varies with height: FDC's boundary-layer profile and the logarithmic and power-law
//! shear profiles, each blowing horizontally from a fixed direction.
//!
//! Height is the altitude above a ground level (m). The wind blows *from* direction χ (rad,
//! clockwise from north): W = −Vw(h) (cos χ, sin χ, 0) along north, east, down; its only
//! spatial gradient is ∂W/∂z_down = +dVw/dh (cos χ, sin χ, 0) (height grows as z_down falls).

use super::{WindField, WindSample};
use crate::math::{Mat3, Vec3};
use crate::Scalar;

/// How the wind speed varies with height above ground h (m).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Profile<S> {
    /// FDC's boundary layer (Rauw): Vw = (h^0.2545 − 0.4097)/1.3470 for 0 ≤ h ≤ 300 m,
    /// 2.8658 m/s above (continuous there), held at 0 below h₀ = 0.4097^(1/0.2545) = 0.03001 m
    /// where the formula would turn negative.
    FdcBoundaryLayer,
    /// Logarithmic surface layer: Vw = Vref ln(h/z0)/ln(href/z0) for h > z0, 0 below.
    Logarithmic {
        /// Wind speed at the reference height (m/s).
        v_ref: S,
        /// Reference height (m), e.g. 10 m.
        h_ref: S,
        /// Surface roughness length z0 (m), e.g. 0.03 m for open grass land.
        z0: S,
    },
    /// Power law: Vw = Vref (h/href)^p for h > 0.
    Power {
        /// Wind speed at the reference height (m/s).
        v_ref: S,
        /// Reference height (m).
        h_ref: S,
        /// Exponent p (-), 1/7 for open terrain.
        exponent: S,
    },
}

impl<S: Scalar> Profile<S> {
    /// Wind speed Vw (m/s) and its height derivative dVw/dh (1/s) at height h (m).
    pub fn speed(&self, h: S) -> (S, S) {
        match *self {
            Self::FdcBoundaryLayer => {
                let h0 = S::c(0.030_010_48);
                if h > S::c(300.0) {
                    (S::c(2.8658), S::ZERO)
                } else if h <= h0 {
                    (S::ZERO, S::ZERO)
                } else {
                    let p = h.powf(S::c(0.2545));
                    ((p - S::c(0.4097)) / S::c(1.3470), S::c(0.2545) * p / h / S::c(1.3470))
                }
            }
            Self::Logarithmic { v_ref, h_ref, z0 } => {
                if h <= z0 || !(z0 > S::ZERO) || !(h_ref > z0) {
                    (S::ZERO, S::ZERO)
                } else {
                    let d = (h_ref / z0).ln();
                    (v_ref * (h / z0).ln() / d, v_ref / (h * d))
                }
            }
            Self::Power { v_ref, h_ref, exponent } => {
                if !(h > S::ZERO) || !(h_ref > S::ZERO) {
                    (S::ZERO, S::ZERO)
                } else {
                    let v = v_ref * (h / h_ref).powf(exponent);
                    (v, exponent * v / h)
                }
            }
        }
    }
}

/// A horizontal wind with a height profile, blowing from a fixed direction.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ProfileWind<S> {
    /// The speed profile.
    pub profile: Profile<S>,
    /// Direction the wind blows from (rad, clockwise from north).
    pub from_direction: S,
    /// Altitude of the ground (m): height above ground is H − this.
    pub ground_altitude: S,
}

impl<S: Scalar> WindField<S> for ProfileWind<S> {
    fn sample(&self, position: Vec3<S>, _t: S) -> WindSample<S> {
        let h = -position.z - self.ground_altitude;
        let (v, dv) = self.profile.speed(h);
        let (s, c) = self.from_direction.sin_cos();
        let mut gradient = Mat3::default();
        // ∂W/∂z_down = −∂W/∂h = dVw/dh (cos χ, sin χ, 0).
        gradient.m[0][2] = dv * c;
        gradient.m[1][2] = dv * s;
        WindSample {
            velocity: Vec3::new(-v * c, -v * s, S::ZERO),
            time_rate: Vec3::ZERO,
            gradient,
        }
    }
}

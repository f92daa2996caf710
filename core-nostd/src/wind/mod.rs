//! Wind: the inputs the equations of motion take, and the wind-field interface they are
//! derived from.
//!
//! The equations of motion take the wind along body axes (uw, vw, ww) and its time derivative
//! in body axes (u̇w, v̇w, ẇw). A [`WindField`] gives the wind along earth axes as a function of
//! position and time, with its spatial gradient; [`body_wind`] turns that into the body-axis
//! inputs: Vw_b = C_be W, V̇w_b = C_be (∂W/∂t + ∇W · ṙ_e) − ω × Vw_b, where ṙ_e is the
//! ground velocity.

mod downburst;
mod profiles;

pub use downburst::Downburst;
pub use profiles::{Profile, ProfileWind};

use crate::math::{Mat3, Vec3};
use crate::Scalar;

/// Wind and rotary-gust inputs to the equations of motion.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WindInput<S> {
    /// Wind along body axes (uw, vw, ww) (m/s).
    pub velocity: Vec3<S>,
    /// Time derivative of the body-axis wind components (u̇w, v̇w, ẇw) (m/s²).
    pub rate: Vec3<S>,
    /// Rotary gusts (pg, qg, rg) (rad/s): the aerodynamics see p − pg, q − qg, r − rg.
    pub rotary: Vec3<S>,
    /// The turbulence part of `velocity` (ug, vg, wg) (m/s), already included there; aircraft
    /// models with gust coefficients read it through [`crate::aero::AeroInput`].
    pub gust: Vec3<S>,
}

impl<S: Scalar> WindInput<S> {
    /// No wind.
    pub const CALM: Self = Self {
        gust: Vec3::ZERO,
        velocity: Vec3::ZERO,
        rate: Vec3::ZERO,
        rotary: Vec3::ZERO,
    };

    /// True when every component is finite.
    pub fn is_finite(&self) -> bool {
        self.velocity.is_finite() && self.rate.is_finite() && self.rotary.is_finite() && self.gust.is_finite()
    }
}

/// The wind at one point and time, along earth axes (north, east, down).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WindSample<S> {
    /// Wind velocity (m/s), NED.
    pub velocity: Vec3<S>,
    /// Local time derivative ∂W/∂t (m/s²), NED.
    pub time_rate: Vec3<S>,
    /// Spatial gradient ∇W: `gradient.m[i][j]` = ∂Wᵢ/∂xⱼ (1/s), NED.
    pub gradient: Mat3<S>,
}

/// A wind field: the wind at a position (north, east, down, m) and time t (s).
pub trait WindField<S: Scalar> {
    /// The wind sample at `position` (NED, m) and time `t` (s).
    fn sample(&self, position: Vec3<S>, t: S) -> WindSample<S>;
}

/// No wind anywhere.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ZeroWind;

impl<S: Scalar> WindField<S> for ZeroWind {
    fn sample(&self, _: Vec3<S>, _: S) -> WindSample<S> {
        WindSample::default()
    }
}

/// A constant, uniform wind, given by its speed and the direction it blows **from**.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct ConstantWind<S> {
    velocity: Vec3<S>,
}

impl<S: Scalar> ConstantWind<S> {
    /// Wind of `speed` (m/s) blowing from `from_direction` (rad, true, clockwise from north):
    /// W = −speed (cos χ, sin χ, 0).
    pub fn from_direction(speed: S, from_direction: S) -> Self {
        let (s, c) = from_direction.sin_cos();
        Self {
            velocity: Vec3::new(-speed * c, -speed * s, S::ZERO),
        }
    }
    /// The wind velocity along earth axes (m/s).
    pub fn velocity(&self) -> Vec3<S> {
        self.velocity
    }
}

impl<S: Scalar> WindField<S> for ConstantWind<S> {
    fn sample(&self, _: Vec3<S>, _: S) -> WindSample<S> {
        WindSample {
            velocity: self.velocity,
            ..Default::default()
        }
    }
}

/// Any of the library's wind fields, chosen at run time.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum AnyWind<S> {
    /// No wind.
    Zero,
    /// Constant wind.
    Constant(ConstantWind<S>),
    /// A height profile (FDC boundary layer, logarithmic, power law).
    Profile(ProfileWind<S>),
    /// A downburst, optionally on top of a constant wind.
    Downburst(Downburst<S>, ConstantWind<S>),
}

impl<S: Scalar> WindField<S> for AnyWind<S> {
    #[inline]
    fn sample(&self, position: Vec3<S>, t: S) -> WindSample<S> {
        match self {
            Self::Zero => WindSample::default(),
            Self::Constant(w) => w.sample(position, t),
            Self::Profile(w) => w.sample(position, t),
            Self::Downburst(d, w) => {
                let mut s = d.sample(position, t);
                s.velocity += w.velocity();
                s
            }
        }
    }
}

/// Body-axis wind inputs from a wind-field sample.
///
/// - `c_be`: direction-cosine matrix earth → body;
/// - `omega`: body rates (p, q, r) (rad/s);
/// - `v_air`: body-axis air velocity (u, v, w) (m/s).
///
/// The ground velocity is ṙ_e = C_eb (v_air + Vw_b); the rate is
/// V̇w_b = C_be (∂W/∂t + ∇W ṙ_e) − ω × Vw_b.
pub fn body_wind<S: Scalar>(sample: &WindSample<S>, c_be: &Mat3<S>, omega: Vec3<S>, v_air: Vec3<S>) -> WindInput<S> {
    let vw_b = c_be.mul_vec(sample.velocity);
    let v_ground_e = c_be.tmul_vec(v_air + vw_b);
    let dw_e = sample.time_rate + sample.gradient.mul_vec(v_ground_e);
    WindInput {
        velocity: vw_b,
        rate: c_be.mul_vec(dw_e) - omega.cross(vw_b),
        rotary: Vec3::ZERO,
        gust: Vec3::ZERO,
    }
}

//! The rigid-body equations of motion over a round, rotating Earth (Stevens & Lewis §1.8's
//! "oblate rotating Earth" form, in Earth-fixed coordinates).
//!
//! State (13): ECEF position r (m), velocity relative to the Earth in ECEF axes v (m/s), the
//! attitude quaternion q of ECEF → body ([`Quaternion::dcm_earth_to_body`]), and the body rates
//! relative to the inertial frame ω = (p, q, r) (rad/s, body axes):
//!
//! ```text
//! ṙ = v
//! v̇ = C_beᵀ F/m + G(r) − 2 Ω × v − Ω × (Ω × r)        (Coriolis, centrifugal)
//! q̇ = ½ q ⊗ (0, ω − C_be Ω) + k (1 − |q|²) q                    (rates relative to the Earth)
//! ω̇ = I⁻¹ (M − ω × I ω)
//! ```
//!
//! with Ω = (0, 0, ω_E) the Earth's rotation (0 for the non-rotating models) and G the Earth
//! model's gravitation. The attitude is taken from q/|q| wherever it is used, and the term
//! k (1 − |q|²) q (k = [`QUATERNION_GAIN`]) keeps |q| at 1 over long runs. The forces F and
//! moments M (body axes, about the c.g.) come from a [`VehicleLoads`], which sees the air
//! relative to the vehicle ([`FlightCondition`]); the wind is given north-east-down
//! ([`WindNed`]). The NESC check cases' outputs follow from [`InertialEvaluation`].

use super::attitude::{
    dcm_ecef_to_ned, dcm_ecef_to_ned_of, euler_wrt_ned, normalized, quaternion_from_dcm, quaternion_rate,
};
use super::{EarthError, EarthModel, Geodetic};
use crate::atmosphere::{Atmosphere, AtmosphereState};
use crate::frames::{EulerAngles, Quaternion};
use crate::mass::MassProperties;
use crate::math::{Mat3, Vec3};
use crate::Scalar;

/// Number of states of the rotating-Earth equations.
pub const STATES: usize = 13;

/// Gain k (1/s) of the quaternion's normalising term k (1 − |q|²) q.
pub const QUATERNION_GAIN: f64 = 1.0;

/// The state of the rotating-Earth equations, by name.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InertialState<S> {
    /// Position of the c.g., ECEF (m).
    pub position: Vec3<S>,
    /// Velocity relative to the Earth, ECEF axes (m/s).
    pub velocity: Vec3<S>,
    /// Attitude ECEF → body (unit norm up to integration error).
    pub attitude: Quaternion<S>,
    /// Body rates relative to the inertial frame, body axes (rad/s).
    pub rates: Vec3<S>,
}

impl<S: Scalar> InertialState<S> {
    /// The state as the integrators' array: r (0–2), v (3–5), q = (w, x, y, z) (6–9), ω (10–12).
    pub fn to_array(&self) -> [S; STATES] {
        let (r, v, q, w) = (self.position, self.velocity, self.attitude, self.rates);
        [r.x, r.y, r.z, v.x, v.y, v.z, q.w, q.x, q.y, q.z, w.x, w.y, w.z]
    }
    /// The state of an array laid out as [`Self::to_array`] writes it.
    pub fn from_array(x: &[S; STATES]) -> Self {
        Self {
            position: Vec3::new(x[0], x[1], x[2]),
            velocity: Vec3::new(x[3], x[4], x[5]),
            attitude: Quaternion {
                w: x[6],
                x: x[7],
                y: x[8],
                z: x[9],
            },
            rates: Vec3::new(x[10], x[11], x[12]),
        }
    }

    /// The state at a geodetic position with a velocity relative to the Earth in north-east-down
    /// axes (m/s), Euler angles relative to north-east-down, and body rates relative to the
    /// inertial frame (rad/s). Errors: a NaN or infinite value ([`EarthError::NonFiniteState`],
    /// numbered latitude, longitude, height, v_N, v_E, v_D, ψ, θ, φ, p, q, r), a latitude beyond
    /// ±90°, a height at or below the Earth's centre, the flat Earth.
    pub fn from_geodetic(
        earth: &EarthModel,
        position: &Geodetic<S>,
        velocity_ned: Vec3<S>,
        euler: &EulerAngles<S>,
        rates_wrt_inertial: Vec3<S>,
    ) -> Result<Self, EarthError> {
        let all = [
            position.latitude,
            position.longitude,
            position.height,
            velocity_ned.x,
            velocity_ned.y,
            velocity_ned.z,
            euler.psi,
            euler.theta,
            euler.phi,
            rates_wrt_inertial.x,
            rates_wrt_inertial.y,
            rates_wrt_inertial.z,
        ];
        if let Some(i) = all.iter().position(|v| !v.is_finite()) {
            return Err(EarthError::NonFiniteState(i));
        }
        let r = earth.to_ecef(position)?;
        let geo = earth.to_geodetic(&r)?;
        let c_ne = dcm_ecef_to_ned(geo.latitude, geo.longitude);
        let c_be = euler.dcm_earth_to_body().mul_mat(&c_ne);
        Ok(Self {
            position: r,
            velocity: c_ne.tmul_vec(velocity_ned),
            attitude: quaternion_from_dcm(&c_be),
            rates: rates_wrt_inertial,
        })
    }
}

/// Body rates relative to the inertial frame (rad/s) of body rates relative to the Earth,
/// ω_bi = ω_be + C_be Ω, for attitude C_be (ECEF → body).
pub fn rates_wrt_inertial<S: Scalar>(earth: &EarthModel, c_be: &Mat3<S>, rates_wrt_earth: Vec3<S>) -> Vec3<S> {
    rates_wrt_earth + c_be.mul_vec(Vec3::new(S::ZERO, S::ZERO, earth.rotation_rate()))
}

/// The wind (m/s, north-east-down, the velocity of the air relative to the Earth) at a time and
/// place.
pub trait WindNed<S: Scalar> {
    /// Whether [`Self::wind_ned`] reads the latitude or longitude of its position. A wind that
    /// does not (a function of time and height) says `false`, and the derivatives then skip the
    /// two `atan2` that find them and hand it NaN in their place.
    const READS_LATITUDE_LONGITUDE: bool = true;
    /// The wind at time `t` (s) and geodetic position `at`.
    fn wind_ned(&self, t: S, at: &Geodetic<S>) -> Vec3<S>;
}

/// Still air.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct StillAir;

impl<S: Scalar> WindNed<S> for StillAir {
    const READS_LATITUDE_LONGITUDE: bool = false;
    fn wind_ned(&self, _: S, _: &Geodetic<S>) -> Vec3<S> {
        Vec3::ZERO
    }
}

/// A wind that varies linearly with height between two levels and is constant beyond them:
/// W(h) = W_lo + (W_hi − W_lo) (h − h_lo)/(h_hi − h_lo), h clamped to [h_lo, h_hi]. A steady
/// wind is the profile with W_lo = W_hi.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct WindProfile<S> {
    /// Lower level h_lo (m).
    pub low_height: S,
    /// Wind at and below the lower level (m/s, NED).
    pub low: Vec3<S>,
    /// Upper level h_hi (m), above h_lo.
    pub high_height: S,
    /// Wind at and above the upper level (m/s, NED).
    pub high: Vec3<S>,
}

impl<S: Scalar> WindProfile<S> {
    /// The same wind (m/s, NED) at every height.
    pub fn steady(w: Vec3<S>) -> Self {
        Self {
            low_height: S::ZERO,
            low: w,
            high_height: S::ONE,
            high: w,
        }
    }
}

impl<S: Scalar> WindNed<S> for WindProfile<S> {
    const READS_LATITUDE_LONGITUDE: bool = false;
    fn wind_ned(&self, _: S, at: &Geodetic<S>) -> Vec3<S> {
        let span = self.high_height - self.low_height;
        if !(span > S::ZERO) {
            return self.low;
        }
        let f = ((at.height - self.low_height) / span).clamp_to(S::ZERO, S::ONE);
        self.low + (self.high - self.low).scale(f)
    }
}

/// What the vehicle's force and moment models see.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct FlightCondition<S> {
    /// Time t (s).
    pub time: S,
    /// Geodetic position (in [`RotatingEarthEom::derivatives`], latitude and longitude NaN
    /// unless the loads or the wind read them: [`VehicleLoads::READS_LATITUDE_LONGITUDE`]).
    pub position: Geodetic<S>,
    /// The air at the vehicle.
    pub atmosphere: AtmosphereState<S>,
    /// Velocity relative to the air, body axes (m/s).
    pub air_velocity: Vec3<S>,
    /// True airspeed V = |air_velocity| (m/s).
    pub airspeed: S,
    /// Mach number V/a (-).
    pub mach: S,
    /// Dynamic pressure ½ ρ V² (Pa).
    pub dynamic_pressure: S,
    /// Body rates relative to the Earth (and the air that moves with it), body axes (rad/s).
    pub rates_wrt_earth: Vec3<S>,
    /// Body rates relative to the inertial frame, body axes (rad/s).
    pub rates_wrt_inertial: Vec3<S>,
}

/// Forces and moments on the vehicle, body axes, about the c.g.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Loads<S> {
    /// Force (N), body axes, gravity excluded.
    pub force: Vec3<S>,
    /// Moment about the c.g. (N m), body axes.
    pub moment: Vec3<S>,
    /// The aerodynamic part of the force (N), for the outputs.
    pub aero_force: Vec3<S>,
    /// The aerodynamic part of the moment (N m), for the outputs.
    pub aero_moment: Vec3<S>,
}

impl<S: Scalar> Loads<S> {
    /// Purely aerodynamic loads (the force and moment are all aerodynamic).
    pub fn aerodynamic(force: Vec3<S>, moment: Vec3<S>) -> Self {
        Self {
            force,
            moment,
            aero_force: force,
            aero_moment: moment,
        }
    }
}

/// A vehicle's force and moment model for the rotating-Earth equations (aerodynamics and
/// propulsion together; gravity is the Earth model's).
pub trait VehicleLoads<S: Scalar> {
    /// Whether [`Self::loads`] reads the latitude or longitude of the condition's position.
    /// Loads that do not (aerodynamics and propulsion, which see the air and the height) say
    /// `false`, and the derivatives then skip the two `atan2` that find them and give NaN in
    /// their place; [`RotatingEarthEom::evaluate`] always finds them.
    const READS_LATITUDE_LONGITUDE: bool = true;
    /// Forces and moments in this flight condition.
    fn loads(&self, condition: &FlightCondition<S>) -> Loads<S>;
}

/// One evaluation of the rotating-Earth equations: the derivatives and everything the outputs
/// are made of.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct InertialEvaluation<S> {
    /// ẋ in the layout of [`InertialState::to_array`].
    pub derivatives: [S; STATES],
    /// The flight condition the loads were computed for.
    pub condition: FlightCondition<S>,
    /// The loads.
    pub loads: Loads<S>,
    /// ECEF position (m).
    pub position_ecef: Vec3<S>,
    /// Velocity relative to the Earth, north-east-down (m/s).
    pub velocity_ned: Vec3<S>,
    /// Euler angles relative to north-east-down (rad).
    pub euler: EulerAngles<S>,
    /// The unit attitude quaternion ECEF → body.
    pub attitude: Quaternion<S>,
    /// Gravitational acceleration, north-east-down (m/s²), centrifugal term excluded.
    pub gravitation_ned: Vec3<S>,
    /// Wind, north-east-down (m/s).
    pub wind_ned: Vec3<S>,
}

impl<S: Scalar> InertialEvaluation<S> {
    /// |G| (m/s²), the local gravitation's magnitude (NESC's `localGravity`).
    pub fn local_gravity(&self) -> S {
        self.gravitation_ned.norm()
    }
    /// Rate of climb ḣ = −v_D (m/s).
    pub fn altitude_rate(&self) -> S {
        -self.velocity_ned.z
    }
}

/// The rigid body over a round Earth: the Earth model and the vehicle's mass properties.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RotatingEarthEom<S> {
    /// The Earth model (round: the flat one runs [`crate::model`]'s equations).
    pub earth: EarthModel,
    /// Mass and inertia about the c.g. (the c.g. position is unused: loads are about it).
    pub mass: MassProperties<S>,
}

impl<S: Scalar> RotatingEarthEom<S> {
    /// The derivatives at time `t` (s) and state `x` (see [`Self::evaluate`]).
    pub fn derivatives<A: Atmosphere<S>, W: WindNed<S>, L: VehicleLoads<S>>(
        &self,
        t: S,
        x: &[S; STATES],
        atmosphere: &A,
        wind: &W,
        vehicle: &L,
    ) -> Result<[S; STATES], EarthError> {
        Ok(self.evaluate_with(t, x, atmosphere, wind, vehicle, false)?.derivatives)
    }

    /// One evaluation of the equations (module documentation). Errors: a NaN or infinite
    /// state, the flat Earth, a zero quaternion, a position near the centre, a height outside
    /// the atmosphere model, non-finite loads or derivatives.
    pub fn evaluate<A: Atmosphere<S>, W: WindNed<S>, L: VehicleLoads<S>>(
        &self,
        t: S,
        x: &[S; STATES],
        atmosphere: &A,
        wind: &W,
        vehicle: &L,
    ) -> Result<InertialEvaluation<S>, EarthError> {
        self.evaluate_with(t, x, atmosphere, wind, vehicle, true)
    }

    /// [`Self::evaluate`], with the Euler angles (an output only) found or (`outputs` false)
    /// left zero, and the latitude and longitude found where the outputs, the loads or the wind
    /// need them (NaN otherwise).
    #[inline(always)]
    fn evaluate_with<A: Atmosphere<S>, W: WindNed<S>, L: VehicleLoads<S>>(
        &self,
        t: S,
        x: &[S; STATES],
        atmosphere: &A,
        wind: &W,
        vehicle: &L,
        outputs: bool,
    ) -> Result<InertialEvaluation<S>, EarthError> {
        if let Some(i) = x.iter().position(|v| !v.is_finite()) {
            return Err(EarthError::NonFiniteState(i));
        }
        if self.earth.is_flat() {
            return Err(EarthError::FlatHasNoCentre);
        }
        let s = InertialState::from_array(x);
        let q = normalized(&s.attitude).ok_or(EarthError::ZeroQuaternion)?;
        let angles = outputs || L::READS_LATITUDE_LONGITUDE || W::READS_LATITUDE_LONGITUDE;
        let point = self.earth.to_geodetic_point_with(&s.position, angles)?;
        let geo = point.geodetic;
        let c_ne = dcm_ecef_to_ned_of(&point);
        let c_be = q.dcm_earth_to_body();
        let omega_e = Vec3::new(S::ZERO, S::ZERO, self.earth.rotation_rate());
        let rates_wrt_earth = s.rates - c_be.mul_vec(omega_e);
        let air = atmosphere.at(geo.height)?;
        let velocity_ned = c_ne.mul_vec(s.velocity);
        let wind_ned = wind.wind_ned(t, &geo);
        // v − C_neᵀ W in ECEF axes; in still air v itself, so the air velocity (and with it
        // the aerodynamics) need not wait for the geodetic position.
        let air_velocity_ecef = if wind_ned == Vec3::ZERO {
            s.velocity
        } else {
            s.velocity - c_ne.tmul_vec(wind_ned)
        };
        let air_velocity = c_be.mul_vec(air_velocity_ecef);
        let airspeed = air_velocity.norm();
        let condition = FlightCondition {
            time: t,
            position: geo,
            atmosphere: air,
            air_velocity,
            airspeed,
            mach: airspeed / air.speed_of_sound,
            dynamic_pressure: S::c(0.5) * air.density * airspeed * airspeed,
            rates_wrt_earth,
            rates_wrt_inertial: s.rates,
        };
        let loads = vehicle.loads(&condition);
        if !(loads.force.is_finite() && loads.moment.is_finite()) {
            return Err(EarthError::NonFiniteLoads);
        }
        let g = self.earth.gravitation_at(&s.position);
        let coriolis = omega_e.cross(s.velocity).scale(S::c(2.0));
        let centrifugal = omega_e.cross(omega_e.cross(s.position));
        let accel = c_be.tmul_vec(loads.force.scale(S::ONE / self.mass.mass)) + g - coriolis - centrifugal;
        let qd = quaternion_rate(&s.attitude, rates_wrt_earth, S::c(QUATERNION_GAIN));
        let w = s.rates;
        let h = self.mass.inertia.mul_vec(w);
        let wd = self.mass.inertia_inv.mul_vec(loads.moment - w.cross(h));
        let derivatives = [
            s.velocity.x,
            s.velocity.y,
            s.velocity.z,
            accel.x,
            accel.y,
            accel.z,
            qd.w,
            qd.x,
            qd.y,
            qd.z,
            wd.x,
            wd.y,
            wd.z,
        ];
        if derivatives.iter().any(|v| !v.is_finite()) {
            return Err(EarthError::NonFiniteResult);
        }
        Ok(InertialEvaluation {
            derivatives,
            condition,
            loads,
            position_ecef: s.position,
            velocity_ned,
            euler: if outputs {
                euler_wrt_ned(&c_be, &c_ne)
            } else {
                EulerAngles::default()
            },
            attitude: q,
            gravitation_ned: c_ne.mul_vec(g),
            wind_ned,
        })
    }
}

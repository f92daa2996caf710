//! The outputs of the rotating-Earth equations under the names and units of NASA's NESC check
//! cases (NASA/TM-2015-218675), so a run's CSV compares with theirs column by column.
//!
//! Each entry names the flat-Earth catalogue signal it corresponds to, where there is one
//! ([`NescOutput::alias_of`]): `altitudeMsl_ft` is `H` in feet, `mach` is `mach`, and so on.

use crate::earth::eom::InertialEvaluation;
use crate::Scalar;

/// One NESC output: its name (unit in the name), unit, the catalogue signal it is an alias of,
/// and what it is.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NescOutput {
    /// Name as the check cases' CSV headers write it.
    pub name: &'static str,
    /// Unit (US customary, as the cases publish them).
    pub unit: &'static str,
    /// The flat-Earth catalogue's signal of the same quantity (in SI), if any.
    pub alias_of: Option<&'static str>,
    /// What it is.
    pub description: &'static str,
}

const FT: f64 = 0.3048;
const LBF: f64 = 4.448_221_615_260_5;
const SLUG: f64 = 14.593_902_937_206_364;
const KNOT: f64 = 1852.0 / 3600.0;

macro_rules! nesc {
    ($( $name:literal, $unit:literal, $alias:expr, $desc:literal; )*) => {
        /// Every NESC output, in the order [`nesc_values`] writes them.
        pub const NESC_OUTPUTS: &[NescOutput] = &[
            $( NescOutput { name: $name, unit: $unit, alias_of: $alias, description: $desc }, )*
        ];
    };
}

nesc! {
    "gePosition_ft_X", "ft", None, "c.g. position, Earth-centred Earth-fixed x (towards lat 0, lon 0)";
    "gePosition_ft_Y", "ft", None, "c.g. position, ECEF y (towards lat 0, lon 90° E)";
    "gePosition_ft_Z", "ft", None, "c.g. position, ECEF z (towards the North Pole)";
    "feVelocity_ft_s_X", "ft/s", Some("xedot"), "velocity relative to the Earth, north";
    "feVelocity_ft_s_Y", "ft/s", Some("yedot"), "velocity relative to the Earth, east";
    "feVelocity_ft_s_Z", "ft/s", None, "velocity relative to the Earth, down";
    "altitudeMsl_ft", "ft", Some("H"), "height above the ellipsoid (sphere)";
    "longitude_deg", "deg", None, "longitude, east positive";
    "latitude_deg", "deg", None, "geodetic latitude (geocentric over the sphere)";
    "localGravity_ft_s2", "ft/s^2", Some("g"), "magnitude of the gravitation (centrifugal term excluded)";
    "eulerAngle_deg_Yaw", "deg", Some("psi"), "yaw angle relative to north-east-down";
    "eulerAngle_deg_Pitch", "deg", Some("theta"), "pitch angle relative to north-east-down";
    "eulerAngle_deg_Roll", "deg", Some("phi"), "roll angle relative to north-east-down";
    "bodyAngularRateWrtEi_deg_s_Roll", "deg/s", Some("p"), "roll rate relative to the inertial frame";
    "bodyAngularRateWrtEi_deg_s_Pitch", "deg/s", Some("q"), "pitch rate relative to the inertial frame";
    "bodyAngularRateWrtEi_deg_s_Yaw", "deg/s", Some("r"), "yaw rate relative to the inertial frame";
    "altitudeRateWrtMsl_ft_min", "ft/min", Some("Hdot"), "rate of climb";
    "speedOfSound_ft_s", "ft/s", Some("a"), "speed of sound";
    "airDensity_slug_ft3", "slug/ft^3", Some("rho"), "air density";
    "ambientPressure_lbf_ft2", "lbf/ft^2", Some("ps"), "static pressure";
    "ambientTemperature_dgR", "degR", Some("T"), "static temperature";
    "aero_bodyForce_lbf_X", "lbf", Some("Xa"), "aerodynamic force, body x";
    "aero_bodyForce_lbf_Y", "lbf", Some("Ya"), "aerodynamic force, body y";
    "aero_bodyForce_lbf_Z", "lbf", Some("Za"), "aerodynamic force, body z";
    "aero_bodyMoment_ftlbf_L", "ft lbf", Some("La"), "aerodynamic rolling moment";
    "aero_bodyMoment_ftlbf_M", "ft lbf", Some("Ma"), "aerodynamic pitching moment";
    "aero_bodyMoment_ftlbf_N", "ft lbf", Some("Na"), "aerodynamic yawing moment";
    "mach", "-", Some("M"), "Mach number";
    "dynamicPressure_lbf_ft2", "lbf/ft^2", Some("qdyn"), "dynamic pressure";
    "trueAirspeed_nmi_h", "kn", Some("V"), "true airspeed";
}

/// Number of NESC outputs.
pub const NESC_COUNT: usize = 30;

/// The NESC outputs of one evaluation, in [`NESC_OUTPUTS`] order and units (feet, slugs,
/// pounds, degrees, °R, knots). The forces and moments are the aerodynamic part of the
/// vehicle's loads.
pub fn nesc_values<S: Scalar>(e: &InertialEvaluation<S>) -> [f64; NESC_COUNT] {
    let f = |v: S| v.to_f64();
    let deg = |v: S| v.to_f64().to_degrees();
    let c = &e.condition;
    let a = &c.atmosphere;
    let (r, v, w) = (e.position_ecef, e.velocity_ned, c.rates_wrt_inertial);
    let (fo, mo) = (e.loads.aero_force, e.loads.aero_moment);
    [
        f(r.x) / FT,
        f(r.y) / FT,
        f(r.z) / FT,
        f(v.x) / FT,
        f(v.y) / FT,
        f(v.z) / FT,
        f(c.position.height) / FT,
        deg(c.position.longitude),
        deg(c.position.latitude),
        f(e.local_gravity()) / FT,
        deg(e.euler.psi),
        deg(e.euler.theta),
        deg(e.euler.phi),
        deg(w.x),
        deg(w.y),
        deg(w.z),
        f(e.altitude_rate()) / FT * 60.0,
        f(a.speed_of_sound) / FT,
        f(a.density) / SLUG * FT * FT * FT,
        f(a.pressure) / LBF * FT * FT,
        f(a.temperature) * 1.8,
        f(fo.x) / LBF,
        f(fo.y) / LBF,
        f(fo.z) / LBF,
        f(mo.x) / (LBF * FT),
        f(mo.y) / (LBF * FT),
        f(mo.z) / (LBF * FT),
        f(c.mach),
        f(c.dynamic_pressure) / LBF * FT * FT,
        f(c.airspeed) / KNOT,
    ]
}
const _: () = assert!(NESC_OUTPUTS.len() == NESC_COUNT);

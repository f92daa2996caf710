//! An aircraft of a definition file (the F-16 of `aircraft/f16.toml`) as the loads of the
//! rotating-Earth equations: its aerodynamics and propulsion evaluated by the flat-Earth model
//! at the air-relative state the rotating equations give, and the flat model's trim turned into
//! a rotating-Earth state.
//!
//! The flat model's loads alone (`Aircraft::loads_in_air`: no flat equations of motion) are
//! taken at V, α, β of the air velocity, the body rates relative to the air (the Earth's, in
//! still air) and the height, in the air the rotating equations found (their atmosphere
//! model's, not the aircraft file's): its aerodynamic and propulsive forces and moments do not
//! depend on the attitude (gravity, which does, is the rotating equations'). Aerodynamics that
//! use α̇ or β̇ would see the flat model's values of them, at level attitude: the F-16's use
//! neither.

use crate::definition::data_aircraft::DataAircraft;
use dasmat_core::earth::eom::{FlightCondition, InertialState, Loads, VehicleLoads};
use dasmat_core::earth::{dcm_ecef_to_ned, EarthError, EarthModel, Geodetic};
use dasmat_core::frames::{airspeed_angles, body_velocity, EulerAngles};
use dasmat_core::math::Vec3;
use dasmat_core::model::state::{ALPHA, BETA, H, P, PHI, PSI, Q, R, THETA, V};
use dasmat_core::wind::WindInput;

/// A definition-file aircraft with no engine states and its control inputs, as loads.
pub struct FlatModelLoads<'a> {
    /// The aircraft.
    pub aircraft: &'a DataAircraft<0, 12>,
    /// Its control inputs (held).
    pub u: [f64; crate::definition::data_aircraft::MAX_CONTROLS],
}

impl VehicleLoads<f64> for FlatModelLoads<'_> {
    const READS_LATITUDE_LONGITUDE: bool = false;
    fn loads(&self, c: &FlightCondition<f64>) -> Loads<f64> {
        let (v, alpha, beta) = airspeed_angles(c.air_velocity);
        let mut x = [0.0; 12];
        x[V] = v;
        x[ALPHA] = alpha;
        x[BETA] = beta;
        x[P] = c.rates_wrt_earth.x;
        x[Q] = c.rates_wrt_earth.y;
        x[R] = c.rates_wrt_earth.z;
        x[H] = c.position.height;
        match self.aircraft.loads_in_air(&x, &self.u, &c.atmosphere) {
            Ok(l) => Loads {
                force: l.aero_force + l.propulsion_force,
                moment: l.aero_moment + l.propulsion_moment,
                aero_force: l.aero_force,
                aero_moment: l.aero_moment,
            },
            Err(_) => Loads::aerodynamic(Vec3::new(f64::NAN, f64::NAN, f64::NAN), Vec3::ZERO),
        }
    }
}

/// The rotating-Earth state of a flat-Earth state `x` (V, α, β, p, q, r, ψ, θ, φ; its position
/// replaced by `at`): the same air-relative velocity and attitude relative to north-east-down,
/// body rates relative to the Earth those of `x` plus the horizontal part of the transport rate
/// of its velocity (so that level flight stays level over the round Earth: the nose follows the
/// curvature), relative to the inertial frame with the Earth's rotation added.
///
/// The transport rate's vertical part, −v_E tan φ/(N + h), is left out: it is the turn of the
/// north direction about the local vertical, which straight flight (a great circle) does not
/// follow; its heading relative to north changes at that rate. Participant 04 of NESC case 11
/// starts so (its initial body rates are Earth rate plus the horizontal transport rate to 1e-7
/// rad/s).
pub fn state_from_flat(
    earth: &EarthModel,
    at: &Geodetic<f64>,
    x: &[f64; 12],
) -> Result<InertialState<f64>, EarthError> {
    let euler = EulerAngles::new(x[PSI], x[THETA], x[PHI]);
    let c_bn = euler.dcm_earth_to_body();
    let v_ned = c_bn.tmul_vec(body_velocity(x[V], x[ALPHA], x[BETA]));
    let r = earth.to_ecef(at)?;
    let g = earth.to_geodetic(&r)?;
    let c_ne = dcm_ecef_to_ned(g.latitude, g.longitude);
    let omega_ie_n = c_ne.mul_vec(Vec3::new(0.0, 0.0, earth.rotation_rate()));
    let mut w_en = earth.transport_rate(&g, v_ned);
    w_en.z = 0.0;
    let rates = Vec3::new(x[P], x[Q], x[R]) + c_bn.mul_vec(omega_ie_n + w_en);
    InertialState::from_geodetic(earth, at, v_ned, &euler, rates)
}

/// The aircraft trimmed in the NESC case 11's level flight (172.4165 m/s at 3052 m, the
/// throttle started at 0.2): the bench's and the profiling loop's operating point.
pub fn case_11_trim(
    aircraft: &DataAircraft<0, 12>,
) -> Result<dasmat_core::trim::TrimResult<f64, 12, { crate::definition::data_aircraft::MAX_CONTROLS }>, String> {
    let req = dasmat_core::trim::TrimRequest::level(172.4165, 3052.0, 0.0, {
        let mut u = [0.0; crate::definition::data_aircraft::MAX_CONTROLS];
        u[3] = 0.2;
        u
    });
    aircraft.trim(&req).map_err(|e| format!("F-16 trim: {e}"))
}

/// What `measure` (the bench's step timer) makes of the rotating-Earth derivatives of the
/// aircraft flying the flat trim `x`, `u` on the WGS-84 rotating Earth at the NESC case 11's place (KFFA, 36.019° N,
/// 75.674° W, the trim's height).
pub fn rotating_rk4_rate<R>(
    aircraft: &DataAircraft<0, 12>,
    x: &[f64; 12],
    u: &[f64; crate::definition::data_aircraft::MAX_CONTROLS],
    measure: impl FnOnce(
        [f64; dasmat_core::earth::eom::STATES],
        &mut dyn FnMut(
            f64,
            &[f64; dasmat_core::earth::eom::STATES],
        ) -> Result<[f64; dasmat_core::earth::eom::STATES], EarthError>,
    ) -> R,
) -> Result<R, String> {
    use dasmat_core::earth::eom::{RotatingEarthEom, StillAir};
    let earth = EarthModel::WGS84;
    let mass = aircraft
        .evaluate(x, u, &WindInput::CALM)
        .map_err(|e| format!("F-16 at its trim: {e}"))?
        .mass;
    let at = Geodetic {
        latitude: 36.019_166_67f64.to_radians(),
        longitude: (-75.674_444_44f64).to_radians(),
        height: x[H],
    };
    let x0 = state_from_flat(&earth, &at, x).map_err(|e| e.to_string())?;
    let eom = RotatingEarthEom { earth, mass };
    let loads = FlatModelLoads { aircraft, u: *u };
    let atm = dasmat_core::atmosphere::Isa1976::new();
    let mut f = |t: f64, x: &[f64; dasmat_core::earth::eom::STATES]| eom.derivatives(t, x, &atm, &StillAir, &loads);
    Ok(measure(x0.to_array(), &mut f))
}

#[cfg(test)]
mod profile {
    use super::*;
    use crate::model::AnyAircraft;

    /// A loop for profilers (`cargo test --release -p dasmat profile_wgs84_loop -- --ignored`):
    /// the F-16 trimmed level at 3052 m, `DASMAT_PROFILE_N` evaluations (default 10 million)
    /// of its rotating-Earth derivatives, or of its flat ones with `DASMAT_PROFILE=flat`.
    #[test]
    #[ignore]
    fn profile_wgs84_loop() {
        let n: u64 = std::env::var("DASMAT_PROFILE_N")
            .ok()
            .and_then(|s| s.parse().ok())
            .unwrap_or(10_000_000);
        let flat = std::env::var("DASMAT_PROFILE").is_ok_and(|v| v == "flat");
        let path = crate::aircraft::builtin_dir().join("f16.toml");
        let AnyAircraft::Data0(f16) = crate::aircraft::load(&path).unwrap().1 else {
            panic!("f16: expected no engine states");
        };
        let t = case_11_trim(&f16).unwrap();
        let start = std::time::Instant::now();
        let acc = if flat {
            let mut acc = 0.0;
            for _ in 0..n {
                acc += f16
                    .derivatives(std::hint::black_box(&t.x), &t.u, &WindInput::CALM)
                    .unwrap()[0];
            }
            acc
        } else {
            rotating_rk4_rate(&f16, &t.x, &t.u, |x0, f| {
                let mut acc = 0.0;
                for _ in 0..n {
                    acc += f(0.0, std::hint::black_box(&x0)).unwrap()[3];
                }
                acc
            })
            .unwrap()
        };
        println!(
            "{}: {:.1} ns per evaluation ({acc})",
            if flat { "flat" } else { "wgs84" },
            start.elapsed().as_secs_f64() / n as f64 * 1e9
        );
    }
}

//! The Earth models and the rotating-Earth equations of motion of `dasmat_core::earth`:
//! quaternion kinematics, conservation of the Jacobi integral in the rotating frame, flights
//! across the North Pole and the date line, and the errors bad input gets.

use dasmat_core::atmosphere::Isa1976;
use dasmat_core::earth::eom::{
    rates_wrt_inertial, FlightCondition, InertialState, Loads, RotatingEarthEom, StillAir, VehicleLoads, STATES,
};
use dasmat_core::earth::{
    dcm_ecef_to_ned, normalized, quaternion_from_dcm, quaternion_rate, EarthError, EarthModel, EarthShape, Geodetic,
    Gravitation, Wgs84,
};
use dasmat_core::frames::{EulerAngles, Quaternion};
use dasmat_core::integrators::rk4_step;
use dasmat_core::mass::MassProperties;
use dasmat_core::math::{Mat3, Vec3};

struct NoLoads;
impl VehicleLoads<f64> for NoLoads {
    fn loads(&self, _: &FlightCondition<f64>) -> Loads<f64> {
        Loads::default()
    }
}

fn ball() -> MassProperties<f64> {
    MassProperties::new(10.0, Vec3::ZERO, 1.0, 2.0, 2.5, 0.0, 0.1, 0.0).unwrap()
}

fn geo(lat_deg: f64, lon_deg: f64, h: f64) -> Geodetic<f64> {
    Geodetic {
        latitude: lat_deg.to_radians(),
        longitude: lon_deg.to_radians(),
        height: h,
    }
}

#[test]
fn the_quaternion_rate_turns_the_attitude_as_the_body_rates_say() {
    // Ċ_be = −[ω×] C_be for body rates ω relative to the reference frame.
    let e = EulerAngles::<f64>::new(0.7, -0.4, 2.1);
    let q = Quaternion::from_euler(&e);
    let w = Vec3::new(0.3, -0.2, 0.5);
    let h = 1e-6;
    let qd = quaternion_rate(&q, w, 0.0);
    let q2 = Quaternion {
        w: q.w + h * qd.w,
        x: q.x + h * qd.x,
        y: q.y + h * qd.y,
        z: q.z + h * qd.z,
    };
    let (c1, c2) = (q.dcm_earth_to_body(), q2.dcm_earth_to_body());
    let skew = Mat3::from_rows([[0.0, -w.z, w.y], [w.z, 0.0, -w.x], [-w.y, w.x, 0.0]]);
    let expect = skew.mul_mat(&c1);
    for i in 0..3 {
        for j in 0..3 {
            let fd = (c2.m[i][j] - c1.m[i][j]) / h;
            assert!(
                (fd + expect.m[i][j]).abs() < 1e-5,
                "C[{i}][{j}]: {fd} vs {}",
                -expect.m[i][j]
            );
        }
    }
    // The normalising term pulls |q| to 1 and leaves the direction alone.
    let big = Quaternion {
        w: 1.1 * q.w,
        x: 1.1 * q.x,
        y: 1.1 * q.y,
        z: 1.1 * q.z,
    };
    let d = quaternion_rate(&big, Vec3::ZERO, 1.0);
    assert!(d.w * big.w + d.x * big.x + d.y * big.y + d.z * big.z < 0.0);
}

#[test]
fn the_quaternion_of_a_direction_cosine_matrix_gives_it_back_for_every_attitude() {
    let mut worst = 0.0f64;
    let (pi, half) = (std::f64::consts::PI, std::f64::consts::FRAC_PI_2);
    for psi in [-pi + 1e-3, -2.0, 0.0, 1.0, pi - 1e-4] {
        for theta in [-half + 1e-3, -0.7, 0.0, 0.4, half - 1e-4] {
            for phi in [-pi + 1e-4, -1.0, 0.0, 2.5, pi - 1e-5] {
                let c = EulerAngles::<f64>::new(psi, theta, phi).dcm_earth_to_body();
                let q = quaternion_from_dcm(&c);
                let back = q.dcm_earth_to_body();
                for i in 0..3 {
                    for j in 0..3 {
                        worst = worst.max((back.m[i][j] - c.m[i][j]).abs());
                    }
                }
                assert!(q.w >= 0.0);
            }
        }
    }
    println!("largest element error {worst:.2e}");
    assert!(worst < 1e-14);
}

/// ½|v|² − GM/|r| − ½|Ω × r|², the Jacobi integral of a point mass in the frame rotating with
/// a spherical Earth: Coriolis does no work and the centrifugal term has this potential.
fn jacobi(x: &[f64; STATES]) -> f64 {
    let s = InertialState::from_array(x);
    let om = Vec3::new(0.0, 0.0, Wgs84::OMEGA);
    let oxr = om.cross(s.position);
    0.5 * s.velocity.dot(s.velocity) - Wgs84::GM / s.position.norm() - 0.5 * oxr.dot(oxr)
}

fn fly(eom: &RotatingEarthEom<f64>, x0: [f64; STATES], seconds: f64, h: f64) -> Vec<[f64; STATES]> {
    let atm = Isa1976::new();
    let mut f = |t: f64, x: &[f64; STATES]| eom.derivatives(t, x, &atm, &StillAir, &NoLoads);
    let mut x = x0;
    let mut out = vec![x];
    let n = (seconds / h).round() as usize;
    for k in 0..n {
        x = rk4_step(&mut f, k as f64 * h, &x, h).unwrap();
        out.push(x);
    }
    out
}

#[test]
fn over_the_north_pole_the_jacobi_integral_and_the_quaternion_norm_hold() {
    let earth = EarthModel::new(EarthShape::SphereRotating, Gravitation::InverseSquare);
    let eom = RotatingEarthEom { earth, mass: ball() };
    // 1.1 km south of the pole on the date line, flying north at 250 m/s, climbing at 300 m/s,
    // tumbling.
    let s = InertialState::from_geodetic(
        &earth,
        &geo(89.99, 179.99, 10_000.0),
        Vec3::new(250.0, 0.0, -300.0),
        &EulerAngles::new(0.0, 0.2, 0.0),
        Vec3::new(0.3, 0.5, -0.2),
    )
    .unwrap();
    let path = fly(&eom, s.to_array(), 60.0, 0.01);
    let e0 = jacobi(&path[0]);
    let mut worst_e = 0.0f64;
    let mut worst_q = 0.0f64;
    let mut crossed = false;
    for x in &path {
        worst_e = worst_e.max(((jacobi(x) - e0) / e0).abs());
        let q = InertialState::from_array(x).attitude;
        worst_q = worst_q.max(((q.w * q.w + q.x * q.x + q.y * q.y + q.z * q.z).sqrt() - 1.0).abs());
        let g = earth.to_geodetic(&InertialState::from_array(x).position).unwrap();
        assert!(g.latitude <= std::f64::consts::FRAC_PI_2);
        if g.longitude.to_degrees().abs() < 10.0 {
            crossed = true;
        }
    }
    println!("Jacobi integral relative drift {worst_e:.2e}, |q| − 1 at most {worst_q:.2e}");
    assert!(crossed, "the flight never reached the far side of the pole");
    assert!(worst_e < 1e-11, "{worst_e}");
    assert!(worst_q < 1e-9, "{worst_q}");
    // On the far side it flies south: its north velocity is negative.
    let last = eom
        .evaluate(60.0, path.last().unwrap(), &Isa1976::new(), &StillAir, &NoLoads)
        .unwrap();
    assert!(last.velocity_ned.x < -200.0, "v_N {}", last.velocity_ned.x);
    assert!(last.condition.position.latitude.to_degrees() > 89.8);
}

#[test]
fn across_the_date_line_longitude_wraps_and_the_flight_is_continuous() {
    let earth = EarthModel::WGS84;
    let eom = RotatingEarthEom { earth, mass: ball() };
    let s = InertialState::from_geodetic(
        &earth,
        &geo(0.0, 179.99, 3000.0),
        Vec3::new(0.0, 250.0, -200.0),
        &EulerAngles::new(std::f64::consts::FRAC_PI_2, 0.0, 0.0),
        Vec3::ZERO,
    )
    .unwrap();
    let path = fly(&eom, s.to_array(), 20.0, 0.01);
    let lons: Vec<f64> = path
        .iter()
        .map(|x| {
            earth
                .to_geodetic(&InertialState::from_array(x).position)
                .unwrap()
                .longitude
                .to_degrees()
        })
        .collect();
    assert!(lons[0] > 179.98);
    let last = *lons.last().unwrap();
    assert!(
        last < -179.95 && last > -179.99,
        "longitude {last}: 5 km east of 179.99° is -179.965°"
    );
    // Every step moves the ball by about 2.5 m (never by a wrapped 360°).
    for w in path.windows(2) {
        let d = (InertialState::from_array(&w[1]).position - InertialState::from_array(&w[0]).position).norm();
        assert!(d < 4.0, "{d} m in a step");
    }
}

#[test]
fn the_earth_rate_seen_in_the_body_makes_rates_relative_to_the_inertial_frame() {
    let earth = EarthModel::WGS84;
    // Heading north on the equator: the Earth's rotation is along body x.
    let g = geo(0.0, 0.0, 0.0);
    let c_be = EulerAngles::new(0.0, 0.0, 0.0)
        .dcm_earth_to_body()
        .mul_mat(&dcm_ecef_to_ned(0.0, 0.0));
    let w = rates_wrt_inertial(&earth, &c_be, Vec3::ZERO);
    assert!(
        (w.x - Wgs84::OMEGA).abs() < 1e-18 && w.y.abs() < 1e-18 && w.z.abs() < 1e-18,
        "{w:?}"
    );
    // Over a non-rotating Earth they are the same.
    let still = EarthModel::new(EarthShape::Sphere, Gravitation::InverseSquare);
    assert_eq!(rates_wrt_inertial(&still, &c_be, Vec3::ZERO), Vec3::ZERO);
    let _ = g;
}

#[test]
fn bad_input_gets_a_clear_error() {
    let earth = EarthModel::WGS84;
    let eom = RotatingEarthEom { earth, mass: ball() };
    let atm = Isa1976::new();
    let e = EulerAngles::new(0.0, 0.0, 0.0);
    let from = |g: Geodetic<f64>| InertialState::from_geodetic(&earth, &g, Vec3::ZERO, &e, Vec3::ZERO);
    assert_eq!(from(geo(90.5, 0.0, 0.0)), Err(EarthError::LatitudeOutOfRange));
    assert_eq!(from(geo(-91.0, 0.0, 0.0)), Err(EarthError::LatitudeOutOfRange));
    assert_eq!(from(geo(0.0, 0.0, -7.0e6)), Err(EarthError::BelowCentre));
    assert_eq!(from(geo(f64::NAN, 0.0, 0.0)), Err(EarthError::NonFiniteState(0)));
    assert_eq!(
        InertialState::from_geodetic(
            &earth,
            &geo(0.0, 0.0, 0.0),
            Vec3::new(0.0, f64::INFINITY, 0.0),
            &e,
            Vec3::ZERO
        ),
        Err(EarthError::NonFiniteState(4))
    );
    assert_eq!(
        InertialState::from_geodetic(&EarthModel::FLAT, &geo(0.0, 0.0, 0.0), Vec3::ZERO, &e, Vec3::ZERO),
        Err(EarthError::FlatHasNoCentre)
    );
    let good = from(geo(45.0, 10.0, 1000.0)).unwrap().to_array();
    let run = |x: [f64; STATES]| eom.evaluate(0.0, &x, &atm, &StillAir, &NoLoads).map(|_| ());
    assert_eq!(run(good), Ok(()));
    let mut zero_q = good;
    zero_q[6..10].copy_from_slice(&[0.0; 4]);
    assert_eq!(run(zero_q), Err(EarthError::ZeroQuaternion));
    let mut nan = good;
    nan[11] = f64::NAN;
    assert_eq!(run(nan), Err(EarthError::NonFiniteState(11)));
    let high = from(geo(45.0, 10.0, 120_000.0)).unwrap().to_array();
    assert_eq!(run(high), Err(EarthError::OutsideAtmosphere));
    let mut centre = good;
    centre[0..3].copy_from_slice(&[10.0, 0.0, 0.0]);
    assert_eq!(run(centre), Err(EarthError::BelowCentre));
    assert_eq!(
        EarthModel::from_name("wgs72", Gravitation::J2),
        Err(EarthError::UnknownModel)
    );
    assert_eq!(Gravitation::from_name("j4"), Err(EarthError::UnknownGravitation));
    for name in ["flat", "sphere", "sphere-rotating", "wgs84"] {
        assert_eq!(EarthModel::from_name(name, Gravitation::J2).unwrap().name(), name);
    }
    for err in [
        EarthError::ZeroQuaternion,
        EarthError::LatitudeOutOfRange,
        EarthError::UnknownModel,
    ] {
        let text = err.to_string();
        assert!(text.contains(';'), "the message says what to do: {text}");
    }
    // A non-unit quaternion is used as its direction.
    let mut scaled = good;
    for v in &mut scaled[6..10] {
        *v *= 3.0;
    }
    let a = eom.evaluate(0.0, &good, &atm, &StillAir, &NoLoads).unwrap();
    let b = eom.evaluate(0.0, &scaled, &atm, &StillAir, &NoLoads).unwrap();
    assert!((a.euler.psi - b.euler.psi).abs() < 1e-15 && (a.euler.theta - b.euler.theta).abs() < 1e-15);
    assert!(normalized(&Quaternion::<f64>::default()).is_none());
}

#[test]
fn the_equations_are_generic_over_the_scalar_and_f32_resolves_half_a_metre_at_earth_radius() {
    // f32 position at the Earth's radius: its spacing is 0.5 m (2^-1 between 2^22 and 2^23 m).
    let r = 6.4e6f32;
    let ulp = f32::from_bits(r.to_bits() + 1) - r;
    println!("f32 spacing at 6.4e6 m: {ulp} m");
    assert_eq!(ulp, 0.5);
    struct NoLoads32;
    impl VehicleLoads<f32> for NoLoads32 {
        fn loads(&self, _: &FlightCondition<f32>) -> Loads<f32> {
            Loads::default()
        }
    }
    let earth = EarthModel::WGS84;
    let mass = MassProperties::new(10.0f32, Vec3::ZERO, 1.0, 2.0, 2.5, 0.0, 0.0, 0.0).unwrap();
    let eom = RotatingEarthEom { earth, mass };
    let g = Geodetic {
        latitude: 0.6f32,
        longitude: 0.2,
        height: 3000.0,
    };
    let s = InertialState::from_geodetic(
        &earth,
        &g,
        Vec3::new(100.0, 0.0, 0.0),
        &EulerAngles::new(0.0, 0.0, 0.0),
        Vec3::ZERO,
    )
    .unwrap();
    let e = eom
        .evaluate(0.0, &s.to_array(), &Isa1976::new(), &StillAir, &NoLoads32)
        .unwrap();
    // The geodetic height back from the f32 ECEF position is within a metre.
    assert!(
        (e.condition.position.height - 3000.0).abs() < 1.0,
        "{}",
        e.condition.position.height
    );
}

//! The WGS-84 Earth: geodetic ↔ ECEF conversions (exact to far below 1 mm, at the poles and
//! across the date line) and J2 gravitation, against NASA's NESC check case 11 (a participant's
//! inertial positions with its latitude, longitude, altitude and local gravity).

use dasmat_core::earth::{
    ecef_to_geodetic, ecef_to_geodetic_point_with, geodetic_to_ecef, gravitation_j2, EarthModel, EarthShape, Geodetic,
    Gravitation, Wgs84,
};
use dasmat_core::math::Vec3;
use dasmat_tests::{reference_dir, Csv};

const FT: f64 = 0.3048;

#[test]
fn geodetic_and_ecef_round_trip_to_far_below_a_millimetre_everywhere() {
    let mut worst = 0.0f64;
    for lat in [-90.0, -89.9999, -60.0, -1e-9, 0.0, 30.0, 45.0, 89.95, 89.9999999, 90.0] {
        for lon in [-180.0, -179.95, -75.67, 0.0, 90.0, 179.95, 180.0] {
            // −6,250 km: about 110–130 km from the centre, and −1,400 km, 4,957–4,978 km from
            // it, where the iteration stands in for Bowring's two steps; −1,350 km (5,007–5,028
            // km) just beyond that border.
            for h in [
                -6_250_000.0,
                -1_400_000.0,
                -1_350_000.0,
                -400.0,
                0.0,
                3052.0,
                30_000.0,
                400_000.0,
            ] {
                let g = Geodetic {
                    latitude: f64::to_radians(lat),
                    longitude: f64::to_radians(lon),
                    height: h,
                };
                let r = geodetic_to_ecef(&g);
                let back = ecef_to_geodetic(&r).unwrap();
                let again = geodetic_to_ecef(&back);
                let d = (again - r).norm();
                worst = worst.max(d);
                assert!(d < 1e-6, "lat {lat} lon {lon} h {h}: {d} m");
                assert!((back.height - h).abs() < 1e-6, "h {h} -> {}", back.height);
                assert!((back.latitude - g.latitude).abs() < 1e-12, "lat {lat}");
            }
        }
    }
    println!("largest round-trip distance {worst:.3e} m");
    // The sines and cosines the conversion gives with the angles are theirs.
    for earth in [
        EarthModel::WGS84,
        EarthModel::new(EarthShape::SphereRotating, Gravitation::J2),
    ] {
        for r in [
            Vec3::new(1.1e6, -4.9e6, 3.9e6),
            Vec3::new(-6.4e6, 1e-3, -2e3),
            Vec3::new(0.0, 0.0, 6.4e6),
            Vec3::new(0.0, 0.0, -1.2e5),
        ] {
            let g = earth.to_geodetic_point::<f64>(&r).unwrap();
            let (sp, cp) = g.geodetic.latitude.sin_cos();
            let (sl, cl) = g.geodetic.longitude.sin_cos();
            for (a, b, what) in [
                (g.sin_latitude, sp, "sin φ"),
                (g.cos_latitude, cp, "cos φ"),
                (g.sin_longitude, sl, "sin λ"),
                (g.cos_longitude, cl, "cos λ"),
            ] {
                assert!((a - b).abs() < 1e-15, "{} at {r:?}: {what} {a} vs {b}", earth.name());
            }
        }
    }
    // Nonsense is refused, not answered.
    assert!(ecef_to_geodetic(&Vec3::new(f64::NAN, 0.0, 0.0)).is_none());
    assert!(ecef_to_geodetic(&Vec3::new(10.0, 0.0, 0.0)).is_none());
}

/// Bowring's two steps against the round trip over 200,000 pseudo-random points, from 1,300 km
/// below the surface out to 40,000 km above it, every latitude and longitude; the derivatives'
/// conversion (without the angles) gives the same height, sines and cosines.
#[test]
fn the_conversion_closes_within_a_micrometre_over_a_random_sweep() {
    let mut seed = 0x9e37_79b9_7f4a_7c15u64;
    let mut uniform = move || {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let mut worst = 0.0f64;
    for k in 0..200_000 {
        let height = match k % 3 {
            0 => -1_300_000.0 + 1_400_000.0 * uniform(),
            1 => 100_000.0 * uniform(),
            _ => 40_000_000.0 * uniform(),
        };
        let g = Geodetic {
            latitude: (uniform() - 0.5) * std::f64::consts::PI,
            longitude: (uniform() - 0.5) * 2.0 * std::f64::consts::PI,
            height,
        };
        let r = geodetic_to_ecef(&g);
        let back = ecef_to_geodetic(&r).unwrap();
        let d = (geodetic_to_ecef(&back) - r).norm();
        worst = worst.max(d);
        assert!(d < 1e-6, "{g:?}: {d} m");
        let fast = ecef_to_geodetic_point_with(&r, false).unwrap();
        let full = ecef_to_geodetic_point_with(&r, true).unwrap();
        assert!(fast.geodetic.latitude.is_nan() && fast.geodetic.longitude.is_nan());
        assert_eq!(fast.geodetic.height, full.geodetic.height);
        assert_eq!(
            (
                fast.sin_latitude,
                fast.cos_latitude,
                fast.sin_longitude,
                fast.cos_longitude
            ),
            (
                full.sin_latitude,
                full.cos_latitude,
                full.sin_longitude,
                full.cos_longitude
            )
        );
    }
    println!("largest round-trip distance over the sweep {worst:.3e} m");
}

#[test]
fn the_check_case_positions_convert_to_their_latitude_longitude_and_altitude() {
    let csv = Csv::read(&reference_dir().join("nesc/cases/Atmos_11_sim_04_positions.csv"));
    assert!(csv.rows.len() > 20);
    let (mut dh, mut dlat, mut dg) = (0.0f64, 0.0f64, 0.0f64);
    for row in 0..csv.rows.len() {
        let t = csv.num(row, "time");
        let eci = Vec3::new(
            csv.num(row, "eiPosition_ft_X"),
            csv.num(row, "eiPosition_ft_Y"),
            csv.num(row, "eiPosition_ft_Z"),
        )
        .scale(FT);
        // The inertial frame coincides with the Earth-fixed one at t = 0.
        let (s, c) = (Wgs84::OMEGA * t).sin_cos();
        let ecef = Vec3::new(c * eci.x + s * eci.y, -s * eci.x + c * eci.y, eci.z);
        let g = ecef_to_geodetic(&ecef).unwrap();
        dh = dh.max((g.height - csv.num(row, "altitudeMsl_ft") * FT).abs());
        dlat = dlat.max((g.latitude.to_degrees() - csv.num(row, "latitude_deg")).abs());
        dlat = dlat.max((g.longitude.to_degrees() - csv.num(row, "longitude_deg")).abs());
        let grav = gravitation_j2(&ecef).norm();
        dg = dg.max((grav - csv.num(row, "localGravity_ft_s2") * FT).abs());
    }
    println!("against the participant: |Δh| ≤ {dh:.3e} m, |Δlat|, |Δlon| ≤ {dlat:.3e} deg, |Δg| ≤ {dg:.3e} m/s²");
    assert!(dh < 1e-4, "{dh} m");
    assert!(dlat < 1e-8, "{dlat} deg");
    assert!(dg < 1e-8, "{dg} m/s²");
}

#[test]
fn the_1976_standard_atmosphere_temperature_is_the_check_cases() {
    use dasmat_core::atmosphere::{Atmosphere, Isa1976};
    // Case 1 (a sphere dropped from 30,000 ft): five participants' air data along the fall.
    let csv = Csv::read(&reference_dir().join("nesc/cases/Atmos_01_atmosphere.csv"));
    let isa = Isa1976::new();
    let slug_ft3 = 14.593_902_937_206_364 / (FT * FT * FT);
    let psf = 4.448_221_615_260_5 / (FT * FT);
    // Participant 03 uses another altitude relation (its temperature is 7e-4 off the others');
    // the four others agree with each other to a few parts per million.
    let mut worst = [0.0f64; 4];
    for row in 0..csv.rows.len() {
        if csv.rows[row][0] == "03" {
            continue;
        }
        let h = csv.num(row, "altitudeMsl_ft") * FT;
        let a = Atmosphere::<f64>::at(&isa, h).unwrap();
        let rel = |ours: f64, theirs: f64| ((ours - theirs) / theirs).abs();
        let d = [
            rel(a.speed_of_sound, csv.num(row, "speedOfSound_ft_s") * FT),
            rel(a.density, csv.num(row, "airDensity_slug_ft3") * slug_ft3),
            rel(a.pressure, csv.num(row, "ambientPressure_lbf_ft2") * psf),
            rel(a.temperature, csv.num(row, "ambientTemperature_dgR") * 5.0 / 9.0),
        ];
        for k in 0..4 {
            worst[k] = worst[k].max(d[k]);
        }
    }
    println!(
        "largest relative differences: a {:.2e}, rho {:.2e}, p {:.2e}, T {:.2e}",
        worst[0], worst[1], worst[2], worst[3]
    );
    // The temperature (the layer model over geopotential altitude) is theirs to a few parts per
    // million. Their pressure and density differ from the standard's hydrostatic formula by up
    // to 0.2 % at 30,000 ft, and their speed of sound by 2e-5: they use other constants, which
    // the Earth-models work (NESC check cases) has to find; here they are only printed.
    assert!(worst[3] < 1e-5, "temperature: relative difference {}", worst[3]);
}

//! Observation outputs: the catalogue is complete and consistent, every signal is computed,
//! and the signals agree with the states and with each other.

use dasmat_core::aircraft::beaver::beaver;
use dasmat_core::aircraft::beaver::fdc_cruise_trim;
use dasmat_core::math::Vec3;
use dasmat_core::outputs::{find, Group, SignalId as Id, COUNT, SIGNALS};
use dasmat_core::wind::WindInput;
use std::collections::HashSet;

#[test]
fn catalogue_is_consistent() {
    let count = SIGNALS.len();
    assert!(count == COUNT && count >= 170, "catalogue has {count} signals");
    let mut names = HashSet::new();
    let mut groups = HashSet::new();
    for (i, s) in SIGNALS.iter().enumerate() {
        assert_eq!(s.id as usize, i, "{} out of order", s.name);
        assert!(names.insert(s.name), "duplicate name {}", s.name);
        assert!(!s.unit.is_empty() && !s.description.is_empty());
        assert!(
            s.name.chars().all(|c| c.is_ascii_alphanumeric() || c == '_'),
            "{} is not a plain identifier",
            s.name
        );
        groups.insert(s.group);
        assert_eq!(find(s.name).map(|f| f.id), Some(s.id));
    }
    assert!(groups.len() >= 18, "{} groups", groups.len());
    assert_eq!(Id::Nz.info().unit, "g");
    assert_eq!(Id::V.info().group, Group::States);
    assert!(find("nonexistent").is_none());
}

#[test]
fn every_signal_is_computed_at_a_flight_condition() {
    let ac = beaver::<f64>();
    let (mut x, u) = fdc_cruise_trim();
    x[3] = 0.05;
    x[4] = -0.02;
    x[5] = 0.03;
    x[8] = 0.3;
    let wind = WindInput {
        velocity: Vec3::new(2.0, -1.0, 0.5),
        rate: Vec3::new(0.01, -0.02, 0.005),
        rotary: Vec3::ZERO,
        gust: Vec3::ZERO,
    };
    let e = ac.evaluate(&x, &u, &wind).unwrap();
    let o = ac.observe(&x, &e);
    for s in SIGNALS {
        assert!(o.get(s.id).is_finite(), "{} not finite", s.name);
    }
    // Signals that are zero here only by accident of the condition would hide a forgotten
    // assignment; most must be non-zero at this asymmetric, windy condition.
    let zeros: Vec<_> = SIGNALS.iter().filter(|s| o.get(s.id) == 0.0).map(|s| s.name).collect();
    let allowed = [
        "xe",
        "ye",
        "CYp",
        "Yp",
        "pg",
        "qg",
        "rg",
        "envelope",
        "psi",
        "loc_offset",
        "loc_dev",
        // The Beaver has no gust terms: their part is zero (and there is no gust here).
        "CXg",
        "CYg",
        "CZg",
        "Clg",
        "Cmg",
        "Cng",
        "Xg",
        "Yg",
        "Zg",
        "Lg",
        "Mg",
        "Ng",
        // Over the runway's threshold at cruise altitude the ILS is outside its coverage (flags
        // down, receiver outputs 0: tests/tests/nav.rs), and no VOR is tuned.
        "loc_ddm",
        "loc_uA",
        "loc_dev_dots",
        "loc_valid",
        "gs_ddm",
        "gs_uA",
        "gs_dev_dots",
        "gs_valid",
        "thr_distance",
        "vor_radial",
        "vor_bearing_to",
        "vor_to_from",
        "vor_dev",
        "vor_dev_dots",
        "vor_valid",
        "vor_distance",
        // The Beaver's propulsion is one engine (engine 1 carries the totals), burning no
        // fuel; its c.g. is the datum origin.
        "fuel_flow",
        "fuel_flow_1",
        "thrust_2",
        "thrust_3",
        "thrust_4",
        "P_2",
        "P_3",
        "P_4",
        "fuel_flow_2",
        "fuel_flow_3",
        "fuel_flow_4",
        "running_2",
        "running_3",
        "running_4",
        "x_cg",
        "y_cg",
        "z_cg",
    ];
    println!("zero here: {zeros:?}");
    for z in &zeros {
        assert!(allowed.contains(z), "{z} is exactly zero; is it computed?");
    }
}

#[test]
fn outputs_agree_with_the_state_and_each_other() {
    let ac = beaver::<f64>();
    let (x, u) = fdc_cruise_trim();
    let e = ac.evaluate(&x, &u, &WindInput::CALM).unwrap();
    let o = ac.observe(&x, &e);
    // Near-trim level flight: the body-z load factor is cos θ · g/g0 (the specific force
    // balances gravity), the flight-path angle ≈ 0.
    let nz = x[7].cos() * o.get(Id::Gravity) / 9.80665;
    assert!((o.get(Id::Nz) - nz).abs() < 1e-4, "nz {} vs {nz}", o.get(Id::Nz));
    assert!((o.get(Id::Nx) - x[7].sin() * o.get(Id::Gravity) / 9.80665).abs() < 1e-4);
    assert!(o.get(Id::GammaA).abs() < 1e-4);
    assert!(
        (o.get(Id::GammaA) - o.get(Id::GammaG)).abs() < 1e-12,
        "no wind: air and ground paths agree"
    );
    // Lift (aerodynamic plus the slipstream's) balances weight; the aerodynamic part alone is
    // CL q̄ S.
    let f = Vec3::new(
        o.get(Id::Xa) + o.get(Id::Xp),
        o.get(Id::Ya) + o.get(Id::Yp),
        o.get(Id::Za) + o.get(Id::Zp),
    );
    let lift = -dasmat_core::frames::dcm_body_to_airpath(x[1], x[2]).mul_vec(f).z;
    assert!(
        (lift / o.get(Id::Weight) - 1.0).abs() < 1e-3,
        "L/W {}",
        lift / o.get(Id::Weight)
    );
    let lift_aero = -dasmat_core::frames::dcm_body_to_airpath(x[1], x[2])
        .mul_vec(Vec3::new(o.get(Id::Xa), o.get(Id::Ya), o.get(Id::Za)))
        .z;
    assert!((o.get(Id::CL) * o.get(Id::Qdyn) * 23.23 - lift_aero).abs() < 1e-9);
    // Sensors at the c.g. see the c.g. values.
    assert_eq!(o.get(Id::FzS), o.get(Id::Fz));
    assert!((o.get(Id::AlphaVane) - x[1]).abs() < 1e-15 && (o.get(Id::BetaVane) - x[2]).abs() < 1e-15);
    // Air data at 6000 ft FDC: T = 288.15 − 0.0065·1828.8.
    assert!((o.get(Id::Temperature) - (288.15 - 0.0065 * 1828.8)).abs() < 1e-12);
    assert!(o.get(Id::Vcas) < 45.0 && o.get(Id::Veas) < 45.0 && (o.get(Id::Vcas) - o.get(Id::Veas)).abs() < 0.1);
    // u, v, w recompose V.
    let v = (o.get(Id::U).powi(2) + o.get(Id::Vb).powi(2) + o.get(Id::W).powi(2)).sqrt();
    assert!((v - 45.0).abs() < 1e-12);
    // Energy height and the quaternion.
    assert!((o.get(Id::EnergyHeight) - (1828.8 + 45.0f64.powi(2) / (2.0 * o.get(Id::Gravity)))).abs() < 1e-9);
    let qn: f64 = [Id::Q0, Id::Q1, Id::Q2, Id::Q3].iter().map(|&i| o.get(i).powi(2)).sum();
    assert!((qn - 1.0).abs() < 1e-15);
    // The body-velocity rates are the derivative of (u, v, w): check by finite differences.
    let h = 1e-6;
    let xp: [f64; 12] = core::array::from_fn(|i| x[i] + h * e.xdot[i]);
    let xm: [f64; 12] = core::array::from_fn(|i| x[i] - h * e.xdot[i]);
    let (op, om) = (
        ac.observe(&xp, &ac.evaluate(&xp, &u, &WindInput::CALM).unwrap()),
        ac.observe(&xm, &ac.evaluate(&xm, &u, &WindInput::CALM).unwrap()),
    );
    for (rate, val) in [(Id::UDot, Id::U), (Id::VDotB, Id::Vb), (Id::WDot, Id::W)] {
        let fd = (op.get(val) - om.get(val)) / (2.0 * h);
        assert!((fd - o.get(rate)).abs() < 1e-7, "{:?}: {fd} vs {}", rate, o.get(rate));
    }
}

#[test]
fn accelerometer_and_vanes_off_the_cg() {
    let mut ac = beaver::<f64>();
    // Accelerometer 2 m forward (datum x aft → −2), vane 3 m forward on a boom, 1 m up.
    ac.sensors.accelerometer = Vec3::new(-2.0, 0.0, 0.0);
    ac.sensors.alpha_vane = Vec3::new(-3.0, 0.0, 1.0);
    let (mut x, u) = fdc_cruise_trim();
    x[4] = 0.1; // pitching up at 0.1 rad/s
    let e = ac.evaluate(&x, &u, &WindInput::CALM).unwrap();
    let o = ac.observe(&x, &e);
    // a_s = a_cg + q̇ × r + ω × (ω × r), r = (2, 0, 0): z gets −q̇·2, x gets −q²·2.
    let qd = e.omega_dot.y;
    assert!((o.get(Id::FzS) - (o.get(Id::Fz) - 2.0 * qd)).abs() < 1e-12);
    assert!((o.get(Id::FxS) - (o.get(Id::Fx) - 2.0 * 0.01)).abs() < 1e-12);
    // Pitching up moves a forward vane down through the air: local w decreases by q·3 ... the
    // vane at r = (3, 0, −1) sees w + (ω × r)_z = w − q·3, u + (ω × r)_x = u + q·(−1).
    let (u0, w0) = (o.get(Id::U), o.get(Id::W));
    let want = (w0 - 0.3).atan2(u0 - 0.1);
    assert!((o.get(Id::AlphaVane) - want).abs() < 1e-14 && o.get(Id::AlphaVane) < x[1]);
}

#[test]
fn navigation_outputs() {
    let ac = beaver::<f64>();
    let (mut x, u) = fdc_cruise_trim();
    // 5 km before the glideslope antenna (runway heading north), on the 3° path, 100 m left.
    let rw = *ac.nav.runway().expect("the default runway is tuned");
    let gs = rw.glideslope;
    x[9] = gs.x - 5000.0;
    x[10] = -100.0;
    x[11] = 5000.0f64.hypot(100.0) * 3f64.to_radians().tan();
    let o = ac.observe(&x, &ac.evaluate(&x, &u, &WindInput::CALM).unwrap());
    assert!(o.get(Id::GsDeviation).abs() < 1e-12 && o.get(Id::GsOffset).abs() < 1e-9);
    assert!((o.get(Id::LocOffset) + 100.0).abs() < 1e-9 && o.get(Id::LocDeviation) < 0.0);
    let dl = rw.localizer.x - x[9];
    assert!((o.get(Id::LocDeviation) - (-100.0f64).atan2(dl)).abs() < 1e-12);
    let dme = ((x[9] - gs.x).powi(2) + x[10].powi(2) + x[11].powi(2)).sqrt();
    assert!((o.get(Id::DmeRange) - dme).abs() < 1e-9);
    // The receivers' flags and dots (crate::nav): inside coverage, right of left is negative.
    assert_eq!(
        (o.get(Id::LocValid), o.get(Id::GsValid), o.get(Id::DmeValid)),
        (1.0, 1.0, 1.0)
    );
    assert!(o.get(Id::LocDots) < 0.0 && o.get(Id::GsDots).abs() < 1e-9);
    // No VOR by default: its flag is down and its outputs are 0.
    assert_eq!(
        (o.get(Id::VorValid), o.get(Id::VorRadial), o.get(Id::VorToFrom)),
        (0.0, 0.0, 0.0)
    );
}

//! Wind fields: FDC's boundary layer, shear profiles and the Oseguera–Bowles downburst; their
//! gradients against finite differences, and the downburst's continuity.

use dasmat_core::math::Vec3;
use dasmat_core::wind::{AnyWind, ConstantWind, Downburst, Profile, ProfileWind, WindField};

fn at(w: &impl WindField<f64>, n: f64, e: f64, h: f64) -> Vec3<f64> {
    w.sample(Vec3::new(n, e, -h), 0.0).velocity
}

/// Checks the analytic gradient against central differences at a point (NED position).
fn check_gradient(w: &impl WindField<f64>, p: Vec3<f64>, tol: f64) {
    let s = w.sample(p, 0.0);
    let h = 1e-4;
    for j in 0..3 {
        let mut dp = [0.0; 3];
        dp[j] = h;
        let d = Vec3::new(dp[0], dp[1], dp[2]);
        let (a, b) = (w.sample(p + d, 0.0).velocity, w.sample(p - d, 0.0).velocity);
        let fd = (a - b).scale(0.5 / h).to_array();
        for (i, f) in fd.iter().enumerate() {
            let g = s.gradient.m[i][j];
            assert!(
                (g - f).abs() < tol * (1.0 + f.abs()),
                "∂W{i}/∂x{j} at {p:?}: {g} vs {f}"
            );
        }
    }
}

#[test]
fn fdc_boundary_layer() {
    let w = ProfileWind {
        profile: Profile::FdcBoundaryLayer,
        from_direction: 0.0,
        ground_altitude: 0.0,
    };
    // From the north: blows south (negative north component).
    for h in [1.0, 10.0, 100.0, 299.0] {
        let v = (f64::powf(h, 0.2545) - 0.4097) / 1.3470;
        assert!((at(&w, 0.0, 0.0, h).x + v).abs() < 1e-12, "h {h}");
    }
    assert!((at(&w, 0.0, 0.0, 300.0).x + 2.8658).abs() < 1e-4, "continuous at 300 m");
    assert_eq!(at(&w, 0.0, 0.0, 500.0).x, -2.8658);
    assert_eq!(at(&w, 0.0, 0.0, 0.0).x, 0.0, "no negative speed at the ground");
    check_gradient(&w, Vec3::new(0.0, 0.0, -50.0), 1e-6);
}

#[test]
fn shear_profiles() {
    let log = ProfileWind {
        profile: Profile::Logarithmic {
            v_ref: 10.0,
            h_ref: 10.0,
            z0: 0.03,
        },
        from_direction: 1.0,
        ground_altitude: 100.0,
    };
    assert!(
        (at(&log, 0.0, 0.0, 110.0).norm() - 10.0).abs() < 1e-12,
        "reference speed at the reference height above ground"
    );
    let v50 = at(&log, 0.0, 0.0, 150.0).norm();
    assert!((v50 - 10.0 * (50.0f64 / 0.03).ln() / (10.0f64 / 0.03).ln()).abs() < 1e-12);
    check_gradient(&log, Vec3::new(0.0, 0.0, -130.0), 1e-6);
    let pow = ProfileWind {
        profile: Profile::Power {
            v_ref: 8.0,
            h_ref: 10.0,
            exponent: 1.0 / 7.0,
        },
        from_direction: -0.5,
        ground_altitude: 0.0,
    };
    assert!((at(&pow, 0.0, 0.0, 80.0).norm() - 8.0 * 8f64.powf(1.0 / 7.0)).abs() < 1e-12);
    check_gradient(&pow, Vec3::new(0.0, 0.0, -40.0), 1e-6);
    // Direction: from −0.5 rad (NNW) it blows toward SSE: south and east components.
    let v = at(&pow, 0.0, 0.0, 40.0);
    assert!(v.x < 0.0 && v.y > 0.0);
}

#[test]
fn downburst_is_divergence_free_with_the_calibrated_outflow() {
    let d = Downburst::with_max_outflow(1000.0, -500.0, 0.0, 600.0, 800.0, 60.0, 15.0);
    // Largest outflow at r = 1.121 R and the height of the outflow maximum.
    let h_max = 800.0 * 60.0 * (800.0f64 / 60.0).ln() / (800.0 - 60.0);
    let u = at(&d, 1000.0 + 1.12091 * 600.0, -500.0, h_max);
    assert!(
        (u.x - 15.0).abs() < 1e-3 && u.y.abs() < 1e-12,
        "horizontal outflow {u:?}"
    );
    // Downdraft at the core, zero at the ground.
    assert!(at(&d, 1000.0, -500.0, 300.0).z > 1.0);
    assert!(at(&d, 1100.0, -400.0, 0.0).z.abs() < 1e-12);
    for p in [
        Vec3::new(1300.0, -200.0, -150.0),
        Vec3::new(900.0, -450.0, -40.0),
        Vec3::new(1000.5, -500.0, -600.0),
        Vec3::new(2500.0, 0.0, -20.0),
    ] {
        check_gradient(&d, p, 1e-5);
        let g = d.sample(p, 0.0).gradient;
        let div = g.m[0][0] + g.m[1][1] + g.m[2][2];
        assert!(div.abs() < 1e-12, "divergence {div} at {p:?}");
    }
    // On top of a constant wind.
    let any = AnyWind::Downburst(d, ConstantWind::from_direction(5.0, 0.0));
    let sum = at(&any, 0.0, 0.0, 100.0) - at(&d, 0.0, 0.0, 100.0);
    assert!((sum.x + 5.0).abs() < 1e-12);
}

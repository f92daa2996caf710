//! With aerodynamics, thrust and wind off, the generic model flies a ballistic arc: mechanical
//! energy ½V² − g0 r0²/(r0 + H) and the horizontal velocity are conserved, up to integrator
//! error. RK4's error falls 16-fold when the step is halved (order 4), Euler's 2-fold.

use dasmat_core::aero::NoAerodynamics;
use dasmat_core::atmosphere::{Isa1976, G0, ISA_EARTH_RADIUS};
use dasmat_core::integrators::{DormandPrince54, FixedStep};
use dasmat_core::mass::{ConstantMass, MassProperties};
use dasmat_core::math::Vec3;
use dasmat_core::model::{Aircraft, Geometry, ModelError};
use dasmat_core::propulsion::NoPropulsion;
use dasmat_core::wind::WindInput;

type Ballistic = Aircraft<f64, Isa1976, NoAerodynamics, NoPropulsion, ConstantMass<f64>, 12, 0>;

fn body() -> Ballistic {
    let mass = MassProperties::new(1000.0, Vec3::ZERO, 1000.0, 2000.0, 2500.0, 0.0, 100.0, 0.0).unwrap();
    let geo = Geometry {
        chord: 1.5,
        span: 10.0,
        area: 15.0,
    };
    Aircraft::new(
        "ballistic",
        geo,
        Isa1976::new(),
        NoAerodynamics,
        NoPropulsion,
        ConstantMass(mass),
        [],
    )
}

fn x0() -> [f64; 12] {
    // 60 m/s, climbing 30°, banked 20°, slowly rolling, at 1000 m.
    let th = 30f64.to_radians();
    [
        60.0,
        0.0,
        0.0,
        0.02,
        0.0,
        0.0,
        0.3,
        th,
        20f64.to_radians(),
        0.0,
        0.0,
        1000.0,
    ]
}

/// Mechanical energy per unit mass relative to the start's potential:
/// ½V² + g0 r0² (1/(r0 + H0) − 1/(r0 + H)), written without cancellation.
fn energy(x: &[f64; 12]) -> f64 {
    let (r0, h0) = (ISA_EARTH_RADIUS, x0()[11]);
    0.5 * x[0] * x[0] + G0 * r0 * r0 * (x[11] - h0) / ((r0 + x[11]) * (r0 + h0))
}

fn run(method: FixedStep, h: f64, t_end: f64) -> [f64; 12] {
    let ac = body();
    let mut f = |_t: f64, x: &[f64; 12]| -> Result<[f64; 12], ModelError> { ac.derivatives(x, &[], &WindInput::CALM) };
    let n = (t_end / h).round() as usize;
    let mut x = x0();
    for k in 0..n {
        x = method.step(&mut f, k as f64 * h, &x, h).unwrap();
    }
    x
}

fn position_error(a: &[f64; 12], b: &[f64; 12]) -> f64 {
    ((a[9] - b[9]).powi(2) + (a[10] - b[10]).powi(2) + (a[11] - b[11]).powi(2)).sqrt()
}

#[test]
fn ballistic_arc_conserves_energy_and_horizontal_velocity() {
    let t_end = 12.0;
    let e0 = energy(&x0());
    let drift = |h: f64| (energy(&run(FixedStep::Rk4, h, t_end)) - e0).abs() / e0;
    let (d1, d2) = (drift(0.1), drift(0.05));
    println!("RK4 energy drift over {t_end} s: {d1:.2e} (h = 0.1 s), {d2:.2e} (h = 0.05 s)");
    assert!(d1 < 1e-9 && d2 < d1 / 8.0, "energy drift {d1:e}, {d2:e}");
    let x = run(FixedStep::Rk4, 0.01, t_end);
    // The arc went over the top: descending at the end.
    let xd = body().derivatives(&x, &[], &WindInput::CALM).unwrap();
    assert!(xd[11] < 0.0);
    // Horizontal ground velocity is conserved: no horizontal force.
    let xd0 = body().derivatives(&x0(), &[], &WindInput::CALM).unwrap();
    let vh = |d: &[f64; 12]| (d[9] * d[9] + d[10] * d[10]).sqrt();
    assert!(
        (vh(&xd) - vh(&xd0)).abs() < 1e-9,
        "horizontal speed {} vs {}",
        vh(&xd),
        vh(&xd0)
    );
    // Angular momentum: no moments, so |I ω| is constant (body rates rotate between axes).
    let m = body().mass.0.inertia;
    let hmag = |x: &[f64; 12]| m.mul_vec(Vec3::new(x[3], x[4], x[5])).norm();
    assert!((hmag(&x) - hmag(&x0())).abs() < 1e-9 * hmag(&x0()));
}

#[test]
fn rk4_converges_with_fourth_order_and_euler_with_first() {
    let t_end = 12.0;
    let reference = run(FixedStep::Rk4, 0.0025, t_end);
    let e: Vec<f64> = [0.2, 0.1, 0.05]
        .iter()
        .map(|&h| position_error(&run(FixedStep::Rk4, h, t_end), &reference))
        .collect();
    let (r1, r2) = (e[0] / e[1], e[1] / e[2]);
    println!("RK4 position errors {e:?}, ratios {r1:.2} {r2:.2} (16 for order 4)");
    for r in [r1, r2] {
        assert!((14.0..18.5).contains(&r), "RK4 error ratio {r} is not 2^4");
    }
    let eu: Vec<f64> = [0.02, 0.01]
        .iter()
        .map(|&h| position_error(&run(FixedStep::Euler, h, t_end), &reference))
        .collect();
    let r = eu[0] / eu[1];
    println!("Euler position errors {eu:?}, ratio {r:.2} (2 for order 1)");
    assert!((1.8..2.2).contains(&r), "Euler error ratio {r}");
}

#[test]
fn dormand_prince_meets_its_tolerance_on_the_arc() {
    let ac = body();
    let mut f = |_t: f64, x: &[f64; 12]| ac.derivatives(x, &[], &WindInput::CALM);
    let reference = run(FixedStep::Rk4, 0.0025, 12.0);
    for rtol in [1e-6, 1e-9] {
        let dp = DormandPrince54 {
            rtol,
            atol: rtol * 1e-2,
            ..Default::default()
        };
        let mut n_obs = 0;
        let (x, stats) = dp
            .integrate(&mut f, 0.0, &x0(), 12.0, 0.1, &mut |_, _| n_obs += 1)
            .unwrap();
        let err = position_error(&x, &reference);
        println!(
            "DP54 rtol {rtol:e}: {} accepted, {} rejected, {} evaluations, position error {err:.2e} m",
            stats.accepted, stats.rejected, stats.evaluations
        );
        assert_eq!(n_obs, stats.accepted + 1);
        // Global error: a few hundred times the local tolerance times the ~1 km scale.
        assert!(err < rtol * 1e3 * 50.0, "error {err} for rtol {rtol}");
    }
}

//! The generic 6-DOF model: coefficient axes and reference points, the exact α̇/β̇ solution,
//! engines with position, toe, tilt and failure, wind inputs, and errors on bad input.

use dasmat_core::aero::{AeroCoefficients, AeroInput, Aerodynamics, CoefficientAxes, Coeffs6};
use dasmat_core::aircraft::beaver::{beaver, inputs};
use dasmat_core::atmosphere::{Atmosphere, AtmosphereError, Isa1976};
use dasmat_core::frames::{dcm_body_to_airpath, dcm_body_to_stability, EulerAngles};
use dasmat_core::mass::{ConstantMass, MassError, MassProperties};
use dasmat_core::math::Vec3;
use dasmat_core::model::{Aircraft, ControlSpec, Geometry, ModelError, RateTermCoupling};
use dasmat_core::propulsion::{
    EngineMount, EngineSet, FeedThroughThrust, FirstOrderThrust, NoPropulsion, Propulsion, StaticThrust,
};
use dasmat_core::wind::{body_wind, ConstantWind, WindField, WindInput};

const GEO: Geometry<f64> = Geometry {
    chord: 1.6,
    span: 11.0,
    area: 16.0,
};

/// A test aircraft's aerodynamics: simple body-axis coefficients, optionally re-expressed in
/// stability or air-path axes and about an offset reference point; α̇/β̇ terms optional, and
/// optionally folded into the base with given α̇, β̇ (to check the exact solution).
#[derive(Clone, Copy)]
struct TestAero {
    axes: CoefficientAxes,
    /// Reference point, datum frame (x aft, y right, z up); c.g. at the datum origin.
    reference: Vec3<f64>,
    dot_terms: bool,
    folded: Option<(f64, f64)>,
}

const C_ADOT: [f64; 6] = [0.1, 0.0, -1.8, 0.0, -6.0, 0.0];
const C_BDOT: [f64; 6] = [0.0, -0.4, 0.0, 0.05, 0.0, 0.12];

impl TestAero {
    fn body_coefficients(x: &AeroInput<f64>, u: &[f64; 1]) -> Coeffs6<f64> {
        let a = x.alpha;
        Coeffs6 {
            cx: -0.03 + 0.2 * a + 4.0 * a * a,
            cy: -0.8 * x.beta + 0.3 * x.r_hat,
            cz: -0.1 - 5.5 * a - 3.0 * x.q_hat - 0.4 * u[0],
            cl: -0.09 * x.beta - 0.5 * x.p_hat + 0.15 * x.r_hat,
            cm: 0.05 - 0.7 * a - 14.0 * x.q_hat - 1.5 * u[0],
            cn: 0.06 * x.beta - 0.1 * x.p_hat - 0.12 * x.r_hat,
        }
    }
    /// Coefficients about the c.g. in body axes → about `reference` in `axes`.
    fn express(&self, c: Coeffs6<f64>, alpha: f64, beta: f64) -> Coeffs6<f64> {
        // Dimensional (per q̄S) force and moment; move the moment to the reference point:
        // M_ref = M_cg − r × F, r = reference relative to c.g. in body axes.
        let f = c.force();
        let m = Vec3::new(c.cl * GEO.span, c.cm * GEO.chord, c.cn * GEO.span);
        let r = Vec3::new(-self.reference.x, self.reference.y, -self.reference.z);
        let m = m - r.cross(f);
        let t = match self.axes {
            CoefficientAxes::Body => dasmat_core::math::Mat3::identity(),
            CoefficientAxes::Stability => dcm_body_to_stability(alpha),
            CoefficientAxes::AirPath => dcm_body_to_airpath(alpha, beta),
        };
        let (f, m) = (t.mul_vec(f), t.mul_vec(m));
        Coeffs6 {
            cx: f.x,
            cy: f.y,
            cz: f.z,
            cl: m.x / GEO.span,
            cm: m.y / GEO.chord,
            cn: m.z / GEO.span,
        }
    }
}

impl Aerodynamics<f64, 1> for TestAero {
    fn axes(&self) -> CoefficientAxes {
        self.axes
    }
    fn reference_point(&self) -> Vec3<f64> {
        self.reference
    }
    fn coefficients(&self, x: &AeroInput<f64>, u: &[f64; 1]) -> AeroCoefficients<f64> {
        let mut base = Self::body_coefficients(x, u);
        let (mut ad, mut bd) = (Coeffs6::ZERO, Coeffs6::ZERO);
        if self.dot_terms {
            ad = Coeffs6::c(C_ADOT);
            bd = Coeffs6::c(C_BDOT);
            if let Some((alpha_dot, beta_dot)) = self.folded {
                base.add_scaled(alpha_dot * GEO.chord / x.v, &ad);
                base.add_scaled(beta_dot * GEO.span / (2.0 * x.v), &bd);
                ad = Coeffs6::ZERO;
                bd = Coeffs6::ZERO;
            }
        }
        AeroCoefficients {
            base: self.express(base, x.alpha, x.beta),
            alpha_dot: self.express(ad, x.alpha, x.beta),
            beta_dot: self.express(bd, x.alpha, x.beta),
            outside_data: false,
        }
    }
}

fn mass() -> ConstantMass<f64> {
    ConstantMass(MassProperties::new(1200.0, Vec3::ZERO, 1400.0, 1800.0, 2900.0, 0.0, 60.0, 0.0).unwrap())
}

const ELEVATOR: [ControlSpec<f64>; 1] = [ControlSpec {
    name: "de",
    unit: "rad",
    description: "elevator",
    min: -0.4,
    max: 0.4,
    default: 0.0,
    role: dasmat_core::model::ControlRole::Pitch,
}];

fn glider(aero: TestAero) -> Aircraft<f64, Isa1976, TestAero, NoPropulsion, ConstantMass<f64>, 12, 1> {
    Aircraft::new("test", GEO, Isa1976::new(), aero, NoPropulsion, mass(), ELEVATOR)
}

fn x_test() -> [f64; 12] {
    [
        52.0, 0.09, -0.06, 0.12, -0.05, 0.08, 0.3, 0.05, 0.4, 100.0, -50.0, 800.0,
    ]
}

fn max_diff(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| (x - y).abs()).fold(0.0, f64::max)
}

#[test]
fn coefficient_axes_and_reference_point_give_the_same_motion() {
    let base = TestAero {
        axes: CoefficientAxes::Body,
        reference: Vec3::ZERO,
        dot_terms: true,
        folded: None,
    };
    let want = glider(base).derivatives(&x_test(), &[0.02], &WindInput::CALM).unwrap();
    for axes in [
        CoefficientAxes::Body,
        CoefficientAxes::Stability,
        CoefficientAxes::AirPath,
    ] {
        for reference in [Vec3::ZERO, Vec3::new(0.4, 0.1, -0.2)] {
            let ac = glider(TestAero {
                axes,
                reference,
                ..base
            });
            let got = ac.derivatives(&x_test(), &[0.02], &WindInput::CALM).unwrap();
            let d = max_diff(&got, &want);
            assert!(d < 1e-12, "{axes:?} about {reference:?}: derivatives differ by {d:e}");
        }
    }
    // The check can fail: coefficients about an offset point, declared as about the c.g.
    struct Undeclared(TestAero);
    impl Aerodynamics<f64, 1> for Undeclared {
        fn axes(&self) -> CoefficientAxes {
            self.0.axes
        }
        fn reference_point(&self) -> Vec3<f64> {
            Vec3::ZERO
        }
        fn coefficients(&self, x: &AeroInput<f64>, u: &[f64; 1]) -> AeroCoefficients<f64> {
            self.0.coefficients(x, u)
        }
    }
    let wrong = Undeclared(TestAero {
        reference: Vec3::new(0.4, 0.0, 0.0),
        ..base
    });
    let ac = Aircraft::new("wrong", GEO, Isa1976::new(), wrong, NoPropulsion, mass(), ELEVATOR);
    let got = ac.derivatives(&x_test(), &[0.02], &WindInput::CALM).unwrap();
    assert!(max_diff(&got, &want) > 1e-3);
}

#[test]
fn alpha_dot_and_beta_dot_terms_are_solved_exactly() {
    for axes in [CoefficientAxes::Body, CoefficientAxes::AirPath] {
        let aero = TestAero {
            axes,
            reference: Vec3::new(0.3, 0.0, 0.1),
            dot_terms: true,
            folded: None,
        };
        let xd = glider(aero).derivatives(&x_test(), &[0.02], &WindInput::CALM).unwrap();
        // Put the solved α̇ and β̇ back in as known values: a consistent solution reproduces
        // itself, all twelve derivatives.
        let check = TestAero {
            folded: Some((xd[1], xd[2])),
            ..aero
        };
        let xd2 = glider(check).derivatives(&x_test(), &[0.02], &WindInput::CALM).unwrap();
        let d = max_diff(&xd, &xd2);
        assert!(d < 1e-13, "{axes:?}: solution is not self-consistent ({d:e})");
        // And the terms matter (the check above would be empty otherwise).
        let none = TestAero {
            dot_terms: false,
            ..aero
        };
        let xd0 = glider(none).derivatives(&x_test(), &[0.02], &WindInput::CALM).unwrap();
        assert!((xd0[1] - xd[1]).abs() > 1e-4 && (xd0[4] - xd[4]).abs() > 1e-4);
    }
}

#[test]
fn beaver_fdc_vdot_differs_from_exact_by_the_side_force_term() {
    let x = [35.0, 0.224, -0.0593, 0.0, 0.0, 0.0, 0.0, 0.209, 0.0, 0.0, 0.0, 609.6];
    let u = [-0.107, 0.0281, -0.0598, 0.0, 1800.0, 20.0];
    let fdc = beaver::<f64>();
    let mut exact = beaver::<f64>();
    exact.rate_term_coupling = RateTermCoupling::Exact;
    let (a, b) = (
        fdc.evaluate(&x, &u, &WindInput::CALM).unwrap(),
        exact.evaluate(&x, &u, &WindInput::CALM).unwrap(),
    );
    let term = a.qdyn * 23.23 * 14.63 / (2.0 * x[0]) * -0.16 * a.xdot[2] * x[2].sin() / 2288.231;
    assert!(term.abs() > 1e-5);
    assert!(
        (b.xdot[0] - a.xdot[0] - term).abs() < 1e-15,
        "{} vs {}",
        b.xdot[0] - a.xdot[0],
        term
    );
    assert!(max_diff(&a.xdot[1..], &b.xdot[1..]) < 1e-15);
}

fn twin<E: Copy>(model: E, fail_input: bool) -> EngineSet<f64, E, 2> {
    let mount = |y: f64| EngineMount {
        position: Vec3::new(0.5, y, 0.3),
        toe: 0.0,
        tilt: 0.0,
        failure_input: fail_input.then_some(2),
    };
    EngineSet {
        mounts: [mount(-3.0), mount(3.0)],
        model,
    }
}

#[test]
fn engine_set_moments_failure_toe_and_tilt() {
    let env = dasmat_core::propulsion::PropulsionInput {
        atmosphere: Default::default(),
        v: 50.0,
        alpha: 0.0,
        beta: 0.0,
        qdyn: 0.0,
        cg: Vec3::ZERO,
        altitude: 0.0,
    };
    let engines = twin(FeedThroughThrust { thrust_input: 0 }, true);
    let out = Propulsion::<f64, 3>::evaluate(&engines, &env, &[1000.0, 1000.0, 0.0], &[], &mut []);
    assert!((out.force.x - 2000.0).abs() < 1e-12 && out.moment.z.abs() < 1e-9 && out.moment.x.abs() < 1e-9);
    // Thrust 0.3 m above the c.g. (datum z up): a nose-down pitching moment −2000·0.3.
    assert!((out.moment.y + 600.0).abs() < 1e-9, "pitch {}", out.moment.y);
    // Right engine failed? The failure input fails both here (one input); use separate inputs.
    let mut engines = engines;
    engines.mounts[1].failure_input = Some(2);
    engines.mounts[0].failure_input = None;
    let out = Propulsion::<f64, 3>::evaluate(&engines, &env, &[1000.0, 1000.0, 1.0], &[], &mut []);
    // Only the left engine (y = −3) pushes: the nose yaws right, N = −y T = +3000 N m.
    assert!(
        (out.force.x - 1000.0).abs() < 1e-12 && (out.moment.z - 3000.0).abs() < 1e-9,
        "N {}",
        out.moment.z
    );
    // Toe and tilt rotate the thrust line.
    engines.mounts[0].toe = 0.1;
    engines.mounts[0].tilt = 0.2;
    let out = Propulsion::<f64, 3>::evaluate(&engines, &env, &[1000.0, 0.0, 1.0], &[], &mut []);
    let d = engines.mounts[0].direction();
    assert!((d.norm() - 1.0).abs() < 1e-15 && d.y > 0.0 && d.z < 0.0);
    assert!((out.force - d.scale(1000.0)).norm() < 1e-9);
}

#[test]
fn dynamic_engines_append_states() {
    let model = FirstOrderThrust {
        steady: StaticThrust {
            throttle_input: 1,
            max_thrust: 4000.0,
            density_exponent: 0.7,
        },
        time_constant: 2.0,
    };
    let engines = twin(model, false);
    assert_eq!(
        <EngineSet<f64, FirstOrderThrust<f64>, 2> as Propulsion<f64, 2>>::STATES,
        2
    );
    let controls = [
        ELEVATOR[0],
        ControlSpec {
            name: "throttle",
            unit: "-",
            description: "throttle",
            min: 0.0,
            max: 1.0,
            default: 0.0,
            role: dasmat_core::model::ControlRole::Throttle,
        },
    ];
    let aero = TestAero {
        axes: CoefficientAxes::Body,
        reference: Vec3::ZERO,
        dot_terms: false,
        folded: None,
    };
    struct Two(TestAero);
    impl Aerodynamics<f64, 2> for Two {
        fn axes(&self) -> CoefficientAxes {
            CoefficientAxes::Body
        }
        fn reference_point(&self) -> Vec3<f64> {
            Vec3::ZERO
        }
        fn coefficients(&self, x: &AeroInput<f64>, u: &[f64; 2]) -> AeroCoefficients<f64> {
            self.0.coefficients(x, &[u[0]])
        }
    }
    let ac: Aircraft<f64, Isa1976, Two, _, _, 14, 2> =
        Aircraft::new("twin", GEO, Isa1976::new(), Two(aero), engines, mass(), controls);
    let mut x = [0.0; 14];
    x[..12].copy_from_slice(&x_test());
    x[12] = 1000.0;
    x[13] = 3000.0;
    let e = ac.evaluate(&x, &[0.0, 0.5], &WindInput::CALM).unwrap();
    let sigma = e.atmosphere.density / 1.225;
    let cmd = 0.5 * 4000.0 * sigma.powf(0.7);
    assert!((e.xdot[12] - (cmd - 1000.0) / 2.0).abs() < 1e-9);
    assert!((e.xdot[13] - (cmd - 3000.0) / 2.0).abs() < 1e-9);
    // Unequal thrust yaws the aircraft: right engine stronger → nose left (N < 0).
    // N = Σ −yᵢ Tᵢ: left (y = −3) +3·1000, right (y = +3) −3·3000.
    assert!((e.propulsion.moment.z - (3.0 * 1000.0 - 3.0 * 3000.0)).abs() < 1e-9);
}

#[test]
fn uniform_wind_changes_only_the_ground_track() {
    let ac = glider(TestAero {
        axes: CoefficientAxes::Body,
        reference: Vec3::ZERO,
        dot_terms: true,
        folded: None,
    });
    let x = x_test();
    let field = ConstantWind::from_direction(12.0, 250f64.to_radians());
    let c_be = EulerAngles::new(x[6], x[7], x[8]).dcm_earth_to_body();
    let omega = Vec3::new(x[3], x[4], x[5]);
    let v_air = dasmat_core::frames::body_velocity(x[0], x[1], x[2]);
    let wind = body_wind(&field.sample(Vec3::ZERO, 0.0), &c_be, omega, v_air);
    // The body-axis wind components change as the body rotates: V̇w = −ω × Vw.
    assert!((wind.rate + omega.cross(wind.velocity)).norm() < 1e-14 && wind.rate.norm() > 0.1);
    let calm = ac.derivatives(&x, &[0.02], &WindInput::CALM).unwrap();
    let windy = ac.derivatives(&x, &[0.02], &wind).unwrap();
    assert!(
        max_diff(&calm[..9], &windy[..9]) < 1e-12,
        "air-relative motion must not see a uniform wind"
    );
    let w = field.velocity();
    assert!((windy[9] - calm[9] - w.x).abs() < 1e-12 && (windy[10] - calm[10] - w.y).abs() < 1e-12);
    assert!((windy[11] - calm[11]).abs() < 1e-12);
    // From 250° (west-south-west) it blows toward 70°: north and east components positive.
    assert!(
        (w.x - 12.0 * 70f64.to_radians().cos()).abs() < 1e-12 && (w.y - 12.0 * 70f64.to_radians().sin()).abs() < 1e-12
    );
}

#[test]
fn bad_inputs_are_errors_not_panics() {
    let ac = beaver::<f64>();
    let x = [45.0, 0.14, -0.015, 0.0, 0.0, 0.0, 0.0, 0.14, 0.0, 0.0, 0.0, 1828.8];
    let u = [-0.04, 0.009, -0.046, 0.0, 1800.0, 21.07];
    let calm = WindInput::CALM;
    let mut bad = x;
    bad[4] = f64::NAN;
    assert_eq!(ac.derivatives(&bad, &u, &calm), Err(ModelError::NonFiniteState(4)));
    let mut ub = u;
    ub[inputs::PZ] = f64::INFINITY;
    assert_eq!(ac.derivatives(&x, &ub, &calm), Err(ModelError::NonFiniteInput(5)));
    for v in [0.0, -10.0, 0.5] {
        let mut b = x;
        b[0] = v;
        assert_eq!(ac.derivatives(&b, &u, &calm), Err(ModelError::AirspeedTooLow));
    }
    let mut b = x;
    b[7] = core::f64::consts::FRAC_PI_2;
    assert_eq!(ac.derivatives(&b, &u, &calm), Err(ModelError::PitchSingular));
    let mut b = x;
    b[2] = core::f64::consts::FRAC_PI_2;
    assert_eq!(ac.derivatives(&b, &u, &calm), Err(ModelError::SideslipSingular));
    let mut b = x;
    b[11] = 20_000.0;
    assert_eq!(
        ac.derivatives(&b, &u, &calm),
        Err(ModelError::Atmosphere(AtmosphereError::OutOfRange))
    );
    let w = WindInput {
        velocity: Vec3::new(f64::NAN, 0.0, 0.0),
        ..calm
    };
    assert_eq!(ac.derivatives(&x, &u, &w), Err(ModelError::NonFiniteDisturbance));
    // Huge but finite values give a clear error or finite numbers, never a panic.
    for big in [1e300, -1e300, 1e-300] {
        for i in 0..12 {
            let mut b = x;
            b[i] = big;
            if let Ok(d) = ac.derivatives(&b, &u, &calm) {
                assert!(d.iter().all(|v| v.is_finite()));
            }
        }
    }
    // Out-of-envelope is flagged, not an error.
    let mut b = x;
    b[0] = 70.0;
    let e = ac.evaluate(&b, &u, &calm).unwrap();
    assert_eq!(e.envelope & dasmat_core::model::envelope_flags::AIRSPEED_HIGH, 2);
    assert_eq!(ac.evaluate(&x, &u, &calm).unwrap().envelope, 0);
    // Displays say what to do.
    assert!(ModelError::AirspeedTooLow.to_string().contains("V > 0"));
}

#[test]
fn impossible_mass_properties_are_rejected() {
    let z = Vec3::ZERO;
    assert_eq!(
        MassProperties::new(-1.0, z, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0),
        Err(MassError::BadMass)
    );
    assert_eq!(
        MassProperties::new(f64::NAN, z, 1.0, 1.0, 1.0, 0.0, 0.0, 0.0),
        Err(MassError::BadMass)
    );
    assert_eq!(
        MassProperties::new(1.0, z, 1.0, 1.0, 5.0, 0.0, 0.0, 0.0),
        Err(MassError::NotPhysical)
    );
    assert_eq!(
        MassProperties::new(1.0, z, 1.0, 1.0, 1.0, 0.0, 1.0, 0.0),
        Err(MassError::SingularInertia)
    );
}

#[test]
fn gust_coefficients_see_the_turbulence_part_of_the_wind() {
    use dasmat_core::aero::{AeroVar, Monomial, PolynomialAero};
    // A pure gust-angle-of-attack lift term CZ = −5 αg, and an asymmetric-gust roll term.
    let rows = [
        (Monomial::var(AeroVar::AlphaGust), [0.0, 0.0, -5.0, 0.0, 0.0, 0.0]),
        (Monomial::var(AeroVar::AlphaGustAsym), [0.0, 0.0, 0.0, -0.3, 0.0, 0.0]),
    ];
    let aero: PolynomialAero<f64, 2> =
        PolynomialAero::from_table(CoefficientAxes::Body, Vec3::ZERO, &rows, [0.0; 6], [0.0; 6]);
    let ac = Aircraft::new("gusty", GEO, Isa1976::new(), aero, NoPropulsion, mass(), ELEVATOR);
    let x = x_test();
    let mean = WindInput {
        velocity: Vec3::new(0.0, 0.0, 2.0),
        ..WindInput::CALM
    };
    let gusty = WindInput {
        gust: Vec3::new(0.0, 0.0, 2.0),
        rotary: Vec3::new(0.1, 0.0, 0.0),
        ..mean
    };
    let (a, b) = (
        ac.evaluate(&x, &[0.0], &mean).unwrap(),
        ac.evaluate(&x, &[0.0], &gusty).unwrap(),
    );
    // The same total wind; only the gust part acts on the gust coefficients.
    assert_eq!(a.aero_coefficients.cz, 0.0);
    assert!(
        (b.aero_coefficients.cz + 5.0 * 2.0 / x[0]).abs() < 1e-12,
        "CZ {}",
        b.aero_coefficients.cz
    );
    assert!((b.aero_coefficients.cl + 0.3 * 0.1 * GEO.span / (2.0 * x[0])).abs() < 1e-12);
}

/// The loads alone (`loads_in_air`, for equations of motion of their own) are the full
/// evaluation's, bit for bit, at level attitude: through the fast path for aerodynamics without
/// α̇ and β̇ terms (the Beaver with its engine; the test glider without them), through the full
/// evaluation for those with them; the attitude and position are not read; bad states are the
/// same errors.
#[test]
fn loads_alone_are_the_full_evaluations_loads() {
    let air = Isa1976::new().at(1828.8).unwrap();
    let same = |a: Vec3<f64>, b: Vec3<f64>| {
        a.x.to_bits() == b.x.to_bits() && a.y.to_bits() == b.y.to_bits() && a.z.to_bits() == b.z.to_bits()
    };
    let b = beaver::<f64>();
    let mut u = [0.0; 6];
    (u[inputs::DELTA_E], u[inputs::DELTA_A], u[inputs::DELTA_R]) = (-0.05, 0.01, -0.02);
    (u[inputs::N], u[inputs::PZ]) = (1800.0, 20.0);
    for (v, alpha, beta, p, q, r) in [(45.0, 0.1, 0.0, 0.0, 0.0, 0.0), (55.0, -0.05, 0.08, 0.2, -0.1, 0.05)] {
        let level = [v, alpha, beta, p, q, r, 0.0, 0.0, 0.0, 0.0, 0.0, 1828.8];
        let e = b.evaluate_in_air(&level, &u, &WindInput::CALM, &air).unwrap();
        let mut tilted = level;
        (tilted[6], tilted[7], tilted[8], tilted[9]) = (2.0, 0.3, -0.4, 1e4);
        let l = b.loads_in_air(&tilted, &u, &air).unwrap();
        assert!(
            same(l.aero_force, e.aero_force) && same(l.aero_moment, e.aero_moment),
            "{l:?}"
        );
        assert!(same(l.propulsion_force, e.propulsion.force) && same(l.propulsion_moment, e.propulsion.moment));
    }
    for dot_terms in [false, true] {
        let g = glider(TestAero {
            axes: CoefficientAxes::Body,
            reference: Vec3::new(0.3, 0.0, 0.1),
            dot_terms,
            folded: None,
        });
        let mut x = x_test();
        (x[6], x[7], x[8]) = (0.0, 0.0, 0.0);
        let e = g.evaluate_in_air(&x, &[0.02], &WindInput::CALM, &air).unwrap();
        (x[6], x[7], x[8]) = (1.0, -0.2, 0.5);
        let l = g.loads_in_air(&x, &[0.02], &air).unwrap();
        assert!(
            same(l.aero_force, e.aero_force) && same(l.aero_moment, e.aero_moment),
            "α̇ terms {dot_terms}: {l:?} vs {:?}",
            e.aero_force
        );
    }
    let mut bad = [45.0, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1828.8];
    bad[4] = f64::NAN;
    assert_eq!(b.loads_in_air(&bad, &u, &air), Err(ModelError::NonFiniteState(4)));
    bad[4] = 0.0;
    bad[0] = 0.0;
    assert_eq!(b.loads_in_air(&bad, &u, &air), Err(ModelError::AirspeedTooLow));
}

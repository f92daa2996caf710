//! The link-time proof that `dasmat-core` never panics, over its whole public surface: this
//! program calls every public function and method of the core that can run on a flight computer,
//! in f32 (f64 where the core only has f64: eigenvalues, modes, Dryden turbulence, random), with
//! inputs the optimiser cannot see through (`core::hint::black_box`), and consumes every result
//! (`black_box` again, and a UART line). Built with `--no-default-features --features
//! prove-no-panic` it links only if no panic path is reachable from any of these calls
//! (`tests/tests/firmware_qemu.rs`: `no_panic_path_is_reachable_from_the_firmware`).
//!
//! Covered: the Beaver (derivatives, evaluate, observe, clamp_controls, state names, control
//! roles, the lagged engine), the integrators (Euler, RK4, FixedStep, Dormand–Prince attempt and
//! integrate), trim (`Aircraft::trim` with every trim kind and airspeed form), linearize (with
//! its sub-models), modes (eigenvalues, eigenvectors, `modes::analyse`), math (dense solve and
//! product, Mat3, Vec3, Complex), the atmospheres, air data, frames (Euler angles, DCMs,
//! quaternions), the wind fields and Dryden turbulence, random, the input signals (basic, table,
//! sum), the control blocks, the link (COBS, CRC-32C, encode, parse, the decoder), the flight
//! computer's autopilot and session, the signal catalogue, and the calc evaluator (`Program`:
//! validate, run, with_registers; Op::Table in 1, 2 and 3 dimensions, Op::Locate, Op::Dot, Op::DotK and the
//! arithmetic) through `ProgramAero` and `ProgramPropulsion` in an `Aircraft`; the aerodynamic
//! library (polynomial, Table1 and table models, their sum, AeroVar, Monomial, Coeffs6), the
//! propulsion library (engine sets of static, first-order and feed-through engines, the Beaver's
//! powerplant), mass properties, the lagged Beaver's trim, linearization and modes (13 states),
//! the Earth models and the rotating-Earth equations (`earth`, `earth::eom`, the NESC outputs),
//! and the error texts (`Display`) of `ModelError`, `SignalError`, `BlockError`, `FrameError` and
//! `EarthError`.
//! Not covered: `TrimError`'s text, which formats floats (`{:.3e}`, `{:.5}`): core's float
//! formatting (`core::num::flt2dec`) has panic paths of its own that no caller can remove.
//!
//! Run in QEMU it goes through every call once, prints the f32 cruise trim's elevator (integers
//! only: core's float formatting carries panic paths) and `prove_core: ok`.
#![no_std]
#![no_main]

use core::fmt::Write;
use core::hint::black_box as bb;
use cortex_m_rt::entry;
use cortex_m_semihosting::debug;
use dasmat_core::aero::{AeroInput, Aerodynamics, CoefficientAxes, ProgramAero};
use dasmat_core::aircraft::beaver::{beaver, beaver_lagged, cruise_request, fdc_cruise_trim, NU, NX};
use dasmat_core::airdata::{tas_from_cas, tas_from_eas, tas_from_mach, AirData};
use dasmat_core::atmosphere::{sutherland_viscosity, Atmosphere, FdcAtmosphere, Isa1976, SelectableAtmosphere};
use dasmat_core::calc::{register_class, BreakpointSet, Extrapolate, Op, Program, TableDef, NONE};
use dasmat_core::control::{
    Block, Delay, FirstOrder, Gain, GainSchedule, LeadLag, Pid, RateLimit, Saturation, SecondOrder, StateSpace,
    TransferFunction,
};
use dasmat_core::fc::{plausible, sensor_frame, Autopilot, FcSession, Gains, PitchMode, Reply, RollMode};
use dasmat_core::frames::{
    airspeed_angles, body_velocity, datum_to_body_offset, dcm_body_to_airpath, dcm_body_to_stability, euler_rates,
    EulerAngles, Quaternion,
};
use dasmat_core::integrators::{euler_step, rk4_step, DormandPrince54, FixedStep};
use dasmat_core::link::{
    cobs_decode, cobs_encode, crc32c, crc32c_update, encode, parse, schema_hash, Command, Decoder, Header, Message,
    MAX_WIRE,
};
use dasmat_core::math::{dense, eigen, Complex, Mat3, Vec3};
use dasmat_core::model::ControlRole;
use dasmat_core::outputs::SignalId;
use dasmat_core::propulsion::{EngineMount, ProgramEngine, ProgramPropulsion, PropulsionInput};
use dasmat_core::random::Rng;
use dasmat_core::signals::{InputSignal, PiecewiseLinear, Signal, Sum, SweepKind};
use dasmat_core::trim::{Airspeed, FlightPath, RollAxis, TrimKind, Turn};
use dasmat_core::turbulence::{AirspeedMode, Dryden, Intensity, Severity, Turbulence};
use dasmat_core::wind::{body_wind, AnyWind, ConstantWind, Downburst, Profile, ProfileWind, WindField, WindInput};
use dasmat_core::Scalar;
use dasmat_firmware_example::uart;

/// Consumes a result.
#[inline(always)]
fn out<T>(v: T) {
    bb(v);
}

/// Registers of the hand-built programs: inputs 0 .. 29 (22 flight-condition inputs, the
/// Beaver's 6 controls, 1 engine state), constants 29 .., then computed values.
const INPUTS: u16 = 29;
const REGISTERS: usize = register_class(64);

static AERO_OPS: [Op; 17] = [
    Op::Locate(40, 1, 0),
    Op::Locate(42, 2, 1),
    Op::Locate(44, 12, 2),
    Op::Table(46, 0),
    Op::Table(47, 1),
    Op::Table(48, 2),
    Op::Dot(49, 0, 2),
    Op::Mul(50, 48, 31),
    Op::Add(51, 47, 50),
    Op::Neg(52, 46),
    Op::Sin(53, 2),
    Op::Mul(54, 53, 32),
    Op::Pow(55, 1, 33),
    Op::Gt(56, 1, 34),
    Op::Select(57, 56, 55, 49),
    Op::MulAdd(58, 3, 32, 54),
    Op::DotK(59, 0, 3, 1),
];
static AERO_CONSTANTS: [f32; 6] = [-0.6, -12.0, -0.1, 2.0, 0.0, 0.05];
static NUMBERS: [f32; 28] = [
    // breakpoints: α (3), β (2), H (2)
    -0.5, 0.0, 0.5, -0.3, 0.3, 0.0, 5000.0, //
    // table 0: 3 values over α
    -1.0, 0.2, 1.4, //
    // table 1: 3 × 2 over α, β
    -0.05, -0.04, -0.03, -0.03, -0.06, -0.05, //
    // table 2: 3 × 2 × 2 over α, β, H
    0.1, 0.09, 0.2, 0.19, 0.3, 0.29, 0.31, 0.3, 0.4, 0.38, 0.5, 0.49,
];
static BREAKPOINTS: [BreakpointSet; 3] = [
    BreakpointSet {
        offset: 0,
        len: 3,
        extrapolate: Extrapolate::Both,
    },
    BreakpointSet {
        offset: 3,
        len: 2,
        extrapolate: Extrapolate::Neither,
    },
    BreakpointSet {
        offset: 5,
        len: 2,
        extrapolate: Extrapolate::Max,
    },
];
static TABLES: [TableDef; 3] = [
    TableDef {
        dims: 1,
        located: [40, 0, 0, 0, 0, 0],
        lengths: [3, 0, 0, 0, 0, 0],
        values: 7,
    },
    TableDef {
        dims: 2,
        located: [40, 42, 0, 0, 0, 0],
        lengths: [3, 2, 0, 0, 0, 0],
        values: 10,
    },
    TableDef {
        dims: 3,
        located: [40, 42, 44, 0, 0, 0],
        lengths: [3, 2, 2, 0, 0, 0],
        values: 16,
    },
];
static PAIRS: [(u16, u16); 2] = [(1, 30), (7, 29)];
static TERMS: [(u16, f32); 3] = [(0, 0.1), (1, -2.0), (2, 0.25)];

static PROP_OPS: [Op; 6] = [
    Op::Mul(40, 28, 29),
    Op::Div(41, 40, 0),
    Op::Sub(42, 27, 28),
    Op::Mul(43, 42, 30),
    Op::Sqrt(44, 11),
    Op::Mul(45, 40, 0),
];
static PROP_CONSTANTS: [f32; 2] = [120.0, 2.0];

fn aero_program() -> Program<'static, f32> {
    Program {
        ops: bb(&AERO_OPS[..]),
        inputs: INPUTS,
        constants: bb(&AERO_CONSTANTS[..]),
        first_constant: INPUTS,
        registers: 60,
        numbers: bb(&NUMBERS[..]),
        breakpoints: bb(&BREAKPOINTS[..]),
        tables: bb(&TABLES[..]),
        pairs: bb(&PAIRS[..]),
        terms: bb(&TERMS[..]),
        uses: bb(0xffff_ffff),
        native: None,
    }
}

fn prop_program() -> Program<'static, f32> {
    Program {
        ops: bb(&PROP_OPS[..]),
        inputs: INPUTS,
        constants: bb(&PROP_CONSTANTS[..]),
        first_constant: INPUTS,
        registers: 60,
        numbers: &[],
        breakpoints: &[],
        tables: &[],
        pairs: &[],
        terms: &[],
        uses: bb(0xffff_ffff),
        native: None,
    }
}

static ENGINES: [ProgramEngine<f32>; 1] = [ProgramEngine {
    mount: EngineMount {
        position: Vec3::new(1.0, 0.0, 0.0),
        toe: 0.0,
        tilt: 0.01,
        failure_input: Some(3),
    },
    thrust: 45,
    power: 41,
    fuel_flow: 44,
    running: 42,
}];

/// The Beaver's state, controls and so on, opaque to the optimiser.
fn point() -> ([f32; NX], [f32; NU]) {
    bb(fdc_cruise_trim::<f32>())
}

fn model_and_integrators() {
    let ac = bb(beaver::<f32>());
    let (x, u) = point();
    let w = bb(WindInput::<f32>::CALM);
    out(ac.derivatives(&x, &u, &w));
    if let Ok(e) = ac.evaluate(&x, &u, &w) {
        let o = ac.observe(&x, &e);
        out(o.get(bb(SignalId::V)));
        out(sensor_frame(&o));
    }
    out(ac.clamp_controls(&u));
    out(ac.state_name(bb(3)));
    out(ac.used_controls().len());
    out(ac.control_with_role(bb(ControlRole::Throttle)));
    let mut f = |_t: f32, x: &[f32; NX]| ac.derivatives(x, &u, &w);
    let h = bb(0.01f32);
    out(euler_step(&mut f, 0.0, &x, h));
    out(rk4_step(&mut f, 0.0, &x, h));
    out(bb(FixedStep::Rk4).step(&mut f, 0.0, &x, h));
    out(bb(FixedStep::Euler).evaluations_per_step());
    let dp = bb(DormandPrince54::<f32>::default());
    if let Ok(k1) = f(0.0, &x) {
        out(dp.attempt(&mut f, 0.0, &x, &k1, h));
    }
    out(dp.integrate(&mut f, 0.0, &x, bb(0.05), h, &mut |t, x| out((t, x[0]))));
    // The lagged Beaver: an engine state.
    let lag = bb(beaver_lagged::<f32>(0.2));
    let xl: [f32; 13] = bb(core::array::from_fn(|i| x.get(i).copied().unwrap_or(21.0)));
    out(lag.derivatives(&xl, &u, &w));
}

fn trim_and_linearize() {
    let ac = bb(beaver::<f32>());
    let mut req = bb(cruise_request::<f32>());
    out(ac.trim(&req));
    for kind in [
        TrimKind::Turn {
            turn: Turn::Rate(0.1),
            sideslip: None,
        },
        TrimKind::Turn {
            turn: Turn::Radius(500.0),
            sideslip: Some(0.01),
        },
        TrimKind::Turn {
            turn: Turn::Bank(0.3),
            sideslip: None,
        },
        TrimKind::PullUp { q: 0.05 },
        TrimKind::Roll {
            p: 0.1,
            axis: RollAxis::Stability,
        },
        TrimKind::Roll {
            p: 0.1,
            axis: RollAxis::Body,
        },
    ] {
        req.kind = bb(kind);
        out(ac.trim(&req));
    }
    req.kind = TrimKind::WingsLevel;
    for airspeed in [Airspeed::Eas(40.0), Airspeed::Cas(40.0), Airspeed::Mach(0.13)] {
        req.airspeed = bb(airspeed);
        req.flight_path = bb(FlightPath::Power(20.0));
        out(ac.trim(&req));
    }
    let (x, u) = point();
    if let Ok(lin) = ac.linearize(&x, &u, bb([SignalId::V, SignalId::Alpha])) {
        let tc = bb(ac.trim_controls.unwrap_or(dasmat_core::model::TrimControls {
            elevator: 0,
            aileron: 1,
            rudder: 2,
            power: None,
        }));
        out(lin.longitudinal(&tc));
        out(lin.lateral(&tc));
        out(lin.select(bb([0usize, 1, 7]), bb([0usize, 5])));
        // The modes, in f64 (the core's eigenvalue code is f64).
        let a: [[f64; NX]; NX] = core::array::from_fn(|i| core::array::from_fn(|j| lin.a[i][j] as f64));
        let a = bb(a);
        if let Ok(m) = dasmat_core::modes::analyse(&a) {
            out(m.len());
            out(m.is_empty());
            out(m
                .find(bb(dasmat_core::modes::ModeKind::ShortPeriod))
                .map(|m| m.kind.name()));
            for mode in m.iter() {
                out(mode.damping);
            }
        }
        if let Ok(ev) = eigen::eigenvalues(&a) {
            out(eigen::eigenvector(&a, ev[bb(0) % NX]));
        }
    }
    out(ac.linearize_with_step(&x, &u, &bb([0.0; 6]), [SignalId::Nz], bb(1e-3)));
    // With an engine state (13 states): trim, linearize and modes.
    let lag = bb(beaver_lagged::<f32>(0.2));
    if let Ok(t) = lag.trim(&bb(cruise_request::<f32>())) {
        if let Ok(lin) = lag.linearize(&t.x, &t.u, []) {
            let a: [[f64; 13]; 13] = core::array::from_fn(|i| core::array::from_fn(|j| lin.a[i][j] as f64));
            out(dasmat_core::modes::analyse(&bb(a)).map(|m| m.len()));
        }
    }
}

fn math() {
    let mut a: [[f32; 4]; 4] = bb([
        [4.0, 1.0, 0.0, 0.0],
        [1.0, 3.0, 1.0, 0.0],
        [0.0, 1.0, 2.0, 0.5],
        [0.0, 0.0, 0.5, 1.0],
    ]);
    let mut b: [f32; 4] = bb([1.0, 2.0, 3.0, 4.0]);
    out(dense::solve_in_place(&mut a, &mut b, bb(3)));
    out(dense::mat_mul(&a, &a));
    out(b);
    let m = bb(Mat3::<f32>::from_rows([
        [2.0, 0.1, 0.0],
        [0.1, 3.0, 0.2],
        [0.0, 0.2, 4.0],
    ]));
    let v = bb(Vec3::<f32>::new(1.0, 2.0, 3.0));
    out(m.inverse());
    out(m.determinant());
    out(m.transpose().mul_mat(&Mat3::identity()));
    out(m.mul_vec(v) + m.tmul_vec(v) - (m * v) * 2.0);
    out((
        v.cross(-v).dot(v),
        v.norm(),
        v.scale(2.0).to_array(),
        v.is_finite(),
        Vec3::<f32>::c(1.0, 2.0, 3.0),
    ));
    let mut w = v;
    w += v;
    out(w);
    let c = bb(Complex::new(1.0, -2.0));
    let d = bb(Complex::new(0.5, 3.0));
    out((
        c.abs(),
        c.norm_sqr(),
        c.conj(),
        c.scale(2.0),
        c + d,
        c - d,
        -c,
        c * d,
        c / d,
    ));
    out(dasmat_core::all_finite(&bb([1.0f32, 2.0])));
    let s = bb(0.3f32);
    out((
        s.sq(),
        s.min(0.1),
        s.max(0.2),
        s.clamp_to(0.0, 0.2),
        s.signum0(),
        s.to_f64(),
    ));
}

fn atmosphere_airdata_frames() {
    let h = bb(1828.8f32);
    let isa = bb(Isa1976::new());
    let fdc = bb(FdcAtmosphere);
    out(Isa1976::geopotential(h));
    out(Atmosphere::<f32>::altitude_range(&isa));
    out(Atmosphere::<f32>::altitude_range(&fdc));
    out(sutherland_viscosity(bb(288.15f32)));
    for atm in [SelectableAtmosphere::isa(), SelectableAtmosphere::fdc()] {
        let atm = bb(atm);
        out(atm.name());
        out(Atmosphere::<f32>::altitude_range(&atm));
        if let Ok(st) = atm.at(h) {
            let v = bb(45.0f32);
            out(AirData::new(v, &st));
            out(tas_from_eas(v, &st));
            out(tas_from_cas(v, &st));
            out(tas_from_mach(bb(0.13), &st));
        }
    }
    out(isa.at(h));
    out(fdc.at(h));
    let e = bb(EulerAngles::new(0.1f32, 0.2, -0.3));
    let t = e.trig();
    let c = e.dcm_earth_to_body();
    out(EulerAngles::from_dcm(&c));
    out(t.dcm_earth_to_body());
    out(euler_rates(&t, 0.1, 0.2, 0.3));
    out(Quaternion::from_euler(&e).dcm_earth_to_body());
    let (al, be) = bb((0.1f32, 0.02f32));
    out(dcm_body_to_stability(al));
    out(dcm_body_to_airpath(al, be));
    let vb = body_velocity(bb(45.0f32), al, be);
    out(airspeed_angles(vb));
    out(datum_to_body_offset(vb, Vec3::ZERO));
}

fn wind_turbulence_random() {
    let pos = bb(Vec3::<f32>::new(100.0, 50.0, 300.0));
    let t = bb(1.0f32);
    let cw = bb(ConstantWind::from_direction(8.0f32, 4.7));
    out(cw.velocity());
    let profiles = [
        Profile::FdcBoundaryLayer,
        Profile::Logarithmic {
            v_ref: 8.0,
            h_ref: 10.0,
            z0: 0.03,
        },
        Profile::Power {
            v_ref: 8.0,
            h_ref: 10.0,
            exponent: 0.14,
        },
    ];
    for p in profiles {
        let p = bb(p);
        out(p.speed(bb(30.0f32)));
        let pw = ProfileWind {
            profile: p,
            from_direction: 1.0,
            ground_altitude: 0.0,
        };
        out(AnyWind::Profile(pw).sample(pos, t));
    }
    let db = bb(Downburst::with_max_outflow(0.0f32, 0.0, 0.0, 1000.0, 100.0, 0.2, 20.0));
    out(db.flow(bb(500.0), bb(200.0)));
    for wf in [AnyWind::Zero, AnyWind::Constant(cw), AnyWind::Downburst(db, cw)] {
        let s = bb(wf).sample(pos, t);
        let c = bb(Mat3::identity());
        out(body_wind(
            &s,
            &c,
            bb(Vec3::new(0.1, 0.0, 0.0)),
            bb(Vec3::new(45.0, 0.0, 2.0)),
        ));
    }
    let mut rng = Rng::new(bb(42));
    out(Rng::stream(bb(1), bb(2)).next_u64());
    out((
        rng.uniform(),
        rng.uniform_in(-1.0, 1.0),
        rng.normal(),
        rng.normal_s::<f32>(),
    ));
    for intensity in [Intensity::Severity(Severity::Moderate), Intensity::Wind20(bb(15.0))] {
        let mut d = Dryden::new(bb(14.63), bb(0.01), AirspeedMode::Actual, intensity, 0.0);
        out(d.parameters(bb(300.0)));
        for _ in 0..3 {
            Turbulence::<f32>::advance(&mut d, 0.01, bb(45.0), bb(300.0), &mut rng);
        }
        out(Turbulence::<f32>::gusts(&d));
        out(d.gusts_now());
    }
    let mut d = Dryden::new(
        bb(14.63),
        bb(0.01),
        AirspeedMode::Fixed(45.0),
        Intensity::Severity(Severity::Severe),
        0.0,
    );
    Turbulence::<f64>::advance(&mut d, 0.01, bb(45.0), bb(300.0), &mut rng);
    out(Turbulence::<f64>::gusts(&d));
    let track = bb(dasmat_core::turbulence::GustTrack {
        from: (Vec3::ZERO, Vec3::ZERO),
        to: (Vec3::new(1.0, 0.0, 0.0), Vec3::ZERO),
        dt: 0.01,
    });
    out(track.at(bb(0.5)));
}

fn signals_and_control() {
    let t = bb(2.0f32);
    let basics = [
        Signal::Constant { value: 1.0 },
        Signal::Step {
            t0: 1.0,
            amplitude: 0.1,
        },
        Signal::Block {
            t0: 1.0,
            width: 2.0,
            amplitude: 0.1,
        },
        Signal::Doublet {
            t0: 1.0,
            width: 2.0,
            amplitude: 0.1,
        },
        Signal::Multistep3211 {
            t0: 1.0,
            unit: 0.5,
            amplitude: 0.1,
        },
        Signal::Ramp {
            t0: 1.0,
            t1: 3.0,
            amplitude: 0.1,
        },
        Signal::Sine {
            t0: 1.0,
            duration: 3.0,
            amplitude: 0.1,
            frequency: 1.0,
            phase: 0.0,
        },
        Signal::Sweep {
            t0: 1.0,
            duration: 3.0,
            amplitude: 0.1,
            f0: 0.1,
            f1: 2.0,
            kind: SweepKind::Logarithmic,
        },
    ];
    let mut sum = Sum::<f32, 12, 8>::new();
    for s in basics {
        let s = bb(s);
        out((s.validate(), s.value(t), s.frequency(t)));
        out(sum.push(s));
    }
    if let Ok(pl) = PiecewiseLinear::<f32, 8>::from_points(&bb([(0.0, 0.0), (1.0, 1.0), (3.0, -1.0)])) {
        out((pl.value(t), pl.len(), pl.is_empty(), pl.capacity()));
        out(sum.push_term(dasmat_core::signals::Term::Table(pl)));
    }
    let mut pl = PiecewiseLinear::<f32, 4>::new();
    out(pl.push(bb(0.0), bb(1.0)));
    out(pl.value(t));
    out((sum.value(t), sum.len(), sum.is_empty()));

    let u = bb(0.5f32);
    let dt = bb(0.01f32);
    fn run<B: Block<f32>>(b: Result<B, dasmat_core::control::BlockError>, u: f32) {
        if let Ok(mut b) = b {
            b.reset(u);
            out(b.step(u));
            out(b.step(-u));
        }
    }
    run(Ok(Gain { k: bb(2.0f32) }), u);
    run(Saturation::new(bb(-1.0f32), 1.0), u);
    run(RateLimit::new(bb(1.0f32), dt), u);
    run(Delay::<f32, 8>::new(bb(3)), u);
    run(
        Pid::new(bb(1.0f32), 0.1, 0.01, 0.05, dt).and_then(|p| p.with_limits(-1.0, 1.0)),
        u,
    );
    if let Ok(p) = Pid::new(bb(1.0f32), 0.1, 0.01, 0.05, dt) {
        out(p.integral());
    }
    if let Ok(tf) = TransferFunction::<f32, 3>::new(&bb([1.0, 2.0]), &bb([1.0, 3.0, 2.0]), dt) {
        out(tf.coefficients().0.len());
        out(tf.dc_gain());
        run(Ok(tf), u);
    }
    run(LeadLag::new(bb(1.0f32), 0.5, 0.1, dt), u);
    run(
        FirstOrder::new(bb(0.2f32), dt)
            .and_then(|f| f.with_limits(-1.0, 1.0))
            .and_then(|f| f.with_rate_limit(2.0)),
        u,
    );
    run(
        SecondOrder::new(bb(5.0f32), 0.7, dt)
            .and_then(|f| f.with_limits(-1.0, 1.0))
            .and_then(|f| f.with_rate_limit(2.0)),
        u,
    );
    run(
        StateSpace::<f32, 2>::new(bb([[0.0, 1.0], [-4.0, -1.0]]), bb([0.0, 1.0]), bb([1.0, 0.0]), 0.0, dt),
        u,
    );
    if let Ok(mut gs) = GainSchedule::new(bb([0.0f32, 10.0, 20.0]), bb([1.0, 2.0, 4.0])) {
        gs.schedule(bb(15.0));
        out(gs.gain());
        run(Ok(gs), u);
    }
}

fn link_and_fc() -> u32 {
    let data = bb([0u8, 1, 2, 0, 3, 4, 0, 0, 5]);
    let mut enc = [0u8; 16];
    let mut dec = [0u8; 16];
    if let Ok(n) = cobs_encode(&data, &mut enc) {
        out(cobs_decode(enc.get(..n).unwrap_or(&[]), &mut dec));
    }
    out(crc32c_update(crc32c(&data), &data));
    out(schema_hash());

    let ac = bb(beaver::<f32>());
    let (x, u) = point();
    let sensors = match ac.evaluate(&x, &u, &WindInput::CALM) {
        Ok(e) => sensor_frame(&ac.observe(&x, &e)),
        Err(_) => Default::default(),
    };
    let sensors = bb(sensors);
    out(plausible(&sensors));
    if let Some(mut ap) = Autopilot::new(bb(0.01), &u, bb(0.144), bb(Gains::default())) {
        out(ap.set_pitch_mode(bb(PitchMode::AltitudeHold)));
        out(ap.set_roll_mode(bb(RollMode::HeadingHold)));
        out(ap.step(&sensors, bb(1)));
        ap.arm_ils(bb(dasmat_core::fc::IlsChart {
            course: 0.3,
            half_width: 0.05,
            dme_to_loc: 2000.0,
            glide_path: 0.0524,
            threshold_elevation: 10.0,
            decision_height: 61.0,
            dme_to_gs: 300.0,
        }));
        out(ap.step(&sensors, bb(2)));
        ap.arm_vor(bb(dasmat_core::fc::VorChart {
            course: 1.0,
            declination: 0.02,
        }));
        out(ap.step(&sensors, bb(3)));
        out(ap.modes().pack());
    }
    out(dasmat_core::fc::pitch_mode_ok(bb(PitchMode::AltitudeHold)));
    out(dasmat_core::fc::roll_mode_ok(bb(RollMode::HeadingHold)));

    // The session, fed with frames through the decoder.
    let mut fc = FcSession::new(bb(7), bb(0.01), Gains::default());
    let mut host = Decoder::new();
    let mut feeder = Decoder::new();
    let mut fc2 = FcSession::new(bb(8), bb(0.01), Gains::default());
    let mut reply2 = [0u8; MAX_WIRE];
    let mut wire = [0u8; MAX_WIRE];
    let mut reply = [0u8; MAX_WIRE];
    let msgs = [
        Message::Command(Command {
            kind: dasmat_core::fc::session::command::TRIM,
            value: 0.144,
            count: NU as u8,
            values: core::array::from_fn(|i| u.get(i).copied().unwrap_or(0.0)),
        }),
        Message::Sensor(sensors),
        Message::Command(Command {
            kind: bb(dasmat_core::fc::session::command::ALTITUDE_SELECT),
            value: 1900.0,
            ..Default::default()
        }),
        Message::Sensor(sensors),
        Message::Command(Command {
            kind: bb(dasmat_core::fc::session::command::APPROACH),
            value: 0.3,
            count: 6,
            values: [0.05, 2000.0, 0.0524, 10.0, 61.0, 300.0, 0.0, 0.0],
        }),
        Message::Sensor(sensors),
        Message::Command(Command {
            kind: bb(dasmat_core::fc::session::command::VOR_NAV),
            value: 1.0,
            count: 1,
            values: [0.02, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        }),
        Message::Status(Default::default()),
    ];
    for (k, m) in msgs.iter().enumerate() {
        let m = bb(*m);
        out(m.kind());
        let hdr = Header {
            session: 1,
            seq: k as u32,
            step: k as u64,
            time: 0.01 * k as f64,
        };
        if let Ok(n) = encode(&hdr, &m, &mut wire) {
            let bytes = bb(wire.get(..n).unwrap_or(&[]));
            out(parse(bytes.get(..n.saturating_sub(1)).unwrap_or(&[])));
            feeder.feed(bytes, |h, m| {
                if let Reply::Send(r) | Reply::SendAndStop(r) = fc2.on_message(&h, &m, &mut reply2) {
                    out(r);
                }
            });
            for &b in bytes {
                if let Some(Ok((h, m))) = host.push(b) {
                    match fc.on_message(&h, &m, &mut reply) {
                        Reply::Send(r) | Reply::SendAndStop(r) => out(reply.get(..r).map(|s| s.len())),
                        Reply::None => {}
                    }
                }
            }
        }
    }
    out(host.end_unit());
    host.count_oversize_unit();
    fc.answered
}

fn calc_programs() {
    let aero = aero_program();
    out(aero.validate::<REGISTERS>());
    out(prop_program().validate::<REGISTERS>());
    out(aero.reads(bb(3)));
    let mut regs = bb([0.3f32; 64]);
    out(aero.run(&mut regs));
    out(Program::read(&regs, bb(58)));
    out(aero.with_registers::<REGISTERS, _>(
        |r| r.iter_mut().for_each(|v| *v = 0.1),
        |r, o| (Program::read(r, 51), o),
    ));
    for op in AERO_OPS.iter() {
        out(bb(*op).operands().1.iter().count());
    }
    out(Program::<f32>::empty(bb(3)).run(&mut regs));
    out(BREAKPOINTS[bb(0) % 3].locate(&NUMBERS, bb(0.2f32)));
    out(TABLES[bb(2) % 3].interpolate(&NUMBERS, &regs));

    // Both through an aircraft: the Beaver's geometry, mass and controls, the programs' forces.
    let b = beaver::<f32>();
    let outputs18: [u16; 18] = core::array::from_fn(|i| match i {
        0 => 51,
        1 => 54,
        2 => 52,
        3 => 58,
        4 => 57,
        5 => 53,
        _ => NONE,
    });
    let pa = ProgramAero::<'static, f32, REGISTERS> {
        program: aero,
        outputs: bb(outputs18),
        axes: bb(CoefficientAxes::Body),
        reference_point: Vec3::ZERO,
        span: b.geometry.span,
        chord: b.geometry.chord,
    };
    let pp = ProgramPropulsion::<'static, f32, 1, REGISTERS> {
        program: prop_program(),
        engines: bb(&ENGINES[..]),
        force: bb([NONE, NONE, 44]),
        moment: bb([NONE; 3]),
        reference_point: Vec3::ZERO,
        coefficients: bb([NONE; 6]),
        thrust_coefficient: bb(41),
        power: bb(NONE),
        state_derivatives: bb([43]),
        first_state: bb(28),
        // The one state is a fuel tank: the trim below holds it.
        fuel: bb(Some(dasmat_core::propulsion::FuelTank {
            capacity: 100.0,
            initial: 50.0,
        })),
    };
    let input = bb(AeroInput::<f32>::default());
    out(Aerodynamics::<f32, NU>::coefficients(&pa, &input, &bb([0.0; NU])));
    let pin = bb(PropulsionInput::<f32>::default());
    let mut dx = [0.0f32; 1];
    out(dasmat_core::propulsion::Propulsion::<f32, NU>::evaluate(
        &pp,
        &pin,
        &bb([0.0; NU]),
        &bb([1.0]),
        &mut dx,
    ));
    out(dx);
    let ac = bb(dasmat_core::model::Aircraft {
        name: "program",
        geometry: b.geometry,
        atmosphere: SelectableAtmosphere::isa(),
        aerodynamics: pa,
        propulsion: pp,
        mass: b.mass,
        controls: b.controls,
        engine_states: &[("engine", "-")],
        envelope: b.envelope,
        rate_term_coupling: b.rate_term_coupling,
        min_airspeed: b.min_airspeed,
        trim_controls: b.trim_controls,
        sensors: b.sensors,
        nav: b.nav,
    });
    let (x12, u) = point();
    let x: [f32; 13] = bb(core::array::from_fn(|i| x12.get(i).copied().unwrap_or(20.0)));
    let w = bb(WindInput::CALM);
    out(ac.derivatives(&x, &u, &w));
    if let Ok(e) = ac.evaluate(&x, &u, &w) {
        out(ac.observe(&x, &e).get(bb(SignalId::Alpha)));
    }
    out(rk4_step(
        &mut |_t, x: &[f32; 13]| ac.derivatives(x, &u, &w),
        0.0,
        &x,
        bb(0.01),
    ));
    // A trim with the fuel state held (at a given fuel, checked against the tank).
    let mut req = dasmat_core::trim::TrimRequest::level(bb(40.0f32), bb(1000.0), 0.0, u);
    req.fuel = bb(Some(60.0));
    out(ac.trim(&bb(req)).is_ok());
}

fn aero_propulsion_mass_library() {
    use dasmat_core::aero::{AeroVar, Monomial, NoAerodynamics, PolynomialAero, SumAero, Table1, TableAero, TableTerm};
    use dasmat_core::aircraft::beaver::BeaverPowerplant;
    use dasmat_core::mass::{ConstantMass, MassModel, MassProperties};
    use dasmat_core::propulsion::{
        EngineSet, FeedThroughThrust, FirstOrderThrust, NoPropulsion, Propulsion, StaticThrust,
    };
    let x = bb(AeroInput::<f32> {
        v: 45.0,
        alpha: 0.1,
        qdyn: 1100.0,
        ..Default::default()
    });
    let u = bb([0.01f32, 0.0, 0.0, 0.0, 1800.0, 20.0]);
    let vars = [
        AeroVar::Alpha,
        AeroVar::Input(bb(4)),
        AeroVar::QHat,
        AeroVar::AlphaGustAsym,
    ];
    for v in vars {
        out(bb(v).value(&x, &u));
    }
    let mono = bb(Monomial::pow(AeroVar::Alpha, 2).times(AeroVar::Input(bb(9)), 1));
    out(mono.value(&x, &u));
    out(Monomial::var(bb(AeroVar::Beta)).value(&x, &u));
    let rows = bb([
        (Monomial::ONE, [0.1, 0.0, -0.3, 0.0, 0.05, 0.0]),
        (Monomial::var(AeroVar::Alpha), [0.2, 0.0, -5.0, 0.0, -0.7, 0.0]),
    ]);
    let poly = PolynomialAero::<f32, 2>::from_table(CoefficientAxes::Body, Vec3::ZERO, &rows, [0.0; 6], [0.0; 6]);
    out(Aerodynamics::<f32, NU>::coefficients(&poly, &x, &u));
    if let Ok(t1) = Table1::new(bb([-0.2f32, 0.0, 0.3]), bb([-1.0, 0.1, 1.5])) {
        out(t1.eval(bb(0.1)));
        let terms = [TableTerm {
            index: AeroVar::Alpha,
            factor: Monomial::ONE,
            coefficient: bb(2),
            table: t1,
        }];
        let ta = TableAero {
            axes: CoefficientAxes::Stability,
            reference_point: Vec3::ZERO,
            terms: bb(terms),
            alpha_dot: Default::default(),
            beta_dot: Default::default(),
        };
        out(Aerodynamics::<f32, NU>::coefficients(&ta, &x, &u));
        if let Some(sum) = SumAero::new::<f32, NU>(poly, NoAerodynamics) {
            out(Aerodynamics::<f32, NU>::coefficients(&sum, &x, &u));
            out(Aerodynamics::<f32, NU>::reference_point(&sum));
        }
        out(SumAero::new::<f32, NU>(ta, poly).map(|s| Aerodynamics::<f32, NU>::axes(&s)));
    }
    let c6 = bb(dasmat_core::aero::Coeffs6::<f32>::c([0.1, 0.2, 0.3, 0.4, 0.5, 0.6]));
    let mut c7 = c6 + c6 * 2.0;
    c7.add_scaled(bb(0.5), &c6);
    out((c7.to_array(), c7.force(), c7.moment(), c7.is_finite()));

    let pin = bb(PropulsionInput::<f32> {
        v: 45.0,
        qdyn: 1100.0,
        ..Default::default()
    });
    let mount = bb(EngineMount {
        position: Vec3::new(1.0, 2.0, 0.0),
        toe: 0.01,
        tilt: 0.02,
        failure_input: Some(3),
    });
    out((mount.direction(), mount.failed(&u)));
    let steady = StaticThrust {
        throttle_input: bb(3),
        max_thrust: 5000.0,
        density_exponent: 0.7,
    };
    let mut dx = [0.0f32; 2];
    let two = bb([mount, mount]);
    out(EngineSet {
        mounts: two,
        model: steady,
    }
    .evaluate(&pin, &u, &[], &mut []));
    let lagged = EngineSet {
        mounts: two,
        model: FirstOrderThrust {
            steady,
            time_constant: 0.5,
        },
    };
    out(lagged.evaluate(&pin, &u, &bb([100.0, 200.0]), &mut dx));
    out(dx);
    let fed = EngineSet {
        mounts: two,
        model: FeedThroughThrust { thrust_input: bb(4) },
    };
    out(fed.evaluate(&pin, &u, &[], &mut []));
    out(Propulsion::<f32, NU>::evaluate(&NoPropulsion, &pin, &u, &[], &mut []));
    out(Propulsion::<f32, NU>::evaluate(
        &BeaverPowerplant,
        &pin,
        &u,
        &[],
        &mut [],
    ));
    let (n, pz, rho) = bb((1800.0f32, 20.0f32, 1.0f32));
    let pw = BeaverPowerplant::power_kw(n, pz, rho);
    out((
        pw,
        BeaverPowerplant::dpt(pw, rho, 45.0),
        BeaverPowerplant::output(&pin, n, pz),
    ));
    let mp = MassProperties::new(bb(2288.0f32), Vec3::ZERO, 5368.0, 6928.0, 11158.0, 0.0, 117.0, 0.0);
    if let Ok(mp) = mp {
        out(ConstantMass(mp).properties(&[], &[]).unwrap_or_default());
    }
    // A mass computed from the controls (here a program of nothing: no rigid body, an error).
    let pm = dasmat_core::mass::ProgramMass::<'static, f32, 64> {
        program: Program::empty(bb(24)),
        outputs: [bb(NONE); 10],
        constant: None,
        first_state: bb(26),
    };
    out(pm.properties(&[bb(1.0f32), 2.0], &[bb(50.0f32)]).is_ok());
    out(dasmat_core::model::Envelope::<f32>::unlimited());
    out(bb(ControlRole::Flaps).name());
    out(dasmat_core::model::Evaluation::<f32, NX>::omega(&point().0));
    out(bb(WindInput::<f32>::CALM).is_finite());
    out(WindField::<f32>::sample(&dasmat_core::wind::ZeroWind, Vec3::ZERO, 0.0));
    out(Isa1976::default());
    // The signal catalogue.
    if let Some(info) = dasmat_core::outputs::find(bb("alpha")) {
        out(info.group.name());
        out(info.id.info().unit);
    }
    out(dasmat_core::fc::session::command::name(bb(3)));
}

/// The core's error texts (`Display`), written to the UART (all but `TrimError`'s, which formats
/// floats: see the module docs).
fn error_texts(uart: &mut impl Write) {
    use dasmat_core::control::BlockError;
    use dasmat_core::link::FrameError;
    use dasmat_core::model::ModelError;
    use dasmat_core::signals::SignalError;
    let _ = writeln!(uart, "{}", bb(ModelError::NonFiniteState(bb(3))));
    let _ = writeln!(uart, "{}", bb(SignalError::NotIncreasing(bb(2))));
    let _ = writeln!(uart, "{}", bb(BlockError::TooLong));
    let _ = writeln!(uart, "{}", bb(FrameError::Crc));
    let _ = writeln!(uart, "{}", bb(dasmat_core::earth::EarthError::NonFiniteState(bb(3))));
    let _ = writeln!(uart, "{}", bb(dasmat_core::earth::EarthError::OutsideAtmosphere));
}

/// Radio navigation and the approach coupler (APILOT2, APILOT3).
fn navigation() {
    use dasmat_core::fc::{Coupler, CouplerGains, IlsChart, ModeWord, VorChart};
    use dasmat_core::math::Vec3;
    use dasmat_core::nav::{self, Bends, Dme, NavAids, Runway, Vor};
    let p = bb(Vec3::new(-5000.0f32, 100.0, 300.0));
    let rw = Runway::new(bb(Vec3::new(0.0f32, 0.0, 10.0)), bb(0.3), bb(0.0524), bb(1600.0));
    out(rw);
    let bends = Bends::seeded(bb(3), bb(0.03f32), bb(0.03));
    out(bends.loc_at(bb(1000.0)));
    if let Ok(rw) = rw {
        out(nav::ils(&rw, p, &bends));
        out(rw.with_antennas(bb(Vec3::new(1900.0, 0.0, 10.0)), bb(Vec3::new(300.0, 120.0, 10.0))));
        out(rw.standard_half_width());
    }
    out(nav::ils::localizer_ddm(bb(0.01f32), bb(0.05)));
    out(nav::ils::glideslope_ddm(bb(0.01f32), bb(0.05)));
    out(Runway::<f32>::historical());
    if let Ok(v) = Vor::new(bb(Vec3::new(0.0f32, 0.0, 0.0)), bb(0.03), bb(1.0e5)) {
        out(nav::vor(&v, p, bb(1.0)));
        out(nav::vor::radial(&v, p));
    }
    out(nav::vor::course_deviation(bb(1.0f32), bb(4.0)));
    out(nav::vor::ToFrom::To.value::<f32>());
    if let Ok(d) = Dme::new(bb(Vec3::new(0.0f32, 0.0, 0.0)), bb(1.0e5)) {
        out(nav::dme(&d, p));
    }
    out(nav::stations::radio_horizon(bb(100.0f32), bb(5.0)));
    let mut noise = nav::ReceiverNoise::new(bb(9), bb(0.002), bb(0.004));
    let mut sample = bb(dasmat_core::link::NavSample::default());
    noise.apply(&mut sample);
    out(sample);
    let aids = bb(NavAids::<f32>::default());
    out(aids.receive(p));
    out(NavAids::<f32>::empty().runway().is_some());
    out(aids.vor().is_some() || aids.dme().is_some());
    let mut c = Coupler::new(bb(0.02), bb(CouplerGains::default()));
    let v = bb([0.05f32, 2000.0, 0.0524, 10.0, 61.0, 300.0]);
    if let Some(chart) = IlsChart::from_command(bb(0.3), &v) {
        out(chart.values());
        c.arm_ils(chart);
    }
    let s = bb(dasmat_core::link::SensorFrame::default());
    out(c.step(&s, bb(0.1), bb(0.35), bb(0.17)));
    if let Some(chart) = VorChart::from_command(bb(1.0), &v) {
        c.arm_vor(chart);
    }
    out(c.step(&s, bb(0.1), bb(0.35), bb(0.17)));
    c.cancel_lateral();
    c.cancel_vertical();
    out(ModeWord::unpack(bb(0x355)).map(|m| m.pack()));
    out(dasmat_core::fc::Lateral::from_code(bb(4)).map(|l| l.name()));
    out(dasmat_core::fc::Vertical::from_code(bb(4)).map(|l| l.name()));
}

/// The Earth models and the rotating-Earth equations (`dasmat_core::earth`), in f32, with the
/// NESC outputs and the error texts.
fn earth_models() {
    use dasmat_core::earth::eom::{
        rates_wrt_inertial, FlightCondition, InertialState, Loads, RotatingEarthEom, StillAir, VehicleLoads, WindNed,
        WindProfile, STATES,
    };
    use dasmat_core::earth::{
        dcm_ecef_to_ned, ecef_to_geodetic, euler_wrt_ned, geodetic_to_ecef, gravitation_j2, gravitation_point,
        normalized, quaternion_from_dcm, quaternion_rate, EarthError, EarthModel, Geodetic, Gravitation,
    };
    use dasmat_core::mass::MassProperties;
    use dasmat_core::outputs::nesc::nesc_values;
    struct Drag;
    impl VehicleLoads<f32> for Drag {
        fn loads(&self, c: &FlightCondition<f32>) -> Loads<f32> {
            Loads::aerodynamic(
                c.air_velocity * (-c.dynamic_pressure * 0.02),
                c.rates_wrt_inertial * -0.01,
            )
        }
    }
    let g = bb(Geodetic {
        latitude: 0.6f32,
        longitude: -1.2,
        height: 3000.0,
    });
    let grav = bb(Gravitation::from_name(bb("j2")).unwrap_or_default());
    out(grav.name());
    let earth = bb(EarthModel::from_name(bb("wgs84"), grav).unwrap_or(EarthModel::WGS84));
    out((earth.name(), earth.is_flat(), earth.rotation_rate::<f32>()));
    let r = geodetic_to_ecef(&g);
    out(ecef_to_geodetic(&r));
    out((gravitation_j2(&r), gravitation_point(&r), earth.gravitation_at(&r)));
    out((earth.to_ecef(&g), earth.to_geodetic(&r)));
    let c_ne = dcm_ecef_to_ned(g.latitude, g.longitude);
    let e = bb(EulerAngles::new(0.3f32, 0.1, -0.2));
    let c_be = e.dcm_earth_to_body().mul_mat(&c_ne);
    let q = quaternion_from_dcm(&c_be);
    out((
        normalized(&q),
        quaternion_rate(&q, bb(Vec3::new(0.1, 0.2, 0.3)), 1.0),
        euler_wrt_ned(&c_be, &c_ne),
    ));
    out(rates_wrt_inertial(&earth, &c_be, Vec3::ZERO));
    out((
        earth.radii_of_curvature(g.latitude),
        earth.transport_rate(&g, Vec3::new(100.0, 50.0, 0.0)),
    ));
    let wind = bb(WindProfile::steady(Vec3::new(0.0f32, 5.0, 0.0)));
    out(wind.wind_ned(0.0, &g));
    out(WindNed::<f32>::wind_ned(&StillAir, 0.0, &g));
    let mass = MassProperties::new(bb(10.0f32), Vec3::ZERO, 1.0, 2.0, 2.5, 0.0, 0.1, 0.0);
    if let (Ok(mass), Ok(s)) = (
        mass,
        InertialState::from_geodetic(&earth, &g, bb(Vec3::new(100.0, 0.0, 0.0)), &e, Vec3::ZERO),
    ) {
        let eom = RotatingEarthEom { earth, mass };
        let isa = Isa1976::new();
        let x: [f32; STATES] = s.to_array();
        out(InertialState::from_array(&x));
        if let Ok(ev) = eom.evaluate(0.0, &x, &isa, &wind, &Drag) {
            out((ev.local_gravity(), ev.altitude_rate()));
            out(nesc_values(&ev));
        }
        let mut f = |t: f32, x: &[f32; STATES]| eom.derivatives(t, x, &isa, &wind, &Drag);
        out(rk4_step(&mut f, 0.0, &x, bb(0.01)));
    }
    out(bb(EarthError::ZeroQuaternion));
}

#[entry]
fn main() -> ! {
    let mut uart = uart::Uart::uart0();
    model_and_integrators();
    trim_and_linearize();
    math();
    atmosphere_airdata_frames();
    wind_turbulence_random();
    signals_and_control();
    let answered = link_and_fc();
    navigation();
    calc_programs();
    aero_propulsion_mass_library();
    earth_models();
    error_texts(&mut uart);
    // A few results as integers (core's float formatting carries panic paths): the f32 cruise
    // trim's elevator and iterations, and the frames the flight-computer session answered.
    match beaver::<f32>().trim(&bb(cruise_request::<f32>())) {
        Ok(t) => {
            let de = t.u.first().copied().unwrap_or(f32::NAN);
            let _ = writeln!(
                uart,
                "trim elevator {} urad, {} iterations",
                (de * 1e6) as i32,
                t.iterations
            );
        }
        Err(_) => {
            let _ = writeln!(uart, "trim failed");
        }
    }
    let _ = writeln!(uart, "session answered {answered}");
    let _ = writeln!(uart, "prove_core: ok");
    debug::exit(debug::EXIT_SUCCESS);
    loop {
        cortex_m::asm::wfi();
    }
}

//! The aircraft `twin` (light piston twin (hand-written example): lift table, two lagged engines with failure inputs and fuel flow, fuel as a state), compiled from `twin.toml` by `dasmat aircraft compile`: generated, do
//! not edit. Constant data only (no heap); `aircraft()` builds the core's generic model in f32.

#![allow(clippy::approx_constant, clippy::excessive_precision, clippy::unreadable_literal)]

use dasmat_core::aero::{CoefficientAxes, ProgramAero};
use dasmat_core::atmosphere::SelectableAtmosphere;
use dasmat_core::calc::{BreakpointSet, Extrapolate, Op, Program, TableDef};
use dasmat_core::mass::ProgramMass;
use dasmat_core::math::Vec3;
use dasmat_core::model::{
    Aircraft, ControlRole, ControlSpec, Envelope, Geometry, NavigationAids, RateTermCoupling, SensorLocations,
    TrimControls,
};
use dasmat_core::propulsion::{EngineMount, ProgramEngine, ProgramPropulsion};

/// Number of states (12 rigid-body + 3 engine states).
pub const NX: usize = 15;
/// Number of controls.
pub const NU: usize = 6;
/// Register-file capacity: the size class of the larger program (61 registers).
pub const REGISTERS: usize = dasmat_core::calc::register_class(61);
/// The aircraft's type.
pub type Model = Aircraft<
    f32,
    SelectableAtmosphere,
    ProgramAero<'static, f32, REGISTERS>,
    ProgramPropulsion<'static, f32, 3, REGISTERS>,
    ProgramMass<'static, f32, REGISTERS>,
    NX,
    NU,
>;

static AERO_OPS: [Op; 33] = [
    Op::Mul(31, 1, 44), Op::Locate(32, 31, 0), Op::Table(31, 0), Op::DotK(34, 0, 3, 0),
    Op::Mul(31, 43, 34), Op::Mul(35, 45, 2), Op::Dot(36, 0, 3), Op::Neg(31, 36),
    Op::Mul(35, 46, 2), Op::MulAdd(36, 47, 24, 35), Op::Neg(35, 34), Op::Mul(34, 48, 2),
    Op::Mul(37, 49, 6), Op::Sub(38, 34, 37), Op::MulAdd(34, 50, 8, 38), Op::Mul(37, 51, 23),
    Op::Sub(38, 34, 37), Op::MulAdd(34, 52, 24, 38), Op::Mul(37, 54, 1), Op::Sub(38, 53, 37),
    Op::Mul(37, 55, 7), Op::Sub(39, 38, 37), Op::Mul(37, 56, 22), Op::Sub(38, 39, 37),
    Op::Mul(37, 57, 2), Op::Mul(39, 58, 6), Op::Sub(40, 37, 39), Op::Mul(37, 51, 8),
    Op::Sub(39, 40, 37), Op::Mul(37, 59, 23), Op::Sub(40, 39, 37), Op::Mul(37, 60, 24),
    Op::Sub(39, 40, 37),
];
static AERO_CONSTANTS: [f32; 20] = [
    0.026f64 as f32, 1.0f64 as f32, 0.048f64 as f32, 57.29577951308232f64 as f32,
    0.15f64 as f32, -0.55f64 as f32, 0.16f64 as f32, -0.075f64 as f32,
    0.46f64 as f32, 0.12f64 as f32, 0.13f64 as f32, 0.012f64 as f32,
    0.03f64 as f32, 0.95f64 as f32, 13.0f64 as f32, 1.25f64 as f32,
    0.085f64 as f32, 0.05f64 as f32, 0.008f64 as f32, 0.075f64 as f32,
];
static AERO_NUMBERS: [f32; 18] = [
    -10.0f64 as f32, -5.0f64 as f32, 0.0f64 as f32, 5.0f64 as f32,
    10.0f64 as f32, 12.0f64 as f32, 14.0f64 as f32, 16.0f64 as f32,
    20.0f64 as f32, -0.55f64 as f32, -0.12f64 as f32, 0.3f64 as f32,
    0.72f64 as f32, 1.14f64 as f32, 1.28f64 as f32, 1.36f64 as f32,
    1.3f64 as f32, 1.05f64 as f32,
];
static AERO_BREAKPOINTS: [BreakpointSet; 1] = [
    BreakpointSet { offset: 0, len: 9, extrapolate: Extrapolate::Neither },
];
static AERO_TABLES: [TableDef; 1] = [
    TableDef { dims: 1, located: [32, 0, 0, 0, 0, 0], lengths: [9, 0, 0, 0, 0, 0], values: 9 },
];
static AERO_PAIRS: [(u16, u16); 3] = [
    (41, 42), (31, 34), (35, 2),
];
static AERO_TERMS: [(u16, f32); 3] = [
    (31, 1.0f64 as f32), (7, 6.0f64 as f32), (22, 0.35f64 as f32),
];
const AERO: Program<'static, f32> = Program {
    ops: &AERO_OPS,
    inputs: 31,
    constants: &AERO_CONSTANTS,
    first_constant: 41,
    registers: 61,
    numbers: &AERO_NUMBERS,
    breakpoints: &AERO_BREAKPOINTS,
    tables: &AERO_TABLES,
    pairs: &AERO_PAIRS,
    terms: &AERO_TERMS,
    uses: 0x1c001c6,
    native: None,
};

static PROP_OPS: [Op; 26] = [
    Op::Mul(31, 25, 45), Op::Div(32, 11, 46), Op::Pow(33, 32, 47), Op::Mul(32, 31, 33),
    Op::Ge(31, 26, 48), Op::Le(33, 30, 49), Op::Or(34, 31, 33), Op::Select(31, 34, 49, 32),
    Op::Sub(35, 31, 28), Op::Div(31, 35, 47), Op::Ge(35, 27, 48), Op::Or(36, 35, 33),
    Op::Select(33, 36, 49, 32), Op::Sub(32, 33, 29), Op::Div(33, 32, 47), Op::Locate(37, 25, 0),
    Op::Locate(39, 12, 1), Op::Table(32, 0), Op::Select(35, 34, 49, 32), Op::Select(41, 36, 49, 32),
    Op::Add(32, 35, 41), Op::Neg(42, 32), Op::Select(32, 34, 49, 28), Op::Not(43, 34),
    Op::Select(34, 36, 49, 29), Op::Not(44, 36),
];
static PROP_CONSTANTS: [f32; 5] = [
    3000.0f64 as f32, 1.225f64 as f32, 0.8f64 as f32, 0.5f64 as f32,
    0.0f64 as f32,
];
static PROP_NUMBERS: [f32; 29] = [
    0.0f64 as f32, 0.25f64 as f32, 0.5f64 as f32, 0.75f64 as f32,
    1.0f64 as f32, 0.0f64 as f32, 2500.0f64 as f32, 5000.0f64 as f32,
    7500.0f64 as f32, 0.0025f64 as f32, 0.0021f64 as f32, 0.0018f64 as f32,
    0.0015f64 as f32, 0.006f64 as f32, 0.0049f64 as f32, 0.0039f64 as f32,
    0.0031f64 as f32, 0.01f64 as f32, 0.008f64 as f32, 0.0063f64 as f32,
    0.0049f64 as f32, 0.0145f64 as f32, 0.0116f64 as f32, 0.009f64 as f32,
    0.007f64 as f32, 0.019f64 as f32, 0.0152f64 as f32, 0.0118f64 as f32,
    0.0091f64 as f32,
];
static PROP_BREAKPOINTS: [BreakpointSet; 2] = [
    BreakpointSet { offset: 0, len: 5, extrapolate: Extrapolate::Neither }, BreakpointSet { offset: 5, len: 4, extrapolate: Extrapolate::Neither },
];
static PROP_TABLES: [TableDef; 1] = [
    TableDef { dims: 2, located: [37, 39, 0, 0, 0, 0], lengths: [5, 4, 0, 0, 0, 0], values: 9 },
];
static PROP_PAIRS: [(u16, u16); 0] = [
];
static PROP_TERMS: [(u16, f32); 0] = [
];
const PROP: Program<'static, f32> = Program {
    ops: &PROP_OPS,
    inputs: 31,
    constants: &PROP_CONSTANTS,
    first_constant: 45,
    registers: 50,
    numbers: &PROP_NUMBERS,
    breakpoints: &PROP_BREAKPOINTS,
    tables: &PROP_TABLES,
    pairs: &PROP_PAIRS,
    terms: &PROP_TERMS,
    uses: 0x7e001800,
    native: None,
};

static MASS_OPS: [Op; 5] = [
    Op::Add(31, 37, 30), Op::Locate(32, 30, 0), Op::Table(34, 0), Op::MulAdd(35, 40, 30, 39),
    Op::MulAdd(36, 40, 30, 42),
];
static MASS_CONSTANTS: [f32; 7] = [
    1900.0f64 as f32, 0.0f64 as f32, 3350.0f64 as f32, 5.76f64 as f32,
    5500.0f64 as f32, 7850.0f64 as f32, 150.0f64 as f32,
];
static MASS_NUMBERS: [f32; 10] = [
    0.0f64 as f32, 100.0f64 as f32, 200.0f64 as f32, 300.0f64 as f32,
    400.0f64 as f32, 0.0f64 as f32, 0.012f64 as f32, 0.022f64 as f32,
    0.03f64 as f32, 0.036f64 as f32,
];
static MASS_BREAKPOINTS: [BreakpointSet; 1] = [
    BreakpointSet { offset: 0, len: 5, extrapolate: Extrapolate::Neither },
];
static MASS_TABLES: [TableDef; 1] = [
    TableDef { dims: 1, located: [32, 0, 0, 0, 0, 0], lengths: [5, 0, 0, 0, 0, 0], values: 5 },
];
static MASS_PAIRS: [(u16, u16); 0] = [
];
static MASS_TERMS: [(u16, f32); 0] = [
];
const MASS: Program<'static, f32> = Program {
    ops: &MASS_OPS,
    inputs: 31,
    constants: &MASS_CONSTANTS,
    first_constant: 37,
    registers: 44,
    numbers: &MASS_NUMBERS,
    breakpoints: &MASS_BREAKPOINTS,
    tables: &MASS_TABLES,
    pairs: &MASS_PAIRS,
    terms: &MASS_TERMS,
    uses: 0x40000000,
    native: None,
};

static ENGINES: [ProgramEngine<f32>; 2] = [
    ProgramEngine { mount: EngineMount { position: Vec3::new(0.0f64 as f32, -2.0f64 as f32, 0.0f64 as f32), toe: 0.0f64 as f32, tilt: 0.0f64 as f32, failure_input: None }, thrust: 32, power: 65535, fuel_flow: 35, running: 43 }, ProgramEngine { mount: EngineMount { position: Vec3::new(0.0f64 as f32, 2.0f64 as f32, 0.0f64 as f32), toe: 0.0f64 as f32, tilt: 0.0f64 as f32, failure_input: None }, thrust: 34, power: 65535, fuel_flow: 41, running: 44 },
];
static ENGINE_STATES: [(&str, &str); 3] = [("thrust_left", "N"), ("thrust_right", "N"), ("fuel_kg", "kg")];

/// `twin` as the core's generic model in f32.
pub fn aircraft() -> Model {
    Aircraft {
        name: "twin",
        geometry: Geometry { chord: 1.5f64 as f32, span: 11.6f64 as f32, area: 16.5f64 as f32 },
        atmosphere: SelectableAtmosphere::isa(),
        aerodynamics: ProgramAero {
            program: AERO,
            outputs: [31, 36, 35, 34, 38, 39, 65535, 65535, 65535, 65535, 65535, 65535, 65535, 65535, 65535, 65535, 65535, 65535],
            axes: CoefficientAxes::Stability,
            reference_point: Vec3::new(0.0f64 as f32, 0.0f64 as f32, 0.0f64 as f32),
            span: 11.6f64 as f32,
            chord: 1.5f64 as f32,
        },
        propulsion: ProgramPropulsion {
            program: PROP,
            engines: &ENGINES,
            force: [65535, 65535, 65535],
            moment: [65535, 65535, 65535],
            reference_point: Vec3::new(0.0f64 as f32, 0.0f64 as f32, 0.0f64 as f32),
            coefficients: [65535, 65535, 65535, 65535, 65535, 65535],
            thrust_coefficient: 65535,
            power: 65535,
            state_derivatives: [31, 33, 42],
            first_state: 28,
            fuel: Some(dasmat_core::propulsion::FuelTank { capacity: 400.0f64 as f32, initial: 200.0f64 as f32 }),
        },
        mass: ProgramMass { program: MASS, outputs: [31, 34, 38, 38, 35, 41, 36, 65535, 43, 65535], constant: None, first_state: 28 },
        controls: [
        ControlSpec {
            name: "elevator",
            unit: "rad",
            description: "elevator, positive trailing edge down",
            min: -0.4363323129985824f64 as f32,
            max: 0.3490658503988659f64 as f32,
            default: 0.0f64 as f32,
            role: ControlRole::Pitch,
        },
        ControlSpec {
            name: "aileron",
            unit: "rad",
            description: "ailerons, positive rolls left",
            min: -0.3490658503988659f64 as f32,
            max: 0.3490658503988659f64 as f32,
            default: 0.0f64 as f32,
            role: ControlRole::Roll,
        },
        ControlSpec {
            name: "rudder",
            unit: "rad",
            description: "rudder, positive yaws left",
            min: -0.4363323129985824f64 as f32,
            max: 0.4363323129985824f64 as f32,
            default: 0.0f64 as f32,
            role: ControlRole::Yaw,
        },
        ControlSpec {
            name: "throttle",
            unit: "-",
            description: "both throttles, 0 to 1",
            min: 0.0f64 as f32,
            max: 1.0f64 as f32,
            default: 0.5f64 as f32,
            role: ControlRole::Throttle,
        },
        ControlSpec {
            name: "fail_left",
            unit: "-",
            description: "left engine failed when ≥ 0.5",
            min: 0.0f64 as f32,
            max: 1.0f64 as f32,
            default: 0.0f64 as f32,
            role: ControlRole::Failure,
        },
        ControlSpec {
            name: "fail_right",
            unit: "-",
            description: "right engine failed when ≥ 0.5",
            min: 0.0f64 as f32,
            max: 1.0f64 as f32,
            default: 0.0f64 as f32,
            role: ControlRole::Failure,
        },
        ],
        engine_states: &ENGINE_STATES,
        envelope: Envelope {
            airspeed: (30.0f64 as f32, 95.0f64 as f32),
            alpha: (-0.10471975511965978f64 as f32, 0.3490658503988659f64 as f32),
            beta_max: 0.3490658503988659f64 as f32,
            altitude: (0.0f64 as f32, 7500.0f64 as f32),
        },
        rate_term_coupling: RateTermCoupling::Exact,
        min_airspeed: 5.0f64 as f32,
        trim_controls: Some(TrimControls { elevator: 0, aileron: 1, rudder: 2, power: Some(3) }),
        sensors: SensorLocations {
            accelerometer: Vec3::ZERO,
            alpha_vane: Vec3::ZERO,
            beta_vane: Vec3::ZERO,
            static_port: Vec3::ZERO,
        },
        nav: NavigationAids::default(),
    }
}

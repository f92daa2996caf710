//! The input registers every aircraft program sees: the flight condition the generic model
//! computes, then the controls, then the engine states.

/// A flight-condition input of an aircraft program, with its register index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u16)]
pub enum ModelInput {
    /// True airspeed V (m/s).
    V = 0,
    /// Angle of attack α (rad).
    Alpha,
    /// Sideslip angle β (rad).
    Beta,
    /// Air-relative roll rate p (rad/s).
    P,
    /// Air-relative pitch rate q (rad/s).
    Q,
    /// Air-relative yaw rate r (rad/s).
    R,
    /// p b/(2V) (-).
    PHat,
    /// q c̄/V (-).
    QHat,
    /// r b/(2V) (-).
    RHat,
    /// Mach number (-).
    Mach,
    /// Dynamic pressure q̄ (Pa).
    Qdyn,
    /// Air density ρ (kg/m³).
    Density,
    /// Altitude H (m).
    Altitude,
    /// Static pressure (Pa).
    Pressure,
    /// Static temperature (K).
    Temperature,
    /// Speed of sound (m/s).
    SpeedOfSound,
    /// The propulsion system's thrust coefficient (aerodynamics only; 0 for propulsion).
    ThrustCoefficient,
    /// ug/V (-).
    UGust,
    /// αg = wg/V (rad).
    AlphaGust,
    /// βg = vg/V (rad).
    BetaGust,
    /// ug,asym = rg b/(2V) (-).
    UGustAsym,
    /// αg,asym = pg b/(2V) (rad).
    AlphaGustAsym,
}

/// Number of flight-condition inputs; control `k` is register `CONDITION_INPUTS + k`, engine
/// state `j` register `CONDITION_INPUTS + M + j`.
pub const CONDITION_INPUTS: usize = 22;

/// The inputs with their names (as definition files write them) and units.
pub const MODEL_INPUTS: [(ModelInput, &str, &str); CONDITION_INPUTS] = [
    (ModelInput::V, "V", "m/s"),
    (ModelInput::Alpha, "alpha", "rad"),
    (ModelInput::Beta, "beta", "rad"),
    (ModelInput::P, "p", "rad/s"),
    (ModelInput::Q, "q", "rad/s"),
    (ModelInput::R, "r", "rad/s"),
    (ModelInput::PHat, "p_hat", "-"),
    (ModelInput::QHat, "q_hat", "-"),
    (ModelInput::RHat, "r_hat", "-"),
    (ModelInput::Mach, "mach", "-"),
    (ModelInput::Qdyn, "qdyn", "Pa"),
    (ModelInput::Density, "rho", "kg/m^3"),
    (ModelInput::Altitude, "altitude", "m"),
    (ModelInput::Pressure, "pressure", "Pa"),
    (ModelInput::Temperature, "temperature", "K"),
    (ModelInput::SpeedOfSound, "speed_of_sound", "m/s"),
    (ModelInput::ThrustCoefficient, "thrust_coefficient", "-"),
    (ModelInput::UGust, "u_gust", "-"),
    (ModelInput::AlphaGust, "alpha_gust", "rad"),
    (ModelInput::BetaGust, "beta_gust", "rad"),
    (ModelInput::UGustAsym, "u_gust_asym", "-"),
    (ModelInput::AlphaGustAsym, "alpha_gust_asym", "rad"),
];

/// Writes the flight-condition registers of a program's register file `r` (the inputs not
/// given are 0) and the controls `u` after them, in one fixed-size copy each: the file is at
/// least 64 registers (its smallest class), which holds the 22 conditions and up to 42
/// controls; of more, those that fit are written.
#[inline(always)]
pub fn write_conditions<S: crate::Scalar>(r: &mut [S], given: &[(ModelInput, S)], u: &[S]) {
    let mut head = [S::ZERO; CONDITION_INPUTS];
    for &(k, v) in given {
        if let Some(h) = head.get_mut(k as usize) {
            *h = v;
        }
    }
    if let Some(h) = r.first_chunk_mut::<CONDITION_INPUTS>() {
        *h = head;
    }
    if let Some(c) = r.get_mut(CONDITION_INPUTS..CONDITION_INPUTS + u.len()) {
        c.copy_from_slice(u);
    } else {
        for (d, &v) in r.iter_mut().skip(CONDITION_INPUTS).zip(u) {
            *d = v;
        }
    }
}

/// A register index meaning "none" (an output that is not defined reads as 0).
pub const NONE: u16 = u16::MAX;

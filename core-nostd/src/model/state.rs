//! The rigid-body state vector: indices, names and units.
//!
//! | index | symbol | unit | meaning |
//! |---|---|---|---|
//! | 0 | V | m/s | true airspeed (air-relative) |
//! | 1 | α | rad | angle of attack |
//! | 2 | β | rad | sideslip angle |
//! | 3 | p | rad/s | roll rate, body x |
//! | 4 | q | rad/s | pitch rate, body y |
//! | 5 | r | rad/s | yaw rate, body z |
//! | 6 | ψ | rad | yaw (heading) angle |
//! | 7 | θ | rad | pitch angle |
//! | 8 | φ | rad | roll angle |
//! | 9 | xe | m | position north |
//! | 10 | ye | m | position east |
//! | 11 | H | m | altitude, positive up |
//!
//! Engine states follow from index 12 on.

/// Number of rigid-body states.
pub const RIGID_BODY_STATES: usize = 12;

/// True airspeed V (m/s).
pub const V: usize = 0;
/// Angle of attack α (rad).
pub const ALPHA: usize = 1;
/// Sideslip angle β (rad).
pub const BETA: usize = 2;
/// Roll rate p (rad/s).
pub const P: usize = 3;
/// Pitch rate q (rad/s).
pub const Q: usize = 4;
/// Yaw rate r (rad/s).
pub const R: usize = 5;
/// Yaw angle ψ (rad).
pub const PSI: usize = 6;
/// Pitch angle θ (rad).
pub const THETA: usize = 7;
/// Roll angle φ (rad).
pub const PHI: usize = 8;
/// North position xe (m).
pub const XE: usize = 9;
/// East position ye (m).
pub const YE: usize = 10;
/// Altitude H (m), positive up.
pub const H: usize = 11;

/// Short names of the rigid-body states, in order.
pub const STATE_NAMES: [&str; RIGID_BODY_STATES] = [
    "V", "alpha", "beta", "p", "q", "r", "psi", "theta", "phi", "xe", "ye", "H",
];
/// Units of the rigid-body states, in order.
pub const STATE_UNITS: [&str; RIGID_BODY_STATES] = [
    "m/s", "rad", "rad", "rad/s", "rad/s", "rad/s", "rad", "rad", "rad", "m", "m", "m",
];

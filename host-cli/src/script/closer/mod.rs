//! How a script simulation's loop is closed: one typed choice per simulation. A run's controls
//! come from exactly one of: open loop (the trim and the open-loop inputs), a native controller
//! built from blocks, a script closure, or a flight computer behind a protocol (the project's
//! own link, MAVLink HIL, ArduPilot's JSON SITL). Choosing a second one is an error that names both; nothing is
//! silently dropped.

pub mod ardupilot;
pub mod link;
pub mod mavlink;

use super::convert::{fail, R};
use crate::sim::controller::ControllerSpec;
use ardupilot::ArduPilotSpec;
use link::LinkSpec;
use mavlink::MavlinkSpec;
use rhai::FnPtr;

/// The one way a simulation's controls are produced.
#[derive(Clone, Debug, Default)]
pub enum LoopCloser {
    /// Open loop: the trim controls plus the open-loop inputs.
    #[default]
    Open,
    /// A native controller built from blocks (`sim.controller(c)`).
    Native(ControllerSpec),
    /// A script closure called at its period (`sim.controller(period, f)`).
    Closure(f64, FnPtr),
    /// A flight computer on the project's link (`sim.link(...)`).
    Link(Box<LinkSpec>),
    /// A MAVLink HIL flight computer (`sim.mavlink(...)`).
    Mavlink(Box<MavlinkSpec>),
    /// ArduPilot over its JSON SITL interface (`sim.ardupilot(...)`).
    ArduPilot(Box<ArduPilotSpec>),
}

impl LoopCloser {
    /// What this closer is, as a script sets it (for error messages).
    pub fn describe(&self) -> &'static str {
        match self {
            Self::Open => "open loop",
            Self::Native(_) => "a native controller (sim.controller(c))",
            Self::Closure(..) => "a script closure (sim.controller(period, f))",
            Self::Link(_) => "a flight computer on the link (sim.link(...))",
            Self::Mavlink(_) => "a MAVLink flight computer (sim.mavlink(...))",
            Self::ArduPilot(_) => "an ArduPilot JSON SITL flight computer (sim.ardupilot(...))",
        }
    }

    /// True for a flight computer behind a protocol.
    pub fn is_flight_computer(&self) -> bool {
        matches!(self, Self::Link(_) | Self::Mavlink(_) | Self::ArduPilot(_))
    }

    /// Chooses `new` as the loop closer; an error naming both when one was chosen already.
    pub fn set(&mut self, new: LoopCloser) -> R<()> {
        if matches!(self, Self::Open) {
            *self = new;
            return Ok(());
        }
        let same = std::mem::discriminant(self) == std::mem::discriminant(&new);
        let advice = if same {
            "set it once (build it fully first), or make a new simulation for the second setup"
        } else {
            "a run has exactly one loop closer: keep one of the two, or make a second simulation for the other"
        };
        fail(format!(
            "this simulation's loop is already closed by {}; cannot also close it by {}: {advice}",
            self.describe(),
            new.describe()
        ))
    }
}

//! ArduPilot over its JSON SITL interface, as a script set it up (`sim.ardupilot(...)`).

use crate::ardupilot::link::ArduPilotOptions;

/// ArduPilot as a script set it up.
#[derive(Clone, Debug)]
pub struct ArduPilotSpec {
    /// Where the simulator listens (ArduPilot sends to port 9002).
    pub bind: String,
    /// Rate, timeout, pacing, channels.
    pub options: ArduPilotOptions,
    /// How long to wait for the first servo packet (s).
    pub connect_timeout: f64,
    /// Recording file, if any (`dasmat replay` reads it).
    pub record: Option<String>,
}

//! A MAVLink HIL flight computer, as a script set it up (`sim.mavlink(...)`).

use crate::mavlink::hil::MavlinkOptions;

/// Where the MAVLink flight computer is.
#[derive(Clone, Debug, PartialEq)]
pub enum MavPeer {
    /// UDP from `bind` to `peer`.
    Udp {
        /// Local address.
        bind: String,
        /// The flight computer's address.
        peer: String,
    },
    /// TCP, connecting to the flight computer.
    TcpClient(String),
    /// TCP, listening for the flight computer (PX4 SITL connects to the simulator's port 4560).
    TcpServer(String),
    /// A serial device.
    Serial {
        /// Device path.
        device: String,
        /// Baud rate.
        baud: u32,
    },
}

/// A MAVLink flight computer, as a script set it up.
#[derive(Clone, Debug)]
pub struct MavlinkSpec {
    /// Where it is.
    pub peer: MavPeer,
    /// Rates, timeout, channels, site.
    pub options: MavlinkOptions,
    /// How long to wait for its HEARTBEAT (s).
    pub heartbeat_timeout: f64,
    /// Recording file, if any (`dasmat replay` reads it).
    pub record: Option<String>,
}

//! A flight computer on the project's own link, as a script set it up (`sim.link(...)`).

/// How to reach a flight computer.
#[derive(Clone, Debug, PartialEq)]
pub enum Peer {
    /// UDP from `bind` to `peer` (both host:port).
    Udp {
        /// Local address.
        bind: String,
        /// The flight computer's address.
        peer: String,
    },
    /// A serial device at a baud rate.
    Serial {
        /// The device (/dev/ttyUSB0, /dev/pts/3, COM4).
        device: String,
        /// Baud rate (8N1).
        baud: u32,
    },
    /// A TCP connection to host:port.
    Tcp {
        /// The flight computer's address.
        addr: String,
    },
    /// The flight computer's logic in this process (`hil::internal`).
    Internal,
}

/// A flight computer on a link, as a script set it up.
#[derive(Clone, Debug)]
pub struct LinkSpec {
    /// Where it is.
    pub peer: Peer,
    /// Timing, policies, pacing, injected faults.
    pub options: crate::hil::LinkOptions,
    /// Recording file, if any.
    pub record: Option<String>,
    /// Scenario commands.
    pub commands: Vec<crate::hil::Scheduled>,
    /// How long to try the handshake (s).
    pub handshake_timeout: f64,
    /// Seeded receiver noise on the navigation deviations: (seed, localizer σ, glideslope σ)
    /// in DDM.
    pub nav_noise: Option<(u64, f64, f64)>,
}

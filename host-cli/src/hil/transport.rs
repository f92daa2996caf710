//! Byte transports for the link: UDP datagrams (one frame each) and serial ports.

use std::io;
use std::net::UdpSocket;
use std::time::Duration;

/// A transport: sends frames, receives whatever bytes arrive within a timeout.
pub trait Transport: Send {
    /// Sends one wire frame.
    fn send(&mut self, bytes: &[u8]) -> io::Result<()>;
    /// Receives into `buf`: `Ok(Some(n))` bytes, `Ok(None)` on timeout.
    fn recv(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<Option<usize>>;
}

/// UDP: bound locally, talking to one peer.
pub struct Udp {
    sock: UdpSocket,
}

impl Udp {
    /// Binds `bind` and connects to `peer` (both `host:port`).
    pub fn new(bind: &str, peer: &str) -> Result<Self, String> {
        let sock = UdpSocket::bind(bind).map_err(|e| format!("udp: cannot bind {bind}: {e}"))?;
        sock.connect(peer).map_err(|e| format!("udp: cannot set the peer {peer}: {e}"))?;
        Ok(Self { sock })
    }
}

impl Transport for Udp {
    fn send(&mut self, bytes: &[u8]) -> io::Result<()> {
        match self.sock.send(bytes) {
            Ok(_) => Ok(()),
            // Nothing listening yet (ICMP port unreachable): the frame is lost like any other.
            Err(e) if e.kind() == io::ErrorKind::ConnectionRefused => Ok(()),
            Err(e) => Err(e),
        }
    }
    fn recv(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<Option<usize>> {
        self.sock.set_read_timeout(Some(timeout.max(Duration::from_micros(1))))?;
        match self.sock.recv(buf) {
            Ok(n) => Ok(Some(n)),
            Err(e) if matches!(e.kind(), io::ErrorKind::WouldBlock | io::ErrorKind::TimedOut | io::ErrorKind::ConnectionRefused) => Ok(None),
            Err(e) => Err(e),
        }
    }
}

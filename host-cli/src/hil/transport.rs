//! Byte transports for the link: UDP datagrams (one frame each), and the byte streams of serial
//! ports and TCP connections (the decoder finds the frames).

use std::io::{self, Read, Write};
use std::net::UdpSocket;
use std::time::Duration;

/// A transport: sends frames, receives whatever bytes arrive within a timeout.
pub trait Transport: Send {
    /// Sends one wire frame.
    fn send(&mut self, bytes: &[u8]) -> io::Result<()>;
    /// Receives into `buf`: `Ok(Some(n))` bytes, `Ok(None)` on timeout.
    fn recv(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<Option<usize>>;
}

/// Receives whatever comes before `deadline`, handing each chunk to `take` until it returns
/// true (what it waited for came); false when the time ran out. `what` names the protocol in a
/// receive error.
pub fn recv_until<T: Transport + ?Sized>(
    transport: &mut T,
    deadline: std::time::Instant,
    what: &str,
    mut take: impl FnMut(&[u8]) -> Result<bool, String>,
) -> Result<bool, String> {
    let mut buf = [0u8; 2048];
    loop {
        let now = std::time::Instant::now();
        if now >= deadline {
            return Ok(false);
        }
        let Some(n) = transport
            .recv(&mut buf, deadline - now)
            .map_err(|e| format!("{what}: receive failed: {e}"))?
        else {
            return Ok(false);
        };
        if take(&buf[..n])? {
            return Ok(true);
        }
    }
}

/// UDP: bound locally, talking to one peer.
pub struct Udp {
    sock: UdpSocket,
    /// The socket's mode for [`recv_hybrid`].
    mode: u64,
}

impl Udp {
    /// Binds `bind` and connects to `peer` (both `host:port`).
    pub fn new(bind: &str, peer: &str) -> Result<Self, String> {
        let sock = UdpSocket::bind(bind).map_err(|e| format!("udp: cannot bind {bind}: {e}"))?;
        sock.connect(peer)
            .map_err(|e| format!("udp: cannot set the peer {peer}: {e}"))?;
        // Blocking without a timeout, as created: not mode 0, so the first receive sets it.
        Ok(Self { sock, mode: u64::MAX })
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
        Ok(recv_hybrid(&self.sock, buf, timeout, &mut self.mode)?.map(|(n, _)| n))
    }
}

/// How long a receive polls before it sleeps in the kernel: a lockstep answer usually comes
/// within tens of microseconds, and waking a sleeping thread costs about as much again.
const SPIN: Duration = Duration::from_micros(150);

/// Receives a datagram: polls without blocking for [`SPIN`], then waits in the kernel for the
/// rest of `timeout`. `mode` remembers the socket's state to save system calls: 0 non-blocking,
/// otherwise blocking with that read timeout in microseconds.
pub fn recv_hybrid(
    sock: &UdpSocket,
    buf: &mut [u8],
    timeout: Duration,
    mode: &mut u64,
) -> io::Result<Option<(usize, std::net::SocketAddr)>> {
    let quiet = |e: &io::Error| matches!(e.kind(), io::ErrorKind::TimedOut | io::ErrorKind::ConnectionRefused);
    let start = std::time::Instant::now();
    if *mode != 0 {
        sock.set_nonblocking(true)?;
        *mode = 0;
    }
    let spin = SPIN.min(timeout);
    loop {
        match sock.recv_from(buf) {
            Ok(r) => return Ok(Some(r)),
            Err(e) if e.kind() == io::ErrorKind::WouldBlock => {
                if start.elapsed() >= spin {
                    break;
                }
                std::hint::spin_loop();
            }
            Err(e) if quiet(&e) => return Ok(None),
            Err(e) => return Err(e),
        }
    }
    let left = timeout.saturating_sub(start.elapsed());
    if left.is_zero() {
        return Ok(None);
    }
    let us = (left.as_micros() as u64).max(1);
    sock.set_nonblocking(false)?;
    sock.set_read_timeout(Some(Duration::from_micros(us)))?;
    *mode = us;
    match sock.recv_from(buf) {
        Ok(r) => Ok(Some(r)),
        Err(e) if quiet(&e) || e.kind() == io::ErrorKind::WouldBlock => Ok(None),
        Err(e) => Err(e),
    }
}

/// One read of a byte stream whose read timeout is set: `Ok(None)` on timeout; the far end
/// closing (`closed` says how) and any other failure are errors naming `name`.
fn read_stream(r: &mut impl Read, buf: &mut [u8], name: &str, closed: &str) -> io::Result<Option<usize>> {
    match r.read(buf) {
        Ok(0) => Err(io::Error::new(io::ErrorKind::BrokenPipe, format!("{name}: {closed}"))),
        Ok(n) => Ok(Some(n)),
        Err(e) if e.kind() == io::ErrorKind::TimedOut || e.kind() == io::ErrorKind::WouldBlock => Ok(None),
        Err(e) => Err(io::Error::new(e.kind(), format!("{name}: {e} (perhaps {closed})"))),
    }
}

/// A serial port (a real device, or a pseudo-terminal such as QEMU's `-serial pty`).
pub struct Serial {
    port: Box<dyn serialport::SerialPort>,
    device: String,
}

impl Serial {
    /// Opens `device` at `baud` (8N1, no flow control).
    pub fn new(device: &str, baud: u32) -> Result<Self, String> {
        let port = serialport::new(device, baud)
            .timeout(Duration::from_millis(10))
            .open()
            .map_err(|e| format!("serial: cannot open {device}: {e} (is the device there and free?)"))?;
        Ok(Self {
            port,
            device: device.to_string(),
        })
    }
}

impl Transport for Serial {
    fn send(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.port
            .write_all(bytes)
            .map_err(|e| io::Error::new(e.kind(), format!("{}: {e}", self.device)))
    }
    fn recv(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<Option<usize>> {
        self.port.set_timeout(timeout.max(Duration::from_micros(100)))?;
        read_stream(&mut self.port, buf, &self.device, "the device was unplugged")
    }
}

/// A TCP connection to the flight computer (for instance QEMU's
/// `-serial tcp:127.0.0.1:PORT,server=on,wait=off,nodelay=on`), with Nagle's algorithm off.
pub struct Tcp {
    stream: std::net::TcpStream,
    addr: String,
}

impl Tcp {
    /// Connects to `addr` (`host:port`), trying again for up to `patience` while nothing listens
    /// there yet (a flight computer still starting).
    pub fn connect(addr: &str, patience: Duration) -> Result<Self, String> {
        use std::net::ToSocketAddrs;
        let target = addr
            .to_socket_addrs()
            .map_err(|e| format!("tcp: bad address {addr}: {e} (use host:port)"))?
            .next()
            .ok_or(format!("tcp: {addr} resolves to no address"))?;
        let start = std::time::Instant::now();
        let stream = loop {
            match std::net::TcpStream::connect_timeout(&target, Duration::from_secs(1)) {
                Ok(s) => break s,
                Err(e) if start.elapsed() < patience => {
                    let _ = e;
                    std::thread::sleep(Duration::from_millis(100));
                }
                Err(e) => {
                    return Err(format!(
                        "tcp: cannot connect to {addr}: {e} (is the flight computer listening there?)"
                    ))
                }
            }
        };
        stream
            .set_nodelay(true)
            .map_err(|e| format!("tcp: cannot turn Nagle off on {addr}: {e}"))?;
        Ok(Self {
            stream,
            addr: addr.to_string(),
        })
    }
}

impl Tcp {
    /// Listens on `listen` (`host:port`) and takes the first connection within `patience`: the
    /// simulator as the server, as PX4's SITL expects it (port 4560).
    pub fn accept(listen: &str, patience: Duration) -> Result<Self, String> {
        let l = std::net::TcpListener::bind(listen).map_err(|e| format!("tcp: cannot listen on {listen}: {e}"))?;
        l.set_nonblocking(true).map_err(|e| e.to_string())?;
        let start = std::time::Instant::now();
        let (stream, from) = loop {
            match l.accept() {
                Ok(c) => break c,
                Err(e) if e.kind() == io::ErrorKind::WouldBlock && start.elapsed() < patience => {
                    std::thread::sleep(Duration::from_millis(20))
                }
                Err(e) if e.kind() == io::ErrorKind::WouldBlock => {
                    return Err(format!(
                        "tcp: no flight computer connected to {listen} within {:.1} s",
                        patience.as_secs_f64()
                    ))
                }
                Err(e) => return Err(format!("tcp: accepting on {listen} failed: {e}")),
            }
        };
        stream.set_nonblocking(false).map_err(|e| e.to_string())?;
        stream
            .set_nodelay(true)
            .map_err(|e| format!("tcp: cannot turn Nagle off: {e}"))?;
        Ok(Self {
            stream,
            addr: from.to_string(),
        })
    }
}

impl Transport for Tcp {
    fn send(&mut self, bytes: &[u8]) -> io::Result<()> {
        self.stream
            .write_all(bytes)
            .map_err(|e| io::Error::new(e.kind(), format!("{}: {e}", self.addr)))
    }
    fn recv(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<Option<usize>> {
        self.stream
            .set_read_timeout(Some(timeout.max(Duration::from_micros(100))))?;
        read_stream(
            &mut self.stream,
            buf,
            &self.addr,
            "the flight computer closed the connection",
        )
    }
}

impl Transport for Box<dyn Transport> {
    fn send(&mut self, bytes: &[u8]) -> io::Result<()> {
        (**self).send(bytes)
    }
    fn recv(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<Option<usize>> {
        (**self).recv(buf, timeout)
    }
}

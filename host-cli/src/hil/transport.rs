//! Byte transports for the link: UDP datagrams (one frame each), and the byte streams of serial
//! ports and TCP connections (the decoder finds the frames).

use std::io::{self, Read, Write};
use std::net::UdpSocket;
use std::time::Duration;

/// A transport: sends frames, receives whatever bytes arrive within a timeout.
pub trait Transport: Send {
    /// Sends one wire frame.
    fn send(&mut self, bytes: &[u8]) -> io::Result<()>;
    /// Receives into `buf`: `Ok(Some(n))` bytes, `Ok(None)` on timeout (or when the system had
    /// nothing to give, such as an ICMP error on UDP: [`recv_until`] then waits on).
    fn recv(&mut self, buf: &mut [u8], timeout: Duration) -> io::Result<Option<usize>>;
    /// True when each receive gives one datagram, a unit of whole frames (UDP); false for byte
    /// streams (serial lines, TCP).
    fn datagrams(&self) -> bool {
        false
    }
}

/// Receive buffer length: larger than any UDP datagram (65 507 bytes), so that none is cut.
pub const RECV_BUFFER: usize = 65_536;

/// Longest datagram the links accept (a frame each, or a few MAVLink packets); a longer one is
/// dropped whole and counted as oversized.
pub const MAX_DATAGRAM: usize = 2048;

/// Whether a transport's send or receive failed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Direction {
    /// Sending.
    Send,
    /// Receiving.
    Receive,
}

/// A transport failure: which protocol, which direction, the system's error.
#[derive(Debug)]
pub struct TransportError {
    /// The protocol (`link`, `mavlink`).
    pub what: &'static str,
    /// Sending or receiving.
    pub direction: Direction,
    /// The error.
    pub error: io::Error,
}

impl std::fmt::Display for TransportError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let d = match self.direction {
            Direction::Send => "send",
            Direction::Receive => "receive",
        };
        write!(f, "{}: {d} failed: {}", self.what, self.error)
    }
}

impl From<TransportError> for String {
    fn from(e: TransportError) -> String {
        e.to_string()
    }
}

/// Receives whatever comes before `deadline` into `buf`, handing each chunk to `take` until it
/// returns true (what it waited for came); false when the time ran out. A receive that returns
/// nothing before the deadline (an ICMP "port unreachable" on UDP, a spurious wake-up) does not
/// end the wait: the wait lasts until `deadline` by the clock, whatever the transport returns.
/// `what` names the protocol in a receive error.
pub fn recv_until<T: Transport + ?Sized, E: From<TransportError>>(
    transport: &mut T,
    buf: &mut [u8],
    deadline: std::time::Instant,
    what: &'static str,
    mut take: impl FnMut(&[u8]) -> Result<bool, E>,
) -> Result<bool, E> {
    loop {
        let now = std::time::Instant::now();
        if now >= deadline {
            return Ok(false);
        }
        let got = transport.recv(buf, deadline - now).map_err(|error| TransportError {
            what,
            direction: Direction::Receive,
            error,
        })?;
        match got {
            Some(n) => {
                if take(&buf[..n.min(buf.len())])? {
                    return Ok(true);
                }
            }
            None => {
                // Back before the deadline with nothing: do not spin on it.
                let left = deadline.saturating_duration_since(std::time::Instant::now());
                std::thread::sleep(left.min(Duration::from_millis(1)));
            }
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
    fn datagrams(&self) -> bool {
        true
    }
}

/// How long a receive keeps asking before it waits in the kernel: a lockstep answer usually
/// comes within tens of microseconds. While it asks it yields the CPU after each try, so that a
/// flight computer sharing this CPU (an emulator on the same machine, a loaded runner) runs and
/// answers, instead of waiting for this thread's time slice to end.
pub const SPIN: Duration = Duration::from_micros(50);

/// Receives a datagram within `timeout`: tries, yielding the CPU between tries, for up to
/// [`SPIN`], then waits in the kernel (`poll`) until the socket is readable or the time is up.
/// The socket is kept non-blocking; `mode` remembers that (0: set) to save system calls.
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
    static WAIT: std::sync::OnceLock<u8> = std::sync::OnceLock::new();
    let wait = *WAIT.get_or_init(|| match std::env::var("DASMAT_LINK_WAIT").as_deref() {
        Ok("spin") => 0,
        Ok("block") => 2,
        _ => 1,
    });
    let spin = if wait == 2 { Duration::ZERO } else { SPIN.min(timeout) };
    loop {
        match sock.recv_from(buf) {
            Ok(r) => return Ok(Some(r)),
            Err(e) if e.kind() == io::ErrorKind::WouldBlock || e.kind() == io::ErrorKind::Interrupted => {}
            Err(e) if quiet(&e) => return Ok(None),
            Err(e) => return Err(e),
        }
        let elapsed = start.elapsed();
        if elapsed >= timeout {
            return Ok(None);
        }
        if elapsed < spin {
            if wait == 0 {
                std::hint::spin_loop();
            } else {
                std::thread::yield_now();
            }
            continue;
        }
        wait_readable(sock, timeout - elapsed)?;
    }
}

/// Waits until `sock` has a datagram (or an error) to read, or `left` has passed; a signal
/// ends the wait early (the caller tries again).
#[cfg(unix)]
fn wait_readable(sock: &UdpSocket, left: Duration) -> io::Result<()> {
    use std::os::fd::AsRawFd;
    let mut fd = libc::pollfd {
        fd: sock.as_raw_fd(),
        events: libc::POLLIN,
        revents: 0,
    };
    // Whole milliseconds, rounded up: the caller's deadline is checked by the clock.
    let ms = left.as_micros().div_ceil(1000).min(i32::MAX as u128) as libc::c_int;
    // SAFETY: one valid pollfd, for the duration of the call.
    if unsafe { libc::poll(&mut fd, 1, ms) } < 0 {
        let e = io::Error::last_os_error();
        if e.kind() != io::ErrorKind::Interrupted {
            return Err(e);
        }
    }
    Ok(())
}

/// Waits until `sock` has a datagram or `left` has passed (peeks with a read timeout).
#[cfg(not(unix))]
fn wait_readable(sock: &UdpSocket, left: Duration) -> io::Result<()> {
    sock.set_nonblocking(false)?;
    sock.set_read_timeout(Some(left.max(Duration::from_micros(1))))?;
    let mut b = [0u8; 1];
    // Whatever the peek says (a datagram, longer than `b` or not; the time up; an error to
    // come), the caller's next receive tells it.
    let _ = sock.peek_from(&mut b);
    sock.set_nonblocking(true)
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
    fn datagrams(&self) -> bool {
        (**self).datagrams()
    }
}

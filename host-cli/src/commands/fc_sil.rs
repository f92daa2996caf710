//! `dasmat fc-sil`: the flight computer's logic (the same f32 autopilot and link session the
//! firmware runs) as a host process on UDP: software in the loop, and the stand-in flight
//! computer of the tests and benchmarks.

use dasmat_core::fc::{FcSession, Gains, Reply};
use dasmat_core::link::MAX_WIRE;
use std::net::UdpSocket;

/// Flags of `dasmat fc-sil`.
#[derive(clap::Args)]
pub struct Args {
    /// Address to listen on (host:port).
    #[arg(long, default_value = "127.0.0.1:9001")]
    pub bind: String,
    /// Autopilot period (s); must match the simulator's control period.
    #[arg(long, default_value_t = 0.02)]
    pub period: f64,
    /// Fault injection: ignore every Nth sensor frame (0: never).
    #[arg(long, default_value_t = 0)]
    pub drop_every: u64,
    /// Fault injection: corrupt one byte of every Nth reply (0: never).
    #[arg(long, default_value_t = 0)]
    pub corrupt_every: u64,
    /// Fault injection: restart (new session, autopilot reset) after this many answered sensor
    /// frames (0: never).
    #[arg(long, default_value_t = 0)]
    pub restart_after: u32,
    /// Print the address listened on (or the pseudo-terminal to open), then serve.
    #[arg(long)]
    pub announce: bool,
    /// Serve on a new pseudo-terminal instead of UDP (like QEMU's `-serial pty`): the
    /// simulator opens the printed /dev/pts/N as a serial port.
    #[arg(long)]
    pub serial_pty: bool,
}

fn session_id(salt: u32) -> u32 {
    let t = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.subsec_nanos())
        .unwrap_or(7);
    (t ^ std::process::id().rotate_left(16) ^ salt.wrapping_mul(0x9E37_79B9)) | 1
}

/// Serves until the simulator ends the session.
pub fn run(a: &Args) -> Result<(), String> {
    if !(a.period.is_finite() && a.period > 0.0) {
        return Err(format!("--period must be positive, got {}", a.period));
    }
    #[cfg(unix)]
    if a.serial_pty {
        return serve_pty(a);
    }
    let sock = UdpSocket::bind(&a.bind).map_err(|e| format!("--bind {}: {e}", a.bind))?;
    if a.announce {
        println!(
            "fc-sil listening on {}",
            sock.local_addr().map(|x| x.to_string()).unwrap_or_default()
        );
    }
    serve(&sock, a)
}

/// Serves on a bound socket until the simulator ends the session.
pub fn serve(sock: &UdpSocket, a: &Args) -> Result<(), String> {
    let mut fc = FcSession::new(session_id(0), a.period as f32, Gains::default());
    let mut restarted = false;
    let (mut sensors, mut replies) = (0u64, 0u64);
    let mut buf = [0u8; 4096];
    let mut mode = 1;
    loop {
        // Poll briefly, then block (a second at a time) until a datagram comes.
        let got = crate::hil::transport::recv_hybrid(sock, &mut buf, std::time::Duration::from_secs(1), &mut mode)
            .map_err(|e| format!("fc-sil: receive failed: {e}"))?;
        let Some((n, from)) = got else { continue };
        let mut frames = vec![];
        fc.decoder.feed(&buf[..n], |h, m| frames.push((h, m)));
        for (h, m) in frames {
            if matches!(m, dasmat_core::link::Message::Sensor(_)) {
                sensors += 1;
                if a.drop_every > 0 && sensors % a.drop_every == 0 {
                    continue;
                }
            }
            let mut out = [0u8; MAX_WIRE];
            let reply = fc.on_message(&h, &m, &mut out);
            let (len, stop) = match reply {
                Reply::None => continue,
                Reply::Send(n) => (n, false),
                Reply::SendAndStop(n) => (n, true),
            };
            replies += 1;
            if a.corrupt_every > 0 && replies % a.corrupt_every == 0 && len > 4 {
                out[len / 2] ^= 0x5A;
            }
            sock.send_to(&out[..len], from)
                .map_err(|e| format!("fc-sil: send failed: {e}"))?;
            if stop {
                return Ok(());
            }
            if a.restart_after > 0 && !restarted && fc.answered >= a.restart_after {
                restarted = true;
                fc = FcSession::new(session_id(1), a.period as f32, Gains::default());
            }
        }
    }
}

/// Serves on the master side of a new pseudo-terminal: a byte stream, framed by the decoder.
#[cfg(unix)]
fn serve_pty(a: &Args) -> Result<(), String> {
    let (mut master, mut slave) = (0, 0);
    let mut name = [0 as libc::c_char; 128];
    // SAFETY: openpty writes the two descriptors and the NUL-terminated name of the slave into
    // the buffers given; the name buffer is larger than any /dev/pts path.
    let rc = unsafe {
        libc::openpty(
            &mut master,
            &mut slave,
            name.as_mut_ptr(),
            std::ptr::null(),
            std::ptr::null(),
        )
    };
    if rc != 0 {
        return Err(format!(
            "fc-sil: cannot open a pseudo-terminal: {}",
            std::io::Error::last_os_error()
        ));
    }
    // SAFETY: `name` was NUL-terminated by openpty.
    let path = unsafe { std::ffi::CStr::from_ptr(name.as_ptr()) }
        .to_string_lossy()
        .into_owned();
    if a.announce {
        println!("fc-sil listening on {path}");
    }
    let mut fc = FcSession::new(session_id(0), a.period as f32, Gains::default());
    let mut buf = [0u8; 4096];
    let (mut sensors, mut replies) = (0u64, 0u64);
    let mut restarted = false;
    loop {
        let mut pfd = libc::pollfd {
            fd: master,
            events: libc::POLLIN,
            revents: 0,
        };
        // SAFETY: one valid pollfd.
        let ready = unsafe { libc::poll(&mut pfd, 1, 1000) };
        if ready <= 0 {
            continue;
        }
        // SAFETY: reading into a buffer of the given length from our own descriptor.
        let n = unsafe { libc::read(master, buf.as_mut_ptr().cast(), buf.len()) };
        if n <= 0 {
            // The simulator closed the port (or it was never opened yet): keep serving.
            std::thread::sleep(std::time::Duration::from_millis(5));
            continue;
        }
        let mut frames = vec![];
        fc.decoder.feed(&buf[..n as usize], |h, m| frames.push((h, m)));
        for (h, m) in frames {
            if matches!(m, dasmat_core::link::Message::Sensor(_)) {
                sensors += 1;
                if a.drop_every > 0 && sensors % a.drop_every == 0 {
                    continue;
                }
            }
            let mut out = [0u8; MAX_WIRE];
            let (len, stop) = match fc.on_message(&h, &m, &mut out) {
                Reply::None => continue,
                Reply::Send(n) => (n, false),
                Reply::SendAndStop(n) => (n, true),
            };
            replies += 1;
            if a.corrupt_every > 0 && replies % a.corrupt_every == 0 && len > 4 {
                out[len / 2] ^= 0x5A;
            }
            let mut sent = 0;
            while sent < len {
                // SAFETY: writing from our buffer to our own descriptor.
                let w = unsafe { libc::write(master, out[sent..len].as_ptr().cast(), len - sent) };
                if w <= 0 {
                    return Err(format!(
                        "fc-sil: write to the pseudo-terminal failed: {}",
                        std::io::Error::last_os_error()
                    ));
                }
                sent += w as usize;
            }
            if stop {
                // Let the last bytes drain before the terminal goes away.
                std::thread::sleep(std::time::Duration::from_millis(100));
                // SAFETY: closing our descriptors once.
                unsafe {
                    libc::close(slave);
                    libc::close(master);
                }
                return Ok(());
            }
            if a.restart_after > 0 && !restarted && fc.answered >= a.restart_after {
                restarted = true;
                fc = FcSession::new(session_id(1), a.period as f32, Gains::default());
            }
        }
    }
}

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
    /// Print the address listened on, then serve.
    #[arg(long)]
    pub announce: bool,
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

//! The link's figures in `dasmat bench`: lockstep round trips over UDP loopback between the
//! simulator and the stand-in flight computer (`dasmat fc-sil`'s logic), against a plain UDP
//! ping-pong of frames of the same size measured in the same run, so that the figure is a ratio
//! rather than a number of this machine. Each side is a thread of this process (two threads);
//! measured once free to use every CPU, once with both threads pinned to one CPU
//! (`sched_setaffinity`), as when a flight computer is emulated on the simulator's machine or a
//! CI runner is loaded.

use super::spread::Spread;
use crate::hil::driver::FlightComputer;
use std::net::UdpSocket;
use std::time::{Duration, Instant};

/// Round trips per repetition (the lockstep's: 20 s of flight at 0.01 s).
const ROUND_TRIPS: u64 = 2000;

/// One measurement of the link.
pub struct LinkFigures {
    /// Plain UDP ping-pong round trips per second.
    pub ping_pong: Spread,
    /// Lockstep round trips per second (a simulation step, a sensor frame, the flight
    /// computer's control laws, an actuator frame).
    pub lockstep: Spread,
    /// The lockstep's median round-trip latency (s), in its best repetition.
    pub latency_p50: f64,
}

/// Pins this thread (and the threads it starts from now on) to one CPU of those it may use;
/// returns the CPUs it could use before, to give back with [`unpin`]. `Err` says why not.
#[cfg(target_os = "linux")]
fn pin_to_one_cpu() -> Result<libc::cpu_set_t, String> {
    let size = std::mem::size_of::<libc::cpu_set_t>();
    // SAFETY: a zeroed cpu_set_t is a valid empty set; sched_getaffinity and sched_setaffinity
    // read or write at most `size` bytes of it, and pid 0 is this thread.
    unsafe {
        let mut before: libc::cpu_set_t = std::mem::zeroed();
        if libc::sched_getaffinity(0, size, &mut before) != 0 {
            return Err(format!("sched_getaffinity: {}", std::io::Error::last_os_error()));
        }
        let cpu = (0..libc::CPU_SETSIZE as usize)
            .find(|&c| libc::CPU_ISSET(c, &before))
            .ok_or("sched_getaffinity: no CPU")?;
        let mut one: libc::cpu_set_t = std::mem::zeroed();
        libc::CPU_SET(cpu, &mut one);
        if libc::sched_setaffinity(0, size, &one) != 0 {
            return Err(format!("sched_setaffinity: {}", std::io::Error::last_os_error()));
        }
        Ok(before)
    }
}

#[cfg(target_os = "linux")]
fn unpin(before: libc::cpu_set_t) {
    // SAFETY: as in pin_to_one_cpu; `before` is a set sched_getaffinity filled.
    unsafe {
        libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &before);
    }
}

/// Measures the link for about `seconds`, the two ends on one CPU when `one_cpu`; `Ok(None)`
/// when this system cannot pin threads.
pub fn measure(seconds: f64, one_cpu: bool) -> Result<Option<LinkFigures>, String> {
    #[cfg(target_os = "linux")]
    {
        if one_cpu {
            let before = pin_to_one_cpu()?;
            let r = measure_here(seconds);
            unpin(before);
            return r.map(Some);
        }
        measure_here(seconds).map(Some)
    }
    #[cfg(not(target_os = "linux"))]
    {
        if one_cpu {
            return Ok(None);
        }
        measure_here(seconds).map(Some)
    }
}

/// The ping-pong's echo: answers each datagram with itself until a one-byte datagram comes.
fn echo(sock: UdpSocket) -> Result<(), String> {
    let mut buf = [0u8; 2048];
    loop {
        let (n, from) = sock.recv_from(&mut buf).map_err(|e| format!("ping-pong echo: {e}"))?;
        if n == 1 {
            return Ok(());
        }
        sock.send_to(&buf[..n], from)
            .map_err(|e| format!("ping-pong echo: {e}"))?;
    }
}

/// Both measurements, repetitions alternating so that both see the same machine.
fn measure_here(seconds: f64) -> Result<LinkFigures, String> {
    use crate::hil::transport::Udp;
    use crate::hil::{LinkController, LinkOptions, RestartPolicy, TimeoutPolicy};
    use crate::sim::{simulate, SimSpec};
    let ac = dasmat_core::aircraft::beaver::beaver::<f64>();
    let t = super::workload::cruise_trim(&ac)?;
    // The plain ping-pong: frames of a sensor frame's size, blocking receives.
    let mut frame = [0u8; dasmat_core::link::MAX_WIRE];
    let bytes = dasmat_core::link::encode(
        &dasmat_core::link::Header::default(),
        &dasmat_core::link::Message::Sensor(Default::default()),
        &mut frame,
    )
    .map_err(|e| e.to_string())?;
    let far = UdpSocket::bind("127.0.0.1:0").map_err(|e| e.to_string())?;
    let near = UdpSocket::bind("127.0.0.1:0").map_err(|e| e.to_string())?;
    near.connect(far.local_addr().map_err(|e| e.to_string())?)
        .map_err(|e| e.to_string())?;
    near.set_read_timeout(Some(Duration::from_secs(1)))
        .map_err(|e| e.to_string())?;
    let echo = std::thread::spawn(move || echo(far));
    let ping_pong = || -> Result<f64, String> {
        let mut buf = [0u8; 2048];
        let t0 = Instant::now();
        for _ in 0..ROUND_TRIPS {
            near.send(&frame[..bytes]).map_err(|e| format!("ping-pong: {e}"))?;
            near.recv(&mut buf)
                .map_err(|e| format!("ping-pong: no echo within 1 s: {e}"))?;
        }
        Ok(ROUND_TRIPS as f64 / t0.elapsed().as_secs_f64())
    };
    // The lockstep with the stand-in flight computer.
    let sock = UdpSocket::bind("127.0.0.1:0").map_err(|e| e.to_string())?;
    let addr = sock.local_addr().map_err(|e| e.to_string())?.to_string();
    let args = super::super::fc_sil::Args {
        bind: addr.clone(),
        period: 0.01,
        drop_every: 0,
        corrupt_every: 0,
        restart_after: 0,
        delay_every: 0,
        delay_ms: 0.0,
        announce: false,
        serial_pty: false,
        tcp: false,
    };
    let server = std::thread::spawn(move || super::super::fc_sil::serve(&sock, &args));
    let udp = Udp::new("127.0.0.1:0", &addr)?;
    let opt = LinkOptions {
        on_timeout: TimeoutPolicy::Abort,
        on_restart: RestartPolicy::Stop,
        ..LinkOptions::lockstep(0.01)
    };
    let mut lc = LinkController::new(udp, opt, t.u.to_vec(), t.x[7], vec![], None);
    lc.connect(Duration::from_secs(5))?;
    let mut spec = SimSpec::new(t.x.to_vec(), t.u.to_vec());
    spec.t_end = ROUND_TRIPS as f64 * 0.01;
    let (mut pp, mut ls, mut best, mut p50) = (vec![], vec![], 0.0f64, f64::NAN);
    let deadline = Instant::now() + Duration::from_secs_f64(seconds);
    let result = (|| -> Result<(), String> {
        while Instant::now() < deadline || ls.len() < 3 {
            pp.push(ping_pong()?);
            lc.stats = crate::hil::LinkStats::default();
            let t0 = Instant::now();
            simulate(&ac, &spec, Some(&mut lc), &|_| {})?;
            let rate = ROUND_TRIPS as f64 / t0.elapsed().as_secs_f64();
            if rate > best {
                best = rate;
                p50 = lc.stats.latency(0.5);
            }
            ls.push(rate);
        }
        Ok(())
    })();
    // End both far ends, whatever happened.
    let _ = near.send(&[0]);
    let stopped = lc.shutdown();
    let echoed = echo
        .join()
        .map_err(|_| "the ping-pong echo thread failed".to_string())?;
    let served = server
        .join()
        .map_err(|_| "the stand-in flight computer thread failed".to_string())?;
    result?;
    stopped?;
    echoed?;
    served?;
    Ok(LinkFigures {
        ping_pong: Spread::of_rates(&pp).ok_or("no ping-pong measured")?,
        lockstep: Spread::of_rates(&ls).ok_or("no lockstep measured")?,
        latency_p50: p50,
    })
}

//! `dasmat bench --firmware DIR`: figures of the example firmware under `qemu-system-arm`
//! (mps2-an386): lockstep round trips over the emulated UART (as a TCP port and as a
//! pseudo-terminal), and the Beaver f32 RK4 step on the emulated Cortex-M4F (guest instructions
//! with `-icount shift=0`, and steps per second under QEMU as a wall-clock proxy).
//!
//! QEMU and the simulator are pinned to one core: on a virtual machine a wake-up that crosses
//! cores costs tens of microseconds per UART byte, which makes a round trip about six times
//! slower.

use crate::hil::driver::FlightComputer;
use crate::hil::transport::{Serial, Tcp, Transport};
use crate::hil::{LinkController, LinkOptions, RestartPolicy, TimeoutPolicy};
use crate::sim::{simulate, SimSpec};
use dasmat_core::aircraft::beaver::beaver;
use std::io::{BufRead, BufReader, Read};
use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The core QEMU and the simulator share: the first this process may run on.
#[cfg(target_os = "linux")]
fn core() -> usize {
    // SAFETY: cpu_set_t is plain data; the call fills it with the calling thread's mask.
    unsafe {
        let mut set: libc::cpu_set_t = std::mem::zeroed();
        if libc::sched_getaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &mut set) == 0 {
            if let Some(c) = (0..libc::CPU_SETSIZE as usize).find(|&c| libc::CPU_ISSET(c, &set)) {
                return c;
            }
        }
    }
    0
}

#[cfg(not(target_os = "linux"))]
fn core() -> usize {
    0
}

/// Pins the calling thread to [`core()`]; returns a guard that restores the previous affinity.
#[cfg(target_os = "linux")]
fn pin_self() -> impl Drop {
    struct Restore(Option<libc::cpu_set_t>);
    impl Drop for Restore {
        fn drop(&mut self) {
            if let Some(set) = self.0 {
                // SAFETY: restoring a mask read by sched_getaffinity for this thread.
                unsafe { libc::sched_setaffinity(0, std::mem::size_of::<libc::cpu_set_t>(), &set) };
            }
        }
    }
    // SAFETY: cpu_set_t is plain data; the calls read and write the calling thread's mask.
    unsafe {
        let mut old: libc::cpu_set_t = std::mem::zeroed();
        let size = std::mem::size_of::<libc::cpu_set_t>();
        if libc::sched_getaffinity(0, size, &mut old) != 0 {
            return Restore(None);
        }
        let mut one: libc::cpu_set_t = std::mem::zeroed();
        libc::CPU_SET(core(), &mut one);
        libc::sched_setaffinity(0, size, &one);
        Restore(Some(old))
    }
}

#[cfg(not(target_os = "linux"))]
fn pin_self() -> impl Drop {
    struct Nothing;
    impl Drop for Nothing {
        fn drop(&mut self) {}
    }
    Nothing
}

/// `qemu-system-arm` for mps2-an386 with UART0 on `serial`, pinned with taskset when present.
fn qemu(elf: &Path, serial: &str, extra: &[&str]) -> Result<Child, String> {
    let taskset = Command::new("taskset")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success());
    let mut cmd = if taskset {
        let mut c = Command::new("taskset");
        c.args(["-c", &core().to_string(), "qemu-system-arm"]);
        c
    } else {
        Command::new("qemu-system-arm")
    };
    cmd.args([
        "-M",
        "mps2-an386",
        "-display",
        "none",
        "-monitor",
        "none",
        "-serial",
        serial,
    ])
    .args(["-semihosting-config", "enable=on,target=native"])
    .args(extra)
    .arg("-kernel")
    .arg(elf)
    .stdin(Stdio::null())
    .stdout(Stdio::piped())
    .stderr(Stdio::null())
    .spawn()
    .map_err(|e| format!("cannot start qemu-system-arm: {e} (apt-get install qemu-system-arm)"))
}

/// Round trips per second (and the p50 round trip, s) of lockstep over `transport` with the
/// firmware flight computer, over `samples` samples after the handshake and trim.
fn round_trips<T: Transport>(transport: T, samples: u32) -> Result<(f64, f64), String> {
    let ac = beaver::<f64>();
    let t = super::workload::cruise_trim(&ac)?;
    let opt = LinkOptions {
        timeout: Duration::from_millis(500),
        on_timeout: TimeoutPolicy::Abort,
        on_restart: RestartPolicy::Stop,
        ..LinkOptions::lockstep(0.02)
    };
    let mut lc = LinkController::new(transport, opt, t.u.to_vec(), t.x[7], vec![], None);
    lc.connect(Duration::from_secs(20))?;
    let mut spec = SimSpec::new(t.x.to_vec(), t.u.to_vec());
    spec.dt = 0.02;
    spec.t_end = samples as f64 * 0.02;
    let t0 = Instant::now();
    simulate(&ac, &spec, Some(&mut lc), &|_| {})?;
    let rate = lc.stats.sent as f64 / t0.elapsed().as_secs_f64();
    let p50 = lc.stats.latency(0.5);
    lc.shutdown()?;
    Ok((rate, p50))
}

/// Waits (5 s at most) for QEMU to exit; returns what it printed (semihosting output).
fn finish(mut child: Child) -> String {
    let deadline = Instant::now() + Duration::from_secs(5);
    while Instant::now() < deadline {
        if let Ok(Some(_)) = child.try_wait() {
            break;
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = child.kill();
    let _ = child.wait();
    let mut text = String::new();
    if let Some(mut o) = child.stdout.take() {
        let _ = o.read_to_string(&mut text);
    }
    text
}

/// The number after `key` in QEMU's output.
fn figure(text: &str, key: &str) -> Option<f64> {
    text.lines()
        .find_map(|l| l.split(key).nth(1))
        .and_then(|r| r.split_whitespace().next()?.parse().ok())
}

/// Lockstep over the emulated UART as a TCP port: (round trips/s, p50 s, the firmware's stack
/// peak in bytes).
pub fn uart_tcp(elf: &Path, samples: u32) -> Result<(f64, f64, f64), String> {
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map_err(|e| e.to_string())?
        .port();
    let child = qemu(elf, &format!("tcp:127.0.0.1:{port},server=on,wait=off,nodelay=on"), &[])?;
    let _pin = pin_self();
    let r = Tcp::connect(&format!("127.0.0.1:{port}"), Duration::from_secs(10)).and_then(|t| round_trips(t, samples));
    let text = finish(child);
    let (rate, p50) = r?;
    Ok((rate, p50, figure(&text, "stack peak ").unwrap_or(f64::NAN)))
}

/// Lockstep over the emulated UART as a pseudo-terminal (`serialport`): (round trips/s, p50 s).
pub fn uart_pty(elf: &Path, samples: u32) -> Result<(f64, f64), String> {
    let mut child = qemu(elf, "pty", &[])?;
    let mut line = String::new();
    let mut out = BufReader::new(child.stdout.take().ok_or("no QEMU output")?);
    out.read_line(&mut line).map_err(|e| e.to_string())?;
    let dev = line
        .split_whitespace()
        .find(|w| w.starts_with("/dev/pts/"))
        .ok_or(format!("QEMU named no pseudo-terminal: {line}"))?
        .to_string();
    std::thread::spawn(move || std::io::copy(&mut out, &mut std::io::sink()));
    let _pin = pin_self();
    let r = Serial::new(&dev, 921_600).and_then(|s| round_trips(s, samples));
    finish(child);
    r
}

/// What `step_check` prints under QEMU.
fn step_check(elf: &Path, icount: bool) -> Result<String, String> {
    let extra: &[&str] = if icount { &["-icount", "shift=0"] } else { &[] };
    let mut child = qemu(elf, "stdio", extra)?;
    let mut text = String::new();
    child
        .stdout
        .take()
        .ok_or("no QEMU output")?
        .read_to_string(&mut text)
        .map_err(|e| e.to_string())?;
    let _ = child.wait();
    Ok(text)
}

/// The `rk4_bench` line of `step_check`: (SysTick ticks per RK4 step, the core clock in Hz).
fn ticks_per_step(text: &str) -> Result<(f64, f64), String> {
    let w: Vec<&str> = text
        .lines()
        .find(|l| l.starts_with("rk4_bench "))
        .ok_or(format!("step_check printed no benchmark line:\n{text}"))?
        .split_whitespace()
        .collect();
    let num = |i: usize| w.get(i).and_then(|v| v.parse::<f64>().ok()).ok_or("bad rk4_bench line");
    Ok((num(4)? / num(2)?, num(6)?))
}

/// Guest instructions per Beaver f32 RK4 step (`-icount shift=0`: one instruction per guest
/// nanosecond; a 25 MHz tick is 40 of them), steps per second under QEMU, and the program's stack peak (bytes).
pub fn rk4(elf: &Path) -> Result<(f64, f64, f64), String> {
    // A tick is 1e9/clock guest nanoseconds, each one instruction under -icount shift=0.
    let (iticks, clock) = ticks_per_step(&step_check(elf, true)?)?;
    let instructions = iticks * 1e9 / clock;
    let text = step_check(elf, false)?;
    let (ticks, clock) = ticks_per_step(&text)?;
    let per_s = clock / ticks;
    Ok((instructions, per_s, figure(&text, "stack peak ").unwrap_or(f64::NAN)))
}

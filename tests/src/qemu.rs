//! The emulated flight computer: building the example firmware and booting it in
//! `qemu-system-arm` (mps2-an386) with UART0 on a pseudo-terminal or a TCP port, a monitor for
//! resets, and optionally `-icount`.

use crate::{have_program, skip_or_fail, workspace_root};
use std::io::{BufRead, BufReader, Read, Write};
use std::path::PathBuf;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// The firmware's Rust target.
pub const TARGET: &str = "thumbv7em-none-eabihf";

fn target_installed() -> bool {
    let sysroot = Command::new("rustc")
        .args(["--print", "sysroot"])
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    sysroot.is_some_and(|s| PathBuf::from(s).join("lib/rustlib").join(TARGET).is_dir())
}

/// True when the firmware can be built (the target is installed) and, with `qemu`, run;
/// otherwise skips (or fails under CI) with the reason and returns false.
pub fn firmware_available(qemu: bool) -> bool {
    if !target_installed() {
        skip_or_fail(&format!(
            "Rust target {TARGET} not installed (rustup target add {TARGET})"
        ));
        return false;
    }
    if qemu && !have_program("qemu-system-arm") {
        skip_or_fail("qemu-system-arm not found (apt-get install qemu-system-arm)");
        return false;
    }
    true
}

/// Builds the firmware (release) into `firmware-example/<target_dir>` with extra cargo
/// arguments; returns the build's output. Builds with different features use different target
/// folders, so that tests running side by side never overwrite each other's ELF files.
pub fn cargo_build_firmware(target_dir: &str, extra: &[&str]) -> std::process::Output {
    let dir = workspace_root().join("firmware-example");
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    Command::new(cargo)
        .current_dir(&dir)
        .args(["build", "--release", "--target", TARGET, "--target-dir"])
        .arg(dir.join(target_dir))
        .args(extra)
        .env_remove("CARGO_TARGET_DIR")
        .output()
        .expect("run cargo")
}

/// The boards the firmware is built for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Board {
    /// Arm MPS2+ AN386 (the default build).
    Mps2An386,
    /// Netduino Plus 2, STM32F405 (feature `board-netduinoplus2`).
    NetduinoPlus2,
}

impl Board {
    /// QEMU's machine name.
    pub fn machine(self) -> &'static str {
        match self {
            Board::Mps2An386 => "mps2-an386",
            Board::NetduinoPlus2 => "netduinoplus2",
        }
    }
    /// Target folder (under firmware-example/) and cargo features of its build.
    fn build(self) -> (&'static str, &'static [&'static str]) {
        match self {
            Board::Mps2An386 => ("target", &[]),
            Board::NetduinoPlus2 => ("target/netduinoplus2", &["--features", "board-netduinoplus2"]),
        }
    }
}

/// Builds the firmware for the default board (release, once per test process) and returns the
/// ELF of `bin`.
pub fn firmware(bin: &str) -> PathBuf {
    firmware_for(Board::Mps2An386, bin)
}

/// Builds the firmware for `board` (release, once per test process) and returns the ELF of `bin`.
pub fn firmware_for(board: Board, bin: &str) -> PathBuf {
    static BUILT: std::sync::Mutex<Vec<Board>> = std::sync::Mutex::new(Vec::new());
    let (dir, features) = board.build();
    let mut built = BUILT.lock().unwrap_or_else(|e| e.into_inner());
    if !built.contains(&board) {
        let out = cargo_build_firmware(dir, features);
        assert!(
            out.status.success(),
            "firmware build for {board:?} failed:\n{}",
            String::from_utf8_lossy(&out.stderr)
        );
        built.push(board);
    }
    workspace_root()
        .join("firmware-example")
        .join(dir)
        .join(TARGET)
        .join("release")
        .join(bin)
}

/// The core that QEMU and the simulator share: the first this process may run on. On this
/// kind of machine a lockstep round trip costs about 1.5 ms when both run on one core and about
/// 10 ms when the wake-ups cross cores.
fn core() -> String {
    std::fs::read_to_string("/proc/self/status")
        .ok()
        .and_then(|s| {
            let list = s
                .lines()
                .find_map(|l| l.strip_prefix("Cpus_allowed_list:"))?
                .trim()
                .to_string();
            list.split([',', '-']).next().map(str::to_string)
        })
        .filter(|c| c.parse::<u32>().is_ok())
        .unwrap_or_else(|| "0".into())
}

/// `program`, pinned to the shared core (with the simulator) with `taskset` when it is there.
pub fn pinned(program: impl AsRef<std::ffi::OsStr>) -> Command {
    if have_program("taskset") {
        let mut c = Command::new("taskset");
        c.args(["-c", &core()]).arg(program);
        c
    } else {
        Command::new(program)
    }
}

/// Where UART0 goes.
#[derive(Clone, Copy, Debug)]
pub enum Serial {
    /// A pseudo-terminal (the simulator opens it with `serialport`).
    Pty,
    /// A TCP server on this port (nodelay; the guest runs without waiting for a client).
    Tcp(u16),
    /// Standard output (the firmware's text).
    Stdio,
}

/// A free TCP port on the loopback (free when asked; QEMU takes it right after).
pub fn free_port() -> u16 {
    std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .expect("a free port")
}

/// A running emulated board.
pub struct Qemu {
    child: Child,
    /// The pseudo-terminal of UART0, with [`Serial::Pty`].
    pub pty: Option<String>,
    monitor: PathBuf,
    stdout: Option<std::thread::JoinHandle<String>>,
}

impl Qemu {
    /// Boots `elf` on the MPS2 AN386 with UART0 on `serial`; `icount` adds `-icount shift=0`
    /// (one instruction per nanosecond of guest time).
    pub fn boot(elf: &std::path::Path, serial: Serial, icount: bool) -> Qemu {
        Self::boot_on(Board::Mps2An386, elf, serial, icount)
    }

    /// Boots `elf` on `board` (see [`Qemu::boot`]).
    pub fn boot_on(board: Board, elf: &std::path::Path, serial: Serial, icount: bool) -> Qemu {
        static N: std::sync::atomic::AtomicU32 = std::sync::atomic::AtomicU32::new(0);
        let monitor = std::env::temp_dir().join(format!(
            "dasmat-qemu-{}-{}.sock",
            std::process::id(),
            N.fetch_add(1, std::sync::atomic::Ordering::Relaxed)
        ));
        let _ = std::fs::remove_file(&monitor);
        let serial_arg = match serial {
            Serial::Pty => "pty".to_string(),
            Serial::Tcp(port) => format!("tcp:127.0.0.1:{port},server=on,wait=off,nodelay=on"),
            Serial::Stdio => "stdio".to_string(),
        };
        let mut cmd = pinned("qemu-system-arm");
        cmd.args(["-M", board.machine(), "-display", "none", "-serial", &serial_arg])
            .arg("-monitor")
            .arg(format!("unix:{},server=on,wait=off", monitor.display()))
            .args(["-semihosting-config", "enable=on,target=native"]);
        if icount {
            cmd.args(["-icount", "shift=0"]);
        }
        let mut child = cmd
            .arg("-kernel")
            .arg(elf)
            .stdin(Stdio::null())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .expect("start qemu-system-arm");
        let mut reader = BufReader::new(child.stdout.take().expect("qemu stdout"));
        let mut pty = None;
        if let Serial::Pty = serial {
            // QEMU names the terminal: "char device redirected to /dev/pts/N (label serial0)".
            let mut line = String::new();
            reader.read_line(&mut line).expect("read qemu's pty line");
            pty = Some(
                line.split_whitespace()
                    .find(|w| w.starts_with("/dev/pts/"))
                    .unwrap_or_else(|| panic!("no pty in: {line}"))
                    .to_string(),
            );
        }
        // Keep draining QEMU's stdout so that it never blocks on a full pipe.
        let stdout = std::thread::spawn(move || {
            let mut s = String::new();
            let _ = reader.read_to_string(&mut s);
            s
        });
        Qemu {
            child,
            pty,
            monitor,
            stdout: Some(stdout),
        }
    }

    /// Resets the board, as the reset button would (QEMU monitor `system_reset`).
    pub fn reset(&self) {
        let start = Instant::now();
        let mut s = loop {
            match std::os::unix::net::UnixStream::connect(&self.monitor) {
                Ok(s) => break s,
                Err(e) if start.elapsed() < Duration::from_secs(5) => {
                    let _ = e;
                    std::thread::sleep(Duration::from_millis(50));
                }
                Err(e) => panic!("QEMU monitor {}: {e}", self.monitor.display()),
            }
        };
        s.write_all(b"system_reset\n").expect("send system_reset");
        std::thread::sleep(Duration::from_millis(100));
    }

    /// Ends QEMU at once, as pulling the plug would.
    pub fn kill(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }

    /// Waits up to `limit` for QEMU to exit; kills it otherwise. Returns its exit code (None
    /// when killed) and what UART0 printed on standard output.
    pub fn finish(mut self, limit: Duration) -> (Option<i32>, String) {
        let start = Instant::now();
        let code = loop {
            if let Some(s) = self.child.try_wait().expect("wait for qemu") {
                break s.code();
            }
            if start.elapsed() > limit {
                let _ = self.child.kill();
                let _ = self.child.wait();
                break None;
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let text = self.stdout.take().and_then(|h| h.join().ok()).unwrap_or_default();
        (code, text)
    }
}

impl Drop for Qemu {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        let _ = std::fs::remove_file(&self.monitor);
    }
}

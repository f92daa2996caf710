//! The example firmware builds for thumbv7em-none-eabihf, boots in qemu-system-arm
//! (mps2-an386), runs the Beaver f32 model on the emulated Cortex-M4F, and gets the same bits
//! as the host's f32 model.

use dasmat_core::aircraft::beaver::{beaver, NX};
use dasmat_core::integrators::rk4_step;
use dasmat_core::wind::WindInput;
use dasmat_tests::hil::{assert_holds_and_captures, run_hil_script, start_sil};
use dasmat_tests::{have_program, scratch_dir, skip_or_fail, workspace_root, Csv};
use std::io::Read;
use std::path::PathBuf;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const TARGET: &str = "thumbv7em-none-eabihf";

fn target_installed() -> bool {
    let sysroot = Command::new("rustc")
        .args(["--print", "sysroot"])
        .output()
        .ok()
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string());
    sysroot.is_some_and(|s| PathBuf::from(s).join("lib/rustlib").join(TARGET).is_dir())
}

/// Builds the firmware (release) into `firmware-example/<target_dir>` with extra cargo
/// arguments; returns the build's output. Builds with different features use different target
/// folders, so that tests running side by side never overwrite each other's ELF files.
fn cargo_build_firmware(target_dir: &str, extra: &[&str]) -> std::process::Output {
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

/// Builds the firmware (release) and returns the ELF path.
fn build_firmware() -> PathBuf {
    let out = cargo_build_firmware("target", &[]);
    assert!(
        out.status.success(),
        "firmware build failed:\n{}",
        String::from_utf8_lossy(&out.stderr)
    );
    workspace_root()
        .join("firmware-example/target")
        .join(TARGET)
        .join("release/step_check")
}

/// Boots `elf` in QEMU and returns what UART0 printed; ends QEMU after `limit`.
fn run_qemu(elf: &PathBuf, limit: Duration) -> (String, Option<i32>) {
    let mut child = Command::new("qemu-system-arm")
        .args([
            "-M",
            "mps2-an386",
            "-display",
            "none",
            "-monitor",
            "none",
            "-serial",
            "stdio",
        ])
        .args(["-semihosting-config", "enable=on,target=native", "-kernel"])
        .arg(elf)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("start qemu-system-arm");
    let start = Instant::now();
    let status = loop {
        if let Some(s) = child.try_wait().expect("wait for qemu") {
            break s.code();
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let mut text = String::new();
    if let Some(mut o) = child.stdout.take() {
        let _ = o.read_to_string(&mut text);
    }
    (text, status)
}

fn parse_bits(text: &str, key: &str) -> Vec<f32> {
    let line = text
        .lines()
        .find(|l| l.starts_with(&format!("{key} ")))
        .unwrap_or_else(|| panic!("no `{key}` line in firmware output:\n{text}"));
    line.split_whitespace()
        .skip(1)
        .map(|h| f32::from_bits(u32::from_str_radix(h, 16).expect("hex")))
        .collect()
}

#[test]
fn firmware_runs_the_beaver_in_qemu_bit_identical_to_the_host() {
    if !target_installed() {
        return skip_or_fail(&format!(
            "Rust target {TARGET} not installed (rustup target add {TARGET})"
        ));
    }
    if !have_program("qemu-system-arm") {
        return skip_or_fail("qemu-system-arm not found (apt-get install qemu-system-arm)");
    }
    let elf = build_firmware();
    let (text, status) = run_qemu(&elf, Duration::from_secs(60));
    assert_eq!(status, Some(0), "firmware did not exit cleanly; it printed:\n{text}");
    assert!(text.contains("dasmat-firmware: ok"), "{text}");

    // The same computation on the host, in f32.
    let ac = beaver::<f32>();
    let x0: [f32; NX] = [
        45.0,
        0.144_388_76,
        -0.014_713_3,
        0.0,
        0.0,
        0.0,
        0.0,
        0.144_388_76,
        0.0,
        0.0,
        0.0,
        1828.8,
    ];
    let u0: [f32; 6] = [-0.042_522_08, 0.009_141_45, -0.045_971_38, 0.0, 1800.0, 21.071_626];
    let mut f = |_t: f32, x: &[f32; NX]| ac.derivatives(x, &u0, &WindInput::CALM);
    let xdot = f(0.0, &x0).unwrap();
    let x1 = rk4_step(&mut f, 0.0, &x0, 0.01).unwrap();
    let (fw_xdot, fw_x1) = (parse_bits(&text, "xdot"), parse_bits(&text, "x1"));
    assert_eq!(fw_xdot.len(), NX);
    for i in 0..NX {
        assert_eq!(
            fw_xdot[i].to_bits(),
            xdot[i].to_bits(),
            "xdot[{i}]: firmware {} host {}",
            fw_xdot[i],
            xdot[i]
        );
        assert_eq!(
            fw_x1[i].to_bits(),
            x1[i].to_bits(),
            "x1[{i}]: firmware {} host {}",
            fw_x1[i],
            x1[i]
        );
    }
    // And the step moved the aircraft: 0.01 s at 45 m/s is 0.45 m north.
    assert!((fw_x1[9] - 0.45).abs() < 1e-3, "xe after one step {}", fw_x1[9]);
}

#[test]
fn no_panic_path_is_reachable_from_the_firmware() {
    if !target_installed() {
        return skip_or_fail(&format!(
            "Rust target {TARGET} not installed (rustup target add {TARGET})"
        ));
    }
    // With `prove-no-panic` the panic handler references an undefined symbol: the link of both
    // firmware binaries succeeds only if the optimiser proved every panic in the model, the
    // integrator, the link decoder, the flight-computer session and autopilot, and the
    // firmware unreachable.
    let out = cargo_build_firmware(
        "target/prove-no-panic",
        &["--no-default-features", "--features", "prove-no-panic"],
    );
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "a panic is reachable (or the build failed):\n{err}"
    );
}

/// Boots the flight-computer firmware in QEMU with UART0 on a pseudo-terminal; returns QEMU
/// and the terminal's path.
fn boot_flight_computer() -> (std::process::Child, String) {
    let elf = workspace_root()
        .join("firmware-example/target")
        .join(TARGET)
        .join("release/flight_computer");
    let mut child = Command::new("qemu-system-arm")
        .args([
            "-M",
            "mps2-an386",
            "-display",
            "none",
            "-monitor",
            "none",
            "-serial",
            "pty",
        ])
        .args(["-semihosting-config", "enable=on,target=native", "-kernel"])
        .arg(&elf)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::inherit())
        .spawn()
        .expect("start qemu-system-arm");
    // QEMU names the terminal on stdout: "char device redirected to /dev/pts/N (label serial0)".
    let mut reader = std::io::BufReader::new(child.stdout.take().unwrap());
    let mut line = String::new();
    use std::io::BufRead;
    reader.read_line(&mut line).unwrap();
    let dev = line
        .split_whitespace()
        .find(|w| w.starts_with("/dev/pts/"))
        .unwrap_or_else(|| panic!("no pty in: {line}"))
        .to_string();
    // Keep draining QEMU's stdout so that it never blocks on a full pipe.
    std::thread::spawn(move || std::io::copy(&mut reader, &mut std::io::sink()));
    (child, dev)
}

#[test]
fn firmware_flies_the_beaver_in_lockstep_over_the_emulated_uart() {
    if !target_installed() {
        return skip_or_fail(&format!(
            "Rust target {TARGET} not installed (rustup target add {TARGET})"
        ));
    }
    if !have_program("qemu-system-arm") {
        return skip_or_fail("qemu-system-arm not found (apt-get install qemu-system-arm)");
    }
    build_firmware();
    let (mut qemu, dev) = boot_flight_computer();
    let dir = scratch_dir("firmware_hil");
    // The user's script, pointed at the emulated UART: a device path selects the serial link.
    let (ok, out, err) = run_hil_script(&dir, &[&dev, "0.5"]);
    let start = Instant::now();
    while qemu.try_wait().unwrap().is_none() && start.elapsed() < Duration::from_secs(10) {
        std::thread::sleep(Duration::from_millis(50));
    }
    let status = qemu.try_wait().unwrap();
    let _ = qemu.kill();
    let _ = qemu.wait();
    assert!(ok, "{err}");
    println!("{}", out.lines().find(|l| l.starts_with("link:")).unwrap_or(""));
    assert!(
        out.contains("7000 sent, 7000 answered, 0 lost, 0 late, 0 corrupt"),
        "{out}"
    );
    assert_eq!(
        status.and_then(|s| s.code()),
        Some(0),
        "the firmware ends cleanly on the shutdown command"
    );
    assert_holds_and_captures(&Csv::read(&dir.join("hil_udp.csv")));
    // The autopilot is the same f32 code on the Cortex-M4F as in the host's stand-in: the
    // emulated flight computer's trajectory equals the stand-in's bit for bit.
    let (mut sil, addr) = start_sil(&[]);
    let sil_dir = scratch_dir("firmware_hil_sil");
    let (ok, _, err) = run_hil_script(&sil_dir, &[&addr]);
    let _ = sil.wait();
    assert!(ok, "{err}");
    assert_eq!(
        std::fs::read(sil_dir.join("hil_udp.csv")).unwrap(),
        std::fs::read(dir.join("hil_udp.csv")).unwrap()
    );
}
